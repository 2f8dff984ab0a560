//! `ldvnav encode-imu` / `ldvnav encode-ldv`: simulator CSV files in the
//! drivers' wire formats (`ldvnav::encode`), for replaying through them.
use anyhow::Result;
use ldvnav::encode::{
    imu_to_candump, imu_to_candump_dbc, ldv_to_capture, speed_to_candump, CandumpOptions,
};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ImuArgs {
    /// IMU CSV input (plain or .gz).
    #[arg(long)]
    imu: PathBuf,
    /// candump log output (candump's own suffix is .log).
    #[arg(long)]
    out: PathBuf,
    /// One CAN FD frame per sample instead of five classic frames.
    #[arg(long)]
    fd: bool,
    /// Interface name written in the log.
    #[arg(long, default_value = "can0")]
    iface: String,
    /// Wall-clock time of t = 0 in the log, s.
    #[arg(long, default_value_t = 1_700_000_000)]
    t0_s: u64,
    /// As the vendor IMU of this DBC mapping sends it (docs/protocols/dbc-imu.md)
    /// instead of the ldv-nav IMU protocol.
    #[arg(long, conflicts_with = "fd")]
    dbc_map: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct LdvArgs {
    /// LDV CSV input `t,v`.
    #[arg(long)]
    ldv: PathBuf,
    /// Capture output.
    #[arg(long)]
    out: PathBuf,
    /// Baud rate the capture pretends (sets the byte timing).
    #[arg(long, default_value_t = 460_800)]
    baud: u32,
}

pub fn imu(a: &ImuArgs) -> Result<()> {
    let o = CandumpOptions {
        fd: a.fd,
        iface: a.iface.clone(),
        t0_s: a.t0_s,
    };
    let n = match &a.dbc_map {
        Some(m) => imu_to_candump_dbc(&a.imu, &a.out, m, &o)?,
        None => imu_to_candump(&a.imu, &a.out, &o)?,
    };
    println!("encoded {n} samples into {}", a.out.display());
    Ok(())
}

pub fn ldv(a: &LdvArgs) -> Result<()> {
    let n = ldv_to_capture(&a.ldv, &a.out, a.baud)?;
    println!("encoded {n} frames into {}", a.out.display());
    Ok(())
}

#[derive(clap::Args)]
pub struct SpeedArgs {
    /// LDV CSV input `t,v` (the speed to send).
    #[arg(long)]
    ldv: PathBuf,
    /// IMU CSV of the same drive (the yaw rate that splits the rear wheels).
    #[arg(long)]
    imu: PathBuf,
    /// The speed's DBC mapping (docs/protocols/can-speed.md).
    #[arg(long)]
    dbc_map: PathBuf,
    /// candump log output.
    #[arg(long)]
    out: PathBuf,
    /// Readings per second (wheel speeds: typically 50).
    #[arg(long, default_value_t = 50.0)]
    rate_hz: f64,
    /// Rear track width, m.
    #[arg(long, default_value_t = 1.55)]
    track_m: f64,
    /// Wall-clock time of t = 0 in the log, s.
    #[arg(long, default_value_t = 1_700_000_000)]
    t0_s: u64,
}

pub fn speed(a: &SpeedArgs) -> Result<()> {
    let o = CandumpOptions {
        t0_s: a.t0_s,
        ..Default::default()
    };
    let n = speed_to_candump(&a.ldv, &a.imu, &a.out, &a.dbc_map, a.rate_hz, a.track_m, &o)?;
    println!("encoded {n} wheel-speed readings into {}", a.out.display());
    Ok(())
}
