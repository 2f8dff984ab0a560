//! Colour-aware noise of the three LDV/NHC rows, eq. (L.10a)-(L.10g) of
//! `docs/ldv-filter.md`: a real car's NHC violations (suspension modes, slip
//! transients, road noise) are correlated over tenths of a second to
//! seconds, but arrive at 100 Hz. Fused as white noise they make sigma
//! shrink far below the error. Each row's residuals are measured online:
//! their white variance (L.10a) and their integrated correlation from batch
//! means over blocks of three lengths, the shortest for the suspension's band
//! (L.10b), (L.10f); the row noise is the white variance times that factor
//! (L.10c), so the information per second is what the data carry.
//! The batch means themselves are `row_blocks.rs`. Pure, fixed-size, no
//! allocation.

use crate::row_blocks::Blocks;
use crate::row_whiten::{WhitenConfig, MAX_ORDER};

/// A row's mean normalised residual, or its measured noise power over the
/// variance the filter gives it, above this says the car violates the
/// model more than the filter assumes (MODEL_MISMATCH).
pub const MISMATCH_NIS: f64 = 3.0;

/// Block lengths of the batch means (L.10b).
pub const SCALES: usize = 3;

/// The forward row, the LDV's (m axes: lateral, forward, vertical).
pub const LDV_ROW: usize = 1;

/// Settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowNoiseConfig {
    /// Measure and apply (false: the configured white noise, as the paper).
    pub enabled: bool,
    /// Memory of the running averages of the samples, s.
    pub window_s: f64,
    /// Block lengths of the batch means, s (L.10b), (L.10f): 0.25 s for the
    /// suspension's 1-2 Hz (the band of the roll- and pitch-rate
    /// regressors), 1 s for the seconds of a slip transient, 3 s for a
    /// turn (|f| < 0.33 Hz: the yaw rate of l_bg_y and the slip gains; 8 s
    /// until 2026-12-22, whose density below 0.13 Hz made l_bg_y
    /// conservative, docs/ldv-filter.md (L.10f)).
    pub block_s: [f64; SCALES],
    /// Memory of each length's block averages, s.
    pub block_window_s: [f64; SCALES],
    /// Largest inflation factor.
    pub max_factor: f64,
    /// Largest sigma of each row, in multiples of its configured one
    /// (`INFINITY`: unbounded), eq. (L.10g). The LDV (forward) row's is 2:
    /// the LDV is the calibration's reference; a scale error held with a
    /// small sigma makes a forward residual growing with speed, which
    /// unbounded statistics would take for the LDV's noise (and no reading
    /// would ever be gated again). Beyond it the reading is gated, the
    /// lock-out watch (L.20) sees it, and MODEL_MISMATCH says the LDV is
    /// noisier than its data sheet. The NHC rows' noise is the car's, which
    /// no data sheet bounds.
    pub max_sigma_ratio: [f64; 3],
    /// Smallest sigma of each row, in multiples of its configured one,
    /// eq. (L.10c). The configured sigma is the row's noise before this car
    /// is measured (the start of (L.10e)); the measurement may then go below
    /// it, down to this. The lateral row's is 1/6 (2 mm/s with its 12 mm/s,
    /// the LDV's own velocity floor: no car's NHC is claimed to hold better
    /// than the reference measures). The vertical row's is 1: a car's
    /// vertical noise is measured above its 12 mm/s, and below it (an ideal
    /// car with real sensors) one run's l_bg_x went to 4 sigma. The LDV
    /// row's is 1: never below its data sheet.
    pub min_sigma_ratio: [f64; 3],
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
    /// Prewhitening of the NHC rows (L.10h), when `enabled`.
    pub whiten: WhitenConfig,
}

