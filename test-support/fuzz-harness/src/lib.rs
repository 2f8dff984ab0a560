//! Fuzz target bodies: every parser of input from outside the process (CAN
//! frames, serial bytes, candump logs, serial captures, CSV files, the
//! fusiond TOML, the logger's files), driven with arbitrary bytes. Each
//! must never panic, and each checks the invariants its callers rely on:
//! counters that add up, and nothing non-finite ever handed on (a NaN must
//! never reach the filter). `fuzz/fuzz_targets/*.rs` call these; the test in
//! `tests/corpus.rs` runs them over `fuzz/corpus/` and `fuzz/regressions/`.
#![forbid(unsafe_code)]
use std::path::Path;

/// A target body: takes the input, returns how many items (samples, rows,
/// records) it accepted.
pub type Target = fn(&[u8]) -> usize;

/// The targets by name (the directory names under `fuzz/corpus/`).
pub const TARGETS: [(&str, Target); 7] = [
    ("can_frames", can_frames),
    ("serial_bytes", serial_bytes),
    ("candump_log", candump_log),
    ("serial_capture", serial_capture),
    ("csv_files", csv_files),
    ("fusiond_config", fusiond_config),
    ("log_file", log_file),
];

const IDS: imu_can::CanIds = imu_can::CanIds {
    classic_base: 0x100,
    fd: 0x110,
};

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_imu(d: &imu_can::Decoded) {
    assert!(finite(&d.rec.d_theta_rad()), "{d:?}");
    assert!(finite(&d.rec.d_v_mps()), "{d:?}");
}

/// CAN frames: `[id selector, length, payload...]` records, the identifier
/// picked among the protocol's (so most frames reach the reassembler),
/// J1939 and foreign ones.
pub fn can_frames(data: &[u8]) -> usize {
    let mut r = imu_can::Reassembler::new(IDS);
    let mut pushed = 0u64;
    let mut decoded = 0u64;
    let mut j1939 = 0usize;
    let mut rest = data;
    while rest.len() >= 2 {
        let (sel, len) = (rest[0], usize::from(rest[1]) % 65);
        let id = match sel % 10 {
            k @ 0..=4 => IDS.classic_base + u32::from(k),
            5 | 6 => IDS.fd,
            7 => 0x0CF0_2A80, // J1939 angular rate
            8 => 0x08F0_2D80, // J1939 acceleration
            _ => u32::from(sel) << 3,
        };
        let payload = &rest[2..(2 + len).min(rest.len())];
        rest = &rest[(2 + len).min(rest.len())..];
        if let Some(d) = r.push(id, payload) {
            check_imu(&d);
            decoded += 1;
        }
        pushed += 1;
        let pgn = imu_can::proto::j1939::pgn(id);
        for v in [
            imu_can::proto::j1939::angular_rate(payload),
            imu_can::proto::j1939::acceleration(payload),
        ]
        .into_iter()
        .flatten()
        {
            assert!(finite(&v), "J1939 {pgn}: {v:?}");
            j1939 += 1;
        }
        if let Some(rec) = imu_can::ImuRecord::from_fd(payload) {
            assert!(finite(&rec.d_theta_rad()) && finite(&rec.d_v_mps()));
        }
    }
    let s = r.stats;
    assert_eq!(s.frames, pushed);
    assert_eq!(s.decoded, decoded);
    assert!(s.foreign + s.malformed + s.crc_errors <= s.frames);
    decoded as usize + j1939
}

fn check_ldv(d: &ldv_serial::Decoded) {
    assert!(d.frame.speed_mps().is_finite(), "{d:?}");
}

/// Serial bytes through the framer, and as ASCII bench lines.
pub fn serial_bytes(data: &[u8]) -> usize {
    let mut f = ldv_serial::Framer::new();
    let mut frames = 0u64;
    for &b in data {
        if let Some(d) = f.push(b) {
            check_ldv(&d);
            frames += 1;
        }
    }
    assert_eq!(f.stats.bytes, data.len() as u64);
    assert_eq!(f.stats.frames, frames);
    let mut n = frames as usize;
    for line in String::from_utf8_lossy(data).lines() {
        if let Some(fr) = ldv_serial::proto::ascii::parse(line) {
            assert!(fr.speed_mps().is_finite(), "{line:?}");
            n += 1;
        }
    }
    n
}

/// A candump log, its frames fed to the reassembler as a replay would.
pub fn candump_log(data: &[u8]) -> usize {
    let mut r = imu_can::Reassembler::new(IDS);
    let mut n = 0;
    for f in imu_can::candump::LogReader::from_reader(data).flatten() {
        if let Some(d) = r.push(f.id, f.bytes()) {
            check_imu(&d);
            n += 1;
        }
    }
    n
}

/// A serial capture file, its bytes fed to the framer as a replay would.
pub fn serial_capture(data: &[u8]) -> usize {
    let Ok(mut rd) = ldv_serial::capture::CaptureReader::new(data) else {
        return 0;
    };
    let mut f = ldv_serial::Framer::new();
    let mut n = 0;
    while let Ok(Some((_, bytes))) = rd.next_chunk() {
        for &b in bytes {
            if let Some(d) = f.push(b) {
                check_ldv(&d);
                n += 1;
            }
        }
    }
    n
}

fn lines(data: &[u8]) -> nav_io::DataLines {
    nav_io::DataLines::from_reader(
        Path::new("fuzz"),
        Box::new(std::io::Cursor::new(data.to_vec())),
    )
}

/// The CSV readers (IMU in both formats, LDV, reference): what they accept
/// is finite, with increasing time.
pub fn csv_files(data: &[u8]) -> usize {
    let mut n = 0;
    for fmt in [nav_io::ImuFormat::Csv, nav_io::ImuFormat::KfGins] {
        if let Ok(v) = nav_io::read_imu_lines(lines(data), fmt) {
            for w in v.windows(2) {
                assert!(w[1].t_s > w[0].t_s);
            }
            for s in &v {
                assert!(s.dt_s > 0.0 && s.dt_s.is_finite());
                assert!(s
                    .d_theta_b
                    .iter()
                    .chain(s.d_v_b.iter())
                    .all(|x| x.is_finite()));
            }
            n += v.len();
        }
    }
    if let Ok(v) = nav_io::read_ldv_lines(lines(data)) {
        for w in v.windows(2) {
            assert!(w[1].t_s > w[0].t_s);
        }
        assert!(v
            .iter()
            .all(|r| r.t_s.is_finite() && r.speed_mps.is_finite()));
        n += v.len();
    }
    if let Ok(v) = nav_io::read_reference_lines(lines(data)) {
        assert!(v
            .iter()
            .all(|r| r.t_s.is_finite() && r.pos.lat_rad.abs() <= std::f64::consts::FRAC_PI_2));
        n += v.len();
    }
    n
}

/// fusiond's TOML: accepted means valid and buildable into a navigator.
pub fn fusiond_config(data: &[u8]) -> usize {
    let Ok(text) = std::str::from_utf8(data) else {
        return 0;
    };
    match fusiond::config::FusionConfig::from_toml(text) {
        Ok(c) => {
            c.validate()
                .expect("from_toml accepted an invalid configuration");
            usize::from(c.navigator().is_ok())
        }
        Err(_) => 0,
    }
}

/// The logger's file format: any bytes read as whole records or an error.
pub fn log_file(data: &[u8]) -> usize {
    match ldvnav_log::read_log(data) {
        Ok(l) => {
            assert!(l.corrupt <= data.len() as u64);
            l.records.len()
        }
        Err(_) => 0,
    }
}
