//! Whole-system tests live in `tests/`; this crate has no library code.
#![forbid(unsafe_code)]
