//! # ldvnav-log: the log file format (docs/formats.md section 9)
//!
//! `LDVLOG1\n`, then the header as one record, then records. A record is
//! `len: u32 LE | crc32: u32 LE | len bytes of postcard`, the CRC-32 (IEEE)
//! over the payload. postcard replaces bincode (unmaintained: 3.0.0 is a
//! `compile_error!` tombstone, RUSTSEC-2025-0141 covers every version);
//! its wire format is documented and stable. A reader stops at the first
//! record that is cut off (a crash mid-write) and returns everything before
//! it; a record whose checksum fails in the middle of a file is counted and
//! skipped by its length.
#![forbid(unsafe_code)]
use ldvnav_types::{
    CalibrationMsg, DrMsg, DriverStatus, FusionStatus, ImuSample, LdvSample, NavStateMsg,
    VelocityMsg,
};
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};
use thiserror::Error;

/// File magic.
pub const MAGIC: &[u8; 8] = b"LDVLOG1\n";
/// Largest record accepted, bytes (a corrupt length cannot make the reader allocate more).
pub const MAX_RECORD: u32 = 1 << 20;

/// The one error type of the log crate.
#[derive(Debug, Error)]
pub enum LogError {
    /// I/O.
    #[error("log I/O: {0}")]
    Io(#[from] std::io::Error),
    /// Not a log file, or an unreadable header.
    #[error("not an ldv-nav log: {0}")]
    Format(String),
    /// Encoding failed.
    #[error("encoding: {0}")]
    Encode(String),
}

/// First record of every file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// `ldvnav_types::SCHEMA_VERSION` of the writer.
    pub schema_version: u32,
    /// Free-form configuration (e.g. TOML) of the writer.
    pub config: String,
    /// Start time, CLOCK_MONOTONIC ns.
    pub start_mono_ns: u64,
    /// Wall-clock start, Unix ns.
    pub start_unix_ns: u64,
}

/// One logged message.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Record {
    /// From `ldvnav/imu`.
    Imu(ImuSample),
    /// From `ldvnav/ldv`.
    Ldv(LdvSample),
    /// From `ldvnav/driver-status`.
    DriverStatus(DriverStatus),
    /// Messages the logger itself lost on a service (seq gap), with the service's index.
    Lost {
        /// [`SERVICES`] index: 0 IMU, 1 LDV, 2 driver status, 3 velocity, 4 nav,
        /// 5 calibration, 6 fusion status, 7 dead reckoning.
        service: u8,
        /// Samples lost.
        count: u64,
    },
    /// From `ldvnav/velocity`.
    Velocity(VelocityMsg),
    /// From `ldvnav/nav`.
    Nav(NavStateMsg),
    /// From `ldvnav/calibration`.
    Calibration(CalibrationMsg),
    /// From `ldvnav/status`.
    FusionStatus(FusionStatus),
    /// From `ldvnav/dr`.
    Dr(DrMsg),
}

/// Short names of the logged services, in `Record::Lost` index order (also
/// the CSV file names of the exporter).
pub const SERVICES: [&str; 8] = [
    "imu",
    "ldv",
    "driver_status",
    "velocity",
    "nav",
    "calibration",
    "status",
    "dr",
];

impl Record {
    /// [`SERVICES`] index of a message record (None for `Lost`).
    pub fn service(&self) -> Option<usize> {
        Some(match self {
            Record::Imu(_) => 0,
            Record::Ldv(_) => 1,
            Record::DriverStatus(_) => 2,
            Record::Velocity(_) => 3,
            Record::Nav(_) => 4,
            Record::Calibration(_) => 5,
            Record::FusionStatus(_) => 6,
            Record::Dr(_) => 7,
            Record::Lost { .. } => return None,
        })
    }
}

/// Writes a log. Records go through a reusable buffer (no allocation per record
/// once the buffer has grown to the largest record).
pub struct LogWriter<W: Write> {
    w: W,
    buf: Vec<u8>,
}

