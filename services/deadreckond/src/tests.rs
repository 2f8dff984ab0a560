//! DrService's unit tests: the reckoning from a pushed stream.
use super::*;
use ldvnav_types::SCHEMA_VERSION;

fn imu(seq: u64) -> ImuSample {
    // Turning left at 10 deg/s with a little forward acceleration.
    let w = 10f64.to_radians();
    ImuSample {
        schema: SCHEMA_VERSION,
        flags: imu_flags::VALID,
        seq,
        t_ns: 0,
        device_t_us: 1_000_000 + seq * 5_000,
        device_counter: seq as u32,
        reserved: 0,
        dt_s: 0.005,
        d_theta_rad: [0.0, 0.0, w * 0.005],
        d_v_mps: [0.0, 0.5 * 0.005, 9.81 * 0.005],
    }
}

fn start_nav() -> NavStateMsg {
    NavStateMsg {
        schema: SCHEMA_VERSION,
        flags: nav_flags::ALIGNED,
        t_nav_us: 1_000_000,
        source_seq: 0,
        lat_rad: 0.5,
        lon_rad: 2.0,
        h_m: 50.0,
        ..Default::default()
    }
}

fn vel(k: u64) -> VelocityMsg {
    VelocityMsg {
        schema: SCHEMA_VERSION,
        flags: velocity_flags::VALID,
        t_nav_us: 1_000_000 + k * 5_000,
        reading_mps: 5.0 + 0.01 * k as f64,
        ..Default::default()
    }
}

/// A reckoning with the paper's carrier-centre model, exact rotations.
fn service() -> DrService {
    DrService::new(MeasOptions {
        model: nav_core::calib::LdvModelKind::CarrierCentre,
        exact_rotation: true,
        slip_state: false,
        pitch_state: false,
        car_states: false,
    })
}

/// Run 400 epochs with a reading at every second one, delivered in
/// batches of `batch` epochs with the batch's readings first (as the
/// process drains its queues): readings then arrive before IMU epochs
/// that precede them.
fn run(batch: u64) -> Vec<DrMsg> {
    let mut svc = service();
    svc.push_nav(&start_nav());
    // The start epoch (readings before the start are not used).
    assert!(svc.push_imu(&imu(0), u64::MAX).is_none());
    let mut out = Vec::new();
    let mut k = 1;
    while k < 400 {
        // Readings of this batch first (as the process drains them),
        // then its IMU epochs.
        let end = (k + batch).min(400);
        for j in (k..end).filter(|j| j % 2 == 0) {
            svc.push_velocity(&vel(j));
        }
        for j in k..end {
            out.extend(svc.push_imu(&imu(j), u64::MAX));
        }
        k = end;
    }
    out
}

#[test]
fn readings_take_effect_in_time_order_whatever_the_arrival_order() {
    // Batch 1: each reading arrives just before its own epoch, which is
    // exactly the order of the offline reckoning (after epoch t_k >= t_l).
    let one_by_one = run(1);
    assert_eq!(one_by_one.len(), 399);
    for batch in [2, 3, 4, 7] {
        assert_eq!(run(batch), one_by_one, "batch {batch}");
    }
    // The readings did change the result (the test would pass vacuously otherwise).
    assert!(one_by_one.last().unwrap().distance_m > 5.0);
}

#[test]
fn start_waits_for_its_imu_epoch() {
    let mut svc = service();
    let mut n = start_nav();
    n.source_seq = 3;
    svc.push_nav(&n);
    for j in 0..3 {
        assert!(svc.push_imu(&imu(j), u64::MAX).is_none());
    }
    assert!(
        svc.push_imu(&imu(3), u64::MAX).is_none(),
        "the start epoch itself"
    );
    assert!(
        svc.push_imu(&imu(4), u64::MAX).is_some(),
        "integrates from the next"
    );
}
