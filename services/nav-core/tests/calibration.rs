//! The calibration against known truth on the simulator's 40-minute drives
//! with the paper's parameter values (the calibration issue's "Show" list).
mod common;
use common::*;
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::{drives, simulate, LdvFaults, SimConfig, VehicleDynamics};

fn all_pass(v: Vec<Vec<String>>) {
    let bad: Vec<String> = v.into_iter().flatten().collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn perfect_nhc_car_three_seeds_within_bounds() {
    let prof = drives::paper_drive(30.0);
    let out: Vec<Vec<String>> = std::thread::scope(|s| {
        let h: Vec<_> = [1u64, 2, 3]
            .iter()
            .map(|&seed| {
                let prof = &prof;
                s.spawn(move || {
                    let cfg = SimConfig::paper(seed);
                    let rec = simulate(prof, &cfg);
                    let st = run(&rec, 900.0, cc(false, false));
                    judge(&format!("seed {seed}"), &st, &truth8(&cfg), 1.0)
                })
            })
            .collect();
        h.into_iter().map(|j| j.join().unwrap()).collect()
    });
    all_pass(out);
}

#[test]
fn slip_biases_l_bg_y_unless_the_slip_state_is_on() {
    let mut cfg = SimConfig::paper(1);
    cfg.dynamics.slip_rad_per_mps2 = 0.2f64.to_radians();
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let t = truth8(&cfg);
    let (without, with) = std::thread::scope(|s| {
        let a = s.spawn(|| run(&rec, 900.0, cc(false, false)));
        let b = s.spawn(|| run(&rec, 900.0, cc(true, false)));
        (a.join().unwrap(), b.join().unwrap())
    });
    let bias = without.cal.l_bg_m[1] - t[4];
    println!(
        "without slip state: l_bg_y off by {:+.1} mm ({:.0} sigma), {} gated",
        bias * 1e3,
        bias / without.cal_sigma[4],
        without.counters.rejected
    );
    assert!(
        bias.abs() > 0.1,
        "slip should bias l_bg_y without the slip state, got {bias}"
    );
    println!(
        "with slip state: slip {:.4} +/- {:.4} deg per m/s^2 (true 0.2)",
        with.cal.slip.to_degrees(),
        with.car_sigma[0].to_degrees()
    );
    assert!((with.cal.slip - cfg.dynamics.slip_rad_per_mps2).abs() < 3.0 * with.car_sigma[0]);
    all_pass(vec![judge("slip state on", &with, &t, 2.0)]);
}

#[test]
fn realistic_car_with_slip_suspension_dropouts_outliers_and_offset_clock() {
    let mut cfg = SimConfig::paper(4);
    cfg.dynamics = VehicleDynamics {
        slip_rad_per_mps2: 0.25f64.to_radians(),
        pitch_rad_per_mps2: 0.3f64.to_radians(),
        heave_amp_m: 0.004,
        heave_freq_hz: 1.5,
        ..VehicleDynamics::default()
    };
    cfg.ldv_faults = LdvFaults {
        first_dropout_s: 950.0,
        dropout_every_s: 120.0,
        dropout_len_s: 3.0,
        outlier_prob: 0.002,
        outlier_mps: 0.5,
    };
    cfg.ldv.t_offset_s = 0.0023;
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let st = run(&rec, 900.0, cc(true, true));
    let moving = rec.ldv.iter().filter(|l| l.speed_mps > 0.5).count() as f64;
    let gated = st.counters.rejected as f64;
    println!(
        "gated {gated} of {moving} moving samples ({:.2} %; outliers injected at 0.2 %)",
        100.0 * gated / moving
    );
    // The gate takes the outliers, not the manoeuvres.
    assert!(
        gated > 0.0015 * moving && gated < 0.004 * moving,
        "gated {gated} of {moving}"
    );
    assert!((st.cal.pitch_c - cfg.dynamics.pitch_rad_per_mps2).abs() < 3.0 * st.car_sigma[1]);
    all_pass(vec![judge("realistic car", &st, &truth8(&cfg), 2.0)]);
}

#[test]
fn traditional_model_is_biased_on_the_same_drive() {
    let cfg = SimConfig::paper(2);
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let mut trad = LdvFilterConfig::paper();
    trad.meas.model = LdvModelKind::Traditional;
    let (c, t) = std::thread::scope(|s| {
        let a = s.spawn(|| run(&rec, 900.0, cc(false, false)));
        let b = s.spawn(|| run(&rec, 900.0, trad));
        (a.join().unwrap(), b.join().unwrap())
    });
    let truth = truth8(&cfg);
    // The traditional model's lever arm is O_b -> O_m in m axes.
    let l_mb = cfg.l_mg_m - cfg.l_bg_m;
    println!(
        "{:<14} {:>14} {:>14} {:>14}",
        "", "carrier-centre", "traditional", "truth"
    );
    for i in 0..3 {
        let k = if i < 2 {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        println!(
            "{:<14} {:>+14.6} {:>+14.6} {:>+14.6}",
            NAMES[i],
            c.cal.as_array()[i] * k,
            t.cal.as_array()[i] * k,
            truth[i] * k
        );
    }
    for (i, n) in ["x", "y", "z"].iter().enumerate() {
        println!(
            "lever {n:<8} {:>+14.4} {:>+14.4} {:>+14.4} (traditional: O_b->O_m, sigma {:.1e})",
            c.cal.l_bg_m[i],
            t.cal.l_bg_m[i],
            l_mb[i],
            t.cal_sigma[3 + i]
        );
    }
    // The carrier-centre model is right...
    all_pass(vec![judge("carrier-centre", &c, &truth, 1.0)]);
    // ...and the traditional one reports a precise, wrong forward lever arm:
    // for a 1-D sensor the lateral NHC it assumes at O_m does not hold.
    let err_y = t.cal.l_bg_m[1] - l_mb[1];
    println!(
        "traditional forward lever arm off by {err_y:+.3} m at {:.0} sigma",
        err_y / t.cal_sigma[4]
    );
    assert!(err_y.abs() > 0.5 && err_y.abs() > 100.0 * t.cal_sigma[4]);
    assert!(
        !t.converged[6] && !t.converged[7],
        "states outside the traditional model must not be reported converged"
    );
}

#[test]
fn straight_drive_leaves_lever_arms_unobserved() {
    let cfg = SimConfig::paper(5);
    let rec = simulate(&drives::straight_drive(900.0, 600.0, 30.0), &cfg);
    let st = run(&rec, 900.0, cc(false, false));
    let s0 = LdvFilterConfig::paper().prior_sigma.lever;
    #[allow(clippy::needless_range_loop)] // i indexes three parallel arrays
    for i in 3..8 {
        println!(
            "{}: sigma {:.3} m (prior {s0} m)",
            NAMES[i], st.cal_sigma[i]
        );
        assert!(
            st.cal_sigma[i] > 0.9 * s0,
            "{} sigma shrank to {} on a straight drive",
            NAMES[i],
            st.cal_sigma[i]
        );
        assert!(!st.converged[i]);
    }
    // Scale factor and pitch misalignment are still seen (speed, vertical NHC).
    println!(
        "dk sigma {:.2e}, phi_x sigma {:.2e} deg",
        st.cal_sigma[2],
        st.cal_sigma[0].to_degrees()
    );
    assert!(st.cal_sigma[2] < 1e-4);
}

#[test]
fn covariance_stays_symmetric_positive_semidefinite() {
    use nav_core::navigator::{Navigator, NavigatorConfig};
    use nav_sim::replay::replay;
    let mut cfg = SimConfig::paper(8);
    cfg.dynamics.slip_rad_per_mps2 = 0.2f64.to_radians();
    cfg.ldv.t_offset_s = 0.0037;
    let rec = simulate(&drives::short_drive(60.0, -70.0), &cfg);
    let mut ins = nav_core::InsConfig::new(cfg.start);
    ins.static_s = 60.0;
    ins.coarse_s = 4.0;
    let mut nav = Navigator::new(NavigatorConfig {
        ins,
        ldv: cc(true, true),
    })
    .unwrap();
    let mut checked = 0;
    replay(&rec, &mut nav, |k, n| {
        if k % 200 == 0 {
            if let Some(p) = n.covariance() {
                let asym = (p - p.transpose()).abs().max();
                assert!(asym == 0.0, "P not symmetric at epoch {k}: {asym}");
                let eig = p.symmetric_eigenvalues();
                let min = eig.min();
                // Allow round-off relative to the largest variance.
                assert!(
                    min > -1e-12 * eig.max(),
                    "P not PSD at epoch {k}: min eigenvalue {min:e}"
                );
                checked += 1;
            }
        }
    });
    assert!(checked > 150, "only {checked} checks");
}

/// The model-mismatch diagnostic (docs/ldv-filter.md, "Diagnostics"): the
/// paper's model on a realistic car sees residuals far beyond what it
/// assumes; the realistic model on the same drive, and either model on the
/// ideal car, do not.
#[test]
fn model_mismatch_flags_the_paper_model_on_a_realistic_car_only() {
    let prof = drives::town_drive(7, 120.0, 420.0, 0.0);
    let ideal_prof = drives::town_drive(7, 120.0, 420.0, 0.4f64.to_radians());
    let mut real = SimConfig::paper(7);
    real.dynamics = VehicleDynamics::realistic(7);
    let ideal = SimConfig::paper(7);
    let (rec_r, rec_i) = (simulate(&prof, &real), simulate(&ideal_prof, &ideal));
    let cases = [
        (
            "paper, realistic car",
            &rec_r,
            LdvFilterConfig::paper(),
            true,
        ),
        (
            "realistic, realistic car",
            &rec_r,
            LdvFilterConfig::default(),
            false,
        ),
        ("paper, ideal car", &rec_i, LdvFilterConfig::paper(), false),
        (
            "realistic, ideal car",
            &rec_i,
            LdvFilterConfig::default(),
            false,
        ),
    ];
    let got: Vec<(bool, [f64; 3], [f64; 3])> = std::thread::scope(|s| {
        let h: Vec<_> = cases
            .iter()
            .map(|(_, rec, cfg, _)| {
                s.spawn(move || {
                    let st = run(rec, 120.0, *cfg);
                    let r = st.row_noise;
                    (r.model_mismatch(), r.mean_nis_row, r.power_ratio)
                })
            })
            .collect();
        h.into_iter().map(|j| j.join().unwrap()).collect()
    });
    for ((label, _, _, want), (flag, nis, pr)) in cases.iter().zip(&got) {
        println!("{label}: mismatch {flag}, mean NIS per row {nis:.2?}, power ratio {pr:.2?}");
        assert_eq!(
            flag, want,
            "{label}: mean NIS per row {nis:?}, power ratio {pr:?}"
        );
    }
}

/// Across drives (L.16): the LDV was remounted between two drives, its
/// lever arm moved 10 mm. With the saved covariance as the prior as it is,
/// the old value holds the new drive back; with the between-drives process
/// noise added, the new drive finds the new value.
#[test]
fn a_wrong_saved_value_is_corrected_on_a_new_drive() {
    use nav_core::ldv_filter::between_drives;
    let cfg_a = SimConfig::paper(31);
    let rec_a = simulate(
        &drives::town_drive(31, 300.0, 600.0, 0.4f64.to_radians()),
        &cfg_a,
    );
    let a = run(&rec_a, 300.0, LdvFilterConfig::default());
    let mut cfg_b = SimConfig::paper(32);
    cfg_b.l_bg_m[1] += 0.010;
    let rec_b = simulate(
        &drives::town_drive(32, 300.0, 600.0, 0.4f64.to_radians()),
        &cfg_b,
    );
    let prior = |inflate: bool| {
        let mut c = LdvFilterConfig::default();
        c.prior = nav_core::calib::LdvCalibration {
            roll_axis: c.prior.roll_axis,
            ..a.cal
        };
        c.prior_cov = Some(if inflate {
            between_drives(&a.cal_cov)
        } else {
            a.cal_cov
        });
        c
    };
    let (kept, found) = std::thread::scope(|s| {
        let h1 = s.spawn(|| run(&rec_b, 300.0, prior(false)));
        let h2 = s.spawn(|| run(&rec_b, 300.0, prior(true)));
        (h1.join().unwrap(), h2.join().unwrap())
    });
    let truth = cfg_b.l_bg_m[1];
    let (ek, ef) = (kept.cal.l_bg_m[1] - truth, found.cal.l_bg_m[1] - truth);
    println!(
        "drive A l_bg_y sigma {:.2} mm; drive B l_bg_y error: saved prior as is {:+.2} mm ({:+.1} sigma), with (L.16) {:+.2} mm ({:+.1} sigma)",
        a.cal_sigma[4] * 1e3,
        ek * 1e3,
        ek / kept.cal_sigma[4],
        ef * 1e3,
        ef / found.cal_sigma[4]
    );
    assert!(
        ef.abs() < 3.0 * found.cal_sigma[4] && ef.abs() < 0.002,
        "not found: {ef}"
    );
    assert!(
        ek.abs() > 2.0 * ef.abs(),
        "the uninflated prior should hold it back: {ek} vs {ef}"
    );
}

/// Issue 15 item 5, (L.20): no silent lock-out. A wrong dk held with a
/// collapsed sigma (2 % off at 1e-6: what the late LDV drove dk to
/// at the first pull-away, or a bad saved calibration): the gate rejects
/// most readings once the car moves; the watch sees it, reopens dk to what
/// the residuals ask for, and the filter recovers: dk ends inside its bound
/// and its sigma, the lock-out is counted, few readings are gated over the
/// drive. For the paper's model and the realistic one.
#[test]
fn a_gate_lockout_is_seen_and_recovered_from() {
    let cfg = SimConfig::paper(4);
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let wrong = |mut ldv: LdvFilterConfig| {
        ldv.prior.dk = cfg.ldv.dk + 2e-2;
        ldv.prior_sigma.dk = 1e-6;
        ldv
    };
    let (paper, realistic) = std::thread::scope(|s| {
        let a = s.spawn(|| run(&rec, 900.0, wrong(LdvFilterConfig::paper())));
        let b = s.spawn(|| run(&rec, 900.0, wrong(LdvFilterConfig::default())));
        (a.join().unwrap(), b.join().unwrap())
    });
    for (name, st) in [("paper", &paper), ("realistic", &realistic)] {
        let c = &st.counters;
        let err = st.cal.dk - cfg.ldv.dk;
        println!(
            "{name} model: lockouts {}, gated {} of {}, dk err {err:+.2e} sigma {:.2e}",
            c.lockouts,
            c.rejected,
            c.updates + c.rejected,
            st.cal_sigma[2]
        );
        assert!(c.lockouts >= 1, "{name}: the lock-out went unseen");
        assert!(err.abs() < 3e-5, "{name}: dk did not recover: {err}");
        assert!(
            err.abs() < 4.0 * st.cal_sigma[2],
            "{name}: dk error {err} beyond 4 sigma"
        );
        assert!(
            (c.rejected as f64) < 0.02 * (c.updates + c.rejected) as f64,
            "{name}: {} of {} gated",
            c.rejected,
            c.updates + c.rejected
        );
        assert!(!st.gate.locked_out, "{name}: still locked out at the end");
    }
}
