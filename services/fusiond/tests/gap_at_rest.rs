//! IMU gaps during a static alignment (docs/services.md, "Gaps"): with the
//! vehicle still seen at rest a gap of up to `timing.max_gap_at_rest_ms`
//! only costs its samples (the alignment ends on time, its attitude as
//! without the gap); the same gap with the LDV seeing motion, or not
//! watching (its readings lost too), or with the rule switched off,
//! restarts the alignment as before.
use fusiond::config::FusionConfig;
use fusiond::engine::Fusion;
use nav_core::Phase;
use nav_sim::{drives, simulate, Recording, SimConfig};

mod common;

const T0_US: u64 = 1_000_000;
/// 2 s of IMU samples lost, 5 s into the 25 s alignment.
const GAP: std::ops::Range<usize> = 1000..1400;

fn config(extra: &str) -> FusionConfig {
    FusionConfig::from_toml(&format!(
        "[site]\nlat_deg = 28.2\nlon_deg = 112.9\nh_m = 50.0\nstatic_s = 25.0\n{extra}"
    ))
    .unwrap()
}

struct Run {
    f: Fusion,
    /// First IMU epoch with the navigator navigating.
    first_nav: Option<usize>,
}

/// What the LDV says during the IMU gap.
#[derive(Clone, Copy)]
enum GapLdv {
    Recorded,
    Speed(f64),
    Lost,
}

/// IMU epochs 0..k_end of `rec` except those in `gap`; the LDV readings,
/// those inside the gap as `gap_ldv` says.
fn run(rec: &Recording, cfg: &FusionConfig, gap: std::ops::Range<usize>, gap_ldv: GapLdv) -> Run {
    let mut f = Fusion::new(cfg, None).unwrap();
    let mut first_nav = None;
    let mut next_ldv = 0;
    for k in 0..200 * 28 {
        let imu = common::imu_msg(rec, k, T0_US);
        let now = imu.device_t_us * 1000;
        let in_gap = gap.contains(&k);
        if !in_gap {
            f.push_imu(&imu, now);
        }
        while next_ldv < rec.ldv.len() && rec.ldv[next_ldv].t_s <= rec.imu[k].t_s {
            let mut l = common::ldv_msg(rec, next_ldv, T0_US);
            next_ldv += 1;
            match (in_gap, gap_ldv) {
                (true, GapLdv::Speed(v)) => l.speed_mps = v,
                (true, GapLdv::Lost) => continue,
                _ => {}
            }
            f.push_ldv(&l, now);
        }
        f.tick(now);
        while f.pop_output().is_some() {}
        if first_nav.is_none() && f.phase() == Some(Phase::Navigating) {
            first_nav = Some(k);
        }
    }
    Run { f, first_nav }
}

#[test]
fn a_gap_at_rest_costs_only_its_samples() {
    let rec = simulate(&drives::short_drive(30.0, 30.0), &SimConfig::paper(5));
    let cfg = config("");
    let clean = run(&rec, &cfg, 0..0, GapLdv::Recorded);
    let gappy = run(&rec, &cfg, GAP, GapLdv::Recorded);
    let (a, b) = (
        clean.first_nav.unwrap(),
        gappy.first_nav.expect("never navigated"),
    );
    assert_eq!(gappy.f.counters.gaps_at_rest, 1);
    assert_eq!(gappy.f.counters.resets + gappy.f.counters.align_restarts, 0);
    // The alignment ends at the same time (it runs on time, not on samples).
    assert!(
        a.abs_diff(b) <= 1,
        "navigating at epoch {a} without the gap, {b} with it"
    );
    let (sa, sb) = (clean.f.state().unwrap(), gappy.f.state().unwrap());
    let truth = rec.truth_at(rec.imu[200 * 28 - 1].t_s).euler();
    // Angle difference wrapped to (-180, 180], deg.
    let d = |x: f64, y: f64| {
        let e = (x - y).rem_euclid(std::f64::consts::TAU);
        e.min(std::f64::consts::TAU - e).to_degrees()
    };
    println!(
        "roll/pitch/yaw error without the gap {:.4}/{:.4}/{:.3} deg, with it {:.4}/{:.4}/{:.3} deg",
        d(sa.euler.roll, truth.roll),
        d(sa.euler.pitch, truth.pitch),
        d(sa.euler.yaw, truth.yaw),
        d(sb.euler.roll, truth.roll),
        d(sb.euler.pitch, truth.pitch),
        d(sb.euler.yaw, truth.yaw),
    );
    // 23 s of samples instead of 25 s: the attitude barely moves.
    assert!(d(sa.euler.roll, sb.euler.roll) < 2e-3, "roll");
    assert!(d(sa.euler.pitch, sb.euler.pitch) < 2e-3, "pitch");
    assert!(d(sa.euler.yaw, sb.euler.yaw) < 0.5, "yaw");
}

#[test]
fn a_gap_with_motion_or_with_the_rule_off_restarts_the_alignment() {
    let rec = simulate(&drives::short_drive(30.0, 30.0), &SimConfig::paper(5));
    // The LDV sees the vehicle move during the gap.
    let moved = run(&rec, &config(""), GAP, GapLdv::Speed(1.0));
    assert_eq!(moved.f.counters.gaps_at_rest, 0);
    assert_eq!(moved.f.counters.resets, 1);
    assert!(
        moved.first_nav.is_none(),
        "navigating after a move during the gap"
    );
    // Nobody watching: the LDV's readings of the gap lost too.
    let blind = run(&rec, &config(""), GAP, GapLdv::Lost);
    assert_eq!(
        (blind.f.counters.gaps_at_rest, blind.f.counters.resets),
        (0, 1)
    );
    assert!(
        blind.first_nav.is_none(),
        "navigating after an unwatched gap"
    );
    // The rule switched off.
    let off = run(
        &rec,
        &config("[timing]\nmax_gap_at_rest_ms = 0.0\n"),
        GAP,
        GapLdv::Recorded,
    );
    assert_eq!((off.f.counters.gaps_at_rest, off.f.counters.resets), (0, 1));
    assert!(off.first_nav.is_none());
    // Longer than the rule allows.
    let long = run(
        &rec,
        &config("[timing]\nmax_gap_at_rest_ms = 1500.0\n"),
        GAP,
        GapLdv::Recorded,
    );
    assert_eq!(
        (long.f.counters.gaps_at_rest, long.f.counters.resets),
        (0, 1)
    );
}
