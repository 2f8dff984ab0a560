//! # nav-sim: truth simulator for ldv-nav
//!
//! Builds a drive from segments ([`profile`]), integrates the carrier centre
//! O_g exactly (NHC at O_g), derives the IMU and LDV outputs as rigid-body
//! points ([`truth`]), and adds sensor errors with fixed seeds ([`sensors`]).
//! Used by tests, benches and the demo; not part of the pure core.
#![forbid(unsafe_code)]

pub mod car;
pub mod car_response;
pub mod drives;
pub mod family;
pub mod family_verdict;
pub mod profile;
pub mod realism;
pub mod replay;
pub mod sensors;
pub mod truth;

pub use car::{RoadNoise, VehicleDynamics};
use nav_core::earth;
use nav_core::rotation::{c_mb_from_misalignment, euler_from_c_nb, Euler};
use nav_core::{Geodetic, ImuIncrement, Mat3, Vec3};
use profile::Profile;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
pub use realism::{Effects, SensorRealism};
pub use sensors::{ImuErrors, LdvFaults, LdvModel, ReferenceModel};
use truth::Mounting;

/// Everything that defines a simulated drive besides the profile.
#[derive(Debug, Clone, Copy)]
pub struct SimConfig {
    /// Start of O_g.
    pub start: Geodetic,
    /// IMU rate, Hz.
    pub imu_rate_hz: f64,
    /// RK4 / Simpson sub-steps per IMU interval (even).
    pub substeps: usize,
    /// O_g to O_b in m axes, m.
    pub l_bg_m: Vec3,
    /// O_g to O_m in m axes, m (the forward component is not observable).
    pub l_mg_m: Vec3,
    /// IMU errors.
    pub imu: ImuErrors,
    /// LDV model (also sets the b-to-m misalignment).
    pub ldv: LdvModel,
    /// LDV faults (dropouts, outliers).
    pub ldv_faults: LdvFaults,
    /// Departures of the car from the NHC (slip, suspension).
    pub dynamics: VehicleDynamics,
    /// Reference model.
    pub reference: ReferenceModel,
    /// Real sensors and clocks (vibration, sways, scale factors, drift,
    /// LDV window and latency, IMU crystal).
    pub realism: SensorRealism,
    /// Seed of all random streams.
    pub seed: u64,
}

impl SimConfig {
    /// The paper's parameter values (docs/paper.md, its Table 1), start near 28.2 N 112.9 E.
    pub fn paper(seed: u64) -> Self {
        Self {
            start: Geodetic::from_deg(28.2, 112.9, 50.0),
            imu_rate_hz: 200.0,
            substeps: 4,
            l_bg_m: Vec3::new(0.0, -0.70, 0.26),
            l_mg_m: Vec3::new(0.99, 1.60, 0.18),
            imu: ImuErrors::navigation_grade(),
            ldv: LdvModel::paper(),
            ldv_faults: LdvFaults::default(),
            dynamics: VehicleDynamics::default(),
            reference: ReferenceModel::default(),
            realism: SensorRealism::default(),
            seed,
        }
    }

    /// The true calibration in the filter's state order (`nav_core::idx::CAL`,
    /// also the order of `CalibrationMsg::values`): phi_x, phi_z, dk,
    /// l_bg_m x, y, z, l_mg_m x, z.
    pub fn true_calibration(&self) -> [f64; 8] {
        [
            self.ldv.phi_x,
            self.ldv.phi_z,
            self.ldv.dk,
            self.l_bg_m[0],
            self.l_bg_m[1],
            self.l_bg_m[2],
            self.l_mg_m[0],
            self.l_mg_m[2],
        ]
    }

    /// The b-to-m rotation of this configuration.
    pub fn c_mb(&self) -> Mat3 {
        c_mb_from_misalignment(self.ldv.phi_x, self.ldv.phi_z)
    }

    fn mounting(&self) -> Mounting {
        Mounting {
            l_bg_m: self.l_bg_m,
            l_mg_m: self.l_mg_m,
            c_mb: self.c_mb(),
        }
    }
}

/// Truth at one IMU epoch.
#[derive(Debug, Clone, Copy)]
pub struct TruthEpoch {
    /// Time, s.
    pub t_s: f64,
    /// Position of O_b.
    pub pos_b: Geodetic,
    /// Velocity of O_b, n axes, m/s.
    pub v_b_n: Vec3,
    /// Attitude of b.
    pub c_nb: Mat3,
    /// Position of O_g.
    pub pos_g: Geodetic,
    /// Forward speed of O_g, m/s.
    pub speed_mps: f64,
    /// Rate of m relative to e, m axes, rad/s.
    pub w_em_m: Vec3,
}

