//! A family of realistic cars: how a real car's body and rear axle depart
//! from the NHC at the carrier centre, `docs/simulator.md` (T.11)-(T.16).
//!
//! Lagged rear-axle slip, body roll about a roll axis below O_g and pitch
//! about a pitch centre off O_g with second-order suspension dynamics, road
//! camber about the ground line, heave and lateral road noise. The lagged
//! and noisy parts are integrated once per drive onto the IMU grid
//! ([`Response`]) and read back by quintic Hermite interpolation, so every
//! channel is C2 in time and the rigid-body truth of [`crate::truth`] stays
//! exact for whatever motion the table defines.
use crate::profile::{Kin, Profile};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Departures of a real car from the NHC at O_g (all zero = the ideal car).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleDynamics {
    /// Rear-axle slip angle per lateral acceleration, rad per m/s^2: lateral
    /// velocity at O_g = v * beta, outward in a turn (T.11).
    pub slip_rad_per_mps2: f64,
    /// First-order lag of the slip angle behind `k a_lat`, s (0 = none;
    /// unused when `slip_relax_m` is set).
    pub slip_lag_s: f64,
    /// Relaxation length of the slip, m (T.12a): when non-zero the lag is
    /// `slip_relax_m / v` instead of `slip_lag_s`, shorter the faster the car
    /// (a tyre's lateral force builds up over a distance rolled, not a time).
    pub slip_relax_m: f64,
    /// Body pitch against the road per forward acceleration, rad per m/s^2
    /// (nose up when accelerating).
    pub pitch_rad_per_mps2: f64,
    /// Pitch mode natural frequency, Hz (0 = the pitch follows `a_fwd` at once).
    pub pitch_freq_hz: f64,
    /// Pitch mode damping ratio.
    pub pitch_damping: f64,
    /// Pitch centre ahead of O_g, m.
    pub pitch_centre_fwd_m: f64,
    /// Pitch centre below O_g, m.
    pub pitch_centre_below_m: f64,
    /// Body roll per lateral acceleration, rad per m/s^2 (outward).
    pub roll_rad_per_mps2: f64,
    /// Roll mode natural frequency, Hz (0 = the roll follows `a_lat` at once).
    pub roll_freq_hz: f64,
    /// Roll mode damping ratio.
    pub roll_damping: f64,
    /// Roll axis below O_g, m.
    pub roll_axis_below_m: f64,
    /// Roll axis to the right of O_g, m (suspension asymmetry, load).
    pub roll_axis_right_m: f64,
    /// Deterministic heave (one sine) amplitude while moving, m.
    pub heave_amp_m: f64,
    /// Its frequency, Hz.
    pub heave_freq_hz: f64,
    /// Road roughness and camber (random, speed-dependent).
    pub road: RoadNoise,
}

/// Road-induced motion, each a sum of sines with random frequencies in its
/// band and random phases, faded in with speed by `v / (v + 5 m/s)` (T.14).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RoadNoise {
    /// Vertical velocity of O_g from heave (rms, m/s), band 1-2 Hz.
    pub heave_rms_mps: f64,
    /// Lateral velocity of O_g from tyre compliance (rms, m/s), band 0.5-3 Hz.
    pub lateral_rms_mps: f64,
    /// Body roll from the road about the roll axis (rms, rad), band 1-2 Hz.
    pub roll_rms_rad: f64,
    /// Body pitch from the road about the pitch centre (rms, rad), band 1-2 Hz.
    pub pitch_rms_rad: f64,
    /// Road camber changes (rms, rad), band 0.03-0.3 Hz, about the ground line.
    pub camber_rms_rad: f64,
    /// Ground line below O_g, m.
    pub ground_below_m: f64,
    /// Seed of the sines.
    pub seed: u64,
}

/// Uniform draw in `[lo, hi]`.
fn uni(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.gen::<f64>()
}

