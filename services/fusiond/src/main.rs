//! `fusiond`: subscribes to the IMU and LDV over iceoryx2, sleeps on a
//! WaitSet, runs [`fusiond::engine::Fusion`] and publishes velocity,
//! navigation state, calibration and status. Loads the saved calibration as
//! the prior and saves it on a period and at shutdown (docs/services.md).
#![forbid(unsafe_code)]
use anyhow::{Context, Result};
use clap::Parser;
use fusiond::config::FusionConfig;
use fusiond::drain::drain_in_time_order;
use fusiond::engine::{Fusion, Out, StreamCounts};
use fusiond::persist::{self, Loaded};
use ldvnav_daemon::{init_logging, SystemdNotifier};
use ldvnav_ipc::{
    attach, monotonic_ns, service_node, wait_once, waitset, EventPublisher, EventSubscriber,
    IpcSettings, Wakeable,
};
use ldvnav_types::{
    alarms, CalibrationMsg, FusionStatus, ImuSample, LdvSample, NavStateMsg, VelocityMsg,
};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "fusiond", version, about = "ldv-nav fusion daemon")]
struct Cli {
    /// TOML configuration (docs/services.md).
    #[arg(long)]
    config: PathBuf,
    /// Calibration file; overrides `calibration.path` of the configuration.
    #[arg(long)]
    calibration: Option<PathBuf>,
}

struct Publishers {
    nav: EventPublisher<NavStateMsg>,
    vel: EventPublisher<VelocityMsg>,
    cal: EventPublisher<CalibrationMsg>,
    status: EventPublisher<FusionStatus>,
}

impl Publishers {
    fn publish(&mut self, o: Out) -> Result<()> {
        let now = monotonic_ns();
        match o {
            Out::Nav(m) => self.nav.publish(|seq| NavStateMsg {
                seq,
                t_ns: now,
                ..m
            })?,
            Out::Velocity(m) => self.vel.publish(|seq| VelocityMsg {
                seq,
                t_ns: now,
                ..m
            })?,
            Out::Calibration(m) => self.cal.publish(|seq| CalibrationMsg {
                seq,
                t_ns: now,
                ..m
            })?,
        }
        Ok(())
    }

    fn update_connections(&self) {
        self.nav.update_connections();
        self.vel.update_connections();
        self.cal.update_connections();
        self.status.update_connections();
    }
}

/// Save the calibration if the filter is navigating; returns whether it saved.
fn save(engine: &mut Fusion, path: &std::path::Path) -> bool {
    if path.as_os_str().is_empty() {
        return false;
    }
    let Some(st) = engine.state() else {
        return false;
    };
    if st.phase != nav_core::Phase::Navigating || !st.cal.is_finite() {
        return false;
    }
    let gen = engine.saved_generation + 1;
    let c = persist::to_stored(&st, engine.model(), gen);
    match nav_io::store::save(path, &c) {
        Ok(()) => {
            engine.saved_generation = gen;
            engine.save_failed = false;
            true
        }
        Err(e) => {
            if !engine.save_failed {
                tracing::error!("saving the calibration: {e}");
            }
            engine.save_failed = true;
            false
        }
    }
}

