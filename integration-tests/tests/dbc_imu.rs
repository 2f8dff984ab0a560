//! A vendor IMU through the whole system: the short drive's IMU encoded as
//! the navigation-grade IMU of `drivers/imu-can/tests/dbc/navgrade_imu.dbc`
//! sends it (increments in Motorola signed signals, one in a multiplexed
//! message, an extended identifier, Intel velocity increments, a counter, a
//! 32-bit time; its axes swapped and one reversed against the IMU frame, as
//! `navgrade_imu.toml` maps them), replayed through `imu-can-driver
//! --dbc-map`: every sample arrives with nothing dropped, and fusiond's
//! calibration ends within 3 sigma of the truth as on the native protocol.
mod common;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use nav_sim::drives;
use std::path::Path;
use std::time::Duration;

#[test]
fn a_dbc_mapped_imu_runs_through_the_whole_system() {
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "dbc");
    let d = common::prepare(dir.path(), &drives::short_drive(60.0, 30.0), 2, 55.0);
    let map = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../drivers/imu-can/tests/dbc/navgrade_imu.toml");
    let log = dir.path().join("vendor_imu.log");
    let n = ldvnav::encode::imu_to_candump_dbc(
        &dir.path().join("imu.csv"),
        &log,
        &map,
        &Default::default(),
    )
    .unwrap();
    assert_eq!(n, d.rec.imu.len());
    let map_arg = map.to_string_lossy().into_owned();
    common::start_replay(
        &mut sys,
        &d,
        20.0,
        200,
        |_| {},
        |r| {
            r.candump = log.clone();
            r.imu_args = vec!["--dbc-map".into(), map_arg.clone()];
        },
    );
    common::finish(&mut sys, Duration::from_secs(120));
    let exit = sys.stdout("imu-can-driver");
    println!("{}", exit.trim());

    let log = read_logs(&d.log_dir).unwrap();
    let imu: Vec<_> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Imu(m) => Some(*m),
            _ => None,
        })
        .collect();
    assert_eq!(imu.len(), d.rec.imu.len(), "IMU samples logged");
    assert!(!log.records.iter().any(|r| matches!(r, Record::Lost { .. })));
    // The samples are the simulator's increments in the IMU frame, to the DBC's LSB.
    let worst = imu
        .iter()
        .zip(&d.rec.imu)
        .flat_map(|(m, s)| {
            (0..3).map(move |i| {
                ((m.d_theta_rad[i] - s.d_theta_b[i]).abs() / 0.5e-10)
                    .max((m.d_v_mps[i] - s.d_v_b[i]).abs() / 0.5e-7)
            })
        })
        .fold(0.0f64, f64::max);
    println!(
        "DBC IMU through the system: {} samples, worst {worst:.3} half-LSB",
        imu.len()
    );
    assert!(worst <= 1.0 + 1e-6, "{worst} half-LSBs");
    let status = common::last_status(&log);
    assert_eq!(
        (status.invalid, status.duplicates, status.imu_lost),
        (0, 0, 0),
        "{status:?}"
    );
    let cal = common::last_calibration(&log);
    let truth = common::truth(&d.rec);
    for (i, t) in truth.iter().enumerate() {
        let e = (cal.values[i] - t) / cal.sigma[i];
        println!(
            "param {i}: {:+.6} (true {t:+.6}, {e:+.2} sigma)",
            cal.values[i]
        );
        assert!(e.abs() < 3.0, "parameter {i} off by {e:.2} sigma");
    }
}
