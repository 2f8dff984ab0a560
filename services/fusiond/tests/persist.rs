//! The calibration file at start-up: a good one becomes the prior (values
//! and covariance); corrupt, foreign-model and non-covariance files are
//! refused with the reason, moved aside (the evidence survives the next
//! save) and the daemon starts from defaults.
use fusiond::persist::{apply_prior, check, load, Loaded};
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_io::store::{save, StoredCalibration};

fn good() -> StoredCalibration {
    let mut covariance = [[0.0; 8]; 8];
    for (i, row) in covariance.iter_mut().enumerate() {
        row[i] = 1e-6 * (i + 1) as f64;
    }
    covariance[3][4] = 2e-7;
    covariance[4][3] = 2e-7;
    StoredCalibration {
        model: "carrier-centre".into(),
        values: [0.005, -0.014, -3e-4, 0.0, -0.7, 0.26, 0.99, 0.18],
        covariance,
        updates: 1234,
        generation: 7,
    }
}

#[test]
fn good_file_is_the_prior() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("cal.json");
    save(&p, &good()).unwrap();
    let Loaded::Prior(c) = load(&p, LdvModelKind::CarrierCentre) else {
        panic!("refused a good file")
    };
    let mut cfg = LdvFilterConfig::default();
    apply_prior(&mut cfg, &c);
    assert_eq!(cfg.prior.l_bg_m[1], -0.7);
    let cov = cfg.prior_cov.unwrap();
    assert_eq!(cov[(3, 4)], 2e-7);
    // The diagonal gains the between-drives process noise (L.16).
    let q = nav_core::ldv_filter::BETWEEN_DRIVES_SIGMA[7];
    assert_eq!(cov[(7, 7)], 8e-6 + q * q);
}

/// (case, how to write the file, what the refusal must say).
type Case = (&'static str, Box<dyn Fn(&std::path::Path)>, &'static str);

#[test]
fn bad_files_are_set_aside() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<Case> = vec![
        (
            "garbage",
            Box::new(|p| std::fs::write(p, b"\x00\x01not json").unwrap()),
            "JSON",
        ),
        (
            "truncated",
            Box::new(|p| {
                let t = nav_io::store::to_text(&good());
                std::fs::write(p, &t[..t.len() / 2]).unwrap()
            }),
            "JSON",
        ),
        (
            "foreign model",
            Box::new(|p| {
                let mut c = good();
                c.model = "traditional".into();
                save(p, &c).unwrap()
            }),
            "model",
        ),
        (
            "not PSD",
            Box::new(|p| {
                let mut c = good();
                c.covariance[0][1] = 1e-3;
                c.covariance[1][0] = 1e-3;
                save(p, &c).unwrap()
            }),
            "positive semi-definite",
        ),
        (
            "asymmetric",
            Box::new(|p| {
                let mut c = good();
                c.covariance[0][1] = 1e-7;
                save(p, &c).unwrap()
            }),
            "symmetric",
        ),
    ];
    for (name, write, why) in cases {
        let p = dir.path().join(format!("{}.json", name.replace(' ', "_")));
        write(&p);
        match load(&p, LdvModelKind::CarrierCentre) {
            Loaded::SetAside { reason, moved_to } => {
                assert!(reason.contains(why), "{name}: {reason}");
                let m = moved_to.expect("moved aside");
                assert!(m.exists() && !p.exists(), "{name}: not moved");
                assert!(m.to_string_lossy().ends_with(".bad-0"));
            }
            other => panic!("{name}: accepted ({other:?})"),
        }
    }
    assert!(check(&good(), LdvModelKind::Traditional).is_err());
    assert!(matches!(
        load(&dir.path().join("none.json"), LdvModelKind::CarrierCentre),
        Loaded::Missing
    ));
    assert!(matches!(
        load(std::path::Path::new(""), LdvModelKind::CarrierCentre),
        Loaded::Disabled
    ));
}
