//! A driver whose port is never idle (every read returns a frame, as a live
//! LDV's does) stops soon after SIGTERM: the shell checks for signals by the
//! clock while busy (`driver_common::SIGNAL_CHECK_NS`), not only every 1024
//! inputs (10 s of a 100 Hz LDV). Its own test binary: signals are
//! process-wide.
use driver_common::{Event, Shell, Source, SIGNAL_CHECK_NS, STATUS_CHECK_POLLS};
use ldv_serial::proto::{status, FRAME_LEN};
use ldv_serial::{LdvCodec, LdvFrame};
use ldvnav_ipc::{monotonic_ns, service_node, IpcSettings};
use nix::sys::signal::{kill, Signal};
use nix::unistd::Pid;
use std::time::{Duration, Instant};

/// A live port that always has the next frame after `period`.
struct BusyPort {
    period: Duration,
    k: u16,
    frame: [u8; FRAME_LEN],
}

impl Source for BusyPort {
    type Item = [u8];
    fn poll(&mut self) -> Event {
        std::thread::sleep(self.period);
        self.k = self.k.wrapping_add(1);
        let t_us = 10_000 * u32::from(self.k);
        self.frame = LdvFrame::from_si(self.k, 12.5, t_us, status::VALID).to_bytes();
        Event::Ready {
            rx_ns: Some(monotonic_ns()),
        }
    }
    fn current(&self) -> &[u8] {
        &self.frame
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
}

#[test]
fn a_busy_driver_stops_soon_after_sigterm() {
    let n = service_node(&IpcSettings {
        node_name: "busy-sigterm".into(),
        prefix: format!("ldvt_busy_sigterm_{}_", std::process::id()),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let period = Duration::from_millis(2);
    let mut port = BusyPort {
        period,
        k: 0,
        frame: [0; FRAME_LEN],
    };
    let mut shell = Shell::open(&n, LdvCodec::new()).unwrap();
    let sent = std::thread::spawn(|| {
        std::thread::sleep(Duration::from_millis(300));
        kill(Pid::this(), Signal::SIGTERM).unwrap();
        Instant::now()
    });
    shell.run(&n, &mut port).unwrap();
    let stopped = Instant::now();
    let sent = sent.join().unwrap();
    let took = stopped.saturating_duration_since(sent);
    // Expected: SIGNAL_CHECK_NS plus a status check's inputs (about 85 ms
    // here); required: a second, a margin for a loaded machine. A check
    // every 1024 inputs alone stopped 1.8 s after it here (5.0 s with 5 ms
    // reads).
    let expected = Duration::from_nanos(SIGNAL_CHECK_NS) + period * (STATUS_CHECK_POLLS as u32 + 1);
    println!(
        "stopped {:.0} ms after SIGTERM ({} samples), expected at most {:.0} ms",
        took.as_secs_f64() * 1e3,
        shell.published(),
        expected.as_secs_f64() * 1e3
    );
    assert!(took < Duration::from_secs(1), "took {took:?}");
    assert!(shell.published() > 10);
}
