//! The one source trait of the IMU driver, with its live (SocketCAN) and
//! replay (candump log) implementations. The driver's single loop polls a
//! source and sleeps, through the iceoryx2 node so that SIGTERM/SIGINT end
//! it, for as long as the source says.
use crate::candump::{LogReader, RxFrame};
use crate::live::LiveCan;
use driver_common::{Due, ReplayPace};
use ldvnav_ipc::monotonic_ns;
use std::time::Duration;

/// What a poll yields.
#[derive(Debug)]
pub enum SourceEvent {
    /// A frame.
    Frame(RxFrame),
    /// Nothing now; poll again after this long.
    Idle(Duration),
    /// The link failed (reported once; the source recovers by itself).
    LinkError(String),
    /// A recording ended.
    End,
}

/// A source of CAN frames.
pub trait FrameSource {
    /// Next event.
    fn poll(&mut self) -> SourceEvent;
    /// Whether the link is up.
    fn is_up(&self) -> bool;
    /// Link failures so far.
    fn link_errors(&self) -> u64;
    /// Whether frame times are reception times on CLOCK_MONOTONIC (live), not log times.
    fn live_times(&self) -> bool;
    /// Lines of a recording that could not be parsed.
    fn parse_errors(&self) -> u64 {
        0
    }
    /// Records of a recording skipped because a common replay origin had
    /// already passed them when the driver started.
    fn skipped(&self) -> u64 {
        0
    }
}

impl FrameSource for LiveCan {
    fn poll(&mut self) -> SourceEvent {
        match self.next_frame(|| ldvnav_ipc::monotonic_ns() / 1000) {
            Ok(Some(f)) => SourceEvent::Frame(f),
            // The read already waited up to its timeout.
            Ok(None) => SourceEvent::Idle(Duration::ZERO),
            Err(e) => SourceEvent::LinkError(e.to_string()),
        }
    }
    fn is_up(&self) -> bool {
        LiveCan::is_up(self)
    }
    fn link_errors(&self) -> u64 {
        self.link_errors
    }
    fn live_times(&self) -> bool {
        true
    }
}

/// Replay of a candump log at `speed` times the recorded pace (0 = as fast
/// as possible), optionally on a common origin (driver_common::ReplayPace).
pub struct Replay {
    rd: LogReader,
    pace: ReplayPace,
    pending: Option<RxFrame>,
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
            parse_errors: 0,
            last_error: None,
        })
    }
}

impl FrameSource for Replay {
    fn poll(&mut self) -> SourceEvent {
        loop {
            let f = match self.pending.take() {
                Some(f) => f,
                None => loop {
                    match self.rd.next() {
                        None => return SourceEvent::End,
                        Some(Ok(f)) => break f,
                        Some(Err((line, e))) => {
                            self.parse_errors += 1;
                            self.last_error = Some(format!("line {line}: {e}"));
                        }
                    }
                },
            };
            match self.pace.due(f.t_us.saturating_mul(1000), monotonic_ns()) {
                Due::Now => return SourceEvent::Frame(f),
                Due::Skip => continue,
                Due::In(wait) => {
                    self.pending = Some(f);
                    return SourceEvent::Idle(wait);
                }
            }
        }
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
    fn live_times(&self) -> bool {
        false
    }
    fn parse_errors(&self) -> u64 {
        self.parse_errors
    }
    fn skipped(&self) -> u64 {
        self.pace.skipped()
    }
}
