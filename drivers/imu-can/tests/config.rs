//! A bad configuration is refused with the file and the field named.
use std::process::Command;

#[test]
fn bad_config_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_imu-can-driver");
    let run = |toml: &str| {
        let p = dir.path().join("imu.toml");
        std::fs::write(&p, toml).unwrap();
        let out = Command::new(exe)
            .args(["run", "--config", p.to_str().unwrap()])
            .env("LDVNAV_IPC_PREFIX", "ldvt_cfg_")
            .output()
            .unwrap();
        assert!(!out.status.success());
        format!("{:#}", String::from_utf8_lossy(&out.stderr))
    };
    let e = run("iface = \"can0\"\nsample_rate = 200\n");
    assert!(e.contains("imu.toml") && e.contains("sample_rate"), "{e}");
    let e = run("classic_base_id = \"x\"\n");
    assert!(e.contains("classic_base_id"), "{e}");
    let e = run("sample_rate_hz = -1.0\n");
    assert!(e.contains("sample_rate_hz"), "{e}");
    // No source at all: says what to give.
    let e = run("");
    assert!(e.contains("--iface") && e.contains("--replay"), "{e}");
}
