/* ldv-nav message types for C/C++ applications using iceoryx2's C/C++
 * bindings. Hand-kept copy of shared-types/src/lib.rs (schema version 1);
 * tests/c_layout.rs compiles this header and checks every size and offset
 * against the Rust layout. Units are in the field names; see docs/messages.md.
 * iceoryx2 type names: "ldvnav::ImuSample.v1", "ldvnav::LdvSample.v1",
 * "ldvnav::DriverStatus.v1", "ldvnav::VelocityMsg.v1", "ldvnav::NavStateMsg.v1",
 * "ldvnav::CalibrationMsg.v1", "ldvnav::FusionStatus.v1", "ldvnav::DrMsg.v1". */
#ifndef LDVNAV_TYPES_H
#define LDVNAV_TYPES_H

#include <stdint.h>

#define LDVNAV_SCHEMA_VERSION 1u

#define LDVNAV_SERVICE_IMU "ldvnav/imu"
#define LDVNAV_SERVICE_LDV "ldvnav/ldv"
#define LDVNAV_SERVICE_DRIVER_STATUS "ldvnav/driver-status"
#define LDVNAV_SERVICE_IMU_EVENT "ldvnav/imu/event"
#define LDVNAV_SERVICE_LDV_EVENT "ldvnav/ldv/event"
#define LDVNAV_SERVICE_DRIVER_STATUS_EVENT "ldvnav/driver-status/event"
#define LDVNAV_SERVICE_VELOCITY "ldvnav/velocity"
#define LDVNAV_SERVICE_VELOCITY_EVENT "ldvnav/velocity/event"
#define LDVNAV_SERVICE_NAV "ldvnav/nav"
#define LDVNAV_SERVICE_NAV_EVENT "ldvnav/nav/event"
#define LDVNAV_SERVICE_CALIBRATION "ldvnav/calibration"
#define LDVNAV_SERVICE_CALIBRATION_EVENT "ldvnav/calibration/event"
#define LDVNAV_SERVICE_STATUS "ldvnav/status"
#define LDVNAV_SERVICE_STATUS_EVENT "ldvnav/status/event"
#define LDVNAV_SERVICE_DR "ldvnav/dr"
#define LDVNAV_SERVICE_DR_EVENT "ldvnav/dr/event"

#define LDVNAV_IMU_VALID (1u << 0)
#define LDVNAV_IMU_DEVICE_FAULT (1u << 1)
#define LDVNAV_IMU_AFTER_GAP (1u << 2)
#define LDVNAV_IMU_COARSE (1u << 3)

#define LDVNAV_LDV_VALID (1u << 0)
#define LDVNAV_LDV_LOW_SIGNAL (1u << 1)
#define LDVNAV_LDV_AFTER_GAP (1u << 2)
#define LDVNAV_LDV_WHEEL_ODOMETER (1u << 3)

#define LDVNAV_VELOCITY_VALID (1u << 0)
#define LDVNAV_VELOCITY_CALIBRATED (1u << 1)
#define LDVNAV_VELOCITY_UPDATED (1u << 2)
#define LDVNAV_VELOCITY_GATED (1u << 3)
#define LDVNAV_VELOCITY_ZUPT (1u << 4)
#define LDVNAV_VELOCITY_LOW_SPEED (1u << 5)

#define LDVNAV_NAV_ALIGNED (1u << 0)
#define LDVNAV_NAV_LDV_AIDED (1u << 1)
#define LDVNAV_NAV_INERTIAL_ONLY (1u << 2)
#define LDVNAV_NAV_AFTER_IMU_GAP (1u << 3)

#define LDVNAV_PHASE_WAITING 0u
#define LDVNAV_PHASE_COARSE 1u
#define LDVNAV_PHASE_FINE 2u
#define LDVNAV_PHASE_NAVIGATING 3u

#define LDVNAV_CALIBRATION_FROM_FILE (1u << 0)
#define LDVNAV_CALIBRATION_CONVERGED (1u << 1)
#define LDVNAV_CALIBRATION_SAVE_FAILED (1u << 2)
#define LDVNAV_CALIBRATION_CARRIER_CENTRE (1u << 3)
#define LDVNAV_CALIBRATION_SMALL_ANGLE (1u << 4)
#define LDVNAV_CALIBRATION_SLIP_STATE (1u << 5)
#define LDVNAV_CALIBRATION_PITCH_STATE (1u << 6)
#define LDVNAV_CALIBRATION_CAR_STATES (1u << 7)

