//! The Python client (`clients/python`) against the running system: its
//! layout test, then its calibration-table example subscribed from the start
//! of a short drive replayed through every process. What it received is
//! compared with loggerd's log: the same number of nav and calibration
//! messages (losses counted by `seq` on both sides), and the last of each
//! bit for bit. The Python is `LDVNAV_PYTHON`, else `target/pyvenv` (made by
//! `scripts/test.sh` with the PyPI `iceoryx2` bindings); without it the test
//! says SKIPPED loudly.
mod common;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use nav_sim::drives;
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

#[test]
fn python_client_receives_what_fusiond_publishes() {
    let Some(py) = common::python_with("iceoryx2") else {
        println!("!! SKIPPED Python client test: no Python with iceoryx2 (scripts/test.sh makes target/pyvenv)");
        return;
    };
    let client = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../clients/python"));
    let layout = Command::new(&py)
        .args(["-m", "unittest", "discover", "-s", "tests"])
        .current_dir(&client)
        .output()
        .unwrap();
    assert!(
        layout.status.success(),
        "{}",
        String::from_utf8_lossy(&layout.stderr)
    );

    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "py");
    let d = common::prepare(dir.path(), &drives::short_drive(60.0, 30.0), 3, 55.0);
    let speed = 20.0;
    let buffer = ldvnav::replay::replay_buffer(speed, 200.0);
    // The services first, then the Python subscriber, then the drivers.
    let mut app = None;
    common::start_services_then(&mut sys, &d, speed, |sys| {
        let mut c = Command::new(&py)
            .args([
                "examples/calibration_table.py",
                "--idle-exit",
                "3",
                "--summary-json",
            ])
            .current_dir(&client)
            .env("LDVNAV_IPC_PREFIX", sys.prefix())
            .env("LDVNAV_IPC_BUFFER", buffer.to_string())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut out = BufReader::new(c.stdout.take().unwrap());
        let mut line = String::new();
        out.read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "ready", "the Python client did not start");
        app = Some((c, out));
    });
    common::finish(&mut sys, Duration::from_secs(120));
    let (mut c, mut out) = app.unwrap();
    let mut summary = String::new();
    out.read_line(&mut summary).unwrap();
    assert!(c.wait().unwrap().success());
    let s: serde_json::Value = serde_json::from_str(&summary).expect("the client's summary");
    println!("Python client: {s}");

    let log = read_logs(&d.log_dir).unwrap();
    let nav: Vec<_> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Nav(m) => Some(*m),
            _ => None,
        })
        .collect();
    let cal: Vec<_> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Calibration(m) => Some(*m),
            _ => None,
        })
        .collect();
    let (n, k) = (&s["nav"], &s["calibration"]);
    let u = |v: &serde_json::Value| v.as_u64().unwrap();
    assert_eq!(
        u(&n["received"]) + u(&n["lost"]),
        nav.len() as u64,
        "nav: received + lost = published"
    );
    assert_eq!(u(&n["restarts"]), 0);
    assert_eq!(
        u(&n["first_seq"]),
        0,
        "subscribed before the first nav message"
    );
    assert_eq!(u(&k["received"]) + u(&k["lost"]), cal.len() as u64);
    println!(
        "nav: {} received, {} lost of {}; calibration: {} received of {}",
        n["received"],
        n["lost"],
        nav.len(),
        k["received"],
        cal.len()
    );
    // Losses by a Python reader at 20x are counted, not silent; the last of each stream is exact.
    assert!(
        u(&n["lost"]) * 100 <= nav.len() as u64,
        "more than 1 % of nav lost"
    );
    let last = nav.last().unwrap();
    assert_eq!(u(&n["last"]["seq"]), last.seq);
    assert_eq!(u(&n["last"]["lat_bits"]), last.lat_rad.to_bits());
    assert_eq!(u(&n["last"]["lon_bits"]), last.lon_rad.to_bits());
    let lc = cal.last().unwrap();
    assert_eq!(u(&k["last"]["seq"]), lc.seq);
    for i in 0..8 {
        assert_eq!(
            u(&k["last"]["values_bits"][i]),
            lc.values[i].to_bits(),
            "value {i}"
        );
        assert_eq!(
            u(&k["last"]["sigma_bits"][i]),
            lc.sigma[i].to_bits(),
            "sigma {i}"
        );
    }
}
