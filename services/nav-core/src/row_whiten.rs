//! Prewhitening of the NHC rows, eq. (L.10h) of `docs/ldv-filter.md`: a
//! real car's NHC violations are coloured (the suspension's 1-2 Hz, slip
//! transients), and one variance per row cannot be right both for a slow
//! regressor (the yaw rate of turns, the speed) and for one in the
//! suspension's band (the roll rate). Each NHC row's noise is modelled as
//! an AR(p) process over consecutive updates, `n_k = sum_j a_j n_{k-j} +
//! w_k`, its coefficients from the rows' measured autocovariance at lags
//! 1..p (Yule-Walker, solved by Durbin-Levinson); the update takes the
//! whitened row `z_k - sum_j a_j z_{k-j}` with `H_k - sum_j a_j H_{k-j}`
//! (measurement differencing, Bryson and Henrikson 1968), whose
//! noise `w_k` is white: each regressor is then weighed by the noise
//! density at its own frequency. The past rows are kept corrected by the
//! feedback since (`z_j - H_j dx`), so that they describe the error state of
//! now. Pure, fixed-size, no allocation.
use crate::ldv_filter::XVec;
use crate::ldv_meas::HMat;
use crate::types::Vec3;

/// Highest order of the rows' AR noise model.
pub const MAX_ORDER: usize = 8;

/// Settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhitenConfig {
    /// Which rows (m axes: lateral, forward, vertical) are whitened; the
    /// LDV row's noise is the reading's, white.
    pub rows: [bool; 3],
    /// Order of the AR model, at most [`MAX_ORDER`].
    pub order: usize,
    /// Memory of the autocovariance averages, s.
    pub window_s: f64,
    /// Seconds of consecutive updates measured before the rows are
    /// whitened.
    pub min_s: f64,
    /// Largest partial correlation (reflection coefficient) taken: the
    /// model is then stationary and its inverse stable.
    pub max_rho: f64,
    /// A gap longer than this between two updates restarts the rows'
    /// history, s.
    pub max_gap_s: f64,
}

