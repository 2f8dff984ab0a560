//! The Monte-Carlo over the family of cars, long version (docs/ldv-filter.md,
//! "Honesty by Monte-Carlo"):
//! `cargo run --release -p nav-sim --example family -- [realistic N] [ideal N] [relaxing N] [slipprior independent] [slipdist SIGMA_DEG] [slipsigma SIGMA_DEG] [rollconsider 0] [model default|paper] [first SEED] [length paper|tier] [spec default|nodrift] [nhc SIGMA_MPS] [nhclat SIGMA_MPS] [nhcmin RATIO] [priorfactor F] [priorblocks N] [per N] [worder N] [whiten 0] [car 0] [imu 0] [time 0] [rollaxis MEAN_M] [rollright SIGMA_M]`
//! (`relaxing`: the first N realistic cars with their slip lagging over a distance (T.12a);
//! `slipprior independent`: each slip gain its own prior (L.3a) instead of the tied one (L.3d), with
//! `slipdist` the prior of the gains over distance (0, off, by default); `rollconsider 0`: the roll
//! axis's depth estimated instead of considered (L.3e);
//! `nhc`: the NHC rows' configured sigma, the start of (L.10e), `nhclat` the lateral row's alone,
//! `nhcmin` their smallest measured sigma over it (L.10c); `priorfactor` / `priorblocks`: the NHC rows' prior
//! correlation factor and its weight in blocks (L.10e); `per`: readings per update,
//! (L.15b); default the model's; `worder`: the order of the NHC rows' AR noise model, `whiten 0`:
//! the rows not prewhitened (L.10h); `car 0` / `imu 0` / `time 0`: without the car / IMU / time states; `rollaxis`: the
//! roll axis depth's prior mean, `rollright` the sigma of its offset to the right; for probing).
use nav_core::calib::SlipPrior;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_sim::family::{self, Car};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |k: &str, d: &str| -> String {
        args.iter()
            .position(|a| a == k)
            .and_then(|i| args.get(i + 1).cloned())
            .unwrap_or_else(|| d.to_string())
    };
    let n_real: u64 = get("realistic", "30").parse().expect("realistic N");
    let n_ideal: u64 = get("ideal", "10").parse().expect("ideal N");
    // relaxing N: the first N realistic cars (same seeds) with their slip lagging over a
    // distance instead (T.12a).
    let n_relax: u64 = get("relaxing", "0").parse().expect("relaxing N");
    let first: u64 = get("first", "1000").parse().expect("first SEED");
    let model = get("model", "default");
    let len = match get("length", "paper").as_str() {
        "tier" => family::RunLength::TIER,
        _ => family::RunLength::PAPER,
    };
    let base = match model.as_str() {
        "paper" => LdvFilterConfig::paper(),
        _ => LdvFilterConfig::default(),
    };
    let mut base = base;
    if let Ok(s) = get("nhc", "").parse::<f64>() {
        base.nhc_sigma_lat_mps = s;
        base.nhc_sigma_up_mps = s;
    }
    if let Ok(s) = get("nhclat", "").parse::<f64>() {
        // nhclat SIGMA_MPS: the lateral NHC row's alone, for probing (L.10c).
        base.nhc_sigma_lat_mps = s;
    }
    if let Ok(g) = get("rollgain", "").parse::<f64>() {
        // rollgain MEAN_DEG (with rollsigma SIGMA_DEG): the body-roll gain's prior, deg per m/s^2.
        base.prior.roll_gain = g.to_radians();
        if let Ok(s) = get("rollsigma", "").parse::<f64>() {
            base.prior_sigma.roll_gain = s.to_radians();
        }
    }
    if let Ok(g) = get("slipdist", "").parse::<f64>() {
        // slipdist SIGMA_DEG: the prior of each slip gain over distance, deg per m/s^2 (L.3a).
        base.prior_sigma.slip_dist = g.to_radians();
    }
    if let Ok(g) = get("slipsigma", "").parse::<f64>() {
        // slipsigma SIGMA_DEG: the slip gain's prior sigma, deg per m/s^2 (L.3d).
        base.prior_sigma.slip = g.to_radians();
    }
    if get("slipprior", "tied") == "independent" {
        // slipprior independent: each slip gain its own prior (L.3a), the
        // gains over distance off unless slipdist is given; with
        // rollconsider 0 the realistic model before (L.3d)-(L.3e).
        base.prior_sigma.slip_prior = SlipPrior::Independent;
    }
    if get("rollconsider", "1") == "0" {
        // rollconsider 0: the roll axis's depth estimated (L.3e).
        base.roll_axis_consider = false;
    }
    if let Ok(m) = get("rollaxis", "").parse::<f64>() {
        // rollaxis MEAN_M: the roll axis depth's prior mean, m (L.3a).
        base.prior.roll_axis = m;
    }
    if let Ok(m) = get("nhcmin", "").parse::<f64>() {
        // nhcmin RATIO: the NHC rows' smallest sigma over their configured one (L.10c).
        base.row_noise.min_sigma_ratio[0] = m;
        base.row_noise.min_sigma_ratio[2] = m;
    }
    if let Ok(s) = get("rollright", "").parse::<f64>() {
        // rollright SIGMA_M: the roll axis's offset to the right, its prior sigma, m (L.3a).
        base.prior_sigma.roll_axis_right = s;
    }
    if get("car", "1") == "0" {
        // car 0: without the car states (L.3a), for probing.
        base.meas.slip_state = false;
        base.meas.pitch_state = false;
        base.meas.car_states = false;
    }
    if get("imu", "1") == "0" {
        // imu 0: without the IMU states (L.21), for probing.
        base.imu = nav_core::imu_scale::ImuSpec::off();
    }
    if let Ok(n) = get("worder", "").parse::<usize>() {
        // worder N: the order of the NHC rows' AR noise model (L.10h).
        base.row_noise.whiten.order = n;
    }
    if get("whiten", "1") == "0" {
        // whiten 0: the NHC rows not prewhitened (L.10h), for probing.
        base.row_noise.whiten = nav_core::row_whiten::WhitenConfig::off();
    }
    if let Ok(f) = get("priorfactor", "").parse::<f64>() {
        // priorfactor F: the NHC rows' prior correlation factor (L.10e).
        base.row_noise.prior_factor_nhc = f;
    }
    if let Ok(n) = get("priorblocks", "").parse::<u32>() {
        // priorblocks N: that prior's weight in blocks of each length (L.10e).
        base.row_noise.prior_blocks = n;
    }
    let scales = get("scales", "");
    if !scales.is_empty() {
        // scales A,B,C: the block lengths of (L.10b), s.
        let v: Vec<f64> = scales
            .split(',')
            .map(|x| x.parse().expect("scales A,B,C"))
            .collect();
        base.row_noise.block_s = [v[0], v[1], v[2]];
    }
    if let Ok(n) = get("per", "").parse::<u32>() {
        base.readings_per_update = n;
    }
    if get("spec", "default") == "nodrift" {
        nav_core::spec::SensorSpec::no_drift()
            .apply(&mut base)
            .expect("valid data sheet");
    }
    if get("time", "1") == "0" {
        // time 0: without the time states (L.17), the reading at its stamp, for probing.
        base.timing = nav_core::ldv_time::LdvTiming::at_stamp();
    }
    let jobs: Vec<(u64, Car)> = (0..n_real)
        .map(|i| (first + i, Car::Realistic))
        .chain((0..n_ideal).map(|i| (first + 500 + i, Car::Ideal)))
        .chain((0..n_relax).map(|i| (first + i, Car::Relaxing)))
        .collect();
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let out = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(seed, car)) = jobs.get(i) else { break };
                let r = family::run(seed, car, base, len);
                let z: Vec<String> = (0..9).map(|k| format!("{:+.1}", r.err[k] / r.sigma[k])).collect();
                let d = family::sim_config(seed, car).dynamics;
                let slip = if d.slip_relax_m > 0.0 {
                    format!("slip {:.2} deg/(m/s^2) over {:.2} m", d.slip_rad_per_mps2.to_degrees(), d.slip_relax_m)
                } else {
                    format!("slip {:.2} deg/(m/s^2) through {:.2} s", d.slip_rad_per_mps2.to_degrees(), d.slip_lag_s)
                };
                println!(
                    "seed {seed} {car:?} ({slip}): {:.1} km, {} upd {} gated {} zupt | dk {:+.2e} phi_x {:+.4} phi_z {:+.4} deg l_bg_y {:+.1} mm dl_x {:+.1} mm | fwd accel scale {:+.1} ppm | z {}",
                    r.distance_m / 1e3,
                    r.updates,
                    r.gated,
                    r.zupts,
                    r.err[2],
                    r.err[0].to_degrees(),
                    r.err[1].to_degrees(),
                    r.err[4] * 1e3,
                    r.err[8] * 1e3,
                    r.fwd_accel_scale * 1e6,
                    z.join(" ")
                );
                let rn = r.state.row_noise;
                let cs = r.state.car_sigma;
                let c = r.state.cal.car_array();
                println!(
                    "    rows white {:.4?} m/s factor {:.1?} nis {:.2?} ar {:.2?} | car states {:?} +/- {:?}",
                    rn.white_sigma_mps, rn.factor, rn.mean_nis_row, &rn.ar.map(|a| a[..rn.ar_order].to_vec()), c, cs
                );
                println!("    rows' factor per block length {:?} s: {:.2?}", base.row_noise.block_s, rn.scale_factor);
                out.lock().unwrap().push(r);
            });
        }
    });
    let mut runs = out.into_inner().unwrap();
    runs.sort_by_key(|r| r.seed);
    for (label, set) in [
        (
            "realistic",
            runs.iter()
                .filter(|r| r.car == Car::Realistic)
                .cloned()
                .collect::<Vec<_>>(),
        ),
        (
            "relaxing",
            runs.iter()
                .filter(|r| r.car == Car::Relaxing)
                .cloned()
                .collect(),
        ),
        (
            "ideal",
            runs.iter()
                .filter(|r| r.car == Car::Ideal)
                .cloned()
                .collect(),
        ),
        ("all", runs.clone()),
    ] {
        if set.is_empty() {
            continue;
        }
        println!(
            "== {label} ({} runs, model {model})\n{}",
            set.len(),
            family::table(&set)
        );
        let v = family::verdict(&set, true);
        for b in &v.bad {
            println!("  FAIL {b}");
        }
    }
}
