//! Calibration persistence: round trip, atomic replacement, corrupt and
//! foreign files refused with the file and field named and set aside.
use nav_io::store::{load, save, set_aside, StoredCalibration};

fn cal(gen: u64) -> StoredCalibration {
    let mut cov = [[0.0; 8]; 8];
    for (i, row) in cov.iter_mut().enumerate() {
        row[i] = 1e-6 * (i + 1) as f64;
    }
    cov[3][6] = 1.7e-3;
    cov[6][3] = 1.7e-3;
    StoredCalibration {
        model: "carrier-centre".into(),
        values: [
            0.324f64.to_radians(),
            -0.832f64.to_radians(),
            -3e-4,
            0.0,
            -0.7,
            0.26,
            0.99,
            0.18,
        ],
        covariance: cov,
        updates: 146_270,
        generation: gen,
    }
}

#[test]
fn round_trip_and_atomic_replace() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("calibration.json");
    save(&p, &cal(1)).unwrap();
    assert_eq!(load(&p).unwrap(), cal(1), "values must round-trip exactly");
    save(&p, &cal(2)).unwrap();
    assert_eq!(load(&p).unwrap().generation, 2);
    // No temporary file is left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // A crash before the rename leaves a stray temporary file and the old
    // file intact: the old calibration is what loads.
    std::fs::write(
        dir.path().join(".calibration.json.tmp"),
        "{\"format\": \"ldvnav-cali",
    )
    .unwrap();
    assert_eq!(load(&p).unwrap().generation, 2);
    save(&p, &cal(3)).unwrap();
    assert_eq!(load(&p).unwrap().generation, 3);
}

#[test]
fn corrupt_and_foreign_files_are_refused_and_set_aside() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("calibration.json");
    let cases: [(&str, &str); 6] = [
        ("{\"format\": \"ldvnav-calibration\", \"vers", "not JSON"),
        ("{\"format\": \"something-else\", \"version\": 1}", "format"),
        ("{\"format\": \"ldvnav-calibration\", \"version\": 7}", "version"),
        ("{\"format\": \"ldvnav-calibration\", \"version\": 1, \"model\": \"x\", \"generation\": 1, \"updates\": 1, \"values\": [1,2,3,4,5,6,7,8], \"covariance\": [[1,0,0,0,0,0,0,0],[0,1,0,0,0,0,0,0],[0,0,1,0,0,0,0,0],[0,0,0,1,0,0,0,0],[0,0,0,0,1,0,0,0],[0,0,0,0,0,1,0,0],[0,0,0,0,0,0,1,0],[0,0,0,0,0,0,0,1]]}", "model"),
        ("{\"format\": \"ldvnav-calibration\", \"version\": 1, \"model\": \"carrier-centre\", \"generation\": 1, \"updates\": 1, \"values\": [1,2,3], \"covariance\": []}", "values"),
        ("{\"format\": \"ldvnav-calibration\", \"version\": 1, \"model\": \"carrier-centre\", \"generation\": 1, \"updates\": 1, \"values\": [1,2,3,4,5,6,7,8], \"covariance\": [[-1,0,0,0,0,0,0,0],[0,1,0,0,0,0,0,0],[0,0,1,0,0,0,0,0],[0,0,0,1,0,0,0,0],[0,0,0,0,1,0,0,0],[0,0,0,0,0,1,0,0],[0,0,0,0,0,0,1,0],[0,0,0,0,0,0,0,1]]}", "covariance"),
    ];
    for (text, field) in cases {
        std::fs::write(&p, text).unwrap();
        let e = load(&p).unwrap_err().to_string();
        assert!(
            e.contains("calibration.json") && e.contains(field),
            "{field}: {e}"
        );
    }
    let aside = set_aside(&p).unwrap();
    assert!(aside.to_string_lossy().ends_with(".bad-0") && !p.exists());
    save(&p, &cal(1)).unwrap();
    assert_eq!(load(&p).unwrap().generation, 1);
}
