//! Bench binary: the cost of the whole system at real time. Both drivers,
//! fusiond, deadreckond and loggerd run as processes while the drivers
//! replay a simulated drive at 1x; CPU time of each (user + system, from
//! /proc) is measured over a window of the navigating drive and reported as
//! a share of one core, with each process's wake-ups (voluntary context
//! switches) per second, CPU per wake-up, and resident and peak memory.
//! `cargo run --release -p ldvnav --example cpu_1x [-- WINDOW_S]` (default 60).
use ldvnav::pipeline::{Bins, System};
use ldvnav::replay::DriveReplay;
use nav_sim::{drives, simulate, SimConfig};
use std::time::Duration;

const PROCS: [&str; 5] = [
    "imu-can-driver",
    "ldv-serial-driver",
    "fusiond",
    "deadreckond",
    "loggerd",
];

fn main() -> anyhow::Result<()> {
    let window: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(60.0);
    let dir = tempfile::tempdir()?;
    let cfg = SimConfig::paper(1);
    // 40 s at rest (alignment), then driving through the window.
    let rec = simulate(&drives::short_drive(40.0, 30.0), &cfg);
    let drive_s = rec.imu.len() as f64 / 200.0;
    anyhow::ensure!(drive_s > 45.0 + window, "window longer than the drive");
    let prefix = format!("ldvcpu{}_", std::process::id());
    let mut sys = System::new(Bins::locate()?, &dir.path().join("p"), &prefix)?;
    let s = |p: &std::path::Path| p.to_string_lossy().into_owned();
    let (cd, cap) = ldvnav::replay::encode_recording(&mut sys, dir.path(), &rec)?;
    let conf = dir.path().join("f.toml");
    std::fs::write(
        &conf,
        format!(
            "[site]\nlat_deg = {}\nlon_deg = {}\nh_m = {}\nstatic_s = 35.0\n[calibration]\npath = \"{}\"\n",
            cfg.start.lat_rad.to_degrees(),
            cfg.start.lon_rad.to_degrees(),
            cfg.start.h_m,
            s(&dir.path().join("cal.json"))
        ),
    )?;
    let log = dir.path().join("log");
    sys.spawn("loggerd", "loggerd", &["--dir", &s(&log)], true)?;
    sys.spawn("fusiond", "fusiond", &["--config", &s(&conf)], true)?;
    sys.spawn("deadreckond", "deadreckond", &["--config", &s(&conf)], true)?;
    let r = DriveReplay::new(cd, cap, 1.0, Duration::from_millis(500));
    r.spawn(&mut sys)?;
    println!(
        "replaying at 1x; measuring drive time 45 s to {:.0} s ...",
        45.0 + window
    );
    std::thread::sleep(r.until(45.0));
    let c0: Vec<f64> = PROCS
        .iter()
        .map(|p| sys.cpu_s(p).unwrap_or(f64::NAN))
        .collect();
    let w0: Vec<u64> = PROCS.iter().map(|p| sys.wakeups(p).unwrap_or(0)).collect();
    let t0 = std::time::Instant::now();
    std::thread::sleep(r.until(45.0 + window));
    let dt = t0.elapsed().as_secs_f64();
    let mut total = 0.0;
    println!(
        "{:<18} {:>10} {:>12} {:>10} {:>12} {:>10} {:>10}",
        "process", "CPU s", "% one core", "wakes/s", "us per wake", "RSS kB", "peak kB"
    );
    for (i, p) in PROCS.iter().enumerate() {
        let c = sys.cpu_s(p).unwrap_or(f64::NAN) - c0[i];
        let w = sys.wakeups(p).unwrap_or(0).saturating_sub(w0[i]) as f64;
        total += c;
        println!(
            "{p:<18} {c:>10.3} {:>12.3} {:>10.0} {:>12.1} {:>10} {:>10}",
            100.0 * c / dt,
            w / dt,
            1e6 * c / w.max(1.0),
            sys.rss_kb(p).unwrap_or(0),
            sys.peak_rss_kb(p).unwrap_or(0)
        );
    }
    println!(
        "{:<18} {total:>10.3} {:>12.3}   over {dt:.1} s of wall time",
        "all",
        100.0 * total / dt
    );
    for n in ["imu-can-driver", "ldv-serial-driver"] {
        sys.kill9(n)?;
    }
    for n in ["deadreckond", "fusiond", "loggerd"] {
        sys.stop(n, Duration::from_secs(20))?;
    }
    Ok(())
}