impl VehicleDynamics {
    /// Whether this car obeys the NHC at O_g exactly.
    pub fn is_ideal(&self) -> bool {
        *self == Self::default()
    }

    /// Whether the slip angle lags `k a_lat` (T.12), (T.12a).
    pub fn slip_lagged(&self) -> bool {
        self.slip_relax_m > 0.0 || self.slip_lag_s > 0.0
    }

    /// The slip lag's inverse `1/tau` at speed `v_mps` and its time
    /// derivative at forward acceleration `a_mps2`, 1/s and 1/s^2, (T.12a):
    /// `slip_relax_m > 0`: `v_e / L` with `v_e = sqrt(v^2 + V0^2)`, `V0` 1 m/s
    /// (smooth at rest, where the car does not turn); otherwise
    /// `1 / slip_lag_s`, constant.
    pub fn slip_rate(&self, v_mps: f64, a_mps2: f64) -> (f64, f64) {
        const V0_MPS: f64 = 1.0;
        if self.slip_relax_m > 0.0 {
            let ve = (v_mps * v_mps + V0_MPS * V0_MPS).sqrt();
            (
                ve / self.slip_relax_m,
                v_mps * a_mps2 / (ve * self.slip_relax_m),
            )
        } else {
            (1.0 / self.slip_lag_s.max(1e-9), 0.0)
        }
    }

    /// A realistic passenger car, every parameter drawn per seed from the
    /// ranges of `docs/simulator.md` ("The family of cars").
    pub fn realistic(seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x4341_5253);
        let deg = |x: f64| x.to_radians();
        Self {
            slip_rad_per_mps2: deg(uni(&mut r, 0.1, 0.5)),
            slip_lag_s: uni(&mut r, 0.05, 0.5),
            pitch_rad_per_mps2: deg(uni(&mut r, 0.1, 0.4)),
            pitch_freq_hz: uni(&mut r, 1.0, 2.0),
            pitch_damping: uni(&mut r, 0.3, 0.6),
            pitch_centre_fwd_m: uni(&mut r, 0.3, 2.0),
            pitch_centre_below_m: uni(&mut r, 0.0, 0.4),
            roll_rad_per_mps2: deg(uni(&mut r, 0.3, 0.8)),
            roll_freq_hz: uni(&mut r, 1.0, 2.0),
            roll_damping: uni(&mut r, 0.3, 0.6),
            roll_axis_below_m: uni(&mut r, 0.1, 0.5),
            roll_axis_right_m: uni(&mut r, -0.052, 0.052),
            heave_amp_m: 0.0,
            heave_freq_hz: 0.0,
            road: RoadNoise {
                heave_rms_mps: uni(&mut r, 0.005, 0.02),
                lateral_rms_mps: uni(&mut r, 0.002, 0.01),
                roll_rms_rad: deg(uni(&mut r, 0.02, 0.1)),
                pitch_rms_rad: deg(uni(&mut r, 0.02, 0.1)),
                camber_rms_rad: deg(uni(&mut r, 0.1, 0.5)),
                ground_below_m: uni(&mut r, 0.25, 0.4),
                seed: r.gen(),
            },
            slip_relax_m: 0.0,
        }
    }

    /// [`Self::realistic`] whose slip lags over a distance rolled (T.12a),
    /// its relaxation length drawn per seed; every other parameter is the
    /// fixed-lag car's of the same seed.
    pub fn relaxing(seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x5245_4c58);
        Self {
            slip_relax_m: uni(&mut r, 0.3, 1.5),
            ..Self::realistic(seed)
        }
    }

    /// The parameters as (name, value in the unit its name gives) pairs, for
    /// truth files and reports.
    pub fn describe(&self) -> Vec<(&'static str, f64)> {
        let d = |x: f64| x.to_degrees();
        vec![
            ("slip_deg_per_mps2", d(self.slip_rad_per_mps2)),
            ("slip_lag_s", self.slip_lag_s),
            ("slip_relax_m", self.slip_relax_m),
            ("pitch_deg_per_mps2", d(self.pitch_rad_per_mps2)),
            ("pitch_freq_hz", self.pitch_freq_hz),
            ("pitch_damping", self.pitch_damping),
            ("pitch_centre_fwd_m", self.pitch_centre_fwd_m),
            ("pitch_centre_below_m", self.pitch_centre_below_m),
            ("roll_deg_per_mps2", d(self.roll_rad_per_mps2)),
            ("roll_freq_hz", self.roll_freq_hz),
            ("roll_damping", self.roll_damping),
            ("roll_axis_below_m", self.roll_axis_below_m),
            ("roll_axis_right_m", self.roll_axis_right_m),
            ("heave_amp_m", self.heave_amp_m),
            ("heave_freq_hz", self.heave_freq_hz),
            ("road_heave_rms_mps", self.road.heave_rms_mps),
            ("road_lateral_rms_mps", self.road.lateral_rms_mps),
            ("road_roll_rms_deg", d(self.road.roll_rms_rad)),
            ("road_pitch_rms_deg", d(self.road.pitch_rms_rad)),
            ("road_camber_rms_deg", d(self.road.camber_rms_rad)),
            ("ground_below_m", self.road.ground_below_m),
        ]
    }
}

