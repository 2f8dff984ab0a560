//! Bench binary: latency through the running system at real-time rates.
//! Both drivers replay a recording at 1x on a common origin into fusiond;
//! this process subscribes (event-driven, WaitSet) to the drivers' raw
//! IMU/LDV samples (one iceoryx2 hop: driver -> here), to a relay process
//! that republishes every IMU sample at once (two bare hops: the floor for
//! any path through a second process) and to fusiond's `nav` and `velocity`
//! (driver -> fusiond -> here). Latency = receipt time here - the sample's
//! `t_ns` (the driver's publication time, CLOCK_MONOTONIC). Prints median,
//! p99, max per path.
//! `cargo run --release -p ldvnav --example latency [-- SECONDS]` (default 510:
//! a 60 s stand then 450 s straight, 102 000 IMU samples).
use ldvnav::replay::DriveReplay;
use ldvnav_ipc::{
    attach, monotonic_ns, node, wait_once, waitset, EventPublisher, EventSubscriber, IpcSettings,
    Wakeable,
};
use ldvnav_types::{ImuSample, LdvSample, NavStateMsg, VelocityMsg};
use nav_sim::{drives, simulate, SimConfig};
use std::time::Duration;

/// Print n, median, p99, max; returns (median, p99) in µs.
fn stats(name: &str, v: &mut [u64]) -> Option<(f64, f64)> {
    if v.is_empty() {
        println!("{name:<38} no samples");
        return None;
    }
    v.sort_unstable();
    let q = |p: f64| v[((v.len() - 1) as f64 * p) as usize] as f64 / 1000.0;
    println!(
        "{name:<38} n {:>7}  median {:>8.1} us  p99 {:>8.1} us  max {:>9.1} us",
        v.len(),
        q(0.5),
        q(0.99),
        *v.last().unwrap() as f64 / 1000.0
    );
    Some((q(0.5), q(0.99)))
}

const RELAY: &str = "ldvnav/bench-relay";
const RELAY_EVENT: &str = "ldvnav/bench-relay/event";

