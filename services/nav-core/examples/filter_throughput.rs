//! Bench binary: cost per IMU epoch of the whole navigator (mechanisation,
//! covariance propagation, 3-D LDV/NHC update at 100 Hz, feedback) on a
//! simulated drive, alignment and navigation timed apart.
//! `cargo run --release -p nav-core --example filter_throughput [-- REPEATS [hour|paper|short] [MODEL]]`
//! (default: 5 repeats of the one-hour drive, the default model; MODEL is
//! `realistic`, `paper` or `traditional`, as `ldvnav calibrate --model`). The drive is simulated and
//! aligned once; each repeat replays the navigation phase from a clone of
//! the aligned navigator, and the best repeat is reported. `short` (6.5-min
//! drive, 60 s static) is for `scripts/filter_instructions.sh` (callgrind).
use nav_core::navigator::{Navigator, NavigatorConfig};
use nav_core::preset::FilterModel;
use nav_core::Phase;
use nav_sim::replay::{ldv_samples, push_epoch};
use nav_sim::{drives, simulate, SimConfig};
use std::time::Instant;

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let drive = std::env::args().nth(2).unwrap_or_else(|| "hour".into());
    let cfg = SimConfig::paper(1);
    let (profile, static_s) = match drive.as_str() {
        "short" => (drives::short_drive(60.0, 30.0), 60.0),
        "paper" => (drives::paper_drive(30.0), 900.0),
        "hour" => (drives::hour_drive(30.0), 300.0),
        other => panic!("unknown drive {other:?}: hour, paper or short"),
    };
    let rec = simulate(&profile, &cfg);
    let ldv = ldv_samples(&rec);
    let model: FilterModel = std::env::args()
        .nth(3)
        .map_or(Ok(FilterModel::Realistic), |m| m.parse())
        .expect("model: realistic, paper or traditional");
    // As `nav_sim::replay::navigator`, with the model's configuration.
    let mut ins = nav_core::InsConfig::new(rec.config.start);
    ins.static_s = static_s;
    ins.coarse_s = nav_core::settings::coarse_s_for(static_s);
    let mut nav = Navigator::new(NavigatorConfig {
        ins,
        ldv: model.config(),
    })
    .expect("a preset is valid");

    // Alignment, once: until the navigator hands over to the aided filter.
    let mut j = 0;
    let t0 = Instant::now();
    let mut k_nav = rec.imu.len();
    for (k, s) in rec.imu.iter().enumerate() {
        push_epoch(&mut nav, s, &ldv, &mut j);
        if nav.phase() == Phase::Navigating {
            k_nav = k + 1;
            break;
        }
    }
    let t_align = t0.elapsed().as_secs_f64() / k_nav as f64;
    let n_nav = rec.imu.len() - k_nav;
    assert!(n_nav > 0, "the drive never left alignment");

    // Navigation phase from the aligned snapshot, `repeats` times.
    let mut best = f64::INFINITY;
    let mut updates = 0;
    for _ in 0..repeats.max(1) {
        let mut nav = nav.clone();
        let mut j = j;
        let t0 = Instant::now();
        for s in &rec.imu[k_nav..] {
            push_epoch(&mut nav, s, &ldv, &mut j);
        }
        best = best.min(t0.elapsed().as_secs_f64() / n_nav as f64);
        updates = std::hint::black_box(nav.state()).counters.updates;
    }
    println!(
        "{drive} drive, {} model: alignment {k_nav} epochs, {:.3} us/epoch; navigation + calibration filter: {n_nav} epochs ({updates} LDV/NHC updates), {:.3} us/epoch ({:.0} epochs/s); best of {repeats}",
        model.name(),
        t_align * 1e6,
        best * 1e6,
        1.0 / best
    );
}
