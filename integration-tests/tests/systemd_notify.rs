//! The sd_notify contract the systemd units (Type=notify, WatchdogSec=)
//! rely on, checked on the real binaries with a notification socket of the
//! test's own: each service reports READY once its ports exist, pings the
//! watchdog within every interval while idle, sends STOPPING and
//! exits 0 on SIGTERM.
use ldvnav::pipeline::{Bins, System};
use std::sync::atomic::Ordering;
use std::time::Duration;

#[test]
fn services_speak_sd_notify() {
    let dir = tempfile::tempdir().unwrap();
    let conf = dir.path().join("fusiond.toml");
    let fc = fusiond::config::FusionConfig::at_site(28.2, 112.9, 50.0, 900.0);
    std::fs::write(&conf, fc.to_toml()).unwrap();
    let c = conf.to_string_lossy().into_owned();
    let logs = dir.path().join("log").to_string_lossy().into_owned();
    let mut sys = System::new(
        Bins::locate().unwrap(),
        &dir.path().join("processes"),
        &format!("ldvitsd{}_", std::process::id()),
    )
    .unwrap();
    let cases: [(&str, Vec<&str>); 3] = [
        ("fusiond", vec!["--config", &c]),
        ("deadreckond", vec![]),
        ("loggerd", vec!["--dir", &logs]),
    ];
    // 1 s watchdog: a ping is due every 0.5 s.
    let env = [("WATCHDOG_USEC", "1000000")];
    for (name, args) in &cases {
        let n = sys.notes();
        let (r0, w0, s0) = (
            n.ready.load(Ordering::Relaxed),
            n.watchdog.load(Ordering::Relaxed),
            n.stopping.load(Ordering::Relaxed),
        );
        sys.spawn_env(name, name, args, &env, true).unwrap();
        std::thread::sleep(Duration::from_millis(3000));
        let st = sys.stop(name, Duration::from_secs(10)).unwrap();
        std::thread::sleep(Duration::from_millis(200));
        let n = sys.notes();
        let (r, w, s) = (
            n.ready.load(Ordering::Relaxed) - r0,
            n.watchdog.load(Ordering::Relaxed) - w0,
            n.stopping.load(Ordering::Relaxed) - s0,
        );
        println!("{name}: READY {r}, WATCHDOG {w} in 3 s, STOPPING {s}, exit {st}");
        assert!(st.success(), "{name} exited with {st}");
        assert_eq!((r, s), (1, 1), "{name}");
        assert!(
            w >= 4,
            "{name}: only {w} watchdog pings in 3 s at a 1 s interval"
        );
    }
    assert!(
        sys.notes().status.load(Ordering::Relaxed) >= 2,
        "fusiond's STATUS lines"
    );
}
