//! The Python client's ctypes mirrors (`clients/python/ldvnav/messages.py`)
//! are generated from the Rust layout here and compared with the committed
//! file: every message's fields with their Rust offsets (which must tile the
//! struct exactly, so no field is left out), its size, its iceoryx2 type name
//! and its services. Regenerate on purpose with
//! `UPDATE_PYTHON=1 cargo test -p ldvnav-types --test python_mirror`.
use ldvnav_types::*;
use std::fmt::Write;
use std::mem::{offset_of, size_of};

/// (field, ctypes type, Rust offset) of each field of `$t`, in order.
macro_rules! fields {
    ($t:ty { $($f:ident : $c:expr),* $(,)? }) => {
        vec![$((stringify!($f), $c, offset_of!($t, $f))),*]
    };
}

const U32: &str = "ctypes.c_uint32";
const U64: &str = "ctypes.c_uint64";
const F64: &str = "ctypes.c_double";
const F64X3: &str = "ctypes.c_double * 3";
const F64X8: &str = "ctypes.c_double * 8";

fn ctype_size(c: &str) -> usize {
    match c {
        U32 => 4,
        U64 | F64 => 8,
        F64X3 => 24,
        F64X8 => 64,
        _ => panic!("{c}"),
    }
}

type Fields = Vec<(&'static str, &'static str, usize)>;

fn messages() -> Vec<(&'static str, usize, &'static str, &'static str, Fields)> {
    vec![
        (
            "ImuSample",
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

fn generate() -> String {
    let sources = [
        include_str!("../src/lib.rs"),
        include_str!("../src/fusion.rs"),
    ]
    .concat();
    let mut py = String::from(
        "\"\"\"ctypes mirrors of the ldv-nav messages (docs/messages.md).\n\n\
         GENERATED from the Rust layout by shared-types/tests/python_mirror.rs; do not edit.\n\
         Regenerate: UPDATE_PYTHON=1 cargo test -p ldvnav-types --test python_mirror\n\"\"\"\n\n\
         import ctypes\n\n",
    );
    let _ = writeln!(py, "SCHEMA_VERSION = {SCHEMA_VERSION}\n");
    let all = messages();
    for (name, size, svc, event, fields) in &all {
        // The fields tile the struct, each as long as its ctypes type (the
        // Rust size is the distance to the next field): none left out, none
        // misplaced, none of another width.
        assert_eq!(fields[0].2, 0, "{name}: its first field is missing");
        for (k, (f, c, off)) in fields.iter().enumerate() {
            let end = fields.get(k + 1).map_or(*size, |x| x.2);
            assert_eq!(
                end - off,
                ctype_size(c),
                "{name}.{f}: not {c}, or a field after it is missing"
            );
        }
        let type_name = format!("ldvnav::{name}.v{SCHEMA_VERSION}");
        assert!(
            sources.contains(&format!("#[type_name(\"{type_name}\")]")),
            "{name}: its iceoryx2 type name is not {type_name}"
        );
        let _ = writeln!(py, "\nclass {name}(ctypes.Structure):");
        let _ = writeln!(
            py,
            "    \"\"\"`ldvnav_types::{name}`, service `{svc}`.\"\"\"\n"
        );
        let _ = writeln!(py, "    _fields_ = [");
        for (f, c, _) in fields {
            let _ = writeln!(py, "        (\"{f}\", {c}),");
        }
        let _ = writeln!(py, "    ]");
        let _ = writeln!(py, "    SERVICE = \"{svc}\"");
        let _ = writeln!(py, "    EVENT = \"{event}\"");
        let _ = writeln!(py, "    RUST_SIZE = {size}");
        let offs: Vec<String> = fields
            .iter()
            .map(|(f, _, o)| format!("\"{f}\": {o}"))
            .collect();
        let _ = writeln!(py, "    RUST_OFFSETS = {{{}}}", offs.join(", "));
        let _ = writeln!(py, "\n    @staticmethod\n    def type_name() -> str:");
        let _ = writeln!(
            py,
            "        \"\"\"The iceoryx2 type name the Rust side registers.\"\"\""
        );
        let _ = writeln!(py, "        return \"{type_name}\"\n");
    }
    let names: Vec<&str> = all.iter().map(|m| m.0).collect();
    let _ = writeln!(py, "\nMESSAGES = [{}]", names.join(", "));
    py
}

#[test]
fn python_mirrors_are_generated_from_the_rust_layout() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../clients/python/ldvnav/messages.py"
    );
    let want = generate();
    if std::env::var_os("UPDATE_PYTHON").is_some() {
        std::fs::write(path, &want).unwrap();
    }
    let have = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        have == want,
        "{path} is not what the Rust layout gives; regenerate with UPDATE_PYTHON=1"
    );
    println!("{} message types mirrored", messages().len());
}
