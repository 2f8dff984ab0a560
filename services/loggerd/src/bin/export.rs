//! `ldvnav-log-export`: logs to CSV per service and/or MCAP (Foxglove).
#![forbid(unsafe_code)]
use anyhow::{bail, Context, Result};
use clap::Parser;
use ldvnav_log::read_log;
use loggerd::export::{to_csv, to_mcap};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "ldvnav-log-export",
    version,
    about = "Export ldv-nav logs to CSV and MCAP"
)]
struct Cli {
    /// Log files, or directories of `*.ldvlog` files (read in name order).
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// Write one CSV per service into this directory.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write an MCAP file (raw channels plus Foxglove's LocationFix and
    /// FrameTransform views of the drive).
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Rate of the LocationFix / FrameTransform channels, Hz (0: none).
    #[arg(long, default_value_t = loggerd::foxglove::DEFAULT_RATE_HZ)]
    geo_rate_hz: f64,
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    if cli.csv.is_none() && cli.mcap.is_none() {
        bail!("nothing to do: give --csv DIR and/or --mcap FILE");
    }
    let mut files = Vec::new();
    for p in &cli.logs {
        if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| p.display().to_string())?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "ldvlog"))
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(p.clone());
        }
    }
    let mut records = Vec::new();
    let mut header = None;
    for f in &files {
        let l = read_log(std::io::BufReader::new(
            std::fs::File::open(f).with_context(|| f.display().to_string())?,
        ))
        .with_context(|| f.display().to_string())?;
        if l.truncated || l.corrupt > 0 {
            eprintln!(
                "{}: {} corrupt records skipped{}",
                f.display(),
                l.corrupt,
                if l.truncated {
                    ", cut off at the end (read up to the last whole record)"
                } else {
                    ""
                }
            );
        }
        header.get_or_insert(l.header);
        records.extend(l.records);
    }
    let header = header.context("no log files")?;
    if let Some(d) = &cli.csv {
        let n = to_csv(&records, d)?;
        println!("CSV in {}: {n:?} rows (imu, ldv, driver_status, velocity, nav, calibration, status, dr)", d.display());
    }
    if let Some(m) = &cli.mcap {
        if !(cli.geo_rate_hz.is_finite() && cli.geo_rate_hz >= 0.0) {
            bail!("--geo-rate-hz must be >= 0");
        }
        let n = to_mcap(&records, &header, m, cli.geo_rate_hz)?;
        println!(
            "MCAP {}: {} messages, {} LocationFix (fusiond), {} LocationFix (deadreckond), {} FrameTransform",
            m.display(),
            n.services.iter().sum::<u64>(),
            n.well_known[0],
            n.well_known[1],
            n.well_known[2]
        );
    }
    Ok(())
}
