//! The logger's hot path allocates nothing per record after start-up:
//! framing (postcard into a reused buffer, CRC), the buffered write and the
//! periodic flush + fdatasync. (Rotation opens a file and allocates its
//! name, once per file, not per record.) A counting global allocator sees
//! every allocation of this thread. The writer thread ([`loggerd::writer`])
//! runs the first test's path; the second is the receiving loop's side.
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

#[test]
fn handing_records_to_the_writer_thread_allocates_nothing_per_record() {
    // The receiving loop's side of `loggerd::writer`: a send into the
    // channel of loggerd's size, never full here. The writer thread's side
    // is the test above. A send into a full channel (the disk stalled for
    // seconds) waits in crossbeam's parking, which is not measured: its
    // first wait on a thread allocates twice (its context and waker entry),
    // and with a 16-record channel, waiting on nearly every send, 2
    // allocations were seen in 1 of 4 runs of 50 000 records even after
    // that. A wait for the disk, not the hot path.
    let dir = tempfile::tempdir().unwrap();
    let log = RotatingLog::new(
        RotateConfig {
            dir: dir.path().join("log"),
            fsync_period: Duration::from_millis(5),
            max_bytes: 1 << 30,
            max_age: Duration::from_secs(3600),
            config_text: "no_alloc writer".into(),
        },
        1,
    )
    .unwrap();
    let mut w = loggerd::writer::LogThread::spawn(log, loggerd::writer::QUEUE_RECORDS).unwrap();
    let rec = |k: u64| {
        Record::Nav(NavStateMsg {
            schema: SCHEMA_VERSION,
            seq: k,
            ..Default::default()
        })
    };
    for k in 0..1000 {
        w.append(rec(k)).unwrap(); // warm-up
    }
    w.maintain(2).unwrap();
    // Let the writer empty the channel, so that the 30 000 records below
    // (fewer than its 32 768 slots) never find it full.
    let t0 = std::time::Instant::now();
    while w.queued() > 0 {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "the writer is stuck"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    const { assert!(30_000 < loggerd::writer::QUEUE_RECORDS) };
    let before = count_alloc::allocations();
    for k in 1000..31_000 {
        w.append(rec(k)).unwrap();
        if k % 100 == 0 {
            w.maintain(k).unwrap();
        }
    }
    let n = count_alloc::allocations() - before;
    let log = w.finish().unwrap();
    println!("30 000 records handed to the writer thread: {n} allocations");
    assert_eq!(n, 0);
    assert_eq!(log.records, 31_000);
}
