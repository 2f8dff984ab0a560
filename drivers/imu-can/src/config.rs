//! The IMU driver's TOML configuration (docs/protocols/imu-can.md).
use driver_common::{BadField, Checked};

/// The driver's configuration; command-line flags override it.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuConfig {
    /// SocketCAN interface.
    pub iface: Option<String>,
    /// First classic identifier.
    pub classic_base_id: u32,
    /// CAN FD identifier.
    pub fd_id: u32,
    /// Nominal sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Replay pace.
    pub replay_speed: f64,
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            iface: None,
            classic_base_id: 0x100,
            fd_id: 0x110,
            sample_rate_hz: 200.0,
            replay_speed: 1.0,
        }
    }
}

impl Checked for ImuConfig {
    fn check(&self) -> Result<(), BadField> {
        let bad = |field, reason: &str| {
            Err(BadField {
                field,
                reason: reason.into(),
            })
        };
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return bad("sample_rate_hz", "> 0");
        }
        for (field, id) in [
            ("classic_base_id", self.classic_base_id),
            ("fd_id", self.fd_id),
        ] {
            if id > 0x1FFF_FFFF {
                return bad(field, "a CAN identifier (< 2^29)");
            }
        }
        if !(self.replay_speed.is_finite() && self.replay_speed >= 0.0) {
            return bad("replay_speed", ">= 0 (0: as fast as possible)");
        }
        Ok(())
    }
}
