//! Colour-aware noise of the three LDV/NHC rows, eq. (L.10a)-(L.10e) of
//! `docs/ldv-filter.md`: a real car's NHC violations (suspension modes, slip
//! transients, road noise) are correlated over tenths of a second to
//! seconds, but arrive at 100 Hz. Fused as white noise they make sigma
//! shrink far below the error. Each row's residuals are measured online:
//! their white variance (L.10a) and their integrated correlation from batch
//! means over blocks (L.10b); the row noise is the white variance times that
//! factor (L.10c), so the information per second is what the data carry.
//! The batch means themselves are `row_blocks.rs`. Pure, fixed-size, no
//! allocation.

use crate::row_blocks::Blocks;

/// A row's mean normalised residual, or its measured noise power over the
/// variance the filter gives it, above this says the car violates the
/// model more than the filter assumes (MODEL_MISMATCH).
pub const MISMATCH_NIS: f64 = 3.0;

/// Settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowNoiseConfig {
    /// Measure and apply (false: the configured white noise, as the paper).
    pub enabled: bool,
    /// Memory of the running averages of the samples and the short blocks, s.
    pub window_s: f64,
    /// Short block length of the batch means, s.
    pub block_s: f64,
    /// Long block length, s (correlations over a manoeuvre).
    pub long_block_s: f64,
    /// Memory of the long blocks' average, s.
    pub long_window_s: f64,
    /// Largest inflation factor.
    pub max_factor: f64,
    /// Blocks of a length before its ratio is used.
    pub min_blocks: u32,
    /// Prior correlation factor of the NHC rows (L.10e): what a real car's
    /// NHC violations are like, averaged with the first measured blocks of
    /// this car (10 = correlated over about 50 ms at 100 Hz; the family of
    /// cars measures 3-15). The LDV row's prior is 1 (white, the data
    /// sheet's noise).
    pub prior_factor_nhc: f64,
    /// Weight of that prior in blocks of each length; they count towards
    /// `min_blocks`.
    pub prior_blocks: u32,
}

impl Default for RowNoiseConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            window_s: 120.0,
            block_s: 1.0,
            long_block_s: 8.0,
            long_window_s: 400.0,
            max_factor: 1000.0,
            min_blocks: 10,
            prior_factor_nhc: 10.0,
            prior_blocks: 9,
        }
    }
}

/// What the rows look like (m axes: lateral, forward, vertical).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RowNoiseReport {
    /// White (sample) sigma of each row, m/s (L.10a).
    pub white_sigma_mps: [f64; 3],
    /// Integrated correlation factor of each row (1 = white) (L.10b), as
    /// measured (also when it is not applied).
    pub factor: [f64; 3],
    /// Each row's measured noise power `W F` over the variance the filter
    /// gave it (L.10c): above 1 the filter counts the row's information
    /// more often than the data carry it.
    pub power_ratio: [f64; 3],
    /// Mean normalised residual `r^2 / S` of each row over the window (about
    /// 1 when the row's total noise model is right; well above 1 = the car
    /// violates the model more than the filter assumes).
    pub mean_nis_row: [f64; 3],
    /// Short blocks measured so far.
    pub blocks: u64,
}

impl RowNoiseReport {
    /// Whether some row's residuals exceed what the filter assumes
    /// (mean `r^2/S` above [`MISMATCH_NIS`]), once a minute of blocks is in.
    pub fn model_mismatch(&self) -> bool {
        self.blocks >= 60
            && (0..3)
                .any(|i| self.mean_nis_row[i] > MISMATCH_NIS || self.power_ratio[i] > MISMATCH_NIS)
    }
}

/// Running statistics of the row residuals (measured with the option off
/// too, for the diagnostics; only applied when on).
#[derive(Debug, Clone)]
pub struct RowNoise {
    cfg: RowNoiseConfig,
    /// Configured white variances, (m/s)^2.
    floor: [f64; 3],
    /// EWMA of `r^2 - hph` per row.
    white: [f64; 3],
    /// EWMA of `r^2 / S` per row.
    nis: [f64; 3],
    /// EWMA of the variance the filter used, `S - hph`, per row.
    r_used: [f64; 3],
    scales: [Blocks; 2],
    last_t: f64,
    seen: u64,
}

impl RowNoise {
    /// New, with the configured white sigmas of the rows (lateral, forward,
    /// vertical) of one update (one reading, or the mean of two (L.15b)).
    /// The averages run over time, not counts: the same at any update rate.
    pub fn new(cfg: RowNoiseConfig, sigma: [f64; 3]) -> Self {
        let floor = sigma.map(|s| s * s);
        let f = cfg.prior_factor_nhc;
        let prior = [f, 1.0, f];
        Self {
            cfg,
            floor,
            // (L.10e) the rows start at their configured noise.
            white: floor,
            nis: [1.0; 3],
            r_used: [0.0; 3],
            scales: [
                Blocks::new(cfg.block_s, cfg.window_s, &floor, &prior, cfg.prior_blocks),
                Blocks::new(
                    cfg.long_block_s,
                    cfg.long_window_s,
                    &floor,
                    &prior,
                    cfg.prior_blocks,
                ),
            ],
            last_t: f64::NAN,
            seen: 0,
        }
    }

