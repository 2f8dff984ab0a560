//! # imu-can: the ldv-nav IMU driver's library
//!
//! The pure codec ([`proto`], [`reassembly`]) and what turns its records
//! into samples ([`codec`]) are what the drivers' one shell
//! (`driver_common::Shell`) wraps, with the sources of [`source`]; the
//! protocol is specified in `docs/protocols/imu-can.md` and
//! `docs/protocols/imu-can.dbc`.
#![forbid(unsafe_code)]

pub mod candump;
pub mod codec;
mod config;
pub mod dbc;
pub mod live;
pub mod proto;
pub mod reassembly;
pub mod source;

pub use codec::ImuCodec;
pub use config::ImuConfig;
pub use dbc::{mapping::DbcMapping, DbcImuCodec};
pub use proto::ImuRecord;
pub use reassembly::{CanIds, DecodeStats, Decoded, Reassembler};
