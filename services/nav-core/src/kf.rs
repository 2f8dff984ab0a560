//! A fixed-size error-state Kalman filter core: covariance propagation and the
//! Joseph-form measurement update, generic over state and measurement sizes.
//! Equations (K.1)-(K.4) in `docs/filter.md`.
use nalgebra::{SMatrix, SVector};

/// Covariance and the operations on it. The error state itself is kept at
/// zero between updates (closed-loop feedback); `update` returns the estimate.
#[derive(Debug, Clone)]
pub struct Kf<const N: usize> {
    /// Error-state covariance.
    pub p: SMatrix<f64, N, N>,
    /// Consider (Schmidt) states of [`Kf::update_gated`]: their gain rows
    /// are zero, so they are never updated while their uncertainty stays in
    /// the covariance of the others (the Joseph form holds for any gain).
    pub consider: [bool; N],
}

/// Outcome of one measurement update.
#[derive(Debug, Clone, Copy)]
pub struct UpdateOutcome<const N: usize, const M: usize = 3> {
    /// Estimated error state (to be fed back and then reset to zero).
    pub dx: SVector<f64, N>,
    /// Normalised innovation squared `r^T S^-1 r`.
    pub nis: f64,
    /// Innovation covariance `S = H P H^T + R` before the update.
    pub s: SMatrix<f64, M, M>,
}

/// Outcome of [`Kf::update_gated`].
#[derive(Debug, Clone, Copy)]
pub enum Gated<const N: usize, const M: usize = 3> {
    /// Applied.
    Updated(UpdateOutcome<N, M>),
    /// Failed the gate (or its NIS is NaN); nothing changed.
    Rejected {
        /// Its NIS.
        nis: f64,
        /// Its innovation covariance.
        s: SMatrix<f64, M, M>,
    },
    /// `S` not positive definite (its Cholesky factorisation failed, as for
    /// a singular `S`); nothing changed.
    Singular,
}

impl<const N: usize> Kf<N> {
    /// From an initial covariance.
    pub fn new(p: SMatrix<f64, N, N>) -> Self {
        Self {
            p,
            consider: [false; N],
        }
    }

    /// `P = Phi P Phi^T + Qd`, eq. (K.1), then symmetrise.
    pub fn predict(&mut self, phi: &SMatrix<f64, N, N>, qd: &SMatrix<f64, N, N>) {
        self.p = phi * self.p * phi.transpose() + qd;
        self.symmetrise();
    }

    /// Innovation covariance `S = H P H^T + R` and the NIS of `z`, without updating.
    pub fn nis<const M: usize>(
        &self,
        z: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
    ) -> Option<f64> {
        let s = h * self.p * h.transpose() + r;
        let s_inv = s.try_inverse()?;
        Some((z.transpose() * s_inv * z)[(0, 0)])
    }

    /// Joseph-form update with measurement `z = H dx + v`, `v ~ N(0, R)`,
    /// eq. (K.2)-(K.4). Returns `None` (state untouched) if `S` is singular.
    pub fn update<const M: usize>(
        &mut self,
        z: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
    ) -> Option<UpdateOutcome<N, M>> {
        let pht = self.p * h.transpose();
        let s = h * pht + r;
        let s_inv = s.try_inverse()?;
        let k = pht * s_inv; // eq. (K.2)
        let dx = k * z; // eq. (K.3)
        let nis = (z.transpose() * s_inv * z)[(0, 0)];
        let ikh = SMatrix::<f64, N, N>::identity() - k * h;
        self.p = ikh * self.p * ikh.transpose() + k * r * k.transpose(); // eq. (K.4)
        self.symmetrise();
        Some(UpdateOutcome { dx, nis, s })
    }

