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
    /// Average over blocks of `n (mean r)^2 - n mean hph` per row.
    mean_sq: [f64; 3],
    /// Average over blocks of the white part `mean r^2 - mean hph`.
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
    /// Blocks that entered each row's averages, the prior's included (L.10e).
    used: [u64; 3],
}

impl Blocks {
    /// Blocks of `len_s` averaged over `window_s`, starting from the prior
    /// (L.10e): white variance `floor`, correlation factor `factor`, worth
    /// `prior_blocks` blocks.
    pub(crate) fn new(
        len_s: f64,
        window_s: f64,
        floor: &[f64; 3],
        factor: &[f64; 3],
        prior_blocks: u32,
    ) -> Self {
        Self {
            len_s,
            window_s,
            mean_sq: std::array::from_fn(|i| factor[i] * floor[i]),
            white: *floor,
            acc_r: [0.0; 3],
            acc_r2: [0.0; 3],
            acc_h: [0.0; 3],
            acc_n: 0,
            acc_t0: f64::NAN,
            acc_t1: f64::NAN,
            blocks: 0,
            used: [u64::from(prior_blocks); 3],
        }
    }

    pub(crate) fn push(
        &mut self,
        t_s: f64,
        gap: bool,
        r: &[f64; 3],
        hph: &[f64; 3],
        floor: &[f64; 3],
    ) {
        // A NaN start (no block yet) also opens a block.
        let inside = (t_s - self.acc_t0) < self.len_s;
        if gap || !inside {
            self.close(floor);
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
    /// configured variance `floor` and the noise part measured so far
    /// (L.10e).
    #[allow(clippy::needless_range_loop)] // i indexes several parallel arrays
    fn close(&mut self, floor: &[f64; 3]) {
        let n = f64::from(self.acc_n);
        if self.acc_n >= 2 && self.acc_t1 - self.acc_t0 >= 0.5 * self.len_s {
            let b = 1.0 / (self.window_s / self.len_s).max(1.0);
            for i in 0..3 {
                let m = self.acc_r[i] / n;
                let h = self.acc_h[i] / n;
                if n * h > floor[i].max(self.mean_sq[i]) {
                    continue;
                }
                // The state part is the same in every sample of a block (its
                // error is constant there): n m^2 holds n h of it.
                let ms = (n * m * m - n * h).max(0.0);
                let white = (self.acc_r2[i] / n - h).max(0.0);
                self.used[i] += 1;
                // A running mean (with the prior's weight) until the window
                // is full, then the moving one (L.10e).
                let w = (1.0 / self.used[i] as f64).max(b);
                self.mean_sq[i] += w * (ms - self.mean_sq[i]);
                self.white[i] += w * (white - self.white[i]);
            }
            self.blocks += 1;
        }
        self.acc_r = [0.0; 3];
        self.acc_r2 = [0.0; 3];
        self.acc_h = [0.0; 3];
        self.acc_n = 0;
    }

    /// Row `i`'s batch-mean ratio `n (mean r)^2 / white` (L.10b), once
    /// `min_blocks` blocks (the prior's among them) are in its average;
    /// the white part is bounded below by `1e-3 floor_i`.
    pub(crate) fn ratio(&self, i: usize, floor_i: f64, min_blocks: u32) -> Option<f64> {
        (self.used[i] >= u64::from(min_blocks)).then(|| {
            let den = self.white[i].max(1e-3 * floor_i).max(1e-12);
            self.mean_sq[i] / den
        })
    }

    /// Blocks closed so far (full enough, whatever their rows did).
    pub(crate) fn closed(&self) -> u64 {
        self.blocks
    }
}