    /// Variance of row `i` for the next update, (m/s)^2, eq. (L.10c):
    /// `max(floor_i, white_i * factor_i)`, the measured noise power of the
    /// row, never below `floor_i`, the row's configured white variance at
    /// this reading (the LDV row's depends on speed).
    pub fn variance(&self, i: usize, floor_i: f64) -> f64 {
        if !self.cfg.enabled {
            return floor_i;
        }
        floor_i.max(self.white[i].max(0.0) * self.factor(i))
    }

    /// Integrated correlation factor of row `i` as applied (1 when off).
    pub fn factor(&self, i: usize) -> f64 {
        if self.cfg.enabled {
            self.measured_factor(i)
        } else {
            1.0
        }
    }

    /// Integrated correlation factor of row `i`, eq. (L.10b): the larger of
    /// the short and the long blocks' batch-mean ratios.
    pub fn measured_factor(&self, i: usize) -> f64 {
        let mut f: f64 = 1.0;
        for b in &self.scales {
            if let Some(r) = b.ratio(i, self.floor[i], self.cfg.min_blocks) {
                f = f.max(r);
            }
        }
        f.min(self.cfg.max_factor)
    }

    /// Take one update's residuals `r` and the state part `hph` of their
    /// variance (m axes, diagonal) and the total `s` (also for a gated
    /// reading: its residual is clipped at 3 sigma so an outlier weighs
    /// little, but a car the model underrates is seen), at time `t_s`.
    pub fn push(&mut self, t_s: f64, r: &[f64; 3], hph: &[f64; 3], s: &[f64; 3]) {
        if !t_s.is_finite() {
            return;
        }
        let ok = (0..3).all(|i| r[i].is_finite() && hph[i].is_finite() && s[i] > 0.0);
        if !ok {
            return;
        }
        let rc: [f64; 3] = std::array::from_fn(|i| {
            let lim = 3.0 * s[i].sqrt();
            r[i].clamp(-lim, lim)
        });
        // The weight of one update in an average over `window_s`: its
        // interval (at most a gap's 0.2 s; a nominal 10 ms for the first).
        let dt = t_s - self.last_t;
        let dt = if dt.is_finite() {
            dt.clamp(0.0, 0.2)
        } else {
            0.01
        };
        let a = (dt / self.cfg.window_s).min(1.0);
        let w = if self.seen == 0 { 1.0 } else { a };
        for i in 0..3 {
            // (L.10e) the white variance only from residuals whose state
            // part is below the row's configured variance: before the
            // states settle, `r^2 - hph` is the noise of a large number
            // minus a large number, mostly negative, and an average over
            // minutes would remember it for minutes.
            if hph[i] <= self.floor[i] {
                self.white[i] += a * ((rc[i] * rc[i] - hph[i]) - self.white[i]);
            }
            self.nis[i] += w * (rc[i] * rc[i] / s[i] - self.nis[i]);
            self.r_used[i] += w * ((s[i] - hph[i]) - self.r_used[i]);
        }
        // More than 0.2 s since the last reading, or the first one (NaN).
        let gap = (t_s - self.last_t).is_nan() || t_s - self.last_t > 0.2;
        let floor = self.floor;
        for b in &mut self.scales {
            b.push(t_s, gap, &rc, hph, &floor);
        }
        self.last_t = t_s;
        self.seen += 1;
    }

    /// The current picture.
    pub fn report(&self) -> RowNoiseReport {
        RowNoiseReport {
            white_sigma_mps: std::array::from_fn(|i| self.white[i].max(0.0).sqrt()),
            factor: std::array::from_fn(|i| self.measured_factor(i)),
            power_ratio: std::array::from_fn(|i| {
                self.white[i].max(0.0) * self.measured_factor(i) / self.r_used[i].max(1e-12)
            }),
            mean_nis_row: self.nis,
            blocks: self.scales[0].closed(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// Residuals of first-order Gauss-Markov noise with correlation time
    /// `tau` at 100 Hz: the factor must come out near `2 tau f - 1`
    /// (the integrated autocorrelation `(1 + rho) / (1 - rho)`).
    fn factor_of(tau: f64) -> f64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut rn = RowNoise::new(
            RowNoiseConfig {
                window_s: 2000.0,
                block_s: 10.0,
                long_block_s: 20.0,
                long_window_s: 4000.0,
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
            block_s: 10.0,
            long_block_s: 20.0,
            long_window_s: 4000.0,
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
        println!(
            "W F dt: {d1:.3e} at 100 Hz (factor {f1:.2}), {d2:.3e} in pairs at 50 Hz ({f2:.2})"
        );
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
}
