/* ldv-nav message types for C/C++ applications using iceoryx2's C/C++
 * bindings. Hand-kept copy of shared-types/src/lib.rs (schema version 1);
 * tests/c_layout.rs compiles this header and checks every size and offset
 * against the Rust layout. Units are in the field names; see docs/messages.md.
 * iceoryx2 type names: "ldvnav::ImuSample.v1", "ldvnav::LdvSample.v1",
 * "ldvnav::DriverStatus.v1". */
#ifndef LDVNAV_TYPES_H
#define LDVNAV_TYPES_H

#include <stdint.h>

#define LDVNAV_SCHEMA_VERSION 1u

#define LDVNAV_SERVICE_IMU "ldvnav/imu"
#define LDVNAV_SERVICE_LDV "ldvnav/ldv"
#define LDVNAV_SERVICE_DRIVER_STATUS "ldvnav/driver-status"
#define LDVNAV_SERVICE_IMU_EVENT "ldvnav/imu/event"
#define LDVNAV_SERVICE_LDV_EVENT "ldvnav/ldv/event"

#define LDVNAV_IMU_VALID (1u << 0)
#define LDVNAV_IMU_DEVICE_FAULT (1u << 1)
#define LDVNAV_IMU_AFTER_GAP (1u << 2)
#define LDVNAV_IMU_COARSE (1u << 3)

#define LDVNAV_LDV_VALID (1u << 0)
#define LDVNAV_LDV_LOW_SIGNAL (1u << 1)
#define LDVNAV_LDV_AFTER_GAP (1u << 2)

#define LDVNAV_DRIVER_IMU_CAN 1u
#define LDVNAV_DRIVER_LDV_SERIAL 2u

typedef struct {
    uint32_t schema;
    uint32_t flags;
    uint64_t seq;
    uint64_t t_ns;           /* reception, CLOCK_MONOTONIC */
    uint64_t device_t_us;
    uint32_t device_counter;
    uint32_t reserved;
    double dt_s;
    double d_theta_rad[3];   /* b axes right-forward-up */
    double d_v_mps[3];
} ldvnav_imu_sample_t;

typedef struct {
    uint32_t schema;
    uint32_t flags;
    uint64_t seq;
    uint64_t t_ns;
    uint64_t device_t_us;
    uint32_t device_counter;
    uint32_t device_status;
    double speed_mps;
} ldvnav_ldv_sample_t;

typedef struct {
    uint32_t schema;
    uint32_t driver;
    uint64_t seq;
    uint64_t t_ns;
    uint64_t published;
    uint64_t received;
    uint64_t crc_errors;
    uint64_t malformed;
    uint64_t resyncs;
    uint64_t counter_gaps;
    uint64_t duplicates;
    uint64_t link_errors;
    uint32_t link_up;
    uint32_t reserved;
} ldvnav_driver_status_t;

#endif
