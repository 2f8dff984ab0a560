//! Real sensors and clocks (`docs/simulator.md`, (T.17)-(T.21)): vibration
//! of the IMU case, sways of the parked car while it aligns, IMU scale
//! factors, non-orthogonality and Gauss-Markov bias drift, an LDV that
//! averages over a window and reports late, and an IMU crystal that runs off
//! the LDV's clock. Each effect has its own switch; its parameters are drawn
//! per seed from the ranges of real sensors ([`SensorRealism::draw`]).
use nav_core::rotation::skew;
use nav_core::{Mat3, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Sinusoids of the road vibration.
pub const ROAD_TONES: usize = 6;
/// Sways while the car aligns.
pub const SWAYS: usize = 3;

/// Which effects are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Effects {
    /// Engine-idle and road vibration of the IMU case (T.17).
    pub vibration: bool,
    /// Door slams and people boarding during the alignment (T.18).
    pub sways: bool,
    /// Scale factors and non-orthogonality (T.19).
    pub imu_errors: bool,
    /// Gauss-Markov bias drift (T.19).
    pub drift: bool,
    /// LDV window mean and latency (T.20).
    pub ldv_timing: bool,
    /// IMU crystal off the LDV clock, device-counter stamps (T.21).
    pub clock: bool,
    /// LDV dropouts and outliers (T.22).
    pub ldv_faults: bool,
}

impl Effects {
    /// All of them.
    pub const ALL: Self = Self {
        vibration: true,
        sways: true,
        imu_errors: true,
        drift: true,
        ldv_timing: true,
        clock: true,
        ldv_faults: true,
    };
    /// None (the ideal sensors).
    pub const NONE: Self = Self {
        vibration: false,
        sways: false,
        imu_errors: false,
        drift: false,
        ldv_timing: false,
        clock: false,
        ldv_faults: false,
    };

    /// Parse `none`, `all` or a comma list of `vibration, sways, imu, drift,
    /// ldv, clock, faults`.
    pub fn parse(s: &str) -> Option<Self> {
        let mut e = Self::NONE;
        for w in s.split(',') {
            match w.trim() {
                "none" | "" => {}
                "all" => e = Self::ALL,
                "vibration" => e.vibration = true,
                "sways" => e.sways = true,
                "imu" => e.imu_errors = true,
                "drift" => e.drift = true,
                "ldv" => e.ldv_timing = true,
                "clock" => e.clock = true,
                "faults" => e.ldv_faults = true,
                _ => return None,
            }
        }
        Some(e)
    }
}

/// One sinusoid on the three axes of the case (b axes).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tone {
    /// Frequency, Hz.
    pub freq_hz: f64,
    /// Amplitude of the case's acceleration per axis, m/s^2.
    pub accel_mps2: Vec3,
    /// Amplitude of the case's rate per axis, rad/s.
    pub rate_rps: Vec3,
    /// Phases of the acceleration and the rate per axis, rad.
    pub phase: [[f64; 3]; 2],
}

/// A sway of the parked car: a roll oscillation under a sin^2 envelope
/// about an axis below the IMU.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sway {
    /// Start, s.
    pub t0_s: f64,
    /// Length, s.
    pub len_s: f64,
    /// Peak roll, rad.
    pub roll_rad: f64,
    /// Frequency of the oscillation, Hz.
    pub freq_hz: f64,
    /// Depth of the roll axis below the IMU, m.
    pub axis_depth_m: f64,
}

/// Gauss-Markov bias drift (first order).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BiasDrift {
    /// Steady-state sigma of each gyro axis, rad/s.
    pub gyro_sigma: f64,
    /// Steady-state sigma of each accelerometer axis, m/s^2.
    pub accel_sigma: f64,
    /// Correlation time, s.
    pub tau_s: f64,
}

