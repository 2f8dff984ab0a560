//! Static alignment through the push API on the navigation-grade noisy IMU:
//! 15 min at 28.2 N. Limits (issue): roll/pitch within 2 x nabla/g, heading
//! within 2 x eps/(w_ie cos L).
use nav_core::rotation::{euler_from_c_nb, wrap_pi};
use nav_core::{earth, Ins, InsConfig, Phase};
use nav_sim::profile::ProfileBuilder;
use nav_sim::{simulate, SimConfig};

#[test]
fn coarse_then_fine_alignment_meets_bias_limits() {
    let eps = 0.03f64.to_radians() / 3600.0;
    let nab = 5e-5 * earth::G0;
    let lat = 28.2f64.to_radians();
    let lim_level = 2.0 * nab / earth::G0;
    let lim_head = 2.0 * eps / (earth::W_IE * lat.cos());
    println!(
        "limits: level {:.1} arcsec, heading {:.3} deg",
        lim_level.to_degrees() * 3600.0,
        lim_head.to_degrees()
    );
    for (seed, yaw0) in [(1u64, 30.0), (2, -120.0), (3, 175.0), (4, 80.0)] {
        let rec = simulate(
            &ProfileBuilder::new(f64::to_radians(yaw0))
                .stand(900.0)
                .build(),
            &SimConfig::paper(seed),
        );
        let mut ins = Ins::new(InsConfig::new(rec.config.start)).unwrap();
        let mut phases = Vec::new();
        for inc in &rec.imu {
            ins.push_imu(inc).unwrap();
            let ph = ins.state().phase;
            if phases.last() != Some(&ph) {
                phases.push(ph);
            }
        }
        assert_eq!(phases, vec![Phase::Coarse, Phase::Fine, Phase::Navigating]);
        let st = ins.state();
        let tr = euler_from_c_nb(&rec.truth.last().unwrap().c_nb);
        let (dr, dp, dy) = (
            st.euler.roll - tr.roll,
            st.euler.pitch - tr.pitch,
            wrap_pi(st.euler.yaw - tr.yaw),
        );
        println!(
            "seed {seed} yaw0 {yaw0:>6}: roll {:+.2}\" pitch {:+.2}\" heading {:+.4} deg",
            dr.to_degrees() * 3600.0,
            dp.to_degrees() * 3600.0,
            dy.to_degrees()
        );
        assert!(dr.abs() < lim_level, "roll error {dr} rad");
        assert!(dp.abs() < lim_level, "pitch error {dp} rad");
        assert!(dy.abs() < lim_head, "heading error {dy} rad");
        // Every bias estimate lies inside 3 sigma of its reported covariance.
        let p = ins.covariance().unwrap();
        for i in 0..3 {
            let eg = st.bias_g_b[i] - rec.config.imu.gyro_bias_b[i];
            let ea = st.bias_a_b[i] - rec.config.imu.accel_bias_b[i];
            let (sg, sa) = (p[(9 + i, 9 + i)].sqrt(), p[(12 + i, 12 + i)].sqrt());
            assert!(
                eg.abs() < 3.0 * sg,
                "gyro bias {i}: error {eg} vs sigma {sg}"
            );
            assert!(
                ea.abs() < 3.0 * sa,
                "accel bias {i}: error {ea} vs sigma {sa}"
            );
        }
        let s_head = p[(2, 2)].sqrt();
        assert!(
            dy.abs() < 3.0 * s_head,
            "heading error {dy} outside 3 sigma {s_head}"
        );
    }
}

