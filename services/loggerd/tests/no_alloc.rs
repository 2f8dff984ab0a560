//! The logger's hot path allocates nothing per record after start-up:
//! framing (postcard into a reused buffer, CRC), the buffered write and the
//! periodic flush + fdatasync. (Rotation opens a file and allocates its
//! name, once per file, not per record.) A counting global allocator sees
//! every allocation of this thread.
use ldvnav_log::Record;
use ldvnav_types::{NavStateMsg, SCHEMA_VERSION};
use loggerd::{RotateConfig, RotatingLog};
use std::time::Duration;

#[global_allocator]
static GLOBAL: count_alloc::Counting = count_alloc::Counting;

#[test]
fn append_and_sync_allocate_nothing_per_record() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = RotatingLog::new(
        RotateConfig {
            dir: dir.path().join("log"),
            fsync_period: Duration::from_millis(5),
            max_bytes: 1 << 30,
            max_age: Duration::from_secs(3600),
            config_text: "no_alloc".into(),
        },
        1,
    )
    .unwrap();
    let rec = |k: u64| {
        Record::Nav(NavStateMsg {
            schema: SCHEMA_VERSION,
            seq: k,
            t_ns: k * 5_000_000,
            lat_rad: 0.49 + k as f64 * 1e-9,
            ..Default::default()
        })
    };
    // Warm-up: the framing buffer reaches its size.
    for k in 0..100 {
        log.append(&rec(k)).unwrap();
    }
    log.maintain(2).unwrap();
    let before = count_alloc::allocations();
    for k in 100..50_100 {
        log.append(&rec(k)).unwrap();
        if k % 100 == 0 {
            log.maintain(k).unwrap(); // flushes and fdatasyncs every 5 ms
        }
    }
    let n = count_alloc::allocations() - before;
    println!("50 000 records appended with periodic fdatasync: {n} allocations");
    assert_eq!(n, 0);
    assert_eq!(log.files.len(), 1, "no rotation in the measured part");
}
