//! Covariance propagation of the calibration filter over one IMU epoch,
//! eq. (L.11'') of docs/filter.md ("Cost"): `P <- Phi P Phi^T + Qd` with
//! `Phi = I + E` from [`crate::error_model::transition`] and the trapezoidal
//! `Qd` of eq. (F.9), without forming `Phi`, `Qd` or any 15x15 or 25x25
//! temporary, and with no zeroing of scratch. The dense
//! [`propagate_dense`] is the reference it is tested against.
//!
//! Derivation: `E = [G; 0]` (top `N_DYN` rows), `Qc` diagonal (F.7), so
//! `Qd = Qc dt + (E Qc + Qc E^T + E Qc E^T) dt / 2` and
//! ```text
//! Phi P Phi^T + Qd = P + Y + Y^T + Y[:, 0..15] G^T + Qc dt,
//!     Y = G P[0..15, :] + (dt / 2) G Qc          (N_DYN x N)
//! ```
//! (`E P E^T + E Qc E^T dt/2 = (G P_ss + G Qc dt/2) G^T`). `Y` is non-zero
//! in the top rows only, so P changes in its first `N_DYN` rows and columns
//! and in the bias diagonal; the calibration block needs no work.
use crate::error_model::{Gdyn, Mat15};
use crate::gemm::{gemm_acc, gemm_into};
use crate::idx;
use crate::imu_scale::Coupling;
use nalgebra::{SMatrix, SVector};

const D: usize = idx::N_DYN;
const S: usize = idx::N_SINS;
const N: usize = idx::N;

/// The full covariance.
pub type PMat = SMatrix<f64, N, N>;

/// Scratch for the propagation, kept with the filter so the hot path
/// neither allocates nor zeroes (every element is overwritten before it is read).
#[derive(Debug, Clone)]
pub struct PropWork {
    /// `Y^T` of eq. (L.11'') (leading rows in use).
    yt: SMatrix<f64, N, D>,
    /// `(Y[:, 0..15] G^T)^T`.
    ygt: SMatrix<f64, D, D>,
    /// `(B P)^T` of (L.22), [`couple`].
    bp_t: SMatrix<f64, N, 6>,
}

impl Default for PropWork {
    fn default() -> Self {
        Self {
            yt: SMatrix::zeros(),
            ygt: SMatrix::zeros(),
            bp_t: SMatrix::zeros(),
        }
    }
}

/// `P <- Phi P Phi^T + Qd` over one epoch, eq. (L.11''): `g` the top rows of
/// `Phi - I`, `qc_diag` the diagonal of `Qc` (F.7), `dt` the epoch's
/// interval. P is symmetric on entry and exactly symmetric on return (upper
/// triangle computed, mirrored). Only the leading `n >= 15` states are in
/// use: P's rows and columns beyond them are zero and stay zero.
pub fn propagate(
    p: &mut PMat,
    g: &Gdyn,
    qc_diag: &SVector<f64, S>,
    dt: f64,
    n: usize,
    w: &mut PropWork,
) {
    apply_n(p, g, dt, qc_diag, n, w);
}

/// Epochs propagated at once, eq. (L.11p): `acc <- g + acc + g[:, 0..9] acc`,
/// so that `I + [acc; 0]` becomes `Phi_g (I + [acc; 0])` (the epoch `g`
/// after those already in `acc`). [`propagate`] with the product and the
/// epochs' total interval then applies them all with one `Y` product.
pub fn compose(acc: &mut Gdyn, g: &Gdyn) {
    let mut out = *acc + g;
    // out += g[:, 0..9] acc (B = acc: rows stride 1, columns stride D).
    gemm_acc(
        D,
        D,
        S,
        1.0,
        g.as_slice(),
        D,
        acc.as_slice(),
        1,
        D,
        out.as_mut_slice(),
        D,
    );
    *acc = out;
}

/// `P <- P + Y + Y^T + Y[:, 0..15] G^T + dt Qc`, `Y = G P[0..15, :] + (dt/2) G Qc`,
/// the kernel of (L.11'') and (L.11p), for `n` leading states in use: the
/// paper's 23 (the optional states off) or all `N`, each compiled with its
/// bound known.
fn apply_n(p: &mut PMat, g: &Gdyn, dt: f64, qc_diag: &SVector<f64, S>, n: usize, w: &mut PropWork) {
    if n == idx::SLIP {
        apply::<{ idx::SLIP }>(p, g, dt, qc_diag, w);
    } else {
        assert_eq!(n, N, "leading states: {} or {N}", idx::SLIP);
        apply::<N>(p, g, dt, qc_diag, w);
    }
}

