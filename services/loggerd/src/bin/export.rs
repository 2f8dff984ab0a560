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
    /// Write an MCAP file (raw channels plus the views of the drive:
    /// Foxglove's LocationFix and FrameTransform, and the plot channels).
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Most messages per second of each view channel, Hz (0: none).
    #[arg(long, alias = "geo-rate-hz", default_value_t = ldvnav_views::geo::DEFAULT_RATE_HZ)]
    view_rate_hz: f64,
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
        if !(cli.view_rate_hz.is_finite() && cli.view_rate_hz >= 0.0) {
            bail!("--view-rate-hz must be >= 0");
        }
        let n = to_mcap(&records, &header, m, cli.view_rate_hz)?;
        let views: Vec<String> = ldvnav_views::channels()
            .iter()
            .zip(n.views)
            .map(|(c, k)| format!("{k} {} ({})", c.topic, c.schema))
            .collect();
        println!(
            "MCAP {}: {} messages; views: {}",
            m.display(),
            n.services.iter().sum::<u64>(),
            views.join(", ")
        );
    }
    Ok(())
}
