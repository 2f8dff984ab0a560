//! A driver restarted after `kill -9` must wake the subscribers that were
//! listening before it: its new notifier has to reach their existing
//! listeners (else they only see its samples on their own timeouts).
use ldvnav_ipc::{attach, node, wait_once, waitset, EventSubscriber, IpcSettings, Wakeable};
use ldvnav_types::ImuSample;
use std::process::Command;
use std::time::{Duration, Instant};

mod common;

fn log(dir: &std::path::Path) -> std::path::PathBuf {
    let log = dir.join("imu.log");
    common::write_log(&log, 4000, false, |_| ([1e-4, 0.0, 0.0], [0.0, 0.0, 9.8]));
    log
}

/// Wake-ups with data within 1.5 s, and how many waits ran into the 1 s timeout.
fn watch(
    sub: &EventSubscriber<ImuSample>,
    ws: &iceoryx2::prelude::WaitSet<iceoryx2::prelude::ipc::Service>,
    att: &[(
        &iceoryx2::waitset::WaitSetGuard<'_, '_, iceoryx2::prelude::ipc::Service>,
        &dyn Wakeable,
    )],
) -> (u64, u64) {
    let (mut got, mut timeouts) = (0, 0);
    let end = Instant::now() + Duration::from_millis(1500);
    while Instant::now() < end {
        let t0 = Instant::now();
        assert!(wait_once(ws, att, Duration::from_secs(1)));
        if t0.elapsed() >= Duration::from_millis(900) {
            timeouts += 1;
        }
        while sub.receive().unwrap().is_some() {
            got += 1;
        }
    }
    (got, timeouts)
}

#[test]
fn a_restarted_driver_wakes_the_existing_listeners() {
    let dir = tempfile::tempdir().unwrap();
    let log = log(dir.path());
    let prefix = "ldvt_imu_rw_";
    let me = node(&IpcSettings {
        node_name: "listener".into(),
        prefix: prefix.into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = EventSubscriber::<ImuSample>::open(&me).unwrap();
    let ws = waitset().unwrap();
    let g = attach(&ws, &sub).unwrap();
    let att: [(&_, &dyn Wakeable); 1] = [(&g, &sub)];
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_imu-can-driver"))
            .args(["run", "--replay", log.to_str().unwrap(), "--speed", "1"])
            .env("LDVNAV_IPC_PREFIX", prefix)
            .spawn()
            .unwrap()
    };
    let mut d = spawn();
    std::thread::sleep(Duration::from_millis(300));
    let first = watch(&sub, &ws, &att);
    d.kill().unwrap();
    d.wait().unwrap();
    let mut d = spawn();
    std::thread::sleep(Duration::from_millis(300));
    let second = watch(&sub, &ws, &att);
    d.kill().unwrap();
    d.wait().unwrap();
    println!("first driver: {first:?} (samples, timeouts); restarted: {second:?}");
    assert!(first.0 > 200 && first.1 == 0);
    assert!(second.0 > 200, "no samples from the restarted driver");
    assert_eq!(
        second.1, 0,
        "the restarted driver's samples came only on timeouts"
    );
}
