//! What the ldv-nav drivers share beyond IPC (`ldvnav-ipc`) and the systemd
//! plumbing (`ldvnav-daemon`): pacing a recorded replay so that drivers
//! replaying one drive stay aligned on a common origin, and the CRC both
//! wire protocols use.
#![forbid(unsafe_code)]
pub mod crc;
mod pace;
pub use pace::{Due, ReplayPace};