/// A channel's value and its first and second time derivatives.
pub type Jet = [f64; 3];

/// Channels of the response table.
pub const SLIP: usize = 0;
/// Body roll against the road about the roll axis (dynamic + road), rad.
pub const ROLL: usize = 1;
/// Body pitch against the road about the pitch centre, rad.
pub const PITCH: usize = 2;
/// Road camber about the ground line, rad.
pub const CAMBER: usize = 3;
/// Heave: vertical displacement of O_g, m.
pub const HEAVE: usize = 4;
/// Lateral displacement of O_g from road noise, m.
pub const LATERAL: usize = 5;
/// Number of channels.
pub const N_CH: usize = 6;

/// A sum of sines `sum a sin(w t + p)`.
#[derive(Debug, Clone)]
struct Sines(Vec<(f64, f64, f64)>);

impl Sines {
    /// `n` sines with frequencies uniform in `[f_lo, f_hi]` Hz and total rms
    /// `rms` of the value (`of_rate`: of the first derivative instead).
    fn new(r: &mut ChaCha8Rng, n: usize, band: (f64, f64), rms: f64, of_rate: bool) -> Self {
        Sines(
            (0..n)
                .map(|_| {
                    let w = std::f64::consts::TAU * uni(r, band.0, band.1);
                    let a = rms * (2.0 / n as f64).sqrt() / if of_rate { w } else { 1.0 };
                    (a, w, uni(r, 0.0, std::f64::consts::TAU))
                })
                .collect(),
        )
    }

    fn jet(&self, t: f64) -> Jet {
        self.0.iter().fold([0.0; 3], |j, &(a, w, p)| {
            let (s, c) = (w * t + p).sin_cos();
            [j[0] + a * s, j[1] + a * w * c, j[2] - a * w * w * s]
        })
    }
}

/// Speed fade of the road noise `s(v) = v / (v + c)` with its time
/// derivatives from the profile's speed, acceleration and jerk.
fn fade(k: &Kin) -> Jet {
    const C: f64 = 5.0;
    let (v, a, j) = (k.speed_mps.max(0.0), k.accel_mps2, k.jerk_mps3);
    let d1 = C / (v + C).powi(2);
    let d2 = -2.0 * C / (v + C).powi(3);
    [v / (v + C), d1 * a, d2 * a * a + d1 * j]
}

/// `f * g` of two jets.
fn mul(f: &Jet, g: &Jet) -> Jet {
    [
        f[0] * g[0],
        f[1] * g[0] + f[0] * g[1],
        f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
    ]
}

