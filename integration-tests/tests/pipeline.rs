//! The whole pipeline as processes on a short simulated drive: two drivers
//! replaying the wire formats, fusiond, deadreckond and loggerd over
//! iceoryx2. Nothing is lost anywhere (counted by sequence number and
//! against the simulated sample counts) and the published calibration
//! agrees with the simulator's truth. Then record -> replay: the log fed back
//! through fusiond's engine gives byte-identical navigation, velocity and
//! calibration messages (the determinism contract, docs/services.md).
// Parameters are compared across parallel arrays (estimate, sigma, truth) by index.
#![allow(clippy::needless_range_loop)]
mod common;
mod pipeline_replay;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use ldvnav_types::{calibration_flags, nav_flags, velocity_flags, CalibrationMsg, NavStateMsg};
use nav_core::earth;
use nav_sim::drives;
use std::time::Duration;

#[test]
fn whole_pipeline_on_a_short_drive() {
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "p");
    let d = common::prepare(dir.path(), &drives::short_drive(60.0, 30.0), 2, 55.0);
    common::start(&mut sys, &d, 20.0);
    common::finish(&mut sys, Duration::from_secs(120));
    let log = read_logs(&d.log_dir).unwrap();
    assert_eq!((log.truncated, log.corrupt), (0, 0));

    let mut n = [0u64; 8];
    let mut lost = 0;
    for r in &log.records {
        match r {
            Record::Lost { count, .. } => lost += count,
            r => n[r.service().unwrap()] += 1,
        }
    }
    println!("records per service {n:?}, lost {lost}");
    let status = log
        .records
        .iter()
        .rev()
        .find_map(|r| {
            if let Record::FusionStatus(s) = r {
                Some(*s)
            } else {
                None
            }
        })
        .expect("fusiond status");
    println!("last fusiond status: {status:?}");
    assert_eq!(lost, 0, "the logger lost messages");
    assert_eq!(n[0], d.rec.imu.len() as u64, "IMU samples logged");
    assert_eq!(n[1], d.rec.ldv.len() as u64, "LDV samples logged");
    // fusiond's own accounting: everything received, nothing lost upstream.
    let out = sys.stdout("fusiond");
    assert!(
        out.contains(&format!(
            "{} IMU (0 lost), {} LDV (0 lost)",
            d.rec.imu.len(),
            d.rec.ldv.len()
        )),
        "{out}"
    );

    // One velocity message per reading after the alignment (55 s from rest at 0.5 s).
    let after = d.rec.ldv.iter().filter(|l| l.t_s > 55.6).count() as u64;
    assert_eq!(status.invalid, 0, "{status:?}");
    assert_eq!(status.duplicates, 0, "{status:?}");
    // Until the LDV stream is first seen it counts as down and IMU epochs do
    // not wait for it, so a few readings at start-up (during the alignment,
    // when they are not used) can be late; under CI load 8 of 25 900 were.
    assert!(status.late <= 50, "{status:?}");
    assert!(
        n[3] + 5 >= after && n[3] <= after + 20,
        "velocity {} vs {after} readings",
        n[3]
    );
    // (L.15b) the default model fuses ten readings per update: the first
    // nine are HELD, the tenth says how the update went (a group cut short
    // at a stop leaves a few HELD without one).
    let flagged = |f: u32| {
        log.records
            .iter()
            .filter(|r| matches!(r, Record::Velocity(v) if v.flags & f != 0))
            .count()
    };
    let (updated, held) = (
        flagged(velocity_flags::UPDATED),
        flagged(velocity_flags::HELD),
    );
    assert!(
        (updated + held) as f64 > 0.8 * n[3] as f64
            && (8.5 * updated as f64..9.2 * updated as f64).contains(&(held as f64)),
        "{updated} updated and {held} held of {}",
        n[3]
    );

    let cal = log
        .records
        .iter()
        .rev()
        .find_map(|r| {
            if let Record::Calibration(c) = r {
                Some(*c)
            } else {
                None
            }
        })
        .expect("a calibration message");
    assert!(cal.flags & calibration_flags::FROM_FILE == 0);
    let truth = common::truth(&d.rec);
    for i in 0..8 {
        let e = (cal.values[i] - truth[i]) / cal.sigma[i];
        println!(
            "param {i}: {:+.6} (true {:+.6}, sigma {:.2e}, {e:+.2} sigma)",
            cal.values[i], truth[i], cal.sigma[i]
        );
        assert!(e.abs() < 3.0, "parameter {i} off by {e:.2} sigma");
    }
    // Converged on three minutes of driving: l_bg_y's sigma under 4 mm
    // (3.3 mm measured; under 3 mm before the NHC rows' prior correlation
    // factor of (L.10e), which keeps them conservative until this car's
    // residuals are measured).
    assert!(cal.sigma[4] < 4e-3, "l_bg_y sigma {}", cal.sigma[4]);
    let saved = nav_io::store::load(&d.calibration).expect("fusiond saved its calibration");
    assert!(saved.generation >= 1 && saved.updates >= cal.updates);

    // Navigation and dead reckoning against the truth at the end.
    let t_first = d.rec.imu[0].t_s;
    let last_nav = log
        .records
        .iter()
        .rev()
        .find_map(|r| {
            if let Record::Nav(m) = r {
                Some(*m)
            } else {
                None
            }
        })
        .unwrap();
    assert!(last_nav.flags & nav_flags::ALIGNED != 0 && last_nav.flags & nav_flags::LDV_AIDED != 0);
    let truth_end = d.rec.truth_at(last_nav.t_nav_us as f64 * 1e-6 + t_first);
    let p = |lat, lon, h| nav_core::Geodetic {
        lat_rad: lat,
        lon_rad: lon,
        h_m: h,
    };
    let e_nav = earth::horizontal_distance(
        &truth_end.pos_b,
        &p(last_nav.lat_rad, last_nav.lon_rad, last_nav.h_m),
    );
    let last_dr = log
        .records
        .iter()
        .rev()
        .find_map(|r| {
            if let Record::Dr(m) = r {
                Some(*m)
            } else {
                None
            }
        })
        .expect("dead-reckoning output");
    let truth_dr = d.rec.truth_at(last_dr.t_nav_us as f64 * 1e-6 + t_first);
    let e_dr = earth::horizontal_distance(
        &truth_dr.pos_b,
        &p(last_dr.lat_rad, last_dr.lon_rad, last_dr.h_m),
    );
    println!(
        "final horizontal error: fusiond {e_nav:.2} m, deadreckond {e_dr:.2} m over {:.0} m",
        last_dr.distance_m
    );
    assert!(e_nav < 5.0 && e_dr < 0.01 * last_dr.distance_m + 1.0);
    mcap_views_follow_the_drive(&log.records, &d, dir.path());

    // Record -> replay.
    let cfg =
        fusiond::config::FusionConfig::from_toml(&std::fs::read_to_string(&d.config).unwrap())
            .unwrap();
    let live = pipeline_replay::published(&log.records);
    let again = pipeline_replay::replay(&log.records, &cfg);
    println!(
        "replayed the log: {} nav, {} velocity, {} calibration messages (live {}, {}, {})",
        again.0.len(),
        again.1.len(),
        again.2.len(),
        live.0.len(),
        live.1.len(),
        live.2.len()
    );
    assert!(live.1.len() > 10_000 && live.2.len() > 10);
    for (name, a, b) in [
        ("nav", &live.0, &again.0),
        ("velocity", &live.1, &again.1),
        ("calibration", &live.2, &again.2),
    ] {
        assert_eq!(a.len(), b.len(), "{name} messages");
        if let Some(k) = (0..a.len()).find(|&k| a[k] != b[k]) {
            panic!(
                "{name} message {k} differs:\nlive   {}\nreplay {}",
                a[k], b[k]
            );
        }
    }
}

