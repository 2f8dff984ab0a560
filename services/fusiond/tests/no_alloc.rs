//! fusiond's engine allocates nothing per sample once navigating: input
//! checks, time ordering, the navigator (mechanisation, covariance
//! propagation, LDV/NHC update) and building the nav, velocity and
//! calibration messages. A counting global allocator sees every allocation.
use fusiond::config::FusionConfig;
use fusiond::engine::Fusion;
use nav_sim::{drives, simulate, SimConfig};

mod common;

#[global_allocator]
static GLOBAL: count_alloc::Counting = count_alloc::Counting;

#[test]
fn engine_hot_path_allocates_nothing() {
    let rec = simulate(&drives::short_drive(30.0, 30.0), &SimConfig::paper(5));
    let cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 25.0);
    let mut f = Fusion::new(&cfg, None).unwrap();
    let (imu, ldv) = common::samples(&rec, 1_000_000);
    let mut j = 0;
    let mut run = |range: std::ops::Range<usize>, f: &mut Fusion| {
        let mut outputs = 0u64;
        for s in &imu[range] {
            let now = s.device_t_us * 1000 + 500_000;
            f.push_imu(s, now);
            while j < ldv.len() && ldv[j].device_t_us <= s.device_t_us {
                f.push_ldv(&ldv[j], now);
                j += 1;
            }
            f.tick(now);
            while f.pop_output().is_some() {
                outputs += 1;
            }
        }
        outputs
    };
    // Start-up: alignment, the navigator's construction, the first seconds of driving.
    run(0..200 * 40, &mut f);
    assert_eq!(f.phase(), Some(nav_core::Phase::Navigating));
    let before = count_alloc::allocations();
    let outputs = run(200 * 40..imu.len(), &mut f);
    let n = count_alloc::allocations() - before;
    let epochs = imu.len() - 200 * 40;
    println!("{epochs} epochs, {outputs} messages, {n} allocations");
    assert!(outputs > epochs as u64);
    assert_eq!(n, 0, "{n} allocations on the hot path");
}
