//! The Monte-Carlo tier over the family of cars (docs/ldv-filter.md,
//! "Honesty by Monte-Carlo"): 30 realistic cars, 10 whose slip relaxes over
//! a distance (T.12a; seeds the other 30 do not have) and 10 ideal ones, each with
//! its own town drive, IMU biases and noise (on a realistic car also the
//! IMU's scale factors and non-orthogonality, `family::family_sensors`) and
//! a true calibration drawn from the filter's prior, seeds fixed. The default (realistic) model,
//! configured for these sensors (no bias drift), must
//! keep dk, phi_x, phi_z, l_bg_y and l_mg_x - l_bg_x inside 2x the tight
//! bounds on realistic cars and inside them on ideal ones, every quantity
//! inside 4 sigma, at most 1 % of (quantity, run) pairs outside 3 sigma, no
//! converged flag on an error beyond 4 sigma, no quantity over-confident on
//! average (mean (err/sigma)^2 at most 1.5), no dk bias (mean err/sigma under
//! 0.3), at most 2 % of readings gated. Drives:
//! 5 min static + 15 min of driving (the 40-minute version is the `family`
//! example, figures in the docs).
use nav_core::idx;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::family::{self, Car, RunLength, RunResult};

fn runs(jobs: Vec<(u64, Car)>, cfg: LdvFilterConfig) -> Vec<RunResult> {
    family::run_parallel(&jobs, |&(seed, car)| {
        family::run(seed, car, cfg, RunLength::TIER)
    })
}

#[test]
fn realistic_model_is_right_and_honest_across_the_family() {
    let jobs: Vec<(u64, Car)> = (0..30)
        .map(|i| (2000 + i, Car::Realistic))
        .chain((0..10).map(|i| (2030 + i, Car::Relaxing)))
        .chain((0..10).map(|i| (2500 + i, Car::Ideal)))
        .collect();
    // The filter configured for the sensors simulated here: the default
    // data sheet without bias drift (their biases are random constants;
    // the drifting ones are the real-sensor tier's, tests/sensors.rs).
    let mut cfg = LdvFilterConfig::default();
    nav_core::spec::SensorSpec::no_drift()
        .apply(&mut cfg)
        .expect("valid data sheet");
    let all = runs(jobs, cfg);
    for r in &all {
        let z: Vec<String> = (0..9)
            .map(|k| format!("{:+.1}", r.err[k] / r.sigma[k]))
            .collect();
        println!(
            "seed {} {:?}: {:.1} km, {} updates, {} gated | dk {:+.2e} phi_x {:+.4} phi_z {:+.4} deg l_bg_y {:+.2} mm dl_x {:+.2} mm | z {}",
            r.seed, r.car, r.distance_m / 1e3, r.updates, r.gated, r.err[2],
            r.err[0].to_degrees(), r.err[1].to_degrees(), r.err[4] * 1e3, r.err[8] * 1e3, z.join(" ")
        );
    }
    println!("{}", family::table(&all));
    // Per kind of car too (the rules below are over all 50): the realistic
    // cars' own figures are what docs/ldv-filter.md quotes.
    for car in [Car::Realistic, Car::Relaxing, Car::Ideal] {
        let some: Vec<RunResult> = all.iter().filter(|r| r.car == car).cloned().collect();
        println!("{car:?} cars only:\n{}", family::table(&some));
    }
    let v = family::verdict(&all, false);
    // Every rule of the verdict (bounds, 4 sigma, converged flags, at most
    // 1 % of the pairs outside 3 sigma, gated fraction), then the mean
    // (err/sigma)^2 of each quantity at most 1.5 (not over-confident).
    let mut bad = v.bad.clone();
    // Every quantity, the vertical lever arms included: they were guarded
    // at 2.0 (mean z^2 1.50-1.56) until the rows' noise was measured at the
    // suspension's band too (L.10f); 1.41 and 1.43 then, 1.42 and 1.45 with
    // the body's rate against the road (L.3c) and O_g's squat input (L.3b),
    // 1.45 and 1.47 with ten readings per update (L.15b) and the prewhitened
    // NHC rows (L.10h).
    for i in 0..9 {
        if v.mean_z2[i] > 1.5 {
            bad.push(format!(
                "{}: mean (err/sigma)^2 {:.2} > 1.5",
                family::NAMES[i],
                v.mean_z2[i]
            ));
        }
    }
    // No dk bias (issue #14 item 5): the mean error under 0.3 sigma.
    if v.mean_z[2].abs() >= 0.3 {
        bad.push(format!(
            "dk mean err/sigma {:+.2} (bias; the rule is under 0.3)",
            v.mean_z[2]
        ));
    }
    for r in &all {
        // (L.3e), (L.3f): the roll axis's and the pitch centre's depths are
        // consider states, never updated: they end at their priors, value
        // and sigma.
        let c = r.state.cal.car_array();
        for (i, (mean, sigma)) in [
            (idx::ROLL_AXIS, nav_core::calib::ROLL_AXIS_PRIOR),
            (idx::PITCH_DEPTH, nav_core::calib::PITCH_CENTRE_BELOW_PRIOR),
        ] {
            let k = i - idx::CAR.start;
            if c[k] != mean || (r.state.car_sigma[k] - sigma).abs() > 1e-12 {
                bad.push(format!(
                    "seed {}: considered car state {k} moved to {} +- {} (L.3e), (L.3f)",
                    r.seed, c[k], r.state.car_sigma[k]
                ));
            }
        }
        let moving = r.updates + r.gated;
        if r.gated as f64 > 0.02 * moving as f64 {
            bad.push(format!(
                "seed {}: {} of {moving} readings gated (> 2 %)",
                r.seed, r.gated
            ));
        }
    }
    println!(
        "phi_x: max |z| {:.1}, mean z^2 {:.2}; dk mean z {:+.2}",
        v.max_z[0], v.mean_z2[0], v.mean_z[2]
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
