//! The 15-state SINS error model in ENU, phi-angle form (PSINS layout):
//! states `[phi, dv, dp, eps, nabla]` (see [`crate::idx`]), continuous F,
//! noise input, and discretisation. Derivation: `docs/error-model.md` (F.1)-(F.9).
use crate::earth::{self, Radii};
use crate::gemm::gemm_acc_sparse_b;
use crate::idx::{self, at};
use crate::lat_trig::LatTrig;
use crate::rotation::skew;
use crate::types::{Geodetic, Mat3, Vec3};
use nalgebra::SMatrix;

/// 15x15 matrix.
pub type Mat15 = SMatrix<f64, { idx::N_SINS }, { idx::N_SINS }>;

/// Continuous-time IMU noise densities and bias random walks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuNoise {
    /// Angle random walk, rad/sqrt(s).
    pub arw: f64,
    /// Velocity random walk, (m/s)/sqrt(s).
    pub vrw: f64,
    /// Gyro bias random walk, (rad/s)/sqrt(s) (0 = random constant).
    pub gyro_bias_rw: f64,
    /// Accelerometer bias random walk, (m/s^2)/sqrt(s) (0 = random constant).
    pub accel_bias_rw: f64,
}

impl ImuNoise {
    /// Navigation-grade defaults: ARW 0.002 deg/sqrt(h), VRW 5 ug/sqrt(Hz),
    /// bias random walks small enough to keep biases near constant over an hour.
    pub fn navigation_grade() -> Self {
        Self {
            arw: 0.002f64.to_radians() / 60.0,
            vrw: 5e-6 * earth::G0,
            gyro_bias_rw: 0.001f64.to_radians() / 3600.0 / 60.0,
            accel_bias_rw: 1e-6 * earth::G0 / 60.0,
        }
    }

    /// With the biases drifting as first-order Gauss-Markov processes of
    /// steady-state sigma `gyro_sigma` (rad/s), `accel_sigma` (m/s^2) and
    /// correlation time `tau_s`, carried as the random walk of the same
    /// spectral density at zero frequency, `q = 2 sigma^2 / tau` (F.7a):
    /// over a drive it grows faster than the process it stands for, never
    /// slower.
    pub fn with_bias_drift(self, gyro_sigma: f64, accel_sigma: f64, tau_s: f64) -> Self {
        let rw = |s: f64| (2.0 * s * s / tau_s).sqrt();
        Self {
            gyro_bias_rw: self.gyro_bias_rw.max(rw(gyro_sigma)),
            accel_bias_rw: self.accel_bias_rw.max(rw(accel_sigma)),
            ..self
        }
    }
}

/// Bias drift of the paper's class of IMU (data sheet, 1 sigma): gyro
/// 0.01 deg/h, accelerometer 20 ug, correlation time 1000 s.
pub const NAV_GRADE_DRIFT: (f64, f64, f64) = (
    0.01 * std::f64::consts::PI / 180.0 / 3600.0,
    20e-6 * earth::G0,
    1000.0,
);

/// The partial derivatives the F blocks are built from, eq. (F.2)-(F.6).
#[derive(Debug, Clone, Copy)]
pub struct EarthPartials {
    /// d w_ie_n / d p  (PSINS Mp1).
    pub dwie_dp: Mat3,
    /// d w_en_n / d v  (PSINS Mav).
    pub dwen_dv: Mat3,
    /// d w_en_n / d p  (PSINS Mp2).
    pub dwen_dp: Mat3,
    /// d g_n / d p.
    pub dg_dp: Mat3,
    /// d pos_rate / d v  (PSINS Mpv).
    pub dprate_dv: Mat3,
    /// d pos_rate / d p  (PSINS Mpp).
    pub dprate_dp: Mat3,
}

/// Eq. (F.2)-(F.6). The latitude derivatives of RM and RN are dropped (their
/// effect is below 1e-3 of the kept terms), as in PSINS.
pub fn earth_partials(pos: &Geodetic, v_n: &Vec3) -> EarthPartials {
    let t = LatTrig::new(pos.lat_rad);
    earth_partials_t(pos, &t, &earth::radii_t(&t), v_n)
}

