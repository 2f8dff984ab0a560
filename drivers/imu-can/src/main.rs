//! `imu-can-driver`: reads the IMU from SocketCAN (or replays a candump log),
//! decodes the ldv-nav IMU protocol and publishes `ImuSample`s over iceoryx2.
//! A thin shell around the pure [`imu_can::Reassembler`].
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use driver_common::DeviceClock;
use imu_can::candump::{FrameKind, RxFrame};
use imu_can::live::LiveCan;
use imu_can::source::{FrameSource, Replay, SourceEvent};
use imu_can::{CanIds, Reassembler};
use ldvnav_ipc::{monotonic_ns, node, EventPublisher, IpcSettings};
use ldvnav_types::{driver_kind, imu_flags, DriverStatus, ImuSample, SCHEMA_VERSION};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "imu-can-driver", version, about = "ldv-nav IMU CAN driver")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Read and publish (live from --iface, or --replay a candump log).
    Run(RunArgs),
}

#[derive(clap::Args)]
struct RunArgs {
    /// TOML configuration (see docs/protocols/imu-can.md); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// SocketCAN interface, e.g. can0.
    #[arg(long)]
    iface: Option<String>,
    /// candump log to replay instead of a live interface.
    #[arg(long)]
    replay: Option<PathBuf>,
    /// Replay pace: multiple of the recorded pace (0 = as fast as possible).
    #[arg(long)]
    speed: Option<f64>,
    /// Common replay origin, CLOCK_MONOTONIC ns: the recording's zero (its
    /// first second) plays then, so drivers replaying one drive stay aligned
    /// and a restarted driver resumes where the others are.
    #[arg(long)]
    replay_origin_ns: Option<u64>,
}

/// The driver's TOML configuration.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    /// SocketCAN interface.
    iface: Option<String>,
    /// First classic identifier.
    #[serde(default = "default_base")]
    classic_base_id: u32,
    /// CAN FD identifier.
    #[serde(default = "default_fd")]
    fd_id: u32,
    /// Nominal sample rate, Hz.
    #[serde(default = "default_rate")]
    sample_rate_hz: f64,
    /// Replay pace.
    #[serde(default = "default_speed")]
    replay_speed: f64,
}

fn default_base() -> u32 {
    0x100
}
fn default_fd() -> u32 {
    0x110
}
fn default_rate() -> f64 {
    200.0
}
fn default_speed() -> f64 {
    1.0
}

impl Default for Config {
    fn default() -> Self {
        Self {
            iface: None,
            classic_base_id: default_base(),
            fd_id: default_fd(),
            sample_rate_hz: default_rate(),
            replay_speed: default_speed(),
        }
    }
}

fn load_config(path: &Option<PathBuf>) -> Result<Config> {
    let Some(p) = path else {
        return Ok(Config::default());
    };
    let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    let c: Config =
        toml::from_str(&text).with_context(|| format!("{}: invalid configuration", p.display()))?;
    if !(c.sample_rate_hz.is_finite() && c.sample_rate_hz > 0.0) {
        bail!("{}: sample_rate_hz must be > 0", p.display());
    }
    if c.classic_base_id > 0x1FFF_FFFF || c.fd_id > 0x1FFF_FFFF {
        bail!(
            "{}: classic_base_id / fd_id must be CAN identifiers (< 2^29)",
            p.display()
        );
    }
    Ok(c)
}

/// Publishing state shared by the live and replay loops.
struct Shell {
    reasm: Reassembler,
    imu: EventPublisher<ImuSample>,
    status: EventPublisher<DriverStatus>,
    dt_s: f64,
    device_clock: DeviceClock,
    link_errors: u64,
    last_status: Instant,
    /// Live source: frame times are CLOCK_MONOTONIC reception times.
    live_times: bool,
    /// Error frames seen on the bus.
    error_frames: u64,
}

impl Shell {
    fn frame(&mut self, f: &RxFrame) -> Result<()> {
        match f.kind {
            FrameKind::Error => {
                self.error_frames += 1;
                tracing::warn!(id = f.id, "CAN error frame");
                return Ok(());
            }
            FrameKind::Remote => return Ok(()),
            FrameKind::Data | FrameKind::Fd => {}
        }
        let Some(d) = self.reasm.push(f.id, f.bytes()) else {
            return Ok(());
        };
        let mut flags = imu_flags::VALID;
        if d.after_gap {
            flags |= imu_flags::AFTER_GAP;
        }
        if d.rec.status & imu_can::proto::status::SENSOR_FAULT != 0 {
            flags |= imu_flags::DEVICE_FAULT;
        }
        let (dt_s, dev_us) = (self.dt_s, self.device_clock.unwrap(d.rec.device_t_us));
        // Reception time of the frame that completed the sample.
        let t_ns = if self.live_times {
            f.t_us * 1000
        } else {
            monotonic_ns()
        };
        self.imu.publish(|seq| ImuSample {
            schema: SCHEMA_VERSION,
            flags,
            seq,
            t_ns,
            device_t_us: dev_us,
            device_counter: u32::from(d.rec.counter),
            reserved: 0,
            dt_s,
            d_theta_rad: d.rec.d_theta_rad(),
            d_v_mps: d.rec.d_v_mps(),
        })?;
        Ok(())
    }

