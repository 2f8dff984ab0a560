//! `loggerd`: subscribes to every ldv-nav service and writes them to rotating
//! log files (`loggerd::RotatingLog`), counting what it lost by sequence number.
//! It sleeps on its subscriptions' events and, once woken, collects for
//! up to `--batch-ms` (shorter while a stream is fast) before it waits
//! again: idle it costs nothing, busy it wakes once per batch instead of
//! once per message.
#![forbid(unsafe_code)]
use anyhow::Result;
use clap::Parser;
use iceoryx2::port::listener::Listener;
use iceoryx2::prelude::*;
use ldvnav_daemon::{init_logging, SystemdNotifier};
use ldvnav_ipc::{
    attach, monotonic_ns, service_node, wait_once, waitset, EventSubscriber, IpcSettings,
    Sequenced, Wakeable,
};
use ldvnav_log::Record;
use ldvnav_types::*;
use loggerd::writer::{LogThread, QUEUE_RECORDS};
use loggerd::{RotateConfig, RotatingLog};
use std::cell::Cell;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser, Debug)]
#[command(name = "loggerd", version, about = "ldv-nav logger")]
struct Cli {
    /// Directory of the log files.
    #[arg(long)]
    dir: PathBuf,
    /// fsync period, ms (the most a crash can lose).
    #[arg(long, default_value_t = 1000)]
    fsync_ms: u64,
    /// After each wake-up, collect for up to this long before waiting again
    /// (ms, 0..=1000; 0: wake per message). Shortened while a stream is
    /// fast: a batch brings at most ~100 samples of any one stream, a
    /// quarter of a subscriber's 400-sample buffer (1x, 200 Hz IMU: the
    /// full 100 ms; 50x replay, 10 kHz IMU: 10 ms). A crash loses what the
    /// batch holds unread, less than the `--fsync-ms` a power loss can.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(0..=1000))]
    batch_ms: u64,
    /// Start a new file after this many MiB.
    #[arg(long, default_value_t = 256)]
    rotate_mib: u64,
    /// Start a new file after this many seconds.
    #[arg(long, default_value_t = 3600)]
    rotate_s: u64,
}

/// One subscribed service.
trait Tap: Wakeable {
    /// Write what is waiting; returns records written.
    fn drain(&self, log: &mut LogThread) -> Result<u64>;
    fn lost(&self) -> u64;
    fn name(&self) -> &str;
}