/// [`earth_partials`] with `t` and `r` the [`LatTrig`] and radii of `pos.lat_rad`.
pub fn earth_partials_t(pos: &Geodetic, t: &LatTrig, r: &Radii, v_n: &Vec3) -> EarthPartials {
    let rmh = r.rm + pos.h_m;
    let rnh = r.rn + pos.h_m;
    let (sl, cl) = (t.sin, t.cos);
    let tl = sl / cl;
    let secl = 1.0 / cl;
    let (ve, vn) = (v_n[0], v_n[1]);
    let w = earth::W_IE;
    let (dg_dl, dg_dh) = earth::gravity_partials_t(t, pos.h_m);
    EarthPartials {
        dwie_dp: Mat3::new(0.0, 0.0, 0.0, -w * sl, 0.0, 0.0, w * cl, 0.0, 0.0),
        dwen_dv: Mat3::new(
            0.0,
            -1.0 / rmh,
            0.0,
            1.0 / rnh,
            0.0,
            0.0,
            tl / rnh,
            0.0,
            0.0,
        ),
        dwen_dp: Mat3::new(
            0.0,
            0.0,
            vn / (rmh * rmh),
            0.0,
            0.0,
            -ve / (rnh * rnh),
            ve * secl * secl / rnh,
            0.0,
            -ve * tl / (rnh * rnh),
        ),
        // g_n = [0, 0, -g(L, h)]
        dg_dp: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -dg_dl, 0.0, -dg_dh),
        dprate_dv: Mat3::new(0.0, 1.0 / rmh, 0.0, secl / rnh, 0.0, 0.0, 0.0, 0.0, 1.0),
        dprate_dp: Mat3::new(
            0.0,
            0.0,
            -vn / (rmh * rmh),
            ve * tl * secl / rnh,
            0.0,
            -ve * secl / (rnh * rnh),
            0.0,
            0.0,
            0.0,
        ),
    }
}

/// Continuous error-dynamics matrix, eq. (F.1):
/// ```text
/// phi'   = -(w_in x) phi + dw_in/dv dv + dw_in/dp dp - C_nb eps
/// dv'    = (f_n x) phi + [(v x) dw_en/dv - ((2 w_ie + w_en) x)] dv
///          + [(v x)(2 dw_ie/dp + dw_en/dp) + dg/dp] dp + C_nb nabla
/// dp'    = dprate/dv dv + dprate/dp dp
/// eps' = nabla' = 0
/// ```
pub fn f_matrix(c_nb: &Mat3, v_n: &Vec3, pos: &Geodetic, f_n: &Vec3) -> Mat15 {
    let mut f = Mat15::zeros();
    f.fixed_rows_mut::<{ idx::N_DYN }>(0)
        .copy_from(&f_top(c_nb, v_n, pos, f_n));
    f
}

/// The top `N_DYN` rows of [`f_matrix`] (PHI, VEL, POS), the only non-zero
/// ones: the bias rows of eq. (F.1) are zero.
pub fn f_top(c_nb: &Mat3, v_n: &Vec3, pos: &Geodetic, f_n: &Vec3) -> Gdyn {
    let t = LatTrig::new(pos.lat_rad);
    f_top_t(c_nb, v_n, pos, (&t, &earth::radii_t(&t)), f_n)
}

