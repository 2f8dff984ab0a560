//! The LDV/NHC velocity measurement: prediction, residual and Jacobian.
//! Derivation in `docs/ldv-filter.md`, eq. (L.1)-(L.9); the Jacobian is
//! checked column by column against finite differences of this very
//! function (tests/ldv_jacobian.rs).
//!
//! Rates: the lever-arm terms use `w_eb_b = w_ib_b - c_bn w_ie_n`, the body
//! rate relative to the Earth (docs/paper.md (P.5)), from bias-corrected gyros.
use crate::calib::{LdvCalibration, LdvModelKind};
use crate::idx::{self, at};
use crate::rotation::{rot_x, rot_z, skew};
use crate::small_rotation::sin_cos_small;
use crate::types::{Mat3, Vec3};
use nalgebra::SMatrix;

/// Time constants of the lagged slip basis, s (L.3a): with the direct
/// term they span the first-order lags of 0.05-0.5 s to 5 % of the slip
/// velocity at 10 m/s (`scripts/slip_basis_fit.py`), the minimax pair over
/// that range (docs/ldv-filter.md (L.3a)).
pub const SLIP_BASIS_S: [f64; 2] = [0.18, 0.45];

/// Relaxation lengths of the slip basis's low-passes over distance, m
/// (L.3a): their time constants are `SLIP_RELAX_M / v`, so they follow a
/// slip that lags over a distance rolled (a tyre's relaxation length,
/// 0.3-1.5 m) at every speed, where the time lags of [`SLIP_BASIS_S`] hold
/// the lag fixed in time. Their input first passes the low-pass of
/// [`SLIP_RELAX_INPUT_S`]. With them and the direct term such slips are
/// spanned to 4 % of the slip velocity at 10 m/s, 20 % without them
/// (`scripts/slip_basis_fit.py`).
pub const SLIP_RELAX_M: [f64; 2] = [0.7, 1.1];

/// Time constant of the low-pass the lateral acceleration passes before
/// the low-passes over distance, s (L.3a): at speed their own time
/// constants are tens of ms, and the four lagged slip gains could then
/// make a band-pass of `a_lat` in the suspension's band, where it looks like
/// the roll-axis term; the IMU case's vibration then drives them there (at
/// 0.1 s one real-sensor seed's l_bg_x went to 7.6 sigma, at 0.15 s 2.6).
pub const SLIP_RELAX_INPUT_S: f64 = 0.15;

/// The speed below which the low-passes over distance stop shortening
/// their time constants, m/s: theirs is `SLIP_RELAX_M / sqrt(v^2 + V^2)`
/// (smooth through rest, where a car does not turn).
pub const SLIP_RELAX_V0_MPS: f64 = 1.0;

/// Time constants of the two slip low-passes over distance at forward
/// speed `v_mps`, s, eq. (L.3a).
pub fn slip_relax_taus(v_mps: f64) -> [f64; 2] {
    let ve = v_mps.hypot(SLIP_RELAX_V0_MPS);
    SLIP_RELAX_M.map(|l| l / ve)
}

/// Time constants of the pitch basis, s (L.3a): the first smooths the
/// forward acceleration of the compliance term, the other two carry the
/// lagged gains; together they follow the suspension's pitch mode (1-2 Hz,
/// damping 0.3-0.6) to about 2 % at the rates of a car's accelerations.
pub const PITCH_BASIS_S: [f64; 3] = [0.03, 0.1, 0.3];

/// Time constant of the low-pass the forward acceleration passes before the
/// pitch basis in the realistic model, s (L.3b): it keeps the body's own
/// 1-2 Hz pitch oscillation (road) out of the squat's input.
pub const PITCH_INPUT_S: f64 = 0.1;

/// (L.3f) the pitch from the vertical residual `r_up`: `-r_up / v_e`,
/// `v_e = hypot(v, PITCH_RESID_SPEED_MPS)` (smooth through rest), within
/// `PITCH_RESID_MAX_RAD`, used by the next reading if it comes within
/// `PITCH_RESID_MAX_AGE_S`.
pub const PITCH_RESID_SPEED_MPS: f64 = 1.0;
/// See [`PITCH_RESID_SPEED_MPS`], rad.
pub const PITCH_RESID_MAX_RAD: f64 = 0.05;
/// See [`PITCH_RESID_SPEED_MPS`], s.
pub const PITCH_RESID_MAX_AGE_S: f64 = 0.05;

