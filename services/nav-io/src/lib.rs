//! # nav-io: the file formats of ldv-nav
//!
//! Every format is specified in `docs/formats.md`. Readers accept plain or
//! gzip files (detected by the gzip magic bytes, whatever the name), skip
//! blank lines and `#` comments, accept an optional header line, and report
//! a malformed line with the file, the line number and the field.
#![forbid(unsafe_code)]

mod error;
mod imu;
mod lines;
mod simple;
pub mod store;

pub use error::IoError;
pub use imu::{read_imu, read_imu_csv, read_imu_lines, read_kfgins, write_imu_csv, ImuFormat};
pub use lines::{create_text, open_text, DataLines};
pub use simple::{
    read_ldv_csv, read_ldv_lines, read_reference_csv, read_reference_lines, write_ldv_csv,
    write_reference_csv, LdvRow, RefRow,
};
