//! # imu-can: the ldv-nav IMU driver's library
//!
//! The pure codec ([`proto`], [`reassembly`]) is what the driver process
//! wraps; the protocol is specified in `docs/protocols/imu-can.md` and
//! `docs/protocols/imu-can.dbc`.
#![forbid(unsafe_code)]

pub mod candump;
pub mod live;
pub mod proto;
pub mod reassembly;
pub mod source;

pub use proto::ImuRecord;
pub use reassembly::{CanIds, DecodeStats, Decoded, Reassembler};