/// The car's response to one drive on the IMU grid, eq. (T.12)-(T.14).
#[derive(Debug, Clone)]
pub struct Response {
    dt: f64,
    /// `nodes[k][ch]` = jet of channel `ch` at `t = k dt`.
    nodes: Vec<[Jet; N_CH]>,
}

impl Response {
    /// Integrate the car's lagged responses over `profile` (RK4, 8 steps per
    /// node) and sample the road noise; empty for the ideal car.
    pub fn new(profile: &Profile, d: &VehicleDynamics, dt: f64) -> Self {
        if d.is_ideal() {
            return Self {
                dt,
                nodes: Vec::new(),
            };
        }
        let n = (profile.duration_s() / dt).ceil() as usize + 2;
        let mut r = ChaCha8Rng::seed_from_u64(d.road.seed);
        let rn = &d.road;
        let noise = [
            Sines::new(&mut r, 6, (1.0, 2.0), rn.roll_rms_rad, false),
            Sines::new(&mut r, 6, (1.0, 2.0), rn.pitch_rms_rad, false),
            Sines::new(&mut r, 6, (0.03, 0.3), rn.camber_rms_rad, false),
            Sines::new(&mut r, 6, (1.0, 2.0), rn.heave_rms_mps, true),
            Sines::new(&mut r, 6, (0.5, 3.0), rn.lateral_rms_mps, true),
        ];
        let mut x = [0.0f64; 5]; // beta, roll, roll', pitch, pitch'
        let mut nodes = Vec::with_capacity(n);
        let sub = 8;
        let h = dt / sub as f64;
        for k in 0..n {
            let t = k as f64 * dt;
            nodes.push(Self::jets(profile, d, &noise, t, &x));
            for i in 0..sub {
                x = rk4(profile, d, t + i as f64 * h, h, &x);
            }
        }
        Self { dt, nodes }
    }

    /// All channels at a node from the ODE state `x`.
    fn jets(
        profile: &Profile,
        d: &VehicleDynamics,
        noise: &[Sines; 5],
        t: f64,
        x: &[f64; 5],
    ) -> [Jet; N_CH] {
        let k = profile.eval(t);
        let (u, du) = inputs(&k);
        let dx = ode(d, &u, k.speed_mps, x);
        let s = fade(&k);
        let nz = |i: usize| mul(&s, &noise[i].jet(t));
        // Slip: beta, beta', beta'' (T.12); static when there is no lag.
        let slip = if d.slip_lagged() {
            let (rate, rate_dot) = d.slip_rate(k.speed_mps, k.accel_mps2);
            let e = d.slip_rad_per_mps2 * u[0] - x[0];
            [
                x[0],
                dx[0],
                rate_dot * e + rate * (d.slip_rad_per_mps2 * du[0] - dx[0]),
            ]
        } else {
            [d.slip_rad_per_mps2 * u[0], d.slip_rad_per_mps2 * du[0], 0.0]
        };
        let second = |g: f64, f_hz: f64, xi: usize, ui: usize| -> Jet {
            if f_hz > 0.0 {
                [x[xi], x[xi + 1], dx[xi + 1]]
            } else {
                [g * u[ui], g * du[ui], 0.0]
            }
        };
        let roll = second(d.roll_rad_per_mps2, d.roll_freq_hz, 1, 0);
        let pitch = second(d.pitch_rad_per_mps2, d.pitch_freq_hz, 3, 1);
        let add = |a: Jet, b: Jet| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        [
            slip,
            add(roll, nz(0)),
            add(pitch, nz(1)),
            nz(2),
            nz(3),
            nz(4),
        ]
    }