#[test]
fn bad_samples_are_rejected_without_touching_state() {
    let rec = simulate(
        &ProfileBuilder::new(0.0).stand(70.0).build(),
        &SimConfig::paper(9),
    );
    let mut ins = Ins::new(InsConfig::new(rec.config.start)).unwrap();
    for inc in &rec.imu[..13000] {
        ins.push_imu(inc).unwrap();
    }
    let before = ins.state();
    let mut nan = rec.imu[13000];
    nan.d_v_b[1] = f64::NAN;
    assert!(matches!(
        ins.push_imu(&nan),
        Err(nav_core::NavError::NonFinite { .. })
    ));
    let mut back = rec.imu[13000];
    back.t_s = before.nav.t_s - 1.0;
    assert!(matches!(
        ins.push_imu(&back),
        Err(nav_core::NavError::NonMonotonic { .. })
    ));
    let mut long = rec.imu[13000];
    long.dt_s = 5.0;
    assert!(matches!(
        ins.push_imu(&long),
        Err(nav_core::NavError::BadInterval { .. })
    ));
    let after = ins.state();
    assert_eq!(before.nav, after.nav);
    assert_eq!(after.rejected, 3);
    assert!(ins.covariance().unwrap().iter().all(|x| x.is_finite()));
}

#[test]
fn bad_config_names_the_field() {
    let mut cfg = InsConfig::new(nav_core::Geodetic::from_deg(28.2, 112.9, 0.0));
    cfg.static_s = 10.0;
    let e = Ins::new(cfg).err().unwrap().to_string();
    assert!(e.contains("static_s"), "{e}");
    let mut cfg = InsConfig::new(nav_core::Geodetic::from_deg(f64::NAN, 0.0, 0.0));
    cfg.coarse_s = 1.0;
    assert!(Ins::new(cfg)
        .err()
        .unwrap()
        .to_string()
        .contains("init_pos"));
}

#[test]
fn queued_ldv_samples_are_used_in_time_order() {
    use nav_core::navigator::{LdvSample, Navigator, NavigatorConfig};
    let rec = simulate(
        &ProfileBuilder::new(0.0)
            .stand(12.0)
            .accelerate(5.0, 5.0)
            .cruise(5.0)
            .build(),
        &SimConfig::paper(4),
    );
    let mut ins = InsConfig::new(rec.config.start);
    ins.static_s = 10.0;
    ins.coarse_s = 2.0;
    // Readings at their stamps (no window): each waits for the one epoch
    // that covers it (the windowed default waits for half a window more).
    let mut nav = Navigator::new(NavigatorConfig {
        ins,
        ldv: nav_core::ldv_filter::LdvFilterConfig {
            timing: nav_core::ldv_time::LdvTiming::at_stamp(),
            // Pairs (L.15b), so that one update and one group cut short fit
            // in the few readings below (the default's groups of ten are
            // the same code, unit-tested in `ldv_pair.rs`).
            readings_per_update: 2,
            ..Default::default()
        },
    })
    .unwrap();
    let k = 3800; // 19 s: moving at 5 m/s
    for s in &rec.imu[..k] {
        nav.push_imu(s).unwrap();
    }
    let t = rec.imu[k - 1].t_s;
    let before = nav.state().counters.updates;
    // Arrival order mixed up, all ahead of the last IMU epoch: they wait.
    for dt in [0.0048, 0.0021, 0.0073] {
        let out = nav
            .push_ldv(&LdvSample {
                t_s: t + dt,
                speed_mps: rec.truth_at(t + dt).speed_mps,
            })
            .unwrap();
        assert_eq!(out, nav_core::ldv_filter::LdvOutcome::Queued);
    }
    // The next epoch (t + 5 ms) covers two of them: applied oldest first.
    nav.push_imu(&rec.imu[k]).unwrap();
    let st = nav.state();
    assert_eq!(st.counters.updates, before + 2, "{:?}", st.counters);
    assert!(
        (st.velocity.t_s - (t + 0.0048)).abs() < 1e-9,
        "last applied {} (slot order would end at t+0.0021)",
        st.velocity.t_s - t
    );
    nav.push_imu(&rec.imu[k + 1]).unwrap();
    let st = nav.state();
    assert!((st.velocity.t_s - (t + 0.0073)).abs() < 1e-9);
    // (L.15b) the first two were fused as a pair; the third waits for a
    // partner, and when none comes within MAX_HOLD_S (40 ms) it is fused
    // alone.
    assert_eq!(st.counters.updates, before + 2);
    let outcomes: Vec<_> = std::iter::from_fn(|| nav.take_processed())
        .map(|p| p.outcome)
        .collect();
    assert!(
        matches!(
            outcomes[..],
            [
                nav_core::ldv_filter::LdvOutcome::Held,
                nav_core::ldv_filter::LdvOutcome::Updated { .. },
                nav_core::ldv_filter::LdvOutcome::Held
            ]
        ),
        "{outcomes:?}"
    );
    for s in &rec.imu[k + 2..k + 8] {
        nav.push_imu(s).unwrap();
    }
    assert_eq!(
        nav.state().counters.updates,
        before + 2,
        "still held 30 ms on"
    );
    for s in &rec.imu[k + 8..k + 11] {
        nav.push_imu(s).unwrap();
    }
    let st = nav.state();
    assert_eq!(st.counters.updates, before + 3, "{:?}", st.counters);
    assert_eq!(st.counters.late, 0);
}

