//! The Foxglove bridge (`ldvnav-foxglove`) in the running system, seen by a
//! real WebSocket client speaking `foxglove.websocket.v1` (by that name,
//! which the bridge relays to the SDK's `foxglove.sdk.v1`; the Python
//! `websockets` package, `clients/python/examples/foxglove_watch.py`):
//! it connects, sees every view channel advertised with its schema, and
//! receives `foxglove.LocationFix` messages that are fusiond's `nav`
//! positions, in order, as loggerd logged them. Halfway through the drive
//! the bridge is killed (SIGKILL) and started again; the client reconnects
//! and receives again, and the system loses nothing: loggerd's nav stream
//! has no gap and no loss record. The Python is `LDVNAV_PYTHON`, else
//! `target/pyvenv` (made by `scripts/test.sh`); without it the test says
//! SKIPPED loudly.
mod common;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use ldvnav_types::{nav_flags, NavStateMsg};
use nav_sim::drives;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A port free now (the bridge binds it with SO_REUSEADDR, so a restart
/// gets it back at once).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn wait_serving(sys: &ldvnav::pipeline::System, name: &str) -> String {
    let t0 = Instant::now();
    loop {
        if let Some(l) = sys
            .stdout(name)
            .lines()
            .find(|l| l.contains("serving ws://"))
        {
            return l.rsplit(' ').next().unwrap().to_string();
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "{name} never served"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_websocket_client_sees_fusiond_positions_and_a_bridge_restart_costs_nothing() {
    let Some(py) = common::python_with("websockets") else {
        println!("!! SKIPPED Foxglove bridge test: no Python with websockets (scripts/test.sh makes target/pyvenv)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "fx");
    let d = common::prepare(dir.path(), &drives::short_drive(60.0, 30.0), 5, 55.0);
    // The replay pace: 10x by default; LDVNAV_TEST_SPEED=1 measures the bridge at 1x.
    let speed: f64 = std::env::var("LDVNAV_TEST_SPEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10.0);
    let port = free_port().to_string();
    let bridge_args = ["--port", port.as_str(), "--poll-ms", "20"];
    let out = dir.path().join("foxglove.jsonl");
    let topics = "/fusiond/location,/fusiond/calibration,/tf";
    let mut client: Option<Child> = None;
    common::start_services_then(&mut sys, &d, speed, |sys| {
        sys.spawn("bridge", "ldvnav-foxglove", &bridge_args, true)
            .unwrap();
        let url = wait_serving(sys, "bridge");
        client = Some(
            Command::new(&py)
                .arg("examples/foxglove_watch.py")
                .arg(&url)
                .args(["--topics", topics, "--idle-exit", "4", "--seconds", "300"])
                // The protocol's original name, as ws-protocol clients offer it.
                .args(["--subprotocol", "foxglove.websocket.v1"])
                .arg("--out")
                .arg(&out)
                .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../clients/python"))
                .stdout(Stdio::piped())
                .spawn()
                .unwrap(),
        );
    });
    // Halfway through the drive (in wall time at this pace): kill -9, restart.
    let drive_wall_s = d.rec.imu.len() as f64 / 200.0 / speed;
    std::thread::sleep(Duration::from_secs_f64(drive_wall_s * 0.5));
    let cpu_first = sys.cpu_s("bridge").unwrap_or(0.0);
    sys.kill9("bridge").unwrap();
    sys.spawn("bridge2", "ldvnav-foxglove", &bridge_args, true)
        .unwrap();
    wait_serving(&sys, "bridge2");
    let t_restart = Instant::now();
    common::finish(&mut sys, Duration::from_secs(600));
    let cpu_second = sys.cpu_s("bridge2").unwrap_or(0.0);
    let st = sys.stop("bridge2", Duration::from_secs(10)).unwrap();
    assert!(st.success(), "{}", sys.stderr_tail("bridge2", 20));
    let exit_line = sys.stdout("bridge2");
    println!("{}", exit_line.trim());
    assert!(exit_line.contains("lost: ldvnav/nav 0"), "{exit_line}");
    let o = client.unwrap().wait_with_output().unwrap();
    assert!(o.status.success());
    let summary: serde_json::Value = serde_json::from_slice(
        o.stdout
            .split(|b| *b == b'\n')
            .find(|l| !l.is_empty())
            .unwrap(),
    )
    .expect("the client's summary");
    println!("client: {summary}");
    println!(
        "bridge CPU: {:.2} s + {:.2} s over a {:.0} s drive at {speed}x ({:.1} s after the restart)",
        cpu_first,
        cpu_second,
        drive_wall_s,
        t_restart.elapsed().as_secs_f64()
    );

    // Advertised: every view channel with its schema, JSON.
    let adv = &summary["advertised"];
    for c in ldvnav_views::channels() {
        assert_eq!(adv[c.topic]["schemaName"], c.schema, "{}", c.topic);
        assert_eq!(adv[c.topic]["encoding"], "json");
        assert_eq!(adv[c.topic]["schemaEncoding"], "jsonschema");
    }
    assert_eq!(
        summary["connections"], 2,
        "connected, then again after the restart"
    );
    assert_eq!(summary["subprotocol"], "foxglove.websocket.v1");
    assert_eq!(summary["server_name"], "ldv-nav");

    // What fusiond published, as loggerd logged it: no gap, no loss.
    let log = read_logs(&d.log_dir).unwrap();
    assert!(
        !log.records.iter().any(|r| matches!(r, Record::Lost { .. })),
        "the system lost messages"
    );
    let all_nav: Vec<&NavStateMsg> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Nav(m) => Some(m),
            _ => None,
        })
        .collect();
    for (i, m) in all_nav.iter().enumerate() {
        assert_eq!(m.seq, i as u64, "fusiond's nav stream has a gap");
    }
    let nav: Vec<&&NavStateMsg> = all_nav
        .iter()
        .filter(|m| m.flags & nav_flags::ALIGNED != 0)
        .collect();

    // Every LocationFix is one of fusiond's positions, in order on each connection.
    let lines = std::fs::read_to_string(&out).unwrap();
    let msgs: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let mut per_conn = [0usize; 2];
    for conn in 1..=2 {
        let mut it = nav.iter();
        for m in msgs
            .iter()
            .filter(|m| m["connection"] == conn && m["topic"] == "/fusiond/location")
        {
            let (lat, lon) = (
                m["data"]["latitude"].as_f64().unwrap(),
                m["data"]["longitude"].as_f64().unwrap(),
            );
            it.find(|n| n.lat_rad.to_degrees() == lat && n.lon_rad.to_degrees() == lon)
                .expect("a LocationFix that is no nav message, or out of order");
            per_conn[conn as usize - 1] += 1;
        }
    }
    println!("LocationFix received: {per_conn:?} (before, after the restart)");
    assert!(per_conn[0] > 20 && per_conn[1] > 20, "{per_conn:?}");
    let cal = msgs
        .iter()
        .filter(|m| m["topic"] == "/fusiond/calibration")
        .count();
    let tf = msgs.iter().filter(|m| m["topic"] == "/tf").count();
    assert!(cal > 0 && tf > 20, "calibration {cal}, tf {tf}");
}