/// 3 x N measurement matrix.
pub type HMat = SMatrix<f64, 3, { idx::N }>;

/// Options of the measurement model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasOptions {
    /// Carrier-centre (paper) or traditional model.
    pub model: LdvModelKind,
    /// Misalignment as an exact rotation (true) or the paper's `I - [phi x]`.
    pub exact_rotation: bool,
    /// Estimate the tyre-slip coefficient (state [`idx::SLIP`]).
    pub slip_state: bool,
    /// Estimate the suspension pitch compliance (state [`idx::PITCH_C`]).
    pub pitch_state: bool,
    /// Estimate the car states of eq. (L.3a) beyond slip and pitch
    /// compliance: lagged slip and pitch gains, roll axis (depth and side),
    /// pitch centre, roll gain ([`idx::CAR`] after [`idx::PITCH_C`]).
    pub car_states: bool,
}

/// Inputs at the LDV sample time.
#[derive(Debug, Clone, Copy)]
pub struct MeasInput {
    /// Computed attitude, b to n.
    pub c_nb: Mat3,
    /// Computed SINS velocity of O_b, n axes.
    pub v_n: Vec3,
    /// Computed body rate relative to e, b axes (bias-corrected gyro minus Earth rate).
    pub w_eb_b: Vec3,
    /// Earth rate in n axes (for the attitude coupling through `w_eb_b`).
    pub w_ie_n: Vec3,
    /// LDV reading, m/s.
    pub reading_mps: f64,
    /// Forward acceleration of the car (m axes), m/s^2; used by the pitch-compliance state.
    pub accel_fwd_mps2: f64,
    /// The lateral acceleration `v w_z` through the low-passes of
    /// [`SLIP_BASIS_S`], then through [`SLIP_RELAX_INPUT_S`] and the
    /// low-passes over distance of [`slip_relax_taus`], m/s^2
    /// (inputs: no error state), for the lagged slip of (L.3a).
    pub accel_lat_lp_mps2: [f64; 4],
    /// The forward acceleration through the second and third low-passes
    /// of [`PITCH_BASIS_S`], m/s^2 (inputs), for the lagged pitch of (L.3a)
    /// (the first one is `accel_fwd_mps2` itself).
    pub accel_fwd_lp_mps2: [f64; 2],
    /// The body's pitch against the road beyond the pitch basis, rad
    /// (input), from the previous reading's vertical residual, for the
    /// pitch centre's depth term of (L.3f).
    pub pitch_resid_rad: f64,
}

/// Prediction, residual and Jacobian.
#[derive(Debug, Clone, Copy)]
pub struct MeasOut {
    /// `Z = v_SINS_n - v_LDV_n` (L.5).
    pub z: Vec3,
    /// `dZ/dx` (L.6)-(L.8).
    pub h: HMat,
    /// m to n used.
    pub c_nm: Mat3,
    /// Compensated forward speed of O_g, m/s.
    pub speed_g_mps: f64,
    /// LDV-derived velocity of O_b in m axes.
    pub v_b_m: Vec3,
    /// Body rate relative to e in m axes.
    pub w_em_m: Vec3,
    /// `du/dw`: the LDV-derived velocity `u` of O_b (m axes) against the
    /// rate `w_em_m`, the reading held.
    pub du_dw_m: Mat3,
}

/// Acceleration of O_g from the IMU's, eq. (L.3b): `a_g = a_b - w x (w x l_bg)`
/// (m axes; `w_em_m` the body rate, `l_bg_m` the lever arm O_g -> O_b). The
/// angular acceleration's part `w' x l_bg` is left in (from gyro differences
/// it is noise the pitch gains would fit).
pub fn accel_of_og_m(acc_b_m: &Vec3, w_em_m: &Vec3, l_bg_m: &Vec3) -> Vec3 {
    acc_b_m - w_em_m.cross(&w_em_m.cross(l_bg_m))
}

