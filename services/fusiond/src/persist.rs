//! The calibration across restarts (docs/services.md, "Calibration file"):
//! loaded at start-up as the filter's prior (values and full covariance),
//! saved atomically by `nav_io::store` on a period and at shutdown. A file
//! that is unreadable, of another model, or whose covariance is not a
//! covariance is moved aside (`NAME.bad-N`) and the daemon starts from the
//! configured defaults: it never refuses to start because of it.
use nav_core::calib::{LdvCalibration, LdvModelKind};
use nav_core::ldv_filter::{Cov8, LdvFilterConfig};
use nav_core::navigator::NavigatorState;
use nav_core::Vec3;
use nav_io::store::{self, StoredCalibration};
use std::path::{Path, PathBuf};

/// What start-up found.
#[derive(Debug)]
pub enum Loaded {
    /// No file configured.
    Disabled,
    /// No file yet (first start).
    Missing,
    /// A good file, now the prior.
    Prior(Box<StoredCalibration>),
    /// A bad file, moved aside; started from defaults.
    SetAside {
        /// Why it was refused.
        reason: String,
        /// Where it went (None if the move failed too).
        moved_to: Option<PathBuf>,
    },
}

/// Check that `c` can be a prior for `model`: the model matches and the
/// covariance is symmetric positive semi-definite.
pub fn check(c: &StoredCalibration, model: LdvModelKind) -> Result<(), String> {
    if c.model != model.name() {
        return Err(format!(
            "model '{}' but this daemon runs '{}'",
            c.model,
            model.name()
        ));
    }
    let p = cov8(c);
    let scale = (0..8).map(|i| p[(i, i)]).fold(0.0, f64::max).max(1e-30);
    if (p - p.transpose()).abs().max() > 1e-9 * scale {
        return Err("covariance is not symmetric".into());
    }
    let min_eig = p.symmetric_eigenvalues().min();
    if min_eig < -1e-9 * scale {
        return Err(format!(
            "covariance not positive semi-definite (eigenvalue {min_eig:e})"
        ));
    }
    Ok(())
}

fn cov8(c: &StoredCalibration) -> Cov8 {
    Cov8::from_fn(|i, j| c.covariance[i][j])
}

/// Load `path` for `model`; a bad file is set aside.
pub fn load(path: &Path, model: LdvModelKind) -> Loaded {
    if path.as_os_str().is_empty() {
        return Loaded::Disabled;
    }
    if !path.exists() {
        return Loaded::Missing;
    }
    let reason = match store::load(path) {
        Ok(c) => match check(&c, model) {
            Ok(()) => return Loaded::Prior(Box::new(c)),
            Err(r) => format!("{}: {r}", path.display()),
        },
        Err(e) => e.to_string(),
    };
    tracing::error!("calibration file refused: {reason}; starting from defaults");
    let moved_to = match store::set_aside(path) {
        Ok(p) => Some(p),
        Err(e) => {
            tracing::error!("cannot set the bad calibration file aside: {e}");
            None
        }
    };
    Loaded::SetAside { reason, moved_to }
}

/// Make a stored calibration the filter's prior.
pub fn apply_prior(cfg: &mut LdvFilterConfig, c: &StoredCalibration) {
    let v = &c.values;
    cfg.prior = LdvCalibration {
        phi_x: v[0],
        phi_z: v[1],
        dk: v[2],
        l_bg_m: Vec3::new(v[3], v[4], v[5]),
        l_mg_x: v[6],
        l_mg_z: v[7],
        ..cfg.prior
    };
    // A new drive: the saved covariance gains the between-drives process
    // noise (docs/ldv-filter.md, (L.16)).
    cfg.prior_cov = Some(nav_core::ldv_filter::between_drives(&cov8(c)));
}

/// What to save from a navigating filter.
pub fn to_stored(st: &NavigatorState, model: LdvModelKind, generation: u64) -> StoredCalibration {
    let mut covariance = [[0.0; 8]; 8];
    for (i, row) in covariance.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            // Symmetrised: the file is read back through the PSD check.
            *x = 0.5 * (st.cal_cov[(i, j)] + st.cal_cov[(j, i)]);
        }
    }
    StoredCalibration {
        model: model.name().into(),
        values: st.cal.as_array(),
        covariance,
        updates: st.counters.updates,
        generation,
    }
}
