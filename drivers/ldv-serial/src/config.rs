//! The LDV driver's TOML configuration (docs/protocols/ldv-serial.md).
use driver_common::{BadField, Checked};

/// The driver's configuration; command-line flags override it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LdvConfig {
    /// Serial device.
    pub port: Option<String>,
    /// Baud rate (8N1, no flow control).
    pub baud: u32,
    /// Replay pace.
    pub replay_speed: f64,
}

impl Default for LdvConfig {
    fn default() -> Self {
        Self {
            port: None,
            baud: 460_800,
            replay_speed: 1.0,
        }
    }
}

impl Checked for LdvConfig {
    fn check(&self) -> Result<(), BadField> {
        if self.baud < 9600 {
            return Err(BadField {
                field: "baud",
                reason: "at least 9600 (100 frames/s of 17 bytes)".into(),
            });
        }
        if !(self.replay_speed.is_finite() && self.replay_speed >= 0.0) {
            return Err(BadField {
                field: "replay_speed",
                reason: ">= 0 (0: as fast as possible)".into(),
            });
        }
        Ok(())
    }
}