    /// The LDV filter's update: NIS gate and covariance update in one pass,
    /// at O(N^2 M) instead of O(N^3) (docs/filter.md, "Cost"). With
    /// `U = H P`, `S = U H^T + R = L L^T` (Cholesky) and `V = L^-1 U`, the
    /// gain is `K = U^T S^-1 = V^T L^-1`, `dx = V^T (L^-1 z)`, the NIS
    /// `|L^-1 z|^2`, and the Joseph form (K.4) is `P - V^T V` with the block
    /// of the consider states (K.2s) left as it was, eq. (K.4v): exactly
    /// (K.4) for this gain, so the same matrix as [`Kf::update`] (with the
    /// consider rows of its gain zeroed) up to rounding (tested). A non-
    /// positive-definite `S` is [`Gated::Singular`].
    pub fn update_gated<const M: usize>(
        &mut self,
        z: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
        gate: f64,
    ) -> Gated<N, M> {
        self.update_gated_leading::<M, N>(z, h, r, gate)
    }

    /// [`Kf::update_gated`] when only the leading `NA` states are in use: the
    /// rows and columns of P beyond them are zero (a state that is switched
    /// off), so they stay zero and the products skip them. Same result.
    pub fn update_gated_leading<const M: usize, const NA: usize>(
        &mut self,
        z: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
        gate: f64,
    ) -> Gated<N, M> {
        let n = NA;
        debug_assert!(n <= N);
        debug_assert!(
            (n..N).all(|i| (0..N).all(|j| self.p[(i, j)] == 0.0)),
            "P beyond the leading {n} states must be zero"
        );
        debug_assert!(
            (n..N).all(|c| (0..M).all(|j| h[(j, c)] == 0.0)),
            "H beyond the leading {n} states must be zero"
        );
        let ut = self.pht::<M, NA>(h);
        let s = h * ut + r;
        let Some(chol) = s.cholesky() else {
            return Gated::Singular;
        };
        let l = chol.l();
        // e = L^-1 z; NIS = |e|^2 = z^T S^-1 z.
        let Some(e) = l.solve_lower_triangular(z) else {
            return Gated::Singular;
        };
        let nis = e.norm_squared();
        // A NaN NIS fails the gate too.
        if nis.is_nan() || nis > gate {
            return Gated::Rejected { nis, s };
        }
        // V^T = U^T L^-T, row by row: v_i = L^-1 u_i (forward substitution).
        let mut vt = ut;
        for i in 0..n {
            for m in 0..M {
                let mut x = vt[(i, m)];
                for q in 0..m {
                    x -= l[(m, q)] * vt[(i, q)];
                }
                vt[(i, m)] = x / l[(m, m)];
            }
        }
        // eq. (K.3) with (K.2s): dx = V^T e, zero for a consider state.
        let mut dx = vt * e;
        for (i, _) in self.consider.iter().enumerate().filter(|x| *x.1) {
            dx[i] = 0.0;
        }
        self.subtract_vtv::<M, NA>(&vt);
        Gated::Updated(UpdateOutcome { dx, nis, s })
    }

    /// `U^T = P H^T` over the leading `NA` states, summed only over the
    /// columns of H that are not all zero (the LDV rows never touch POS or
    /// BA): the same sums as the dense product, without its zero terms.
    fn pht<const M: usize, const NA: usize>(&self, h: &SMatrix<f64, M, N>) -> SMatrix<f64, N, M> {
        let n = NA;
        let ps = self.p.as_slice();
        let mut ut = SMatrix::<f64, N, M>::zeros();
        for (c, pc) in ps.chunks_exact(N).take(n).enumerate() {
            let hc: [f64; M] = std::array::from_fn(|j| h[(j, c)]);
            if hc.iter().all(|&x| x == 0.0) {
                continue;
            }
            for (uc, hj) in ut.as_mut_slice().chunks_exact_mut(N).zip(hc) {
                for (u, x) in uc[..n].iter_mut().zip(&pc[..n]) {
                    *u += x * hj;
                }
            }
        }
        ut
    }

