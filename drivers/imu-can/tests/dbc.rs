//! Any CAN IMU from its vendor's DBC: `tests/dbc/vendor_imu.dbc` is written
//! in the style of automotive DBCs (an extended identifier, Motorola signed
//! signals in a multiplexed message, Intel signed signals, a Motorola
//! counter, a 32-bit time, another node's traffic in between), mapped by
//! `vendor_imu.toml` onto the IMU frame with an axis swap and a sign. Frames
//! encoded by cantools (PyPI) from the DBC are decoded by the driver's codec
//! to within half an LSB of what cantools decodes them to; a mapping that
//! does not fit the DBC names its field. The Python is `LDVNAV_PYTHON`,
//! else `target/pyvenv` (made by `scripts/test.sh`); without cantools the
//! cantools part says SKIPPED loudly.
use driver_common::{Codec, Rx};
use imu_can::candump::LogReader;
use imu_can::{DbcImuCodec, DbcMapping};
use ldvnav_types::{imu_flags, ImuSample};
use std::path::{Path, PathBuf};
use std::process::Command;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/dbc")
        .join(name)
}

fn mapping() -> DbcMapping {
    let text = std::fs::read_to_string(data("vendor_imu.toml")).unwrap();
    toml_map(&text)
}

/// The mapping file as `load_config` reads it (through a temp file).
fn toml_map(text: &str) -> DbcMapping {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.toml");
    std::fs::write(&p, text).unwrap();
    driver_common::load_config(Some(&p)).unwrap()
}

fn dbc_text() -> String {
    std::fs::read_to_string(data("vendor_imu.dbc")).unwrap()
}

fn python() -> Option<PathBuf> {
    let p = std::env::var_os("LDVNAV_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/pyvenv/bin/python")
        });
    let ok = Command::new(&p)
        .args(["-c", "import cantools"])
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(p)
}

#[test]
fn frames_encoded_by_cantools_decode_to_half_an_lsb() {
    let Some(py) = python() else {
        println!("!! SKIPPED DBC IMU cross-check: no Python with cantools (scripts/test.sh makes target/pyvenv)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (log, truth) = (dir.path().join("vendor.log"), dir.path().join("truth.json"));
    let n = 500;
    let st = Command::new(py)
        .arg(data("encode_vendor.py"))
        .arg(data("vendor_imu.dbc"))
        .args([n.to_string(), "7".into()])
        .arg(&log)
        .arg(&truth)
        .status()
        .unwrap();
    assert!(st.success());
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
    let mut codec = DbcImuCodec::open(&data("vendor_imu.toml")).unwrap();
    let mut got: Vec<ImuSample> = Vec::new();
    for f in LogReader::open(&log).unwrap() {
        let f = f.unwrap();
        codec
            .push(&f, Rx::at(f.t_us * 1000), &mut |s| {
                got.push(s);
                Ok(())
            })
            .unwrap();
    }
    let c = codec.counts();
    assert_eq!(got.len(), n, "{}", codec.summary());
    assert_eq!(
        (c.malformed, c.resyncs, c.counter_gaps, c.duplicates),
        (0, 0, 0, 0)
    );
    assert_eq!(
        codec.foreign(),
        n as u64,
        "the VCU's frames are another node's"
    );
    let dt = 0.01;
    let (deg, g) = (std::f64::consts::PI / 180.0, 9.80665);
    let half_lsb_th = 0.5 * truth["lsb_gyro_deg_s"].as_f64().unwrap() * deg * dt;
    let half_lsb_dv = 0.5 * truth["lsb_acc_g"].as_f64().unwrap() * g * dt;
    let (mut worst_th, mut worst_dv) = (0.0f64, 0.0f64);
    let mut t_prev = 0;
    for (s, t) in got.iter().zip(truth["samples"].as_array().unwrap()) {
        let gx = |i: usize| t["gyro_xyz"][i].as_f64().unwrap() * deg * dt;
        let ax = |i: usize| t["acc_xyz"][i].as_f64().unwrap() * g * dt;
        // IMU frame right = -y, forward = x, up = z.
        let want_th = [-gx(1), gx(0), gx(2)];
        let want_dv = [-ax(1), ax(0), ax(2)];
        for i in 0..3 {
            worst_th = worst_th.max((s.d_theta_rad[i] - want_th[i]).abs());
            worst_dv = worst_dv.max((s.d_v_mps[i] - want_dv[i]).abs());
        }
        assert_eq!(u64::from(s.device_counter), t["counter"].as_u64().unwrap());
        assert_eq!(s.flags, imu_flags::VALID);
        assert!(
            s.device_t_us > t_prev,
            "the device clock unwraps across 2^32 us"
        );
        assert_eq!(s.device_t_us % (1 << 32), t["t_us"].as_u64().unwrap());
        t_prev = s.device_t_us;
        assert_eq!(s.dt_s, dt);
    }
    println!(
        "DBC IMU: {n} samples from cantools frames; worst error {:.3} / {:.3} half-LSB (gyro / accel)",
        worst_th / half_lsb_th,
        worst_dv / half_lsb_dv
    );
    // Within half an LSB: the same quantised values, up to f64 rounding.
    assert!(worst_th <= half_lsb_th * 1e-6 + 1e-15, "{worst_th}");
    assert!(worst_dv <= half_lsb_dv * 1e-6 + 1e-15, "{worst_dv}");
}

#[test]
fn a_mapping_that_does_not_fit_the_dbc_names_its_field() {
    let ok = mapping();
    assert!(DbcImuCodec::new(&ok, &dbc_text()).is_ok());
    let cases: [(&str, &str, &str); 5] = [
        ("signal = \"GyroZ\"", "signal = \"GyroW\"", "gyro.up"),
        (
            "message = \"IMU_ACCEL\", signal = \"AccY\"",
            "message = \"IMU_ACCL\", signal = \"AccY\"",
            "accel.right",
        ),
        (
            "complete_on = \"IMU_ACCEL\"",
            "complete_on = \"VCU_STATUS\"",
            "complete_on",
        ),
        ("signal = \"AccCounter\"", "signal = \"ImuTemp\"", "counter"),
        (
            "signal = \"ImuTime_us\"",
            "signal = \"VehSpeed\"",
            "device_time",
        ),
    ];
    let text = std::fs::read_to_string(data("vendor_imu.toml")).unwrap();
    for (from, to, field) in cases {
        assert!(text.contains(from), "{from}");
        let m = toml_map(&text.replacen(from, to, 1));
        let e = DbcImuCodec::new(&m, &dbc_text())
            .err()
            .unwrap_or_else(|| panic!("{to} accepted"));
        assert_eq!(e.field, field, "{}", e.reason);
        println!("{field}: {}", e.reason);
    }
    // Checked on its own, before the DBC: a unit of the wrong kind, a bad sign.
    for (from, to, field) in [
        ("unit = \"g\"", "unit = \"deg/s\"", "accel.unit"),
        (
            "sign = -1 }\nforward = { message = \"IMU_RATES\"",
            "sign = 2 }\nforward = { message = \"IMU_RATES\"",
            "gyro.right",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.toml");
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let e = driver_common::load_config::<DbcMapping>(Some(&p))
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{e}");
    }
    assert!(DbcImuCodec::new(&ok, "this is no DBC").err().unwrap().field == "dbc");
}