/// Issue 15 item 3: the alignment rides out an idling engine and people
/// boarding. With vibration (T.17) and sways (T.18) on, the heading error
/// stays within 1.2x what the east gyro's bias alone gives,
/// `eps_E / (w_ie cos L)`, plus 3 sigma of the angle random walk over the
/// fine alignment; roll and pitch within 2 x nabla/g as without them.
#[test]
fn alignment_rides_out_vibration_and_sways() {
    use nav_sim::{Effects, SensorRealism};
    let nab = 5e-5 * earth::G0;
    let lat = 28.2f64.to_radians();
    let arw = 0.002f64.to_radians() / 60.0;
    for (seed, yaw0) in [(11u64, 30.0), (12, -120.0), (13, 175.0), (14, 80.0)] {
        let mut cfg = SimConfig::paper(seed);
        cfg.realism = SensorRealism::draw(
            seed,
            Effects {
                vibration: true,
                sways: true,
                ..Effects::NONE
            },
            900.0,
        );
        let rec = simulate(
            &ProfileBuilder::new(f64::to_radians(yaw0))
                .stand(900.0)
                .build(),
            &cfg,
        );
        let icfg = InsConfig::new(rec.config.start);
        let fine_s = icfg.static_s - icfg.coarse_s;
        let mut ins = Ins::new(icfg).unwrap();
        for inc in &rec.imu {
            ins.push_imu(inc).unwrap();
        }
        let st = ins.state();
        let tr = rec.truth.last().unwrap();
        let te = euler_from_c_nb(&tr.c_nb);
        let (dr, dp, dy) = (
            st.euler.roll - te.roll,
            st.euler.pitch - te.pitch,
            wrap_pi(st.euler.yaw - te.yaw),
        );
        let eps_e = (tr.c_nb * rec.config.imu.gyro_bias_b)[0];
        let w_cos = earth::W_IE * lat.cos();
        let theory = eps_e.abs() / w_cos;
        let noise = 3.0 * arw / (w_cos * fine_s.sqrt());
        println!(
            "seed {seed}: roll {:+.2}\" pitch {:+.2}\" heading {:+.4} deg; bias alone {:.4} deg, ARW 3 sigma {:.4} deg",
            dr.to_degrees() * 3600.0,
            dp.to_degrees() * 3600.0,
            dy.to_degrees(),
            theory.to_degrees(),
            noise.to_degrees()
        );
        assert!(dr.abs() < 2.0 * nab / earth::G0, "roll error {dr} rad");
        assert!(dp.abs() < 2.0 * nab / earth::G0, "pitch error {dp} rad");
        assert!(
            dy.abs() <= 1.2 * theory + noise,
            "heading error {:.4} deg beyond 1.2 x {:.4} + {:.4}",
            dy.to_degrees(),
            theory.to_degrees(),
            noise.to_degrees()
        );
    }
}
