//! `ldvnav simulate`: write a simulated drive in the documented formats.
use crate::drive::{write_recording, DriveName};
use anyhow::Result;
use nav_sim::{simulate, ImuErrors, SimConfig};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Which drive.
    #[arg(long, value_enum, default_value = "paper")]
    drive: DriveName,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Error-free IMU (no bias, no noise).
    #[arg(long)]
    clean: bool,
    /// LDV sample times offset from the IMU grid, s.
    #[arg(long, default_value_t = 0.0)]
    ldv_offset_s: f64,
    /// Write gzip-compressed files.
    #[arg(long)]
    gz: bool,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(a: &Args) -> Result<()> {
    let (profile, static_s) = a.drive.profile();
    let mut cfg = SimConfig::paper(a.seed);
    if a.clean {
        cfg.imu = ImuErrors::none();
    }
    cfg.ldv.t_offset_s = a.ldv_offset_s;
    let rec = simulate(&profile, &cfg);
    let name = format!("{:?}", a.drive).to_lowercase();
    let f = write_recording(&rec, &a.out, static_s, a.gz, &name)?;
    println!(
        "{} drive, seed {}: {:.0} s, {:.0} m, {} IMU epochs, {} LDV readings -> {}, {}, {}, {}",
        name,
        a.seed,
        rec.imu.len() as f64 / cfg.imu_rate_hz,
        rec.distance_m(),
        rec.imu.len(),
        rec.ldv.len(),
        f.imu.display(),
        f.ldv.display(),
        f.reference.display(),
        f.truth_json.display()
    );
    Ok(())
}
