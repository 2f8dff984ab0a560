//! `ldvnav demo`: the end-to-end demonstration. At this stage of the product
//! it simulates the paper-like 40-minute drive, writes it in the documented
//! formats, reads it back, aligns, navigates free-inertially and prints a
//! summary against the simulator's truth, plus the mechanisation's own error
//! on clean data. (The services issue turns this into the multi-process demo.)
use crate::cmd_align::align;
use crate::drive::{write_recording, DriveName};
use anyhow::Result;
use nav_core::mech::Strapdown;
use nav_core::rotation::{euler_from_c_nb, wrap_pi};
use nav_core::{earth, NavState};
use nav_sim::{simulate, ImuErrors, SimConfig};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Output directory (recording and summary).
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

pub fn run(a: &Args) -> Result<()> {
    let wall = Instant::now();
    let (profile, static_s) = DriveName::Paper.profile();
    let cfg = SimConfig::paper(a.seed);
    let rec = simulate(&profile, &cfg);
    let t_sim = wall.elapsed().as_secs_f64();
    let files = write_recording(&rec, &a.out.join("recording"), static_s, true, "paper")?;
    println!(
        "simulated the paper drive (seed {}): {:.0} s, {:.1} km, {} IMU epochs, {} LDV readings in {:.1} s; written to {}",
        a.seed,
        rec.imu.len() as f64 / 200.0,
        rec.distance_m() / 1000.0,
        rec.imu.len(),
        rec.ldv.len(),
        t_sim,
        a.out.join("recording").display()
    );

    // Everything below reads the files, as a user's data would be read.
    let t0 = Instant::now();
    let imu = nav_io::read_imu_csv(&files.imu)?;
    let refs = nav_io::read_reference_csv(&files.reference)?;
    let t_read = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut al = align(&imu, cfg.start, static_s)?;
    let truth_al = rec.truth_at(static_s);
    let st = al.ins.state();
    let te = euler_from_c_nb(&truth_al.c_nb);
    let lat = cfg.start.lat_rad;
    let lim_level: f64 = 2.0 * 5e-5;
    let lim_head = 2.0 * (0.03f64.to_radians() / 3600.0) / (earth::W_IE * lat.cos());
    println!("\nalignment after {static_s:.0} s static (error vs truth, limit):");
    println!(
        "  roll    {:+8.2} arcsec   (limit {:.1} arcsec)",
        (st.euler.roll - te.roll).to_degrees() * 3600.0,
        lim_level.to_degrees() * 3600.0
    );
    println!(
        "  pitch   {:+8.2} arcsec   (limit {:.1} arcsec)",
        (st.euler.pitch - te.pitch).to_degrees() * 3600.0,
        lim_level.to_degrees() * 3600.0
    );
    println!(
        "  heading {:+8.4} deg      (limit {:.3} deg)",
        wrap_pi(st.euler.yaw - te.yaw).to_degrees(),
        lim_head.to_degrees()
    );

    // Free-inertial navigation for the rest of the drive, compared with the reference.
    let start = imu
        .iter()
        .position(|s| s.t_s > static_s + 1e-9)
        .unwrap_or(imu.len());
    let mut ri = 0;
    let mut errs = Vec::new();
    for s in &imu[start..] {
        al.ins.push_imu(s)?;
        while ri < refs.len() && refs[ri].t_s < s.t_s - 1e-9 {
            ri += 1;
        }
        if ri < refs.len() && (refs[ri].t_s - s.t_s).abs() < 1e-6 {
            errs.push(earth::horizontal_distance(
                &refs[ri].pos,
                &al.ins.state().nav.pos,
            ));
        }
    }
    let t_nav = t1.elapsed().as_secs_f64();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len().max(1) as f64).sqrt();
    println!(
        "\nfree-inertial navigation over the {:.0} s drive (noisy navigation-grade IMU, no aiding yet):",
        rec.imu.len() as f64 / 200.0 - static_s
    );
    println!(
        "  horizontal error vs reference: final {:.1} m, RMS {:.1} m",
        errs.last().copied().unwrap_or(f64::NAN),
        rms
    );

    // The mechanisation alone: clean IMU, started from the true state.
    let mut clean_cfg = cfg;
    clean_cfg.imu = ImuErrors::none();
    let clean = simulate(&profile, &clean_cfg);
    let t0c = &clean.truth[0];
    let mut sd = Strapdown::new(NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&t0c.c_nb),
        v_n: t0c.v_b_n,
        pos: t0c.pos_b,
    });
    for s in &clean.imu {
        sd.update(s);
    }
    let end = clean.truth.last().expect("non-empty drive");
    println!("\nmechanisation on error-free data from the true state, 40 min:");
    println!(
        "  horizontal error {:.4} m, vertical {:+.4} m (target < 0.05 m horizontal)",
        earth::horizontal_distance(&end.pos_b, &sd.state().pos),
        sd.state().pos.h_m - end.pos_b.h_m
    );
    println!(
        "\ntimes: simulate {:.1} s, read files {:.1} s, align + navigate {:.2} s ({:.0}x real time); total {:.1} s",
        t_sim,
        t_read,
        t_nav,
        rec.imu.len() as f64 / 200.0 / t_nav,
        wall.elapsed().as_secs_f64()
    );
    Ok(())
}
