//! Real sensors and clocks, one variant per effect (issue 15's table):
//! `cargo run --release -p nav-sim --example sensors -- <ideal|realistic>
//! <effects> <first seed> <runs> [paper] [tier] [ppm=X] [latency=MS] [window=MS] [per=N]`,
//! effects `none`, `all` or a comma list of `vibration, sways, imu, ldv,
//! clock`; `ppm`, `latency`, `window` set the IMU crystal's rate and the
//! LDV's latency and averaging window instead of drawing them, `per` the
//! readings per update (L.15b), `slipprior=independent` each slip gain its own prior (L.3a) instead of the
//! tied one (L.3d), with `slipdist=DEG` that of the gains over distance,
//! `rollconsider=0` the roll axis's depth estimated (L.3e),
//! `cars` prints the car states.
//! One line per
//! run and the verdict of the Monte-Carlo rules.
use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::family::{self, Car, RunLength};
use nav_sim::Effects;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let car = if a.first().map(String::as_str) == Some("ideal") {
        Car::Ideal
    } else {
        Car::Realistic
    };
    let on = Effects::parse(a.get(1).map_or("all", String::as_str)).expect("effects");
    let first: u64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let runs: u64 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let paper = a.iter().any(|s| s == "paper");
    let len = if a.iter().any(|s| s == "tier") {
        RunLength::TIER
    } else {
        RunLength::PAPER
    };
    let mut model = if paper {
        LdvFilterConfig::paper()
    } else {
        LdvFilterConfig::default()
    };
    // Switches of the model, for probing.
    if let Some(v) = a.iter().find_map(|s| s.strip_prefix("slipdist=")) {
        // slipdist=DEG: the prior of the slip gains over distance (L.3a).
        model.prior_sigma.slip_dist = v.parse::<f64>().expect("slipdist=DEG").to_radians();
    }
    if a.iter().any(|s| s == "slipprior=independent") {
        // Each slip gain its own prior (L.3a); with rollconsider=0 the
        // realistic model before (L.3d)-(L.3e).
        model.prior_sigma.slip_prior = nav_core::calib::SlipPrior::Independent;
    }
    if a.iter().any(|s| s == "rollconsider=0") {
        // The roll axis's depth estimated (L.3e).
        model.roll_axis_consider = false;
    }
    if a.iter().any(|s| s == "win20") {
        model.timing.ins_window_s = 0.02;
    }
    if a.iter().any(|s| s == "nowin") {
        model.timing.ins_window_s = 0.0;
    }
    if let Some(v) = a.iter().find_map(|s| s.strip_prefix("per=")) {
        model.readings_per_update = v.parse().expect("readings per update");
    }
    if a.iter().any(|s| s == "notime") {
        model.timing.estimate = false;
    }
    if let Some(v) = a.iter().find_map(|s| s.strip_prefix("drift=")) {
        // drift=gyro_deg_h,accel_ug,tau_s
        let x: Vec<f64> = v.split(',').map(|t| t.parse().unwrap()).collect();
        model.noise = nav_core::error_model::ImuNoise::navigation_grade().with_bias_drift(
            x[0].to_radians() / 3600.0,
            x[1] * 1e-6 * nav_core::earth::G0,
            x[2],
        );
    }
    if a.iter().any(|s| s == "nodrift") {
        model.noise = nav_core::error_model::ImuNoise::navigation_grade();
    }
    if let Some(v) = a.iter().find_map(|s| s.strip_prefix("consider=")) {
        // consider=0,2,3: the IMU states (idx::IMU_SF order) carried as consider parameters.
        model.imu.consider = [false; 5];
        for i in v.split(',').filter(|t| !t.is_empty()) {
            model.imu.consider[i.parse::<usize>().expect("state index")] = true;
        }
    }
    if a.iter().any(|s| s == "noimu") {
        model.imu = nav_core::imu_scale::ImuSpec::off();
    }
    println!(
        "{car:?} car, effects {on:?}, model {}",
        if paper { "paper" } else { "realistic" }
    );
    println!(
        "{:>5} {:>7} {:>6} {:>6} {:>16} {:>16} {:>16} {:>16} {:>16} {:>6} {:>14} {:>12} {:>4}",
        "seed",
        "updates",
        "gated",
        "zupts",
        "dk err(z)",
        "phi_x err(z)",
        "phi_z err(z)",
        "l_bg_y mm(z)",
        "lmx-lbx mm(z)",
        "worst",
        "delay ms(z)",
        "rate ppm(z)",
        "lock"
    );
    let mut all = Vec::new();
    for seed in first..first + runs {
        let mut sc = family::sim_config_sensors(seed, car, on, len.static_s);
        let set = |k: &str| {
            a.iter()
                .find_map(|s| s.strip_prefix(k)?.parse::<f64>().ok())
        };
        if let Some(v) = set("ppm=") {
            sc.realism.imu_clock_ppm = v;
        }
        if let Some(v) = set("latency=") {
            sc.realism.ldv_latency_s = v * 1e-3;
        }
        if let Some(v) = set("window=") {
            sc.realism.ldv_window_s = v * 1e-3;
        }
        let rl = &sc.realism;
        println!(
            "      ldv window {:.1} ms latency {:.1} ms, imu clock {:+.1} ppm offset {:+.1} ms",
            rl.ldv_window_s * 1e3,
            rl.ldv_latency_s * 1e3,
            rl.imu_clock_ppm,
            rl.imu_clock_offset_s * 1e3
        );
        let trace = a.iter().any(|s| s == "trace");
        let r = family::run_config_traced(seed, car, &sc, model, len, |k, nav| {
            if trace && k % 2000 == 0 {
                let st = nav.state();
                println!(
                    "  t {:7.1} delay {:8.3} ms +- {:.3} rate {:+8.2} ppm +- {:.2} | upd {} gated {} late {} v {:.1}",
                    st.nav.t_s,
                    st.clock.delay_s * 1e3,
                    st.clock_sigma[0] * 1e3,
                    st.clock.rate * 1e6,
                    st.clock_sigma[1] * 1e6,
                    st.counters.updates,
                    st.counters.rejected,
                    st.counters.late,
                    st.velocity.speed_g_mps
                );
            }
        });
        let z = |i: usize| r.err[i] / r.sigma[i];
        let worst = (0..9).map(|i| z(i).abs()).fold(0.0, f64::max);
        let tz = |i: usize| r.time_err[i] / r.time_sigma[i];
        println!(
            "{seed:>5} {:>7} {:>6} {:>6} {:>+9.1e}({:>+5.1}) {:>+9.4}°({:>+4.1}) {:>+9.4}°({:>+4.1}) {:>+9.2}({:>+5.1}) {:>+9.2}({:>+5.1}) {:>6.1} {:>+7.2}({:>+4.1}) {:>+6.1}({:>+4.1}) {:>4}",
            r.updates,
            r.gated,
            r.zupts,
            r.err[2],
            z(2),
            r.err[0].to_degrees(),
            z(0),
            r.err[1].to_degrees(),
            z(1),
            r.err[4] * 1e3,
            z(4),
            r.err[8] * 1e3,
            z(8),
            worst,
            r.time_err[0] * 1e3,
            tz(0),
            r.time_err[1] * 1e6,
            tz(1),
            r.state.counters.lockouts,
        );
        let (est, sig) = (r.state.imu_scale.x, r.imu_sigma);
        let imu: Vec<String> = (0..5)
            .map(|i| {
                format!(
                    "{:+.1}/{:+.1}({:.1}, z {:+.1})",
                    est[i] * 1e6,
                    (est[i] - r.imu_err[i]) * 1e6,
                    sig[i] * 1e6,
                    r.imu_err[i] / sig[i]
                )
            })
            .collect();
        println!("      imu est/true(sigma) 1e-6: {}", imu.join(" "));
        if a.iter().any(|s| s == "cars") {
            println!(
                "      car {:.5?} +/- {:.5?}",
                r.state.cal.car_array(),
                r.state.car_sigma
            );
        }
        println!(
            "      delay {:.2} ms +- {:.2}, rate {:+.2} ppm +- {:.2}",
            r.state.clock.delay_s * 1e3,
            r.time_sigma[0] * 1e3,
            r.state.clock.rate * 1e6,
            r.time_sigma[1] * 1e6
        );
        all.push(r);
    }
    print!("{}", family::table(&all));
    let v = family::verdict(&all, false);
    for b in &v.bad {
        println!("FAIL {b}");
    }
    if v.bad.is_empty() {
        println!("all rules pass");
    }
}
