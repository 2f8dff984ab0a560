//! A car without an LDV: its wheel speeds and its IMU from one CAN bus,
//! each through its DBC. The short drive's speed is sent as the rear wheels
//! of `drivers/can-speed/tests/dbc/car.dbc` (50 Hz, 0.01 km/h, the wheels
//! split by the yaw rate), the IMU as the navigation-grade IMU of
//! `navgrade_imu.dbc` without a device time (both on the bus clock);
//! `can-speed-driver` and `imu-can-driver --dbc-map` replay them, fusiond
//! runs with `[speed] sensor = "wheel_odometer"`. Every reading arrives
//! flagged as an odometer and is used, and the calibration ends within 3
//! sigma of the truth. The same fusiond configured for an LDV rejects the
//! odometer's readings as invalid instead of fusing them with the wrong noise.
mod common;
use ldvnav::replay::SPEED_DRIVER;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use ldvnav_types::ldv_flags;
use nav_sim::drives;
use std::path::Path;
use std::time::Duration;

fn run(sensor: &str, tag: &str) -> (ldvnav::report::Logs, common::Drive, usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let mut sys = common::system(&dir, tag);
    let d = common::prepare(&dir, &drives::short_drive(60.0, 30.0), 2, 55.0);
    let mut fc =
        fusiond::config::FusionConfig::from_toml(&std::fs::read_to_string(&d.config).unwrap())
            .unwrap();
    fc.speed.sensor = sensor.into();
    std::fs::write(&d.config, fc.to_toml()).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let imu_map = root.join("drivers/imu-can/tests/dbc/navgrade_imu_bus_clock.toml");
    let speed_map = root.join("drivers/can-speed/tests/dbc/car_speed.toml");
    let (imu_log, speed_log) = (dir.join("ins.log"), dir.join("wheels.log"));
    let o = Default::default();
    ldvnav::encode::imu_to_candump_dbc(&dir.join("imu.csv"), &imu_log, &imu_map, &o).unwrap();
    let n = ldvnav::encode::speed_to_candump(
        &dir.join("ldv.csv"),
        &dir.join("imu.csv"),
        &speed_log,
        &speed_map,
        50.0,
        1.55,
        &o,
    )
    .unwrap();
    let s = |p: &Path| p.to_string_lossy().into_owned();
    common::start_replay(
        &mut sys,
        &d,
        20.0,
        200,
        |_| {},
        |r| {
            r.candump = imu_log.clone();
            r.imu_args = vec!["--dbc-map".into(), s(&imu_map)];
            r.capture = speed_log.clone();
            r.speed_driver = SPEED_DRIVER;
            r.speed_args = vec!["--dbc-map".into(), s(&speed_map)];
        },
    );
    common::finish_drivers(
        &mut sys,
        &["imu-can-driver", SPEED_DRIVER],
        Duration::from_secs(120),
    );
    println!("{}", sys.stdout(SPEED_DRIVER).trim());
    (read_logs(&d.log_dir).unwrap(), d, n)
}

#[test]
fn wheel_speeds_and_an_imu_from_one_bus_calibrate_the_odometer() {
    let (log, d, n) = run("wheel_odometer", "ws");
    let speed: Vec<_> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Ldv(m) => Some(*m),
            _ => None,
        })
        .collect();
    assert_eq!(speed.len(), n, "every wheel-speed reading published");
    assert!(speed
        .iter()
        .all(|s| s.flags & ldv_flags::WHEEL_ODOMETER != 0));
    let status = common::last_status(&log);
    assert_eq!((status.invalid, status.ldv_lost), (0, 0), "{status:?}");
    assert!(status.late <= 20, "{status:?}");
    let cal = common::last_calibration(&log);
    println!(
        "{} readings at 50 Hz, {} updates, {} gated",
        n, cal.updates, cal.rejected
    );
    assert!(
        cal.updates as f64 > 0.8 * (n as f64 - 55.0 * 50.0),
        "{} updates",
        cal.updates
    );
    for (i, t) in common::truth(&d.rec).iter().enumerate() {
        let e = (cal.values[i] - t) / cal.sigma[i];
        println!(
            "param {i}: {:+.6} (true {t:+.6}, sigma {:.2e}, {e:+.2} sigma)",
            cal.values[i], cal.sigma[i]
        );
        assert!(e.abs() < 3.0, "parameter {i} off by {e:.2} sigma");
    }
}

#[test]
fn an_ldv_configured_fusiond_rejects_odometer_readings() {
    let (log, _, n) = run("ldv", "wl");
    let status = common::last_status(&log);
    // Every reading fusiond received (its last 1 Hz status comes a little
    // before the drive's end) was rejected.
    assert_eq!(status.invalid, status.ldv_received, "{status:?}");
    assert!(status.ldv_received as f64 > 0.9 * n as f64, "{status:?}");
    assert!(
        !log.records.iter().any(|r| matches!(r, Record::Velocity(_))),
        "no reading fused"
    );
}