impl TruthEpoch {
    /// Euler angles of b.
    pub fn euler(&self) -> Euler {
        euler_from_c_nb(&self.c_nb)
    }
}

/// One LDV reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvReading {
    /// Sample time, s.
    pub t_s: f64,
    /// Reported forward speed, m/s.
    pub speed_mps: f64,
}

/// One reference fix of O_b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefFix {
    /// Time, s.
    pub t_s: f64,
    /// Position of O_b (with the reference noise).
    pub pos: Geodetic,
}

/// A simulated drive.
#[derive(Debug, Clone)]
pub struct Recording {
    /// Configuration used.
    pub config: SimConfig,
    /// IMU epochs, `imu[k]` covers `(truth[k].t_s, truth[k+1].t_s]`.
    pub imu: Vec<ImuIncrement>,
    /// Truth at `t = 0, dt, 2 dt, ...` (one more entry than `imu`).
    pub truth: Vec<TruthEpoch>,
    /// LDV readings.
    pub ldv: Vec<LdvReading>,
    /// Reference fixes.
    pub reference: Vec<RefFix>,
}

impl Recording {
    /// Truth nearest to (true) time `t`.
    pub fn truth_at(&self, t: f64) -> &TruthEpoch {
        let dt = self
            .config
            .realism
            .imu_true_period(1.0 / self.config.imu_rate_hz);
        let i = ((t / dt).round().max(0.0) as usize).min(self.truth.len() - 1);
        &self.truth[i]
    }

    /// Distance travelled by O_g, m.
    pub fn distance_m(&self) -> f64 {
        let dt = self
            .config
            .realism
            .imu_true_period(1.0 / self.config.imu_rate_hz);
        self.truth.iter().map(|t| t.speed_mps * dt).sum()
    }
}

