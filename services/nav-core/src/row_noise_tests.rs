//! Unit tests of `row_noise.rs`: the measured row noise (L.10a)-(L.10g), (L.15b).

use super::*;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// Residuals of first-order Gauss-Markov noise with correlation time
/// `tau` at 100 Hz: the factor must come out near `2 tau f - 1`
/// (the integrated autocorrelation `(1 + rho) / (1 - rho)`). The prior
/// factor is 1 here: the (L.10e) prior keeps a share of `9 / 209` of the
/// 20 s scale after its 200 blocks, which is not what this measures.
fn factor_of(tau: f64) -> f64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut rn = RowNoise::new(
        RowNoiseConfig {
            window_s: 2000.0,
            block_s: [5.0, 10.0, 20.0],
            block_window_s: [2000.0, 2000.0, 4000.0],
            prior_factor_nhc: 1.0,
            ..Default::default()
        },
        [0.001; 3],
    );
    let dt = 0.01;
    let rho: f64 = if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
    let mut x = 0.0;
    for k in 0..400_000 {
        let g: f64 = StandardNormal.sample(&mut rng);
        x = rho * x + (1.0 - rho * rho).sqrt() * 0.02 * g;
        rn.push(k as f64 * dt, &[x; 3], &[0.0; 3], &[1.0; 3]);
    }
    let rep = rn.report();
    assert!((rep.white_sigma_mps[0] / 0.02 - 1.0).abs() < 0.1, "{rep:?}");
    rep.factor[0]
}

/// The report's factor per block length (L.10f): the row's factor is the
/// largest of them (at least 1), the lengths those configured.
#[test]
fn the_rows_factor_is_the_largest_of_its_block_lengths() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let cfg = RowNoiseConfig::default();
    let mut rn = RowNoise::new(cfg, [0.012; 3]);
    let rho: f64 = (-0.02f64 / 0.5).exp();
    let mut x = 0.0;
    for k in 0..60_000u32 {
        let g: f64 = StandardNormal.sample(&mut rng);
        x = rho * x + (1.0 - rho * rho).sqrt() * 0.01 * g;
        rn.push(
            f64::from(k) * 0.02,
            &[x, 0.002 * g, x],
            &[0.0; 3],
            &[2e-4; 3],
        );
    }
    let rep = rn.report();
    assert_eq!(rep.block_s, cfg.block_s);
    for i in 0..3 {
        let largest = rep.scale_factor[i].iter().fold(1.0f64, |a, &b| a.max(b));
        assert!(rep.scale_factor[i].iter().all(|&f| f > 0.0), "{rep:?}");
        assert_eq!(rep.factor[i], largest.min(cfg.max_factor), "row {i}");
    }
    assert!(rep.factor[0] > 3.0, "a correlated row: {rep:?}");
}

#[test]
fn white_residuals_give_factor_one_and_correlated_the_integrated_time() {
    assert!((factor_of(0.0) - 1.0).abs() < 0.2);
    for tau in [0.1f64, 0.3] {
        let rho = (-0.01 / tau).exp();
        let expect = (1.0 + rho) / (1.0 - rho);
        let f = factor_of(tau);
        assert!(
            (f / expect - 1.0).abs() < 0.25,
            "tau {tau}: {f} vs {expect}"
        );
    }
}

/// (L.15b): the same Gauss-Markov residuals fused one by one at 100 Hz
/// and as means of pairs at 50 Hz give the same noise power per second,
/// `W F dt`: the pairs' white variance drops, their factor halves.
#[test]
fn pairs_at_50_hz_measure_the_same_noise_density_as_readings_at_100() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let cfg = RowNoiseConfig {
        window_s: 2000.0,
        block_s: [5.0, 10.0, 20.0],
        block_window_s: [2000.0, 2000.0, 4000.0],
        ..Default::default()
    };
    let (mut one, mut two) = (
        RowNoise::new(cfg, [0.001; 3]),
        RowNoise::new(cfg, [0.001; 3]),
    );
    let rho: f64 = (-0.01f64 / 0.05).exp();
    let (mut x, mut prev) = (0.0, 0.0);
    for k in 0..400_000u32 {
        let g: f64 = StandardNormal.sample(&mut rng);
        x = rho * x + (1.0 - rho * rho).sqrt() * 0.02 * g;
        let t = f64::from(k) * 0.01;
        one.push(t, &[x; 3], &[0.0; 3], &[1.0; 3]);
        if k % 2 == 1 {
            let m = 0.5 * (prev + x);
            two.push(t, &[m; 3], &[0.0; 3], &[1.0; 3]);
        }
        prev = x;
    }
    let density = |rn: &RowNoise, dt: f64| rn.variance(0, 0.0) * dt;
    let (d1, d2) = (density(&one, 0.01), density(&two, 0.02));
    let (f1, f2) = (one.report().factor[0], two.report().factor[0]);
    println!("W F dt: {d1:.3e} at 100 Hz (factor {f1:.2}), {d2:.3e} in pairs at 50 Hz ({f2:.2})");
    assert!((d2 / d1 - 1.0).abs() < 0.1, "density {d1:e} vs {d2:e}");
    assert!(f2 < 0.7 * f1, "factors {f1} at 100 Hz, {f2} at 50 Hz");
}

