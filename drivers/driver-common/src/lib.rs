//! What the ldv-nav drivers share beyond IPC (`ldvnav-ipc`) and the systemd
//! plumbing (`ldvnav-daemon`): pacing a recorded replay so that drivers
//! replaying one drive stay aligned on a common origin, the CRC both wire
//! protocols use and the unwrapping of their 32-bit device clocks.
#![forbid(unsafe_code)]
pub mod crc;
mod device_clock;
mod pace;
pub use device_clock::DeviceClock;
pub use pace::{Due, ReplayPace};
