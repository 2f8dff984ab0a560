//! `deadreckond`: subscribes to the IMU and to fusiond's velocity, calibration
//! and navigation state; publishes the dead-reckoned position on `ldvnav/dr`.
//! Wakes on velocity and calibration messages (or after 20 ms while IMU
//! samples flow) and drains everything then, velocity messages taking
//! effect in time order among the IMU epochs (`DrService::push_velocity`).
#![forbid(unsafe_code)]
use anyhow::Result;
use clap::Parser;
use deadreckond::DrService;
use ldvnav_daemon::{init_logging, SystemdNotifier};
use ldvnav_ipc::{
    attach, monotonic_ns, service_node, wait_once, waitset, EventPublisher, EventSubscriber,
    IpcSettings, Wakeable,
};
use ldvnav_types::{CalibrationMsg, DrMsg, ImuSample, LdvSample, NavStateMsg, VelocityMsg};
use std::time::{Duration, Instant};

/// Longest wait while IMU samples arrive (no velocity messages).
const BUSY_WAIT: Duration = Duration::from_millis(20);
/// Longest wait when idle.
const IDLE_WAIT: Duration = Duration::from_millis(200);

#[derive(Parser)]
#[command(
    name = "deadreckond",
    version,
    about = "ldv-nav dead-reckoning service"
)]
struct Cli {
    /// The velocity counts as stale after this long without a good reading, ms.
    #[arg(long, default_value_t = 500)]
    stale_ms: u64,
    /// Hold the last reading while fusiond's velocity is stale instead of
    /// dead reckoning on the raw LDV readings with the last calibration.
    #[arg(long)]
    no_raw_fallback: bool,
}

fn run(cli: &Cli) -> Result<()> {
    // The default model's options until fusiond's first calibration message
    // says which its filter uses (`calibration_flags`).
    let mut svc = DrService::new(nav_core::preset::FilterModel::default().config().meas);
    if cli.no_raw_fallback {
        svc = svc.without_raw_fallback();
    }
    let node = service_node(&IpcSettings::from_env("deadreckond")?)?;
    // Woken by fusiond's velocity (100 Hz) and calibration only; the IMU
    // and nav streams are drained at each wake-up without listeners of
    // their own (a third of the wake-ups; docs/services.md).
    let imu = EventSubscriber::<ImuSample>::open_polling(&node)?;
    let vel = EventSubscriber::<VelocityMsg>::open(&node)?;
    let cal = EventSubscriber::<CalibrationMsg>::open(&node)?;
    let nav = EventSubscriber::<NavStateMsg>::open_polling(&node)?;
    // The raw LDV, for the fallback while fusiond's velocity is stale.
    let ldv = EventSubscriber::<LdvSample>::open_polling(&node)?;
    let mut out = EventPublisher::<DrMsg>::open(&node)?;
    let ws = waitset()?;
    let guards = [attach(&ws, &vel)?, attach(&ws, &cal)?];
    let attached: [(&_, &dyn Wakeable); 2] = [(&guards[0], &vel), (&guards[1], &cal)];
    let mut sd = SystemdNotifier::new();
    sd.ready();
    let mut last_tick = Instant::now();
    // While IMU samples flow, wake at least every BUSY_WAIT so the reckoning
    // goes on without velocity messages (alignment, LDV lost); idle, every
    // IDLE_WAIT (the watchdog ping).
    let mut timeout = IDLE_WAIT;
    loop {
        if !wait_once(&ws, &attached, timeout) {
            break;
        }
        while let Some(c) = cal.receive()? {
            svc.push_calibration(&c);
        }
        while let Some(v) = vel.receive()? {
            svc.push_velocity(&v);
        }
        // Nav first: a start message usually refers to an IMU epoch still
        // in the queue, and then the reckoning starts exactly there.
        while let Some(n) = nav.receive()? {
            svc.push_nav(&n);
        }
        while let Some(l) = ldv.receive()? {
            svc.push_raw_ldv(&l);
        }
        timeout = IDLE_WAIT;
        while let Some(s) = imu.receive()? {
            timeout = BUSY_WAIT;
            if let Some(m) = svc.push_imu(&s, cli.stale_ms * 1000) {
                let now = monotonic_ns();
                out.publish(|seq| DrMsg {
                    seq,
                    t_ns: now,
                    ..m
                })?;
            }
        }
        sd.ping();
        if last_tick.elapsed() >= Duration::from_secs(1) {
            last_tick = Instant::now();
            out.update_connections();
        }
    }
    sd.stopping();
    println!(
        "deadreckond: published {} positions; IMU lost {}, velocity lost {}, {} readings skipped; raw LDV fallbacks {} ({} readings)",
        out.next_seq,
        imu.seq().lost,
        vel.seq().lost,
        svc.skipped,
        svc.fallbacks,
        svc.raw_used
    );
    Ok(())
}

fn main() -> Result<()> {
    init_logging();
    run(&Cli::parse())
}
