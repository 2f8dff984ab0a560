//! Bench binary: cost per IMU epoch of the whole navigator (mechanisation,
//! covariance propagation, 3-D LDV/NHC update at 100 Hz, feedback) on the
//! simulated 40-minute paper drive, alignment and navigation timed apart.
//! `cargo run --release -p nav-core --example filter_throughput [-- REPEATS [short]]`
//! (`short`: the 6.5-minute drive with a 60 s static start, for
//! `valgrind --tool=callgrind --toggle-collect='*Navigator*push_*'`).
use nav_core::navigator::{LdvSample, Navigator, NavigatorConfig};
use nav_core::{InsConfig, Phase};
use nav_sim::{drives, simulate, SimConfig};
use std::time::Instant;

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(3);
    let short = std::env::args().nth(2).is_some_and(|a| a == "short");
    let cfg = SimConfig::paper(1);
    let (profile, static_s) = if short {
        (drives::short_drive(60.0, 30.0), 60.0)
    } else {
        (drives::paper_drive(30.0), 900.0)
    };
    let rec = simulate(&profile, &cfg);
    let ldv: Vec<LdvSample> = rec
        .ldv
        .iter()
        .map(|l| LdvSample {
            t_s: l.t_s,
            speed_mps: l.speed_mps,
        })
        .collect();
    let mut best = (f64::INFINITY, f64::INFINITY);
    let (mut n_align, mut n_nav) = (0usize, 0usize);
    for _ in 0..repeats {
        let mut ins = InsConfig::new(cfg.start);
        ins.static_s = static_s;
        ins.coarse_s = (static_s / 15.0).clamp(1.0, 60.0);
        let mut nav = Navigator::new(NavigatorConfig {
            ins,
            ldv: Default::default(),
        })
        .unwrap();
        let (mut j, mut k_nav) = (0, rec.imu.len());
        let t0 = Instant::now();
        let mut t_nav = t0;
        for (k, s) in rec.imu.iter().enumerate() {
            let _ = nav.push_imu(s);
            while j < ldv.len() && ldv[j].t_s <= s.t_s {
                let _ = nav.push_ldv(&ldv[j]);
                j += 1;
            }
            if k_nav == rec.imu.len() && nav.phase() == Phase::Navigating {
                k_nav = k + 1;
                t_nav = Instant::now();
            }
        }
        let t1 = Instant::now();
        std::hint::black_box(nav.state().cal.dk);
        n_align = k_nav;
        n_nav = rec.imu.len() - k_nav;
        let a = (t_nav - t0).as_secs_f64() / n_align as f64;
        let b = (t1 - t_nav).as_secs_f64() / n_nav as f64;
        best = (best.0.min(a), best.1.min(b));
    }
    println!(
        "alignment: {n_align} epochs, {:.3} us/epoch; navigation + calibration filter: {n_nav} epochs, {:.3} us/epoch ({:.0} epochs/s); best of {repeats}",
        best.0 * 1e6,
        best.1 * 1e6,
        1.0 / best.1
    );
}