struct Sub<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> {
    sub: EventSubscriber<T>,
    index: u8,
    wrap: fn(T) -> Record,
    reported: Cell<u64>,
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> Wakeable for Sub<T> {
    fn listener(&self) -> Option<&Listener<ipc::Service>> {
        self.sub.listener()
    }
    fn drain_events(&self) {
        self.sub.drain_events()
    }
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> Tap for Sub<T> {
    fn drain(&self, log: &mut LogThread) -> Result<u64> {
        let mut n = 0;
        while let Some(m) = self.sub.receive()? {
            let lost = self.sub.seq().lost;
            if lost > self.reported.get() {
                log.append(Record::Lost {
                    service: self.index,
                    count: lost - self.reported.get(),
                })?;
                self.reported.set(lost);
            }
            log.append((self.wrap)(m))?;
            n += 1;
        }
        Ok(n)
    }
    fn lost(&self) -> u64 {
        self.sub.seq().lost
    }
    fn name(&self) -> &str {
        self.sub.name()
    }
}

/// Whether a stream wakes loggerd, or is read at the wake-ups of others.
#[derive(Clone, Copy, PartialEq)]
enum Wake {
    /// Its own listener: the drivers' raw streams and the 1 Hz statuses.
    Yes,
    /// No listener: fusiond's and deadreckond's outputs, which flow only
    /// while the raw streams do (nav and dr per IMU epoch, velocity per
    /// LDV reading) or slowly (calibration); read at every wake-up and at
    /// least every fsync tick. Their publishers then notify one listener
    /// fewer per message.
    Polled,
}

fn sub<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static>(
    node: &Node<ipc::Service>,
    (service, event): (&str, &str),
    wake: Wake,
    index: u8,
    wrap: fn(T) -> Record,
) -> Result<Box<dyn Tap>> {
    Ok(Box::new(Sub {
        sub: match wake {
            Wake::Yes => EventSubscriber::<T>::new(node, service, event)?,
            Wake::Polled => EventSubscriber::<T>::polling(node, service)?,
        },
        index,
        wrap,
        reported: Cell::new(0),
    }))
}

fn run(cli: &Cli) -> Result<()> {
    let node = service_node(&IpcSettings::from_env("loggerd")?)?;
    use service as s;
    let (y, p) = (Wake::Yes, Wake::Polled);
    let taps: Vec<Box<dyn Tap>> = vec![
        sub::<ImuSample>(&node, (s::IMU, s::IMU_EVENT), y, 0, Record::Imu)?,
        sub::<LdvSample>(&node, (s::LDV, s::LDV_EVENT), y, 1, Record::Ldv)?,
        sub::<DriverStatus>(
            &node,
            (s::DRIVER_STATUS, s::DRIVER_STATUS_EVENT),
            y,
            2,
            Record::DriverStatus,
        )?,
        sub::<VelocityMsg>(
            &node,
            (s::VELOCITY, s::VELOCITY_EVENT),
            p,
            3,
            Record::Velocity,
        )?,
        sub::<NavStateMsg>(&node, (s::NAV, s::NAV_EVENT), p, 4, Record::Nav)?,
        sub::<CalibrationMsg>(
            &node,
            (s::CALIBRATION, s::CALIBRATION_EVENT),
            p,
            5,
            Record::Calibration,
        )?,
        sub::<FusionStatus>(
            &node,
            (s::STATUS, s::STATUS_EVENT),
            y,
            6,
            Record::FusionStatus,
        )?,
        sub::<DrMsg>(&node, (s::DR, s::DR_EVENT), p, 7, Record::Dr)?,
    ];
    let log = RotatingLog::new(
        RotateConfig {
            dir: cli.dir.clone(),
            fsync_period: Duration::from_millis(cli.fsync_ms),
            max_bytes: cli.rotate_mib << 20,
            max_age: Duration::from_secs(cli.rotate_s),
            config_text: format!("{cli:?}"),
        },
        monotonic_ns(),
    )?;
    tracing::info!("logging to {}", log.path().display());
    // Appending, syncing and rotating on their own thread: a slow disk fills
    // the channel instead of stalling the subscriptions (`loggerd::writer`).
    let mut log = LogThread::spawn(log, QUEUE_RECORDS)?;
    let ws = waitset()?;
    let mut guards = Vec::new();
    let waking: Vec<&dyn Tap> = taps
        .iter()
        .map(|t| t.as_ref())
        .filter(|t| t.listener().is_some())
        .collect();
    for t in &waking {
        guards.push(attach(&ws, *t)?);
    }
    let attached: Vec<(&_, &dyn Wakeable)> = guards
        .iter()
        .zip(&waking)
        .map(|(g, t)| (g, *t as &dyn Wakeable))
        .collect();
    let mut sd = SystemdNotifier::new();
    sd.ready();
    let tick = Duration::from_millis(cli.fsync_ms.clamp(10, 200));
    let max_batch = Duration::from_millis(cli.batch_ms);
    let mut last = Instant::now();
    loop {
        if !wait_once(&ws, &attached, tick) {
            break;
        }
        let mut most = 0;
        for t in &taps {
            most = most.max(t.drain(&mut log)?);
        }
        // The next batch at the rate just seen.
        let now = Instant::now();
        let batch = loggerd::next_batch(most, now - last, max_batch);
        last = now;
        log.maintain(monotonic_ns())?;
        sd.ping();
        // Let a batch collect; SIGTERM / SIGINT ends the wait early.
        if !batch.is_zero() && node.wait(batch).is_err() {
            break;
        }
    }
    sd.stopping();
    // What arrived before the signal is still written.
    for t in &taps {
        t.drain(&mut log)?;
    }
    let peak = log.peak_queued;
    let log = log.finish()?;
    let lost: Vec<String> = taps
        .iter()
        .map(|t| format!("{} {}", t.name(), t.lost()))
        .collect();
    println!(
        "loggerd: {} records in {} file(s) under {}; lost: {}; writer queue peak {peak} of {QUEUE_RECORDS}",
        log.records,
        log.files.len(),
        cli.dir.display(),
        lost.join(", ")
    );
    Ok(())
}

fn main() -> Result<()> {
    init_logging();
    run(&Cli::parse())
}
