//! Crash-safe persistence of the LDV calibration (docs/formats.md section 8):
//! written to a temporary file in the same directory, fsynced, renamed over
//! the old file, and the directory fsynced, so a crash at any point leaves
//! either the old or the new file, never a mix. Loading checks the format
//! name, the version and every value; a corrupt or foreign file is an error
//! that names the file (the caller sets it aside and starts from defaults).
use crate::error::IoError;
use std::io::Write;
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// Format name written in every file.
pub const FORMAT: &str = "ldvnav-calibration";
/// Current version.
pub const VERSION: u32 = 1;

/// What is persisted: the 8 paper parameters (state order phi_x, phi_z, dk,
/// l_bg x/y/z, l_mg_x, l_mg_z; SI units), their covariance, and provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredCalibration {
    /// "carrier-centre" or "traditional".
    pub model: String,
    /// Values in state order.
    pub values: [f64; 8],
    /// Covariance in state order.
    pub covariance: [[f64; 8]; 8],
    /// LDV/NHC updates behind the estimate.
    pub updates: u64,
    /// Monotonically increasing save counter.
    pub generation: u64,
}

fn bad(path: &Path, field: &'static str, reason: impl Into<String>) -> IoError {
    IoError::Parse {
        path: path.to_path_buf(),
        line: 0,
        field,
        reason: reason.into(),
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
struct OnDisk {
    format: String,
    version: u32,
    model: String,
    generation: u64,
    updates: u64,
    values: Vec<f64>,
    covariance: Vec<Vec<f64>>,
}

/// Serialise (pretty JSON, shortest round-trip floats).
pub fn to_text(c: &StoredCalibration) -> String {
    let d = OnDisk {
        format: FORMAT.into(),
        version: VERSION,
        model: c.model.clone(),
        generation: c.generation,
        updates: c.updates,
        values: c.values.to_vec(),
        covariance: c.covariance.iter().map(|r| r.to_vec()).collect(),
    };
    serde_json::to_string_pretty(&d).expect("plain data serialises") + "\n"
}

/// Parse and validate; the error names the file and the field.
pub fn from_text(path: &Path, text: &str) -> Result<StoredCalibration, IoError> {
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| bad(path, "file", format!("not JSON: {e}")))?;
    if v.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
        return Err(bad(path, "format", format!("not an {FORMAT} file")));
    }
    match v.get("version").and_then(|x| x.as_u64()) {
        Some(x) if x == u64::from(VERSION) => {}
        Some(x) => {
            return Err(bad(
                path,
                "version",
                format!("version {x}, this build reads {VERSION}"),
            ))
        }
        None => return Err(bad(path, "version", "missing")),
    }
    let d: OnDisk = serde_json::from_value(v).map_err(|e| bad(path, "file", e.to_string()))?;
    if d.model != "carrier-centre" && d.model != "traditional" {
        return Err(bad(path, "model", format!("unknown model '{}'", d.model)));
    }
    let values: [f64; 8] = d
        .values
        .try_into()
        .map_err(|v: Vec<f64>| bad(path, "values", format!("{} numbers, expected 8", v.len())))?;
    if d.covariance.len() != 8 || d.covariance.iter().any(|r| r.len() != 8) {
        return Err(bad(path, "covariance", "must be 8 rows of 8"));
    }
    let mut covariance = [[0.0; 8]; 8];
    for (i, row) in d.covariance.iter().enumerate() {
        covariance[i].copy_from_slice(row);
        if covariance[i][i].is_nan() || covariance[i][i] < 0.0 {
            return Err(bad(
                path,
                "covariance",
                format!("negative or NaN variance in row {i}"),
            ));
        }
    }
    if values
        .iter()
        .chain(covariance.iter().flatten())
        .any(|x| !x.is_finite())
    {
        return Err(bad(path, "values", "non-finite number"));
    }
    Ok(StoredCalibration {
        model: d.model,
        values,
        covariance,
        updates: d.updates,
        generation: d.generation,
    })
}

/// Load `path`.
pub fn load(path: &Path) -> Result<StoredCalibration, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::io(path, e))?;
    from_text(path, &text)
}

/// Mode of a saved calibration: rw for the service, r for its group.
pub const FILE_MODE: u32 = 0o640;

/// Save atomically: temp file, fsync, rename, fsync the directory.
pub fn save(path: &Path, c: &StoredCalibration) -> Result<(), IoError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp: PathBuf = dir.join(format!(
        ".{}.tmp",
        path.file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("calibration")
    ));
    {
        // Owner read/write, group read, nobody else (docs/reliability.md):
        // the file is the vehicle's calibration, not for anyone to replace.
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            .mode(FILE_MODE)
            .open(&tmp)
            .map_err(|e| IoError::io(&tmp, e))?;
        // A temporary left by an earlier process keeps its old mode: set it.
        f.set_permissions(std::fs::Permissions::from_mode(FILE_MODE))
            .map_err(|e| IoError::io(&tmp, e))?;
        f.write_all(to_text(c).as_bytes())
            .map_err(|e| IoError::io(&tmp, e))?;
        f.sync_all().map_err(|e| IoError::io(&tmp, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| IoError::io(path, e))?;
    std::fs::File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(|e| IoError::io(dir, e))?;
    Ok(())
}

/// Move an unreadable file aside (`NAME.bad-N`) so the next save does not
/// destroy the evidence; returns the new name.
pub fn set_aside(path: &Path) -> Result<PathBuf, IoError> {
    for n in 0..1000 {
        let dst = PathBuf::from(format!("{}.bad-{n}", path.display()));
        if !dst.exists() {
            std::fs::rename(path, &dst).map_err(|e| IoError::io(path, e))?;
            return Ok(dst);
        }
    }
    Err(bad(path, "file", "too many set-aside copies"))
}
