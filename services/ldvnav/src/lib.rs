//! Library part of the `ldvnav` tools: running the system's processes and
//! reading their log back (used by `ldvnav demo` and the whole-system tests
//! in `integration-tests/`).
#![forbid(unsafe_code)]
pub mod encode;
pub mod pipeline;
pub mod procfs;
pub mod replay;
pub mod report;
