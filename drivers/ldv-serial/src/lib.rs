//! # ldv-serial: the ldv-nav LDV driver's library
//!
//! The pure framer ([`proto`]) and what turns its frames into samples
//! ([`codec`]) are what the drivers' one shell (`driver_common::Shell`)
//! wraps, with the sources of [`source`]; the protocol is specified in
//! `docs/protocols/ldv-serial.md`.
#![forbid(unsafe_code)]

pub mod capture;
pub mod codec;
mod config;
pub mod proto;
pub mod source;

pub use codec::LdvCodec;
pub use config::LdvConfig;
pub use proto::{Decoded, Framer, FramerStats, LdvFrame};
