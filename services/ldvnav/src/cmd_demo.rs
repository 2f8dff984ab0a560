//! `ldvnav demo`: the whole system on a simulated 40-minute drive with the
//! paper's parameter values. The drive is written in the documented files,
//! encoded into the real wire formats (candump log of the IMU CAN protocol,
//! serial capture of the LDV protocol) by the drivers' own encoders, then
//! replayed at an accelerated pace by the two driver processes into
//! fusiond, deadreckond and loggerd over iceoryx2. At the end the log is read
//! back and the published calibration (the paper's Table 1) and the
//! dead-reckoning error are compared with the simulator's truth; the offline
//! `calibrate` on the same files is shown beside it.
use crate::drive::{write_recording, DriveName};
use anyhow::{ensure, Result};
use ldvnav::pipeline::{Bins, System};
use ldvnav::report;
use nav_core::preset::FilterModel;
use nav_sim::{simulate, SimConfig};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct Args {
    /// Output directory (recording, logs, calibration).
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Replay pace, multiple of real time.
    #[arg(long, default_value_t = 50.0)]
    speed: f64,
    /// Skip the offline `calibrate` comparison.
    #[arg(long)]
    no_offline: bool,
}

/// fusiond's configuration for a recording that starts with `static_s` at rest.
pub fn fusiond_toml(cfg: &SimConfig, static_s: f64, calibration: &Path) -> String {
    let (lat, lon) = (
        cfg.start.lat_rad.to_degrees(),
        cfg.start.lon_rad.to_degrees(),
    );
    // fusiond starts aligning once it sees the vehicle at rest (0.5 s window).
    let mut c = fusiond::config::FusionConfig::at_site(lat, lon, cfg.start.h_m, static_s - 1.0);
    c.calibration.path = calibration.to_path_buf();
    c.calibration.save_period_s = 10.0;
    format!("# written by ldvnav demo\n{}", c.to_toml())
}

