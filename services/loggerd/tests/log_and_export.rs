//! The logger's files rotate by size, each is a whole log, a file cut off by
//! a crash is read up to its last whole record, and the exports are readable
//! by standard tools: CSV with one column per field, MCAP read back with the
//! `mcap` crate's reader (the reference implementation Foxglove's is built on).
use ldvnav_log::{read_log, Record};
use ldvnav_types::{ImuSample, NavStateMsg, SCHEMA_VERSION};
use loggerd::export::{to_csv, to_mcap};
use loggerd::{RotateConfig, RotatingLog};
use std::time::Duration;

fn imu(k: u64) -> Record {
    Record::Imu(ImuSample {
        schema: SCHEMA_VERSION,
        flags: 1,
        seq: k,
        t_ns: 1_000_000_000 + k * 5_000_000,
        device_t_us: k * 5000,
        device_counter: k as u32,
        reserved: 0,
        dt_s: 0.005,
        d_theta_rad: [1e-6 * k as f64, 0.0, -1e-7],
        d_v_mps: [0.0, 0.049, 0.0],
    })
}

fn nav(k: u64) -> Record {
    Record::Nav(NavStateMsg {
        seq: k,
        t_ns: 1_000_000_000 + k * 5_000_000,
        lat_rad: 0.49,
        sigma_pos_m: [f64::NAN, 1.0, 2.0],
        ..Default::default()
    })
}

#[test]
fn rotation_crash_cut_and_exports() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = RotatingLog::new(
        RotateConfig {
            dir: dir.path().join("log"),
            fsync_period: Duration::from_millis(0),
            max_bytes: 20_000,
            max_age: Duration::from_secs(3600),
            config_text: "test".into(),
        },
        1_000_000_000,
    )
    .unwrap();
    let mut written = Vec::new();
    for k in 0..1000 {
        for r in [imu(k), nav(k)] {
            log.append(&r).unwrap();
            written.push(r);
        }
        if k == 500 {
            let r = Record::Lost {
                service: 0,
                count: 3,
            };
            log.append(&r).unwrap();
            written.push(r);
        }
        log.maintain(1_000_000_000).unwrap();
    }
    log.sync().unwrap();
    let files = log.files.clone();
    assert!(files.len() > 3, "rotation by size: {} files", files.len());
    let mut back = Vec::new();
    for f in &files {
        let l = read_log(std::fs::File::open(f).unwrap()).unwrap();
        assert!(!l.truncated && l.corrupt == 0);
        assert_eq!(l.header.config, "test");
        back.extend(l.records);
    }
    // Debug text: NaN compares equal to NaN here.
    assert_eq!(format!("{back:?}"), format!("{written:?}"));

    // A crash mid-record: the last file is cut 5 bytes short.
    let last = files.last().unwrap();
    let whole = read_log(std::fs::File::open(last).unwrap())
        .unwrap()
        .records
        .len();
    let len = std::fs::metadata(last).unwrap().len();
    std::fs::OpenOptions::new()
        .write(true)
        .open(last)
        .unwrap()
        .set_len(len - 5)
        .unwrap();
    let cut = read_log(std::fs::File::open(last).unwrap()).unwrap();
    assert!(cut.truncated);
    assert_eq!(cut.records.len(), whole - 1);

    let header = read_log(std::fs::File::open(&files[0]).unwrap())
        .unwrap()
        .header;
    let csv = dir.path().join("csv");
    let n = to_csv(&back, &csv).unwrap();
    assert_eq!((n[0], n[4]), (1000, 1000));
    let text = std::fs::read_to_string(csv.join("imu.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(
        head.contains(&"d_theta_rad_0") && head.contains(&"t_ns"),
        "{head:?}"
    );
    assert_eq!(lines.count(), 1000);
    assert!(std::fs::read_to_string(csv.join("nav.csv"))
        .unwrap()
        .lines()
        .nth(1)
        .unwrap()
        .contains("NaN"));
    assert_eq!(
        std::fs::read_to_string(csv.join("lost.csv")).unwrap(),
        "service,count\nimu,3\n"
    );

    let mcap_path = dir.path().join("log.mcap");
    let m = to_mcap(&back, &header, &mcap_path, 0.0).unwrap();
    assert_eq!(m.services.iter().sum::<u64>(), 2000);
    assert_eq!(m.views, [0; ldvnav_views::N_CHANNELS], "none asked for");
    let bytes = std::fs::read(&mcap_path).unwrap();
    let mut per_topic = std::collections::BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        assert_eq!(msg.channel.message_encoding, "json");
        let v: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
        assert!(v.get("seq").is_some());
        assert!(msg.log_time >= header.start_unix_ns);
        *per_topic.entry(msg.channel.topic.clone()).or_insert(0) += 1;
    }
    assert_eq!(per_topic.get("/ldvnav/imu"), Some(&1000));
    assert_eq!(per_topic.get("/ldvnav/nav"), Some(&1000));
}

#[test]
fn a_restart_within_the_same_second_never_truncates_a_log() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let cfg = RotateConfig {
        dir: dir.path().join("log"),
        fsync_period: Duration::from_millis(0),
        max_bytes: 1 << 20,
        max_age: Duration::from_secs(3600),
        config_text: "test".into(),
    };
    let mut a = RotatingLog::new(cfg.clone(), 1).unwrap();
    for k in 0..10 {
        a.append(&imu(k)).unwrap();
    }
    a.sync().unwrap();
    // A second logger (the first crashed) starting at once.
    let b = RotatingLog::new(cfg, 2).unwrap();
    assert_ne!(a.files[0], b.files[0]);
    let first = read_log(std::fs::File::open(&a.files[0]).unwrap()).unwrap();
    assert_eq!(first.records.len(), 10);
    // Not readable by others, writable by the logger only.
    let mode = std::fs::metadata(&b.files[0]).unwrap().permissions().mode();
    assert_eq!(mode & 0o777 & !0o640, 0, "mode {mode:o}");
}
