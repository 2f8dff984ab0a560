//! The driver as a real process: it replays a candump log (written with the
//! protocol's own encoder) and publishes over iceoryx2; this test process
//! subscribes and must receive every sample, in order, counted by sequence
//! number, with the encoded values to the protocol's LSB.
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::{imu_flags, service, ImuSample, SCHEMA_VERSION};
use std::process::Command;

mod common;
use std::time::{Duration, Instant};

#[test]
fn driver_process_publishes_every_sample_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let n = 2000;
    let log = dir.path().join("imu.log");
    let inc = common::write_log(&log, n, false, |t| {
        (
            [1e-3 * (t * 0.7).sin(), -2e-4, 0.02 * (t * 0.3).cos()],
            [0.1 * (t * 1.3).sin(), 0.01, 9.79],
        )
    });
    let exe = env!("CARGO_BIN_EXE_imu-can-driver");

    // One fixed prefix per test: concurrent tests cannot see each other, and
    // iceoryx2's small global segment is reused by the next run.
    let prefix = "ldvt_imu_mp_".to_string();
    let me = node(&IpcSettings {
        node_name: "test-subscriber".into(),
        prefix: prefix.clone(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = subscriber::<ImuSample>(&me, service::IMU).unwrap();
    let mut child = Command::new(exe)
        .args(["run", "--replay", log.to_str().unwrap(), "--speed", "10"])
        .env("LDVNAV_IPC_PREFIX", &prefix)
        .spawn()
        .unwrap();
    let mut got: Vec<ImuSample> = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut exited = None;
    loop {
        while let Some(s) = sub.receive().unwrap() {
            got.push(*s);
        }
        if exited.is_some() {
            break;
        }
        if let Some(st) = child.try_wait().unwrap() {
            exited = Some(st);
            std::thread::sleep(Duration::from_millis(50));
            continue;
        }
        assert!(Instant::now() < deadline, "driver did not finish");
        std::thread::sleep(Duration::from_millis(2));
    }
    assert!(exited.unwrap().success());
    assert_eq!(got.len(), n, "samples received");
    for (k, s) in got.iter().enumerate() {
        assert_eq!(s.seq, k as u64, "sequence numbers must be contiguous");
        assert_eq!(s.schema, SCHEMA_VERSION);
        assert_eq!(s.flags & imu_flags::VALID, imu_flags::VALID);
        assert_eq!(s.flags & imu_flags::AFTER_GAP, 0);
        for i in 0..3 {
            assert!((s.d_theta_rad[i] - inc[k].0[i]).abs() <= 0.5e-10 + 1e-18);
            assert!((s.d_v_mps[i] - inc[k].1[i]).abs() <= 0.5e-8 + 1e-16);
        }
    }
    // Reception times are monotonic.
    assert!(got.windows(2).all(|w| w[1].t_ns >= w[0].t_ns));
}
