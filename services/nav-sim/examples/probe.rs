use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::family::{self, Car};
use nav_sim::{drives, simulate};
fn main() {
    let seed: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let what = std::env::args().nth(2).unwrap_or_default();
    let mut cfg = family::sim_config(seed, Car::Realistic);
    let d = &mut cfg.dynamics;
    for w in what.split(',') {
        match w {
            "noslip" => d.slip_rad_per_mps2 = 0.0,
            "nolag" => {
                d.slip_lag_s = 0.0;
                d.slip_relax_m = 0.0
            }
            "noroll" => d.roll_rad_per_mps2 = 0.0,
            "noaxis" => d.roll_axis_below_m = 0.0,
            "nopitch" => d.pitch_rad_per_mps2 = 0.0,
            "staticpitch" => d.pitch_freq_hz = 0.0,
            "ideal" => *d = Default::default(),
            "nopc" => {
                d.pitch_centre_fwd_m = 0.0;
                d.pitch_centre_below_m = 0.0
            }
            "nopcz" => d.pitch_centre_below_m = 0.0,
            "noraxis" => {
                d.roll_axis_below_m = 0.25;
                d.roll_axis_right_m = 0.0
            }
            "noroad" => d.road = Default::default(),
            "noroadroll" => d.road.roll_rms_rad = 0.0,
            "noroadpitch" => d.road.pitch_rms_rad = 0.0,
            "nocamber" => d.road.camber_rms_rad = 0.0,
            "noheave" => d.road.heave_rms_mps = 0.0,
            "nolat" => d.road.lateral_rms_mps = 0.0,
            w if w.starts_with("lat=") => {
                d.road.lateral_rms_mps = w[4..].parse().expect("lat=M_PER_S")
            }
            w if w.starts_with("roadpitch=") => {
                // roadpitch=DEG: the road's pitch noise rms, deg (with `ideal` first: alone).
                d.road.pitch_rms_rad = w[10..].parse::<f64>().expect("roadpitch=DEG").to_radians()
            }
            w if w.starts_with("pitchhz=") => {
                // pitchhz=HZ: the suspension's pitch mode (0: static, as `staticpitch`).
                d.pitch_freq_hz = w[8..].parse().expect("pitchhz=HZ")
            }
            w if w.starts_with("lag=") => {
                d.slip_lag_s = w[4..].parse().expect("lag=SECONDS");
                d.slip_relax_m = 0.0
            }
            w if w.starts_with("relax=") => d.slip_relax_m = w[6..].parse().expect("relax=METRES"),
            "norr" => {
                d.road.roll_rms_rad = 0.0;
                d.road.pitch_rms_rad = 0.0
            }
            _ => {}
        }
    }
    if what.contains("cleanimu") {
        cfg.imu = nav_sim::ImuErrors::none();
    }
    if what.contains("noldvnoise") {
        cfg.ldv.noise_frac = 0.0;
    }
    if what.contains("ldvoffset") {
        cfg.ldv.t_offset_s = 0.0023;
    }
    if what.contains("nomis") {
        cfg.ldv.phi_x = 0.0;
        cfg.ldv.phi_z = 0.0;
    }
    if what.contains("nolever") {
        cfg.l_bg_m = nav_core::Vec3::zeros();
        cfg.l_mg_m = nav_core::Vec3::zeros();
    }
    if let Some(w) = what.split(',').find(|w| w.starts_with("outliers=")) {
        // outliers=PROB/SIZE_MPS: the LDV's outliers (random sign), with
        // dropouts of 3 s every 120 s from 400 s (the beam losing the road).
        let (p, m) = w[9..].split_once('/').expect("outliers=PROB/SIZE_MPS");
        cfg.ldv_faults = nav_sim::LdvFaults {
            first_dropout_s: 400.0,
            dropout_every_s: 120.0,
            dropout_len_s: 3.0,
            outlier_prob: p.parse().expect("PROB"),
            outlier_mps: m.parse().expect("SIZE_MPS"),
        };
    }
    if what.contains("nobias") {
        cfg.imu.gyro_bias_b = Default::default();
        cfg.imu.accel_bias_b = Default::default();
    }
    println!("{:?}", cfg.dynamics.describe());
    let roll = if what.contains("ideal") {
        0.4f64.to_radians()
    } else {
        0.0
    };
    let prof = if what.contains("straight") {
        drives::straight_drive(900.0, 600.0, 30.0)
    } else if what.contains("paperdrive") {
        drives::paper_drive(30.0)
    } else if what.contains("tier") {
        drives::town_drive(seed, 300.0, 900.0, roll)
    } else {
        drives::town_drive(seed, 900.0, 1500.0, roll)
    };
    let rec = simulate(&prof, &cfg);
    let mut ins = nav_core::InsConfig::new(rec.config.start);
    ins.static_s = if what.contains("tier") { 300.0 } else { 900.0 };
    ins.coarse_s = nav_core::settings::coarse_s_for(ins.static_s);
    let mut nav = nav_core::navigator::Navigator::new(nav_core::navigator::NavigatorConfig {
        ins,
        ldv: {
            let mut c =
                family::with_mc_prior(if what.contains("paper,") || what.ends_with("paper") {
                    LdvFilterConfig::paper()
                } else {
                    LdvFilterConfig::default()
                });
            if what.contains("nodrift") {
                nav_core::spec::SensorSpec::no_drift()
                    .apply(&mut c)
                    .unwrap();
            }
            if what.contains("nozupt") {
                c.min_speed_mps = 0.0;
            }
            if what.contains("norownoise") {
                c.row_noise.enabled = false;
            }
            if what.contains("notime") {
                c.timing.estimate = false;
                c.timing.ins_window_s = 0.0;
            }
            if what.contains("nowhiten") {
                c.row_noise.whiten = nav_core::row_whiten::WhitenConfig::off();
            }
            if let Some(w) = what.split(',').find(|w| w.starts_with("slipdist=")) {
                c.prior_sigma.slip_dist = w[9..].parse::<f64>().expect("slipdist=DEG").to_radians();
            }
            if what.contains("slipindep") {
                c.prior_sigma.slip_prior = nav_core::calib::SlipPrior::Independent;
            }
            if what.contains("rollest") {
                c.roll_axis_consider = false;
            }
            if what.contains("per2") {
                c.readings_per_update = 2;
            }
            if what.contains("noimustates") {
                c.imu = nav_core::imu_scale::ImuSpec::off();
            }
            c
        },
    })
    .unwrap();
    nav_sim::replay::replay(&rec, &mut nav, |_, _| {});
    let r = family::judge_state(seed, Car::Realistic, &cfg, nav.state(), rec.distance_m());
    let z: Vec<String> = (0..9)
        .map(|k| format!("{}={:+.1}", family::NAMES[k], r.err[k] / r.sigma[k]))
        .collect();
    println!(
        "{what}: l_bg_y err {:+.2} mm sigma {:.2} mm | {}",
        r.err[4] * 1e3,
        r.sigma[4] * 1e3,
        z.join(" ")
    );
    let cn = nav.state().counters;
    println!(
        "dk err {:+.3e} sigma {:.3e} | readings {} gated {} lockouts {}",
        r.err[2], r.sigma[2], cn.updates, cn.rejected, cn.lockouts
    );
    println!(
        "l_bg_x err {:+.1} mm sigma {:.1} mm; l_bg_z err {:+.1} sigma {:.1} mm",
        r.err[3] * 1e3,
        r.sigma[3] * 1e3,
        r.err[5] * 1e3,
        r.sigma[5] * 1e3
    );
    println!(
        "car {:?} +/- {:?}",
        r.state.cal.car_array(),
        r.state.car_sigma
    );
    let rn = r.state.row_noise;
    println!(
        "rows factor {:.2?}, per block length {:?} s: {:.2?}",
        rn.factor,
        nav_core::row_noise::RowNoiseConfig::default().block_s,
        rn.scale_factor
    );
}
