//! Reading a system's log back and comparing it with the simulator's truth
//! (the demo's printed report).
use anyhow::{Context, Result};
use ldvnav_log::{read_log, Record, SERVICES};
use ldvnav_types::{nav_flags, CalibrationMsg, DrMsg, NavStateMsg};
use nav_core::earth;
use nav_core::rotation::wrap_pi;
use nav_core::Geodetic;
use nav_sim::Recording;
use std::path::Path;

/// Every record of every log file in `dir`, in file order.
pub struct Logs {
    /// Records.
    pub records: Vec<Record>,
    /// Files read.
    pub files: usize,
    /// Files cut off at the end (a crash).
    pub truncated: usize,
    /// Corrupt records skipped.
    pub corrupt: u64,
}

/// Read all `*.ldvlog` files of `dir`, sorted by name.
pub fn read_logs(dir: &Path) -> Result<Logs> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ldvlog"))
        .collect();
    names.sort();
    let mut out = Logs {
        records: Vec::new(),
        files: 0,
        truncated: 0,
        corrupt: 0,
    };
    for n in &names {
        let f = std::fs::File::open(n).with_context(|| n.display().to_string())?;
        let l = read_log(std::io::BufReader::new(f)).with_context(|| n.display().to_string())?;
        out.files += 1;
        out.truncated += usize::from(l.truncated);
        out.corrupt += l.corrupt;
        out.records.extend(l.records);
    }
    Ok(out)
}

/// Messages per service and losses.
pub fn print_counts(log: &Logs, imu_sent: usize, ldv_sent: usize) {
    let mut n = [0u64; 8];
    let mut lost = [0u64; 8];
    for r in &log.records {
        match r {
            Record::Lost { service, count } => lost[usize::from(*service).min(7)] += count,
            r => n[r.service().unwrap_or(0)] += 1,
        }
    }
    println!(
        "\n== log: {} records in {} file(s) ({} cut off, {} corrupt); IMU {} of {} simulated, LDV {} of {}",
        log.records.len(),
        log.files,
        log.truncated,
        log.corrupt,
        n[0],
        imu_sent,
        n[1],
        ldv_sent
    );
    let line: Vec<String> = SERVICES
        .iter()
        .zip(n.iter().zip(&lost))
        .map(|(s, (n, l))| format!("{s} {n} (lost {l})"))
        .collect();
    println!("   {}", line.join(", "));
}

fn last_calibration(log: &Logs) -> Option<CalibrationMsg> {
    log.records.iter().rev().find_map(|r| match r {
        Record::Calibration(c) => Some(*c),
        _ => None,
    })
}

/// The paper's Table 1 from the last published calibration.
pub fn print_calibration(log: &Logs, rec: &Recording) -> Result<()> {
    let c = last_calibration(log).context("no calibration message in the log")?;
    let cfg = &rec.config;
    let truth = cfg.true_calibration();
    let names = [
        "phi_x", "phi_z", "dk", "l_bg_x", "l_bg_y", "l_bg_z", "l_mg_x", "l_mg_z",
    ];
    println!(
        "\n== Table 1: calibration published by fusiond ({} updates, {} gated, {} ZUPTs; converged mask {:#010b})",
        c.updates, c.rejected, c.zupts, c.converged_mask
    );
    println!(
        "  {:<8} {:>12} {:>10} {:>12} {:>8}",
        "param", "estimate", "1 sigma", "true", "err/sig"
    );
    for i in 0..8 {
        let (scale, unit) = if i < 2 {
            (180.0 / std::f64::consts::PI, "deg")
        } else if i == 2 {
            (1.0, "")
        } else {
            (1.0, "m")
        };
        let state = if c.converged_mask & (1 << i) != 0 {
            "converged"
        } else {
            "unresolved"
        };
        println!(
            "  {:<8} {:>+12.6} {:>10.2e} {:>+12.6} {:>+8.2}  {unit:<3} {state}",
            names[i],
            c.values[i] * scale,
            c.sigma[i] * scale,
            truth[i] * scale,
            (c.values[i] - truth[i]) / c.sigma[i]
        );
    }
    Ok(())
}

/// fusiond's and deadreckond's positions against the truth.
pub fn print_navigation(log: &Logs, rec: &Recording) -> Result<()> {
    let t_first = rec.imu.first().context("empty drive")?.t_s;
    let truth_at = |t_nav_us: u64| rec.truth_at(t_nav_us as f64 * 1e-6 + t_first);
    let pos = |lat: f64, lon: f64, h: f64| Geodetic {
        lat_rad: lat,
        lon_rad: lon,
        h_m: h,
    };
    let navs: Vec<&NavStateMsg> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Nav(n) if n.flags & nav_flags::ALIGNED != 0 => Some(n),
            _ => None,
        })
        .collect();
    let any_first = log.records.iter().find_map(|r| match r {
        Record::Nav(n) => Some(n.t_nav_us),
        _ => None,
    });
    let first = navs.first().context("fusiond never finished aligning")?;
    println!(
        "\n== fusiond: output from {:.2} s (alignment started at rest), navigating from {:.2} s",
        any_first.unwrap_or(0) as f64 * 1e-6,
        first.t_nav_us as f64 * 1e-6
    );
    let t = truth_at(first.t_nav_us);
    let te = t.euler();
    println!(
        "== alignment error at that epoch: roll {:+.2}\", pitch {:+.2}\", heading {:+.4} deg",
        (first.euler_rad[0] - te.roll).to_degrees() * 3600.0,
        (first.euler_rad[1] - te.pitch).to_degrees() * 3600.0,
        wrap_pi(first.euler_rad[2] - te.yaw).to_degrees()
    );
    let last = navs.last().context("no navigation output")?;
    let t = truth_at(last.t_nav_us);
    println!(
        "== fusiond at the end ({:.0} s): horizontal error {:.2} m (1-sigma E/N {:.2}/{:.2} m), vertical {:+.2} m",
        last.t_nav_us as f64 * 1e-6,
        earth::horizontal_distance(&t.pos_b, &pos(last.lat_rad, last.lon_rad, last.h_m)),
        last.sigma_pos_m[0],
        last.sigma_pos_m[1],
        last.h_m - t.pos_b.h_m
    );
    let drs: Vec<&DrMsg> = log
        .records
        .iter()
        .filter_map(|r| if let Record::Dr(d) = r { Some(d) } else { None })
        .collect();
    let (mut sum, mut max) = (0.0, 0.0f64);
    for d in &drs {
        let e = earth::horizontal_distance(
            &truth_at(d.t_nav_us).pos_b,
            &pos(d.lat_rad, d.lon_rad, d.h_m),
        );
        sum += e * e;
        max = max.max(e);
    }
    let d = drs.last().context("no dead-reckoning output")?;
    let end = earth::horizontal_distance(
        &truth_at(d.t_nav_us).pos_b,
        &pos(d.lat_rad, d.lon_rad, d.h_m),
    );
    println!(
        "== deadreckond ({} epochs, {:.2} km): horizontal RMS {:.2} m, max {:.2} m, final {:.2} m ({:.3} % of distance)",
        drs.len(),
        d.distance_m / 1000.0,
        (sum / drs.len() as f64).sqrt(),
        max,
        end,
        100.0 * end / d.distance_m.max(1.0)
    );
    Ok(())
}
