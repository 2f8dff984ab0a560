//! The C header agrees with the Rust layout: a C program compiled from
//! `include/ldvnav_types.h` prints every struct's size and field offsets,
//! compared with `size_of` / `offset_of!` here. Without a C compiler the test
//! says SKIPPED loudly.
use ldvnav_types::{DriverStatus, ImuSample, LdvSample, SCHEMA_VERSION};
use std::mem::{offset_of, size_of};

mod common;

#[test]
fn c_header_matches_rust_layout() {
    let prog = r#"
#include <stdio.h>
#include <stddef.h>
#include "ldvnav_types.h"
#define F(T, f) printf(#T "." #f " %zu\n", offsetof(T, f))
int main(void) {
  printf("schema %u\n", LDVNAV_SCHEMA_VERSION);
  printf("ldvnav_imu_sample_t %zu\n", sizeof(ldvnav_imu_sample_t));
  F(ldvnav_imu_sample_t, seq); F(ldvnav_imu_sample_t, t_ns); F(ldvnav_imu_sample_t, device_t_us);
  F(ldvnav_imu_sample_t, device_counter); F(ldvnav_imu_sample_t, dt_s); F(ldvnav_imu_sample_t, d_theta_rad); F(ldvnav_imu_sample_t, d_v_mps);
  printf("ldvnav_ldv_sample_t %zu\n", sizeof(ldvnav_ldv_sample_t));
  F(ldvnav_ldv_sample_t, seq); F(ldvnav_ldv_sample_t, device_status); F(ldvnav_ldv_sample_t, speed_mps);
  printf("ldvnav_driver_status_t %zu\n", sizeof(ldvnav_driver_status_t));
  F(ldvnav_driver_status_t, published); F(ldvnav_driver_status_t, link_errors); F(ldvnav_driver_status_t, link_up);
  return 0;
}
"#;
    let Some(c) = common::run_c(prog, "C header layout test") else {
        return;
    };
    let want: Vec<(&str, usize)> = vec![
        ("schema", SCHEMA_VERSION as usize),
        ("ldvnav_imu_sample_t", size_of::<ImuSample>()),
        ("ldvnav_imu_sample_t.seq", offset_of!(ImuSample, seq)),
        ("ldvnav_imu_sample_t.t_ns", offset_of!(ImuSample, t_ns)),
        (
            "ldvnav_imu_sample_t.device_t_us",
            offset_of!(ImuSample, device_t_us),
        ),
        (
            "ldvnav_imu_sample_t.device_counter",
            offset_of!(ImuSample, device_counter),
        ),
        ("ldvnav_imu_sample_t.dt_s", offset_of!(ImuSample, dt_s)),
        (
            "ldvnav_imu_sample_t.d_theta_rad",
            offset_of!(ImuSample, d_theta_rad),
        ),
        (
            "ldvnav_imu_sample_t.d_v_mps",
            offset_of!(ImuSample, d_v_mps),
        ),
        ("ldvnav_ldv_sample_t", size_of::<LdvSample>()),
        ("ldvnav_ldv_sample_t.seq", offset_of!(LdvSample, seq)),
        (
            "ldvnav_ldv_sample_t.device_status",
            offset_of!(LdvSample, device_status),
        ),
        (
            "ldvnav_ldv_sample_t.speed_mps",
            offset_of!(LdvSample, speed_mps),
        ),
        ("ldvnav_driver_status_t", size_of::<DriverStatus>()),
        (
            "ldvnav_driver_status_t.published",
            offset_of!(DriverStatus, published),
        ),
        (
            "ldvnav_driver_status_t.link_errors",
            offset_of!(DriverStatus, link_errors),
        ),
        (
            "ldvnav_driver_status_t.link_up",
            offset_of!(DriverStatus, link_up),
        ),
    ];
    for (k, v) in want {
        assert_eq!(c.get(k), Some(&v), "{k}: C {:?} vs Rust {v}", c.get(k));
    }
    println!(
        "C header layout matches: ImuSample {} B, LdvSample {} B, DriverStatus {} B",
        size_of::<ImuSample>(),
        size_of::<LdvSample>(),
        size_of::<DriverStatus>()
    );
}
