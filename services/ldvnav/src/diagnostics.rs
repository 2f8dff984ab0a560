//! `calibrate`'s model-mismatch diagnostics and excitation report
//! (docs/ldv-filter.md, "Diagnostics"): how the car's residuals compare with
//! what the filter assumes, row by row, and which parameters this drive
//! determined.
use nav_core::navigator::NavigatorState;
use serde_json::json;

/// Names of the car states (`nav_core::idx::CAR` order) in files.
pub const CAR_STATE_NAMES: [&str; nav_core::idx::N_CAR] = [
    "slip_rad_per_mps2",
    "pitch_compliance_rad_per_mps2",
    "slip_mid_rad_per_mps2",
    "roll_axis_below_m",
    "pitch_centre_ahead_m",
    "pitch_mid_rad_per_mps2",
    "slip_slow_rad_per_mps2",
    "pitch_slow_rad_per_mps2",
    "roll_gain_rad_per_mps2",
    "roll_axis_right_m",
    "slip_dist_short_rad_per_mps2",
    "slip_dist_long_rad_per_mps2",
    "pitch_centre_below_m",
];

/// Rows of the measurement in m axes.
const ROWS: [&str; 3] = ["lateral NHC", "LDV (forward)", "vertical NHC"];

/// Whether the rows say the model is violated beyond what it assumes.
pub fn model_mismatch(st: &NavigatorState) -> bool {
    st.row_noise.model_mismatch()
}

/// The `diagnostics` object of calibration.json.
pub fn diagnostics_json(st: &NavigatorState) -> serde_json::Value {
    let r = &st.row_noise;
    let rows: Vec<serde_json::Value> = (0..3)
        .map(|i| {
            json!({
                "row": ROWS[i],
                "white_sigma_mps": r.white_sigma_mps[i],
                "correlation_factor": r.factor[i],
                "factor_per_block": r.scale_factor[i],
                "mean_nis": r.mean_nis_row[i],
                "power_ratio": r.power_ratio[i],
                "ar": &r.ar[i][..r.ar_order],
            })
        })
        .collect();
    let ck = &st.clock;
    let imu: serde_json::Map<String, serde_json::Value> = IMU_STATE_NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| {
            (
                (*n).to_string(),
                json!({
                    "value": st.imu_scale.x[i],
                    "sigma": st.imu_scale_sigma[i],
                    "consider": st.imu_consider[i],
                }),
            )
        })
        .collect();
    json!({
        "rows": rows,
        "model_mismatch": model_mismatch(st),
        "gated_fraction": gated_fraction(st),
        "gate_lockouts": st.counters.lockouts,
        "late_readings": st.counters.late,
        "unresolved": unresolved(st),
        "time": {
            "delay_s": ck.delay_s,
            "delay_sigma_s": st.clock_sigma[0],
            "clock_rate": ck.rate,
            "clock_rate_sigma": st.clock_sigma[1],
            "t_ref_s": ck.t_ref_s,
        },
        "imu": imu,
        "dk_includes_forward_accel_scale": true,
    })
}

/// Names of the IMU states (`nav_core::idx::IMU_SF` order) in files.
pub const IMU_STATE_NAMES: [&str; nav_core::idx::N_IMU_SF] = [
    "gyro_z_scale",
    "yaw_rate_into_gyro_x_rad",
    "yaw_rate_into_gyro_y_rad",
    "accel_x_scale",
    "forward_force_into_accel_x_rad",
];

fn gated_fraction(st: &NavigatorState) -> f64 {
    let c = &st.counters;
    c.rejected as f64 / (c.updates + c.rejected).max(1) as f64
}

/// The calibration parameters this drive did not determine, each with what
/// would resolve it.
fn unresolved(st: &NavigatorState) -> Vec<serde_json::Value> {
    let names = crate::plots::CAL_NAMES;
    (0..8)
        .filter(|&i| !st.converged[i])
        .map(|i| json!({"parameter": names[i], "needs": needs(i)}))
        .collect()
}

