//! Round trips, gzip, KF-GINS axis change and error reporting.
use nav_core::{ImuIncrement, Vec3};
use nav_io::*;
use std::io::Write;

fn sample_imu() -> Vec<ImuIncrement> {
    (1..=50)
        .map(|k| {
            let t = 1000.0 + k as f64 * 0.005;
            ImuIncrement::from_rates(
                t,
                0.005,
                Vec3::new(1e-5 * k as f64, -0.01, 0.3),
                Vec3::new(0.1, 1.0 / 3.0, 9.79),
            )
        })
        .collect()
}

#[test]
fn imu_csv_round_trip_plain_and_gz() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["imu.csv", "imu.csv.gz"] {
        let p = dir.path().join(name);
        let imu = sample_imu();
        write_imu_csv(&p, &imu).unwrap();
        let back = read_imu_csv(&p).unwrap();
        assert_eq!(back.len(), imu.len());
        for (a, b) in imu.iter().zip(&back) {
            assert_eq!(a.t_s, b.t_s);
            assert!((a.dt_s - b.dt_s).abs() < 1e-9);
            // The text holds the rates exactly; dt comes back from the time column.
            assert!(
                (a.d_theta_b / a.dt_s - b.d_theta_b / b.dt_s).norm()
                    <= 1e-15 * (a.d_theta_b / a.dt_s).norm()
            );
            assert!(
                (a.d_v_b / a.dt_s - b.d_v_b / b.dt_s).norm() <= 1e-15 * (a.d_v_b / a.dt_s).norm()
            );
        }
    }
    // gzip is detected by content, not by name.
    let p = dir.path().join("imu.csv.gz");
    let q = dir.path().join("renamed.csv");
    std::fs::copy(&p, &q).unwrap();
    assert_eq!(read_imu_csv(&q).unwrap().len(), 50);
}

#[test]
fn kfgins_axes_become_rfu() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("k.txt");
    let mut f = std::fs::File::create(&p).unwrap();
    // time, dtheta (F, R, D), dv (F, R, D)
    writeln!(f, "100.000 1e-4 2e-4 3e-4 0.01 0.02 -0.049").unwrap();
    writeln!(f, "100.005 1e-4 2e-4 3e-4 0.01 0.02 -0.049").unwrap();
    drop(f);
    let v = read_kfgins(&p).unwrap();
    assert_eq!(v.len(), 2);
    assert_eq!(v[1].d_theta_b, Vec3::new(2e-4, 1e-4, -3e-4));
    assert_eq!(v[1].d_v_b, Vec3::new(0.02, 0.01, 0.049));
    assert!((v[1].dt_s - 0.005).abs() < 1e-12);
    assert_eq!(read_imu(&p, "kfgins".parse().unwrap()).unwrap(), v);
}

#[test]
fn malformed_lines_name_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ldv.csv");
    std::fs::write(&p, "t,v\n0.01,1.0\n# comment\n\n0.02,abc\n").unwrap();
    let e = read_ldv_csv(&p).unwrap_err().to_string();
    assert!(
        e.contains("ldv.csv:5") && e.contains("'v'") && e.contains("abc"),
        "{e}"
    );

    std::fs::write(&p, "0.01,1.0\n0.02\n").unwrap();
    let e = read_ldv_csv(&p).unwrap_err().to_string();
    assert!(
        e.contains(":2") && e.contains("'v'") && e.contains("missing"),
        "{e}"
    );

    std::fs::write(&p, "0.01,1.0\n0.01,1.0\n").unwrap();
    let e = read_ldv_csv(&p).unwrap_err().to_string();
    assert!(e.contains(":2") && e.contains("'t'"), "{e}");

    std::fs::write(&p, "0.01,1.0,7\n").unwrap();
    assert!(read_ldv_csv(&p).unwrap_err().to_string().contains("extra"));

    std::fs::write(&p, "0.01,NaN\n").unwrap();
    assert!(read_ldv_csv(&p)
        .unwrap_err()
        .to_string()
        .contains("not finite"));

    let r = dir.path().join("ref.csv");
    std::fs::write(&r, "t,lat_deg,lon_deg,h_m\n0,95,0,0\n").unwrap();
    let e = read_reference_csv(&r).unwrap_err().to_string();
    assert!(e.contains("lat_deg") && e.contains(":2"), "{e}");

    let i = dir.path().join("imu.csv");
    std::fs::write(&i, "0,0,0,0,0,0,9.8\n0.005,0,0,x,0,0,9.8\n").unwrap();
    let e = read_imu_csv(&i).unwrap_err().to_string();
    assert!(e.contains("imu.csv:2") && e.contains("'gz'"), "{e}");

    let missing = dir.path().join("nope.csv");
    assert!(read_imu_csv(&missing)
        .unwrap_err()
        .to_string()
        .contains("nope.csv"));
}

#[test]
fn ldv_and_reference_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let l = dir.path().join("l.csv.gz");
    let rows: Vec<LdvRow> = (1..100)
        .map(|k| LdvRow {
            t_s: k as f64 * 0.01 + 0.0023,
            speed_mps: 12.345678901234 * k as f64,
        })
        .collect();
    write_ldv_csv(&l, &rows).unwrap();
    assert_eq!(read_ldv_csv(&l).unwrap(), rows);
    let r = dir.path().join("r.csv");
    let refs: Vec<RefRow> = (0..10)
        .map(|k| RefRow {
            t_s: k as f64 * 0.1,
            pos: nav_core::Geodetic::from_deg(28.2 + 1e-6 * k as f64, 112.9, 50.0),
        })
        .collect();
    write_reference_csv(&r, &refs).unwrap();
    let back = read_reference_csv(&r).unwrap();
    for (a, b) in refs.iter().zip(&back) {
        assert!(
            (a.pos.lat_rad - b.pos.lat_rad).abs() < 1e-15 && (a.pos.h_m - b.pos.h_m).abs() < 1e-12
        );
    }
}