/// `c_bm` (m to b) and its derivatives with respect to phi_x and phi_z,
/// eq. (C.2): exact `c_bm = (Rz(phi_z) Rx(phi_x))^T` or the paper's `I - [phi x]`.
/// Returns `(c_bm, dc_bm/dphi_x, dc_bm/dphi_z, c_mb, dc_mb/dphi_x, dc_mb/dphi_z)`.
pub fn misalignment(phi_x: f64, phi_z: f64, exact: bool) -> [Mat3; 6] {
    let ex = skew(&Vec3::x());
    let ez = skew(&Vec3::z());
    if exact {
        // Misalignments are small: sine and cosine from their series.
        let ((sx, cx), (sz, cz)) = (sin_cos_small(phi_x), sin_cos_small(phi_z));
        let rx = Mat3::new(1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx);
        let rz = Mat3::new(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
        debug_assert!((rx - rot_x(phi_x)).norm() < 1e-15 && (rz - rot_z(phi_z)).norm() < 1e-15);
        let c_mb = rz * rx;
        let d_mb_x = rz * rx * ex;
        let d_mb_z = rz * ez * rx;
        [
            c_mb.transpose(),
            d_mb_x.transpose(),
            d_mb_z.transpose(),
            c_mb,
            d_mb_x,
            d_mb_z,
        ]
    } else {
        let p = skew(&Vec3::new(phi_x, 0.0, phi_z));
        [Mat3::identity() - p, -ex, -ez, Mat3::identity() + p, ex, ez]
    }
}

/// Evaluate the model at the current estimates, eq. (L.1)-(L.9).
pub fn measure(inp: &MeasInput, cal: &LdvCalibration, opt: &MeasOptions) -> MeasOut {
    let mis = misalignment(cal.phi_x, cal.phi_z, opt.exact_rotation);
    measure_with(inp, cal, opt, &mis)
}

/// [`measure`] with `mis = misalignment(cal.phi_x, cal.phi_z, opt.exact_rotation)`
/// already computed by the caller.
pub fn measure_with(
    inp: &MeasInput,
    cal: &LdvCalibration,
    opt: &MeasOptions,
    mis: &[Mat3; 6],
) -> MeasOut {
    let [c_bm, dbm_x, dbm_z, c_mb, dmb_x, dmb_z] = *mis;
    let c_nm = inp.c_nb * c_bm;
    let w = c_mb * inp.w_eb_b; // w_em_m (L.1)
    let y = inp.reading_mps;
    let sf = 1.0 + cal.dk;
    let mut h = HMat::zeros();
    // u = LDV-derived velocity of O_b in m axes; a = du/dv; g_w = du/dw;
    // g_k = du/d(up_m), up_m the local vertical in m axes (L.3c), when any
    // term has it.
    let up_m = c_nm.transpose() * Vec3::z();
    let (u, v, a, g_w, g_k) = match opt.model {
        LdvModelKind::CarrierCentre => {
            let (lx, lz) = (cal.l_mg_x, cal.l_mg_z);
            // (L.2): forward speed of O_g from the reading.
            let v = y / sf - (w[2] * lx - w[0] * lz);
            let s = if opt.slip_state { cal.slip } else { 0.0 };
            let cp = if opt.pitch_state { cal.pitch_c } else { 0.0 };
            let (hr, yr, dp, cr, hp) = if opt.car_states {
                (
                    cal.roll_axis,
                    cal.roll_axis_right,
                    cal.pitch_centre,
                    cal.roll_gain,
                    cal.pitch_centre_below,
                )
            } else {
                (0.0, 0.0, 0.0, 0.0, 0.0)
            };
            let (af, lp, fp) = (
                inp.accel_fwd_mps2,
                inp.accel_lat_lp_mps2,
                inp.accel_fwd_lp_mps2,
            );
            // Lagged slip angle and body pitch: the basis gains times the
            // filtered accelerations.
            let (beta_lag, theta_lag) = if opt.car_states {
                (
                    cal.slip_mid * lp[0]
                        + cal.slip_slow * lp[1]
                        + cal.slip_dist[0] * lp[2]
                        + cal.slip_dist[1] * lp[3],
                    cal.pitch_mid * fp[0] + cal.pitch_slow * fp[1],
                )
            } else {
                (0.0, 0.0)
            };
            // Slip angle, and the body roll the slip velocity is seen through
            // (roll gain times the lateral acceleration's 0.15 s low-pass).
            let beta = s * v * w[2] + beta_lag;
            let roll = cr * lp[0];
            // (L.3), (L.3a): velocity of O_g (NHC; slip with its lag, roll
            // about the roll axis, the slip velocity rolled with the body,
            // suspension pitch with its lag and about the pitch centre) plus
            // the lever arm to O_b.
            // (L.3c) the roll axis and the pitch centre turn the body m
            // against the road r: their rate `w_rm_m` is the body's less its
            // part about the local vertical `up_m` (the road's turning, which
            // a rolled or pitched body also sees in its pitch and roll gyros).
            // The roll axis's and the pitch centre's terms are `c_car w_rm_m`:
            // in the road's axes O_g moves sideways by `hr w_r_y` and
            // vertically by `-dp w_r_x + yr w_r_y`; the rolled body sees that
            // vertical velocity also in its lateral axis, `-roll` times it
            // (L.3f), as it sees the slip velocity in its vertical one.
            let w_rm_m = w - up_m * up_m.dot(&w);
            let c_car = Mat3::new(roll * dp, hr - roll * yr, 0.0, 0.0, 0.0, 0.0, -dp, yr, 0.0);
            // (L.3f) the body pitched by `theta` about a centre `hp` below O_g
            // moves O_g forward by `-hp theta`, which the turning carries
            // sideways: `+hp theta w_z`.
            let theta = cp * af + theta_lag + inp.pitch_resid_rad;
            let u = Vec3::new(
                s * v * v * w[2] + v * beta_lag + hp * theta * w[2],
                v,
                v * beta * roll - cp * v * af - v * theta_lag,
            ) + c_car * w_rm_m
                + w.cross(&cal.l_bg_m);
            // d(v beta)/dv = beta + v s w_z.
            let dvb_dv = beta + s * v * w[2];
            let a = Vec3::new(
                2.0 * s * v * w[2] + beta_lag,
                1.0,
                dvb_dv * roll - cp * af - theta_lag,
            );
            let dv_dw = nalgebra::RowVector3::new(lz, 0.0, -lx);
            let mut g_w = a * dv_dw - skew(&cal.l_bg_m);
            g_w[(0, 2)] += s * v * v + hp * theta;
            g_w[(2, 2)] += s * v * v * roll;
            // The roll-axis and pitch-centre terms are `c_car w_rm_m`;
            // d w_rm_m / dw = I - up up^T, d w_rm_m / d up = -((up . w) I + up w^T).
            // (None without the car states: no term moves with `up_m`.)
            let g_k = opt.car_states.then(|| {
                g_w += c_car * (Mat3::identity() - up_m * up_m.transpose());
                -c_car * (Mat3::identity() * up_m.dot(&w) + up_m * w.transpose())
            });
            h.fixed_view_mut::<3, 3>(0, at(idx::L_BG))
                .copy_from(&(c_nm * skew(&w)));
            h.set_column(idx::L_MG_X, &(c_nm * a * (-w[2])));
            h.set_column(idx::L_MG_Z, &(c_nm * a * w[0]));
            if opt.slip_state {
                let d = v * v * w[2];
                h.set_column(idx::SLIP, &(c_nm * Vec3::new(d, 0.0, d * roll)));
            }
            if opt.pitch_state {
                h.set_column(
                    idx::PITCH_C,
                    &(c_nm * Vec3::new(hp * af * w[2], 0.0, -v * af)),
                );
            }
            if opt.car_states {
                let col = |x: f64, z: f64| c_nm * Vec3::new(x, 0.0, z);
                h.set_column(idx::SLIP_MID, &col(v * lp[0], v * lp[0] * roll));
                h.set_column(idx::SLIP_SLOW, &col(v * lp[1], v * lp[1] * roll));
                for (i, x) in idx::SLIP_DIST.zip(&lp[2..]) {
                    h.set_column(i, &col(v * x, v * x * roll));
                }
                let vert_r = -dp * w_rm_m[0] + yr * w_rm_m[1];
                h.set_column(idx::ROLL_GAIN, &col(-lp[0] * vert_r, v * beta * lp[0]));
                h.set_column(idx::ROLL_AXIS_Y, &col(-roll * w_rm_m[1], w_rm_m[1]));
                h.set_column(idx::ROLL_AXIS, &col(w_rm_m[1], 0.0));
                h.set_column(idx::PITCH_CTR, &col(roll * w_rm_m[0], -w_rm_m[0]));
                h.set_column(idx::PITCH_MID, &col(hp * fp[0] * w[2], -v * fp[0]));
                h.set_column(idx::PITCH_SLOW, &col(hp * fp[1] * w[2], -v * fp[1]));
                h.set_column(idx::PITCH_DEPTH, &col(theta * w[2], 0.0));
            }
            (u, v, a, g_w, g_k)
        }
        LdvModelKind::Traditional => {
            // (L.9): the reading taken as the full velocity of O_m; l = O_b -> O_m.
            let v = y / sf;
            let u = Vec3::new(0.0, v, 0.0) - w.cross(&cal.l_bg_m);
            h.fixed_view_mut::<3, 3>(0, at(idx::L_BG))
                .copy_from(&(-c_nm * skew(&w)));
            (u, v, Vec3::y(), skew(&cal.l_bg_m), None)
        }
    };
    let v_ldv_n = c_nm * u;
    // (L.5)
    let z = inp.v_n - v_ldv_n;
    // (L.6) SINS columns.
    h.fixed_view_mut::<3, 3>(0, at(idx::VEL))
        .copy_from(&Mat3::identity());
    let c_bn = inp.c_nb.transpose();
    // dZ/d(w_eb_b) = -via_w.
    let via_w = c_nm * g_w * c_mb;
    h.fixed_view_mut::<3, 3>(0, at(idx::PHI))
        .copy_from(&(-skew(&v_ldv_n) - via_w * c_bn * skew(&inp.w_ie_n)));
    h.fixed_view_mut::<3, 3>(0, at(idx::BG))
        .copy_from(&(-via_w));
    // (L.7) misalignment, scale factor.
    let cg = c_nm * g_w;
    h.set_column(
        idx::MIS_X,
        &(inp.c_nb * dbm_x * u + cg * dmb_x * inp.w_eb_b),
    );
    h.set_column(
        idx::MIS_Z,
        &(inp.c_nb * dbm_z * u + cg * dmb_z * inp.w_eb_b),
    );
    if let Some(g_k) = g_k {
        // (L.3c) up_m = c_mn e_z moves with the attitude, d up_m/dphi =
        // -c_mn [e_z x], and with the misalignment, d up_m/dphi_i =
        // (dc_mb/dphi_i) c_bn e_z.
        let via_k = c_nm * g_k;
        let mut phi = h.fixed_view_mut::<3, 3>(0, at(idx::PHI));
        phi += via_k * c_nm.transpose() * skew(&Vec3::z());
        let up_b = c_bn * Vec3::z();
        for (i, d) in [(idx::MIS_X, &dmb_x), (idx::MIS_Z, &dmb_z)] {
            let col = h.column(i) + via_k * (d * up_b);
            h.set_column(i, &col);
        }
    }
    h.set_column(idx::DK, &(-c_nm * a * (y / (sf * sf))));
    MeasOut {
        z,
        h,
        c_nm,
        speed_g_mps: v,
        v_b_m: u,
        w_em_m: w,
        du_dw_m: g_w,
    }
}

/// The time columns, eq. (L.19). Only the reading is late, not the NHC: the
/// lateral and vertical rows hold at any time, so only the forward row moves
/// with the time the reading is taken at. With the reading held, its
/// residual moves as the forward component (m axes) of
/// `dZ/dtau = a_n - c_nm (w x u + du/dw w')` (the SINS acceleration less the
/// rotation and the rate change of the LDV-derived velocity); the delay
/// column is that row in n axes, the clock rate's that times the time since
/// `t_ref` (`dt_ref_s`).
pub fn set_time_columns(out: &mut MeasOut, acc_n: &Vec3, w_dot_m: &Vec3, dt_ref_s: f64) {
    let dz_m =
        out.c_nm.transpose() * acc_n - (out.w_em_m.cross(&out.v_b_m) + out.du_dw_m * w_dot_m);
    let dz = out.c_nm.column(1) * dz_m[1];
    out.h.set_column(idx::DELAY, &dz);
    out.h.set_column(idx::CLOCK_RATE, &(dz * dt_ref_s));
}