    /// Channel values and first derivatives at `t` (quintic Hermite, C2).
    pub fn eval(&self, t: f64) -> [(f64, f64); N_CH] {
        if self.nodes.is_empty() {
            return [(0.0, 0.0); N_CH];
        }
        let last = self.nodes.len() - 2;
        let u = (t / self.dt).max(0.0);
        let k = (u.floor() as usize).min(last);
        let s = (u - k as f64).clamp(0.0, 1.0);
        let h = self.dt;
        let (a, b) = (&self.nodes[k], &self.nodes[k + 1]);
        let (s2, s3) = (s * s, s * s * s);
        let (s4, s5) = (s3 * s, s3 * s2);
        let v = [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * (s3 - 2.0 * s4 + s5),
        ];
        let d = [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
        ];
        std::array::from_fn(|c| {
            let (p, q) = (&a[c], &b[c]);
            let w = [p[0], h * p[1], h * h * p[2], q[0], h * q[1], h * h * q[2]];
            let val: f64 = (0..6).map(|i| v[i] * w[i]).sum();
            let der: f64 = (0..6).map(|i| d[i] * w[i]).sum::<f64>() / h;
            (val, der)
        })
    }
}

/// Lateral and forward acceleration of the road frame and their rates:
/// `a_lat = v yaw'`, `a_fwd = v'`.
fn inputs(k: &Kin) -> ([f64; 2], [f64; 2]) {
    let (v, a, j) = (k.speed_mps, k.accel_mps2, k.jerk_mps3);
    let (yr, ya) = (k.euler_rate.yaw, k.euler_acc.yaw);
    ([v * yr, a], [a * yr + v * ya, j])
}

/// Right-hand side of the lagged responses (T.12)-(T.13):
/// `beta' = (k a_lat - beta)/tau`, `x'' = w^2 (g u - x) - 2 zeta w x'`.
fn ode(d: &VehicleDynamics, u: &[f64; 2], v_mps: f64, x: &[f64; 5]) -> [f64; 5] {
    let rate = d.slip_rate(v_mps, 0.0).0;
    let so = |g: f64, f: f64, z: f64, u: f64, p: f64, pd: f64| {
        let w = std::f64::consts::TAU * f;
        w * w * (g * u - p) - 2.0 * z * w * pd
    };
    [
        (d.slip_rad_per_mps2 * u[0] - x[0]) * rate,
        x[2],
        so(
            d.roll_rad_per_mps2,
            d.roll_freq_hz,
            d.roll_damping,
            u[0],
            x[1],
            x[2],
        ),
        x[4],
        so(
            d.pitch_rad_per_mps2,
            d.pitch_freq_hz,
            d.pitch_damping,
            u[1],
            x[3],
            x[4],
        ),
    ]
}

