//! What the ldv-nav drivers share beyond IPC (`ldvnav-ipc`) and the systemd
//! plumbing (`ldvnav-daemon`): pacing a recorded replay so that drivers
//! replaying one drive stay aligned on a common origin.
#![forbid(unsafe_code)]
mod pace;
pub use pace::{Due, ReplayPace};