impl Default for WhitenConfig {
    fn default() -> Self {
        Self {
            rows: [true, false, true],
            order: 2,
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
    /// Each row's variance over its steady innovation variance: 1 in
    /// steady state; with `q < p` past updates the order-`q` predictor's
    /// (the AR process's exact innovations, Durbin-Levinson).
    pub var_scale: [f64; 3],
    /// Whether every whitened row is in steady state (its residual then
    /// feeds the row statistics of (L.10a)-(L.10f)).
    pub steady: bool,
}

/// The predictors of every order `m <= p` of one row (Durbin-Levinson):
/// `phi[m][j]` the weight of lag `j + 1`, `v[m]` the innovation variance
/// over `c0`.
#[derive(Debug, Clone, Copy)]
pub struct Predictors {
    /// Order of the model.
    pub p: usize,
    /// Coefficients by order.
    pub phi: [[f64; MAX_ORDER]; MAX_ORDER + 1],
    /// Innovation variance over `c0` by order.
    pub v: [f64; MAX_ORDER + 1],
}

/// The rows' AR noise model and their past updates.
#[derive(Debug, Clone)]
pub struct Whitener {
    cfg: WhitenConfig,
    /// Past raw rows, newest first, corrected by the feedback since.
    past_z: [Vec3; MAX_ORDER],
    past_h: [HMat; MAX_ORDER],
    /// Past updates held (0 to the order).
    n_past: usize,
    last_t: f64,
    /// Averages of `r_k r_{k-j} - hph_k`, `j = 0..=p`, per row.
    c: [[f64; 3]; MAX_ORDER + 1],
    /// Seconds of consecutive updates in the averages.
    seen_s: f64,
}

impl Whitener {
    /// New, with nothing measured.
    pub fn new(cfg: WhitenConfig) -> Self {
        Self {
            cfg: WhitenConfig {
                order: cfg.order.clamp(1, MAX_ORDER),
                ..cfg
            },
            past_z: [Vec3::zeros(); MAX_ORDER],
            past_h: [HMat::zeros(); MAX_ORDER],
            n_past: 0,
            last_t: f64::NAN,
            c: [[0.0; 3]; MAX_ORDER + 1],
            seen_s: 0.0,
        }
    }

    /// Forget the past updates (a stop, a gap, a gated or short update, a
    /// lock-out): the next update starts a new history.
    pub fn restart(&mut self) {
        self.n_past = 0;
    }

    /// Row `i`'s predictors from its measured autocovariance
    /// (Durbin-Levinson, each reflection coefficient within `max_rho`);
    /// `None` before `min_s` of updates, for a row not whitened or one
    /// without measured noise.
    pub fn predictors(&self, i: usize) -> Option<Predictors> {
        let c0 = self.c[0][i];
        if !self.cfg.rows[i] || self.seen_s < self.cfg.min_s || c0 <= 0.0 {
            return None;
        }
        let p = self.cfg.order;
        let rho = |k: usize| self.c[k][i] / c0;
        let mut out = Predictors {
            p,
            phi: [[0.0; MAX_ORDER]; MAX_ORDER + 1],
            v: [1.0; MAX_ORDER + 1],
        };
        for m in 1..=p {
            let prev = out.phi[m - 1];
            let acc: f64 = (1..m).map(|j| prev[j - 1] * rho(m - j)).sum();
            let kappa = ((rho(m) - acc) / out.v[m - 1]).clamp(-self.cfg.max_rho, self.cfg.max_rho);
            for j in 1..m {
                out.phi[m][j - 1] = prev[j - 1] - kappa * prev[m - j - 1];
            }
            out.phi[m][m - 1] = kappa;
            out.v[m] = out.v[m - 1] * (1.0 - kappa * kappa);
        }
        Some(out)
    }

    /// Order of the model (0 when no row is whitened).
    pub fn order(&self) -> usize {
        if self.cfg.any() {
            self.cfg.order
        } else {
            0
        }
    }

    /// Every row's AR coefficients as applied (zero where not whitened).
    pub fn ar(&self) -> [[f64; MAX_ORDER]; 3] {
        std::array::from_fn(|i| self.predictors(i).map_or([0.0; MAX_ORDER], |q| q.phi[q.p]))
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
            let Some(q) = self.predictors(i) else {
                continue;
            };
            let m = n.min(q.p);
            steady &= m == q.p;
            var_scale[i] = q.v[m] / q.v[q.p].max(1e-12);
            let mut row = h.row(i).into_owned();
            for j in 0..m {
                let b = q.phi[m][j];
                zw[i] -= b * self.past_z[j][i];
                row -= self.past_h[j].row(i) * b;
            }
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
        let p = self.cfg.order;
        let dt = t_s - self.last_t;
        let n = if consecutive && dt.abs() <= self.cfg.max_gap_s {
            self.n_past
        } else {
            0
        };
        if n == p && dt > 0.0 {
            // A running mean until the window is full, then the moving one.
            self.seen_s += dt;
            let a = (dt / self.seen_s.min(self.cfg.window_s)).min(1.0);
            for i in 0..3 {
                for k in 0..=p {
                    let lag = if k == 0 { z[i] } else { self.past_z[k - 1][i] };
                    self.c[k][i] += a * ((z[i] * lag - hph[i]) - self.c[k][i]);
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
        let keep = n.min(p - 1);
        for j in (0..keep).rev() {
            self.past_z[j + 1] = self.past_z[j] - self.past_h[j] * dx;
            self.past_h[j + 1] = self.past_h[j];
        }
        self.past_z[0] = z - h * dx;
        self.past_h[0] = *h;
        self.n_past = keep + 1;
    }
}

#[cfg(test)]
#[path = "row_whiten_tests.rs"]
mod tests;
