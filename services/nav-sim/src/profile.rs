//! Vehicle motion profiles built from segments (static, accelerate, cruise,
//! turn, U-turn, hill), each a smooth function of time so that rates and
//! angular accelerations are continuous: changes follow
//! `S'(tau) = (8/3) sin^4(pi tau) / T` and bumps `B(tau) = sin^4(pi tau)`,
//! whose first three derivatives vanish at both ends.
//! The profile gives the Euler angles of the vehicle frame m relative to n at
//! the carrier centre O_g, their first and second derivatives, and the
//! velocity of O_g in m axes (NHC: `[0, v, 0]`).
use nav_core::rotation::Euler;
use nav_core::Vec3;
use std::f64::consts::PI;

/// One piece of a drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// What it is (for reports).
    pub label: &'static str,
    /// Duration, s (a multiple of the IMU interval keeps boundaries on the grid).
    pub duration_s: f64,
    /// Speed change over the segment, m/s.
    pub d_speed_mps: f64,
    /// Yaw change over the segment, rad (CCW positive: left turn).
    pub d_yaw_rad: f64,
    /// Peak pitch of a hill bump, rad (nose up positive).
    pub pitch_peak_rad: f64,
    /// Peak body roll, rad (right side down positive).
    pub roll_peak_rad: f64,
}

/// Kinematics of the vehicle at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub struct Kin {
    /// Attitude of m relative to n.
    pub euler: Euler,
    /// d/dt of (roll, pitch, yaw), rad/s.
    pub euler_rate: Euler,
    /// d2/dt2 of (roll, pitch, yaw), rad/s^2.
    pub euler_acc: Euler,
    /// Forward speed of O_g, m/s.
    pub speed_mps: f64,
    /// d/dt of the speed, m/s^2.
    pub accel_mps2: f64,
    /// d2/dt2 of the speed, m/s^3.
    pub jerk_mps3: f64,
}

#[inline]
fn step(tau: f64, t: f64) -> (f64, f64, f64) {
    let x = PI * tau;
    let (s, c) = x.sin_cos();
    let v = tau - 2.0 / (3.0 * PI) * (2.0 * x).sin() + 1.0 / (12.0 * PI) * (4.0 * x).sin();
    let d = 8.0 / 3.0 * s.powi(4) / t;
    let dd = 32.0 * PI / 3.0 * s.powi(3) * c / (t * t);
    (v, d, dd)
}

#[inline]
fn bump(tau: f64, t: f64) -> (f64, f64, f64) {
    let x = PI * tau;
    let (s, c) = x.sin_cos();
    (
        s.powi(4),
        4.0 * PI * s.powi(3) * c / t,
        4.0 * PI * PI * (3.0 * s * s * c * c - s.powi(4)) / (t * t),
    )
}

/// A drive: an ordered list of segments from a start yaw and speed.
#[derive(Debug, Clone)]
pub struct Profile {
    segs: Vec<Segment>,
    starts: Vec<f64>,
    speed_before: Vec<f64>,
    yaw_before: Vec<f64>,
}

impl Profile {
    /// Total duration, s.
    pub fn duration_s(&self) -> f64 {
        self.starts.last().copied().unwrap_or(0.0) + self.segs.last().map_or(0.0, |s| s.duration_s)
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segs
    }

    /// Kinematics at time `t` (s from the start; clamped to the profile).
    pub fn eval(&self, t: f64) -> Kin {
        let i = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        let seg = &self.segs[i];
        let tau = ((t - self.starts[i]) / seg.duration_s).clamp(0.0, 1.0);
        let (sv, sd, sdd) = step(tau, seg.duration_s);
        let (bv, bd, bdd) = bump(tau, seg.duration_s);
        Kin {
            euler: Euler {
                roll: seg.roll_peak_rad * bv,
                pitch: seg.pitch_peak_rad * bv,
                yaw: self.yaw_before[i] + seg.d_yaw_rad * sv,
            },
            euler_rate: Euler {
                roll: seg.roll_peak_rad * bd,
                pitch: seg.pitch_peak_rad * bd,
                yaw: seg.d_yaw_rad * sd,
            },
            euler_acc: Euler {
                roll: seg.roll_peak_rad * bdd,
                pitch: seg.pitch_peak_rad * bdd,
                yaw: seg.d_yaw_rad * sdd,
            },
            speed_mps: self.speed_before[i] + seg.d_speed_mps * sv,
            accel_mps2: seg.d_speed_mps * sd,
            jerk_mps3: seg.d_speed_mps * sdd,
        }
    }

    /// Angular rate of m relative to n in m axes from the Euler rates:
    /// `w_nm_m = Ry^T Rx^T [0,0,yaw'] + Ry^T [pitch',0,0] + [0,roll',0]`.
    pub fn w_nm_m(k: &Kin) -> Vec3 {
        let ry = nav_core::rotation::rot_y(k.euler.roll);
        let rx = nav_core::rotation::rot_x(k.euler.pitch);
        ry.transpose()
            * (rx.transpose() * Vec3::new(0.0, 0.0, k.euler_rate.yaw)
                + Vec3::new(k.euler_rate.pitch, 0.0, 0.0))
            + Vec3::new(0.0, k.euler_rate.roll, 0.0)
    }
}