fn rk4(profile: &Profile, d: &VehicleDynamics, t: f64, h: f64, x: &[f64; 5]) -> [f64; 5] {
    let f = |tt: f64, xx: &[f64; 5]| {
        let k = profile.eval(tt);
        ode(d, &inputs(&k).0, k.speed_mps, xx)
    };
    let ax = |a: &[f64; 5], b: &[f64; 5], s: f64| -> [f64; 5] {
        std::array::from_fn(|i| a[i] + s * b[i])
    };
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &ax(x, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &ax(x, &k2, 0.5 * h));
    let k4 = f(t + h, &ax(x, &k3, h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::ProfileBuilder;

    fn drive() -> Profile {
        ProfileBuilder::new(0.0)
            .stand(5.0)
            .accelerate(10.0, 10.0)
            .turn(8.0, 90.0)
            .cruise(5.0)
            .accelerate(5.0, -10.0)
            .stand(5.0)
            .build()
    }

    #[test]
    fn interpolant_derivative_matches_finite_differences_and_is_continuous() {
        let p = drive();
        let r = Response::new(&p, &VehicleDynamics::realistic(3), 0.005);
        for &t in &[7.3, 16.0012, 18.5, 22.2, 30.0] {
            let h = 1e-6;
            let (a, b, c) = (r.eval(t - h), r.eval(t + h), r.eval(t));
            for ch in 0..N_CH {
                let fd = (b[ch].0 - a[ch].0) / (2.0 * h);
                assert!(
                    (fd - c[ch].1).abs() < 1e-6 * (1.0 + c[ch].1.abs()),
                    "ch {ch} t {t}"
                );
            }
        }
        // At a node the interpolant takes the node's value.
        let k = 3100;
        let at = r.eval(k as f64 * 0.005);
        for (got, node) in at.iter().zip(&r.nodes[k]) {
            assert!((got.0 - node[0]).abs() < 1e-15);
            assert!((got.1 - node[1]).abs() < 1e-12);
        }
    }

    /// (T.12a): a slip that lags over a distance rolled has the time
    /// constant `L / v` at speed `v`; the integrated response equals a
    /// first-order lag of that time constant, integrated here on its own
    /// (fine Euler steps on the profile's `a_lat`), and its rate is the
    /// interpolant's derivative.
    #[test]
    fn a_relaxation_length_lags_the_slip_by_l_over_v() {
        let p = ProfileBuilder::new(0.0)
            .stand(2.0)
            .accelerate(6.0, 12.0)
            .cruise(2.0)
            .turn(6.0, 90.0)
            .cruise(3.0)
            .build();
        let mut d = VehicleDynamics::realistic(5);
        d.road = RoadNoise::default();
        d.slip_relax_m = 1.2;
        d.slip_lag_s = 0.05; // ignored when the relaxation length is set
        let r = Response::new(&p, &d, 0.005);
        let h = 1e-4;
        let (mut x, mut t) = (0.0, 0.0);
        let mut worst: f64 = 0.0;
        let mut peak: f64 = 0.0;
        while t < p.duration_s() - 0.1 {
            let k = p.eval(t);
            let tau = 1.2 / k.speed_mps.hypot(1.0);
            x += h * (d.slip_rad_per_mps2 * k.speed_mps * k.euler_rate.yaw - x) / tau;
            t += h;
            let e = r.eval(t)[SLIP].0;
            worst = worst.max((e - x).abs());
            peak = peak.max(x.abs());
        }
        assert!(peak > 1e-3, "the turn slips: {peak}");
        assert!(worst < 2e-3 * peak, "worst {worst} of {peak}");
        // At 12 m/s the lag is 0.1 s (the fixed lag's 0.05 s would miss the
        // reference above by some 3 % of the peak).
        let v = 12.0f64;
        assert!((d.slip_rate(v, 0.0).0 - v.hypot(1.0) / 1.2).abs() < 1e-12);
        for &t in &[11.0, 12.5, 14.0] {
            let (a, b, c) = (r.eval(t - 1e-6), r.eval(t + 1e-6), r.eval(t));
            let fd = (b[SLIP].0 - a[SLIP].0) / 2e-6;
            assert!((fd - c[SLIP].1).abs() < 1e-6 * (1.0 + c[SLIP].1.abs()));
        }
    }

    #[test]
    fn responses_follow_their_steady_state_and_rest_is_quiet() {
        let p = ProfileBuilder::new(0.0)
            .stand(5.0)
            .accelerate(10.0, 10.0)
            .turn(40.0, 360.0)
            .build();
        let mut d = VehicleDynamics::realistic(5);
        d.road = RoadNoise::default();
        let r = Response::new(&p, &d, 0.005);
        // Mid-turn the yaw rate is near its peak and changes slowly: slip and
        // roll are close to k a_lat (lag and mode long settled).
        let t = 35.0;
        let k = p.eval(t);
        let a_lat = k.speed_mps * k.euler_rate.yaw;
        let e = r.eval(t);
        assert!((e[SLIP].0 / (d.slip_rad_per_mps2 * a_lat) - 1.0).abs() < 0.02);
        assert!((e[ROLL].0 / (d.roll_rad_per_mps2 * a_lat) - 1.0).abs() < 0.02);
        let rest = r.eval(2.0);
        assert!(rest.iter().all(|c| c.0 == 0.0 && c.1 == 0.0));
    }
}
