use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::navigator::{Navigator, NavigatorConfig};
use nav_core::InsConfig;
use nav_sim::{drives, replay::replay, simulate, SimConfig};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let seed: u64 = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(1);
    let mut cfg = SimConfig::paper(seed);
    if a.iter().any(|x| x == "clean") {
        cfg.imu = nav_sim::ImuErrors::none();
    }
    if a.iter().any(|x| x == "nonoise") {
        cfg.imu.arw = 0.0;
        cfg.imu.vrw = 0.0;
        cfg.ldv.noise_frac = 0.0;
    }
    if a.iter().any(|x| x == "nolever") {
        cfg.l_bg_m = nav_core::Vec3::zeros();
        cfg.l_mg_m = nav_core::Vec3::zeros();
    }
    if a.iter().any(|x| x == "nomis") {
        cfg.ldv.phi_x = 0.0;
        cfg.ldv.phi_z = 0.0;
    }
    if a.iter().any(|x| x == "nodk") {
        cfg.ldv.dk = 0.0;
    }
    if a.iter().any(|x| x == "susp") {
        cfg.dynamics.pitch_rad_per_mps2 = 0.3f64.to_radians();
        cfg.dynamics.heave_amp_m = 0.005;
        cfg.dynamics.heave_freq_hz = 1.5;
    }
    if a.iter().any(|x| x == "faults") {
        cfg.ldv_faults = nav_sim::LdvFaults {
            first_dropout_s: 950.0,
            dropout_every_s: 120.0,
            dropout_len_s: 3.0,
            outlier_prob: 0.002,
            outlier_mps: 0.5,
        };
    }
    if a.iter().any(|x| x == "offset") {
        cfg.ldv.t_offset_s = 0.0023;
    }
    if a.iter().any(|x| x == "slip") {
        cfg.dynamics.slip_rad_per_mps2 = 0.2f64.to_radians();
    }
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let mut lc = LdvFilterConfig::default();
    if a.iter().any(|x| x == "trad") {
        lc.meas.model = LdvModelKind::Traditional;
    }
    if a.iter().any(|x| x == "slipstate") {
        lc.meas.slip_state = true;
    }
    if a.iter().any(|x| x == "pitchstate") {
        lc.meas.pitch_state = true;
    }
    if a.iter().any(|x| x == "small") {
        lc.meas.exact_rotation = false;
    }
    if a.iter().any(|x| x == "norw") {
        lc.noise.accel_bias_rw = 0.0;
        lc.noise.gyro_bias_rw = 0.0;
    }
    if a.iter().any(|x| x == "lownhc") {
        lc.nhc_sigma_lat_mps = 0.005;
        lc.nhc_sigma_up_mps = 0.005;
    }
    if a.iter().any(|x| x == "priortrue") {
        lc.prior = nav_core::calib::LdvCalibration {
            dk: cfg.ldv.dk,
            phi_x: cfg.ldv.phi_x,
            phi_z: cfg.ldv.phi_z,
            l_bg_m: cfg.l_bg_m,
            l_mg_x: cfg.l_mg_m[0],
            l_mg_z: cfg.l_mg_m[2],
            slip: 0.0,
            pitch_c: 0.0,
        };
    }
    let mut nav = Navigator::new(NavigatorConfig {
        ins: InsConfig::new(cfg.start),
        ldv: lc,
    })
    .unwrap();
    let t0 = std::time::Instant::now();
    let trace = a.iter().any(|x| x == "trace");
    let errs = replay(&rec, &mut nav, |k, n| {
        if trace
            && ((k + 1) % 10000 == 0 && k > 180000
                || (a.iter().any(|x| x == "fine")
                    && (k + 1) % 200 == 0
                    && (185000..200000).contains(&k)))
        {
            let st = n.state();
            let tr = &rec.truth[k + 1];
            let att = nav_core::rotation::mat_to_rotvec(&(st.nav.c_nb() * tr.c_nb.transpose()));
            let sg = st.cal_sigma;
            println!(
                "sig lbgy {:.3} lbgz {:.3} lmgz {:.3} lbgy_est {:.3} phiz {:.3}",
                sg[4],
                sg[5],
                sg[7],
                st.cal.l_bg_m[1],
                st.cal.phi_z.to_degrees()
            );
            println!("t={:.0} v={:.1} dk={:+.3e} lbgz={:+.3} lmgz={:+.3} dv={:+.1e},{:+.1e},{:+.1e} att\"={:+.1},{:+.1},{:+.1} nis={:.2}", tr.t_s, tr.speed_mps, st.cal.dk, st.cal.l_bg_m[2], st.cal.l_mg_z, (st.nav.v_n-tr.v_b_n)[0], (st.nav.v_n-tr.v_b_n)[1], (st.nav.v_n-tr.v_b_n)[2], att[0].to_degrees()*3600., att[1].to_degrees()*3600., att[2].to_degrees()*3600., st.last_nis);
        }
    });
    let el = t0.elapsed().as_secs_f64();
    let st = nav.state();
    let tr = [
        cfg.ldv.phi_x,
        cfg.ldv.phi_z,
        cfg.ldv.dk,
        cfg.l_bg_m[0],
        cfg.l_bg_m[1],
        cfg.l_bg_m[2],
        cfg.l_mg_m[0],
        cfg.l_mg_m[2],
    ];
    let names = [
        "phi_x", "phi_z", "dk", "l_bg_x", "l_bg_y", "l_bg_z", "l_mg_x", "l_mg_z",
    ];
    let est = st.cal.as_array();
    for i in 0..8 {
        let sc = if i < 2 {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        println!(
            "{:7} est {:+.6} true {:+.6} err {:+.2e} sigma {:.2e} ({:.1} sig) conv {}",
            names[i],
            est[i] * sc,
            tr[i] * sc,
            (est[i] - tr[i]) * sc,
            st.cal_sigma[i] * sc,
            (est[i] - tr[i]) / st.cal_sigma[i],
            st.converged[i]
        );
    }
    let c = st.cal_cov;
    let comb = est[6] - est[3] - (tr[6] - tr[3]);
    let sc = (c[(6, 6)] + c[(3, 3)] - 2.0 * c[(3, 6)]).sqrt();
    println!("l_mg_x-l_bg_x err {:+.2e} sigma {:.2e}", comb, sc);
    println!(
        "slip {:.4} deg/mps2 sigma {:.4}; pitch_c {:.4} sigma {:.4}",
        st.cal.slip.to_degrees(),
        st.slip_sigma.to_degrees(),
        st.cal.pitch_c.to_degrees(),
        st.pitch_c_sigma.to_degrees()
    );
    println!("{:?} errors {} time {:.2}s", st.counters, errs, el);
    let tre = rec.truth.last().unwrap();
    println!(
        "final pos err {:.3} m",
        nav_core::earth::horizontal_distance(&tre.pos_b, &st.nav.pos)
    );
}