/// Builds a profile, tracking speed so that turns get a body roll
/// proportional to their lateral acceleration.
#[derive(Debug, Clone)]
pub struct ProfileBuilder {
    segs: Vec<Segment>,
    speed: f64,
    yaw0: f64,
    /// Body roll per lateral acceleration, rad per m/s^2 (outward roll).
    pub roll_per_lat_accel: f64,
}

impl ProfileBuilder {
    /// Start at rest heading `yaw0_rad`.
    pub fn new(yaw0_rad: f64) -> Self {
        Self {
            segs: Vec::new(),
            speed: 0.0,
            yaw0: yaw0_rad,
            roll_per_lat_accel: 0.4f64.to_radians(),
        }
    }

    fn push(mut self, s: Segment) -> Self {
        assert!(
            s.duration_s > 0.0,
            "segment '{}' needs a positive duration",
            s.label
        );
        self.speed += s.d_speed_mps;
        assert!(
            self.speed >= -1e-12,
            "segment '{}' makes the speed negative",
            s.label
        );
        self.segs.push(s);
        self
    }

    fn plain(label: &'static str, duration_s: f64) -> Segment {
        Segment {
            label,
            duration_s,
            d_speed_mps: 0.0,
            d_yaw_rad: 0.0,
            pitch_peak_rad: 0.0,
            roll_peak_rad: 0.0,
        }
    }

    /// Standing still (speed must be zero).
    pub fn stand(self, duration_s: f64) -> Self {
        assert!(self.speed.abs() < 1e-12, "stand() while moving");
        self.push(Self::plain("static", duration_s))
    }

    /// Straight at constant speed.
    pub fn cruise(self, duration_s: f64) -> Self {
        self.push(Self::plain("cruise", duration_s))
    }

    /// Change speed by `dv` (negative = brake).
    pub fn accelerate(self, duration_s: f64, dv: f64) -> Self {
        self.push(Segment {
            d_speed_mps: dv,
            ..Self::plain(if dv >= 0.0 { "accelerate" } else { "brake" }, duration_s)
        })
    }

    /// Turn by `d_yaw_deg` (positive = left) at constant speed, with body roll.
    pub fn turn(self, duration_s: f64, d_yaw_deg: f64) -> Self {
        let d_yaw = d_yaw_deg.to_radians();
        let yaw_rate_peak = 8.0 / 3.0 * d_yaw / duration_s;
        let roll = self.roll_per_lat_accel * self.speed * yaw_rate_peak;
        let label = if d_yaw_deg.abs() >= 170.0 {
            "u-turn"
        } else {
            "turn"
        };
        self.push(Segment {
            d_yaw_rad: d_yaw,
            roll_peak_rad: roll,
            ..Self::plain(label, duration_s)
        })
    }

    /// A hill: pitch rises to `pitch_deg` and returns to level.
    pub fn hill(self, duration_s: f64, pitch_deg: f64) -> Self {
        self.push(Segment {
            pitch_peak_rad: pitch_deg.to_radians(),
            ..Self::plain("hill", duration_s)
        })
    }

    /// Speed at the end of what has been built, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Duration so far, s.
    pub fn duration_s(&self) -> f64 {
        self.segs.iter().map(|s| s.duration_s).sum()
    }

    /// Finish.
    pub fn build(self) -> Profile {
        let mut starts = Vec::with_capacity(self.segs.len());
        let mut speed_before = Vec::with_capacity(self.segs.len());
        let mut yaw_before = Vec::with_capacity(self.segs.len());
        let (mut t, mut v, mut y) = (0.0, 0.0, self.yaw0);
        for s in &self.segs {
            starts.push(t);
            speed_before.push(v);
            yaw_before.push(y);
            t += s.duration_s;
            v += s.d_speed_mps;
            y += s.d_yaw_rad;
        }
        Profile {
            segs: self.segs,
            starts,
            speed_before,
            yaw_before,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let p = ProfileBuilder::new(0.3)
            .stand(10.0)
            .accelerate(10.0, 10.0)
            .turn(12.0, 90.0)
            .hill(20.0, 3.0)
            .build();
        for &t in &[12.3, 25.1, 27.7, 36.0, 41.2] {
            let h = 1e-5;
            let (a, b, k) = (p.eval(t - h), p.eval(t + h), p.eval(t));
            let fd = |x: f64, y: f64| (y - x) / (2.0 * h);
            assert!((fd(a.euler.yaw, b.euler.yaw) - k.euler_rate.yaw).abs() < 1e-8);
            assert!((fd(a.euler_rate.yaw, b.euler_rate.yaw) - k.euler_acc.yaw).abs() < 1e-7);
            assert!((fd(a.euler.roll, b.euler.roll) - k.euler_rate.roll).abs() < 1e-8);
            assert!((fd(a.euler_rate.pitch, b.euler_rate.pitch) - k.euler_acc.pitch).abs() < 1e-7);
            assert!((fd(a.speed_mps, b.speed_mps) - k.accel_mps2).abs() < 1e-7);
            assert!((fd(a.accel_mps2, b.accel_mps2) - k.jerk_mps3).abs() < 1e-6);
        }
        // Changes are complete at the segment end.
        let end = p.eval(p.duration_s());
        assert!((end.speed_mps - 10.0).abs() < 1e-12);
        assert!((end.euler.yaw - (0.3 + 90f64.to_radians())).abs() < 1e-12);
        assert!(end.euler.pitch.abs() < 1e-12);
    }
}
