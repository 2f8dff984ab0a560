//! Prewhitening of the NHC rows, eq. (L.10h) of `docs/ldv-filter.md`: a
//! real car's NHC violations are coloured (the suspension's 1-2 Hz, slip
//! transients), and one variance per row cannot be right both for a slow
//! regressor (the yaw rate of turns, the speed) and for one in the
//! suspension's band (the roll rate). Each NHC row's noise is modelled as
//! an AR(2) process over consecutive updates, `n_k = a1 n_{k-1} + a2
//! n_{k-2} + w_k`, its coefficients from the rows' measured
//! autocovariance at lags 1 and 2 (Yule-Walker); the update takes the
//! whitened row `z_k - a1 z_{k-1} - a2 z_{k-2}` with `H_k - a1 H_{k-1} - a2
//! H_{k-2}` (measurement differencing, Bryson and Henrikson 1968), whose
//! noise `w_k` is white: each regressor is then weighed by the noise
//! density at its own frequency. The past rows are kept corrected by the
//! feedback since (`z_j - H_j dx`), so that they describe the error state of
//! now. Pure, fixed-size, no allocation.
use crate::ldv_filter::XVec;
use crate::ldv_meas::HMat;
use crate::types::Vec3;

/// Settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhitenConfig {
    /// Which rows (m axes: lateral, forward, vertical) are whitened; the
    /// LDV row's noise is the reading's, white.
    pub rows: [bool; 3],
    /// Memory of the autocovariance averages, s.
    pub window_s: f64,
    /// Seconds of consecutive updates measured before the rows are
    /// whitened.
    pub min_s: f64,
    /// Largest lag-1 correlation taken (the AR(2) kept stationary).
    pub max_rho: f64,
    /// A gap longer than this between two updates restarts the rows'
    /// history, s.
    pub max_gap_s: f64,
}

impl Default for WhitenConfig {
    fn default() -> Self {
        Self {
            rows: [true, false, true],
            window_s: 120.0,
            min_s: 60.0,
            max_rho: 0.98,
            max_gap_s: 0.3,
        }
    }
}

impl WhitenConfig {
    /// No row whitened (the paper's white rows).
    pub fn off() -> Self {
        Self {
            rows: [false; 3],
            ..Self::default()
        }
    }

    /// Whether some row is whitened.
    pub fn any(&self) -> bool {
        self.rows.iter().any(|&r| r)
    }
}

/// One update's whitened rows (m axes).
#[derive(Debug, Clone, Copy)]
pub struct Whitened {
    /// Residual.
    pub z: Vec3,
    /// Jacobian.
    pub h: HMat,
    /// Each row's variance over its steady innovation variance `s_w^2`:
    /// 1 in steady state, `c0 / s_w^2` for the first update of a history
    /// and `c0 (1 - rho1^2) / s_w^2` for the second (the AR(2) process's
    /// exact innovations, Durbin-Levinson).
    pub var_scale: [f64; 3],
    /// Whether every whitened row is in steady state (its residual then
    /// feeds the row statistics of (L.10a)-(L.10f)).
    pub steady: bool,
}

/// The rows' AR(2) noise model and their past updates.
#[derive(Debug, Clone)]
pub struct Whitener {
    cfg: WhitenConfig,
    /// Past raw rows, newest first, corrected by the feedback since.
    past_z: [Vec3; 2],
    past_h: [HMat; 2],
    /// Past updates held (0-2).
    n_past: usize,
    last_t: f64,
    /// Averages of `r_k r_{k-j} - hph_k`, `j = 0, 1, 2`, per row.
    c: [[f64; 3]; 3],
    /// Seconds of consecutive updates in the averages.
    seen_s: f64,
}

impl Whitener {
    /// New, with nothing measured.
    pub fn new(cfg: WhitenConfig) -> Self {
        Self {
            cfg,
            past_z: [Vec3::zeros(); 2],
            past_h: [HMat::zeros(); 2],
            n_past: 0,
            last_t: f64::NAN,
            c: [[0.0; 3]; 3],
            seen_s: 0.0,
        }
    }

    /// Forget the past updates (a stop, a gap, a gated or short update, a
    /// lock-out): the next update starts a new history.
    pub fn restart(&mut self) {
        self.n_past = 0;
    }