/// The relay process: every IMU sample republished unchanged (its `t_ns`
/// kept) the moment it arrives, event-driven like fusiond.
fn relay(prefix: &str) -> anyhow::Result<()> {
    let me = node(&IpcSettings {
        node_name: "latency-relay".into(),
        prefix: prefix.into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })?;
    let imu = EventSubscriber::<ImuSample>::open(&me)?;
    let mut out = EventPublisher::<ImuSample>::new(&me, RELAY, RELAY_EVENT)?;
    let ws = waitset()?;
    let g = attach(&ws, &imu)?;
    let att: [(&_, &dyn Wakeable); 1] = [(&g, &imu)];
    let mut n = 0u64;
    while wait_once(&ws, &att, Duration::from_millis(100)) {
        while let Some(m) = imu.receive()? {
            out.publish(|seq| ImuSample { seq, ..m })?;
        }
        n += 1;
        if n.is_multiple_of(100) {
            out.update_connections();
        }
    }
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--relay") {
        return relay(args.get(2).map_or("", String::as_str));
    }
    let secs: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(510.0);
    let dir = tempfile::tempdir()?;
    let cfg = SimConfig::paper(1);
    let rec = simulate(
        &drives::straight_drive(60.0, (secs - 80.0).max(10.0), 30.0),
        &cfg,
    );
    let (mut sys, cd, cap) = ldvnav::replay::bench_system(dir.path(), "ldvlat", &rec)?;
    let prefix = sys.prefix().to_string();
    let s = |p: &std::path::Path| p.to_string_lossy().into_owned();
    let conf = dir.path().join("f.toml");
    let fc = fusiond::config::FusionConfig::at_site(28.2, 112.9, 50.0, 55.0);
    std::fs::write(&conf, fc.to_toml())?;
    sys.spawn("fusiond", "fusiond", &["--config", &s(&conf)], true)?;

    let me = node(&IpcSettings {
        node_name: "latency-bench".into(),
        prefix: prefix.clone(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })?;
    let imu = EventSubscriber::<ImuSample>::open(&me)?;
    let ldv = EventSubscriber::<LdvSample>::open(&me)?;
    let nav = EventSubscriber::<NavStateMsg>::open(&me)?;
    let vel = EventSubscriber::<VelocityMsg>::open(&me)?;
    let rel = EventSubscriber::<ImuSample>::new(&me, RELAY, RELAY_EVENT)?;
    let mut relay_proc = std::process::Command::new(std::env::current_exe()?)
        .args(["--relay", &prefix])
        .spawn()?;
    std::thread::sleep(Duration::from_millis(500));
    let ws = waitset()?;
    let g = [
        attach(&ws, &imu)?,
        attach(&ws, &ldv)?,
        attach(&ws, &nav)?,
        attach(&ws, &vel)?,
        attach(&ws, &rel)?,
    ];
    let att: [(&_, &dyn Wakeable); 5] = [
        (&g[0], &imu),
        (&g[1], &ldv),
        (&g[2], &nav),
        (&g[3], &vel),
        (&g[4], &rel),
    ];
    // LDVNAV_LATENCY_BRIDGE=1: the Foxglove bridge runs too, with a viewer
    // subscribed (the Python watcher, if target/pyvenv has websockets):
    // what it adds to the publishers' paths is this table against one without.
    let mut viewer = None;
    if std::env::var("LDVNAV_LATENCY_BRIDGE").as_deref() == Ok("1") {
        sys.spawn("bridge", "ldvnav-foxglove", &["--port", "0"], true)?;
        std::thread::sleep(Duration::from_millis(300));
        let url = sys
            .stdout("bridge")
            .lines()
            .find_map(|l| {
                l.strip_prefix("ldvnav-foxglove: serving ")
                    .map(str::to_string)
            })
            .unwrap_or_default();
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
        viewer = std::process::Command::new(format!("{root}/target/pyvenv/bin/python"))
            .arg(format!("{root}/clients/python/examples/foxglove_watch.py"))
            .arg(&url)
            .args([
                "--topics",
                "/fusiond/location,/tf,/fusiond/calibration,/fusiond/velocity",
            ])
            .args([
                "--out",
                "/dev/null",
                "--seconds",
                &format!("{}", secs + 30.0),
            ])
            .stdout(std::process::Stdio::null())
            .spawn()
            .ok();
        println!(
            "with the Foxglove bridge at {url} and {} viewer",
            if viewer.is_some() { "a" } else { "no" }
        );
    }
    DriveReplay::new(cd, cap, 1.0, Duration::from_millis(500)).spawn(&mut sys)?;
    println!(
        "replaying {:.0} s at 1x ({} IMU, {} LDV samples) ...",
        rec.imu.len() as f64 / 200.0,
        rec.imu.len(),
        rec.ldv.len()
    );
    let (mut l_imu, mut l_ldv, mut l_nav, mut l_vel, mut l_rel) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let end =
        std::time::Instant::now() + Duration::from_secs_f64(rec.imu.len() as f64 / 200.0 + 5.0);
    while std::time::Instant::now() < end {
        if !wait_once(&ws, &att, Duration::from_millis(100)) {
            break;
        }
        while let Some(m) = imu.receive()? {
            l_imu.push(monotonic_ns().saturating_sub(m.t_ns));
        }
        while let Some(m) = ldv.receive()? {
            l_ldv.push(monotonic_ns().saturating_sub(m.t_ns));
        }
        while let Some(m) = nav.receive()? {
            l_nav.push(monotonic_ns().saturating_sub(m.source_t_ns));
        }
        while let Some(m) = vel.receive()? {
            l_vel.push(monotonic_ns().saturating_sub(m.source_t_ns));
        }
        while let Some(m) = rel.receive()? {
            l_rel.push(monotonic_ns().saturating_sub(m.t_ns));
        }
    }
    sys.stop("fusiond", Duration::from_secs(10))?;
    if viewer.is_some() || sys.pid("bridge").is_some() {
        println!(
            "bridge CPU over the run: {:.2} s",
            sys.cpu_s("bridge").unwrap_or(f64::NAN)
        );
        sys.stop("bridge", Duration::from_secs(10))?;
        println!(
            "{}",
            sys.stdout("bridge").lines().last().unwrap_or_default()
        );
    }
    if let Some(mut v) = viewer {
        let _ = v.kill();
        let _ = v.wait();
    }
    let _ = nix::sys::signal::kill(
        nix::unistd::Pid::from_raw(relay_proc.id() as i32),
        nix::sys::signal::Signal::SIGTERM,
    );
    let _ = relay_proc.wait();
    println!("one hop (driver -> this process):");
    stats("  IMU sample", &mut l_imu);
    stats("  LDV sample", &mut l_ldv);
    println!("two bare hops (driver -> relay process -> this process), the floor:");
    let floor = stats("  IMU sample via the relay", &mut l_rel);
    println!("through fusiond (driver -> fusiond -> this process):");
    let via = stats("  IMU sample -> nav", &mut l_nav);
    stats("  LDV sample -> velocity", &mut l_vel);
    if let (Some(f), Some(v)) = (floor, via) {
        println!(
            "fusiond adds {:.1} us at the median over the two-hop floor; p99 {:.2}x the floor's",
            v.0 - f.0,
            v.1 / f.1
        );
    }
    println!(
        "lost: imu {}, ldv {}, nav {}, velocity {}, relay {}",
        imu.seq().lost,
        ldv.seq().lost,
        nav.seq().lost,
        vel.seq().lost,
        rel.seq().lost
    );
    Ok(())
}