#define LDVNAV_ALARM_IMU_LOST (1u << 0)
#define LDVNAV_ALARM_LDV_LOST (1u << 1)
#define LDVNAV_ALARM_CALIBRATION_FILE_BAD (1u << 2)
#define LDVNAV_ALARM_CALIBRATION_SAVE_FAILED (1u << 3)
#define LDVNAV_ALARM_CLOCK_MISMATCH (1u << 4)
#define LDVNAV_ALARM_INPUT_DROPPED (1u << 5)
#define LDVNAV_ALARM_MODEL_MISMATCH (1u << 6)
#define LDVNAV_ALARM_GATE_LOCKOUT (1u << 7)

#define LDVNAV_DR_INITIALISED (1u << 0)
#define LDVNAV_DR_VELOCITY_STALE (1u << 1)
#define LDVNAV_DR_RAW_LDV (1u << 2)

#define LDVNAV_DRIVER_IMU_CAN 1u
#define LDVNAV_DRIVER_LDV_SERIAL 2u
#define LDVNAV_DRIVER_CAN_SPEED 3u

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

/* t_ns: publication time (CLOCK_MONOTONIC); t_nav_us: navigation time of
 * the sample described; source_*: the input sample it came from. */
typedef struct {
    uint32_t schema;
    uint32_t flags;          /* LDVNAV_VELOCITY_* */
    uint64_t seq;
    uint64_t t_ns;
    uint64_t t_nav_us;
    uint64_t source_seq;
    uint64_t source_t_ns;
    double reading_mps;
    double speed_g_mps;      /* forward speed of the carrier centre O_g */
    double sigma_speed_mps;
    double v_b_m_mps[3];     /* velocity of O_b (IMU), m axes */
    double v_b_n_mps[3];     /* velocity of O_b, East-North-Up */
    double sigma_v_n_mps[3];
} ldvnav_velocity_msg_t;

typedef struct {
    uint32_t schema;
    uint32_t flags;          /* LDVNAV_NAV_* */
    uint64_t seq;
    uint64_t t_ns;
    uint64_t t_nav_us;
    uint64_t source_seq;
    uint64_t source_t_ns;
    uint32_t phase;          /* LDVNAV_PHASE_* */
    uint32_t reserved;
    double lat_rad;
    double lon_rad;
    double h_m;
    double v_n_mps[3];       /* East-North-Up */
    double euler_rad[3];     /* roll, pitch, yaw (true heading = -yaw) */
    double sigma_pos_m[3];
    double sigma_v_mps[3];
    double sigma_att_rad[3];
    double bias_g_radps[3];
    double bias_a_mps2[3];
} ldvnav_nav_state_msg_t;

typedef struct {
    uint32_t schema;
    uint32_t flags;          /* LDVNAV_CALIBRATION_* */
    uint64_t seq;
    uint64_t t_ns;
    uint64_t t_nav_us;
    double values[8];        /* phi_x, phi_z (rad), dk, l_bg x y z (m), l_mg x z (m) */
    double sigma[8];
    uint32_t converged_mask;
    uint32_t reserved;
    double slip_rad_per_mps2;
    double pitch_c_rad_per_mps2;
    uint64_t updates;
    uint64_t rejected;
    uint64_t zupts;
    uint64_t saved_generation;
} ldvnav_calibration_msg_t;

typedef struct {
    uint32_t schema;
    uint32_t alarms;         /* LDVNAV_ALARM_* */
    uint64_t seq;
    uint64_t t_ns;
    uint32_t phase;
    uint32_t reserved;
    double imu_rate_hz;
    double ldv_rate_hz;
    uint64_t imu_received;
    uint64_t ldv_received;
    uint64_t imu_lost;
    uint64_t ldv_lost;
    uint64_t duplicates;
    uint64_t late;
    uint64_t invalid;
    uint64_t imu_gaps_bridged;
    uint64_t updates;
    uint64_t gated;
    double last_nis;
    double mean_nis;
    uint64_t publisher_restarts;
} ldvnav_fusion_status_t;

typedef struct {
    uint32_t schema;
    uint32_t flags;          /* LDVNAV_DR_* */
    uint64_t seq;
    uint64_t t_ns;
    uint64_t t_nav_us;
    double lat_rad;
    double lon_rad;
    double h_m;
    double v_n_mps[3];
    double euler_rad[3];
    double distance_m;
    uint64_t calibration_updates;
} ldvnav_dr_msg_t;

#endif
