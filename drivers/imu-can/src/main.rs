//! `imu-can-driver`: reads the IMU from SocketCAN (or replays a candump log),
//! decodes the ldv-nav IMU protocol, or any CAN IMU through its vendor's DBC
//! and a mapping (`--dbc-map`, docs/protocols/dbc-imu.md), and publishes
//! `ImuSample`s over iceoryx2. The codec ([`imu_can::ImuCodec`] or
//! [`imu_can::DbcImuCodec`]) inside the drivers' one shell
//! (`driver_common::Shell`).
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use driver_common::{load_config, Codec, ReplayArgs, Shell};
use iceoryx2::prelude::{ipc, Node};
use imu_can::candump::RxFrame;
use imu_can::source::{Live, Replay};
use imu_can::{CanIds, DbcImuCodec, ImuCodec, ImuConfig};
use ldvnav_ipc::{service_node, IpcSettings};
use ldvnav_types::ImuSample;
use std::path::PathBuf;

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
    #[command(flatten)]
    common: ReplayArgs,
    /// SocketCAN interface, e.g. can0.
    #[arg(long)]
    iface: Option<String>,
    /// A vendor IMU: the TOML mapping of its DBC onto the IMU sample
    /// (docs/protocols/dbc-imu.md), instead of the ldv-nav IMU protocol.
    #[arg(long)]
    dbc_map: Option<PathBuf>,
}

fn run(a: RunArgs) -> Result<()> {
    let mut cfg: ImuConfig = load_config(a.common.config.as_deref())?;
    cfg.iface = a.iface.or(cfg.iface);
    cfg.replay_speed = a.common.speed.unwrap_or(cfg.replay_speed);
    let node = service_node(&IpcSettings::from_env("imu-can-driver")?)?;
    if let Some(map) = &a.dbc_map {
        let codec = DbcImuCodec::open(map)?;
        return serve(&node, codec, &a.common, &cfg);
    }
    let ids = CanIds {
        classic_base: cfg.classic_base_id,
        fd: cfg.fd_id,
    };
    serve(
        &node,
        ImuCodec::new(ids, 1.0 / cfg.sample_rate_hz),
        &a.common,
        &cfg,
    )
}

/// The shell around `codec`, on the replay or the interface.
fn serve<C: Codec<Input = RxFrame, Sample = ImuSample>>(
    node: &Node<ipc::Service>,
    codec: C,
    common: &ReplayArgs,
    cfg: &ImuConfig,
) -> Result<()> {
    let mut shell = Shell::open(node, codec)?;
    if let Some(path) = &common.replay {
        let mut src = Replay::open(path, cfg.replay_speed, common.replay_origin_ns)
            .with_context(|| format!("opening {}", path.display()))?;
        return Ok(shell.run(node, &mut src)?);
    }
    let Some(iface) = &cfg.iface else {
        bail!("no source: give --iface IFACE (or iface in the config) or --replay FILE")
    };
    match shell.open_live(node, iface, || Live::open(iface))? {
        Some(mut src) => Ok(shell.run(node, &mut src)?),
        None => Ok(()), // signalled while waiting for the interface
    }
}

fn main() -> Result<()> {
    ldvnav_daemon::init_logging();
    match Cli::parse().cmd {
        Cmd::Run(a) => run(a),
    }
}
