//! can-utils candump log files (`(1700000000.123456) can0 100#0102...`, `##`
//! plus a flags digit for CAN FD): writing, and reading through
//! `socketcan::dump` (which also parses remote and error frames).
use socketcan::{CanAnyFrame, EmbeddedFrame, Frame};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// One received or replayed frame, fixed storage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RxFrame {
    /// Time stamp, us (log time, or reception time for live sources).
    pub t_us: u64,
    /// Identifier without flag bits.
    pub id: u32,
    /// Kind of frame.
    pub kind: FrameKind,
    /// Data length.
    pub len: u8,
    /// Data.
    pub data: [u8; 64],
}

/// Frame kinds a source can deliver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    /// Classic data frame.
    Data,
    /// CAN FD data frame.
    Fd,
    /// Remote frame (ignored by the protocol).
    Remote,
    /// Error frame (counted as a link error).
    Error,
}

impl RxFrame {
    /// A data frame of `bytes` (at most 64) on `id` at `t_us`.
    pub fn data(t_us: u64, id: u32, bytes: &[u8]) -> Self {
        let mut data = [0u8; 64];
        let n = bytes.len().min(64);
        data[..n].copy_from_slice(&bytes[..n]);
        Self {
            t_us,
            id,
            kind: if n > 8 {
                FrameKind::Fd
            } else {
                FrameKind::Data
            },
            len: n as u8,
            data,
        }
    }

    /// The five classic frames of one record, 20 µs apart from `t_us`, as a
    /// bus would deliver them (tests and benches of the driver's shell).
    pub fn classic(rec: &crate::ImuRecord, ids: &crate::CanIds, t_us: u64) -> [Self; 5] {
        let fr = rec.to_classic();
        std::array::from_fn(|i| {
            Self::data(t_us + 20 * i as u64, ids.classic_base + i as u32, &fr[i])
        })
    }

    /// From a socketcan frame.
    pub fn from_any(t_us: u64, f: &CanAnyFrame) -> Self {
        let (kind, d): (FrameKind, &[u8]) = match f {
            CanAnyFrame::Normal(x) => (FrameKind::Data, x.data()),
            CanAnyFrame::Fd(x) => (FrameKind::Fd, x.data()),
            CanAnyFrame::Remote(_) => (FrameKind::Remote, &[]),
            CanAnyFrame::Error(x) => (FrameKind::Error, x.data()),
        };
        let mut data = [0u8; 64];
        let n = d.len().min(64);
        data[..n].copy_from_slice(&d[..n]);
        Self {
            t_us,
            id: f.raw_id(),
            kind,
            len: n as u8,
            data,
        }
    }

    /// The data bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.data[..usize::from(self.len)]
    }

    /// What a codec decodes of this frame: the data of a data frame
    /// (classic or FD); None for a remote frame, and for an error frame,
    /// which is counted in `error_frames` (the status's link errors) and logged.
    pub fn payload(&self, error_frames: &mut u64) -> Option<&[u8]> {
        match self.kind {
            FrameKind::Error => {
                *error_frames += 1;
                tracing::warn!(id = self.id, "CAN error frame");
                None
            }
            FrameKind::Remote => None,
            FrameKind::Data | FrameKind::Fd => Some(self.bytes()),
        }
    }
}

/// Write one log line.
pub fn write_line(
    w: &mut impl Write,
    t_us: u64,
    iface: &str,
    id: u32,
    data: &[u8],
    fd: bool,
) -> std::io::Result<()> {
    let mut hex = String::with_capacity(2 * data.len());
    for b in data {
        let _ = write!(hex, "{b:02X}");
    }
    let idtxt = if id > 0x7FF {
        format!("{id:08X}")
    } else {
        format!("{id:03X}")
    };
    if fd {
        writeln!(
            w,
            "({}.{:06}) {iface} {idtxt}##0{hex}",
            t_us / 1_000_000,
            t_us % 1_000_000
        )
    } else {
        writeln!(
            w,
            "({}.{:06}) {iface} {idtxt}#{hex}",
            t_us / 1_000_000,
            t_us % 1_000_000
        )
    }
}

/// Iterator over the frames of a candump log; parse errors carry the line number.
pub struct LogReader<R = std::io::BufReader<std::fs::File>> {
    inner: socketcan::dump::Reader<R>,
    line: usize,
}

impl LogReader {
    /// Open a log.
    pub fn open(path: &Path) -> std::io::Result<Self> {
        Ok(Self {
            inner: socketcan::dump::Reader::from_file(path)?,
            line: 0,
        })
    }
}

impl<R: std::io::Read> LogReader<std::io::BufReader<R>> {
    /// A log from any reader (a pipe, bytes in memory).
    pub fn from_reader(r: R) -> Self {
        Self {
            inner: socketcan::dump::Reader::from_reader(r),
            line: 0,
        }
    }
}

impl<R: std::io::BufRead> Iterator for LogReader<R> {
    type Item = Result<RxFrame, (usize, String)>;
    fn next(&mut self) -> Option<Self::Item> {
        let r = self.inner.next()?;
        self.line += 1;
        Some(match r {
            Ok(rec) => Ok(RxFrame::from_any(rec.t_us, &rec.frame)),
            Err(e) => Err((self.line, e.to_string())),
        })
    }
}

/// Write one IMU record as the driver reads it: one CAN FD frame on
/// `ids.fd`, or the five classic frames on `ids.classic_base + i`, 20 µs
/// apart (docs/protocols/imu-can.md).
pub fn write_record(
    w: &mut impl Write,
    t_us: u64,
    iface: &str,
    ids: &crate::CanIds,
    rec: &crate::ImuRecord,
    fd: bool,
) -> std::io::Result<()> {
    if fd {
        return write_line(w, t_us, iface, ids.fd, &rec.to_fd(), true);
    }
    for (i, fr) in rec.to_classic().iter().enumerate() {
        write_line(
            w,
            t_us + 20 * i as u64,
            iface,
            ids.classic_base + i as u32,
            fr,
            false,
        )?;
    }
    Ok(())
}
