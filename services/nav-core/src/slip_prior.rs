//! The prior of the slip basis's five gains, tied to one physical lag,
//! eq. (L.3d) of `docs/ldv-filter.md`.
//!
//! A car's slip angle lags `k a_lat` through one first-order lag, fixed in
//! time, over a distance rolled, or both: `tau = tau_0 + L / v_e`. The
//! filter spans it with the direct term and four lagged responses (L.3a).
//! Given independent priors, the five gains can also take combinations no
//! lag makes: gains of opposite signs whose sum is a band-pass of `a_lat`
//! in the suspension's band, where it looks like the roll-axis term. This
//! module's prior is the one a lag drawn from the family implies: the
//! second moment of the gains that fit each lag of the family, plus a floor
//! per gain for what the basis does not span. It weighs against those
//! combinations but cannot forbid them, since a lag's own fit has gains of
//! opposite signs too (the basis's responses are alike).
use crate::ldv_meas::{SLIP_BASIS_S, SLIP_RELAX_INPUT_S, SLIP_RELAX_M, SLIP_RELAX_V0_MPS};
use nalgebra::{Complex, SMatrix, SVector};
use std::sync::OnceLock;

/// Number of slip gains: the direct term, the two time lags, the two lags
/// over distance ([`crate::idx::SLIP_GAINS`] order).
pub const N_SLIP: usize = 5;
/// Their covariance.
pub type SlipCov = SMatrix<f64, N_SLIP, N_SLIP>;
/// One set of gains.
pub type SlipGains = SVector<f64, N_SLIP>;

/// The family's fixed part of the lag, `tau_0`, s (T.12: 0.05-0.5 s).
pub const FAMILY_LAG_S: (f64, f64) = (0.0, 0.5);
/// The family's relaxation length, `L`, m (T.12a: 0.3-1.5 m).
pub const FAMILY_RELAX_M: (f64, f64) = (0.0, 1.5);
/// The floor of each gain's prior sigma, as a fraction of the slip gain's:
/// the basis spans the family to about 5 % of the slip velocity (L.3a),
/// and a real car's slip is not exactly a first-order lag.
pub const FLOOR: f64 = 0.1;

/// The frequencies of the fit, rad/s (a car's turns), and the speeds, m/s.
const W_MAX: f64 = 4.0;
const N_W: usize = 41;
const V_RANGE: (f64, f64) = (2.0, 15.0);
const N_V: usize = 14;
/// Points of the family's grid along `tau_0` and along `L`.
const N_FAMILY: usize = 6;

fn lag(w: f64, tau: f64) -> Complex<f64> {
    Complex::new(1.0, w * tau).inv()
}

fn v_e(v: f64) -> f64 {
    v.hypot(SLIP_RELAX_V0_MPS)
}

/// The basis's frequency responses at `w` rad/s and `v` m/s, (L.3a) order.
fn basis(w: f64, v: f64) -> [Complex<f64>; N_SLIP] {
    let input = lag(w, SLIP_RELAX_INPUT_S);
    [
        Complex::new(1.0, 0.0),
        lag(w, SLIP_BASIS_S[0]),
        lag(w, SLIP_BASIS_S[1]),
        input * lag(w, SLIP_RELAX_M[0] / v_e(v)),
        input * lag(w, SLIP_RELAX_M[1] / v_e(v)),
    ]
}

fn grid() -> impl Iterator<Item = (f64, f64)> {
    (0..N_V).flat_map(|i| {
        let v = V_RANGE.0 + (V_RANGE.1 - V_RANGE.0) * i as f64 / (N_V - 1) as f64;
        (0..N_W).map(move |j| (W_MAX * j as f64 / (N_W - 1) as f64, v))
    })
}

/// The gains that fit the unit lag `tau_0 + L / v_e` best (least squares
/// in lateral velocity, so weighted by `v`), and the fit's largest error in
/// lateral velocity over the slip velocity at 10 m/s.
pub fn fit(tau0_s: f64, relax_m: f64) -> (SlipGains, f64) {
    let target = |w: f64, v: f64| lag(w, tau0_s + relax_m / v_e(v));
    let mut ata = SlipCov::zeros();
    let mut atb = SlipGains::zeros();
    for (w, v) in grid() {
        let a = basis(w, v);
        let b = target(w, v);
        for i in 0..N_SLIP {
            for j in 0..N_SLIP {
                ata[(i, j)] += v * v * (a[i].conj() * a[j]).re;
            }
            atb[i] += v * v * (a[i].conj() * b).re;
        }
    }
    // A ridge far below the fit's scale keeps the solve regular where two
    // responses are alike (w = 0).
    let ridge = 1e-10 * ata.trace();
    ata += SlipCov::identity() * ridge;
    let x = ata
        .cholesky()
        .expect("the normal equations of a ridged fit are positive definite")
        .solve(&atb);
    let err = grid()
        .map(|(w, v)| {
            let a = basis(w, v);
            let fitted: Complex<f64> = (0..N_SLIP).map(|i| a[i] * x[i]).sum();
            (fitted - target(w, v)).norm() * v
        })
        .fold(0.0, f64::max);
    (x, err / 10.0)
}

