//! The driver's real shell (`driver_common::Shell`) around the IMU codec,
//! fed from memory: what it publishes (sequence numbers, reception times,
//! flags, the unwrapped device clock), what its status counts (CRC errors,
//! error frames, gaps) and when (once a second, or forced), and how the
//! recording's end stops it.
use driver_common::{Codec, Counts, Scripted, Shell, Step, STATUS_PERIOD_NS};
use imu_can::candump::{FrameKind, RxFrame};
use imu_can::proto::status::SENSOR_FAULT;
use imu_can::{CanIds, ImuCodec, ImuRecord};
use ldvnav_ipc::{node, EventSubscriber, IpcSettings};
use ldvnav_types::{driver_kind, imu_flags, DriverStatus, ImuSample};
use std::sync::atomic::{AtomicU64, Ordering};

static NOW_NS: AtomicU64 = AtomicU64::new(1_000_000_000);

fn now() -> u64 {
    NOW_NS.load(Ordering::Relaxed)
}

fn frames(rec: &ImuRecord, t_us: u64) -> Vec<(RxFrame, Option<u64>)> {
    RxFrame::classic(rec, &CanIds::default(), t_us)
        .map(|f| (f, None))
        .to_vec()
}

#[test]
fn the_shell_publishes_counts_and_reports_what_the_codec_decodes() {
    let s = IpcSettings {
        node_name: "imu-shell-test".into(),
        prefix: "ldvt_imu_shell_".into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let n = node(&s).unwrap();
    let samples = EventSubscriber::<ImuSample>::open_polling(&n).unwrap();
    let statuses = EventSubscriber::<DriverStatus>::open_polling(&n).unwrap();
    let codec = ImuCodec::new(CanIds::default(), 0.005);
    let mut shell = Shell::open(&n, codec).unwrap().with_clock(now);

    let inc = ([1e-5, -2e-5, 3e-5], [1e-3, 0.0, -9.8e-3 * 5.0]);
    let mut script = Vec::new();
    // 0: a good sample, from a recording (stamped by the shell's clock).
    script.extend(frames(
        &ImuRecord::from_si(0, u32::MAX - 4000, 0, inc.0, inc.1),
        0,
    ));
    // An error frame and a remote frame: no sample, one link error.
    let mut err = RxFrame::data(0, 0x20, &[0; 8]);
    err.kind = FrameKind::Error;
    script.push((err, None));
    let mut remote = RxFrame::data(0, 0x100, &[]);
    remote.kind = FrameKind::Remote;
    script.push((remote, None));
    // A corrupted sample: one CRC error, nothing published.
    let mut bad = frames(&ImuRecord::from_si(1, 1000, 0, inc.0, inc.1), 0);
    bad[2].0.data[3] ^= 0x40;
    script.extend(bad);
    // 1: after a gap (counter 1 lost), with the sensor's fault bit, on a
    // live interface (reception time given), its 32-bit clock wrapped.
    let live = ImuRecord::from_si(2, 6000, SENSOR_FAULT, inc.0, inc.1);
    script.extend(
        frames(&live, 0)
            .into_iter()
            .map(|(f, _)| (f, Some(7_000_000_123))),
    );
    let mut src = Scripted::<RxFrame>::new(script);

    let mut steps = 0;
    while shell.step(&mut src).unwrap() == Step::Busy {
        steps += 1;
    }
    assert_eq!(
        steps, 17,
        "every input is one step, then the recording's end"
    );

    let got: Vec<ImuSample> = std::iter::from_fn(|| samples.receive().unwrap()).collect();
    assert_eq!(got.len(), 2);
    assert_eq!(shell.published(), 2);
    let (a, b) = (got[0], got[1]);
    assert_eq!((a.seq, b.seq), (0, 1), "the shell numbers the samples");
    assert_eq!(
        a.t_ns, 1_000_000_000,
        "a replayed sample is stamped by the shell"
    );
    assert_eq!(
        b.t_ns, 7_000_000_123,
        "a live sample keeps its reception time"
    );
    assert_eq!(a.flags, imu_flags::VALID);
    assert_eq!(
        b.flags,
        imu_flags::VALID | imu_flags::AFTER_GAP | imu_flags::DEVICE_FAULT
    );
    assert_eq!(a.device_t_us, u64::from(u32::MAX - 4000));
    assert_eq!(
        b.device_t_us,
        (1u64 << 32) + 6000,
        "the device clock unwrapped"
    );
    assert_eq!((a.device_counter, b.device_counter), (0, 2));
    assert_eq!(a.dt_s, 0.005);
    for k in 0..3 {
        assert!((a.d_theta_rad[k] - inc.0[k]).abs() < 1e-9);
        assert!((a.d_v_mps[k] - inc.1[k]).abs() < 1e-7);
    }

    let c = shell.codec().counts();
    assert_eq!(
        c,
        Counts {
            received: 15, // data frames: the error and remote frames are not the protocol's
            crc_errors: 1,
            malformed: c.malformed,
            resyncs: c.resyncs,
            counter_gaps: 1,
            duplicates: 0,
            link_errors: 1,
        }
    );

    // Status: the first report goes out, then one per period unless forced.
    assert!(shell.report(true, 2, false).unwrap());
    NOW_NS.fetch_add(STATUS_PERIOD_NS / 2, Ordering::Relaxed);
    assert!(!shell.report(true, 2, false).unwrap(), "within the period");
    assert!(shell.report(false, 2, true).unwrap(), "forced");
    NOW_NS.fetch_add(STATUS_PERIOD_NS, Ordering::Relaxed);
    assert!(shell.report(true, 3, false).unwrap(), "a period later");
    let st: Vec<DriverStatus> = std::iter::from_fn(|| statuses.receive().unwrap()).collect();
    assert_eq!(st.len(), 3);
    assert_eq!(st.iter().map(|s| s.seq).collect::<Vec<_>>(), [0, 1, 2]);
    assert_eq!(st.iter().map(|s| s.link_up).collect::<Vec<_>>(), [1, 0, 1]);
    let last = st[2];
    assert_eq!(last.driver, driver_kind::IMU_CAN);
    assert_eq!(last.published, 2);
    assert_eq!(last.received, 15);
    assert_eq!(last.crc_errors, 1);
    assert_eq!(last.counter_gaps, 1);
    assert_eq!(
        last.link_errors,
        3 + 1,
        "the source's plus the error frames"
    );
    assert_eq!(last.t_ns, now());

    // The exit line names what was counted.
    let line = shell.summary(&src);
    assert!(
        line.contains("15 frames") && line.contains("1 CRC errors"),
        "{line}"
    );
    assert!(line.contains("1 error frames"), "{line}");
}
