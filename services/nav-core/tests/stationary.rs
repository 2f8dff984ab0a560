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

/// The speed gate looks at every reading of the window, not the latest: a
/// car creeping at 0.3 m/s for one reading and reading zero since is not at
/// rest until a whole window of zero readings has passed.
#[test]
fn one_moving_reading_inside_the_window_is_not_rest() {
    use nalgebra::Vector3;
    use nav_core::types::ImuIncrement;
    const W: usize = 200;
    let mut det = StationaryDetector::<W>::new(StationaryConfig::default());
    let still = |k: usize| {
        ImuIncrement::from_rates(
            (k + 1) as f64 * 0.005,
            0.005,
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, 9.79),
        )
    };
    let mut k = 0;
    // A full window at rest, LDV reading zero every second epoch.
    while k < 2 * W {
        det.push_imu(&still(k));
        if k % 2 == 0 {
            det.push_speed(0.0);
        }
        k += 1;
    }
    assert!(det.is_stationary());
    // One creeping reading, then zeros again.
    det.push_speed(0.3);
    let creep_at = k;
    let mut back_at = None;
    while k < creep_at + 2 * W {
        det.push_imu(&still(k));
        if k % 2 == 0 {
            det.push_speed(0.0);
        }
        if det.is_stationary() && back_at.is_none() {
            back_at = Some(k);
        }
        k += 1;
    }
    // The latest reading is zero from the next epoch on; rest comes back
    // only once the creeping reading has left the window.
    assert_eq!(
        back_at,
        Some(creep_at + W - 1),
        "epochs after the creep: {:?}",
        back_at.map(|b| b - creep_at)
    );
}
