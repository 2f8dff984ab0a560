//! The stationary detector on a simulated drive.
use nav_core::stationary::{StationaryConfig, StationaryDetector};
use nav_sim::profile::ProfileBuilder;
use nav_sim::{simulate, SimConfig};

#[test]
fn detects_rest_and_rejects_manoeuvres() {
    let prof = ProfileBuilder::new(0.2)
        .stand(10.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, 90.0)
        .cruise(10.0)
        .accelerate(10.0, -10.0)
        .stand(5.0)
        .build();
    let rec = simulate(&prof, &SimConfig::paper(5));
    let mut det = StationaryDetector::<200>::new(StationaryConfig::default());
    let mut det_speed = StationaryDetector::<200>::new(StationaryConfig::default());
    let (mut rest_ok, mut rest_n, mut turn_flags, mut cruise_imu_only, mut cruise_speed) =
        (0, 0, 0, 0, 0);
    for (k, inc) in rec.imu.iter().enumerate() {
        det.push_imu(inc);
        det_speed.push_imu(inc);
        let tr = &rec.truth[k + 1];
        det_speed.push_speed(tr.speed_mps);
        let t = inc.t_s;
        if (1.5..10.0).contains(&t) {
            rest_n += 1;
            rest_ok += det.is_stationary() as u32;
        }
        if (22.0..29.0).contains(&t) && det.is_stationary() {
            turn_flags += 1;
        }
        if (32.0..39.0).contains(&t) {
            cruise_imu_only += det.is_stationary() as u32;
            cruise_speed += det_speed.is_stationary() as u32;
        }
    }
    assert_eq!(rest_ok, rest_n, "rest must be detected throughout");
    assert_eq!(turn_flags, 0, "a turn is never stationary");
    // The documented limitation: smooth constant velocity looks like rest to
    // the IMU alone; the speed gate removes it.
    assert!(cruise_imu_only > 0);
    assert_eq!(cruise_speed, 0);
}