impl<W: Write> LogWriter<W> {
    /// Start a log with its header.
    pub fn new(mut w: W, header: &Header) -> Result<Self, LogError> {
        w.write_all(MAGIC)?;
        let mut me = Self {
            w,
            buf: Vec::with_capacity(256),
        };
        me.frame(header)?;
        Ok(me)
    }

    fn frame<T: Serialize>(&mut self, v: &T) -> Result<(), LogError> {
        self.buf.clear();
        self.buf.extend_from_slice(&[0u8; 8]);
        let buf = std::mem::take(&mut self.buf);
        let mut buf = postcard::to_extend(v, buf).map_err(|e| LogError::Encode(e.to_string()))?;
        let len = (buf.len() - 8) as u32;
        let crc = crc32fast::hash(&buf[8..]);
        buf[..4].copy_from_slice(&len.to_le_bytes());
        buf[4..8].copy_from_slice(&crc.to_le_bytes());
        let r = self.w.write_all(&buf);
        self.buf = buf;
        Ok(r?)
    }

    /// Append one record.
    pub fn append(&mut self, r: &Record) -> Result<(), LogError> {
        self.frame(r)
    }

    /// Flush the writer (the logger fsyncs the file on its period).
    pub fn flush(&mut self) -> Result<(), LogError> {
        Ok(self.w.flush()?)
    }

    /// The inner writer.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.w
    }
}

/// What reading a whole log found.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadLog {
    /// Header.
    pub header: Header,
    /// Whole, valid records in order.
    pub records: Vec<Record>,
    /// Records skipped because their checksum or content was bad.
    pub corrupt: u64,
    /// The file ends inside a record (cut off by a crash).
    pub truncated: bool,
}

enum Frame {
    /// Clean end of file at a frame boundary.
    End,
    /// A whole frame with a good checksum (payload in the buffer).
    Ok,
    /// A whole frame whose checksum failed (skipped by its length).
    BadCrc,
    /// The file ends inside the frame, or the length is implausible.
    CutOff,
}

fn read_frame(r: &mut impl Read, buf: &mut Vec<u8>) -> Result<Frame, LogError> {
    let mut h = [0u8; 8];
    match read_full(r, &mut h)? {
        0 => return Ok(Frame::End),
        8 => {}
        _ => return Ok(Frame::CutOff),
    }
    let len = u32::from_le_bytes([h[0], h[1], h[2], h[3]]);
    let crc = u32::from_le_bytes([h[4], h[5], h[6], h[7]]);
    if len > MAX_RECORD {
        return Ok(Frame::CutOff);
    }
    buf.resize(len as usize, 0);
    if read_full(r, buf)? < len as usize {
        return Ok(Frame::CutOff);
    }
    Ok(if crc32fast::hash(buf) == crc {
        Frame::Ok
    } else {
        Frame::BadCrc
    })
}

/// Read a log: header, then every whole record up to the first cut-off one.
pub fn read_log(mut r: impl Read) -> Result<ReadLog, LogError> {
    let mut m = [0u8; 8];
    if read_full(&mut r, &mut m)? < 8 || &m != MAGIC {
        return Err(LogError::Format("bad magic".into()));
    }
    let mut buf = Vec::new();
    let header: Header = match read_frame(&mut r, &mut buf)? {
        Frame::Ok => {
            postcard::from_bytes(&buf).map_err(|e| LogError::Format(format!("header: {e}")))?
        }
        _ => return Err(LogError::Format("header missing or corrupt".into())),
    };
    let mut out = ReadLog {
        header,
        records: Vec::new(),
        corrupt: 0,
        truncated: false,
    };
    loop {
        match read_frame(&mut r, &mut buf)? {
            Frame::End => break,
            Frame::Ok => match postcard::from_bytes::<Record>(&buf) {
                Ok(rec) => out.records.push(rec),
                Err(_) => out.corrupt += 1,
            },
            Frame::BadCrc => out.corrupt += 1,
            Frame::CutOff => {
                out.truncated = true;
                break;
            }
        }
    }
    Ok(out)
}

fn read_full(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}
