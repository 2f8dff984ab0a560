//! Writes the seed corpus of every fuzz target into `fuzz/corpus/<target>/`:
//! valid inputs made by the project's own encoders (the fuzzer mutates from
//! there). Run once, commit the result; rerun only when a format changes:
//! `cargo run -p fuzz-harness --example make_corpus`.
use std::io::Write;
use std::path::{Path, PathBuf};

fn imu(k: u16) -> imu_can::ImuRecord {
    let x = f64::from(k);
    imu_can::ImuRecord::from_si(
        k,
        5_000 * u32::from(k),
        0,
        [1e-5 * x, -2e-6, 7.3e-7],
        [0.049, 0.001 * x, -0.0002],
    )
}

fn put(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join(name), bytes).unwrap();
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    // can_frames: [selector, length, payload] records.
    let mut classic = Vec::new();
    let mut fd = Vec::new();
    for k in 0..4 {
        for (i, f) in imu(k).to_classic().iter().enumerate() {
            classic.extend([i as u8, 8]);
            classic.extend(f);
        }
        let b = imu(k).to_fd();
        fd.extend([5u8, b.len() as u8]);
        fd.extend(b);
    }
    let mut j1939 = vec![7u8, 8, 0x00, 0x7D, 0x10, 0x7D, 0xF0, 0x7C, 0xFF, 0xFF];
    j1939.extend([8u8, 8, 0x10, 0x7D, 0x00, 0x7D, 0x80, 0x7E, 0xFF, 0xFF]);
    let d = root.join("can_frames");
    put(&d, "classic", &classic);
    put(&d, "fd", &fd);
    put(&d, "j1939", &j1939);

    // serial_bytes: frames with garbage between them, and ASCII lines.
    let mut ser = Vec::new();
    for k in 0..4u16 {
        ser.extend(
            ldv_serial::LdvFrame::from_si(k, 12.5 + f64::from(k), 10_000 * u32::from(k), 0)
                .to_bytes(),
        );
        ser.extend([0x00, 0xAA, 0x13]);
    }
    let d = root.join("serial_bytes");
    put(&d, "binary", &ser);
    let ascii: String = (0..3u16)
        .map(|k| {
            ldv_serial::proto::ascii::format(&ldv_serial::LdvFrame::from_si(
                k,
                3.25,
                100 * u32::from(k),
                0,
            )) + "\n"
        })
        .collect();
    put(&d, "ascii", ascii.as_bytes());

    // candump_log: classic, FD and an error frame, as candump -l writes them.
    let mut log = Vec::new();
    for k in 0..3 {
        let t = 1_700_000_000_000_000 + 5_000 * u64::from(k);
        for (i, f) in imu(k).to_classic().iter().enumerate() {
            imu_can::candump::write_line(
                &mut log,
                t + 20 * i as u64,
                "can0",
                0x100 + i as u32,
                f,
                false,
            )
            .unwrap();
        }
        imu_can::candump::write_line(&mut log, t + 200, "can0", 0x110, &imu(k).to_fd(), true)
            .unwrap();
    }
    writeln!(log, "(1700000000.100000) can0 20000080#0000000000000000").unwrap();
    put(&root.join("candump_log"), "mixed.log", &log);

    // serial_capture.
    let mut w = ldv_serial::capture::CaptureWriter::new(Vec::new()).unwrap();
    w.chunk(10_000_000, &ser[..20]).unwrap();
    w.chunk(20_000_000, &ser[20..]).unwrap();
    put(
        &root.join("serial_capture"),
        "two_chunks.cap",
        &w.finish().unwrap(),
    );

    // csv_files.
    let d = root.join("csv_files");
    put(&d, "imu.csv", b"t,gx,gy,gz,ax,ay,az\n0.005,1e-5,0,0,0,0,9.8\n0.010,1e-5,0,0,0.1,0,9.8\n0.015,1e-5,0,0,0.1,0,9.8\n");
    put(
        &d,
        "kfgins.txt",
        b"# t dtheta dv (FRD)\n100.005 1e-7 0 0 0 0 -0.049\n100.010 1e-7 0 0 0 0 -0.049\n",
    );
    put(&d, "ldv.csv", b"t,v\n0.01,0.0\n0.02,0.5\n0.03,1.0\n");
    put(
        &d,
        "reference.csv",
        b"t,lat_deg,lon_deg,h_m\n0.0,28.2,112.9,50.0\n1.0,28.20001,112.9,50.1\n",
    );

    // fusiond_config: the deployed file and a minimal one.
    let d = root.join("fusiond_config");
    let deployed = std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../deploy/config/fusiond.toml"),
    )
    .unwrap();
    put(&d, "deployed.toml", &deployed);
    put(
        &d,
        "minimal.toml",
        b"[site]\nlat_deg = 28.2\nlon_deg = 112.9\nh_m = 50.0\n",
    );

    // log_file: a few records of several services.
    let header = ldvnav_log::Header {
        schema_version: ldvnav_types::SCHEMA_VERSION,
        config: "fuzz seed".into(),
        start_mono_ns: 1,
        start_unix_ns: 2,
    };
    let mut lw = ldvnav_log::LogWriter::new(Vec::new(), &header).unwrap();
    lw.append(&ldvnav_log::Record::Imu(ldvnav_types::ImuSample {
        schema: ldvnav_types::SCHEMA_VERSION,
        flags: 1,
        seq: 7,
        t_ns: 1_000_000,
        device_t_us: 5_000,
        device_counter: 1,
        reserved: 0,
        dt_s: 0.005,
        d_theta_rad: [1e-6, 0.0, -1e-6],
        d_v_mps: [0.0, 0.001, 0.049],
    }))
    .unwrap();
    lw.append(&ldvnav_log::Record::Lost {
        service: 1,
        count: 3,
    })
    .unwrap();
    lw.append(&ldvnav_log::Record::FusionStatus(
        ldvnav_types::FusionStatus::default(),
    ))
    .unwrap();
    lw.flush().unwrap();
    put(&root.join("log_file"), "four_records.ldvlog", lw.get_mut());
    println!("corpus written to {}", root.display());
}