    /// Row `i`'s AR(2) coefficients and its lag correlations `(a1, a2,
    /// rho1, rho2)`; zero before `min_s` of updates or when off.
    pub fn coefficients(&self, i: usize) -> (f64, f64, f64, f64) {
        let c0 = self.c[0][i];
        if !self.cfg.rows[i] || self.seen_s < self.cfg.min_s || c0 <= 0.0 {
            return (0.0, 0.0, 0.0, 0.0);
        }
        let m = self.cfg.max_rho;
        let r1 = (self.c[1][i] / c0).clamp(-m, m);
        // A valid autocorrelation has rho2 in [2 rho1^2 - 1, 1].
        let r2 = (self.c[2][i] / c0).clamp(2.0 * r1 * r1 - 1.0, m);
        let d = 1.0 - r1 * r1;
        (r1 * (1.0 - r2) / d, (r2 - r1 * r1) / d, r1, r2)
    }

    /// Every row's `(a1, a2)` as applied.
    pub fn ar(&self) -> [[f64; 2]; 3] {
        std::array::from_fn(|i| {
            let (a1, a2, _, _) = self.coefficients(i);
            [a1, a2]
        })
    }

    /// The whitened rows of an update at `t_s` with raw residual `z` and
    /// Jacobian `h` (m axes); `full`: an update of all its readings (one
    /// cut short starts a new history: its noise is not the model's).
    pub fn whiten(&self, t_s: f64, z: &Vec3, h: &HMat, full: bool) -> Whitened {
        let n = if full && (t_s - self.last_t).abs() <= self.cfg.max_gap_s {
            self.n_past
        } else {
            0
        };
        let (mut zw, mut hw) = (*z, *h);
        let mut var_scale = [1.0; 3];
        let mut steady = true;
        for i in 0..3 {
            let (a1, a2, r1, r2) = self.coefficients(i);
            if a1 == 0.0 && a2 == 0.0 {
                continue;
            }
            // Innovation variances of the AR(2) over c0: the first sample's
            // 1, the second's 1 - rho1^2, then 1 - a1 rho1 - a2 rho2.
            let steady_var = (1.0 - a1 * r1 - a2 * r2).max(1e-6);
            let (b1, b2, v) = match n {
                0 => (0.0, 0.0, 1.0),
                1 => (r1, 0.0, 1.0 - r1 * r1),
                _ => (a1, a2, steady_var),
            };
            steady &= n >= 2;
            var_scale[i] = v / steady_var;
            zw[i] -= b1 * self.past_z[0][i] + b2 * self.past_z[1][i];
            let row = h.row(i) - self.past_h[0].row(i) * b1 - self.past_h[1].row(i) * b2;
            hw.set_row(i, &row);
        }
        Whitened {
            z: zw,
            h: hw,
            var_scale,
            steady,
        }
    }

    /// After the update at `t_s` of raw residual `z`, Jacobian `h` (m
    /// axes) and the rows' state part `hph` before it: the autocovariances
    /// take the raw residual against the past ones, then the past is
    /// corrected by the update's feedback `dx` (`None`: gated, and the history
    /// restarts) and this update joins it. `consecutive`: a full update
    /// following the last one without a gap.
    pub fn push(
        &mut self,
        t_s: f64,
        z: &Vec3,
        h: &HMat,
        hph: &[f64; 3],
        dx: Option<&XVec>,
        consecutive: bool,
    ) {
        let dt = t_s - self.last_t;
        let n = if consecutive && dt.abs() <= self.cfg.max_gap_s {
            self.n_past
        } else {
            0
        };
        if n == 2 && dt > 0.0 {
            // A running mean until the window is full, then the moving one.
            self.seen_s += dt;
            let a = (dt / self.seen_s.min(self.cfg.window_s)).min(1.0);
            for i in 0..3 {
                let lag = [z[i], self.past_z[0][i], self.past_z[1][i]];
                for (c, l) in self.c.iter_mut().zip(lag) {
                    c[i] += a * ((z[i] * l - hph[i]) - c[i]);
                }
            }
        }
        self.last_t = t_s;
        let Some(dx) = dx else {
            self.n_past = 0;
            return;
        };
        // The past rows and this one as the error state of after the
        // feedback sees them: z - H dx.
        self.past_z[1] = self.past_z[0] - self.past_h[0] * dx;
        self.past_h[1] = self.past_h[0];
        self.past_z[0] = z - h * dx;
        self.past_h[0] = *h;
        self.n_past = (n + 1).min(2);
    }
}

#[cfg(test)]
#[path = "row_whiten_tests.rs"]
mod tests;