/// What excites parameter `i` (docs/ldv-filter.md, "Observability").
fn needs(i: usize) -> &'static str {
    match i {
        0 => "speed (the vertical row), driving at several speeds",
        1 => "speed and turns (the lateral row), with accelerations for the heading error",
        2 => "speed (the LDV row)",
        4 => "yaw rate at several speeds (turns, U-turns)",
        3 | 6 => "roll rate (a slalom); bounded by the roll axis's sideways position",
        _ => "roll rate (a slalom); bounded by the roll axis's depth, which no manoeuvre separates",
    }
}

/// Print the diagnostics after the calibration table.
#[allow(clippy::needless_range_loop)] // i indexes the report's parallel arrays
pub fn print_diagnostics(st: &NavigatorState) {
    let r = &st.row_noise;
    println!(
        "  row noise measured over the drive (L.10a)-(L.10d), after the prewhitening (L.10h) with its AR coefficients:"
    );
    for i in 0..3 {
        let ar: Vec<String> = r.ar[i][..r.ar_order]
            .iter()
            .map(|a| format!("{a:+.2}"))
            .collect();
        println!(
            "    {:<14} white {:>7.4} m/s  correlation factor {:>6.1}  mean NIS {:>5.2}  power / assumed {:>6.2}  AR [{}]",
            ROWS[i], r.white_sigma_mps[i], r.factor[i], r.mean_nis_row[i], r.power_ratio[i], ar.join(" ")
        );
    }
    let per_block: Vec<String> = (0..3)
        .map(|i| {
            let f: Vec<String> = r.scale_factor[i]
                .iter()
                .map(|f| format!("{f:.2}"))
                .collect();
            format!("{} [{}]", ROWS[i], f.join(" "))
        })
        .collect();
    println!(
        "  correlation factor per block length {:?} s (L.10f), the largest applies: {}",
        r.block_s,
        per_block.join(", ")
    );
    println!(
        "  gated {:.2} % of the moving readings{}",
        100.0 * gated_fraction(st),
        if model_mismatch(st) {
            "; MODEL_MISMATCH: a row's residuals exceed what the filter assumes"
        } else {
            ""
        }
    );
    if st.counters.lockouts > 0 {
        println!(
            "  GATE_LOCKOUT: {} times a 2 s block of readings was mostly rejected; recovered by reopening dk, the delay and the clock rate (L.20)",
            st.counters.lockouts
        );
    }
    let (ck, cs) = (&st.clock, &st.clock_sigma);
    if cs[0] > 0.0 {
        println!(
            "  LDV delay on the IMU clock {:.2} +- {:.2} ms at t = {:.1} s; clock rate {:+.2} +- {:.2} ppm (L.17)",
            ck.delay_s * 1e3,
            cs[0] * 1e3,
            ck.t_ref_s,
            ck.rate * 1e6,
            cs[1] * 1e6
        );
    }
    if st.imu_scale_sigma[0] > 0.0 {
        let v: Vec<String> = (0..nav_core::idx::N_IMU_SF)
            .map(|i| {
                if st.imu_consider[i] {
                    format!(
                        "{} not estimated (consider: data sheet +- {:.1} ppm)",
                        IMU_STATE_NAMES[i],
                        st.imu_scale_sigma[i] * 1e6
                    )
                } else {
                    format!(
                        "{} {:+.1} +- {:.1} ppm",
                        IMU_STATE_NAMES[i],
                        st.imu_scale.x[i] * 1e6,
                        st.imu_scale_sigma[i] * 1e6
                    )
                }
            })
            .collect();
        println!("  IMU (L.21): {}", v.join(", "));
        if st.imu_consider.iter().any(|&c| c) {
            println!("  a realistic car's turns alias into the IMU states marked consider: they keep the data sheet's sigma, and the others' sigmas include them (L.21a)");
        }
        println!("  dk's sigma includes the forward accelerometer's scale factor, which LDV-only aiding cannot tell from dk (L.23)");
    }
    for i in (0..nav_core::idx::N_CAR).filter(|&i| st.car_consider[i]) {
        println!(
            "  {} not estimated (consider: prior {:.2} +- {:.2}); the vertical lever arms' sigmas carry it (L.3e), (L.3f)",
            CAR_STATE_NAMES[i],
            st.cal.car_array()[i],
            st.car_sigma[i]
        );
    }
    let names = crate::plots::CAL_NAMES;
    for i in (0..8).filter(|&i| !st.converged[i]) {
        println!("  {} unresolved: needs {}", names[i], needs(i));
    }
}