impl Default for RowNoiseConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            window_s: 120.0,
            block_s: [0.25, 1.0, 3.0],
            block_window_s: [120.0, 120.0, 400.0],
            max_factor: 1000.0,
            max_sigma_ratio: [f64::INFINITY, 2.0, f64::INFINITY],
            min_sigma_ratio: [1.0 / 6.0, 1.0, 1.0],
            min_blocks: 10,
            prior_factor_nhc: 10.0,
            prior_blocks: 9,
            whiten: WhitenConfig::default(),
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
    /// Blocks of 1 s (the second length) measured so far.
    pub blocks: u64,
    /// Each row's AR noise coefficients `a_1..a_p` over consecutive
    /// updates, as the prewhitening applies them (L.10h); zero where the row
    /// is not whitened (yet) and beyond the order.
    pub ar: [[f64; MAX_ORDER]; 3],
    /// Order of that model (0: no row whitened).
    pub ar_order: usize,
    /// Each row's factor at each block length of (L.10b), (L.10f) (0 while
    /// too few blocks are in); [`RowNoiseReport::factor`] is the largest.
    pub scale_factor: [[f64; SCALES]; 3],
    /// The block lengths of `scale_factor`, s.
    pub block_s: [f64; SCALES],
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
    var_c: [f64; 3],
    /// EWMA of `r^2 - hph` per row.
    white: [f64; 3],
    /// EWMA of `r^2 / S` per row.
    nis: [f64; 3],
    /// EWMA of the variance the filter used, `S - hph`, per row.
    r_used: [f64; 3],
    scales: [Blocks; SCALES],
    last_t: f64,
    seen: u64,
}

impl RowNoise {
    /// New, with the configured white sigmas of the rows (lateral, forward,
    /// vertical) of one update (one reading, or the mean of two (L.15b)).
    /// The averages run over time, not counts: the same at any update rate.
    pub fn new(cfg: RowNoiseConfig, sigma: [f64; 3]) -> Self {
        let var_c = sigma.map(|s| s * s);
        let f = cfg.prior_factor_nhc;
        let prior = [f, 1.0, f];
        Self {
            cfg,
            var_c,
            // (L.10e) the rows start at their configured noise.
            white: var_c,
            nis: [1.0; 3],
            r_used: [0.0; 3],
            scales: std::array::from_fn(|k| {
                Blocks::new(
                    cfg.block_s[k],
                    cfg.block_window_s[k],
                    &var_c,
                    &prior,
                    cfg.prior_blocks,
                )
            }),
            last_t: f64::NAN,
            seen: 0,
        }
    }

    /// Variance of row `i` for the next update, (m/s)^2, eq. (L.10c):
    /// `white_i * factor_i`, the measured noise power of the row, at least
    /// `min_sigma_ratio_i^2 var_c_i` and at most `max_sigma_ratio_i^2
    /// var_c_i` (L.10g), with `var_c_i` the row's configured white variance
    /// at this reading (the LDV row's depends on speed).
    pub fn variance(&self, i: usize, var_c_i: f64) -> f64 {
        if !self.cfg.enabled {
            return var_c_i;
        }
        let m = self.cfg.min_sigma_ratio[i];
        let v = (m * m * var_c_i).max(self.white[i].max(0.0) * self.factor(i));
        let r = self.cfg.max_sigma_ratio[i];
        if r.is_finite() {
            v.min(r * r * var_c_i)
        } else {
            v
        }
    }

    /// Integrated correlation factor of row `i` as applied (1 when off).
    pub fn factor(&self, i: usize) -> f64 {
        if self.cfg.enabled {
            self.measured_factor(i)
        } else {
            1.0
        }
    }

    /// Integrated correlation factor of row `i`, eq. (L.10b), (L.10f): the
    /// largest of the block lengths' batch-mean ratios.
    pub fn measured_factor(&self, i: usize) -> f64 {
        let mut f: f64 = 1.0;
        for b in &self.scales {
            if let Some(r) = b.ratio(i, self.var_c[i], self.cfg.min_blocks) {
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
            if hph[i] <= self.var_c[i] {
                self.white[i] += a * ((rc[i] * rc[i] - hph[i]) - self.white[i]);
            }
            self.nis[i] += w * (rc[i] * rc[i] / s[i] - self.nis[i]);
            self.r_used[i] += w * ((s[i] - hph[i]) - self.r_used[i]);
        }
        // More than 0.2 s since the last reading, or the first one (NaN).
        let gap = (t_s - self.last_t).is_nan() || t_s - self.last_t > 0.2;
        let var_c = self.var_c;
        for b in &mut self.scales {
            b.push(t_s, gap, &rc, hph, &var_c);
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
            blocks: self.scales[1].closed(),
            ar: [[0.0; MAX_ORDER]; 3],
            ar_order: 0,
            block_s: self.cfg.block_s,
            scale_factor: std::array::from_fn(|i| {
                std::array::from_fn(|k| {
                    self.scales[k]
                        .ratio(i, self.var_c[i], self.cfg.min_blocks)
                        .unwrap_or(0.0)
                })
            }),
        }
    }
}

#[cfg(test)]
#[path = "row_noise_tests.rs"]
mod tests;
