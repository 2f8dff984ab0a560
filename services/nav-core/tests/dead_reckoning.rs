//! Dead reckoning as the paper evaluates it, on the 40-minute drive: the three
//! variants with the estimated calibration, and `full` with the true one.
mod common;
use common::*;
use nav_core::calib::LdvCalibration;
use nav_core::dr::{DeadReckoner, DrMetrics, DrVariant};
use nav_core::navigator::{Navigator, NavigatorConfig};
use nav_core::{earth, InsConfig, NavState, Phase};
use nav_sim::{drives, replay::replay, simulate, SimConfig};

#[test]
fn dr_with_estimated_calibration_matches_true_and_full_beats_scale_misalignment() {
    let cfg = SimConfig::paper(1);
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let ldv_cfg = cc(false, false);
    let mut nav = Navigator::new(NavigatorConfig {
        ins: InsConfig::new(cfg.start),
        ldv: ldv_cfg,
    })
    .unwrap();
    let mut init: Option<(NavState, nav_core::Vec3)> = None;
    replay(&rec, &mut nav, |_, n| {
        let st = n.state();
        if init.is_none() && st.phase == Phase::Navigating {
            init = Some((st.nav, st.bias_g_b));
        }
    });
    let est = nav.state().cal;
    let (init, bias_g) = init.expect("alignment finished");
    let t = truth8(&cfg);
    let truth = LdvCalibration {
        phi_x: t[0],
        phi_z: t[1],
        dk: t[2],
        l_bg_m: cfg.l_bg_m,
        l_mg_x: t[6],
        l_mg_z: t[7],
        ..Default::default()
    };
    // DR starts at the alignment attitude, at rest at the known position.
    let start = NavState {
        pos: rec.truth_at(init.t_s).pos_b,
        ..init
    };
    let mut drs: Vec<DeadReckoner> = DrVariant::ALL
        .iter()
        .map(|&v| DeadReckoner::new(start, bias_g, &est, v, ldv_cfg.meas))
        .collect();
    drs.push(DeadReckoner::new(
        start,
        bias_g,
        &truth,
        DrVariant::Full,
        ldv_cfg.meas,
    ));
    let mut m = [DrMetrics::default(); 4];
    let k0 = rec
        .imu
        .iter()
        .position(|s| s.t_s > init.t_s + 1e-9)
        .unwrap();
    let mut j = rec.ldv.iter().position(|l| l.t_s > init.t_s).unwrap();
    for (k, s) in rec.imu.iter().enumerate().skip(k0) {
        while j < rec.ldv.len() && rec.ldv[j].t_s <= s.t_s {
            drs.iter_mut()
                .for_each(|d| d.push_ldv(rec.ldv[j].speed_mps));
            j += 1;
        }
        drs.iter_mut().for_each(|d| d.push_imu(s));
        if (k + 1) % 20 == 0 {
            let tr = &rec.truth[k + 1];
            for (i, d) in drs.iter().enumerate() {
                m[i].push(earth::horizontal_distance(&tr.pos_b, &d.state().pos));
            }
        }
    }
    let dist = drs[2].distance_m();
    let names = [
        "raw",
        "scale_misalignment",
        "full",
        "full (true calibration)",
    ];
    for (i, n) in names.iter().enumerate() {
        println!(
            "{n:<24} RMS {:7.3} m  max {:7.3} m  final {:7.3} m  ({:.4} % of {:.1} km)",
            m[i].rms_m(),
            m[i].max_m,
            m[i].final_m,
            100.0 * m[i].final_m / dist,
            dist / 1e3
        );
    }
    assert!(
        m[2].rms_m() < m[1].rms_m(),
        "full must beat scale_misalignment"
    );
    assert!(
        m[1].rms_m() < m[0].rms_m(),
        "scale_misalignment must beat raw"
    );
    let rel = (m[2].rms_m() - m[3].rms_m()).abs() / m[3].rms_m();
    println!(
        "full with estimated vs true calibration: {:.1} % apart",
        100.0 * rel
    );
    assert!(rel < 0.10);
}
