//! CAN codec: encode-then-decode identity, every corruption counted and survived.
use imu_can::proto::{j1939, ImuRecord, CLASSIC_FRAMES};
use imu_can::{CanIds, Reassembler};
use proptest::prelude::*;

fn rec(counter: u16) -> ImuRecord {
    ImuRecord::from_si(
        counter,
        1_000 * u32::from(counter),
        0,
        [1.2e-4, -3.4e-6, 7.7e-3],
        [0.049, -1e-4, 0.0491],
    )
}

fn send(r: &mut Reassembler, rec: &ImuRecord) -> Vec<imu_can::Decoded> {
    let ids = CanIds::default();
    rec.to_classic()
        .iter()
        .enumerate()
        .filter_map(|(k, f)| r.push(ids.classic_base + k as u32, f))
        .collect()
}

proptest! {
    #[test]
    fn classic_and_fd_round_trip(counter: u16, t: u32, st: u16, th in prop::array::uniform3(-0.2f64..0.2), dv in prop::array::uniform3(-20.0f64..20.0)) {
        let r = ImuRecord::from_si(counter, t, st, th, dv);
        let mut a = Reassembler::new(CanIds::default());
        let got = send(&mut a, &r);
        prop_assert_eq!(got.len(), 1);
        prop_assert_eq!(got[0].rec, r);
        // Quantisation: half an LSB.
        for i in 0..3 {
            prop_assert!((got[0].rec.d_theta_rad()[i] - th[i]).abs() <= 0.5e-10 + 1e-18);
            prop_assert!((got[0].rec.d_v_mps()[i] - dv[i]).abs() <= 0.5e-8 + 1e-15);
        }
        let mut b = Reassembler::new(CanIds::default());
        let fd = b.push(CanIds::default().fd, &r.to_fd()).unwrap();
        prop_assert_eq!(fd.rec, r);
    }

    #[test]
    fn random_frames_never_panic(frames in prop::collection::vec((0x0f0u32..0x120, prop::collection::vec(any::<u8>(), 0..64)), 0..200)) {
        let mut a = Reassembler::new(CanIds::default());
        for (id, d) in &frames {
            let _ = a.push(*id, d);
        }
        prop_assert_eq!(a.stats.frames, frames.len() as u64);
    }

    #[test]
    fn any_single_bit_flip_is_caught(counter: u16, bit in 0usize..(CLASSIC_FRAMES * 64)) {
        let r = rec(counter);
        let mut frames = r.to_classic();
        let (k, b) = (bit / 64, bit % 64);
        frames[k][b / 8] ^= 1 << (b % 8);
        let ids = CanIds::default();
        let mut a = Reassembler::new(ids);
        let got: Vec<_> = frames.iter().enumerate().filter_map(|(i, f)| a.push(ids.classic_base + i as u32, f)).collect();
        // Either detected (CRC, mismatched counter byte -> incomplete/malformed) or, for the
        // padding bytes of the last frame (not covered by the CRC), decoded unchanged.
        if let Some(d) = got.first() {
            prop_assert_eq!(d.rec, r);
        } else {
            let s = a.stats;
            prop_assert!(s.crc_errors + s.incomplete + s.malformed >= 1, "{:?}", s);
        }
    }
}

#[test]
fn losses_duplicates_and_garbage_are_counted() {
    let ids = CanIds::default();
    let mut a = Reassembler::new(ids);
    // Sample 1 complete.
    assert_eq!(send(&mut a, &rec(1)).len(), 1);
    // Sample 2 loses its frame 3: incomplete when sample 3 starts.
    let f2 = rec(2).to_classic();
    for (k, f) in f2.iter().enumerate() {
        if k != 3 {
            assert!(a.push(ids.classic_base + k as u32, f).is_none());
        }
    }
    let d3 = send(&mut a, &rec(3));
    assert_eq!(d3.len(), 1);
    assert!(d3[0].after_gap, "sample 2 is missing");
    assert_eq!(a.stats.incomplete, 1);
    assert_eq!(a.stats.counter_gaps, 1);
    // Garbage between frames: foreign identifiers and wrong lengths.
    assert!(a.push(0x7ff, &[1, 2, 3]).is_none());
    assert!(a.push(ids.classic_base, &[4, 5]).is_none());
    assert_eq!(a.stats.foreign, 1);
    assert_eq!(a.stats.malformed, 1);
    // A duplicated frame within a sample, then the whole sample again.
    let f4 = rec(4).to_classic();
    a.push(ids.classic_base, &f4[0]);
    a.push(ids.classic_base, &f4[0]);
    for (k, f) in f4.iter().enumerate().skip(1) {
        a.push(ids.classic_base + k as u32, f);
    }
    assert_eq!(
        send(&mut a, &rec(4)).len(),
        0,
        "a repeated sample is dropped"
    );
    assert_eq!(a.stats.duplicates, 2);
    // Counter jump of 10 samples.
    let d = send(&mut a, &rec(15));
    assert!(d[0].after_gap);
    assert_eq!(a.stats.counter_gaps, 1 + 10);
    // Truncated FD frame and a corrupted FD frame.
    let mut fd = rec(16).to_fd();
    assert!(a.push(ids.fd, &fd[..20]).is_none());
    fd[5] ^= 0x40;
    assert!(a.push(ids.fd, &fd).is_none());
    assert_eq!(a.stats.crc_errors, 1);
    assert_eq!(a.stats.decoded, 4);
}

#[test]
fn j1939_decoding() {
    // Priority 6, PGN 61482 = 0xF02A, source 0x80: 0x18F02A80.
    assert_eq!(j1939::pgn(0x18F0_2A80), j1939::PGN_ANGULAR_RATE);
    assert_eq!(j1939::pgn(0x0CF0_2D17), j1939::PGN_ACCELERATION);
    // 250 deg/s offset: raw 32000 = 0 deg/s; raw 32128 = +1 deg/s.
    let d = [0x00, 0x7D, 0x80, 0x7D, 0xFF, 0xFF, 0, 0];
    assert!(j1939::angular_rate(&d).is_none(), "0xFFFF is not available");
    let d = [0x00, 0x7D, 0x80, 0x7D, 0x00, 0x7D, 0, 0];
    let w = j1939::angular_rate(&d).unwrap();
    assert!(w[0].abs() < 1e-12 && (w[1] - 1f64.to_radians()).abs() < 1e-12);
    // Acceleration: raw 32000 = 0 m/s^2, +1 = 0.01 m/s^2.
    let a = j1939::acceleration(&[0x00, 0x7D, 0x01, 0x7D, 0xD5, 0x7D, 0, 0]).unwrap();
    assert!(a[0].abs() < 1e-9 && (a[1] - 0.01).abs() < 1e-9 && (a[2] - 2.13).abs() < 1e-9);
}
