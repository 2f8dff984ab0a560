//! `ldv-serial-driver`: reads the 1D-LDV from a serial port (or replays a
//! capture), frames the ldv-nav LDV protocol and publishes `LdvSample`s
//! over iceoryx2. The codec ([`ldv_serial::LdvCodec`]) inside the drivers'
//! one shell (`driver_common::Shell`).
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use driver_common::{load_config, ReplayArgs, Shell};
use ldv_serial::capture::{CaptureReader, CaptureWriter};
use ldv_serial::source::{CaptureReplay, Recording, SerialLive};
use ldv_serial::{LdvCodec, LdvConfig};
use ldvnav_ipc::{monotonic_ns, service_node, IpcSettings};
use std::path::PathBuf;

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
    #[command(flatten)]
    common: ReplayArgs,
    /// Serial device, e.g. /dev/ttyUSB0.
    #[arg(long)]
    port: Option<String>,
    /// Baud rate (8N1, no flow control).
    #[arg(long)]
    baud: Option<u32>,
    /// Also record the raw bytes of a live port to this capture file.
    #[arg(long)]
    record: Option<PathBuf>,
}

fn run(a: RunArgs) -> Result<()> {
    let mut cfg: LdvConfig = load_config(a.common.config.as_deref())?;
    cfg.port = a.port.or(cfg.port);
    cfg.baud = a.baud.unwrap_or(cfg.baud);
    cfg.replay_speed = a.common.speed.unwrap_or(cfg.replay_speed);
    if a.record.is_some() && a.common.replay.is_some() {
        bail!("--record applies to a live port, not to --replay");
    }
    let node = service_node(&IpcSettings::from_env("ldv-serial-driver")?)?;
    let mut shell = Shell::open(&node, LdvCodec::new())?;
    if let Some(path) = &a.common.replay {
        let f = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
        let rd = CaptureReader::new(std::io::BufReader::new(f))
            .with_context(|| path.display().to_string())?;
        let mut src = CaptureReplay::new(rd, cfg.replay_speed, a.common.replay_origin_ns);
        return Ok(shell.run(&node, &mut src)?);
    }
    let Some(port) = cfg.port else {
        bail!("no source: give --port DEVICE (or port in the config) or --replay FILE")
    };
    let Some(mut live) = shell.open_live(&node, &port, || {
        SerialLive::open(&port, cfg.baud, monotonic_ns)
    })?
    else {
        return Ok(()); // signalled while waiting for the port
    };
    let Some(p) = &a.record else {
        return Ok(shell.run(&node, &mut live)?);
    };
    let file = std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?;
    let mut src = Recording::new(live, CaptureWriter::new(std::io::BufWriter::new(file))?);
    let ran = shell.run(&node, &mut src);
    src.finish().context("closing the capture")?;
    Ok(ran?)
}

fn main() -> Result<()> {
    ldvnav_daemon::init_logging();
    match Cli::parse().cmd {
        Cmd::Run(a) => run(a),
    }
}
