//! The response of a car of [`crate::car`] to one drive, eq. (T.12)-(T.16)
//! of `docs/simulator.md`: its lagged slip, roll and pitch integrated by RK4
//! onto the IMU grid with the road noise, each channel with its first and
//! second derivatives, read back by quintic Hermite interpolation (C2 in
//! time, so the rigid-body truth of [`crate::truth`] stays exact).
use crate::car::{uni, VehicleDynamics};
use crate::profile::{Kin, Profile};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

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
    use crate::car::RoadNoise;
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