/// [`f_top`] with the [`LatTrig`] and radii of `pos.lat_rad` (from
/// [`crate::mech::Strapdown::update`] of the same epoch).
pub fn f_top_t(
    c_nb: &Mat3,
    v_n: &Vec3,
    pos: &Geodetic,
    (t, r): (&LatTrig, &Radii),
    f_n: &Vec3,
) -> Gdyn {
    let w_ie = earth::w_ie_n_t(t);
    let w_en = earth::w_en_n_r(r, pos.h_m, t, v_n);
    let d = earth_partials_t(pos, t, r, v_n);
    let vx = skew(v_n);
    let mut f = Gdyn::zeros();
    let (p, v, q, g, a) = (
        at(idx::PHI),
        at(idx::VEL),
        at(idx::POS),
        at(idx::BG),
        at(idx::BA),
    );
    f.fixed_view_mut::<3, 3>(p, p)
        .copy_from(&(-skew(&(w_ie + w_en))));
    f.fixed_view_mut::<3, 3>(p, v).copy_from(&d.dwen_dv);
    f.fixed_view_mut::<3, 3>(p, q)
        .copy_from(&(d.dwie_dp + d.dwen_dp));
    f.fixed_view_mut::<3, 3>(p, g).copy_from(&(-c_nb));
    f.fixed_view_mut::<3, 3>(v, p).copy_from(&skew(f_n));
    f.fixed_view_mut::<3, 3>(v, v)
        .copy_from(&(vx * d.dwen_dv - skew(&(2.0 * w_ie + w_en))));
    f.fixed_view_mut::<3, 3>(v, q)
        .copy_from(&(vx * (2.0 * d.dwie_dp + d.dwen_dp) + d.dg_dp));
    f.fixed_view_mut::<3, 3>(v, a).copy_from(c_nb);
    f.fixed_view_mut::<3, 3>(q, v).copy_from(&d.dprate_dv);
    f.fixed_view_mut::<3, 3>(q, q).copy_from(&d.dprate_dp);
    f
}

/// Continuous process-noise spectral density mapped into the state, `G Q G^T`,
/// eq. (F.7): gyro white noise enters phi through `-C_nb`, accelerometer
/// white noise enters dv through `C_nb`, bias random walks enter eps and nabla.
/// With isotropic sensor noise `C_nb q I C_nb^T = q I`, so no rotation is needed.
pub fn q_continuous(noise: &ImuNoise) -> Mat15 {
    let mut q = Mat15::zeros();
    let set = |q: &mut Mat15, r: std::ops::Range<usize>, val: f64| {
        for i in r {
            q[(i, i)] = val;
        }
    };
    set(&mut q, idx::PHI, noise.arw * noise.arw);
    set(&mut q, idx::VEL, noise.vrw * noise.vrw);
    set(&mut q, idx::BG, noise.gyro_bias_rw * noise.gyro_bias_rw);
    set(&mut q, idx::BA, noise.accel_bias_rw * noise.accel_bias_rw);
    q
}

/// The transition matrix in structured form: `Phi = I + [G; 0]`, `G` the
/// `N_DYN` x 15 top rows of `Phi - I` (the bias rows are zero).
pub type Gdyn = SMatrix<f64, { idx::N_DYN }, { idx::N_SINS }>;

/// Eq. (F.8'): `Phi = I + F dt + (F dt)^2 / 2` exploiting the zero bias rows
/// of F (docs/filter.md, "Cost"): with `A = F_top dt` (from [`f_top`]),
/// `(F dt)^2` has only the top rows `A[:, 0..9] A`, so `G = A + A[:, 0..9] A / 2`
/// (9x9x15 instead of 15x15x15). The process noise `Qd` of (F.9) is not
/// formed: [`crate::propagate`] folds it into the covariance propagation.
/// Same `Phi` as [`discretise`] to rounding (tested).
pub fn transition(f_top: &Gdyn, dt: f64) -> Gdyn {
    const D: usize = idx::N_DYN;
    const S: usize = idx::N_SINS;
    let mut a = *f_top;
    for x in a.as_mut_slice() {
        *x *= dt;
    }
    let mut g = a;
    // A has many structural zeros (3x3 blocks of F, eq. (F.1)): skip them.
    gemm_acc_sparse_b(
        D,
        D,
        S,
        0.5,
        a.as_slice(),
        D,
        a.as_slice(),
        1,
        D,
        g.as_mut_slice(),
        D,
    );
    g
}

/// Discretise over `dt`, eq. (F.8)-(F.9): `Phi = I + F dt + (F dt)^2 / 2`,
/// `Qd = (Phi Qc Phi^T + Qc) dt / 2` (trapezoidal). Dense: the reference for
/// [`transition`] and [`crate::propagate`], and used by the alignment filters.
pub fn discretise(f: &Mat15, qc: &Mat15, dt: f64) -> (Mat15, Mat15) {
    let fdt = f * dt;
    let phi = Mat15::identity() + fdt + 0.5 * fdt * fdt;
    let qd = 0.5 * (phi * qc * phi.transpose() + qc) * dt;
    (phi, qd)
}
