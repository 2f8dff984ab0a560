//! `ldv-serial-driver`: reads the 1D-LDV from a serial port (or replays a
//! capture), frames the ldv-nav LDV protocol and publishes `LdvSample`s
//! over iceoryx2. A thin shell around the pure [`ldv_serial::Framer`].
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use driver_common::DeviceClock;
use ldv_serial::capture::{CaptureReader, CaptureWriter};
use ldv_serial::proto::status;
use ldv_serial::source::{ByteEvent, ByteSource, CaptureReplay, SerialLive};
use ldv_serial::Framer;
use ldvnav_ipc::{monotonic_ns, node, EventPublisher, IpcSettings};
use ldvnav_types::{driver_kind, ldv_flags, DriverStatus, LdvSample, SCHEMA_VERSION};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(
    name = "ldv-serial-driver",
    version,
    about = "ldv-nav 1D-LDV serial driver"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Read and publish (live from --port, or --replay a capture).
    Run(RunArgs),
}

#[derive(clap::Args)]
struct RunArgs {
    /// TOML configuration; flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Serial device, e.g. /dev/ttyUSB0.
    #[arg(long)]
    port: Option<String>,
    /// Baud rate (8N1, no flow control).
    #[arg(long)]
    baud: Option<u32>,
    /// Capture file to replay instead of a live port.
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
    /// Also record the raw bytes of a live port to this capture file.
    #[arg(long)]
    record: Option<PathBuf>,
}

/// TOML configuration.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    port: Option<String>,
    #[serde(default = "default_baud")]
    baud: u32,
    #[serde(default = "default_speed")]
    replay_speed: f64,
}

fn default_baud() -> u32 {
    460_800
}
fn default_speed() -> f64 {
    1.0
}

fn load_config(path: &Option<PathBuf>) -> Result<Config> {
    let Some(p) = path else {
        return Ok(Config {
            port: None,
            baud: default_baud(),
            replay_speed: default_speed(),
        });
    };
    let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    let c: Config =
        toml::from_str(&text).with_context(|| format!("{}: invalid configuration", p.display()))?;
    if c.baud < 9600 {
        bail!(
            "{}: baud must be at least 9600 (100 frames/s of 17 bytes)",
            p.display()
        );
    }
    Ok(c)
}

struct Shell {
    framer: Framer,
    ldv: EventPublisher<LdvSample>,
    status: EventPublisher<DriverStatus>,
    device_clock: DeviceClock,
    link_errors: u64,
    last_status: Instant,
}

impl Shell {
    fn bytes(&mut self, data: &[u8]) -> Result<()> {
        for &b in data {
            let Some(d) = self.framer.push(b) else {
                continue;
            };
            let dev = self.device_clock.unwrap(d.frame.device_t_us);
            let mut flags = 0;
            if d.frame.status & status::VALID != 0 {
                flags |= ldv_flags::VALID;
            }
            if d.frame.status & status::LOW_SIGNAL != 0 {
                flags |= ldv_flags::LOW_SIGNAL;
            }
            if d.after_gap {
                flags |= ldv_flags::AFTER_GAP;
            }
            self.ldv.publish(|seq| LdvSample {
                schema: SCHEMA_VERSION,
                flags,
                seq,
                t_ns: monotonic_ns(),
                device_t_us: dev,
                device_counter: u32::from(d.frame.counter),
                device_status: u32::from(d.frame.status),
                speed_mps: d.frame.speed_mps(),
            })?;
        }
        Ok(())
    }

    fn maybe_status(&mut self, link_up: bool, force: bool) -> Result<()> {
        if !force && self.last_status.elapsed() < Duration::from_secs(1) {
            return Ok(());
        }
        self.last_status = Instant::now();
        self.ldv.update_connections();
        let s = self.framer.stats;
        let (published, link_errors) = (self.ldv.next_seq, self.link_errors);
        self.status.publish(|seq| DriverStatus {
            schema: SCHEMA_VERSION,
            driver: driver_kind::LDV_SERIAL,
            seq,
            t_ns: monotonic_ns(),
            published,
            received: s.bytes,
            crc_errors: s.crc_errors,
            malformed: s.garbage_bytes,
            resyncs: s.resyncs,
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
    if let Some(p) = &a.port {
        cfg.port = Some(p.clone());
    }
    if let Some(b) = a.baud {
        cfg.baud = b;
    }
    if let Some(s) = a.speed {
        cfg.replay_speed = s;
    }
    let node = node(&IpcSettings::from_env("ldv-serial-driver")?)?;
    let mut sh = Shell {
        framer: Framer::new(),
        ldv: EventPublisher::open(&node)?,
        status: EventPublisher::open(&node)?,
        device_clock: DeviceClock::default(),
        link_errors: 0,
        last_status: Instant::now(),
    };
    let mut src: Box<dyn ByteSource> = match &a.replay {
        Some(path) => {
            let f =
                std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
            let rd = CaptureReader::new(std::io::BufReader::new(f))
                .with_context(|| path.display().to_string())?;
            Box::new(CaptureReplay::new(rd, cfg.replay_speed, a.replay_origin_ns))
        }
        None => {
            let Some(port) = cfg.port.clone() else {
                bail!("no source: give --port DEVICE (or port in the config) or --replay FILE")
            };
            loop {
                match SerialLive::open(&port, cfg.baud, monotonic_ns) {
                    Ok(s) => break Box::new(s),
                    Err(e) => {
                        tracing::error!("{port}: cannot open: {e}");
                        sh.maybe_status(false, true)?;
                        if node.wait(Duration::from_secs(1)).is_err() {
                            return Ok(());
                        }
                    }
                }
            }
        }
    };
    let mut rec = match (&a.record, a.replay.is_none()) {
        (Some(p), true) => Some(CaptureWriter::new(std::io::BufWriter::new(
            std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?,
        ))?),
        (Some(_), false) => bail!("--record applies to a live port, not to --replay"),
        _ => None,
    };
    let mut buf = vec![0u8; 4096];
    let mut polls = 0u64;
    let mut sd = ldvnav_daemon::SystemdNotifier::new();
    sd.ready();
    loop {
        match src.poll(&mut buf) {
            ByteEvent::Bytes { n, t_ns } => {
                if let Some(w) = rec.as_mut() {
                    w.chunk(t_ns, &buf[..n]).context("writing the capture")?;
                }
                sh.bytes(&buf[..n])?;
            }
            ByteEvent::Idle(d) => {
                if node.wait(d).is_err() {
                    break; // SIGTERM / SIGINT
                }
            }
            ByteEvent::LinkError(e) => {
                tracing::error!("{e}; reopening");
                if node.wait(Duration::from_millis(200)).is_err() {
                    break;
                }
            }
            ByteEvent::End => break,
        }
        polls += 1;
        if polls.is_multiple_of(1024) && node.wait(Duration::ZERO).is_err() {
            break;
        }
        sh.link_errors = src.link_errors();
        sh.maybe_status(src.is_up(), false)?;
        sd.ping();
    }
    sd.stopping();
    if let Some(w) = rec {
        w.finish().context("closing the capture")?;
    }
    sh.maybe_status(false, true)?;
    let s = sh.framer.stats;
    tracing::info!(
        ?s,
        published = sh.ldv.next_seq,
        skipped = src.skipped(),
        "stopped"
    );
    println!(
        "published {} samples ({} bytes, {} CRC errors, {} resyncs, {} gaps, {} capture records before the replay origin skipped)",
        sh.ldv.next_seq,
        s.bytes,
        s.crc_errors,
        s.resyncs,
        s.counter_gaps,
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
