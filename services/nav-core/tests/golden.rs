//! Change indication: one short deterministic run (simulated short drive,
//! alignment, calibration) printed with 10 significant digits and compared
//! byte for byte with the committed `tests/golden/short_drive.txt`. Any
//! numerical change shows up as a diff in review. Regenerate on purpose with
//! `UPDATE_GOLDEN=1 cargo test --profile ci -p nav-core --test golden`.
mod common;
use common::*;
use nav_core::navigator::{Navigator, NavigatorConfig};
use nav_core::InsConfig;
use nav_sim::{drives, replay::replay, simulate, SimConfig};
use std::fmt::Write;

fn produce() -> String {
    let cfg = SimConfig::paper(42);
    let rec = simulate(&drives::short_drive(60.0, 30.0), &cfg);
    let mut ins = InsConfig::new(cfg.start);
    ins.static_s = 60.0;
    ins.coarse_s = 4.0;
    let mut nav = Navigator::new(NavigatorConfig {
        ins,
        ldv: cc(true, false),
    })
    .unwrap();
    let mut out = String::from("# t_s phase lat_deg lon_deg h_m roll_deg pitch_deg yaw_deg | phi_x phi_z dk l_bg_x l_bg_y l_bg_z l_mg_x l_mg_z slip | sigmas\n");
    replay(&rec, &mut nav, |k, n| {
        if (k + 1) % 2000 == 0 {
            let s = n.state();
            let _ = write!(
                out,
                "{:.3} {:?} {:.10e} {:.10e} {:.10e} {:.10e} {:.10e} {:.10e} |",
                s.nav.t_s,
                s.phase,
                s.nav.pos.lat_rad.to_degrees(),
                s.nav.pos.lon_rad.to_degrees(),
                s.nav.pos.h_m,
                s.euler.roll.to_degrees(),
                s.euler.pitch.to_degrees(),
                s.euler.yaw.to_degrees()
            );
            for x in s.cal.as_array().iter().chain([s.cal.slip].iter()) {
                let _ = write!(out, " {x:.10e}");
            }
            let _ = write!(out, " |");
            for x in s.cal_sigma.iter().chain([s.car_sigma[0]].iter()) {
                let _ = write!(out, " {x:.4e}");
            }
            let _ = writeln!(
                out,
                " | upd {} gated {} zupt {}",
                s.counters.updates, s.counters.rejected, s.counters.zupts
            );
        }
    });
    out
}

#[test]
fn short_run_matches_golden_file() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/short_drive.txt");
    let got = produce();
    // Determinism within one process first: two runs, identical bytes.
    assert_eq!(got, produce(), "the same input gave different output");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &got).unwrap();
        println!("golden file rewritten: {}", path.display());
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; generate it on purpose with UPDATE_GOLDEN=1",
            path.display()
        )
    });
    if got != want {
        for (i, (a, b)) in want.lines().zip(got.lines()).enumerate() {
            if a != b {
                panic!("golden mismatch at line {}:\n  want {a}\n  got  {b}\n(regenerate on purpose with UPDATE_GOLDEN=1)", i + 1);
            }
        }
        panic!(
            "golden mismatch: {} lines expected, {} produced",
            want.lines().count(),
            got.lines().count()
        );
    }
}
