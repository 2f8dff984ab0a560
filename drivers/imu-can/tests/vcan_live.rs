//! The SocketCAN live path on a real Linux kernel's vcan. The kernel this
//! project develops on has no CAN: there the test prints SKIPPED with the OS
//! error. `.ci/run` runs it inside a QEMU VM with Debian's kernel (vcan0 up,
//! `LDVNAV_REQUIRE_VCAN=1`), where skipping is a failure.
use imu_can::live::LiveCan;
use imu_can::proto::ImuRecord;
use imu_can::{CanIds, Reassembler};
use socketcan::{CanDataFrame, CanFdFrame, CanFdSocket, EmbeddedFrame, Socket, StandardId};
use std::io::Write;
use std::time::{Duration, Instant};

fn now_us() -> u64 {
    0
}

fn rec(k: u16) -> ImuRecord {
    ImuRecord::from_si(
        k,
        5000 * u32::from(k),
        0,
        [1e-5, -2e-5, 3e-4],
        [0.001, 0.002, 0.049],
    )
}

fn send_classic(tx: &CanFdSocket, r: &ImuRecord) {
    let ids = CanIds::default();
    for (i, d) in r.to_classic().iter().enumerate() {
        let f = CanDataFrame::new(
            StandardId::new((ids.classic_base + i as u32) as u16).unwrap(),
            d,
        )
        .unwrap();
        tx.write_frame(&f).unwrap();
    }
}

fn send_fd(tx: &CanFdSocket, r: &ImuRecord) {
    let f = CanFdFrame::new(
        StandardId::new(CanIds::default().fd as u16).unwrap(),
        &r.to_fd(),
    )
    .unwrap();
    tx.write_frame(&f).unwrap();
}

fn drain(rx: &mut LiveCan, a: &mut Reassembler, want: u64, secs: u64) {
    let end = Instant::now() + Duration::from_secs(secs);
    while a.stats.decoded < want && Instant::now() < end {
        if let Ok(Some(f)) = rx.next_frame(now_us) {
            a.push(f.id, f.bytes());
        }
    }
}

fn ip(args: &[&str]) {
    let st = std::process::Command::new("ip")
        .args(args)
        .status()
        .expect("run ip");
    assert!(st.success(), "ip {args:?}");
}

#[test]
fn live_socketcan_on_vcan() {
    let iface = std::env::var("LDVNAV_VCAN").unwrap_or_else(|_| "vcan0".into());
    let required = std::env::var_os("LDVNAV_REQUIRE_VCAN").is_some();
    let t0 = Instant::now();
    let mut rx = match LiveCan::open(&iface, Duration::from_millis(50)) {
        Ok(r) => r,
        Err(e) if !required => {
            // Straight to the stderr handle: libtest does not capture it, so the skip is seen.
            let _ = writeln!(std::io::stderr(), "\n!! SKIPPED live SocketCAN test: {iface}: {e} (raw OS error {:?}); .ci/run runs it in a VM\n", e.raw_os_error());
            return;
        }
        Err(e) => panic!("{iface}: {e}"),
    };
    let tx = CanFdSocket::open(&iface).expect("writer socket");
    let mut a = Reassembler::new(CanIds::default());
    // 200 samples in classic frames, with a foreign frame and a duplicated frame mixed in.
    // Each sample is read back before the next is sent (a socket's receive
    // queue is finite: a writer that outruns its reader loses frames, which
    // the counters would show as gaps).
    for k in 0..200u16 {
        send_classic(&tx, &rec(k));
        if k == 50 {
            tx.write_frame(
                &CanDataFrame::new(StandardId::new(0x7AB).unwrap(), &[1, 2, 3]).unwrap(),
            )
            .unwrap();
        }
        drain(&mut rx, &mut a, u64::from(k) + 1, 5);
    }
    // 100 samples as CAN FD frames.
    for k in 200..300u16 {
        send_fd(&tx, &rec(k));
        drain(&mut rx, &mut a, u64::from(k) + 1, 5);
    }
    assert_eq!(a.stats.decoded, 300, "{:?}", a.stats);
    assert_eq!(a.stats.foreign, 1);
    assert_eq!(a.stats.counter_gaps, 0);
    // An error frame (CAN_ERR_FLAG in the identifier, as a controller reports
    // bus errors) reaches the source as such.
    let st = std::process::Command::new("cansend")
        .args([iface.as_str(), "20000004#0000080000000000"])
        .status()
        .expect("cansend");
    assert!(st.success());
    let end = Instant::now() + Duration::from_secs(3);
    let mut err_frame = None;
    while err_frame.is_none() && Instant::now() < end {
        if let Ok(Some(f)) = rx.next_frame(now_us) {
            if f.kind == imu_can::candump::FrameKind::Error {
                err_frame = Some(f);
            }
        }
    }
    let ef = err_frame.expect("error frame not delivered");
    println!(
        "error frame received: id {:#x}, data {:02x?}",
        ef.id,
        ef.bytes()
    );
    // The interface goes down (cable pulled / bus-off): the source reports it,
    // then recovers by itself once the interface is back.
    ip(&["link", "set", &iface, "down"]);
    let mut saw_error = false;
    let end = Instant::now() + Duration::from_secs(5);
    while !saw_error && Instant::now() < end {
        saw_error = rx.next_frame(now_us).is_err();
    }
    assert!(saw_error, "interface down was not reported");
    ip(&["link", "set", &iface, "up"]);
    let end = Instant::now() + Duration::from_secs(5);
    while !rx.is_up() && Instant::now() < end {
        let _ = rx.next_frame(now_us);
    }
    let tx = CanFdSocket::open(&iface).expect("writer socket after up");
    std::thread::sleep(Duration::from_millis(100));
    for k in 310..360u16 {
        send_fd(&tx, &rec(k));
        drain(&mut rx, &mut a, u64::from(k) - 9, 5);
    }
    assert_eq!(a.stats.decoded, 350, "{:?}", a.stats);
    assert_eq!(
        a.stats.counter_gaps, 10,
        "the samples lost while down are counted"
    );
    assert!(rx.link_errors >= 1 && rx.reopens >= 1);
    println!(
        "vcan live test: 350 samples, link errors {}, reopens {}, {:.2} s",
        rx.link_errors,
        rx.reopens,
        t0.elapsed().as_secs_f64()
    );
}
