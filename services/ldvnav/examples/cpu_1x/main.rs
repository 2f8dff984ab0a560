//! Bench binary: the cost of the whole system at real time. Both drivers,
//! fusiond, deadreckond and loggerd run as processes while the drivers
//! replay a simulated drive at 1x; CPU time of each (user + system, from
//! /proc) is measured over a window of the navigating drive and reported as
//! a share of one core, with each process's wake-ups (voluntary context
//! switches) per second, CPU per wake-up, and resident and peak memory.
//! Then, in the same run, the floor (`floor.rs`): five processes with the
//! same iceoryx2 wake-up pattern and no work, measured the same way.
//! `cargo run --release -p ldvnav --example cpu_1x [-- WINDOW_S [FLOOR_S]]`
//! (defaults 60 and 30).
mod floor;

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

/// Print one row of the table; returns its CPU seconds.
fn row(name: &str, c: f64, w: f64, dt: f64, rss: (u64, u64)) -> f64 {
    println!(
        "{name:<18} {c:>10.3} {:>12.3} {:>10.0} {:>12.1} {:>10} {:>10}",
        100.0 * c / dt,
        w / dt,
        1e6 * c / w.max(1.0),
        rss.0,
        rss.1
    );
    c
}

fn header() {
    println!(
        "{:<18} {:>10} {:>12} {:>10} {:>12} {:>10} {:>10}",
        "process", "CPU s", "% one core", "wakes/s", "us per wake", "RSS kB", "peak kB"
    );
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--floor-role") {
        let secs = args.get(4).and_then(|a| a.parse().ok()).unwrap_or(0.0);
        return floor::run(&args[2], &args[3], secs);
    }
    let arg = |i: usize, d: f64| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(d);
    let (window, floor_s) = (arg(1, 60.0), arg(2, 30.0));
    let dir = tempfile::tempdir()?;
    let cfg = SimConfig::paper(1);
    // 40 s at rest (alignment), then driving through the window.
    let rec = simulate(&drives::short_drive(40.0, 30.0), &cfg);
    let drive_s = rec.imu.len() as f64 / 200.0;
    anyhow::ensure!(drive_s > 45.0 + window, "window longer than the drive");
    let (mut sys, cd, cap) = ldvnav::replay::bench_system(dir.path(), "ldvcpu", &rec)?;
    let s = |p: &std::path::Path| p.to_string_lossy().into_owned();
    let conf = dir.path().join("f.toml");
    let (lat, lon) = (
        cfg.start.lat_rad.to_degrees(),
        cfg.start.lon_rad.to_degrees(),
    );
    let mut fc = fusiond::config::FusionConfig::at_site(lat, lon, cfg.start.h_m, 35.0);
    fc.calibration.path = dir.path().join("cal.json");
    std::fs::write(&conf, fc.to_toml())?;
    let log = dir.path().join("log");
    sys.spawn("loggerd", "loggerd", &["--dir", &s(&log)], true)?;
    sys.spawn("fusiond", "fusiond", &["--config", &s(&conf)], true)?;
    sys.spawn::<&str>("deadreckond", "deadreckond", &[], true)?;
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
    header();
    for (i, p) in PROCS.iter().enumerate() {
        let c = sys.cpu_s(p).unwrap_or(f64::NAN) - c0[i];
        let w = sys.wakeups(p).unwrap_or(0).saturating_sub(w0[i]) as f64;
        let mem = (sys.rss_kb(p).unwrap_or(0), sys.peak_rss_kb(p).unwrap_or(0));
        total += row(p, c, w, dt, mem);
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
    if floor_s > 0.0 {
        measure_floor(floor_s, 100.0 * total / dt)?;
    }
    Ok(())
}

/// Run the five floor processes for `secs` (+2 s to connect, +1 s spare)
/// and print the same table for them.
fn measure_floor(secs: f64, pipeline_pct: f64) -> anyhow::Result<()> {
    let prefix = format!("ldvfloor{}_", std::process::id());
    let exe = std::env::current_exe()?;
    let run_s = format!("{}", secs + 3.0);
    let mut kids = Vec::new();
    // Subscribers first, so the publishers find them.
    for role in floor::ROLES.iter().rev() {
        kids.push((
            *role,
            std::process::Command::new(&exe)
                .args(["--floor-role", role, &prefix, &run_s])
                .spawn()?,
        ));
        std::thread::sleep(Duration::from_millis(200));
    }
    kids.reverse();
    std::thread::sleep(Duration::from_secs(2));
    let pid = |k: &std::process::Child| k.id();
    let c0: Vec<f64> = kids
        .iter()
        .map(|(_, k)| ldvnav::procfs::cpu_s(pid(k)).unwrap_or(f64::NAN))
        .collect();
    let w0: Vec<u64> = kids
        .iter()
        .map(|(_, k)| ldvnav::procfs::wakeups(pid(k)).unwrap_or(0))
        .collect();
    let t0 = std::time::Instant::now();
    std::thread::sleep(Duration::from_secs_f64(secs));
    let dt = t0.elapsed().as_secs_f64();
    println!("the floor: the same wake-up pattern through iceoryx2, no work ({secs:.0} s):");
    header();
    let mut total = 0.0;
    for (i, (role, k)) in kids.iter().enumerate() {
        let p = pid(k);
        let c = ldvnav::procfs::cpu_s(p).unwrap_or(f64::NAN) - c0[i];
        let w = ldvnav::procfs::wakeups(p)
            .unwrap_or(0)
            .saturating_sub(w0[i]) as f64;
        let mem = (
            ldvnav::procfs::status_kb(p, "VmRSS").unwrap_or(0),
            ldvnav::procfs::status_kb(p, "VmHWM").unwrap_or(0),
        );
        total += row(&format!("floor {role}"), c, w, dt, mem);
    }
    println!(
        "{:<18} {total:>10.3} {:>12.3}   over {dt:.1} s of wall time",
        "floor all",
        100.0 * total / dt
    );
    println!(
        "the services' own work: {:.3} % of one core above the floor",
        pipeline_pct - 100.0 * total / dt
    );
    for (role, mut k) in kids {
        let st = k.wait()?;
        anyhow::ensure!(st.success(), "floor role {role} failed: {st}");
    }
    Ok(())
}
