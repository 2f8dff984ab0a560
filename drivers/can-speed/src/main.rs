//! `can-speed-driver`: the car's own speed from its CAN (wheel speeds or a
//! vehicle-speed signal, through the car's DBC and a mapping,
//! docs/protocols/can-speed.md), live from SocketCAN or replaying a candump
//! log, published as the speed stream flagged `WHEEL_ODOMETER`: fusiond
//! then needs `[speed] sensor = "wheel_odometer"`. The codec
//! ([`can_speed::SpeedCodec`]) inside the drivers' one shell.
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::Parser;
use driver_common::{ReplayArgs, Shell};
use imu_can::source::{Live, Replay};
use ldvnav_ipc::{service_node, IpcSettings};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "can-speed-driver",
    version,
    about = "ldv-nav speed from the car's CAN"
)]
struct Cli {
    #[command(flatten)]
    common: ReplayArgs,
    /// SocketCAN interface, e.g. can1 (the car's bus).
    #[arg(long)]
    iface: Option<String>,
    /// The TOML mapping of the car's DBC onto the speed (docs/protocols/can-speed.md).
    #[arg(long)]
    dbc_map: PathBuf,
}

fn main() -> Result<()> {
    ldvnav_daemon::init_logging();
    let a = Cli::parse();
    if a.common.config.is_some() {
        bail!("--config: this driver's configuration is its --dbc-map file");
    }
    let codec = can_speed::SpeedCodec::open(&a.dbc_map)?;
    let node = service_node(&IpcSettings::from_env("can-speed-driver")?)?;
    let mut shell = Shell::open(&node, codec)?;
    if let Some(path) = &a.common.replay {
        let mut src = Replay::open(
            path,
            a.common.speed.unwrap_or(1.0),
            a.common.replay_origin_ns,
        )
        .with_context(|| format!("opening {}", path.display()))?;
        return Ok(shell.run(&node, &mut src)?);
    }
    let Some(iface) = &a.iface else {
        bail!("no source: give --iface IFACE or --replay FILE")
    };
    match shell.open_live(&node, iface, || Live::open(iface))? {
        Some(mut src) => Ok(shell.run(&node, &mut src)?),
        None => Ok(()),
    }
}
