//! The one error type of the driver shell.
use ldvnav_ipc::IpcError;

/// What can stop a driver.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    /// The configuration file is unreadable or a field is wrong (both named).
    #[error("{path}: {reason}")]
    Config {
        /// The file.
        path: String,
        /// What is wrong, with the field.
        reason: String,
    },
    /// Publishing failed.
    #[error(transparent)]
    Ipc(#[from] IpcError),
    /// The source cannot go on.
    #[error("source: {0}")]
    Source(String),
}