/// (L.10e): residuals whose state part dwarfs the noise (the first
/// seconds of driving, the calibration still at its prior) must not
/// enter the noise statistics: `r^2 - hph` of them is mostly negative,
/// and averaged over minutes it held the rows at zero white noise for
/// 500 s of a 900 s drive.
#[test]
fn residuals_dominated_by_the_state_part_are_left_out() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let floor = 0.012;
    let mut rn = RowNoise::new(RowNoiseConfig::default(), [floor; 3]);
    let mut t = 0.0;
    let mut push = |rn: &mut RowNoise, sigma: f64, hph: f64| {
        let g: f64 = StandardNormal.sample(&mut rng);
        let r = sigma * g;
        rn.push(t, &[r; 3], &[hph; 3], &[hph + floor * floor; 3]);
        t += 0.01;
    };
    // 3 s with a state part of 10 cm/s and a small residual.
    for _ in 0..300 {
        push(&mut rn, 0.01, 0.01);
    }
    let early = rn.report();
    assert_eq!(early.white_sigma_mps, [floor; 3], "{early:?}");
    // Then 60 s of 3 cm/s white residuals with a settled state.
    for _ in 0..6000 {
        push(&mut rn, 0.03, 1e-8);
    }
    let rep = rn.report();
    for i in 0..3 {
        assert!(
            rep.white_sigma_mps[i] > floor && rep.white_sigma_mps[i] < 0.03,
            "{rep:?}"
        );
    }
}

/// (L.10e): a scale's ratio is used once `min_blocks` blocks are in
/// its average, the prior's `prior_blocks` among them; the NHC rows'
/// prior then pulls the first, noisy ratios towards a real car's, and
/// white residuals bring the factor down as blocks accumulate.
#[test]
fn the_prior_factor_joins_the_first_blocks_and_fades() {
    let cfg = RowNoiseConfig::default();
    let mut rn = RowNoise::new(cfg, [0.012, 0.002, 0.012]);
    assert_eq!([rn.factor(0), rn.factor(1), rn.factor(2)], [1.0; 3]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut k = 0u32;
    let mut push = |rn: &mut RowNoise, n: u32| {
        for _ in 0..n {
            let g: f64 = StandardNormal.sample(&mut rng);
            let r = [0.012 * g, 0.002 * g, 0.012 * g];
            rn.push(f64::from(k) * 0.01, &r, &[0.0; 3], &[2e-4; 3]);
            k += 1;
        }
    };
    // min_blocks - prior_blocks one-second blocks closed (the next
    // sample closes the last one).
    let measured = cfg.min_blocks - cfg.prior_blocks;
    push(&mut rn, 100 * measured + 1);
    let p = f64::from(cfg.prior_blocks) / f64::from(cfg.min_blocks);
    let expect = p * cfg.prior_factor_nhc + (1.0 - p);
    for i in [0, 2] {
        assert!(
            (rn.factor(i) / expect - 1.0).abs() < 0.5,
            "row {i}: {}",
            rn.factor(i)
        );
    }
    assert!(rn.factor(1) < 2.0, "{}", rn.factor(1));
    push(&mut rn, 60_000);
    for i in 0..3 {
        assert!(rn.factor(i) < 2.0, "row {i}: {}", rn.factor(i));
    }
}

#[test]
fn disabled_gives_the_configured_noise() {
    let rn = RowNoise::new(
        RowNoiseConfig {
            enabled: false,
            ..Default::default()
        },
        [0.02; 3],
    );
    assert_eq!(rn.variance(0, 4e-4), 4e-4);
    assert_eq!(rn.factor(2), 1.0);
}

/// Residuals like a suspension's: the vertical velocity of a damped
/// oscillator (1.5 Hz, damping 0.4) driven by white road noise, plus a small
/// white part, as update means at 50 Hz. Returns the residuals.
fn suspension_residuals(n: usize) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let (w, zeta, h) = (2.0 * std::f64::consts::PI * 1.5, 0.4, 0.001);
    let (mut x, mut v) = (0.0f64, 0.0f64);
    (0..n)
        .map(|_| {
            // 20 sub-steps of 1 ms (semi-implicit Euler) per 20 ms update.
            let mut mean = 0.0;
            for _ in 0..20 {
                let g: f64 = StandardNormal.sample(&mut rng);
                v += h * (-w * w * x - 2.0 * zeta * w * v) + 0.05 * h.sqrt() * g;
                x += h * v;
                mean += v / 20.0;
            }
            let g: f64 = StandardNormal.sample(&mut rng);
            mean + 0.001 * g
        })
        .collect()
}