    /// eq. (K.4v): `P <- P - V^T V` (`vt` = V^T, N x M), the block of the
    /// consider states (K.2s) unchanged. Upper triangle column by column
    /// (contiguous), then mirrored, so P stays exactly symmetric.
    fn subtract_vtv<const M: usize, const NA: usize>(&mut self, vt: &SMatrix<f64, N, M>) {
        let n = NA;
        let vs = vt.as_slice();
        let consider = self.consider;
        let ps = self.p.as_mut_slice();
        for j in 0..n {
            let len = j + 1;
            let vc: [&[f64]; M] = std::array::from_fn(|m| &vs[m * N..m * N + len]);
            let vj: [f64; M] = std::array::from_fn(|m| vs[j + m * N]);
            let pc = &mut ps[j * N..j * N + len];
            if consider[j] {
                for (i, p) in pc.iter_mut().enumerate() {
                    if !consider[i] {
                        *p -= (0..M).map(|m| vc[m][i] * vj[m]).sum::<f64>();
                    }
                }
            } else if M == 3 {
                // The same sums as below, zipped so the loop has no index checks.
                let (a, b, c) = (vj[0], vj[1], vj[2]);
                for (((p, x0), x1), x2) in pc.iter_mut().zip(vc[0]).zip(vc[1]).zip(vc[2]) {
                    *p -= x0 * a + x1 * b + x2 * c;
                }
            } else {
                for (i, p) in pc.iter_mut().enumerate() {
                    let mut x = 0.0;
                    for m in 0..M {
                        x += vc[m][i] * vj[m];
                    }
                    *p -= x;
                }
            }
            for i in 0..j {
                ps[j + i * N] = ps[i + j * N];
            }
        }
    }

