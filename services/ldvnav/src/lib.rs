//! Library part of the `ldvnav` tools: running the system's processes
//! (used by `ldvnav demo` and the whole-system tests in `integration-tests/`).
#![forbid(unsafe_code)]
pub mod pipeline;
