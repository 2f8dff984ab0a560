//! Replay "as fast as the subscribers take it": with the system's
//! back-pressure QoS (`LDVNAV_IPC_BACKPRESSURE=1`) the driver replaying at
//! `--speed 0` waits for a slow subscriber and it receives every sample;
//! with the default safe-overflow QoS the same slow subscriber loses its
//! oldest samples (counted as sequence gaps) and the driver never waits.
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::{service, ImuSample};
use std::process::Command;
use std::time::{Duration, Instant};

mod common;

const N: usize = 3000;

fn encode(dir: &std::path::Path) -> std::path::PathBuf {
    let log = dir.join("imu.log");
    common::write_log(&log, N, false, |_| ([1e-4, 0.0, 0.0], [0.0, 0.0, 9.8]));
    log
}

/// Replay at speed 0 into a subscriber that takes 0.5 ms per sample;
/// returns (samples received, sequence gaps, replay wall time).
fn slow_subscriber(log: &std::path::Path, backpressure: bool) -> (usize, u64, Duration) {
    let prefix = format!("ldvt_imu_bp{}_", u8::from(backpressure));
    let me = node(&IpcSettings {
        node_name: "slow-subscriber".into(),
        prefix: prefix.clone(),
        root: None,
        backpressure,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = subscriber::<ImuSample>(&me, service::IMU).unwrap();
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_imu-can-driver"))
        .args(["run", "--replay", log.to_str().unwrap(), "--speed", "0"])
        .env("LDVNAV_IPC_PREFIX", &prefix)
        .env(
            "LDVNAV_IPC_BACKPRESSURE",
            if backpressure { "1" } else { "0" },
        )
        .spawn()
        .unwrap();
    let (mut got, mut gaps, mut last) = (0usize, 0u64, None::<u64>);
    let mut replay = None;
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        while let Some(s) = sub.receive().unwrap() {
            if let Some(l) = last {
                assert!(s.seq > l, "out of order or duplicated: {} after {l}", s.seq);
                gaps += s.seq - l - 1;
            }
            last = Some(s.seq);
            got += 1;
            std::thread::sleep(Duration::from_micros(500));
        }
        if replay.is_some() {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            replay = Some(t0.elapsed());
            continue; // drain what is left
        }
        assert!(Instant::now() < deadline, "driver did not finish");
        std::thread::sleep(Duration::from_millis(1));
    }
    (got, gaps, replay.unwrap())
}

#[test]
fn back_pressure_replays_as_fast_as_the_subscriber_takes_it() {
    let dir = tempfile::tempdir().unwrap();
    let log = encode(dir.path());
    let (got, gaps, t) = slow_subscriber(&log, true);
    println!("back-pressure: {got} of {N} received, {gaps} lost, replay took {t:?}");
    assert_eq!((got, gaps), (N, 0));
    // The driver waited for the subscriber: at least (N - buffer) x 0.5 ms.
    assert!(t >= Duration::from_millis(((N - 400) / 2) as u64), "{t:?}");

    let (got, gaps, t) = slow_subscriber(&log, false);
    println!("safe overflow: {got} of {N} received, {gaps} lost, replay took {t:?}");
    assert!(
        gaps > 0 && got < N,
        "a slow subscriber under safe overflow lost nothing"
    );
    // The driver did not wait: far faster than the subscriber could take it all.
    assert!(t < Duration::from_millis((N / 2) as u64), "{t:?}");
}