    /// Force exact symmetry (rounding in the products breaks it slightly).
    pub fn symmetrise(&mut self) {
        // In place, upper triangle against lower: no temporary matrices.
        for j in 0..N {
            for i in 0..j {
                let m = 0.5 * (self.p[(i, j)] + self.p[(j, i)]);
                self.p[(i, j)] = m;
                self.p[(j, i)] = m;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3, Vector1, Vector3};
    use proptest::prelude::*;

    /// (K.2s): a consider state is not updated and keeps its variance, and
    /// P is the dense Joseph form (K.4) with that state's gain row zeroed.
    #[test]
    fn a_consider_state_keeps_its_variance_and_p_is_the_suboptimal_joseph_form() {
        let a = SMatrix::<f64, 5, 5>::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.5);
        let p0 = a * a.transpose() + SMatrix::<f64, 5, 5>::identity() * 0.2;
        let h = SMatrix::<f64, 2, 5>::from_row_slice(&[
            1.0, 0.5, 0.0, -0.3, 0.0, //
            0.0, 0.8, 1.0, 0.0, 0.4,
        ]);
        let r = Matrix2::new(0.1, 0.0, 0.0, 0.2);
        let z = SVector::<f64, 2>::new(0.3, -0.2);
        let mut kf = Kf::new(p0);
        kf.consider[1] = true;
        let Gated::Updated(out) = kf.update_gated(&z, &h, &r, 1e9) else {
            panic!("not updated");
        };
        assert_eq!(out.dx[1], 0.0, "a consider state is never updated");
        assert!(
            (kf.p[(1, 1)] - p0[(1, 1)]).abs() < 1e-14,
            "it keeps its variance"
        );
        let s = h * p0 * h.transpose() + r;
        let mut k = p0 * h.transpose() * s.try_inverse().unwrap();
        k.row_mut(1).fill(0.0);
        let ikh = SMatrix::<f64, 5, 5>::identity() - k * h;
        let want = ikh * p0 * ikh.transpose() + k * r * k.transpose();
        assert!((kf.p - want).abs().max() < 1e-12, "{}", kf.p - want);
        assert!((out.dx - k * z).abs().max() < 1e-14);
        // The other states learn less than with every state estimated.
        let mut all = Kf::new(p0);
        let _ = all.update_gated(&z, &h, &r, 1e9);
        for i in [0, 2, 3, 4] {
            assert!(kf.p[(i, i)] >= all.p[(i, i)] - 1e-14, "state {i}");
        }
    }

    #[test]
    fn scalar_update_matches_closed_form() {
        let mut kf = Kf::<1>::new(SMatrix::<f64, 1, 1>::new(4.0));
        let out = kf
            .update(
                &Vector1::new(2.0),
                &SMatrix::<f64, 1, 1>::new(1.0),
                &SMatrix::<f64, 1, 1>::new(1.0),
            )
            .unwrap();
        // K = 4/5, dx = 1.6, P = 4 * 1/5 = 0.8, NIS = 4/5.
        assert!((out.dx[0] - 1.6).abs() < 1e-12);
        assert!((kf.p[(0, 0)] - 0.8).abs() < 1e-12);
        assert!((out.nis - 0.8).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn joseph_update_keeps_p_symmetric_psd(
            a in prop::array::uniform9(-1.0f64..1.0),
            hrow in prop::array::uniform6(-2.0f64..2.0),
            rdiag in prop::array::uniform2(1e-6f64..1.0),
        ) {
            let a = Matrix3::from_row_slice(&a);
            let p0 = a * a.transpose() + Matrix3::identity() * 1e-9;
            let mut kf = Kf::<3>::new(p0);
            let h = SMatrix::<f64, 2, 3>::from_row_slice(&hrow);
            let r = Matrix2::from_diagonal(&nalgebra::Vector2::new(rdiag[0], rdiag[1]));
            if kf.update(&nalgebra::Vector2::new(0.1, -0.2), &h, &r).is_some() {
                prop_assert!((kf.p - kf.p.transpose()).norm() == 0.0);
                let eig = kf.p.symmetric_eigenvalues();
                prop_assert!(eig.iter().all(|&e| e > -1e-12), "{:?}", eig);
                // The update never increases the variance of any state.
                for i in 0..3 { prop_assert!(kf.p[(i, i)] <= p0[(i, i)] + 1e-12); }
            }
        }
    }

    proptest! {
        /// (K.4v): the update the navigator runs keeps P exactly symmetric
        /// and positive semi-definite, never increases a variance, and
        /// leaves a consider state's variance as it was.
        #[test]
        fn gated_update_keeps_p_symmetric_psd(
            a in prop::array::uniform25(-1.0f64..1.0),
            hrow in prop::array::uniform15(-2.0f64..2.0),
            rdiag in prop::array::uniform3(1e-6f64..1.0),
            consider in 0usize..6,
        ) {
            let a = SMatrix::<f64, 5, 5>::from_row_slice(&a);
            let p0 = a * a.transpose() + SMatrix::<f64, 5, 5>::identity() * 1e-9;
            let mut kf = Kf::<5>::new(p0);
            if consider < 5 {
                kf.consider[consider] = true;
            }
            let h = SMatrix::<f64, 3, 5>::from_row_slice(&hrow);
            let r = Matrix3::from_diagonal(&Vector3::new(rdiag[0], rdiag[1], rdiag[2]));
            if let Gated::Updated(_) = kf.update_gated(&Vector3::new(0.1, -0.2, 0.05), &h, &r, f64::INFINITY) {
                prop_assert!(kf.p == kf.p.transpose());
                let eig = kf.p.symmetric_eigenvalues();
                prop_assert!(eig.iter().all(|&e| e > -1e-12), "{:?}", eig);
                for i in 0..5 {
                    prop_assert!(kf.p[(i, i)] <= p0[(i, i)] + 1e-12);
                }
                if consider < 5 {
                    prop_assert_eq!(kf.p[(consider, consider)], p0[(consider, consider)]);
                }
            }
        }
    }

    #[test]
    fn predict_adds_process_noise() {
        let mut kf = Kf::<3>::new(Matrix3::identity());
        kf.predict(&Matrix3::identity(), &(Matrix3::identity() * 0.5));
        assert!((kf.p - Matrix3::identity() * 1.5).norm() < 1e-15);
        let _ = Vector3::<f64>::zeros();
    }
}