    fn maybe_status(&mut self, link_up: bool, force: bool) -> Result<()> {
        if !force && self.last_status.elapsed() < Duration::from_secs(1) {
            return Ok(());
        }
        self.last_status = Instant::now();
        self.imu.update_connections();
        let s = self.reasm.stats;
        let published = self.imu.next_seq;
        // Socket failures plus error frames reported by the controller.
        let link_errors = self.link_errors + self.error_frames;
        self.status.publish(|seq| DriverStatus {
            schema: SCHEMA_VERSION,
            driver: driver_kind::IMU_CAN,
            seq,
            t_ns: monotonic_ns(),
            published,
            received: s.frames,
            crc_errors: s.crc_errors,
            malformed: s.malformed + s.incomplete + s.foreign,
            resyncs: s.incomplete,
            counter_gaps: s.counter_gaps,
            duplicates: s.duplicates,
            link_errors,
            link_up: u32::from(link_up),
            reserved: 0,
        })?;
        Ok(())
    }
}

fn run(a: &RunArgs) -> Result<()> {
    let mut cfg = load_config(&a.config)?;
    if let Some(i) = &a.iface {
        cfg.iface = Some(i.clone());
    }
    if let Some(s) = a.speed {
        cfg.replay_speed = s;
    }
    let node = node(&IpcSettings::from_env("imu-can-driver")?)?;
    let mut sh = Shell {
        reasm: Reassembler::new(CanIds {
            classic_base: cfg.classic_base_id,
            fd: cfg.fd_id,
        }),
        imu: EventPublisher::open(&node)?,
        status: EventPublisher::open(&node)?,
        dt_s: 1.0 / cfg.sample_rate_hz,
        device_clock: DeviceClock::default(),
        link_errors: 0,
        last_status: Instant::now(),
        live_times: a.replay.is_none(),
        error_frames: 0,
    };
    let mut src: Box<dyn FrameSource> = match &a.replay {
        Some(path) => Box::new(
            Replay::open(path, cfg.replay_speed, a.replay_origin_ns)
                .with_context(|| format!("opening {}", path.display()))?,
        ),
        None => {
            let Some(iface) = cfg.iface.clone() else {
                bail!("no source: give --iface IFACE (or iface in the config) or --replay FILE")
            };
            loop {
                match LiveCan::open(&iface, Duration::from_millis(100)) {
                    Ok(s) => break Box::new(s),
                    Err(e) => {
                        tracing::error!("{iface}: cannot open: {e}");
                        sh.maybe_status(false, true)?;
                        if node.wait(Duration::from_secs(1)).is_err() {
                            return Ok(());
                        }
                    }
                }
            }
        }
    };
    sh.live_times = src.live_times();
    let mut polls = 0u64;
    let mut sd = ldvnav_daemon::SystemdNotifier::new();
    sd.ready();
    loop {
        match src.poll() {
            SourceEvent::Frame(f) => sh.frame(&f)?,
            SourceEvent::Idle(d) => {
                if node.wait(d).is_err() {
                    break; // SIGTERM / SIGINT
                }
            }
            SourceEvent::LinkError(e) => tracing::error!("link: {e}; reopening"),
            SourceEvent::End => break,
        }
        polls += 1;
        // Signals are checked while idle; a busy source is checked every 1024 polls.
        if polls.is_multiple_of(1024) && node.wait(Duration::ZERO).is_err() {
            break;
        }
        sh.link_errors = src.link_errors();
        sh.maybe_status(src.is_up(), false)?;
        sd.ping();
    }
    sd.stopping();
    sh.maybe_status(false, true)?;
    let s = sh.reasm.stats;
    tracing::info!(
        ?s,
        published = sh.imu.next_seq,
        parse_errors = src.parse_errors(),
        skipped = src.skipped(),
        "stopped"
    );
    println!(
        "published {} samples ({} frames, {} CRC errors, {} incomplete, {} gaps, {} unparsable log lines, {} log frames before the replay origin skipped)",
        sh.imu.next_seq,
        s.frames,
        s.crc_errors,
        s.incomplete,
        s.counter_gaps,
        src.parse_errors(),
        src.skipped()
    );
    Ok(())
}

fn main() -> Result<()> {
    ldvnav_daemon::init_logging();
    match Cli::parse().cmd {
        Cmd::Run(a) => run(&a),
    }
}