fn apply<const NA: usize>(
    p: &mut PMat,
    g: &Gdyn,
    dt: f64,
    qc_diag: &SVector<f64, S>,
    w: &mut PropWork,
) {
    let n = NA;
    // Y is kept transposed, `Yt = Y^T` (n x 9): its columns run down n rows,
    // longer vectors than Y's 9.
    // Yt = P[0..n, 0..15] G^T (P symmetric; B = G^T: B[(k, j)] = G[(j, k)]).
    gemm_into(
        n,
        S,
        D,
        1.0,
        p.as_slice(),
        N,
        g.as_slice(),
        D,
        1,
        w.yt.as_mut_slice(),
        N,
    );
    // Y[:, 0..15] += (dt/2) G Qc: Yt[k, i] += (dt/2) qc_k G[i, k].
    add_scaled_rows(w.yt.as_mut_slice(), g, qc_diag, 0.5 * dt);
    // (Y[:, 0..15] G^T)^T = G Yt[0..15, :] (B = Yt: rows stride 1, columns stride N).
    gemm_into(
        D,
        S,
        D,
        1.0,
        g.as_slice(),
        D,
        w.yt.as_slice(),
        1,
        N,
        w.ygt.as_mut_slice(),
        D,
    );
    let (ps, yt, gy) = (p.as_mut_slice(), w.yt.as_slice(), w.ygt.as_slice());
    // Top-left N_DYN block: P + Y + Y^T + Y G^T + Qc dt, upper triangle
    // computed and mirrored (Y[i, j] = Yt[j, i]; (Y G^T)[i, j] = gy[j, i]).
    for j in 0..D {
        for i in 0..=j {
            let mut d = (yt[j + i * N] + yt[i + j * N]) + gy[j + i * D];
            if i == j {
                d += qc_diag[i] * dt;
            }
            let v = ps[i + j * N] + d;
            ps[i + j * N] = v;
            ps[j + i * N] = v;
        }
    }
    // Rows N_DYN..n of the first N_DYN columns gain Y^T (contiguous in
    // both), then mirrored into the first N_DYN rows (strided).
    for i in 0..D {
        let (col, yc) = (&mut ps[i * N + D..i * N + n], &yt[i * N + D..i * N + n]);
        for (x, y) in col.iter_mut().zip(yc) {
            *x += y;
        }
        for j in D..n {
            ps[i + j * N] = ps[j + i * N];
        }
    }
    // Bias diagonal: Qc dt (Y does not reach the bias-bias block).
    for j in D..S {
        ps[j + j * N] += qc_diag[j] * dt;
    }
}

/// `P <- (I + B) P (I + B)^T`, eq. (L.22): `B` the coupling of the IMU
/// states (rows PHI then VEL, columns [`idx::IMU_SF`]) summed over the
/// epochs of a propagation pair. `B` is block-sparse by (L.22): the PHI
/// rows couple the three gyro states, the VEL rows the two accelerometer
/// states, so `(B P)^T = P[:, IMU] B^T` takes 3x3 + 3x2 columns of P (5 x N
/// multiply-adds instead of 6 x 5 x N). P changes in its first 6 rows and
/// columns: `P[i, r] += (B P)[r, i]` down the columns (contiguous), the
/// top 6x6 block also gains `(B P)^T + B P_II B^T` (upper triangle), and the
/// rows are mirrored from the columns, so P stays exactly symmetric.
pub fn couple(p: &mut PMat, b: &Coupling, w: &mut PropWork) {
    const R: usize = 6;
    let c0 = idx::IMU_SF.start;
    debug_assert!(
        (0..3).all(|r| (3..5).all(|k| b[(r, k)] == 0.0))
            && (3..R).all(|r| (0..3).all(|k| b[(r, k)] == 0.0)),
        "the coupling's block structure of (L.22)"
    );
    let bs = b.as_slice();
    {
        let (ps, t) = (p.as_slice(), w.bp_t.as_mut_slice());
        // Columns 0..3: P[:, IMU 0..3] B[0..3, 0..3]^T (B[(k, r)] = b[r, k] = bs[r + 6 k]).
        gemm_into(N, 3, 3, 1.0, &ps[c0 * N..], N, bs, R, 1, t, N);
        // Columns 3..6: P[:, IMU 3..5] B[3..6, 3..5]^T.
        gemm_into(
            N,
            2,
            3,
            1.0,
            &ps[(c0 + 3) * N..],
            N,
            &bs[3 + 3 * R..],
            R,
            1,
            &mut t[3 * N..],
            N,
        );
    }
    // B P_II B^T (6 x 6) = B (P B^T)[IMU, :].
    let bpb: SMatrix<f64, R, R> = b * w.bp_t.fixed_view::<{ idx::N_IMU_SF }, R>(c0, 0);
    let (ps, t) = (p.as_mut_slice(), w.bp_t.as_slice());
    for r in 0..R {
        for (x, y) in ps[r * N..(r + 1) * N]
            .iter_mut()
            .zip(&t[r * N..(r + 1) * N])
        {
            *x += y;
        }
    }
    for r in 0..R {
        for i in 0..=r {
            ps[i + r * N] += t[r + i * N] + bpb[(i, r)];
            ps[r + i * N] = ps[i + r * N];
        }
        for c in R..N {
            ps[r + c * N] = ps[c + r * N];
        }
    }
}

/// `Yt[k, i] += c qc_k G[i, k]` over the first 15 rows of the transposed
/// `Y` (leading dimension N).
fn add_scaled_rows(yt: &mut [f64], g: &Gdyn, qc_diag: &SVector<f64, S>, c: f64) {
    let gs = g.as_slice();
    for (i, col) in yt.chunks_exact_mut(N).take(D).enumerate() {
        for (k, y) in col[..S].iter_mut().enumerate() {
            *y += gs[i + k * D] * (c * qc_diag[k]);
        }
    }
}

/// Reference propagation (dense SINS block), eq. (L.11): the calibration
/// states have no dynamics and no noise, so with `P = [A B; B^T C]`:
/// `A <- Phi A Phi^T + Qd`, `B <- Phi B`, `C <- C`.
pub fn propagate_dense(p: &mut PMat, phi: &Mat15, qd: &Mat15) {
    let a = p.fixed_view::<S, S>(0, 0).into_owned();
    let b = p.fixed_view::<S, { N - S }>(0, S).into_owned();
    let a1 = phi * a * phi.transpose() + qd;
    let a1 = 0.5 * (a1 + a1.transpose());
    let b1 = phi * b;
    p.fixed_view_mut::<S, S>(0, 0).copy_from(&a1);
    p.fixed_view_mut::<S, { N - S }>(0, S).copy_from(&b1);
    p.fixed_view_mut::<{ N - S }, S>(S, 0)
        .copy_from(&b1.transpose());
}
