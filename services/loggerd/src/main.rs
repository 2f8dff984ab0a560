//! `loggerd`: subscribes to every ldv-nav service and writes them to rotating
//! log files (`loggerd::RotatingLog`), counting what it lost by sequence number.
//! It polls on a timer (`--poll-ms`) instead of listening to events.
#![forbid(unsafe_code)]
use anyhow::Result;
use clap::Parser;
use driver_common::{
    init_logging, monotonic_ns, node, EventSubscriber, IpcSettings, Sequenced, SystemdNotifier,
};
use iceoryx2::prelude::*;
use ldvnav_log::Record;
use ldvnav_types::*;
use loggerd::{RotateConfig, RotatingLog};
use std::cell::Cell;
use std::path::PathBuf;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(name = "loggerd", version, about = "ldv-nav logger")]
struct Cli {
    /// Directory of the log files.
    #[arg(long)]
    dir: PathBuf,
    /// fsync period, ms (the most a crash can lose).
    #[arg(long, default_value_t = 1000)]
    fsync_ms: u64,
    /// Poll every subscription this often (ms, 1..=20). The logger listens
    /// to no events: one wake-up per period instead of one per message, and
    /// publishers do not notify it. Subscriber buffers hold 400 samples, so
    /// at 50x replay (10 kHz IMU) the period must stay well under 40 ms.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=20))]
    poll_ms: u64,
    /// Start a new file after this many MiB.
    #[arg(long, default_value_t = 256)]
    rotate_mib: u64,
    /// Start a new file after this many seconds.
    #[arg(long, default_value_t = 3600)]
    rotate_s: u64,
}

/// One subscribed service.
trait Tap {
    /// Write what is waiting; returns records written.
    fn drain(&self, log: &mut RotatingLog) -> Result<u64>;
    fn lost(&self) -> u64;
    fn name(&self) -> &str;
}

struct Sub<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> {
    sub: EventSubscriber<T>,
    index: u8,
    wrap: fn(T) -> Record,
    reported: Cell<u64>,
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> Tap for Sub<T> {
    fn drain(&self, log: &mut RotatingLog) -> Result<u64> {
        let mut n = 0;
        while let Some(m) = self.sub.receive()? {
            let lost = self.sub.seq().lost;
            if lost > self.reported.get() {
                log.append(&Record::Lost {
                    service: self.index,
                    count: lost - self.reported.get(),
                })?;
                self.reported.set(lost);
            }
            log.append(&(self.wrap)(m))?;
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

fn sub<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static>(
    node: &Node<ipc::Service>,
    service: &str,
    index: u8,
    wrap: fn(T) -> Record,
) -> Result<Box<dyn Tap>> {
    Ok(Box::new(Sub {
        sub: EventSubscriber::<T>::polling(node, service)?,
        index,
        wrap,
        reported: Cell::new(0),
    }))
}

fn run(cli: &Cli) -> Result<()> {
    let node = node(&IpcSettings::from_env("loggerd")?)?;
    use service as s;
    let taps: Vec<Box<dyn Tap>> = vec![
        sub::<ImuSample>(&node, s::IMU, 0, Record::Imu)?,
        sub::<LdvSample>(&node, s::LDV, 1, Record::Ldv)?,
        sub::<DriverStatus>(&node, s::DRIVER_STATUS, 2, Record::DriverStatus)?,
        sub::<VelocityMsg>(&node, s::VELOCITY, 3, Record::Velocity)?,
        sub::<NavStateMsg>(&node, s::NAV, 4, Record::Nav)?,
        sub::<CalibrationMsg>(&node, s::CALIBRATION, 5, Record::Calibration)?,
        sub::<FusionStatus>(&node, s::STATUS, 6, Record::FusionStatus)?,
        sub::<DrMsg>(&node, s::DR, 7, Record::Dr)?,
    ];
    let mut log = RotatingLog::new(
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
    let mut sd = SystemdNotifier::new();
    sd.ready();
    let period = Duration::from_millis(cli.poll_ms);
    // The node's wait ends early on SIGTERM / SIGINT: then the final drain.
    while node.wait(period).is_ok() {
        for t in &taps {
            t.drain(&mut log)?;
        }
        log.maintain(monotonic_ns())?;
        sd.ping();
    }
    sd.stopping();
    // What arrived before the signal is still written.
    for t in &taps {
        t.drain(&mut log)?;
    }
    log.sync()?;
    let lost: Vec<String> = taps
        .iter()
        .map(|t| format!("{} {}", t.name(), t.lost()))
        .collect();
    println!(
        "loggerd: {} records in {} file(s) under {}; lost: {}",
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
