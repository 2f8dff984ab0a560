//! Batch means of the row residuals over blocks of one length, eq. (L.10b)
//! of `docs/ldv-filter.md`, with the start of (L.10e): the integrated
//! correlation factor of each row as the ratio of `n (mean r)^2` to the
//! white variance, the state part taken out of both. Used by
//! [`crate::row_noise::RowNoise`]. Pure, fixed-size, no allocation.

/// Batch means over blocks of one length, eq. (L.10b).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Blocks {
    len_s: f64,
    window_s: f64,
    /// Average over the measured blocks of `n (mean r)^2 - n mean hph` per
    /// row.
    mean_sq: [f64; 3],
    /// Average over the measured blocks of the white part `mean r^2 - mean
    /// hph`.
    white: [f64; 3],
    acc_r: [f64; 3],
    acc_r2: [f64; 3],
    acc_h: [f64; 3],
    acc_n: u32,
    acc_t0: f64,
    /// Time of the block's last sample.
    acc_t1: f64,
    /// Blocks closed (full enough).
    blocks: u64,
    /// Measured blocks that entered each row's averages (L.10e).
    used: [u64; 3],
    /// The prior (L.10e): its white variance, its correlation factor, its
    /// worth in blocks, and its share of each row's factor now.
    prior_white: [f64; 3],
    prior_factor: [f64; 3],
    prior_blocks: u32,
    prior_share: [f64; 3],
}

impl Blocks {
    /// Blocks of `len_s` averaged over `window_s`, starting from the prior
    /// (L.10e): white variance `var_c`, correlation factor `factor`, worth
    /// `prior_blocks` blocks of the factor.
    pub(crate) fn new(
        len_s: f64,
        window_s: f64,
        var_c: &[f64; 3],
        factor: &[f64; 3],
        prior_blocks: u32,
    ) -> Self {
        Self {
            len_s,
            window_s,
            mean_sq: [0.0; 3],
            white: [0.0; 3],
            acc_r: [0.0; 3],
            acc_r2: [0.0; 3],
            acc_h: [0.0; 3],
            acc_n: 0,
            acc_t0: f64::NAN,
            acc_t1: f64::NAN,
            blocks: 0,
            used: [0; 3],
            prior_white: *var_c,
            prior_factor: *factor,
            prior_blocks,
            prior_share: [1.0; 3],
        }
    }

    pub(crate) fn push(
        &mut self,
        t_s: f64,
        gap: bool,
        r: &[f64; 3],
        hph: &[f64; 3],
        var_c: &[f64; 3],
    ) {
        // A NaN start (no block yet) also opens a block.
        let inside = (t_s - self.acc_t0) < self.len_s;
        if gap || !inside {
            self.close(var_c);
            self.acc_t0 = t_s;
        }
        for i in 0..3 {
            self.acc_r[i] += r[i];
            self.acc_r2[i] += r[i] * r[i];
            self.acc_h[i] += hph[i];
        }
        self.acc_n += 1;
        self.acc_t1 = t_s;
    }

    /// A block ends: its batch mean feeds (L.10b). Blocks whose samples span
    /// less than half the block (cut by a gap) are dropped;
    /// so is, per row, a block whose state part `n h` exceeds both the row's
    /// configured variance `var_c` and the noise part measured so far
    /// (L.10e).
    #[allow(clippy::needless_range_loop)] // i indexes several parallel arrays
    fn close(&mut self, var_c: &[f64; 3]) {
        let n = f64::from(self.acc_n);
        if self.acc_n >= 2 && self.acc_t1 - self.acc_t0 >= 0.5 * self.len_s {
            let b = 1.0 / (self.window_s / self.len_s).max(1.0);
            let p = f64::from(self.prior_blocks);
            for i in 0..3 {
                let m = self.acc_r[i] / n;
                let h = self.acc_h[i] / n;
                if n * h > var_c[i].max(self.noise_part(i)) {
                    continue;
                }
                // The state part is the same in every sample of a block (its
                // error is constant there): n m^2 holds n h of it.
                let ms = (n * m * m - n * h).max(0.0);
                let white = (self.acc_r2[i] / n - h).max(0.0);
                self.used[i] += 1;
                // A running mean (the prior's worth in it) until the window
                // is full, then the moving one (L.10e). The prior is weighed
                // as a factor, not as a power: a car quieter than the prior's
                // white variance would otherwise keep its factor for many
                // windows (the prior's power over the car's).
                let k = self.used[i] as f64;
                let running = 1.0 / (p + k) > b;
                let w = if running { 1.0 / k } else { b };
                self.mean_sq[i] += w * (ms - self.mean_sq[i]);
                self.white[i] += w * (white - self.white[i]);
                self.prior_share[i] = if running {
                    p / (p + k)
                } else {
                    self.prior_share[i] * (1.0 - b)
                };
            }
            self.blocks += 1;
        }
        self.acc_r = [0.0; 3];
        self.acc_r2 = [0.0; 3];
        self.acc_h = [0.0; 3];
        self.acc_n = 0;
    }

    /// Row `i`'s noise part `n (mean r)^2` so far, the prior's share in it.
    fn noise_part(&self, i: usize) -> f64 {
        let q = self.prior_share[i];
        q * self.prior_factor[i] * self.prior_white[i] + (1.0 - q) * self.mean_sq[i]
    }

    /// Row `i`'s batch-mean ratio `n (mean r)^2 / white` (L.10b), the
    /// prior's factor with its share, once `min_blocks` blocks (the
    /// prior's among them) are in; the white part is bounded below by
    /// `1e-3 var_c_i`.
    pub(crate) fn ratio(&self, i: usize, var_c_i: f64, min_blocks: u32) -> Option<f64> {
        let have = self.used[i] + u64::from(self.prior_blocks);
        (have >= u64::from(min_blocks)).then(|| {
            let q = self.prior_share[i];
            let measured = if self.used[i] > 0 {
                self.mean_sq[i] / self.white[i].max(1e-3 * var_c_i).max(1e-12)
            } else {
                0.0
            };
            q * self.prior_factor[i] + (1.0 - q) * measured
        })
    }

    /// Blocks closed so far (full enough, whatever their rows did).
    pub(crate) fn closed(&self) -> u64 {
        self.blocks
    }
}
