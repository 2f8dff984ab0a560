//! Initial alignment on a static vehicle: analytic coarse alignment from
//! gravity and Earth rate (A.1), then a fine-alignment Kalman filter on the
//! 15-state error model with zero-velocity measurements (A.2)-(A.4).
use crate::earth;
use crate::error::NavError;
use crate::error_model::{self, ImuNoise, Mat15};
use crate::idx::{self, at};
use crate::kf::Kf;
use crate::mech::Strapdown;
use crate::small_rotation::quat_exp;
use crate::types::{Geodetic, ImuIncrement, Mat3, NavState, Vec3};
use nalgebra::{SMatrix, SVector, UnitQuaternion};

/// Accumulates the mean specific force and angular rate of a static period.
#[derive(Debug, Clone, Default)]
pub struct CoarseAccumulator {
    sum_dtheta_b: Vec3,
    sum_dv_b: Vec3,
    sum_dt_s: f64,
    n: u64,
}

impl CoarseAccumulator {
    /// Add one static epoch.
    pub fn push(&mut self, inc: &ImuIncrement) {
        self.sum_dtheta_b += inc.d_theta_b;
        self.sum_dv_b += inc.d_v_b;
        self.sum_dt_s += inc.dt_s;
        self.n += 1;
    }

    /// Accumulated duration, s.
    pub fn duration_s(&self) -> f64 {
        self.sum_dt_s
    }

    /// Analytic alignment, eq. (A.1): TRIAD on gravity (primary) and Earth
    /// rate (secondary), `c_nb = [u1 u2 u3]_n [u1 u2 u3]_b^T` with
    /// `u1 = f/|f|`, `u2 = (f x w)/|f x w|`, `u3 = u1 x u2`.
    pub fn solve(&self, pos: &Geodetic) -> Result<Mat3, NavError> {
        if self.n < 2 || self.sum_dt_s <= 0.0 {
            return Err(NavError::Alignment("no static data accumulated"));
        }
        let f_b = self.sum_dv_b / self.sum_dt_s;
        let w_b = self.sum_dtheta_b / self.sum_dt_s;
        let f_n = -earth::g_n(pos);
        let w_n = earth::w_ie_n(pos.lat_rad);
        let triad = |f: &Vec3, w: &Vec3| -> Option<Mat3> {
            let u1 = f.try_normalize(1e-9)?;
            let u2 = f.cross(w).try_normalize(1e-15)?;
            let u3 = u1.cross(&u2);
            Some(Mat3::from_columns(&[u1, u2, u3]))
        };
        let tn =
            triad(&f_n, &w_n).ok_or(NavError::Alignment("degenerate Earth geometry (pole?)"))?;
        let tb = triad(&f_b, &w_b).ok_or(NavError::Alignment(
            "specific force or rate degenerate (not static?)",
        ))?;
        Ok(tn * tb.transpose())
    }
}

/// Fine-alignment configuration.
#[derive(Debug, Clone, Copy)]
pub struct FineAlignConfig {
    /// IMU noise model for the process noise.
    pub noise: ImuNoise,
    /// Zero-velocity measurement 1-sigma, m/s.
    pub zupt_sigma_mps: f64,
    /// Apply a zero-velocity update every this many IMU epochs.
    pub zupt_every: u32,
    /// Initial 1-sigma of horizontal attitude error, rad.
    pub sigma_level_rad: f64,
    /// Initial 1-sigma of heading error, rad.
    pub sigma_heading_rad: f64,
    /// Initial 1-sigma of the gyro bias, rad/s.
    pub sigma_gyro_bias: f64,
    /// Initial 1-sigma of the accelerometer bias, m/s^2.
    pub sigma_accel_bias: f64,
}

impl Default for FineAlignConfig {
    fn default() -> Self {
        Self {
            // Biases are random constants over a 15-minute static alignment: a
            // random walk here would let the (unobservable) split between
            // horizontal tilt and horizontal accelerometer bias wander with
            // the noise (measured: up to 10 arcsec of extra level error).
            noise: ImuNoise {
                gyro_bias_rw: 0.0,
                accel_bias_rw: 0.0,
                ..ImuNoise::navigation_grade()
            },
            zupt_sigma_mps: 1e-3,
            zupt_every: 10,
            sigma_level_rad: 0.1f64.to_radians(),
            sigma_heading_rad: 1.0f64.to_radians(),
            // Priors = the IMU's specified bias stability (navigation grade).
            sigma_gyro_bias: 0.03f64.to_radians() / 3600.0,
            sigma_accel_bias: 5e-5 * earth::G0,
        }
    }
}

/// Fine alignment: strapdown from the coarse attitude, 15-state error
/// covariance, ZUPT every `zupt_every` epochs, closed-loop feedback.
#[derive(Debug, Clone)]
pub struct FineAlign {
    sd: Strapdown,
    kf: Kf<{ idx::N_SINS }>,
    qc: Mat15,
    cfg: FineAlignConfig,
    /// Estimated gyro bias (measured = true + bias), rad/s.
    pub bias_g_b: Vec3,
    /// Estimated accelerometer bias, m/s^2.
    pub bias_a_b: Vec3,
    n: u64,
}

