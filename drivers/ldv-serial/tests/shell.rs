//! The driver's real shell (`driver_common::Shell`) around the LDV codec,
//! fed from memory: frames split across chunks, garbage and a corrupted
//! frame, what is published and counted; and a live source recorded into a
//! capture (`Recording`) whose replay through the shell publishes the same
//! readings.
use driver_common::{Codec, Scripted, Shell, Step};
use ldv_serial::capture::{CaptureReader, CaptureWriter};
use ldv_serial::proto::status;
use ldv_serial::source::{CaptureReplay, Recording};
use ldv_serial::{LdvCodec, LdvFrame};
use ldvnav_ipc::{node, EventSubscriber, IpcSettings};
use ldvnav_types::{ldv_flags, DriverStatus, LdvSample};

fn stream() -> (Vec<LdvFrame>, Vec<u8>) {
    let frames: Vec<LdvFrame> = (0..40u16)
        .filter(|&k| k != 20) // one frame lost on the line
        .map(|k| {
            let st = if k == 30 {
                status::LOW_SIGNAL
            } else {
                status::VALID
            };
            LdvFrame::from_si(k, 12.5 + f64::from(k) * 0.01, 10_000 * u32::from(k), st)
        })
        .collect();
    let mut bytes = vec![0x00, 0xA5, 0x13]; // garbage before the first frame
    for (i, f) in frames.iter().enumerate() {
        let b = f.to_bytes();
        if i == 10 {
            let mut bad = b;
            bad[7] ^= 0x01; // a corrupted copy first: dropped, counted
            bytes.extend_from_slice(&bad);
        }
        bytes.extend_from_slice(&b);
    }
    (frames, bytes)
}

fn settings(name: &str) -> IpcSettings {
    IpcSettings {
        node_name: name.into(),
        prefix: format!("ldvt_{name}_"),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    }
}

fn drain(sub: &EventSubscriber<LdvSample>) -> Vec<LdvSample> {
    std::iter::from_fn(|| sub.receive().unwrap()).collect()
}

#[test]
fn the_shell_frames_chunks_publishes_and_records() {
    let n = node(&settings("ldv-shell-test")).unwrap();
    let sub = EventSubscriber::<LdvSample>::open_polling(&n).unwrap();
    let stat = EventSubscriber::<DriverStatus>::open_polling(&n).unwrap();
    let (frames, bytes) = stream();
    // Chunks of 7 bytes (frames split across reads), from a "live" port.
    let chunks: Vec<(Vec<u8>, Option<u64>)> = bytes
        .chunks(7)
        .enumerate()
        .map(|(i, c)| (c.to_vec(), Some(1_000_000 * (i as u64 + 1))))
        .collect();
    let nchunks = chunks.len();
    let live = Scripted::<[u8]>::new(chunks);
    let mut rec = Recording::new(live, CaptureWriter::new(Vec::new()).unwrap());
    let mut shell = Shell::open(&n, LdvCodec::new()).unwrap();
    let mut steps = 0;
    while shell.step(&mut rec).unwrap() == Step::Busy {
        steps += 1;
    }
    assert_eq!(steps, nchunks);
    let got = drain(&sub);
    assert_eq!(
        got.len(),
        frames.len(),
        "every good frame, the corrupted one not"
    );
    for (k, (s, f)) in got.iter().zip(&frames).enumerate() {
        assert_eq!(s.seq, k as u64);
        assert_eq!(s.device_counter, u32::from(f.counter));
        assert_eq!(s.speed_mps, f.speed_mps());
        assert_eq!(s.device_t_us, u64::from(f.device_t_us));
        let want_valid = f.status & status::VALID != 0;
        assert_eq!(s.flags & ldv_flags::VALID != 0, want_valid, "frame {k}");
        assert_eq!(s.flags & ldv_flags::LOW_SIGNAL != 0, f.counter == 30);
        assert_eq!(s.flags & ldv_flags::AFTER_GAP != 0, f.counter == 21);
        // Stamped with the reception time of the chunk that completed it.
        let end = 3 + 17 * (k + 1) + if k >= 10 { 17 } else { 0 };
        assert_eq!(s.t_ns, 1_000_000 * end.div_ceil(7) as u64, "frame {k}");
    }
    let c = shell.codec().counts();
    assert_eq!(c.received, bytes.len() as u64);
    assert_eq!(c.crc_errors, 1);
    assert_eq!(c.counter_gaps, 1);
    assert!(c.malformed >= 3, "the garbage bytes are counted");
    assert!(shell.report(true, 0, true).unwrap());
    let st = stat.receive().unwrap().expect("a status");
    assert_eq!(
        (st.published, st.received, st.crc_errors),
        (39, c.received, 1)
    );

    // The recorded capture replays through a fresh shell to the same readings.
    let capture = rec.finish().unwrap();
    let rd = CaptureReader::new(std::io::Cursor::new(capture)).unwrap();
    let mut replay = CaptureReplay::new(rd, 0.0, None);
    let n2 = node(&settings("ldv-shell-replay")).unwrap();
    let sub2 = EventSubscriber::<LdvSample>::open_polling(&n2).unwrap();
    let mut shell2 = Shell::open(&n2, LdvCodec::new()).unwrap();
    loop {
        match shell2.step(&mut replay).unwrap() {
            Step::Busy => {}
            Step::Wait(_) => panic!("a replay at speed 0 never waits"),
            Step::End => break,
        }
    }
    let again = drain(&sub2);
    assert_eq!(again.len(), got.len());
    for (a, b) in got.iter().zip(&again) {
        assert_eq!(
            (a.seq, a.device_t_us, a.speed_mps, a.flags),
            (b.seq, b.device_t_us, b.speed_mps, b.flags)
        );
    }
    assert!(!replay.truncated());
    assert_eq!(shell2.codec().counts(), shell.codec().counts());
}
