//! `deadreckond`: subscribes to the IMU and to fusiond's velocity, calibration
//! and navigation state; publishes the dead-reckoned position on `ldvnav/dr`.
#![forbid(unsafe_code)]
use anyhow::{Context, Result};
use clap::Parser;
use deadreckond::DrService;
use driver_common::{
    attach, init_logging, monotonic_ns, node, wait_once, waitset, EventPublisher, EventSubscriber,
    IpcSettings, SystemdNotifier, Wakeable,
};
use ldvnav_types::{service, CalibrationMsg, DrMsg, ImuSample, NavStateMsg, VelocityMsg};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(
    name = "deadreckond",
    version,
    about = "ldv-nav dead-reckoning service"
)]
struct Cli {
    /// fusiond's TOML configuration (the measurement model must match).
    #[arg(long)]
    config: PathBuf,
    /// The velocity counts as stale after this long without a good reading, ms.
    #[arg(long, default_value_t = 500)]
    stale_ms: u64,
}

fn run(cli: &Cli) -> Result<()> {
    let text = std::fs::read_to_string(&cli.config)
        .with_context(|| format!("reading {}", cli.config.display()))?;
    let cfg = fusiond::config::FusionConfig::from_toml(&text)
        .with_context(|| format!("{}: invalid configuration", cli.config.display()))?;
    let mut svc = DrService::new(cfg.navigator()?.ldv.meas);
    let node = node(&IpcSettings::from_env("deadreckond")?)?;
    let imu = EventSubscriber::<ImuSample>::new(&node, service::IMU, service::IMU_EVENT)?;
    let vel =
        EventSubscriber::<VelocityMsg>::new(&node, service::VELOCITY, service::VELOCITY_EVENT)?;
    let cal = EventSubscriber::<CalibrationMsg>::new(
        &node,
        service::CALIBRATION,
        service::CALIBRATION_EVENT,
    )?;
    let nav = EventSubscriber::<NavStateMsg>::new(&node, service::NAV, service::NAV_EVENT)?;
    let mut out = EventPublisher::<DrMsg>::new(&node, service::DR, service::DR_EVENT)?;
    let ws = waitset()?;
    let guards = [
        attach(&ws, &imu)?,
        attach(&ws, &vel)?,
        attach(&ws, &cal)?,
        attach(&ws, &nav)?,
    ];
    let attached: [(&_, &dyn Wakeable); 4] = [
        (&guards[0], &imu),
        (&guards[1], &vel),
        (&guards[2], &cal),
        (&guards[3], &nav),
    ];
    let mut sd = SystemdNotifier::new();
    sd.ready();
    let mut last_tick = Instant::now();
    loop {
        if !wait_once(&ws, &attached, Duration::from_millis(200)) {
            break;
        }
        while let Some(c) = cal.receive()? {
            svc.push_calibration(&c);
        }
        while let Some(v) = vel.receive()? {
            svc.push_velocity(&v);
        }
        while let Some(s) = imu.receive()? {
            if let Some(m) = svc.push_imu(&s, cli.stale_ms * 1000) {
                let now = monotonic_ns();
                out.publish(|seq| DrMsg {
                    seq,
                    t_ns: now,
                    ..m
                })?;
            }
            // A nav message for an epoch seen just now can start the reckoning.
            while let Some(n) = nav.receive()? {
                svc.push_nav(&n);
            }
        }
        while let Some(n) = nav.receive()? {
            svc.push_nav(&n);
        }
        sd.ping();
        if last_tick.elapsed() >= Duration::from_secs(1) {
            last_tick = Instant::now();
            out.update_connections();
        }
    }
    sd.stopping();
    println!(
        "deadreckond: published {} positions; IMU lost {}, velocity lost {}, {} readings skipped",
        out.next_seq,
        imu.seq().lost,
        vel.seq().lost,
        svc.skipped
    );
    Ok(())
}

fn main() -> Result<()> {
    init_logging();
    run(&Cli::parse())
}
