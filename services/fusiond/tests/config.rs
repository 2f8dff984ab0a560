//! The deployed example configuration parses; bad values are refused with
//! the field named; unknown fields are errors (a typo must not be ignored).
use fusiond::config::FusionConfig;

fn err(text: &str) -> String {
    FusionConfig::from_toml(text).unwrap_err().to_string()
}

const SITE: &str = "[site]\nlat_deg = 28.2\nlon_deg = 112.9\nh_m = 50.0\n";

#[test]
fn deployed_example_parses() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../deploy/config/fusiond.toml"
    ))
    .unwrap();
    let c = FusionConfig::from_toml(&text).unwrap();
    assert_eq!(c.site.static_s, 900.0);
    // Its data sheets are the defaults written out.
    assert_eq!(c.imu, fusiond::config::ImuSection::default());
    assert_eq!(c.ldv, fusiond::config::LdvSection::default());
    c.navigator().unwrap();
}

#[test]
fn bad_values_name_their_field() {
    for (extra, field) in [
        (
            "[timing]\nreorder_window_ms = -1.0\n",
            "timing.reorder_window_ms",
        ),
        ("[timing]\nmax_bridge_ms = 500.0\n", "timing.max_bridge_ms"),
        ("[filter]\nmodel = \"fancy\"\n", "filter.model"),
        ("[filter]\ngate_nis = 0.0\n", "filter.gate_nis"),
        ("[output]\nnav_divisor = 0\n", "output.nav_divisor"),
        (
            "[calibration]\nsave_period_s = nan\n",
            "calibration.save_period_s",
        ),
        ("[imu]\ngyro_scale_ppm = -1.0\n", "imu.gyro_scale_ppm"),
        ("[imu]\nbias_drift_tau_s = 0.0\n", "imu.bias_drift_tau_s"),
        ("[ldv]\nlatency_ms = 500.0\n", "ldv.latency_ms"),
        ("[imu]\naccel_scale_ppm = 50000.0\n", "imu.accel_scale_ppm"),
        ("[ldv]\nwindow_ms = nan\n", "ldv.window_ms"),
        ("[speed]\nsensor = \"wheels\"\n", "speed.sensor"),
    ] {
        let e = err(&format!("{SITE}{extra}"));
        assert!(e.contains(field), "{extra:?}: {e}");
    }
    let e = err("[site]\nlat_deg = 95.0\nlon_deg = 0.0\nh_m = 0.0\n");
    assert!(e.contains("site.lat_deg"), "{e}");
    let e = err(&format!("{SITE}[timing]\nreorder_windw_ms = 5.0\n"));
    assert!(
        e.contains("reorder_windw_ms"),
        "unknown field not named: {e}"
    );
    let e = err("[filter]\nmodel = \"carrier-centre\"\n");
    assert!(e.contains("site"), "missing section not named: {e}");
}

/// fusiond and `ldvnav calibrate` build the navigator through the same
/// settings: the same options give the same configuration, and fusiond can
/// select what the CLI can (the small-angle form).
#[test]
fn the_file_and_the_cli_build_the_same_navigator() {
    use nav_core::preset::FilterModel;
    use nav_core::settings::NavSettings;
    let text = format!("{SITE}static_s = 300.0\n[filter]\nmodel = \"paper\"\nslip_state = true\nsmall_angle = true\n");
    let file = FusionConfig::from_toml(&text).unwrap().navigator().unwrap();
    let cli = NavSettings {
        slip_state: true,
        small_angle: true,
        ..NavSettings::new(
            nav_core::Geodetic::from_deg(28.2, 112.9, 50.0),
            300.0,
            FilterModel::Paper,
        )
    }
    .navigator()
    .unwrap();
    assert_eq!(format!("{file:?}"), format!("{cli:?}"));
    assert!(!file.ldv.meas.exact_rotation && file.ldv.meas.slip_state);
    assert_eq!(file.ins.coarse_s, 20.0);
}

/// A configuration written out reads back equal (what the demo and the
/// tests write instead of formatting TOML by hand), with every field.
#[test]
fn a_written_configuration_reads_back_equal() {
    let mut c = FusionConfig::at_site(28.2, 112.9, 50.0, 55.0);
    c.filter.nhc_sigma_up_mps = Some(0.03);
    c.calibration.path = "/var/lib/ldvnav/calibration.json".into();
    let text = c.to_toml();
    assert_eq!(FusionConfig::from_toml(&text).unwrap(), c);
    assert!(
        text.contains("[timing]") && text.contains("[imu]") && text.contains("nhc_sigma_up_mps")
    );
    // The defaults at the site are what a file with only [site] gives.
    let site_only = format!("{SITE}static_s = 55.0\n");
    assert_eq!(
        FusionConfig::from_toml(&site_only).unwrap(),
        FusionConfig::at_site(28.2, 112.9, 50.0, 55.0)
    );
}
