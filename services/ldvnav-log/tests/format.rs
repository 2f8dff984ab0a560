//! Log format: round trip, a file cut off anywhere reads up to the last whole
//! record, a flipped byte costs exactly one record.
use ldvnav_log::{read_log, Header, LogWriter, Record};
use ldvnav_types::{ImuSample, LdvSample, SCHEMA_VERSION};
use proptest::prelude::*;

fn header() -> Header {
    Header {
        schema_version: SCHEMA_VERSION,
        config: "prefix = \"iox2_\"".into(),
        start_mono_ns: 123,
        start_unix_ns: 1_700_000_000_000_000_000,
    }
}

fn records(n: u64) -> Vec<Record> {
    (0..n)
        .map(|k| {
            if k % 3 == 0 {
                Record::Ldv(LdvSample {
                    schema: 1,
                    flags: 1,
                    seq: k,
                    t_ns: k * 10,
                    device_t_us: k,
                    device_counter: k as u32,
                    device_status: 1,
                    speed_mps: 12.5 + k as f64,
                })
            } else {
                Record::Imu(ImuSample {
                    schema: 1,
                    flags: 1,
                    seq: k,
                    t_ns: k * 5,
                    device_t_us: k,
                    device_counter: k as u32,
                    reserved: 0,
                    dt_s: 0.005,
                    d_theta_rad: [1e-5, -2e-6, k as f64 * 1e-7],
                    d_v_mps: [0.01, 0.0, 0.049],
                })
            }
        })
        .collect()
}

fn file(n: u64) -> (Vec<u8>, Vec<usize>) {
    let mut w = LogWriter::new(Vec::new(), &header()).unwrap();
    let mut ends = vec![w.get_mut().len()];
    for r in records(n) {
        w.append(&r).unwrap();
        ends.push(w.get_mut().len());
    }
    (w.get_mut().clone(), ends)
}

#[test]
fn round_trip() {
    let (bytes, _) = file(300);
    let log = read_log(&bytes[..]).unwrap();
    assert_eq!(log.header, header());
    assert_eq!(log.records, records(300));
    assert!(!log.truncated && log.corrupt == 0);
}

proptest! {
    #[test]
    fn cut_anywhere_reads_every_whole_record(cut in 0usize..20_000) {
        let (bytes, ends) = file(200);
        let cut = cut.min(bytes.len());
        if cut < ends[0] {
            prop_assert!(read_log(&bytes[..cut]).is_err(), "no header: not a readable log");
        } else {
            let log = read_log(&bytes[..cut]).unwrap();
            let whole = ends.iter().skip(1).filter(|&&e| e <= cut).count();
            prop_assert_eq!(log.records.len(), whole);
            prop_assert_eq!(&log.records[..], &records(200)[..whole]);
            prop_assert_eq!(log.truncated, !ends.contains(&cut));
        }
    }

    #[test]
    fn a_flipped_payload_byte_costs_one_record(k in 1usize..200, off in 8usize..20, bit in 0u8..8) {
        let (mut bytes, ends) = file(200);
        let pos = ends[k - 1] + off;
        prop_assume!(pos < ends[k]);
        bytes[pos] ^= 1 << bit;
        let log = read_log(&bytes[..]).unwrap();
        prop_assert_eq!(log.corrupt, 1);
        prop_assert_eq!(log.records.len(), 199);
        prop_assert!(!log.truncated);
    }
}
