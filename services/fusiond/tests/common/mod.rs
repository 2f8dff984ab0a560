//! Shared by the engine tests: a simulated recording as the drivers would
//! publish it (device clock = simulation time + `t0_us`, reception time =
//! device time, sequence numbers from 0).
#![allow(dead_code)]
use ldvnav_types::{imu_flags, ldv_flags, ImuSample, LdvSample, SCHEMA_VERSION};
use nav_sim::Recording;

/// IMU epoch `k` of `rec` as an `ImuSample`.
pub fn imu_msg(rec: &Recording, k: usize, t0_us: u64) -> ImuSample {
    let s = &rec.imu[k];
    let dev = t0_us + (s.t_s * 1e6).round() as u64;
    ImuSample {
        schema: SCHEMA_VERSION,
        flags: imu_flags::VALID,
        seq: k as u64,
        t_ns: dev * 1000,
        device_t_us: dev,
        device_counter: k as u32,
        reserved: 0,
        dt_s: s.dt_s,
        d_theta_rad: [s.d_theta_b[0], s.d_theta_b[1], s.d_theta_b[2]],
        d_v_mps: [s.d_v_b[0], s.d_v_b[1], s.d_v_b[2]],
    }
}

/// LDV reading `k` of `rec` as an `LdvSample`.
pub fn ldv_msg(rec: &Recording, k: usize, t0_us: u64) -> LdvSample {
    let l = &rec.ldv[k];
    let dev = t0_us + (l.t_s * 1e6).round() as u64;
    LdvSample {
        schema: SCHEMA_VERSION,
        flags: ldv_flags::VALID,
        seq: k as u64,
        t_ns: dev * 1000,
        device_t_us: dev,
        device_counter: k as u32,
        device_status: 0,
        speed_mps: l.speed_mps,
    }
}

/// Every sample of `rec`.
pub fn samples(rec: &Recording, t0_us: u64) -> (Vec<ImuSample>, Vec<LdvSample>) {
    (
        (0..rec.imu.len()).map(|k| imu_msg(rec, k, t0_us)).collect(),
        (0..rec.ldv.len()).map(|k| ldv_msg(rec, k, t0_us)).collect(),
    )
}
