//! The offline tools as a user runs them: the real binary on files the
//! simulator wrote in the documented formats.
use std::path::Path;
use std::process::Command;

fn ldvnav(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ldvnav"))
        .args(args)
        .output()
        .expect("run ldvnav");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn simulate_calibrate_deadreckon_on_gzip_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = d.join("rec");
    let (ok, out) = ldvnav(&[
        "simulate",
        "--drive",
        "short",
        "--seed",
        "3",
        "--gz",
        "--out",
        rec.to_str().unwrap(),
    ]);
    assert!(ok, "{out}");
    let f = |n: &str| rec.join(n).to_str().unwrap().to_string();
    let cal = d.join("cal");
    let (ok, out) = ldvnav(&[
        "calibrate",
        "--imu",
        &f("imu.csv.gz"),
        "--ldv",
        &f("ldv.csv.gz"),
        "--lat",
        "28.2",
        "--lon",
        "112.9",
        "--h",
        "50",
        "--static-s",
        "60",
        "--model",
        "paper",
        "--slip-state",
        "--out",
        cal.to_str().unwrap(),
    ]);
    assert!(ok, "{out}");
    println!("{out}");
    let c = json(&cal.join("calibration.json"));
    let keys: Vec<&str> = c.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "model",
            "dk",
            "phi_x_deg",
            "phi_z_deg",
            "l_bg_m",
            "l_mg_m",
            "sigma",
            "converged",
            "updates",
            "rejected",
            "screened",
            "covariance",
            "slip_deg_per_mps2"
        ]
    );
    for k in [
        "dk",
        "phi_x_deg",
        "phi_z_deg",
        "l_bg_m",
        "l_mg_m",
        "slip_deg_per_mps2",
    ] {
        assert!(c["sigma"].get(k).is_some(), "sigma.{k} missing");
    }
    assert_eq!(c["covariance"].as_array().unwrap().len(), 8);
    assert!(c["covariance"]
        .as_array()
        .unwrap()
        .iter()
        .all(|r| r.as_array().unwrap().len() == 8));
    assert!(c["updates"].as_u64().unwrap() > 10_000);
    // A 6-minute drive already pins the heading misalignment near truth.
    assert!(
        (c["phi_z_deg"].as_f64().unwrap() + 0.832).abs() < 0.02,
        "{}",
        c["phi_z_deg"]
    );
    let hist = std::fs::read_to_string(cal.join("calibration_history.csv")).unwrap();
    assert!(hist.lines().count() > 10_000 && hist.starts_with("t,phi_x_deg"));
    assert!(
        std::fs::metadata(cal.join("calibration.png"))
            .unwrap()
            .len()
            > 10_000
    );

    let dr = d.join("dr");
    let (ok, out) = ldvnav(&[
        "deadreckon",
        "--imu",
        &f("imu.csv.gz"),
        "--ldv",
        &f("ldv.csv.gz"),
        "--calibration",
        cal.join("calibration.json").to_str().unwrap(),
        "--reference",
        &f("reference.csv.gz"),
        "--lat",
        "28.2",
        "--lon",
        "112.9",
        "--h",
        "50",
        "--static-s",
        "60",
        "--out",
        dr.to_str().unwrap(),
    ]);
    assert!(ok, "{out}");
    println!("{out}");
    let r = json(&dr.join("deadreckon.json"));
    assert!(r["distance_m"].as_f64().unwrap() > 1000.0);
    for v in ["raw", "scale_misalignment", "full"] {
        for k in ["rms_m", "max_m", "final_m", "pct_distance"] {
            assert!(r["variants"][v][k].as_f64().is_some(), "{v}.{k}");
        }
    }
    assert!(r["variants"]["full"]["rms_m"].as_f64() < r["variants"]["raw"]["rms_m"].as_f64());
    assert!(std::fs::metadata(dr.join("deadreckon.png")).unwrap().len() > 10_000);
}

