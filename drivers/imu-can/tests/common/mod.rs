//! A candump log written with the protocol's own encoder, for the driver
//! process tests to replay.
#![allow(dead_code)]
use imu_can::candump::write_record;
use imu_can::{CanIds, ImuRecord};
use std::io::Write;
use std::path::Path;

/// Log time of t = 0, µs (the drivers' replay plays the first second at its origin).
const T0_US: u64 = 1_700_000_000_000_000;

/// Write `n` IMU epochs of 5 ms (t = 5 ms, 10 ms, ...) with body rates and
/// specific forces `at(t)` (rad/s, m/s^2) into `path`, as CAN FD frames or
/// classic ones;
/// returns each epoch's increments (angle rad, velocity m/s).
pub fn write_log(
    path: &Path,
    n: usize,
    fd: bool,
    at: impl Fn(f64) -> ([f64; 3], [f64; 3]),
) -> Vec<([f64; 3], [f64; 3])> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t_us = (k as u64 + 1) * 5000;
        let (rate, force) = at(t_us as f64 * 1e-6);
        let inc = (rate.map(|x| x * 0.005), force.map(|x| x * 0.005));
        let rec = ImuRecord::from_si(k as u16, t_us as u32, 0, inc.0, inc.1);
        write_record(&mut w, T0_US + t_us, "can0", &CanIds::default(), &rec, fd).unwrap();
        out.push(inc);
    }
    w.flush().unwrap();
    out
}
