//! # ldv-serial: the ldv-nav LDV driver's library
//!
//! The pure framer ([`proto`]) is what the driver process wraps; the
//! protocol is specified in `docs/protocols/ldv-serial.md`.
#![forbid(unsafe_code)]

pub mod capture;
pub mod proto;
pub mod source;

pub use proto::{Decoded, Framer, FramerStats, LdvFrame};