/// The true variance factor of a coefficient fitted to residuals `r` with a
/// regressor `cos(2 pi f t)` at `dt`: `sum_l C(l) cos(2 pi f l dt)`, the
/// residuals' autocovariance summed over 4 s of lags with the regressor's.
fn variance_at(r: &[f64], dt: f64, f: f64) -> f64 {
    let lags = (4.0 / dt) as usize;
    let n = r.len() - lags;
    (0..lags)
        .map(|l| {
            let c: f64 = (0..n).map(|k| r[k] * r[k + l]).sum::<f64>() / n as f64;
            let wgt = if l == 0 { 1.0 } else { 2.0 };
            wgt * c * (2.0 * std::f64::consts::PI * f * l as f64 * dt).cos()
        })
        .sum()
}

/// (L.10f): a fit to a regressor in the suspension's band (a roll or pitch
/// rate at 1-3 Hz) is claimed with a variance of at least 0.3 of what these
/// residuals give it (a third at the mode's 1.5 Hz peak, which a batch mean
/// of any length averages with its flanks); with the 1 s and 8 s blocks
/// alone it was claimed 11 times better than the data allow.
#[test]
fn suspension_band_noise_is_measured_at_its_band() {
    let r = suspension_residuals(100_000);
    let claim = |block_s: [f64; SCALES]| {
        let mut rn = RowNoise::new(
            RowNoiseConfig {
                block_s,
                ..Default::default()
            },
            [1e-4; 3],
        );
        for (k, x) in r.iter().enumerate() {
            rn.push(k as f64 * 0.02, &[*x; 3], &[0.0; 3], &[1.0; 3]);
        }
        rn.variance(0, 0.0)
    };
    let (now, before) = (
        claim(RowNoiseConfig::default().block_s),
        claim([1.0, 1.0, 8.0]),
    );
    for f in [1.0, 1.5, 2.0, 2.5, 3.0] {
        let v = variance_at(&r, 0.02, f);
        println!(
            "{f} Hz: claimed / true variance {:.2} (1 s and 8 s blocks only: {:.2})",
            now / v,
            before / v
        );
        assert!(now / v > 0.3, "{f} Hz: {now:e} against {v:e}");
    }
    let peak = variance_at(&r, 0.02, 1.5);
    assert!(before / peak < 0.12, "{before:e} against {peak:e}");
}

