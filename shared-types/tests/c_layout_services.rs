//! The C header's service messages agree with the Rust layout, field by
//! field: the C program is generated from the same field lists the Rust side
//! checks with `offset_of!`. Without a C compiler the test says SKIPPED loudly.
use ldvnav_types::{CalibrationMsg, DrMsg, FusionStatus, NavStateMsg, VelocityMsg};
use std::mem::{offset_of, size_of};

mod common;

/// (C type, Rust size, [(field, Rust offset)]).
type Layout = (&'static str, usize, Vec<(&'static str, usize)>);

macro_rules! layout {
    ($t:ty, $c:literal, [$($f:ident),* $(,)?]) => {
        ($c, size_of::<$t>(), vec![$((stringify!($f), offset_of!($t, $f))),*])
    };
}

fn layouts() -> Vec<Layout> {
    vec![
        layout!(
            VelocityMsg,
            "ldvnav_velocity_msg_t",
            [
                schema,
                flags,
                seq,
                t_ns,
                t_nav_us,
                source_seq,
                source_t_ns,
                reading_mps,
                speed_g_mps,
                sigma_speed_mps,
                v_b_m_mps,
                v_b_n_mps,
                sigma_v_n_mps
            ]
        ),
        layout!(
            NavStateMsg,
            "ldvnav_nav_state_msg_t",
            [
                schema,
                flags,
                seq,
                t_ns,
                t_nav_us,
                source_seq,
                source_t_ns,
                phase,
                reserved,
                lat_rad,
                lon_rad,
                h_m,
                v_n_mps,
                euler_rad,
                sigma_pos_m,
                sigma_v_mps,
                sigma_att_rad,
                bias_g_radps,
                bias_a_mps2
            ]
        ),
        layout!(
            CalibrationMsg,
            "ldvnav_calibration_msg_t",
            [
                schema,
                flags,
                seq,
                t_ns,
                t_nav_us,
                values,
                sigma,
                converged_mask,
                reserved,
                slip_rad_per_mps2,
                pitch_c_rad_per_mps2,
                updates,
                rejected,
                zupts,
                saved_generation
            ]
        ),
        layout!(
            FusionStatus,
            "ldvnav_fusion_status_t",
            [
                schema,
                alarms,
                seq,
                t_ns,
                phase,
                reserved,
                imu_rate_hz,
                ldv_rate_hz,
                imu_received,
                ldv_received,
                imu_lost,
                ldv_lost,
                duplicates,
                late,
                invalid,
                imu_gaps_bridged,
                updates,
                gated,
                last_nis,
                mean_nis,
                publisher_restarts
            ]
        ),
        layout!(
            DrMsg,
            "ldvnav_dr_msg_t",
            [
                schema,
                flags,
                seq,
                t_ns,
                t_nav_us,
                lat_rad,
                lon_rad,
                h_m,
                v_n_mps,
                euler_rad,
                distance_m,
                calibration_updates
            ]
        ),
    ]
}

#[test]
fn c_header_service_messages_match_rust_layout() {
    let ls = layouts();
    let mut prog = String::from(
        "#include <stdio.h>\n#include <stddef.h>\n#include \"ldvnav_types.h\"\nint main(void) {\n",
    );
    for (c, _, fields) in &ls {
        prog += &format!("  printf(\"{c} %zu\\n\", sizeof({c}));\n");
        for (f, _) in fields {
            prog += &format!("  printf(\"{c}.{f} %zu\\n\", offsetof({c}, {f}));\n");
        }
    }
    prog += "  return 0;\n}\n";
    let Some(c) = common::run_c(&prog, "C header service-message layout test") else {
        return;
    };
    // The sizes docs/messages.md states.
    let sizes: Vec<usize> = ls.iter().map(|l| l.1).collect();
    assert_eq!(sizes, [144, 248, 216, 152, 120], "update docs/messages.md");
    let mut checked = 0;
    for (ct, size, fields) in &ls {
        assert_eq!(c.get(*ct), Some(size), "{ct} size");
        for (f, off) in fields {
            assert_eq!(c.get(&format!("{ct}.{f}")), Some(off), "{ct}.{f}");
            checked += 1;
        }
    }
    println!(
        "C header matches {checked} fields of {} service messages",
        ls.len()
    );
}
