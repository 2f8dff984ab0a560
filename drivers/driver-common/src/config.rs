//! What both drivers' command lines and TOML configurations share: the
//! replay options and the loading of a configuration whose errors name the
//! file and the field.
use crate::DriverError;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// The options of `run` both drivers have (each adds its device's own).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReplayArgs {
    /// TOML configuration (docs/protocols/); flags override it.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Recording to replay (a candump log, an LDV capture) instead of the live device.
    #[arg(long)]
    pub replay: Option<PathBuf>,
    /// Replay pace: multiple of the recorded pace (0 = as fast as possible).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Common replay origin, CLOCK_MONOTONIC ns: the recording's zero (its
    /// first second) plays then, so drivers replaying one drive stay aligned
    /// and a restarted driver resumes where the others are.
    #[arg(long)]
    pub replay_origin_ns: Option<u64>,
}

/// A configuration field that deserialised but is out of its range.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadField {
    /// The field's TOML name.
    pub field: &'static str,
    /// What it must be.
    pub reason: String,
}

/// A driver configuration: checked after parsing.
pub trait Checked {
    /// The first field out of its range, if any.
    fn check(&self) -> Result<(), BadField>;
}

/// The configuration in `path` (defaults without one), parsed and checked;
/// an error names the file and the field.
pub fn load_config<T: DeserializeOwned + Default + Checked>(
    path: Option<&Path>,
) -> Result<T, DriverError> {
    let Some(p) = path else {
        return Ok(T::default());
    };
    let bad = |reason: String| DriverError::Config {
        path: p.display().to_string(),
        reason,
    };
    let text = std::fs::read_to_string(p).map_err(|e| bad(format!("cannot read: {e}")))?;
    let c: T = toml::from_str(&text).map_err(|e| bad(format!("invalid configuration: {e}")))?;
    c.check()
        .map_err(|f| bad(format!("{} must be {}", f.field, f.reason)))?;
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Default, Debug)]
    #[serde(deny_unknown_fields)]
    struct Cfg {
        #[serde(default)]
        rate_hz: f64,
    }

    impl Checked for Cfg {
        fn check(&self) -> Result<(), BadField> {
            if self.rate_hz < 0.0 {
                return Err(BadField {
                    field: "rate_hz",
                    reason: ">= 0".into(),
                });
            }
            Ok(())
        }
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("drv.toml");
        let load = |text: &str| {
            std::fs::write(&p, text).unwrap();
            load_config::<Cfg>(Some(&p))
        };
        assert_eq!(load("rate_hz = 2.5\n").unwrap().rate_hz, 2.5);
        for (text, field) in [
            ("rate = 1.0\n", "rate"),
            ("rate_hz = \"x\"\n", "rate_hz"),
            ("rate_hz = -1.0\n", "rate_hz"),
        ] {
            let e = load(text).unwrap_err().to_string();
            assert!(e.contains("drv.toml") && e.contains(field), "{text}: {e}");
        }
        let missing = dir.path().join("none.toml");
        let e = load_config::<Cfg>(Some(&missing)).unwrap_err().to_string();
        assert!(e.contains("none.toml") && e.contains("cannot read"), "{e}");
        assert_eq!(load_config::<Cfg>(None).unwrap().rate_hz, 0.0);
    }
}