impl FineAlign {
    /// Start at rest with the coarse attitude.
    pub fn new(c_nb: &Mat3, pos: Geodetic, t_s: f64, cfg: FineAlignConfig) -> Self {
        let state = NavState {
            t_s,
            q_nb: UnitQuaternion::from_matrix(c_nb),
            v_n: Vec3::zeros(),
            pos,
        };
        let mut p0 = Mat15::zeros();
        let r = earth::radii(pos.lat_rad);
        let diag: [(usize, f64); 15] = [
            (at(idx::PHI), cfg.sigma_level_rad),
            (at(idx::PHI) + 1, cfg.sigma_level_rad),
            (at(idx::PHI) + 2, cfg.sigma_heading_rad),
            (at(idx::VEL), 0.01),
            (at(idx::VEL) + 1, 0.01),
            (at(idx::VEL) + 2, 0.01),
            (at(idx::POS), 0.1 / r.rm),
            (at(idx::POS) + 1, 0.1 / (r.rn * pos.lat_rad.cos())),
            (at(idx::POS) + 2, 0.1),
            (at(idx::BG), cfg.sigma_gyro_bias),
            (at(idx::BG) + 1, cfg.sigma_gyro_bias),
            (at(idx::BG) + 2, cfg.sigma_gyro_bias),
            (at(idx::BA), cfg.sigma_accel_bias),
            (at(idx::BA) + 1, cfg.sigma_accel_bias),
            (at(idx::BA) + 2, cfg.sigma_accel_bias),
        ];
        for (i, s) in diag {
            p0[(i, i)] = s * s;
        }
        Self {
            sd: Strapdown::new(state),
            kf: Kf::new(p0),
            qc: error_model::q_continuous(&cfg.noise),
            cfg,
            bias_g_b: Vec3::zeros(),
            bias_a_b: Vec3::zeros(),
            n: 0,
        }
    }

    /// One static IMU epoch (raw increments; biases are removed here).
    pub fn push(&mut self, raw: &ImuIncrement) {
        let inc = correct(raw, &self.bias_g_b, &self.bias_a_b);
        let s0 = *self.sd.state();
        self.sd.update(&inc);
        // eq. (A.2): propagate the covariance with F at the interval start.
        let f_n = s0.c_nb() * inc.d_v_b / inc.dt_s;
        let f = error_model::f_matrix(&s0.c_nb(), &s0.v_n, &s0.pos, &f_n);
        let (phi, qd) = error_model::discretise(&f, &self.qc, inc.dt_s);
        self.kf.predict(&phi, &qd);
        self.n += 1;
        if self.n.is_multiple_of(u64::from(self.cfg.zupt_every.max(1))) {
            self.zupt();
        }
    }

    /// eq. (A.3): z = v_n - 0 = dv + noise, H = [0 I 0 0 0].
    fn zupt(&mut self) {
        let z: SVector<f64, 3> = self.sd.state().v_n;
        let mut h = SMatrix::<f64, 3, { idx::N_SINS }>::zeros();
        h.fixed_view_mut::<3, 3>(0, at(idx::VEL))
            .copy_from(&Mat3::identity());
        let r = Mat3::identity() * self.cfg.zupt_sigma_mps.powi(2);
        if let Some(out) = self.kf.update(&z, &h, &r) {
            let s = feedback(self.sd.state(), &out.dx.fixed_rows::<15>(0).into_owned());
            self.sd.set_state(s);
            self.bias_g_b += out.dx.fixed_rows::<3>(at(idx::BG));
            self.bias_a_b += out.dx.fixed_rows::<3>(at(idx::BA));
        }
    }

    /// Current navigation state.
    pub fn state(&self) -> &NavState {
        self.sd.state()
    }

    /// Current error covariance.
    pub fn covariance(&self) -> &Mat15 {
        &self.kf.p
    }

    /// The strapdown integrator (to continue navigating from the aligned state).
    pub fn into_parts(self) -> (Strapdown, Mat15, Vec3, Vec3) {
        (self.sd, self.kf.p, self.bias_g_b, self.bias_a_b)
    }
}

/// Remove estimated sensor biases from raw increments.
#[inline]
pub fn correct(raw: &ImuIncrement, bias_g_b: &Vec3, bias_a_b: &Vec3) -> ImuIncrement {
    ImuIncrement {
        d_theta_b: raw.d_theta_b - bias_g_b * raw.dt_s,
        d_v_b: raw.d_v_b - bias_a_b * raw.dt_s,
        ..*raw
    }
}

/// Closed-loop feedback of the SINS part of an error estimate, eq. (A.4):
/// `c_nb <- exp([phi x]) c_nb`, `v <- v - dv`, `p <- p - dp`.
pub fn feedback(s: &NavState, dx15: &SVector<f64, { idx::N_SINS }>) -> NavState {
    let phi: Vec3 = dx15.fixed_rows::<3>(at(idx::PHI)).into_owned();
    let dv: Vec3 = dx15.fixed_rows::<3>(at(idx::VEL)).into_owned();
    let dp: Vec3 = dx15.fixed_rows::<3>(at(idx::POS)).into_owned();
    // exp([phi x]) c_nb as a quaternion product (no matrix-to-quaternion
    // conversion, which is iterative in nalgebra).
    NavState {
        t_s: s.t_s,
        q_nb: quat_exp(&phi) * s.q_nb,
        v_n: s.v_n - dv,
        pos: Geodetic::from_vec(&(s.pos.as_vec() - dp)),
    }
}
