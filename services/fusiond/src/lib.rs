//! # fusiond: the fusion daemon's logic
//!
//! The process (`src/main.rs`) is a thin iceoryx2 shell around [`engine::Fusion`],
//! which is pure like the navigation core: inputs and the reception clock are
//! passed in, outputs come back as messages to publish. docs/services.md
//! describes the rules (input order, gaps, degraded modes, persistence).
#![forbid(unsafe_code)]

pub mod config;
pub mod drain;
pub mod engine;
pub mod inputs;
pub mod msgs;
pub mod persist;
pub mod reorder;
pub mod timeguard;

use thiserror::Error;

/// The one error type of the fusiond library.
#[derive(Debug, Error)]
pub enum FusionError {
    /// A configuration value is invalid; names the field.
    #[error("configuration: {field}: {reason}")]
    Config {
        /// The field.
        field: String,
        /// Why.
        reason: String,
    },
    /// The navigation core refused its configuration.
    #[error(transparent)]
    Nav(#[from] nav_core::NavError),
    /// Reading or writing the calibration file.
    #[error(transparent)]
    Io(#[from] nav_io::IoError),
}