/// The MCAP export's well-known channels (Foxglove's Map and 3D panels):
/// fusiond's LocationFix are its aligned positions, 10 a second; the last
/// FrameTransform is the last fix's ENU offset from the first, which follows
/// the truth's, and its rotation is fusiond's attitude; deadreckond's fixes
/// are there too.
fn mcap_views_follow_the_drive(records: &[Record], d: &common::Drive, dir: &std::path::Path) {
    use ldvnav_views::geo::{DEFAULT_RATE_HZ, FRAME_TRANSFORM, LOCATION_FIX};
    let first = std::fs::read_dir(&d.log_dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .min()
        .unwrap();
    let header = ldvnav_log::read_log(std::fs::File::open(first).unwrap())
        .unwrap()
        .header;
    let path = dir.join("drive.mcap");
    let n = loggerd::export::to_mcap(records, &header, &path, DEFAULT_RATE_HZ).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let (mut fixes, mut dr_fixes, mut poses) = (Vec::new(), 0, Vec::new());
    let (mut cal_views, mut plots) = (Vec::new(), [0u64; 4]);
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        let schema = msg
            .channel
            .schema
            .as_ref()
            .map(|s| s.name.clone())
            .unwrap_or_default();
        let v: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
        match (msg.channel.topic.as_str(), schema.as_str()) {
            ("/fusiond/location", LOCATION_FIX) => fixes.push(v),
            ("/deadreckond/location", LOCATION_FIX) => dr_fixes += 1,
            ("/tf", FRAME_TRANSFORM) => poses.push(v),
            (t, s) if ldvnav_views::plots::CHANNELS.iter().any(|c| c.topic == t) => {
                let i = ldvnav_views::plots::CHANNELS
                    .iter()
                    .position(|c| c.topic == t && c.schema == s)
                    .unwrap_or_else(|| panic!("{t} with schema {s}"));
                plots[i] += 1;
                if i == 0 {
                    cal_views.push(v);
                }
            }
            (t, _) => assert!(
                t.starts_with("/ldvnav/"),
                "unexpected channel {t} ({schema})"
            ),
        }
    }
    let nav: Vec<&NavStateMsg> = records
        .iter()
        .filter_map(|r| match r {
            Record::Nav(m) if m.flags & nav_flags::ALIGNED != 0 && m.lat_rad.is_finite() => Some(m),
            _ => None,
        })
        .collect();
    let span_s = (nav.last().unwrap().t_nav_us - nav[0].t_nav_us) as f64 * 1e-6;
    println!(
        "MCAP views: {} LocationFix (fusiond) over {span_s:.0} s, {dr_fixes} (deadreckond), {} FrameTransform",
        fixes.len(),
        poses.len()
    );
    assert_eq!(
        n.views[..3],
        [fixes.len() as u64, dr_fixes, poses.len() as u64]
    );
    assert_eq!(n.views[3..], plots);
    println!("MCAP plot channels (calibration, velocity, status, drivers): {plots:?}");
    // Every calibration view is one of fusiond's calibration messages, in
    // order, in display units; the plots of the health and drivers are there.
    let cal: Vec<&CalibrationMsg> = records
        .iter()
        .filter_map(|r| match r {
            Record::Calibration(m) => Some(m),
            _ => None,
        })
        .collect();
    assert!(!cal_views.is_empty() && cal_views.len() <= cal.len());
    let mut it = cal.iter();
    for v in &cal_views {
        let phi_x = v["phi_x_deg"]["value"].as_f64().unwrap();
        let l_bg_y = v["l_bg_y_m"]["value"].as_f64().unwrap();
        it.find(|m| {
            m.values[0] * ldvnav_views::plots::PARAMS[0].1 == phi_x && m.values[4] == l_bg_y
        })
        .expect("a calibration view that is no calibration message, or out of order");
    }
    assert!(plots[1] > 0 && plots[2] > 0 && plots[3] > 0, "{plots:?}");
    assert!((fixes.len() as f64 - span_s * DEFAULT_RATE_HZ).abs() <= 2.0);
    assert!(dr_fixes as f64 > 0.8 * span_s * DEFAULT_RATE_HZ);
    // Every fix is one of fusiond's positions, in order, with its sigmas.
    let mut it = nav.iter();
    for f in &fixes {
        let (lat, lon) = (
            f["latitude"].as_f64().unwrap(),
            f["longitude"].as_f64().unwrap(),
        );
        let m = it
            .find(|m| m.lat_rad.to_degrees() == lat && m.lon_rad.to_degrees() == lon)
            .expect("a LocationFix that is no nav message, or out of order");
        assert_eq!(
            f["position_covariance"][4].as_f64().unwrap(),
            m.sigma_pos_m[1].powi(2)
        );
    }
    let geo = |m: &NavStateMsg| nav_core::Geodetic {
        lat_rad: m.lat_rad,
        lon_rad: m.lon_rad,
        h_m: m.h_m,
    };
    let last_pose = poses.last().unwrap();
    let t = &last_pose["translation"];
    let xyz = [
        t["x"].as_f64().unwrap(),
        t["y"].as_f64().unwrap(),
        t["z"].as_f64().unwrap(),
    ];
    let last = nav.iter().rev().find(|m| {
        let e = earth::enu_offset(&geo(nav[0]), &geo(m));
        (0..3).all(|k| (e[k] - xyz[k]).abs() < 1e-9)
    });
    let last = last.expect("the last pose is a nav message's ENU offset from the first fix");
    let t0 = d.rec.imu[0].t_s;
    let truth = |m: &NavStateMsg| d.rec.truth_at(m.t_nav_us as f64 * 1e-6 + t0).pos_b;
    let e_truth = earth::enu_offset(&truth(nav[0]), &truth(last));
    let off = ((xyz[0] - e_truth[0]).powi(2) + (xyz[1] - e_truth[1]).powi(2)).sqrt();
    let moved = (e_truth[0].powi(2) + e_truth[1].powi(2)).sqrt();
    println!(
        "last pose {:.1} m from the start, {off:.2} m from the truth's",
        moved
    );
    assert!(moved > 100.0 && off < 5.0);
    let q = &last_pose["rotation"];
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q["w"].as_f64().unwrap(),
        q["x"].as_f64().unwrap(),
        q["y"].as_f64().unwrap(),
        q["z"].as_f64().unwrap(),
    ));
    let e = nav_core::rotation::euler_from_c_nb(&q.to_rotation_matrix().into_inner());
    assert!((e.yaw - last.euler_rad[2]).abs() < 1e-9 && (e.roll - last.euler_rad[0]).abs() < 1e-9);
}
