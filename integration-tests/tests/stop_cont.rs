//! Job control must not end a service: SIGSTOP then SIGCONT (a debugger, a
//! shell's Ctrl-Z and `fg`, `kill -STOP/-CONT`) makes a blocked epoll_wait
//! return EINTR even without a handler (signal(7)), which iceoryx2's WaitSet
//! reports as `Interrupt`. Found by the kill9 test: the wait loop took it for
//! SIGINT and the process exited cleanly. Each idle service is stopped and
//! continued here and must still be running, then exit 0 on SIGTERM.
use ldvnav::pipeline::{Bins, System};
use nix::sys::signal::Signal;
use std::time::Duration;

#[test]
fn services_survive_sigstop_and_sigcont() {
    let dir = tempfile::tempdir().unwrap();
    let conf = dir.path().join("fusiond.toml");
    let fc = fusiond::config::FusionConfig::at_site(28.2, 112.9, 50.0, 900.0);
    std::fs::write(&conf, fc.to_toml()).unwrap();
    let c = conf.to_string_lossy().into_owned();
    let logs = dir.path().join("log").to_string_lossy().into_owned();
    let mut sys = System::new(
        Bins::locate().unwrap(),
        &dir.path().join("processes"),
        &format!("ldvitsc{}_", std::process::id()),
    )
    .unwrap();
    let cases: [(&str, Vec<&str>); 3] = [
        ("fusiond", vec!["--config", &c]),
        ("deadreckond", vec![]),
        ("loggerd", vec!["--dir", &logs]),
    ];
    for (name, args) in &cases {
        sys.spawn(name, name, args, true).unwrap();
    }
    // Idle: each sits in its WaitSet's epoll_wait.
    std::thread::sleep(Duration::from_millis(300));
    for (name, _) in &cases {
        sys.signal(name, Signal::SIGSTOP).unwrap();
        std::thread::sleep(Duration::from_millis(200));
        sys.signal(name, Signal::SIGCONT).unwrap();
    }
    std::thread::sleep(Duration::from_millis(500));
    for (name, _) in &cases {
        assert!(
            sys.wait(name, Duration::from_millis(100)).is_err(),
            "{name} exited after SIGSTOP + SIGCONT"
        );
    }
    for (name, _) in &cases {
        let st = sys.stop(name, Duration::from_secs(10)).unwrap();
        assert!(st.success(), "{name}: {st}");
    }
}
