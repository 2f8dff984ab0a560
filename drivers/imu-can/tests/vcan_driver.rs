//! End to end on a real kernel's vcan: can-utils' `canplayer` plays the
//! candump log written with the protocol's encoder onto vcan0; the driver
//! *process* reads the bus live and publishes over iceoryx2; this test
//! process subscribes and must get every sample in order. Runs inside the
//! QEMU VM of `.ci/run` (`LDVNAV_REQUIRE_VCAN=1`); elsewhere it prints
//! SKIPPED with the reason.
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::{service, ImuSample};
use std::io::Write;
use std::process::Command;
use std::time::{Duration, Instant};

mod common;

#[test]
fn driver_process_reads_canplayer_on_vcan() {
    let required = std::env::var_os("LDVNAV_REQUIRE_VCAN").is_some();
    if let Err(e) = imu_can::live::LiveCan::open("vcan0", Duration::from_millis(10)) {
        assert!(!required, "vcan0: {e}");
        // Straight to the stderr handle: libtest does not capture it, so the skip is seen.
        let _ = writeln!(
            std::io::stderr(),
            "\n!! SKIPPED driver-on-vcan test: vcan0: {e}; .ci/run runs it in a VM\n"
        );
        return;
    }
    let exe = env!("CARGO_BIN_EXE_imu-can-driver");
    let dir = std::env::temp_dir().join("ldvnav-vcan-driver");
    std::fs::create_dir_all(&dir).unwrap();
    let n = 400;
    let log = dir.join("imu.log");
    common::write_log(&log, n, true, |t| {
        ([1e-3 * t.sin(), 2e-4, 0.01], [0.2 * t.cos(), -0.01, 9.79])
    });

    let prefix = "ldvt_vcan_drv_";
    let me = node(&IpcSettings {
        node_name: "vm-sub".into(),
        prefix: prefix.into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = subscriber::<ImuSample>(&me, service::IMU).unwrap();
    let mut driver = Command::new(exe)
        .args(["run", "--iface", "vcan0"])
        .env("LDVNAV_IPC_PREFIX", prefix)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let t0 = Instant::now();
    let play = Command::new("canplayer")
        .args(["-I", log.to_str().unwrap(), "vcan0=can0"])
        .status()
        .expect("canplayer");
    assert!(play.success());
    let mut got = Vec::new();
    let end = Instant::now() + Duration::from_secs(10);
    while got.len() < n && Instant::now() < end {
        while let Some(s) = sub.receive().unwrap() {
            got.push(*s);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    nix_term(driver.id());
    let st = driver.wait().unwrap();
    println!(
        "driver on vcan: {} samples in {:.2} s, driver exit {st:?}",
        got.len(),
        t0.elapsed().as_secs_f64()
    );
    assert_eq!(got.len(), n);
    assert!(got
        .iter()
        .enumerate()
        .all(|(k, s)| s.seq == k as u64 && s.device_counter == k as u32));
    assert!(st.success(), "driver must exit cleanly on SIGTERM");
    // Kernel receive timestamps converted to CLOCK_MONOTONIC: recent, ordered.
    let now = ldvnav_ipc::monotonic_ns();
    let last = got.last().unwrap().t_ns;
    println!(
        "last sample received {:.3} s ago (monotonic)",
        (now - last) as f64 * 1e-9
    );
    assert!(
        last <= now && now - last < 5_000_000_000,
        "t_ns {last} vs now {now}"
    );
    assert!(got.windows(2).all(|w| w[1].t_ns >= w[0].t_ns));
}

fn nix_term(pid: u32) {
    let _ = Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status();
}
