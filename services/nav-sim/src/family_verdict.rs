//! The Monte-Carlo rules over a set of family runs (docs/ldv-filter.md,
//! "Honesty by Monte-Carlo"): the verdict and the table of mean and largest
//! err/sigma per quantity. Re-exported by [`crate::family`].
use crate::family::{tight_bound, Car, RunResult, NAMES, STRONG};

/// The verdict over a set of runs, with the tier's rules (issue #14 step 4).
#[derive(Debug, Clone, Default)]
pub struct Verdict {
    /// Violations (empty = pass).
    pub bad: Vec<String>,
    /// Mean (err/sigma)^2 per quantity.
    pub mean_z2: [f64; 9],
    /// Mean err/sigma per quantity (bias).
    pub mean_z: [f64; 9],
    /// (quantity, run) pairs outside 3 sigma, of all pairs.
    pub outside3: (usize, usize),
    /// Largest |err|/sigma per quantity.
    pub max_z: [f64; 9],
}

/// Judge `runs`: strong quantities inside `scale` x the tight bounds
/// (`scale` 2 for realistic cars, 1 for ideal), every quantity inside 4
/// sigma, at most 1 % of pairs outside 3 sigma, no converged flag on an error
/// over 4 sigma, mean (err/sigma)^2 in [0.5, 1.5] where `z2_rule`.
pub fn verdict(runs: &[RunResult], z2_rule: bool) -> Verdict {
    verdict_with(
        runs,
        z2_rule,
        |r| {
            if r.car != Car::Ideal {
                2.0
            } else {
                1.0
            }
        },
    )
}

/// [`verdict`] with the bound scale of each run from `scale_of`; dk's bound
/// widened by the run's true forward-accelerometer scale factor, which no
/// LDV-only filter can tell from dk (L.23).
#[allow(clippy::needless_range_loop)] // i indexes several parallel arrays
pub fn verdict_with(
    runs: &[RunResult],
    z2_rule: bool,
    scale_of: impl Fn(&RunResult) -> f64,
) -> Verdict {
    let mut v = Verdict::default();
    let n = runs.len() as f64;
    let mut pairs = 0;
    for r in runs {
        let scale = scale_of(r);
        for i in 0..9 {
            let z = r.err[i] / r.sigma[i];
            v.mean_z2[i] += z * z / n;
            v.mean_z[i] += z / n;
            v.max_z[i] = v.max_z[i].max(z.abs());
            pairs += 1;
            if z.abs() > 3.0 {
                v.outside3.0 += 1;
            }
            if z.abs() > 4.0 || !z.is_finite() {
                v.bad.push(format!(
                    "seed {} {:?}: {} error at {z:+.1} sigma",
                    r.seed, r.car, NAMES[i]
                ));
            }
            if r.converged[i] && z.abs() > 4.0 {
                v.bad.push(format!(
                    "seed {} {:?}: {} converged with error at {z:+.1} sigma",
                    r.seed, r.car, NAMES[i]
                ));
            }
            let extra = if i == 2 { r.fwd_accel_scale.abs() } else { 0.0 };
            if STRONG.contains(&i) && r.err[i].abs() > scale * tight_bound(i) + extra {
                v.bad.push(format!(
                    "seed {} {:?}: {} error {:.3e} beyond {scale} x bound {:.1e}",
                    r.seed,
                    r.car,
                    NAMES[i],
                    r.err[i],
                    tight_bound(i)
                ));
            }
        }
    }
    for r in runs {
        let tried = r.updates + r.gated;
        if tried > 0 && r.gated as f64 > 0.02 * tried as f64 {
            v.bad.push(format!(
                "seed {} {:?}: {} of {tried} readings gated (> 2 %)",
                r.seed, r.car, r.gated
            ));
        }
        for (i, name) in ["delay", "clock rate"].iter().enumerate() {
            let z = r.time_err[i] / r.time_sigma[i];
            if r.time_sigma[i] > 0.0 && (z.abs() > 4.0 || z.is_nan()) {
                v.bad.push(format!(
                    "seed {} {:?}: {name} error at {z:+.1} sigma",
                    r.seed, r.car
                ));
            }
        }
    }
    v.outside3.1 = pairs;
    if v.outside3.0 as f64 > 0.01 * pairs as f64 {
        v.bad.push(format!(
            "{} of {pairs} pairs outside 3 sigma (> 1 %)",
            v.outside3.0
        ));
    }
    if z2_rule {
        for i in 0..9 {
            if !(0.5..=1.5).contains(&v.mean_z2[i]) {
                v.bad.push(format!(
                    "{}: mean (err/sigma)^2 {:.2} outside [0.5, 1.5]",
                    NAMES[i], v.mean_z2[i]
                ));
            }
        }
    }
    v
}

/// A table of a run set: per quantity mean z^2, mean z, max |z|.
#[allow(clippy::needless_range_loop)] // i indexes several parallel arrays
pub fn table(runs: &[RunResult]) -> String {
    let v = verdict(runs, false);
    let mut s = format!(
        "{:<14} {:>9} {:>9} {:>9}\n",
        "quantity", "mean z^2", "mean z", "max |z|"
    );
    for i in 0..9 {
        s += &format!(
            "{:<14} {:>9.2} {:>+9.2} {:>9.2}\n",
            NAMES[i], v.mean_z2[i], v.mean_z[i], v.max_z[i]
        );
    }
    s += &format!(
        "pairs outside 3 sigma: {} of {}\n",
        v.outside3.0, v.outside3.1
    );
    s
}