/// The prior covariance of the five gains, (L.3d): `sigma_k^2` times the
/// family's mean of `c c^T` over its grid of `(tau_0, L)`, plus
/// `(FLOOR sigma_k)^2` on the diagonal.
pub fn prior(sigma_k: f64) -> SlipCov {
    unit_prior() * (sigma_k * sigma_k)
}

/// [`prior`] for a unit gain sigma. Its fits are made once per process, the
/// first time it is asked for ([`crate::navigator::Navigator::new`] asks, so
/// that the end of the alignment, in the IMU push, does not make them).
pub fn unit_prior() -> &'static SlipCov {
    static UNIT: OnceLock<SlipCov> = OnceLock::new();
    UNIT.get_or_init(|| {
        let mut m = SlipCov::zeros();
        let step = |r: (f64, f64), i: usize| r.0 + (r.1 - r.0) * i as f64 / (N_FAMILY - 1) as f64;
        for i in 0..N_FAMILY {
            for j in 0..N_FAMILY {
                let (c, _) = fit(step(FAMILY_LAG_S, i), step(FAMILY_RELAX_M, j));
                m += c * c.transpose();
            }
        }
        m /= (N_FAMILY * N_FAMILY) as f64;
        m + SlipCov::identity() * (FLOOR * FLOOR)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_basis_spans_the_family_and_a_lag_fits_its_own_gains() {
        let grid = |n: usize, r: (f64, f64)| -> Vec<f64> {
            (0..n)
                .map(|i| r.0 + (r.1 - r.0) * i as f64 / (n - 1) as f64)
                .collect()
        };
        // Lags fixed in time (T.12) and over a distance (T.12a): a few %
        // of the slip velocity (L.3a); their sums, to 10 % at the corner.
        for (tau0, l, bound) in grid(10, (0.05, 0.5))
            .into_iter()
            .map(|t| (t, 0.0, 0.06))
            .chain(grid(13, (0.3, 1.5)).into_iter().map(|l| (0.0, l, 0.06)))
            .chain([(0.25, 0.8, 0.06), (0.5, 1.5, 0.10)])
        {
            let (c, err) = fit(tau0, l);
            assert!(err < bound, "tau0 {tau0} L {l}: fit error {err}");
            // The gains sum to the lag's static gain, 1.
            assert!(
                (c.sum() - 1.0).abs() < 0.05,
                "tau0 {tau0} L {l}: sum {}",
                c.sum()
            );
        }
        // The basis's own responses are fitted exactly.
        let (c, err) = fit(SLIP_BASIS_S[1], 0.0);
        assert!(err < 1e-6 && (c[2] - 1.0).abs() < 1e-6, "{c} {err}");
    }

    #[test]
    fn the_prior_holds_the_family_and_weighs_against_band_passes() {
        let sigma = 0.5f64.to_radians();
        let p = prior(sigma);
        assert!((p - p.transpose()).abs().max() < 1e-18);
        let info = p.cholesky().expect("positive definite").inverse();
        let d2 = |c: &SlipGains| (c.transpose() * info * c)[(0, 0)];
        // Every lag of the family at the top of the gain's range is inside
        // the prior's 99.9 % (chi-square, 5 dof: 20.5).
        for tau0 in [0.0, 0.05, 0.1, 0.25, 0.5] {
            for l in [0.0, 0.3, 0.8, 1.5] {
                let (c, _) = fit(tau0, l);
                let m = d2(&(c * sigma));
                assert!(m < 20.5, "tau0 {tau0} L {l}: {m}");
            }
        }
        // Two gains of opposite signs (a band-pass of a_lat) are at least
        // three times as far out as under independent priors of the same
        // sigma (where their distance squared is 2): the direct term
        // against the first time lag (measured 22.5), the first time lag
        // against the first lag over distance (7.5).
        for b in [[1.0, -1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, -1.0, 0.0]] {
            let m = d2(&(SlipGains::from(b) * sigma));
            assert!(m > 6.0, "{b:?}: {m}");
        }
    }
}
