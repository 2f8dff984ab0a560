//! No allocation after construction: a counting global allocator (per thread,
//! so parallel tests do not disturb each other) wraps the system allocator,
//! and the whole alignment and navigation run through the push API must
//! allocate nothing.
use nav_core::{Ins, InsConfig, Phase};
use nav_sim::profile::ProfileBuilder;
use nav_sim::{simulate, SimConfig};

#[global_allocator]
static GLOBAL: count_alloc::Counting = count_alloc::Counting;

fn allocations() -> u64 {
    count_alloc::allocations()
}

#[test]
fn alignment_and_navigation_allocate_nothing() {
    let prof = ProfileBuilder::new(0.3)
        .stand(120.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, 90.0)
        .build();
    let rec = simulate(&prof, &SimConfig::paper(2));
    let mut cfg = InsConfig::new(rec.config.start);
    cfg.static_s = 120.0;
    cfg.coarse_s = 30.0;
    let mut ins = Ins::new(cfg).unwrap();
    // The counter itself must work.
    let a0 = allocations();
    drop(std::hint::black_box(vec![1u8; 16]));
    assert_eq!(
        allocations(),
        a0 + 1,
        "the counting allocator is not counting"
    );

    let before = allocations();
    for inc in &rec.imu {
        ins.push_imu(inc).unwrap();
        std::hint::black_box(ins.state());
    }
    let n = allocations() - before;
    assert_eq!(ins.phase(), Phase::Navigating);
    assert_eq!(n, 0, "{n} allocations in {} IMU epochs", rec.imu.len());
}

#[test]
fn navigator_with_ldv_calibration_allocates_nothing() {
    use nav_core::ldv_filter::LdvFilterConfig;
    use nav_core::navigator::{LdvSample, Navigator, NavigatorConfig};
    let prof = ProfileBuilder::new(0.3)
        .stand(60.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, 90.0)
        .hill(10.0, 3.0)
        .accelerate(10.0, -10.0)
        .stand(5.0)
        .build();
    let mut sc = SimConfig::paper(3);
    sc.ldv.t_offset_s = 0.0023; // exercise the wait queue and interpolation
    let rec = simulate(&prof, &sc);
    let mut ins = InsConfig::new(rec.config.start);
    ins.static_s = 60.0;
    ins.coarse_s = 10.0;
    let mut ldv = LdvFilterConfig::default();
    ldv.meas.slip_state = true;
    ldv.meas.pitch_state = true;
    let mut nav = Navigator::new(NavigatorConfig { ins, ldv }).unwrap();
    let before = allocations();
    let mut j = 0;
    for s in &rec.imu {
        // Arrival order: LDV readings before the IMU epoch that covers them.
        while j < rec.ldv.len() && rec.ldv[j].t_s <= s.t_s + 0.005 {
            let _ = nav.push_ldv(&LdvSample {
                t_s: rec.ldv[j].t_s,
                speed_mps: rec.ldv[j].speed_mps,
            });
            j += 1;
        }
        nav.push_imu(s).unwrap();
        std::hint::black_box(nav.state());
    }
    let n = allocations() - before;
    let st = nav.state();
    assert!(
        st.counters.updates > 1000,
        "the LDV path must have run: {:?}",
        st.counters
    );
    assert_eq!(
        n,
        0,
        "{n} allocations over {} IMU epochs and {} LDV samples",
        rec.imu.len(),
        rec.ldv.len()
    );
}
