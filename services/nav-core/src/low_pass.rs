//! The first-order low-passes of the car states' inputs, eq. (L.3b).

/// First-order low-passes of one signal with the time constants `taus`,
/// eq. (L.3b): `x_j' = (x - x_j) / tau_j`, exact over each step; they start
/// at the signal (and restart there after a gap of 0.5 s or more).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LowPasses<const K: usize> {
    x: [f64; K],
    last_t: Option<f64>,
}

impl<const K: usize> LowPasses<K> {
    /// Not started.
    pub(crate) fn new() -> Self {
        Self {
            x: [0.0; K],
            last_t: None,
        }
    }

    /// Take `x` at `t`; the filtered values.
    pub(crate) fn push(&mut self, t: f64, x: f64, taus: &[f64; K]) -> [f64; K] {
        match self.last_t {
            Some(t0) if t > t0 && t - t0 < 0.5 => {
                let dt = t - t0;
                for (xj, tau) in self.x.iter_mut().zip(taus) {
                    *xj += (1.0 - (-dt / tau).exp()) * (x - *xj);
                }
            }
            _ => self.x = [x; K],
        }
        self.last_t = Some(t);
        self.x
    }
}
