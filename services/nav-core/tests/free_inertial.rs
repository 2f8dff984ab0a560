//! Free-inertial navigation on error-free simulated data, started from the
//! true state: what remains is the mechanisation's own algorithmic error.
use nav_core::earth;
use nav_core::mech::Strapdown;
use nav_core::NavState;
use nav_sim::{drives, simulate, ImuErrors, SimConfig, VehicleDynamics};

fn run(profile: &nav_sim::profile::Profile) -> (f64, f64, f64) {
    run_car(profile, VehicleDynamics::default())
}

fn run_car(profile: &nav_sim::profile::Profile, car: VehicleDynamics) -> (f64, f64, f64) {
    run_with(profile, car, nav_sim::SensorRealism::default())
}

fn run_with(
    profile: &nav_sim::profile::Profile,
    car: VehicleDynamics,
    realism: nav_sim::SensorRealism,
) -> (f64, f64, f64) {
    let mut cfg = SimConfig::paper(7);
    cfg.imu = ImuErrors::none();
    cfg.dynamics = car;
    cfg.realism = realism;
    let rec = simulate(profile, &cfg);
    let t0 = &rec.truth[0];
    let mut sd = Strapdown::new(NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&t0.c_nb),
        v_n: t0.v_b_n,
        pos: t0.pos_b,
    });
    let mut max_h: f64 = 0.0;
    for (k, inc) in rec.imu.iter().enumerate() {
        sd.update(inc);
        let tr = &rec.truth[k + 1];
        max_h = max_h.max(earth::horizontal_distance(&tr.pos_b, &sd.state().pos));
    }
    let tr = rec.truth.last().unwrap();
    let s = sd.state();
    let end_h = earth::horizontal_distance(&tr.pos_b, &s.pos);
    // Against the IMU case's attitude (the body's turned by the case's own
    // small rotation, (T.17)).
    let (th, _) = cfg.realism.pose(tr.t_s, tr.speed_mps);
    let c_nc = tr.c_nb * nav_core::rotation::rotvec_to_mat(&th);
    let att = nav_core::rotation::mat_to_rotvec(&(s.c_nb() * c_nc.transpose())).norm();
    println!(
        "free inertial, {:.0} s, {:.0} m travelled: horizontal error end {:.4} m, max {:.4} m; vertical {:.4} m; velocity {:.2e} m/s; attitude {:.2e} rad",
        rec.imu.len() as f64 / 200.0,
        rec.distance_m(),
        end_h,
        max_h,
        s.pos.h_m - tr.pos_b.h_m,
        (s.v_n - tr.v_b_n).norm(),
        att
    );
    (end_h, max_h, att)
}

#[test]
fn free_inertial_40_min_paper_drive_error_free() {
    let (end_h, max_h, att) = run(&drives::paper_drive(30.0));
    assert!(end_h < 0.05, "final horizontal error {end_h} m >= 0.05 m");
    assert!(max_h < 0.05, "max horizontal error {max_h} m");
    assert!(att < 1e-7, "attitude error {att} rad");
}

/// The realistic car (lagged slip, roll and pitch modes about their own
/// centres, road camber, heave and lateral noise: 1-3 Hz body motion) on a
/// town drive: its truth is as consistent with the mechanisation as the
/// ideal car's. What is left is the two-sample algorithm's coning and
/// sculling under the body modes.
#[test]
fn free_inertial_town_drive_realistic_car_error_free() {
    for seed in [1, 2] {
        let prof = drives::town_drive(seed, 60.0, 600.0, 0.0);
        let (end_h, max_h, att) = run_car(&prof, VehicleDynamics::realistic(seed));
        let (end_i, _, att_i) = run_car(&prof, VehicleDynamics::default());
        println!("seed {seed}: realistic end {end_h:.4} m att {att:.2e}; ideal end {end_i:.4} m att {att_i:.2e}");
        assert!(
            end_h < 0.02 && max_h < 0.02,
            "horizontal error {end_h} / {max_h} m"
        );
        assert!(att < 1e-7, "attitude error {att} rad");
    }
}

/// Issue 15 item 6: what the 200 Hz two-sample coning and sculling leave
/// under vibration (T.17): engine idle and road vibration of the IMU case on
/// an otherwise error-free IMU, realistic car, town drive. The case's own
/// oscillation (micro-radians, sub-millimetre) is in the comparison with the
/// body's truth; the rest is the algorithm's rectification. Figures in
/// docs/earth-and-mechanisation.md.
#[test]
fn free_inertial_under_vibration() {
    use nav_sim::{Effects, SensorRealism};
    for seed in [1, 2] {
        let prof = drives::town_drive(seed, 60.0, 600.0, 0.0);
        let vib = SensorRealism::draw(
            seed,
            Effects {
                vibration: true,
                ..Effects::NONE
            },
            60.0,
        );
        let (end_v, max_v, att_v) = run_with(&prof, VehicleDynamics::realistic(seed), vib);
        let (end_c, _, att_c) = run_car(&prof, VehicleDynamics::realistic(seed));
        println!(
            "seed {seed}: vibration end {end_v:.4} m (max {max_v:.4}) att {att_v:.2e} rad; without end {end_c:.4} m att {att_c:.2e} rad"
        );
        // Measured: 1.2-1.7 mm more than without vibration over 634 s.
        assert!(
            end_v < 0.02 && max_v < 0.02,
            "horizontal error {end_v} / {max_v} m"
        );
        assert!(att_v < 1e-7, "attitude error {att_v} rad");
    }
}
