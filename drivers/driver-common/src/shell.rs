//! The one driver shell: a source ([`Source`]) polled by a single loop, each
//! input decoded by the driver's codec ([`Codec`]) and every completed
//! sample published over iceoryx2 with its sequence number; a
//! `DriverStatus` once a second; signals (SIGTERM/SIGINT through the
//! iceoryx2 node), sd_notify READY/WATCHDOG/STOPPING, the open-retry of a
//! live device and the exit line. A driver is its codec plus a thin `main`.
use crate::source::{Event, Source};
use crate::DriverError;
use iceoryx2::prelude::*;
use ldvnav_ipc::{monotonic_ns, EventPublisher, IpcError, Message, Sequenced};
use ldvnav_types::{DriverStatus, SCHEMA_VERSION};
use std::fmt::Display;
use std::time::Duration;

/// `DriverStatus` period, ns.
pub const STATUS_PERIOD_NS: u64 = 1_000_000_000;
/// A source that is never idle (a live bus whose every read returns an
/// input) is checked for signals when [`SIGNAL_CHECK_NS`] has passed, seen at
/// the clock read of every [`STATUS_CHECK_POLLS`] inputs, and at least
/// every this many polls (a test clock that stands still).
pub const SIGNAL_CHECK_POLLS: u64 = 1024;
/// How long a busy source goes between two signal checks, ns: a stop is
/// seen within about this plus [`STATUS_CHECK_POLLS`] inputs (0.16 s of a
/// 100 Hz serial port). A check by poll count alone (every 1024) was 10 s
/// of a live 100 Hz LDV and 5 s of a CAN IMU sending 200 frames a second.
pub const SIGNAL_CHECK_NS: u64 = 50_000_000;
/// The status period is checked while idle and every this many inputs (a
/// clock read per input would cost more than the decoding; 16 reads of a
/// 100 Hz serial port are 0.16 s, so the status stays close to once a second).
pub const STATUS_CHECK_POLLS: u64 = 16;
/// Wait between two attempts to open a live device.
pub const OPEN_RETRY: Duration = Duration::from_secs(1);

/// What a codec counted, for `DriverStatus` (docs/messages.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Inputs received (CAN frames, serial bytes).
    pub received: u64,
    /// Samples or frames with a bad CRC.
    pub crc_errors: u64,
    /// Inputs outside the protocol.
    pub malformed: u64,
    /// Times the decoder dropped input to find the next sample.
    pub resyncs: u64,
    /// Samples lost according to the device counter.
    pub counter_gaps: u64,
    /// Repeated samples dropped.
    pub duplicates: u64,
    /// Link faults seen in the input itself (CAN error frames), added to the source's.
    pub link_errors: u64,
}

/// When an input was received: the source's reception time, or (a
/// recording's input) the shell's clock, read only if the codec asks.
#[derive(Clone, Copy)]
pub struct Rx {
    given: Option<u64>,
    clock: fn() -> u64,
}

impl Rx {
    /// An input received at `ns` (a codec's unit tests, which run without a shell).
    pub fn at(ns: u64) -> Self {
        Self {
            given: Some(ns),
            clock: || 0,
        }
    }

    /// The reception time, CLOCK_MONOTONIC ns.
    pub fn ns(&self) -> u64 {
        self.given.unwrap_or_else(self.clock)
    }
}

/// A driver's pure part: turns the inputs of its source into samples.
pub trait Codec {
    /// One input, as the source hands it over.
    type Input: ?Sized;
    /// What the driver publishes.
    type Sample: Message;
    /// The driver's `ldvnav_types::driver_kind` in its status.
    const KIND: u32;
    /// Decode one input received at `rx` and hand each completed sample to
    /// `emit` (the shell sets its sequence number).
    fn push(
        &mut self,
        input: &Self::Input,
        rx: Rx,
        emit: &mut dyn FnMut(Self::Sample) -> Result<(), IpcError>,
    ) -> Result<(), IpcError>;
    /// What it counted so far.
    fn counts(&self) -> Counts;
    /// Its counters for the exit line, e.g. "5 frames, 0 CRC errors".
    fn summary(&self) -> String;
}