/// Everything real about the sensors beyond [`crate::ImuErrors`] and
/// [`crate::LdvModel`]'s scale, misalignment and noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorRealism {
    /// Engine-idle tone (constant while the engine runs).
    pub idle: Option<Tone>,
    /// Road tones, amplitudes at 20 m/s (scaled with speed).
    pub road: [Option<Tone>; ROAD_TONES],
    /// Sways during the alignment.
    pub sways: [Option<Sway>; SWAYS],
    /// Gyro output matrix `I + S + N` (scale factors, non-orthogonality).
    pub gyro_matrix: Mat3,
    /// Accelerometer output matrix.
    pub accel_matrix: Mat3,
    /// Bias drift.
    pub drift: Option<BiasDrift>,
    /// LDV averaging window, s.
    pub ldv_window_s: f64,
    /// LDV latency from the window's end to its stamp, s.
    pub ldv_latency_s: f64,
    /// IMU crystal against the LDV's clock (true time), ppm: positive fast.
    pub imu_clock_ppm: f64,
    /// IMU counter at true time 0, s.
    pub imu_clock_offset_s: f64,
}

impl Default for SensorRealism {
    fn default() -> Self {
        Self {
            idle: None,
            road: [None; ROAD_TONES],
            sways: [None; SWAYS],
            gyro_matrix: Mat3::identity(),
            accel_matrix: Mat3::identity(),
            drift: None,
            ldv_window_s: 0.0,
            ldv_latency_s: 0.0,
            imu_clock_ppm: 0.0,
            imu_clock_offset_s: 0.0,
        }
    }
}

fn tone(rng: &mut ChaCha8Rng, f: f64, accel_rms: f64, rate_rms: f64, share: f64) -> Tone {
    // Vector rms of a tone = |amplitude| / sqrt(2); the vertical axis carries
    // half the power (weights 1/4, 1/4, 1/2).
    let w = Vec3::new(0.5, 0.5, 0.5f64.sqrt());
    let amp = |rms: f64| w * (rms * (2.0 * share).sqrt());
    let mut ph = || rng.gen_range(0.0..2.0 * PI);
    Tone {
        freq_hz: f,
        accel_mps2: amp(accel_rms),
        rate_rps: amp(rate_rms),
        phase: [[ph(), ph(), ph()], [ph(), ph(), ph()]],
    }
}

