//! The one error type of nav-core.
use thiserror::Error;

/// Errors the navigation core reports to its caller.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum NavError {
    /// A sample carried NaN or infinity; it was rejected before touching any state.
    #[error("non-finite value in {what} at t = {t_s} s")]
    NonFinite { what: &'static str, t_s: f64 },
    /// A sample's interval was not positive or implausibly long.
    #[error("bad sample interval dt = {dt_s} s at t = {t_s} s (allowed (0, {max_s}] s)")]
    BadInterval { t_s: f64, dt_s: f64, max_s: f64 },
    /// A sample's time was not after the previous one.
    #[error("time went backwards or repeated: t = {t_s} s after {prev_s} s")]
    NonMonotonic { t_s: f64, prev_s: f64 },
    /// A configuration value was out of range; names the field.
    #[error("invalid configuration: {field}: {reason}")]
    Config { field: &'static str, reason: String },
    /// Alignment could not be computed (e.g. not enough data or degenerate geometry).
    #[error("alignment failed: {0}")]
    Alignment(&'static str),
}