fn run(cli: &Cli) -> Result<()> {
    let text = std::fs::read_to_string(&cli.config)
        .with_context(|| format!("reading {}", cli.config.display()))?;
    let mut cfg = FusionConfig::from_toml(&text)
        .with_context(|| format!("{}: invalid configuration", cli.config.display()))?;
    if let Some(p) = &cli.calibration {
        cfg.calibration.path = p.clone();
    }
    let model = fusiond::config::model_kind(&cfg.filter.model)?;
    let loaded = persist::load(&cfg.calibration.path, model);
    let prior = match &loaded {
        Loaded::Prior(c) => {
            tracing::info!(
                generation = c.generation,
                updates = c.updates,
                "calibration loaded from {} as the prior",
                cfg.calibration.path.display()
            );
            Some(c)
        }
        Loaded::Missing => {
            tracing::info!("no calibration file yet: starting from the configured prior");
            None
        }
        _ => None,
    };
    let file_bad = matches!(loaded, Loaded::SetAside { .. });
    let mut engine = Fusion::new(&cfg, prior.map(|c| &**c))?;

    let node = service_node(&IpcSettings::from_env("fusiond")?)?;
    let imu = EventSubscriber::<ImuSample>::open(&node)?;
    let ldv = EventSubscriber::<LdvSample>::open(&node)?;
    let mut pubs = Publishers {
        nav: EventPublisher::open(&node)?,
        vel: EventPublisher::open(&node)?,
        cal: EventPublisher::open(&node)?,
        status: EventPublisher::open(&node)?,
    };
    let ws = waitset()?;
    let (g_imu, g_ldv) = (attach(&ws, &imu)?, attach(&ws, &ldv)?);
    let attached: [(&_, &dyn Wakeable); 2] = [(&g_imu, &imu), (&g_ldv, &ldv)];
    let mut sd = SystemdNotifier::new();
    sd.ready();
    tracing::info!("fusiond running");

    let start = Instant::now();
    let mut last_status = Instant::now();
    let mut last_save = Instant::now();
    loop {
        if !wait_once(&ws, &attached, Duration::from_millis(100)) {
            break;
        }
        // Both queues drained in the order the drivers read the samples.
        drain_in_time_order(
            &mut engine,
            || imu.receive().map_err(anyhow::Error::from),
            || ldv.receive().map_err(anyhow::Error::from),
            monotonic_ns(),
            |o| pubs.publish(o),
        )?;
        engine.tick(monotonic_ns());
        while let Some(o) = engine.pop_output() {
            pubs.publish(o)?;
        }
        sd.ping();
        if last_save.elapsed().as_secs_f64() >= cfg.calibration.save_period_s {
            last_save = Instant::now();
            save(&mut engine, &cfg.calibration.path);
        }
        let dt = last_status.elapsed().as_secs_f64();
        if dt >= 1.0 {
            last_status = Instant::now();
            pubs.update_connections();
            let counts = |t: ldvnav_ipc::SeqTracker| StreamCounts {
                received: t.received,
                lost: t.lost,
                duplicates: t.duplicates,
                restarts: t.restarts,
            };
            let extra = if file_bad {
                alarms::CALIBRATION_FILE_BAD
            } else {
                0
            };
            let status = engine.report(
                counts(imu.seq()),
                counts(ldv.seq()),
                dt,
                monotonic_ns(),
                extra,
            );
            let a = status.alarms;
            pubs.status.publish(|seq| FusionStatus { seq, ..status })?;
            sd.status(&format!(
                "phase {} imu {:.0} Hz ldv {:.0} Hz updates {} alarms {:#x}",
                status.phase, status.imu_rate_hz, status.ldv_rate_hz, status.updates, a
            ));
        }
    }
    sd.stopping();
    let saved = save(&mut engine, &cfg.calibration.path);
    let (si, sl) = (imu.seq(), ldv.seq());
    let (gi, gl) = engine.guard_counters();
    tracing::info!(
        saved,
        generation = engine.saved_generation,
        ?gi,
        ?gl,
        "stopped after {:.1} s",
        start.elapsed().as_secs_f64()
    );
    println!(
        "fusiond: {} IMU ({} lost), {} LDV ({} lost), {} updates, {} gated, calibration {}; timestamp glitches IMU {} LDV {}, clock resets IMU {} LDV {}; IMU gaps bridged {}, ridden out at rest {}, navigation restarts {}",
        si.received,
        si.lost,
        sl.received,
        sl.lost,
        engine.filter_counters().updates,
        engine.filter_counters().rejected,
        if saved {
            format!("saved (generation {})", engine.saved_generation)
        } else {
            "not saved".into()
        },
        gi.glitches,
        gl.glitches,
        gi.clock_resets,
        gl.clock_resets,
        engine.counters.bridged,
        engine.counters.gaps_at_rest,
        engine.counters.resets
    );
    Ok(())
}

fn main() -> Result<()> {
    init_logging();
    run(&Cli::parse())
}