pub fn run(a: &Args) -> Result<()> {
    ensure!(a.speed > 0.0 && a.speed.is_finite(), "--speed must be > 0");
    let wall = Instant::now();
    let (profile, static_s) = DriveName::Paper.profile();
    let cfg = SimConfig::paper(a.seed);
    let rec = simulate(&profile, &cfg);
    let rec_dir = a.out.join("recording");
    let files = write_recording(&rec, &rec_dir, static_s, true, "paper")?;
    let duration_s = rec.imu.len() as f64 / cfg.imu_rate_hz;
    println!(
        "== simulated the paper drive (seed {}): {:.0} s, {:.1} km, {} IMU epochs, {} LDV readings -> {}",
        a.seed,
        duration_s,
        rec.distance_m() / 1000.0,
        rec.imu.len(),
        rec.ldv.len(),
        rec_dir.display()
    );

    let bins = Bins::locate()?;
    let pid = std::process::id();
    let mut sys = System::new(bins, &a.out.join("processes"), &format!("ldvdemo{pid}_"))?;
    // candump's own suffix (python-can's LogReader picks its parser by it).
    let candump = rec_dir.join("imu.log");
    let capture = rec_dir.join("ldv.ldvcap");
    let p = |x: &Path| x.to_string_lossy().into_owned();
    let n_imu = ldvnav::encode::imu_to_candump(&files.imu, &candump, &Default::default())?;
    let n_ldv = ldvnav::encode::ldv_to_capture(&files.ldv, &capture, 460_800)?;
    println!(
        "   encoded {n_imu} samples into {}, {n_ldv} frames into {}",
        candump.display(),
        capture.display()
    );

    let cal_path = a.out.join("calibration.json");
    let _ = std::fs::remove_file(&cal_path);
    let conf = a.out.join("fusiond.toml");
    std::fs::write(
        &conf,
        fusiond_toml(&cfg, static_s, &std::path::absolute(&cal_path)?),
    )?;
    let log_dir = a.out.join("log");
    let _ = std::fs::remove_dir_all(&log_dir);
    println!(
        "\n== the system: loggerd, fusiond, deadreckond, then both drivers replaying at {}x ({:.0} s)",
        a.speed,
        duration_s / a.speed
    );
    // Subscriber buffers that hold REPLAY_STALL_S of IMU samples at this
    // pace (5000 at 50x, 10 kHz): a VM stalling fusiond for a few 100 ms
    // must not cost the drive. Live, 400 (2 s at 200 Hz).
    let buffer = ldvnav::replay::replay_buffer(a.speed, cfg.imu_rate_hz);
    sys.set_env("LDVNAV_IPC_BUFFER", &buffer.to_string());
    sys.spawn("loggerd", "loggerd", &["--dir", &p(&log_dir)], true)?;
    sys.spawn("fusiond", "fusiond", &["--config", &p(&conf)], true)?;
    sys.spawn::<&str>("deadreckond", "deadreckond", &[], true)?;
    // Both drivers on one replay origin, so the IMU log and the LDV capture
    // play aligned with each other.
    ldvnav::replay::DriveReplay::new(candump, capture, a.speed, Duration::from_millis(500))
        .spawn(&mut sys)?;
    println!(
        "   another app can subscribe now, e.g. the ldvnav-client monitor for 20 s (in a second terminal;\n   \
         the buffer must match the system's):\n     \
         LDVNAV_IPC_PREFIX={} LDVNAV_IPC_BUFFER={buffer} cargo run --release -p ldvnav-client --example monitor -- 20\n   \
         (to watch at leisure run the demo slower, e.g. `--speed 5`: {:.0} min)",
        sys.prefix(),
        duration_s / 5.0 / 60.0
    );
    let limit = Duration::from_secs_f64(duration_s / a.speed * 3.0 + 60.0);
    for n in ["imu-can-driver", "ldv-serial-driver"] {
        let st = sys.wait(n, limit)?;
        ensure!(
            st.success(),
            "{n} failed (see {}/{n}.err)",
            sys.work().display()
        );
    }
    // Let the last samples through, then stop in dependency order.
    std::thread::sleep(Duration::from_millis(500));
    for n in ["deadreckond", "fusiond", "loggerd"] {
        let st = sys.stop(n, Duration::from_secs(20))?;
        ensure!(
            st.success(),
            "{n} exited with {st} (see {}/{n}.err)",
            sys.work().display()
        );
    }
    for n in [
        "imu-can-driver",
        "ldv-serial-driver",
        "fusiond",
        "deadreckond",
        "loggerd",
    ] {
        print!(
            "   {n}: {}",
            sys.stdout(n)
                .lines()
                .last()
                .map(|l| format!("{l}\n"))
                .unwrap_or_default()
        );
    }
    let log = report::read_logs(&log_dir)?;
    report::print_counts(&log, rec.imu.len(), rec.ldv.len());
    report::print_calibration(&log, &rec)?;
    report::print_navigation(&log, &rec)?;
    println!("   calibration saved by fusiond: {}", cal_path.display());

    if !a.no_offline {
        for model in [FilterModel::Realistic, FilterModel::Paper] {
            println!(
                "\n== offline `ldvnav calibrate --model {}` on the same files, for comparison",
                model.name()
            );
            let off = crate::cmd_calibrate::Args {
                imu: files.imu.clone(),
                ldv: files.ldv.clone(),
                site: crate::site::SiteArgs {
                    lat: cfg.start.lat_rad.to_degrees(),
                    lon: cfg.start.lon_rad.to_degrees(),
                    h: cfg.start.h_m,
                    static_s,
                },
                model,
                imu_format: nav_io::ImuFormat::Csv,
                slip_state: false,
                pitch_state: false,
                small_angle: false,
                nhc_sigma_lat: None,
                nhc_sigma_up: None,
                spec: Default::default(),
                speed_sensor: Default::default(),
                out: a.out.join(format!("offline-{}", model.name())),
            };
            crate::cmd_calibrate::run(&off)?;
        }
    }
    println!(
        "\ndemo finished in {:.1} s; outputs under {}",
        wall.elapsed().as_secs_f64(),
        a.out.display()
    );
    Ok(())
}
