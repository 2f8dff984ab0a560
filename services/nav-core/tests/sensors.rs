//! The Monte-Carlo tier over real sensors and clocks (issue 15,
//! docs/ldv-filter.md "Real sensors and clocks"): each effect alone on the
//! ideal car (engine and road vibration of the IMU case, sways while
//! aligning, IMU scale factors and non-orthogonality, Gauss-Markov bias
//! drift, LDV window and latency, IMU crystal with counter stamps, LDV
//! dropouts and outliers), and all
//! of them together on ideal and on realistic cars; every parameter drawn
//! per seed from its range, seeds fixed. Rules: dk, phi_x, phi_z, l_bg_y and
//! l_mg_x - l_bg_x inside 2x the tight bounds (dk's widened by the run's
//! true forward-accelerometer scale factor, which LDV-only aiding cannot
//! tell from dk, (L.23)); every quantity, the delay and the clock rate
//! inside 4 sigma; at most 1 % of pairs outside 3 sigma; no converged flag
//! on an error beyond 4 sigma; under 2 % of readings gated on every run; no
//! gate lock-out; ZUPTs at the stops with the engine idling; realistic cars
//! under the same rules.
use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::family::{self, Car, RunLength, RunResult};
use nav_sim::Effects;

fn runs(jobs: Vec<(u64, Car, Effects)>) -> Vec<(RunResult, Effects)> {
    family::run_parallel(&jobs, |&(seed, car, on)| {
        let cfg = LdvFilterConfig::default();
        (family::run_sensors(seed, car, on, cfg, RunLength::TIER), on)
    })
}

fn alone(i: u64) -> Effects {
    let mut e = Effects::NONE;
    match i {
        0 => e.vibration = true,
        1 => e.sways = true,
        2 => e.imu_errors = true,
        3 => e.drift = true,
        4 => e.ldv_timing = true,
        5 => e.clock = true,
        _ => e.ldv_faults = true,
    }
    e
}

#[test]
fn real_sensors_each_alone_and_all_together() {
    let jobs: Vec<(u64, Car, Effects)> = (0..21)
        .map(|i| (3100 + i, Car::Ideal, alone(i / 3)))
        .chain((0..6).map(|i| (3200 + i, Car::Ideal, Effects::ALL)))
        .chain((0..6).map(|i| (3300 + i, Car::Realistic, Effects::ALL)))
        .collect();
    let all = runs(jobs);
    for (r, on) in &all {
        let z: Vec<String> = (0..9)
            .map(|k| format!("{:+.1}", r.err[k] / r.sigma[k]))
            .collect();
        println!(
            "seed {} {:?} {on:?}: {} updates, {} gated, {} zupts, {} lockouts | dk {:+.2e} phi_x {:+.4} phi_z {:+.4} deg l_bg_y {:+.2} mm | delay {:+.3} ms ({:+.1}) rate {:+.2} ppm ({:+.1}) | z {}",
            r.seed, r.car, r.updates, r.gated, r.zupts, r.state.counters.lockouts, r.err[2],
            r.err[0].to_degrees(), r.err[1].to_degrees(), r.err[4] * 1e3,
            r.time_err[0] * 1e3, r.time_err[0] / r.time_sigma[0],
            r.time_err[1] * 1e6, r.time_err[1] / r.time_sigma[1], z.join(" ")
        );
    }
    let imu_max: Vec<String> = (0..5)
        .map(|i| {
            let m = all
                .iter()
                .map(|(r, _)| (r.imu_err[i] / r.imu_sigma[i]).abs())
                .fold(0.0, f64::max);
            format!("{m:.2}")
        })
        .collect();
    println!("IMU states (L.21), max |err/sigma|: {}", imu_max.join(" "));
    let results: Vec<RunResult> = all.iter().map(|(r, _)| r.clone()).collect();
    println!("{}", family::table(&results));
    let v = family::verdict_with(&results, false, |_| 2.0);
    // Every rule of the verdict, the 1 % of pairs outside 3 sigma
    // included (realistic cars too: phi_x and l_bg_x / l_mg_x are no longer
    // left out since the row-noise start of (L.10e) and the pitch input of
    // (L.3b)).
    let mut bad = v.bad.clone();
    for (r, on) in &all {
        if r.state.counters.lockouts > 0 {
            bad.push(format!(
                "seed {}: {} gate lock-outs",
                r.seed, r.state.counters.lockouts
            ));
        }
        // The IMU states are claims too (L.21): inside 4 sigma.
        for (i, (e, sg)) in r.imu_err.iter().zip(r.imu_sigma).enumerate() {
            if sg > 0.0 && (e / sg).abs() > 4.0 {
                bad.push(format!(
                    "seed {}: IMU state {i} at {:+.1} sigma",
                    r.seed,
                    e / sg
                ));
            }
        }
        // (L.15c): the LDV's outliers are left out one by one.
        let c = r.state.counters;
        if on.ldv_faults && (c.screened == 0 || c.screened > c.rejected) {
            bad.push(format!(
                "seed {}: {} of {} rejected readings screened with LDV faults (L.15c)",
                r.seed, c.screened, c.rejected
            ));
        }
        if on.vibration && r.zupts == 0 {
            bad.push(format!("seed {}: no ZUPT with the engine idling", r.seed));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
