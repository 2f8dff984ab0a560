//! Least privilege: the systemd units run every process as the dedicated
//! `ldvnav` user with no capabilities, a umask that gives the world nothing
//! and a /dev/shm of their own; at run time the shared-memory segments and
//! iceoryx2 files are the owner's only (but for iceoryx2's own global
//! segment, world-writable by design upstream, hence the private /dev/shm),
//! the saved calibration and the logs owner-writable, group-readable.
mod common;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn files_with(dir: &Path, needle: &str, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files_with(&p, needle, out);
        } else if p.to_string_lossy().contains(needle) {
            out.push(p);
        }
    }
}

fn mode(p: &Path) -> u32 {
    std::fs::metadata(p).unwrap().permissions().mode() & 0o777
}

#[test]
fn units_run_unprivileged() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy/systemd");
    let mut units = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "service") {
            continue;
        }
        units.push(p.file_stem().unwrap().to_string_lossy().into_owned());
        let text = std::fs::read_to_string(&p).unwrap();
        let keys: Vec<(&str, &str)> = text
            .lines()
            .filter(|l| !l.trim_start().starts_with('#'))
            .filter_map(|l| l.split_once('='))
            .map(|(k, v)| (k.trim(), v.trim()))
            .collect();
        let get = |k: &str| keys.iter().find(|(kk, _)| *kk == k).map(|(_, v)| *v);
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(get("User"), Some("ldvnav"), "{name}");
        assert_eq!(get("Group"), Some("ldvnav"), "{name}");
        assert_eq!(get("NoNewPrivileges"), Some("yes"), "{name}");
        assert_eq!(
            get("CapabilityBoundingSet"),
            Some(""),
            "{name}: capabilities"
        );
        assert_eq!(get("ProtectSystem"), Some("strict"), "{name}");
        let umask = u32::from_str_radix(get("UMask").expect("UMask"), 8).unwrap();
        assert_eq!(
            umask & 0o007,
            0o007,
            "{name}: UMask {umask:o} lets the world in"
        );
        assert!(get("DynamicUser").is_none_or(|v| v == "no"), "{name}");
        assert!(get("RemoveIPC").is_none_or(|v| v == "no"), "{name}");
        // iceoryx2's world-writable global segment stays in a private /dev/shm.
        assert_eq!(get("BindPaths"), Some("/run/ldvnav-shm:/dev/shm"), "{name}");
    }
    units.sort();
    assert_eq!(
        units,
        [
            "ldvnav-can-speed",
            "ldvnav-deadreckond",
            "ldvnav-foxglove",
            "ldvnav-fusiond",
            "ldvnav-imu-can",
            "ldvnav-ldv-serial",
            "ldvnav-loggerd"
        ],
        "every service checked"
    );
}

#[test]
fn shared_memory_calibration_and_logs_are_not_world_writable() {
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "sec");
    let d = common::prepare(
        dir.path(),
        &nav_sim::drives::straight_drive(40.0, 40.0, 0.0),
        6,
        30.0,
    );
    let conf = std::fs::read_to_string(&d.config).unwrap();
    std::fs::write(
        &d.config,
        conf.replace("save_period_s = 5.0", "save_period_s = 0.5"),
    )
    .unwrap();
    let r = common::start(&mut sys, &d, 20.0);
    std::thread::sleep(r.until(60.0));
    let mut ipc = Vec::new();
    files_with(Path::new("/dev/shm"), sys.prefix(), &mut ipc);
    let n_shm = ipc.len();
    files_with(Path::new("/tmp/iceoryx2"), sys.prefix(), &mut ipc);
    println!(
        "{n_shm} shared-memory segments, {} iceoryx2 files",
        ipc.len() - n_shm
    );
    assert!(n_shm > 0, "no shared memory found under the test's prefix");
    let mut global = 0;
    for p in &ipc {
        let m = mode(p);
        if p.to_string_lossy().ends_with(".global_mgmt") {
            // iceoryx2 0.10 creates its node-registry segment 0666 on purpose
            // (enable_global_access, hard-coded): the units keep it in a
            // private /dev/shm (checked in `units_run_unprivileged`).
            println!("  {m:o} {} (iceoryx2's global segment)", p.display());
            global += 1;
            continue;
        }
        assert_eq!(m & 0o077, 0, "{} is open to others ({m:o})", p.display());
    }
    assert!(global <= 1);
    common::finish(&mut sys, Duration::from_secs(60));
    let mut owned = vec![d.calibration.clone()];
    files_with(&d.log_dir, "ldvlog", &mut owned);
    assert!(owned.len() >= 2);
    for p in &owned {
        let m = mode(p);
        println!("  {m:o} {}", p.display());
        assert_eq!(m & !0o640, 0, "{} has mode {m:o}", p.display());
    }
}