impl SensorRealism {
    /// Draw the effects `on` for seed `seed`; the sways fall in the static
    /// alignment `[0, static_s]`. Ranges (issue 15, data sheets of
    /// navigation-grade IMUs and automotive LDVs) in `docs/simulator.md`.
    pub fn draw(seed: u64, on: Effects, static_s: f64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x5245_414c);
        let mut s = Self::default();
        let deg = PI / 180.0;
        if on.vibration {
            let f = r.gen_range(20.0..40.0);
            let (a, g) = (r.gen_range(0.05..0.15), r.gen_range(0.02..0.05) * deg);
            s.idle = Some(tone(&mut r, f, a, g, 1.0));
            let (a, g) = (r.gen_range(0.2..0.5), r.gen_range(0.05..0.1) * deg);
            for t in s.road.iter_mut() {
                let f = (r.gen_range(5f64.ln()..60f64.ln())).exp();
                *t = Some(tone(&mut r, f, a, g, 1.0 / ROAD_TONES as f64));
            }
        }
        if on.sways {
            for (i, w) in s.sways.iter_mut().enumerate() {
                let slot = static_s * 0.8 / SWAYS as f64;
                *w = Some(Sway {
                    t0_s: static_s * 0.1 + slot * (i as f64 + r.gen_range(0.0..0.5)),
                    len_s: r.gen_range(2.0..5.0),
                    roll_rad: r.gen_range(0.3..0.8) * deg * if r.gen() { 1.0 } else { -1.0 },
                    freq_hz: r.gen_range(0.8..2.0),
                    axis_depth_m: r.gen_range(0.3..0.6),
                });
            }
        }
        if on.imu_errors {
            let m = |r: &mut ChaCha8Rng| {
                let sign = |r: &mut ChaCha8Rng| if r.gen() { 1.0 } else { -1.0 };
                let mut m = Mat3::identity();
                for i in 0..3 {
                    m[(i, i)] += sign(r) * r.gen_range(10e-6..60e-6);
                }
                let arcsec = PI / 180.0 / 3600.0;
                for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                    m[(i, j)] = sign(r) * r.gen_range(5.0..15.0) * arcsec;
                }
                m
            };
            s.gyro_matrix = m(&mut r);
            s.accel_matrix = m(&mut r);
        }
        if on.drift {
            s.drift = Some(BiasDrift {
                gyro_sigma: r.gen_range(0.003..0.01) * deg / 3600.0,
                accel_sigma: r.gen_range(5e-6..20e-6) * nav_core::earth::G0,
                tau_s: r.gen_range(300.0..3000.0),
            });
        }
        if on.ldv_timing {
            s.ldv_window_s = r.gen_range(0.005..0.02);
            s.ldv_latency_s = r.gen_range(0.002..0.01);
        }
        if on.clock {
            s.imu_clock_ppm = r.gen_range(-50.0..50.0);
            s.imu_clock_offset_s = r.gen_range(-0.01..0.01);
        }
        s
    }

    /// The LDV's faults for this seed (T.22), from their own random stream
    /// (the other effects' draws do not move): dropouts of 0.2-3 s every
    /// 60-240 s from 30-120 s after the static `static_s`, outliers of
    /// random sign on 0.05-0.5 % of the moving readings, 0.2-1 m/s.
    pub fn draw_ldv_faults(seed: u64, static_s: f64) -> crate::LdvFaults {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x4641_554c);
        crate::LdvFaults {
            first_dropout_s: static_s + r.gen_range(30.0..120.0),
            dropout_every_s: r.gen_range(60.0..240.0),
            dropout_len_s: r.gen_range(0.2..3.0),
            outlier_prob: r.gen_range(5e-4..5e-3),
            outlier_mps: r.gen_range(0.2..1.0),
        }
    }

    /// True time of IMU sample `k` of nominal period `dt` (counter ticks).
    pub fn imu_true_period(&self, dt: f64) -> f64 {
        dt / (1.0 + self.imu_clock_ppm * 1e-6)
    }

    /// The delay of a reading stamped `t_l` as the filter defines it
    /// (L.17): its stamp less the IMU-clock time of its window's centre,
    /// `lat + win/2 - offset - ppm 1e-6 (t_l - lat - win/2)`.
    pub fn true_delay(&self, t_l: f64) -> f64 {
        let centre = t_l - self.ldv_latency_s - 0.5 * self.ldv_window_s;
        t_l - (centre * (1.0 + self.imu_clock_ppm * 1e-6) + self.imu_clock_offset_s)
    }

    /// Whether the case moves relative to the body at all.
    pub fn case_moves(&self) -> bool {
        self.idle.is_some()
            || self.road.iter().any(Option::is_some)
            || self.sways.iter().any(Option::is_some)
    }

    /// Pose of the case against the body at `t`: small rotation `theta` and
    /// displacement `d` (b axes), with the car's speed `speed_mps` setting
    /// the road tones' amplitude (T.17)-(T.18). Defined as displacements so
    /// that the rate and acceleration the case senses are exactly their
    /// derivatives (also while the amplitude changes with speed, and from
    /// rest: the idle tone fades in over its first 2 s).
    pub fn pose(&self, t: f64, speed_mps: f64) -> (Vec3, Vec3) {
        let (mut th, mut d) = (Vec3::zeros(), Vec3::zeros());
        let mut add = |tn: &Tone, scale: f64| {
            let om = 2.0 * PI * tn.freq_hz;
            for j in 0..3 {
                let (pa, pg) = (tn.phase[0][j], tn.phase[1][j]);
                d[j] -= scale * tn.accel_mps2[j] / (om * om) * (om * t + pa).sin();
                th[j] -= scale * tn.rate_rps[j] / om * (om * t + pg).cos();
            }
        };
        if let Some(tn) = &self.idle {
            let u = (t / 2.0).clamp(0.0, 1.0);
            add(tn, u * u * (3.0 - 2.0 * u));
        }
        let road = (speed_mps.abs() / 20.0).min(1.5);
        if road > 0.0 {
            for tn in self.road.iter().flatten() {
                add(tn, road);
            }
        }
        for w in self.sways.iter().flatten() {
            let u = (t - w.t0_s) / w.len_s;
            if (0.0..=1.0).contains(&u) {
                // Roll about the forward axis (y), the IMU above the axis
                // moving sideways by depth x roll.
                let roll = w.roll_rad
                    * (PI * u).sin().powi(2)
                    * (2.0 * PI * w.freq_hz * (t - w.t0_s)).sin();
                th[1] += roll;
                d[0] += w.axis_depth_m * roll;
            }
        }
        (th, d)
    }

    /// The case's rate and specific force from the body's (b axes), at `t`,
    /// with `speed_at(t)` the car's speed: `w_c = C^T w_b + theta' -
    /// theta x theta' / 2`, `f_c = C^T (f_b + d'')`, `C = exp([theta x])`
    /// (T.17); `theta'` and `d''` by central differences over 0.1 ms (their
    /// error is a relative 1e-4 of the oscillation's amplitude, not a drift).
    pub fn case_outputs(
        &self,
        t: f64,
        speed_at: impl Fn(f64) -> f64,
        w_b: &Vec3,
        f_b: &Vec3,
    ) -> (Vec3, Vec3) {
        const H: f64 = 1e-4;
        let (th0, d0) = self.pose(t, speed_at(t));
        let (thp, dp) = self.pose(t + H, speed_at(t + H));
        let (thm, dm) = self.pose(t - H, speed_at(t - H));
        let th_dot = (thp - thm) / (2.0 * H);
        let acc = (dp - 2.0 * d0 + dm) / (H * H);
        let c_bc = nav_core::rotation::rotvec_to_mat(&th0);
        let w = c_bc.transpose() * w_b + th_dot - 0.5 * skew(&th0) * th_dot;
        (w, c_bc.transpose() * (f_b + acc))
    }
}