/// (L.10g): residuals growing with speed in the forward row (a scale error
/// held with a small sigma) raise that row's variance to at most
/// `max_sigma_ratio^2` times its data sheet's, so the gate still sees
/// them; the NHC rows are not bounded so (their noise is the car's), and
/// the report says the forward row's measured power exceeds what is used.
#[test]
fn the_ldv_row_cannot_take_a_scale_error_for_noise() {
    let cfg = RowNoiseConfig::default();
    let floor = 0.002;
    let mut rn = RowNoise::new(cfg, [floor; 3]);
    // 60 s at 50 Hz of a 2 % scale error at 1-12 m/s (0.02-0.24 m/s), the
    // state part negligible; S as the filter would have it.
    for k in 0..3000u32 {
        let t = f64::from(k) * 0.02;
        let r = 0.02 * (1.0 + (t / 5.0).min(11.0));
        let s: [f64; 3] = std::array::from_fn(|i| rn.variance(i, floor * floor));
        rn.push(t, &[r; 3], &[0.0; 3], &s);
    }
    let ratio = cfg.max_sigma_ratio[LDV_ROW];
    let cap = ratio * ratio * floor * floor;
    assert_eq!(rn.variance(LDV_ROW, floor * floor), cap);
    for i in [0, 2] {
        assert!(rn.variance(i, floor * floor) > 100.0 * cap, "row {i}");
    }
    let rep = rn.report();
    assert!(rep.power_ratio[LDV_ROW] > MISMATCH_NIS, "{rep:?}");
}

/// White residuals of `sigma_r` per row for 3000 s at 50 Hz, the state
/// part negligible, into rows configured at 12 mm/s; the rows' variances.
fn variances_after_quiet_rows(cfg: RowNoiseConfig, sigma_r: [f64; 3]) -> [f64; 3] {
    let floor = 0.012f64.powi(2);
    let mut rn = RowNoise::new(cfg, [0.012; 3]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for k in 0..150_000u32 {
        let t = f64::from(k) * 0.02;
        let r: [f64; 3] = std::array::from_fn(|i| {
            let g: f64 = StandardNormal.sample(&mut rng);
            sigma_r[i] * g
        });
        let s: [f64; 3] = std::array::from_fn(|i| rn.variance(i, floor));
        rn.push(t, &r, &[0.0; 3], &s);
    }
    std::array::from_fn(|i| rn.variance(i, floor))
}

/// (L.10c): a row whose residuals are quieter than its configured sigma
/// (the start's noise, (L.10e)) is given their measured noise, down to
/// `min_sigma_ratio` times that sigma; a row whose ratio is 1 (the LDV's,
/// and by default the vertical one) never goes below its configured sigma.
#[test]
fn the_measured_noise_may_go_below_the_configured_down_to_the_floor() {
    let floor = 0.012f64.powi(2);
    let m = 1.0 / 6.0;
    let cfg = RowNoiseConfig {
        min_sigma_ratio: [m, 1.0, m],
        ..Default::default()
    };
    // 0.5 mm/s lateral (below the floor's 2 mm/s), 4 mm/s vertical.
    let v = variances_after_quiet_rows(cfg, [0.0005, 0.0005, 0.004]);
    assert_eq!(v[0], m * m * floor);
    assert_eq!(v[LDV_ROW], floor);
    assert!(v[2] > 1.2e-5 && v[2] < 3.0e-5, "vertical {}", v[2]);
    // The default: the lateral row measured, the vertical row at its
    // configured sigma.
    let d = RowNoiseConfig::default();
    assert_eq!(d.min_sigma_ratio, [m, 1.0, 1.0]);
    let v = variances_after_quiet_rows(d, [0.004, 0.0005, 0.0005]);
    assert!(v[0] > 1.2e-5 && v[0] < 3.0e-5, "lateral {}", v[0]);
    assert_eq!([v[LDV_ROW], v[2]], [floor; 2]);
}

/// (L.10e) the prior is worth `prior_blocks` blocks of the factor, not of
/// the power: a row six times quieter than its configured sigma sheds it
/// as a noisy one does. After 600 s its longest blocks' factor is under 2
/// (it was so for the 8 s blocks before the 3 s ones, too); weighed as a
/// power (the prior's `10 sigma_c^2` against the car's `sigma_c^2 / 36`)
/// it was 7.96.
#[test]
fn a_quiet_row_sheds_the_prior_factor_as_a_noisy_one_does() {
    let cfg = RowNoiseConfig::default();
    let mut rn = RowNoise::new(cfg, [0.012; 3]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for k in 0..30_000u32 {
        let g: f64 = StandardNormal.sample(&mut rng);
        let r = [0.002 * g, 0.0, 0.002 * g];
        rn.push(f64::from(k) * 0.02, &r, &[0.0; 3], &[2e-4; 3]);
    }
    for i in [0, 2] {
        assert!(rn.factor(i) < 2.0, "row {i}: {}", rn.factor(i));
    }
}
