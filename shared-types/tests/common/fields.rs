//! The field lists of every message, once, for the layout tests: the C
//! header's (`c_layout_services.rs`) and the Python mirrors'
//! (`python_mirror.rs`). `offset_of!` makes the compiler check each name; the
//! tests check that the fields tile each struct, so none is left out.
use ldvnav_types::*;
use std::mem::{offset_of, size_of};

/// (field, ctypes type, Rust offset) of each field of `$t`, in order.
macro_rules! fields {
    ($t:ty { $($f:ident : $c:expr),* $(,)? }) => {
        vec![$((stringify!($f), $c, offset_of!($t, $f))),*]
    };
}

pub const U32: &str = "ctypes.c_uint32";
pub const U64: &str = "ctypes.c_uint64";
pub const F64: &str = "ctypes.c_double";
pub const F64X3: &str = "ctypes.c_double * 3";
pub const F64X8: &str = "ctypes.c_double * 8";

pub fn ctype_size(c: &str) -> usize {
    match c {
        U32 => 4,
        U64 | F64 => 8,
        F64X3 => 24,
        F64X8 => 64,
        _ => panic!("{c}"),
    }
}

/// (field, ctypes type, Rust offset), in order.
pub type Fields = Vec<(&'static str, &'static str, usize)>;

/// One message: Rust name, C type, Rust size, service, event service, fields.
pub type Msg = (
    &'static str,
    &'static str,
    usize,
    &'static str,
    &'static str,
    Fields,
);

/// Every message type, with each of its fields.
pub fn messages() -> Vec<Msg> {
    vec![
        (
            "ImuSample",
            "ldvnav_imu_sample_t",
            size_of::<ImuSample>(),
            service::IMU,
            service::IMU_EVENT,
            fields!(ImuSample {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                device_t_us: U64,
                device_counter: U32,
                reserved: U32,
                dt_s: F64,
                d_theta_rad: F64X3,
                d_v_mps: F64X3
            }),
        ),
        (
            "LdvSample",
            "ldvnav_ldv_sample_t",
            size_of::<LdvSample>(),
            service::LDV,
            service::LDV_EVENT,
            fields!(LdvSample {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                device_t_us: U64,
                device_counter: U32,
                device_status: U32,
                speed_mps: F64
            }),
        ),
        (
            "DriverStatus",
            "ldvnav_driver_status_t",
            size_of::<DriverStatus>(),
            service::DRIVER_STATUS,
            service::DRIVER_STATUS_EVENT,
            fields!(DriverStatus {
                schema: U32,
                driver: U32,
                seq: U64,
                t_ns: U64,
                published: U64,
                received: U64,
                crc_errors: U64,
                malformed: U64,
                resyncs: U64,
                counter_gaps: U64,
                duplicates: U64,
                link_errors: U64,
                link_up: U32,
                reserved: U32
            }),
        ),
        (
            "VelocityMsg",
            "ldvnav_velocity_msg_t",
            size_of::<VelocityMsg>(),
            service::VELOCITY,
            service::VELOCITY_EVENT,
            fields!(VelocityMsg {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                t_nav_us: U64,
                source_seq: U64,
                source_t_ns: U64,
                reading_mps: F64,
                speed_g_mps: F64,
                sigma_speed_mps: F64,
                v_b_m_mps: F64X3,
                v_b_n_mps: F64X3,
                sigma_v_n_mps: F64X3
            }),
        ),
        (
            "NavStateMsg",
            "ldvnav_nav_state_msg_t",
            size_of::<NavStateMsg>(),
            service::NAV,
            service::NAV_EVENT,
            fields!(NavStateMsg {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                t_nav_us: U64,
                source_seq: U64,
                source_t_ns: U64,
                phase: U32,
                reserved: U32,
                lat_rad: F64,
                lon_rad: F64,
                h_m: F64,
                v_n_mps: F64X3,
                euler_rad: F64X3,
                sigma_pos_m: F64X3,
                sigma_v_mps: F64X3,
                sigma_att_rad: F64X3,
                bias_g_radps: F64X3,
                bias_a_mps2: F64X3
            }),
        ),
        (
            "CalibrationMsg",
            "ldvnav_calibration_msg_t",
            size_of::<CalibrationMsg>(),
            service::CALIBRATION,
            service::CALIBRATION_EVENT,
            fields!(CalibrationMsg {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                t_nav_us: U64,
                values: F64X8,
                sigma: F64X8,
                converged_mask: U32,
                reserved: U32,
                slip_rad_per_mps2: F64,
                pitch_c_rad_per_mps2: F64,
                updates: U64,
                rejected: U64,
                zupts: U64,
                saved_generation: U64
            }),
        ),
        (
            "FusionStatus",
            "ldvnav_fusion_status_t",
            size_of::<FusionStatus>(),
            service::STATUS,
            service::STATUS_EVENT,
            fields!(FusionStatus {
                schema: U32,
                alarms: U32,
                seq: U64,
                t_ns: U64,
                phase: U32,
                reserved: U32,
                imu_rate_hz: F64,
                ldv_rate_hz: F64,
                imu_received: U64,
                ldv_received: U64,
                imu_lost: U64,
                ldv_lost: U64,
                duplicates: U64,
                late: U64,
                invalid: U64,
                imu_gaps_bridged: U64,
                updates: U64,
                gated: U64,
                last_nis: F64,
                mean_nis: F64,
                publisher_restarts: U64
            }),
        ),
        (
            "DrMsg",
            "ldvnav_dr_msg_t",
            size_of::<DrMsg>(),
            service::DR,
            service::DR_EVENT,
            fields!(DrMsg {
                schema: U32,
                flags: U32,
                seq: U64,
                t_ns: U64,
                t_nav_us: U64,
                lat_rad: F64,
                lon_rad: F64,
                h_m: F64,
                v_n_mps: F64X3,
                euler_rad: F64X3,
                distance_m: F64,
                calibration_updates: U64
            }),
        ),
    ]
}
