//! The IMU driver's sources for the shell (`driver_common::Source`): the
//! live SocketCAN interface and the replay of a candump log.
use crate::candump::{LogReader, RxFrame};
use crate::live::LiveCan;
use driver_common::{Due, Event, ReplayPace, Source};
use ldvnav_ipc::monotonic_ns;
use std::time::Duration;

/// How long a live read waits for a frame before the loop checks signals.
pub const READ_TIMEOUT: Duration = Duration::from_millis(100);

const NO_FRAME: RxFrame = RxFrame {
    t_us: 0,
    id: 0,
    kind: crate::candump::FrameKind::Remote,
    len: 0,
    data: [0; 64],
};

/// The live interface: frames stamped with their kernel reception time on
/// CLOCK_MONOTONIC.
pub struct Live {
    can: LiveCan,
    frame: RxFrame,
}

impl Live {
    /// Open `iface` (the error is the OS's).
    pub fn open(iface: &str) -> std::io::Result<Self> {
        Ok(Self {
            can: LiveCan::open(iface, READ_TIMEOUT)?,
            frame: NO_FRAME,
        })
    }
}

impl Source for Live {
    type Item = RxFrame;
    fn poll(&mut self) -> Event {
        match self.can.next_frame(|| monotonic_ns() / 1000) {
            Ok(Some(f)) => {
                self.frame = f;
                Event::Ready {
                    rx_ns: Some(f.t_us * 1000),
                }
            }
            // The read already waited up to its timeout.
            Ok(None) => Event::Idle(Duration::ZERO),
            // A failed reopen already waited its timeout.
            Err(e) => Event::LinkError {
                what: e.to_string(),
                retry: Duration::ZERO,
            },
        }
    }
    fn current(&self) -> &RxFrame {
        &self.frame
    }
    fn is_up(&self) -> bool {
        self.can.is_up()
    }
    fn link_errors(&self) -> u64 {
        self.can.link_errors
    }
    fn summary(&self) -> String {
        format!("{} reopenings", self.can.reopens)
    }
}

/// Replay of a candump log at `speed` times the recorded pace (0 = as fast
/// as possible), optionally on a common origin (driver_common::ReplayPace);
/// frames are stamped by the shell when handed out.
pub struct Replay {
    rd: LogReader,
    pace: ReplayPace,
    pending: Option<RxFrame>,
    frame: RxFrame,
    parse_errors: u64,
    /// Last parse error, for the log.
    pub last_error: Option<String>,
}

impl Replay {
    /// Open a log; `origin_ns`: the replay's common CLOCK_MONOTONIC origin.
    pub fn open(
        path: &std::path::Path,
        speed: f64,
        origin_ns: Option<u64>,
    ) -> std::io::Result<Self> {
        Ok(Self {
            rd: LogReader::open(path)?,
            pace: ReplayPace::new(speed, origin_ns),
            pending: None,
            frame: NO_FRAME,
            parse_errors: 0,
            last_error: None,
        })
    }

    /// Lines that could not be parsed.
    pub fn parse_errors(&self) -> u64 {
        self.parse_errors
    }
}

impl Source for Replay {
    type Item = RxFrame;
    fn poll(&mut self) -> Event {
        loop {
            let f = match self.pending.take() {
                Some(f) => f,
                None => loop {
                    match self.rd.next() {
                        None => return Event::End,
                        Some(Ok(f)) => break f,
                        Some(Err((line, e))) => {
                            self.parse_errors += 1;
                            self.last_error = Some(format!("line {line}: {e}"));
                        }
                    }
                },
            };
            match self.pace.due(f.t_us.saturating_mul(1000), monotonic_ns()) {
                Due::Now => {
                    self.frame = f;
                    return Event::Ready { rx_ns: None };
                }
                Due::Skip => continue,
                Due::In(wait) => {
                    self.pending = Some(f);
                    return Event::Idle(wait);
                }
            }
        }
    }
    fn current(&self) -> &RxFrame {
        &self.frame
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
    fn summary(&self) -> String {
        let mut s = format!(
            "{} unparsable log lines, {} log frames before the replay origin skipped",
            self.parse_errors,
            self.pace.skipped()
        );
        if let Some(e) = &self.last_error {
            s += &format!(" (last unparsable: {e})");
        }
        s
    }
}