/// Simulate a drive. Deterministic for a given profile and configuration.
pub fn simulate(profile: &Profile, cfg: &SimConfig) -> Recording {
    assert!(
        cfg.substeps >= 2 && cfg.substeps.is_multiple_of(2),
        "substeps must be even and >= 2"
    );
    let mount = cfg.mounting();
    let real = &cfg.realism;
    // The IMU's nominal period on its own counter, and in true time (T.21).
    let dt_nom = 1.0 / cfg.imu_rate_hz;
    let dt = real.imu_true_period(dt_nom);
    let n = (profile.duration_s() / dt).round() as usize;
    let k_sub = cfg.substeps;
    let h = dt / k_sub as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut gauss = || -> f64 { StandardNormal.sample(&mut rng) };

    let mut pos_g = cfg.start;
    let motion = truth::Motion::new(profile, &cfg.dynamics, dt);
    let epoch = |t: f64, pos_g: &Geodetic, nd: &truth::Node| TruthEpoch {
        t_s: t,
        pos_b: nd.pos_b,
        v_b_n: nd.v_b_n,
        c_nb: nd.c_nb,
        pos_g: *pos_g,
        speed_mps: truth::body(&motion, t).speed_mps,
        w_em_m: nd.w_em_m,
    };
    let mut node = truth::node(&motion, &mount, 0.0, &pos_g);
    let mut truth_v = Vec::with_capacity(n + 1);
    let mut imu = Vec::with_capacity(n);
    truth_v.push(epoch(0.0, &pos_g, &node));
    let (sig_g, sig_a) = (cfg.imu.arw * dt.sqrt(), cfg.imu.vrw * dt.sqrt());
    // What the IMU case senses at a node: the body's rate and specific
    // force, or with the case's own motion (T.17)-(T.18).
    let sensed = |t: f64, nd: &truth::Node| -> (Vec3, Vec3) {
        if real.case_moves() {
            let speed = |t: f64| truth::body(&motion, t).speed_mps;
            real.case_outputs(t, speed, &nd.w_ib_b, &nd.f_b)
        } else {
            (nd.w_ib_b, nd.f_b)
        }
    };
    let mut drift = realism::DriftState::new(real.drift, cfg.seed);
    for k in 1..=n {
        let t0 = (k - 1) as f64 * dt;
        // Composite Simpson over the sub-grid: weights h/3 * (1, 4, 2, ..., 4, 1).
        let (w0, f0) = sensed(t0, &node);
        let mut dth = w0 * (h / 3.0);
        let mut dv = f0 * (h / 3.0);
        for j in 1..=k_sub {
            let tj = t0 + (j - 1) as f64 * h;
            pos_g = truth::rk4_step(&motion, tj, h, &pos_g);
            node = truth::node(&motion, &mount, t0 + j as f64 * h, &pos_g);
            let w = if j == k_sub {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let (wj, fj) = sensed(t0 + j as f64 * h, &node);
            dth += wj * (w * h / 3.0);
            dv += fj * (w * h / 3.0);
        }
        let t1 = k as f64 * dt;
        truth_v.push(epoch(t1, &pos_g, &node));
        let ng = Vec3::new(gauss(), gauss(), gauss()) * sig_g;
        let na = Vec3::new(gauss(), gauss(), gauss()) * sig_a;
        let (bg, ba) = drift.step(dt);
        // (T.19) scale factors and non-orthogonality act on the increments;
        // (T.21) the stamp is the IMU's counter.
        imu.push(ImuIncrement {
            t_s: k as f64 * dt_nom + real.imu_clock_offset_s,
            dt_s: dt_nom,
            d_theta_b: real.gyro_matrix * dth + (cfg.imu.gyro_bias_b + bg) * dt + ng,
            d_v_b: real.accel_matrix * dv + (cfg.imu.accel_bias_b + ba) * dt + na,
        });
    }

    // LDV readings at their own clock (possibly off the IMU grid).
    let mut rng_l = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x4c44_5600);
    let t_end = n as f64 * dt;
    let mut ldv = Vec::new();
    let dtl = 1.0 / cfg.ldv.rate_hz;
    let mut j = 1u64;
    let (win, lat) = (real.ldv_window_s, real.ldv_latency_s);
    let truth_near = |t: f64| &truth_v[((t / dt).round().max(0.0) as usize).min(n)];
    loop {
        // `t` is the end of the reading's window; its stamp is `t + lat` (T.20).
        let t = j as f64 * dtl + cfg.ldv.t_offset_s;
        if t + lat > t_end {
            break;
        }
        let f = &cfg.ldv_faults;
        let in_dropout = f.dropout_every_s > 0.0
            && t > f.first_dropout_s
            && (t - f.first_dropout_s) % f.dropout_every_s < f.dropout_len_s;
        if t - win > 0.0 && !in_dropout {
            // The forward speed of O_m over the window (Simpson, 4 intervals).
            let v_om = if win > 0.0 {
                const W: [f64; 5] = [1.0, 4.0, 2.0, 4.0, 1.0];
                (0..5).fold(Vec3::zeros(), |acc, i| {
                    let ti = t - win + win * i as f64 / 4.0;
                    acc + truth::v_om_m(&motion, &mount, ti, &truth_near(ti).pos_g) * (W[i] / 12.0)
                })
            } else {
                truth::v_om_m(&motion, &mount, t, &truth_near(t).pos_g)
            };
            let true_speed = (1.0 + cfg.ldv.dk) * v_om[1];
            let noise: f64 = StandardNormal.sample(&mut rng_l);
            let mut reading = true_speed + noise * cfg.ldv.noise_frac * v_om[1].abs();
            let u: f64 = rand::Rng::gen(&mut rng_l);
            if u < f.outlier_prob && v_om[1].abs() > 0.5 {
                let sign = if rand::Rng::gen::<bool>(&mut rng_l) {
                    1.0
                } else {
                    -1.0
                };
                reading += sign * f.outlier_mps;
            }
            ldv.push(LdvReading {
                t_s: t + lat,
                speed_mps: reading,
            });
        }
        j += 1;
    }

    // Reference fixes of O_b on the IMU grid.
    let mut rng_r = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x5245_4600);
    let every = ((cfg.imu_rate_hz / cfg.reference.rate_hz).round() as usize).max(1);
    let reference = truth_v
        .iter()
        .step_by(every)
        .map(|tr| {
            let mut g = || -> f64 { StandardNormal.sample(&mut rng_r) };
            let d = Vec3::new(
                g() * cfg.reference.sigma_h_m,
                g() * cfg.reference.sigma_h_m,
                g() * cfg.reference.sigma_v_m,
            );
            RefFix {
                t_s: tr.t_s,
                pos: earth::offset_to_geodetic(&tr.pos_b, &d),
            }
        })
        .collect();

    Recording {
        config: *cfg,
        imu,
        truth: truth_v,
        ldv,
        reference,
    }
}
