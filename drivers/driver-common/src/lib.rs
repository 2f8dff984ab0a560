//! The ldv-nav drivers' one shell: the source trait ([`Source`]) both the
//! live devices and the recordings implement, the loop that polls a source,
//! decodes with the driver's [`Codec`] and publishes ([`Shell`]: status
//! throttle, open-retry, signals, sd_notify, exit line), the shared command
//! line and configuration loading, the pacing of a recorded replay on a
//! common origin, the CRC both wire protocols use and the unwrapping of their
//! 32-bit device clocks. IPC itself is `ldvnav-ipc`; the systemd plumbing
//! `ldvnav-daemon`.
#![forbid(unsafe_code)]
mod config;
pub mod crc;
mod device_clock;
mod error;
mod pace;
mod shell;
mod source;
pub use config::{load_config, BadField, Checked, ReplayArgs};
pub use device_clock::DeviceClock;
pub use error::DriverError;
pub use pace::{Due, ReplayPace};
pub use shell::{
    Codec, Counts, Rx, Shell, Step, OPEN_RETRY, SIGNAL_CHECK_NS, SIGNAL_CHECK_POLLS,
    STATUS_CHECK_POLLS, STATUS_PERIOD_NS,
};
pub use source::{Event, Scripted, Source};
