//! Monte-Carlo consistency: 20 seeds of the 40-minute paper drive. Per seed
//! the IMU biases, all noise and the true calibration itself are drawn: the
//! truth from the filter's prior (mean = the paper's values, 1 sigma 0.5 deg,
//! 1e-3, 0.1 m), so the filter's covariance is a claim the test can check.
//! The filter's noise model matches the simulation (perfect NHC: 0.5 mm/s
//! NHC rows). The mean NEES of the 8 calibration states must lie inside the
//! two-sided 95 % chi-square bounds for 20 x 8 dof.
mod common;
use common::*;
use nalgebra::SVector;
use nav_sim::{drives, family, simulate};

/// Wilson-Hilferty quantile of chi-square with k dof at standard-normal z.
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

#[test]
fn mean_nees_of_calibration_states_is_consistent() {
    let seeds: Vec<u64> = (101..121).collect();
    let prof = drives::paper_drive(30.0);
    let nees: Vec<(u64, f64)> = std::thread::scope(|s| {
        let chunks: Vec<Vec<u64>> = seeds.chunks(10).map(|c| c.to_vec()).collect();
        let hs: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                let prof = &prof;
                s.spawn(move || {
                    chunk
                        .into_iter()
                        .map(|seed| {
                            // The truth drawn from the prior (nav_sim::family).
                            let cfg = family::sim_config(seed, family::Car::Ideal);
                            let rec = simulate(prof, &cfg);
                            let mut lc = family::with_mc_prior(cc(false, false));
                            // The simulated car obeys the NHC exactly; the NHC rows'
                            // noise is matched to that (0.5 mm/s). With the deployed
                            // default (20 mm/s, robust to real cars) the filter is
                            // conservative: mean NEES 4.6 on this seed list.
                            lc.nhc_sigma_lat_mps = 5e-4;
                            lc.nhc_sigma_up_mps = 5e-4;
                            lc.ldv_sigma_floor_mps = 1e-4;
                            let st = run(&rec, 900.0, lc);
                            let t = truth8(&cfg);
                            let e = SVector::<f64, 8>::from_iterator(
                                (0..8).map(|i| st.cal.as_array()[i] - t[i]),
                            );
                            let p_inv = st
                                .cal_cov
                                .try_inverse()
                                .expect("calibration covariance must be invertible");
                            let z2: Vec<String> = (0..8)
                                .map(|i| format!("{:.2}", (e[i] / st.cal_sigma[i]).powi(2)))
                                .collect();
                            println!("seed {seed} z^2 per state {}", z2.join(" "));
                            (seed, (e.transpose() * p_inv * e)[(0, 0)])
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let n = nees.len() as f64;
    let mean = nees.iter().map(|x| x.1).sum::<f64>() / n;
    let k = 8.0 * n;
    let (lo, hi) = (
        chi2_quantile(k, -1.959964) / n,
        chi2_quantile(k, 1.959964) / n,
    );
    for (s, v) in &nees {
        println!("seed {s}: NEES {v:.2}");
    }
    println!("mean NEES over {n} runs: {mean:.2} (95 % bounds [{lo:.2}, {hi:.2}], expected 8)");
    assert!(
        mean > lo && mean < hi,
        "mean NEES {mean:.2} outside [{lo:.2}, {hi:.2}]"
    );
}