/// What the loop does after one poll.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// An input was handled; poll again.
    Busy,
    /// Sleep this long (waking for a signal), then poll again.
    Wait(Duration),
    /// The recording ended.
    End,
}

/// The shell around one codec.
pub struct Shell<C: Codec> {
    codec: C,
    samples: EventPublisher<C::Sample>,
    status: EventPublisher<DriverStatus>,
    clock: fn() -> u64,
    last_status_ns: Option<u64>,
    /// The clock at the last status check, ns.
    last_clock_ns: u64,
    /// The clock at the last signal check of a busy source, ns.
    last_signal_ns: u64,
    open_failures: u64,
    polls: u64,
}

impl<C: Codec> Shell<C> {
    /// Open the sample and status publishers on `node`.
    pub fn open(node: &Node<ipc::Service>, codec: C) -> Result<Self, DriverError> {
        Ok(Self {
            codec,
            samples: EventPublisher::open(node)?,
            status: EventPublisher::open(node)?,
            clock: monotonic_ns,
            last_status_ns: None,
            last_clock_ns: 0,
            last_signal_ns: 0,
            open_failures: 0,
            polls: 0,
        })
    }

    /// Read time from `clock` (ns) instead of CLOCK_MONOTONIC: the stamps of
    /// inputs without a reception time and the status period (for tests).
    pub fn with_clock(mut self, clock: fn() -> u64) -> Self {
        self.clock = clock;
        self
    }

    /// The codec.
    pub fn codec(&self) -> &C {
        &self.codec
    }

    /// Samples published so far.
    pub fn published(&self) -> u64 {
        self.samples.next_seq
    }

    /// Poll `src` once and hand its input, if any, to the codec.
    pub fn step<S: Source<Item = C::Input> + ?Sized>(
        &mut self,
        src: &mut S,
    ) -> Result<Step, DriverError> {
        match src.poll() {
            Event::Ready { rx_ns } => {
                let rx = Rx {
                    given: rx_ns,
                    clock: self.clock,
                };
                let samples = &mut self.samples;
                self.codec.push(src.current(), rx, &mut |mut s| {
                    samples.publish(|seq| {
                        s.set_seq(seq);
                        s
                    })
                })?;
                Ok(Step::Busy)
            }
            Event::Idle(d) => Ok(Step::Wait(d)),
            Event::LinkError { what, retry } => {
                tracing::error!("link: {what}; reopening");
                Ok(Step::Wait(retry))
            }
            Event::Failed(e) => Err(DriverError::Source(e)),
            Event::End => Ok(Step::End),
        }
    }

    /// Publish the `DriverStatus` if a period has passed since the last one
    /// (or `force`); returns whether it did. `source_link_errors`: the
    /// source's link failures.
    pub fn report(
        &mut self,
        link_up: bool,
        source_link_errors: u64,
        force: bool,
    ) -> Result<bool, DriverError> {
        let now = (self.clock)();
        self.last_clock_ns = now;
        if !force
            && self
                .last_status_ns
                .is_some_and(|t| now.saturating_sub(t) < STATUS_PERIOD_NS)
        {
            return Ok(false);
        }
        self.last_status_ns = Some(now);
        self.samples.update_connections();
        let c = self.codec.counts();
        let published = self.samples.next_seq;
        let link_errors = source_link_errors + self.open_failures + c.link_errors;
        self.status.publish(|seq| DriverStatus {
            schema: SCHEMA_VERSION,
            driver: C::KIND,
            seq,
            t_ns: now,
            published,
            received: c.received,
            crc_errors: c.crc_errors,
            malformed: c.malformed,
            resyncs: c.resyncs,
            counter_gaps: c.counter_gaps,
            duplicates: c.duplicates,
            link_errors,
            link_up: u32::from(link_up),
            reserved: 0,
        })?;
        Ok(true)
    }

