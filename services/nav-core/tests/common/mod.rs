//! Shared helpers of the calibration tests: run a simulated drive through the
//! navigator and judge the estimates against the simulator's truth.
#![allow(dead_code)]
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::navigator::{Navigator, NavigatorConfig, NavigatorState};
use nav_core::InsConfig;
use nav_sim::{replay::replay, Recording, SimConfig};

/// The paper's calibration (Table 1) with a 5 cm forward lever arm of O_b,
/// so that every column of the Jacobian tests is exercised.
pub fn jacobian_cal() -> nav_core::calib::LdvCalibration {
    nav_core::calib::LdvCalibration {
        dk: -3e-4,
        phi_x: 0.324f64.to_radians(),
        phi_z: (-0.832f64).to_radians(),
        l_bg_m: nav_core::Vec3::new(0.05, -0.70, 0.26),
        l_mg_x: 0.99,
        l_mg_z: 0.18,
        ..Default::default()
    }
}

/// Names in state order.
pub const NAMES: [&str; 8] = [
    "phi_x", "phi_z", "dk", "l_bg_x", "l_bg_y", "l_bg_z", "l_mg_x", "l_mg_z",
];
/// The bounds in SI (rad, rad, 1, m).
pub const BOUNDS: [f64; 8] = [
    0.005 * std::f64::consts::PI / 180.0,
    0.005 * std::f64::consts::PI / 180.0,
    3e-5,
    0.005,
    0.005,
    0.005,
    0.005,
    0.005,
];
/// States the drive observes strongly (phi_x, phi_z, dk, l_bg_y).
pub const STRONG: [usize; 4] = [0, 1, 2, 4];

/// True calibration in state order.
pub fn truth8(c: &SimConfig) -> [f64; 8] {
    c.true_calibration()
}

/// Run a recording through a navigator with the given LDV configuration.
pub fn run(rec: &Recording, static_s: f64, ldv: LdvFilterConfig) -> NavigatorState {
    let mut ins = InsConfig::new(rec.config.start);
    ins.static_s = static_s;
    ins.coarse_s = nav_core::settings::coarse_s_for(static_s);
    let mut nav = Navigator::new(NavigatorConfig { ins, ldv }).unwrap();
    replay(rec, &mut nav, |_, _| {});
    nav.state()
}

/// The paper's carrier-centre configuration with optional slip and pitch states.
pub fn cc(slip: bool, pitch: bool) -> LdvFilterConfig {
    let mut c = LdvFilterConfig::paper();
    c.meas.model = LdvModelKind::CarrierCentre;
    c.meas.slip_state = slip;
    c.meas.pitch_state = pitch;
    c
}

/// Estimate, truth, sigma of a linear combination `sum a_i x_i`.
pub fn combo(st: &NavigatorState, t: &[f64; 8], a: &[(usize, f64)]) -> (f64, f64, f64) {
    let e = st.cal.as_array();
    let est: f64 = a.iter().map(|&(i, w)| w * e[i]).sum();
    let tru: f64 = a.iter().map(|&(i, w)| w * t[i]).sum();
    let mut var = 0.0;
    for &(i, wi) in a {
        for &(j, wj) in a {
            var += wi * wj * st.cal_cov[(i, j)];
        }
    }
    (est, tru, var.max(0.0).sqrt())
}

/// Judge a run: returns the list of violated requirements (empty = pass),
/// printing a table. `scale` multiplies every bound (2 for the realistic car).
pub fn judge(label: &str, st: &NavigatorState, t: &[f64; 8], scale: f64) -> Vec<String> {
    let e = st.cal.as_array();
    let s = st.cal_sigma;
    let mut bad = Vec::new();
    println!(
        "{label}: {} updates, {} gated",
        st.counters.updates, st.counters.rejected
    );
    for i in 0..8 {
        let err = e[i] - t[i];
        let b = BOUNDS[i] * scale;
        let unresolved = s[i] >= b / 3.0;
        let k = if i < 2 {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        println!(
            "  {:7} err {:+.3e} sigma {:.3e} bound {:.1e} ({:+.2} sigma){}",
            NAMES[i],
            err * k,
            s[i] * k,
            b * k,
            err / s[i],
            if unresolved { " unresolved" } else { "" }
        );
        if STRONG.contains(&i) && err.abs() > b {
            bad.push(format!(
                "{label}: {} error {err:.3e} beyond bound {b:.1e}",
                NAMES[i]
            ));
        }
        if !STRONG.contains(&i) && !unresolved && err.abs() > b {
            bad.push(format!("{label}: {} error {err:.3e} beyond bound {b:.1e} while reported resolved (sigma {:.2e})", NAMES[i], s[i]));
        }
        if err.abs() > 3.0 * s[i] {
            bad.push(format!(
                "{label}: {} error {err:.3e} outside 3 sigma ({:.2e})",
                NAMES[i], s[i]
            ));
        }
    }
    // What the forward row sees in yaw (strong), and in pitch (weak).
    for (name, a, strong) in [
        ("l_mg_x-l_bg_x", [(6, 1.0), (3, -1.0)], true),
        ("l_mg_z-l_bg_z", [(7, 1.0), (5, -1.0)], false),
    ] {
        let (est, tru, sig) = combo(st, t, &a);
        let err = est - tru;
        let b = 0.005 * scale;
        println!(
            "  {name} err {err:+.3e} sigma {sig:.3e} ({:+.2} sigma)",
            err / sig
        );
        if (strong || sig < b / 3.0) && err.abs() > b {
            bad.push(format!("{label}: {name} error {err:.3e} beyond bound {b}"));
        }
        if err.abs() > 3.0 * sig {
            bad.push(format!(
                "{label}: {name} error {err:.3e} outside 3 sigma ({sig:.2e})"
            ));
        }
    }
    bad
}
