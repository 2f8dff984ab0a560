//! The LDV driver as a real process: (1) live, reading a pseudo-terminal
//! while a writer thread plays a capture into the other end (with garbage
//! and a corrupted frame mixed in); (2) replaying a capture. A subscriber in
//! this process checks every frame arrives, in order, with the capture's
//! values; SIGTERM ends the driver cleanly.
use ldv_serial::capture::{CaptureReader, CaptureWriter};
use ldv_serial::proto::status;
use ldv_serial::LdvFrame;
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::{ldv_flags, service, LdvSample};
use nix::sys::signal::{kill, Signal};
use nix::unistd::Pid;
use serialport::SerialPort;
use std::io::Write;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

const EXE: &str = env!("CARGO_BIN_EXE_ldv-serial-driver");

fn frames(n: usize) -> Vec<LdvFrame> {
    (0..n)
        .map(|k| {
            LdvFrame::from_si(
                k as u16,
                10.0 + (k as f64 * 0.01).sin(),
                10_000 * k as u32,
                status::VALID,
            )
        })
        .collect()
}

fn collect_until(
    sub: &iceoryx2::port::subscriber::Subscriber<iceoryx2::prelude::ipc::Service, LdvSample, ()>,
    n: usize,
    secs: u64,
) -> Vec<LdvSample> {
    let mut got = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(secs);
    while got.len() < n && Instant::now() < deadline {
        while let Some(s) = sub.receive().unwrap() {
            got.push(*s);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    got
}

fn terminate(mut child: Child) {
    kill(Pid::from_raw(child.id() as i32), Signal::SIGTERM).unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        if let Some(st) = child.try_wait().unwrap() {
            assert!(
                st.success(),
                "driver must exit cleanly on SIGTERM, got {st:?}"
            );
            return;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("driver ignored SIGTERM");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn check(got: &[LdvSample], sent: &[LdvFrame]) {
    assert_eq!(got.len(), sent.len());
    for (k, (g, s)) in got.iter().zip(sent).enumerate() {
        assert_eq!(g.seq, k as u64);
        assert_eq!(g.device_counter, u32::from(s.counter));
        assert_eq!(g.speed_mps, s.speed_mps());
        assert_eq!(g.flags & ldv_flags::VALID, ldv_flags::VALID);
    }
}

#[test]
fn live_serial_port_through_a_pty() {
    let prefix = "ldvt_ldv_pty_".to_string();
    let me = node(&IpcSettings {
        node_name: "test-sub".into(),
        prefix: prefix.clone(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = subscriber::<LdvSample>(&me, service::LDV).unwrap();
    let (mut master, slave) = serialport::TTYPort::pair().expect("pseudo-terminal pair");
    let path = slave.name().expect("pty name");
    let child = Command::new(EXE)
        .args(["run", "--port", &path, "--baud", "460800"])
        .env("LDVNAV_IPC_PREFIX", &prefix)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let sent = frames(300);
    for (k, f) in sent.iter().enumerate() {
        if k == 50 {
            master.write_all(&[0x00, 0xA5, 0x13, 0x37, 0xA5]).unwrap(); // garbage, with false syncs
        }
        if k == 120 {
            let mut bad = LdvFrame::from_si(999, 1.0, 0, status::VALID).to_bytes();
            bad[6] ^= 0x01; // corrupted frame: must be dropped, not published
            master.write_all(&bad).unwrap();
        }
        master.write_all(&f.to_bytes()).unwrap();
        if k % 10 == 0 {
            std::thread::sleep(Duration::from_millis(10));
        }
    }
    master.flush().unwrap();
    let got = collect_until(&sub, sent.len(), 20);
    terminate(child);
    drop(slave);
    check(&got, &sent);
}

#[test]
fn replay_of_a_capture() {
    let dir = tempfile::tempdir().unwrap();
    let cap = dir.path().join("ldv.cap");
    let sent = frames(500);
    let mut w = CaptureWriter::new(std::fs::File::create(&cap).unwrap()).unwrap();
    for (k, f) in sent.iter().enumerate() {
        w.chunk(k as u64 * 10_000_000, &f.to_bytes()).unwrap();
    }
    w.finish().unwrap();
    // The capture reads back as written.
    let mut rd = CaptureReader::new(std::fs::File::open(&cap).unwrap()).unwrap();
    let mut n = 0;
    while let Some((t, b)) = rd.next_chunk().unwrap() {
        assert_eq!(t, n as u64 * 10_000_000);
        assert_eq!(b, &sent[n].to_bytes()[..]);
        n += 1;
    }
    assert_eq!(n, 500);
    let prefix = "ldvt_ldv_replay_".to_string();
    let me = node(&IpcSettings {
        node_name: "test-sub".into(),
        prefix: prefix.clone(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let sub = subscriber::<LdvSample>(&me, service::LDV).unwrap();
    let child = Command::new(EXE)
        .args(["run", "--replay", cap.to_str().unwrap(), "--speed", "20"])
        .env("LDVNAV_IPC_PREFIX", &prefix)
        .spawn()
        .unwrap();
    let got = collect_until(&sub, sent.len(), 30);
    let mut child = child;
    let st = child.wait().unwrap();
    assert!(st.success());
    check(&got, &sent);
}