/// The Gauss-Markov bias drift as it runs, with its own random stream.
#[derive(Debug, Clone)]
pub struct DriftState {
    cfg: Option<BiasDrift>,
    rng: ChaCha8Rng,
    gyro: Vec3,
    accel: Vec3,
}

impl DriftState {
    /// Start from the steady state (drawn) of `cfg`.
    pub fn new(cfg: Option<BiasDrift>, seed: u64) -> Self {
        let mut d = Self {
            cfg,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x4452_4946),
            gyro: Vec3::zeros(),
            accel: Vec3::zeros(),
        };
        if let Some(c) = cfg {
            d.gyro = d.gauss3() * c.gyro_sigma;
            d.accel = d.gauss3() * c.accel_sigma;
        }
        d
    }

    fn gauss3(&mut self) -> Vec3 {
        use rand_distr::{Distribution, StandardNormal};
        let mut g = || -> f64 { StandardNormal.sample(&mut self.rng) };
        Vec3::new(g(), g(), g())
    }

    /// Advance by `dt`; the drift of the gyros and accelerometers (T.19):
    /// `b <- rho b + sigma sqrt(1 - rho^2) n`, `rho = exp(-dt / tau)`.
    pub fn step(&mut self, dt: f64) -> (Vec3, Vec3) {
        let Some(c) = self.cfg else {
            return (Vec3::zeros(), Vec3::zeros());
        };
        let rho = (-dt / c.tau_s).exp();
        let q = (1.0 - rho * rho).sqrt();
        let (ng, na) = (self.gauss3(), self.gauss3());
        self.gyro = self.gyro * rho + ng * (c.gyro_sigma * q);
        self.accel = self.accel * rho + na * (c.accel_sigma * q);
        (self.gyro, self.accel)
    }
}