    /// Open a live device with `open`, retrying every [`OPEN_RETRY`] (each
    /// failure logged, counted as a link error and reported with the link
    /// down); `None` when a signal ends the wait.
    pub fn open_live<S, E: Display>(
        &mut self,
        node: &Node<ipc::Service>,
        what: &str,
        mut open: impl FnMut() -> Result<S, E>,
    ) -> Result<Option<S>, DriverError> {
        loop {
            match open() {
                Ok(s) => return Ok(Some(s)),
                Err(e) => {
                    tracing::error!("{what}: cannot open: {e}");
                    self.open_failures += 1;
                    self.report(false, 0, true)?;
                    if node.wait(OPEN_RETRY).is_err() {
                        return Ok(None);
                    }
                }
            }
        }
    }

    /// One turn of the driver's loop, without its sleep: [`Shell::step`],
    /// then the status if its period has passed (checked while idle and every
    /// [`STATUS_CHECK_POLLS`] inputs). The loop of [`Shell::run`] is this, the
    /// sleep, the signal check and the watchdog.
    pub fn turn<S: Source<Item = C::Input> + ?Sized>(
        &mut self,
        src: &mut S,
    ) -> Result<Step, DriverError> {
        let step = self.step(src)?;
        self.polls += 1;
        if step != Step::Busy || self.polls.is_multiple_of(STATUS_CHECK_POLLS) {
            self.report(src.is_up(), src.link_errors(), false)?;
        }
        Ok(step)
    }

    /// The driver's loop: READY, then [`Shell::turn`], sleeping while the
    /// source is idle and pinging the watchdog, until the recording ends or a
    /// signal arrives (checked while idle and, while busy, every
    /// [`SIGNAL_CHECK_NS`]); then STOPPING, a last status with the link down
    /// and the exit line.
    pub fn run<S: Source<Item = C::Input> + ?Sized>(
        &mut self,
        node: &Node<ipc::Service>,
        src: &mut S,
    ) -> Result<(), DriverError> {
        let mut sd = ldvnav_daemon::SystemdNotifier::new();
        sd.ready();
        let ended = loop {
            let step = match self.turn(src) {
                Ok(s) => s,
                Err(e) => break Err(e),
            };
            match step {
                Step::Busy => {
                    if self.signal_check_due() && node.wait(Duration::ZERO).is_err() {
                        break Ok(());
                    }
                }
                Step::Wait(d) => {
                    if node.wait(d).is_err() {
                        break Ok(()); // SIGTERM / SIGINT
                    }
                }
                Step::End => break Ok(()),
            }
            if step != Step::Busy || self.polls.is_multiple_of(STATUS_CHECK_POLLS) {
                sd.ping();
            }
        };
        sd.stopping();
        self.report(false, src.link_errors(), true)?;
        let summary = self.summary(src);
        tracing::info!(published = self.published(), "stopped: {summary}");
        println!("published {} samples ({summary})", self.published());
        ended
    }

    /// Whether a busy loop checks for signals now: [`SIGNAL_CHECK_NS`]
    /// after the last check by the clock [`Shell::turn`] read (every
    /// [`STATUS_CHECK_POLLS`] inputs), or every [`SIGNAL_CHECK_POLLS`].
    fn signal_check_due(&mut self) -> bool {
        let by_time = self.polls.is_multiple_of(STATUS_CHECK_POLLS)
            && self.last_clock_ns.saturating_sub(self.last_signal_ns) >= SIGNAL_CHECK_NS;
        if by_time || self.polls.is_multiple_of(SIGNAL_CHECK_POLLS) {
            self.last_signal_ns = self.last_clock_ns;
            return true;
        }
        false
    }

    /// The exit line's counters: the codec's, then the source's.
    pub fn summary<S: Source + ?Sized>(&self, src: &S) -> String {
        let (c, s) = (self.codec.summary(), src.summary());
        if s.is_empty() {
            c
        } else {
            format!("{c}, {s}")
        }
    }
}
