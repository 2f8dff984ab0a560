//! The one error type of nav-io.
use std::path::PathBuf;
use thiserror::Error;

/// Errors reading or writing ldv-nav files.
#[derive(Debug, Error)]
pub enum IoError {
    /// Opening, reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A line could not be parsed.
    #[error("{path}:{line}: field '{field}': {reason}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// Field name as in docs/formats.md.
        field: &'static str,
        /// What was wrong.
        reason: String,
    },
}

impl IoError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