#[test]
fn bad_inputs_get_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("imu.csv"),
        "t,gx,gy,gz,ax,ay,az\n0.005,0,0,0,0,0,9.8\n0.010,0,0,0,0,0,oops\n",
    )
    .unwrap();
    std::fs::write(d.join("ldv.csv"), "t,v\n0.01,0\n").unwrap();
    let (ok, out) = ldvnav(&[
        "calibrate",
        "--imu",
        d.join("imu.csv").to_str().unwrap(),
        "--ldv",
        d.join("ldv.csv").to_str().unwrap(),
        "--lat",
        "28",
        "--lon",
        "112",
        "--h",
        "0",
        "--out",
        d.join("o").to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        out.contains("imu.csv:3") && out.contains("'az'") && out.contains("oops"),
        "{out}"
    );
    std::fs::write(
        d.join("cal.json"),
        r#"{"model": "carrier-centre", "dk": 0.0}"#,
    )
    .unwrap();
    std::fs::write(
        d.join("imu.csv"),
        "0.005,0,0,0,0,0,9.8\n0.010,0,0,0,0,0,9.8\n",
    )
    .unwrap();
    std::fs::write(d.join("ref.csv"), "0,28,112,0\n").unwrap();
    let (ok, out) = ldvnav(&[
        "deadreckon",
        "--imu",
        d.join("imu.csv").to_str().unwrap(),
        "--ldv",
        d.join("ldv.csv").to_str().unwrap(),
        "--calibration",
        d.join("cal.json").to_str().unwrap(),
        "--reference",
        d.join("ref.csv").to_str().unwrap(),
        "--lat",
        "28",
        "--lon",
        "112",
        "--h",
        "0",
        "--out",
        d.join("o").to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        out.contains("cal.json") && out.contains("missing field 'l_bg_m'"),
        "{out}"
    );
}

#[test]
fn kfgins_increment_file_calibrates_like_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rec = d.join("rec");
    assert!(
        ldvnav(&[
            "simulate",
            "--drive",
            "short",
            "--seed",
            "5",
            "--out",
            rec.to_str().unwrap()
        ])
        .0
    );
    // The same IMU data as a KF-GINS file: time, angle and velocity increments, forward-right-down.
    let csv = std::fs::read_to_string(rec.join("imu.csv")).unwrap();
    let mut k = String::new();
    let mut prev: Option<f64> = None;
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    for r in &rows {
        let dt = match prev {
            Some(p) => r[0] - p,
            None => rows[1][0] - rows[0][0],
        };
        prev = Some(r[0]);
        // RFU (x right, y forward, z up) -> FRD (x forward, y right, z down)
        k += &format!(
            "{} {} {} {} {} {} {}\n",
            r[0],
            r[2] * dt,
            r[1] * dt,
            -r[3] * dt,
            r[5] * dt,
            r[4] * dt,
            -r[6] * dt
        );
    }
    std::fs::write(d.join("imu.kfgins.txt"), k).unwrap();
    let f = |n: &str| rec.join(n).to_str().unwrap().to_string();
    let run = |imu: &str, fmt: &str, out: &str| {
        let o = d.join(out);
        let (ok, text) = ldvnav(&[
            "calibrate",
            "--imu",
            imu,
            "--imu-format",
            fmt,
            "--ldv",
            &f("ldv.csv"),
            "--lat",
            "28.2",
            "--lon",
            "112.9",
            "--h",
            "50",
            "--static-s",
            "60",
            "--out",
            o.to_str().unwrap(),
        ]);
        assert!(ok, "{text}");
        // The default model carries three IMU states as consider parameters
        // (L.21a): the output says so rather than printing them as estimates.
        assert!(
            text.contains("gyro_z_scale not estimated (consider"),
            "{text}"
        );
        // So are the roll axis's and the pitch centre's depths (L.3e), (L.3f).
        assert!(
            text.contains("roll_axis_below_m not estimated (consider: prior 0.25 +- 0.15)"),
            "{text}"
        );
        assert!(
            text.contains("pitch_centre_below_m not estimated (consider: prior 0.20 +- 0.15)"),
            "{text}"
        );
        json(&o.join("calibration.json"))
    };
    let a = run(&f("imu.csv"), "csv", "a");
    let b = run(d.join("imu.kfgins.txt").to_str().unwrap(), "kfgins", "b");
    for key in ["dk", "phi_x_deg", "phi_z_deg"] {
        let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(1e-6),
            "{key}: csv {x} vs kfgins {y}"
        );
    }
    for i in 0..3 {
        let (x, y) = (
            a["l_bg_m"][i].as_f64().unwrap(),
            b["l_bg_m"][i].as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-9, "l_bg_m[{i}]: {x} vs {y}");
    }
    assert_eq!(a["updates"], b["updates"]);
    let imu = &a["diagnostics"]["imu"];
    let consider: Vec<bool> = [
        "gyro_z_scale",
        "yaw_rate_into_gyro_x_rad",
        "yaw_rate_into_gyro_y_rad",
        "accel_x_scale",
        "forward_force_into_accel_x_rad",
    ]
    .iter()
    .map(|n| {
        imu[n]["consider"]
            .as_bool()
            .unwrap_or_else(|| panic!("{n}: {imu}"))
    })
    .collect();
    assert_eq!(consider, [true, false, true, true, false], "{imu}");
    // The car states: only the roll axis's and the pitch centre's depths
    // are consider states, and they end at their priors (L.3e), (L.3f).
    let car = a["car_states"].as_object().expect("car_states");
    let mut flagged: Vec<&str> = car
        .iter()
        .filter(|(_, v)| v["consider"].as_bool() == Some(true))
        .map(|(k, _)| k.as_str())
        .collect();
    flagged.sort_unstable();
    assert_eq!(
        flagged,
        ["pitch_centre_below_m", "roll_axis_below_m"],
        "{car:?}"
    );
    for (name, mean) in [("roll_axis_below_m", 0.25), ("pitch_centre_below_m", 0.2)] {
        let x = &car[name];
        assert_eq!(x["value"].as_f64(), Some(mean), "{name}: {x}");
        assert!(
            (x["sigma"].as_f64().unwrap() - 0.15).abs() < 1e-12,
            "{name}: {x}"
        );
    }
}
