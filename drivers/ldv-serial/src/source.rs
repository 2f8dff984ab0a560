//! The one source trait of the LDV driver, with its live (serial port) and
//! replay (capture file) implementations; the driver's single loop polls it.
use crate::capture::CaptureReader;
use driver_common::{Due, ReplayPace};
use ldvnav_ipc::monotonic_ns;
use std::io::Read;
use std::time::Duration;

/// What a poll yields.
#[derive(Debug)]
pub enum ByteEvent {
    /// `n` bytes were written to the caller's buffer, received at `t_ns` (source clock).
    Bytes {
        /// Count.
        n: usize,
        /// Reception time of the chunk (capture time for a replay), ns.
        t_ns: u64,
    },
    /// Nothing now; poll again after this long.
    Idle(Duration),
    /// The link failed (reported once; the source recovers by itself).
    LinkError(String),
    /// A recording ended.
    End,
}

/// A source of serial bytes.
pub trait ByteSource {
    /// Next event; bytes go into `buf`.
    fn poll(&mut self, buf: &mut [u8]) -> ByteEvent;
    /// Whether the link is up.
    fn is_up(&self) -> bool;
    /// Link failures so far.
    fn link_errors(&self) -> u64;
    /// Records of a recording skipped because a common replay origin had
    /// already passed them when the driver started.
    fn skipped(&self) -> u64 {
        0
    }
}

/// A serial port, 8N1, no flow control, 100 ms read timeout; reopened after a failure.
pub struct SerialLive {
    path: String,
    baud: u32,
    port: Option<serialport::TTYPort>,
    errors: u64,
    clock: fn() -> u64,
}

impl SerialLive {
    /// Open the port (the error names the device).
    pub fn open(path: &str, baud: u32, clock: fn() -> u64) -> Result<Self, serialport::Error> {
        let port = Self::port(path, baud)?;
        Ok(Self {
            path: path.into(),
            baud,
            port: Some(port),
            errors: 0,
            clock,
        })
    }

    fn port(path: &str, baud: u32) -> Result<serialport::TTYPort, serialport::Error> {
        serialport::new(path, baud)
            .data_bits(serialport::DataBits::Eight)
            .parity(serialport::Parity::None)
            .stop_bits(serialport::StopBits::One)
            .flow_control(serialport::FlowControl::None)
            .timeout(Duration::from_millis(100))
            .open_native()
    }
}

impl ByteSource for SerialLive {
    fn poll(&mut self, buf: &mut [u8]) -> ByteEvent {
        let port = match &mut self.port {
            Some(p) => p,
            None => match Self::port(&self.path, self.baud) {
                Ok(p) => self.port.insert(p),
                Err(e) => {
                    self.errors += 1;
                    return ByteEvent::LinkError(format!("{}: {e}", self.path));
                }
            },
        };
        match port.read(buf) {
            Ok(0) => ByteEvent::Idle(Duration::ZERO),
            Ok(n) => ByteEvent::Bytes {
                n,
                t_ns: (self.clock)(),
            },
            // A signal interrupts the read; the timeout already waited.
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::Interrupted
                ) =>
            {
                ByteEvent::Idle(Duration::ZERO)
            }
            Err(e) => {
                self.errors += 1;
                self.port = None;
                ByteEvent::LinkError(format!("{}: {e}", self.path))
            }
        }
    }
    fn is_up(&self) -> bool {
        self.port.is_some()
    }
    fn link_errors(&self) -> u64 {
        self.errors
    }
}

/// Replay of a capture at `speed` times the recorded pace (0 = as fast as
/// possible), optionally on a common origin (driver_common::ReplayPace).
pub struct CaptureReplay<R: Read> {
    rd: CaptureReader<R>,
    pace: ReplayPace,
    pending: Option<(u64, usize)>,
    pending_buf: Vec<u8>,
    /// Bytes of `pending_buf` already handed out.
    off: usize,
}

impl<R: Read> CaptureReplay<R> {
    /// From an opened capture; `origin_ns`: the replay's common CLOCK_MONOTONIC origin.
    pub fn new(rd: CaptureReader<R>, speed: f64, origin_ns: Option<u64>) -> Self {
        Self {
            rd,
            pace: ReplayPace::new(speed, origin_ns),
            pending: None,
            pending_buf: Vec::with_capacity(1 << 16),
            off: 0,
        }
    }

    /// Whether the file ended inside a record.
    pub fn truncated(&self) -> bool {
        self.rd.truncated()
    }
}

impl<R: Read> ByteSource for CaptureReplay<R> {
    fn poll(&mut self, buf: &mut [u8]) -> ByteEvent {
        let (t, n) = loop {
            let (t, n) = match self.pending.take() {
                Some(p) => p,
                None => match self.rd.next_chunk() {
                    Ok(Some((t, bytes))) => {
                        self.pending_buf.clear();
                        self.pending_buf.extend_from_slice(bytes);
                        self.off = 0;
                        (t, bytes.len())
                    }
                    Ok(None) => return ByteEvent::End,
                    Err(e) => return ByteEvent::LinkError(e.to_string()),
                },
            };
            // A chunk already partly handed out is finished without asking again.
            if self.off > 0 {
                break (t, n);
            }
            match self.pace.due(t, monotonic_ns()) {
                Due::Now => break (t, n),
                Due::Skip => continue,
                Due::In(wait) => {
                    self.pending = Some((t, n));
                    return ByteEvent::Idle(wait);
                }
            }
        };
        // Hand out what fits; the rest of the chunk comes with the next poll.
        let k = (n - self.off).min(buf.len());
        buf[..k].copy_from_slice(&self.pending_buf[self.off..self.off + k]);
        self.off += k;
        if self.off < n {
            self.pending = Some((t, n));
        }
        ByteEvent::Bytes { n: k, t_ns: t }
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
    fn skipped(&self) -> u64 {
        self.pace.skipped()
    }
}
