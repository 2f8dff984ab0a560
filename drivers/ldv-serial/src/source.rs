//! The LDV driver's sources for the shell (`driver_common::Source`): the
//! live serial port, the replay of a capture file, and a live source that
//! also records what it reads into a capture ([`Recording`]).
use crate::capture::{CaptureReader, CaptureWriter};
use driver_common::{Due, Event, ReplayPace, Source};
use ldvnav_ipc::monotonic_ns;
use std::io::{Read, Write};
use std::time::Duration;

/// Bytes read from the port at most per poll.
pub const READ_CHUNK: usize = 4096;
/// Wait after a failed read or reopen before the next attempt.
pub const LINK_RETRY: Duration = Duration::from_millis(200);

/// A serial port, 8N1, no flow control, 100 ms read timeout; reopened after a
/// failure. Chunks are stamped with `clock` (CLOCK_MONOTONIC in the driver)
/// when the read returns.
pub struct SerialLive {
    path: String,
    baud: u32,
    port: Option<serialport::TTYPort>,
    errors: u64,
    clock: fn() -> u64,
    buf: Box<[u8; READ_CHUNK]>,
    n: usize,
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
            buf: Box::new([0; READ_CHUNK]),
            n: 0,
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

impl Source for SerialLive {
    type Item = [u8];
    fn poll(&mut self) -> Event {
        let port = match &mut self.port {
            Some(p) => p,
            None => match Self::port(&self.path, self.baud) {
                Ok(p) => self.port.insert(p),
                Err(e) => {
                    self.errors += 1;
                    return Event::LinkError {
                        what: format!("{}: {e}", self.path),
                        retry: LINK_RETRY,
                    };
                }
            },
        };
        match port.read(&mut self.buf[..]) {
            Ok(0) => Event::Idle(Duration::ZERO),
            Ok(n) => {
                self.n = n;
                Event::Ready {
                    rx_ns: Some((self.clock)()),
                }
            }
            // A signal interrupts the read; the timeout already waited.
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::Interrupted
                ) =>
            {
                Event::Idle(Duration::ZERO)
            }
            Err(e) => {
                self.errors += 1;
                self.port = None;
                Event::LinkError {
                    what: format!("{}: {e}", self.path),
                    retry: LINK_RETRY,
                }
            }
        }
    }
    fn current(&self) -> &[u8] {
        &self.buf[..self.n]
    }
    fn is_up(&self) -> bool {
        self.port.is_some()
    }
    fn link_errors(&self) -> u64 {
        self.errors
    }
}

/// Replay of a capture at `speed` times the recorded pace (0 = as fast as
/// possible), optionally on a common origin (driver_common::ReplayPace); one
/// recorded chunk per input, stamped by the shell when handed out.
pub struct CaptureReplay<R: Read> {
    rd: CaptureReader<R>,
    pace: ReplayPace,
    /// A chunk read but not yet due.
    pending: Option<u64>,
    chunk: Vec<u8>,
}

impl<R: Read> CaptureReplay<R> {
    /// From an opened capture; `origin_ns`: the replay's common CLOCK_MONOTONIC origin.
    pub fn new(rd: CaptureReader<R>, speed: f64, origin_ns: Option<u64>) -> Self {
        Self {
            rd,
            pace: ReplayPace::new(speed, origin_ns),
            pending: None,
            // A record's length is a u16: no chunk outgrows this.
            chunk: Vec::with_capacity(1 << 16),
        }
    }

    /// Whether the file ended inside a record.
    pub fn truncated(&self) -> bool {
        self.rd.truncated()
    }
}

impl<R: Read> Source for CaptureReplay<R> {
    type Item = [u8];
    fn poll(&mut self) -> Event {
        loop {
            let t = match self.pending.take() {
                Some(t) => t,
                None => match self.rd.next_chunk() {
                    Ok(Some((t, bytes))) => {
                        self.chunk.clear();
                        self.chunk.extend_from_slice(bytes);
                        t
                    }
                    Ok(None) => return Event::End,
                    Err(e) => return Event::Failed(format!("reading the capture: {e}")),
                },
            };
            match self.pace.due(t, monotonic_ns()) {
                Due::Now => return Event::Ready { rx_ns: None },
                Due::Skip => continue,
                Due::In(wait) => {
                    self.pending = Some(t);
                    return Event::Idle(wait);
                }
            }
        }
    }
    fn current(&self) -> &[u8] {
        &self.chunk
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
    fn summary(&self) -> String {
        format!(
            "{} capture records before the replay origin skipped{}",
            self.pace.skipped(),
            if self.truncated() {
                ", the capture ends inside a record"
            } else {
                ""
            }
        )
    }
}

/// A live source whose every chunk is also written to a capture (with its
/// reception time), so the drive can be replayed byte for byte.
pub struct Recording<S, W: Write> {
    live: S,
    w: CaptureWriter<W>,
}

impl<S: Source<Item = [u8]>, W: Write> Recording<S, W> {
    /// Record what `live` reads into `w`.
    pub fn new(live: S, w: CaptureWriter<W>) -> Self {
        Self { live, w }
    }

    /// Close the capture.
    pub fn finish(self) -> std::io::Result<W> {
        self.w.finish()
    }
}

impl<S: Source<Item = [u8]>, W: Write> Source for Recording<S, W> {
    type Item = [u8];
    fn poll(&mut self) -> Event {
        let e = self.live.poll();
        if let Event::Ready { rx_ns } = e {
            let t_ns = rx_ns.unwrap_or_else(monotonic_ns);
            if let Err(err) = self.w.chunk(t_ns, self.live.current()) {
                return Event::Failed(format!("writing the capture: {err}"));
            }
            return Event::Ready { rx_ns: Some(t_ns) };
        }
        e
    }
    fn current(&self) -> &[u8] {
        self.live.current()
    }
    fn is_up(&self) -> bool {
        self.live.is_up()
    }
    fn link_errors(&self) -> u64 {
        self.live.link_errors()
    }
    fn summary(&self) -> String {
        self.live.summary()
    }
}
