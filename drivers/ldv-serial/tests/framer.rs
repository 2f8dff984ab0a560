//! Serial framer: identity, resynchronisation after garbage, every corruption counted.
use ldv_serial::proto::{ascii, status, FRAME_LEN};
use ldv_serial::{Framer, LdvFrame};
use proptest::prelude::*;

fn frames(n: u16) -> Vec<LdvFrame> {
    (0..n)
        .map(|k| {
            LdvFrame::from_si(
                k,
                12.0 + 0.01 * f64::from(k),
                10_000 * u32::from(k),
                status::VALID,
            )
        })
        .collect()
}

fn feed(f: &mut Framer, bytes: &[u8]) -> Vec<LdvFrame> {
    bytes
        .iter()
        .filter_map(|&b| f.push(b))
        .map(|d| d.frame)
        .collect()
}

proptest! {
    #[test]
    fn round_trip_with_garbage_between_frames(speeds in prop::collection::vec(-50.0f64..50.0, 1..50), garbage in prop::collection::vec(prop::collection::vec(any::<u8>(), 0..40), 50)) {
        let sent: Vec<LdvFrame> = speeds.iter().enumerate().map(|(k, &v)| LdvFrame::from_si(k as u16, v, k as u32, status::VALID)).collect();
        let mut stream = Vec::new();
        for (k, f) in sent.iter().enumerate() {
            stream.extend_from_slice(&garbage[k]);
            stream.extend_from_slice(&f.to_bytes());
        }
        let mut fr = Framer::new();
        let got = feed(&mut fr, &stream);
        // Garbage may by chance contain a valid frame only with a matching CRC (1 in 65536
        // after sync and length); every sent frame must come through, in order.
        let mut it = got.iter();
        for s in &sent {
            prop_assert!(it.any(|g| g == s), "frame {:?} lost", s);
        }
        prop_assert_eq!(fr.stats.bytes, stream.len() as u64);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let mut fr = Framer::new();
        let _ = feed(&mut fr, &bytes);
        let _ = ascii::parse(&String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn corruption_is_counted_and_the_stream_recovers() {
    let fs = frames(10);
    let mut stream = Vec::new();
    for (k, f) in fs.iter().enumerate() {
        let mut b = f.to_bytes();
        match k {
            2 => b[7] ^= 0x10,                      // flipped bit: CRC error
            4 => stream.extend_from_slice(&b[..9]), // truncated frame before frame 4
            6 => continue,                          // lost frame: counter gap
            _ => {}
        }
        stream.extend_from_slice(&b);
        if k == 7 {
            stream.extend_from_slice(&b); // duplicated frame
        }
    }
    let mut fr = Framer::new();
    let got = feed(&mut fr, &stream);
    let counters: Vec<u16> = got.iter().map(|f| f.counter).collect();
    assert_eq!(counters, vec![0, 1, 3, 4, 5, 7, 8, 9]);
    let s = fr.stats;
    assert_eq!(s.crc_errors, 2, "{s:?}"); // the flipped frame, and the truncated one swallowing frame 4's start
    assert_eq!(s.duplicates, 1);
    assert_eq!(s.counter_gaps, 2, "frames 2 and 6");
    assert!(s.resyncs >= 2 && s.garbage_bytes >= 9);
    assert_eq!(s.frames, 8);
    let _ = FRAME_LEN;
}

#[test]
fn ascii_lines() {
    let f = LdvFrame::from_si(513, 12.34567, 0, status::VALID);
    let line = ascii::format(&f);
    assert!(line.starts_with("$LDV,513,12.34567,01*"));
    assert_eq!(ascii::parse(&line), Some(f));
    let bad = line.replace("12.34567", "12.34568");
    assert_eq!(
        ascii::parse(&bad),
        None,
        "checksum must catch a changed digit"
    );
    assert_eq!(ascii::parse("$LDV,1,2*00"), None);
}
