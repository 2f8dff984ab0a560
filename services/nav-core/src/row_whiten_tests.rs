//! Unit tests of `row_whiten.rs`: prewhitening of the NHC rows (L.10h).
use super::*;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

const DT: f64 = 0.1;

/// Feed `secs` of AR(2) noise `(a1, a2)` of innovation sigma `s_w` in the
/// NHC rows (no state: `H = 0`, no feedback), one update every 0.1 s, to a
/// whitener of order `p`.
fn fed(p: usize, a1: f64, a2: f64, s_w: f64, secs: f64) -> Whitener {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut w = Whitener::new(WhitenConfig {
        window_s: 1e5,
        order: p,
        ..WhitenConfig::default()
    });
    let (mut n1, mut n2) = (0.0, 0.0);
    let zero = XVec::zeros();
    for k in 0..(secs / DT) as u32 {
        let g: f64 = StandardNormal.sample(&mut rng);
        let n = a1 * n1 + a2 * n2 + s_w * g;
        (n2, n1) = (n1, n);
        let z = Vec3::new(n, 0.0, -n);
        w.push(
            f64::from(k) * DT,
            &z,
            &HMat::zeros(),
            &[0.0; 3],
            Some(&zero),
            true,
        );
    }
    w
}

/// A 1.5 Hz mode at 10 Hz updates, damping about 0.3: poles at radius
/// 0.75, angle 0.94 rad.
fn mode() -> (f64, f64) {
    let (r, th) = (0.75f64, 0.94f64);
    (2.0 * r * th.cos(), -r * r)
}

#[test]
fn the_ar2_coefficients_of_a_resonant_row_are_measured() {
    let (a1, a2) = mode();
    for p in [2, 4] {
        let w = fed(p, a1, a2, 0.003, 20_000.0);
        for i in [0, 2] {
            let q = w.predictors(i).expect("measured");
            let phi = q.phi[p];
            assert!(
                (phi[0] - a1).abs() < 0.03 && (phi[1] - a2).abs() < 0.03,
                "{phi:?}"
            );
            // Of an AR(2) process the higher lags weigh nothing.
            assert!(phi[2..].iter().all(|a| a.abs() < 0.03), "{phi:?}");
            // The steady innovation variance is s_w^2.
            let s_w2 = w.c[0][i] * q.v[p];
            assert!((s_w2 / 9e-6 - 1.0).abs() < 0.05, "{s_w2}");
            // The order-1 predictor is rho1 with variance 1 - rho1^2.
            let r1 = w.c[1][i] / w.c[0][i];
            assert!((q.phi[1][0] - r1).abs() < 1e-12 && (q.v[1] - (1.0 - r1 * r1)).abs() < 1e-12);
        }
        // The LDV row is not whitened.
        assert!(w.predictors(1).is_none());
    }
}

#[test]
fn nothing_is_whitened_before_a_minute_of_updates_and_white_rows_stay_as_they_are() {
    assert!(fed(2, 0.5, 0.2, 0.003, 50.0).predictors(0).is_none());
    let q = fed(2, 0.5, 0.2, 0.003, 70.0)
        .predictors(0)
        .expect("a minute in");
    assert!(q.phi[2][0] > 0.3);
    let q = fed(2, 0.0, 0.0, 0.003, 20_000.0)
        .predictors(0)
        .expect("measured");
    assert!(
        q.phi[2][0].abs() < 0.03 && q.phi[2][1].abs() < 0.03,
        "{:?}",
        q.phi[2]
    );
}

#[test]
fn a_row_close_to_a_unit_root_is_kept_stationary() {
    // A random walk: rho1 -> 1; the reflection coefficients are held within
    // max_rho, so the whitening filter stays stable.
    let w = fed(2, 1.0, 0.0, 0.003, 2_000.0);
    let q = w.predictors(0).expect("measured");
    assert!(q.phi[1][0] <= 0.98 && q.v[2] > 0.0, "{:?} {:?}", q.phi, q.v);
}

/// Noise-free rows `z_k = H_k x_k` of a constant error corrected by
/// feedback: the whitened row must be `H' x` of the error as it is now,
/// the past rows corrected by every feedback since they were taken.
#[test]
fn the_past_rows_follow_the_feedback_so_the_whitened_row_sees_the_error_of_now() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut w = fed(2, 1.2, -0.5, 0.003, 100.0);
    let q = w.predictors(0).expect("measured");
    assert!(q.phi[2][0] > 1.0 && q.phi[2][1] < -0.3);
    let mut x = XVec::from_fn(|_, _| rng.gen_range(-1.0..1.0));
    let t0 = 100.0;
    for k in 0..6 {
        let h = HMat::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let z = h * x;
        let t = t0 + f64::from(k) * DT;
        let wh = w.whiten(t, &z, &h, true);
        if k >= 2 {
            assert!(wh.steady);
            let want = wh.h * x;
            assert!((wh.z - want).norm() < 1e-12, "{k}: {} vs {}", wh.z, want);
            assert!(wh.z[0] != z[0] && wh.z[1] == z[1]);
        }
        let dx = XVec::from_fn(|_, _| rng.gen_range(-0.1..0.1));
        w.push(t, &z, &h, &[0.0; 3], Some(&dx), true);
        x -= dx;
    }
    // x moved by the feedback five times: the check above fails without the
    // past rows' correction.
}

#[test]
fn a_gap_a_gated_update_or_a_short_one_starts_a_new_history() {
    let mut w = fed(2, 1.2, -0.5, 0.003, 100.0);
    let q = w.predictors(0).expect("measured");
    let z = Vec3::new(0.01, 0.02, 0.03);
    let h = HMat::zeros();
    let zero = XVec::zeros();
    let t = 100.0;
    // Right after the feed: steady.
    assert!(w.whiten(t, &z, &h, true).steady);
    // A short update: raw, with the marginal variance c0.
    let s = w.whiten(t, &z, &h, false);
    assert!(!s.steady && s.z == z);
    assert!((s.var_scale[0] - 1.0 / q.v[2]).abs() < 1e-12 && s.var_scale[1] == 1.0);
    // A gap of 0.5 s: the same.
    assert!(!w.whiten(t + 0.4, &z, &h, true).steady);
    // A gated update (no feedback) restarts; the next has one past row:
    // the order-1 predictor with variance c0 (1 - rho1^2).
    w.push(t, &z, &h, &[0.0; 3], None, true);
    assert!(!w.whiten(t + DT, &z, &h, true).steady);
    w.push(t + DT, &z, &h, &[0.0; 3], Some(&zero), true);
    let one = w.whiten(t + 2.0 * DT, &z, &h, true);
    assert!(!one.steady);
    // (The gated update's residual entered the averages.)
    let q = w.predictors(0).expect("measured");
    assert!((one.z[0] - z[0] * (1.0 - q.phi[1][0])).abs() < 1e-15);
    assert!((one.var_scale[0] - q.v[1] / q.v[2]).abs() < 1e-12);
    w.push(t + 2.0 * DT, &z, &h, &[0.0; 3], Some(&zero), true);
    assert!(w.whiten(t + 3.0 * DT, &z, &h, true).steady);
    // A restart (a stop's zero-velocity update, a lock-out).
    w.restart();
    assert!(!w.whiten(t + 4.0 * DT, &z, &h, true).steady);
}
