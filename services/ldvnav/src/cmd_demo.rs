//! `ldvnav demo`: the end-to-end demonstration on a simulated 40-minute
//! drive with the paper's parameter values. It writes the drive in the
//! documented formats, then runs the same code paths a user runs on real
//! files: alignment, online calibration (`calibrate`), dead reckoning
//! (`deadreckon`), and prints the paper's Table 1 (estimate, sigma, truth)
//! and the dead-reckoning errors. (The services issue turns this into the
//! multi-process demo over shared memory.)
use crate::cmd_align::align;
use crate::drive::{write_recording, DriveName};
use crate::{cmd_calibrate, cmd_deadreckon};
use anyhow::{Context, Result};
use nav_core::calib::LdvModelKind;
use nav_core::mech::Strapdown;
use nav_core::rotation::{euler_from_c_nb, wrap_pi};
use nav_core::{earth, NavState};
use nav_sim::{simulate, ImuErrors, SimConfig};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Output directory (recording, calibration, dead reckoning, plots).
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
    let files = write_recording(&rec, &a.out.join("recording"), static_s, true, "paper")?;
    println!(
        "== simulated the paper drive (seed {}): {:.0} s, {:.1} km, {} IMU epochs, {} LDV readings -> {}",
        a.seed,
        rec.imu.len() as f64 / 200.0,
        rec.distance_m() / 1000.0,
        rec.imu.len(),
        rec.ldv.len(),
        a.out.join("recording").display()
    );

    // Alignment from the file, against truth.
    let imu = nav_io::read_imu_csv(&files.imu)?;
    let al = align(&imu, cfg.start, static_s)?;
    let st = al.ins.state();
    let te = euler_from_c_nb(&rec.truth_at(static_s).c_nb);
    let lim_level: f64 = 2.0 * 5e-5;
    let lim_head = 2.0 * (0.03f64.to_radians() / 3600.0) / (earth::W_IE * cfg.start.lat_rad.cos());
    println!("\n== alignment after {static_s:.0} s static (error vs truth; limit)");
    println!(
        "  roll    {:+8.2} arcsec  ({:.1})",
        (st.euler.roll - te.roll).to_degrees() * 3600.0,
        lim_level.to_degrees() * 3600.0
    );
    println!(
        "  pitch   {:+8.2} arcsec  ({:.1})",
        (st.euler.pitch - te.pitch).to_degrees() * 3600.0,
        lim_level.to_degrees() * 3600.0
    );
    println!(
        "  heading {:+8.4} deg     ({:.3})",
        wrap_pi(st.euler.yaw - te.yaw).to_degrees(),
        lim_head.to_degrees()
    );

    // Calibration through the tool's own code path.
    let p = |x: &std::path::Path| x.to_string_lossy().into_owned();
    let cal_dir = a.out.join("calibration");
    println!("\n== calibrate");
    let cal_args = cmd_calibrate::Args {
        imu: files.imu.clone(),
        ldv: files.ldv.clone(),
        site: crate::site::SiteArgs {
            lat: cfg.start.lat_rad.to_degrees(),
            lon: cfg.start.lon_rad.to_degrees(),
            h: cfg.start.h_m,
            static_s,
        },
        model: LdvModelKind::CarrierCentre,
        imu_format: nav_io::ImuFormat::Csv,
        slip_state: false,
        pitch_state: false,
        small_angle: false,
        nhc_sigma_lat: 0.02,
        nhc_sigma_up: 0.02,
        out: cal_dir.clone(),
    };
    cmd_calibrate::run(&cal_args)?;
    let cal_json = cal_dir.join("calibration.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cal_json)?).with_context(|| p(&cal_json))?;
    let truth = [
        (
            "dk",
            doc["dk"].as_f64(),
            doc["sigma"]["dk"].as_f64(),
            cfg.ldv.dk,
            1.0,
            "",
        ),
        (
            "phi_x",
            doc["phi_x_deg"].as_f64(),
            doc["sigma"]["phi_x_deg"].as_f64(),
            cfg.ldv.phi_x.to_degrees(),
            1.0,
            "deg",
        ),
        (
            "phi_z",
            doc["phi_z_deg"].as_f64(),
            doc["sigma"]["phi_z_deg"].as_f64(),
            cfg.ldv.phi_z.to_degrees(),
            1.0,
            "deg",
        ),
        (
            "l_bg_x",
            doc["l_bg_m"][0].as_f64(),
            doc["sigma"]["l_bg_m"][0].as_f64(),
            cfg.l_bg_m[0],
            1.0,
            "m",
        ),
        (
            "l_bg_y",
            doc["l_bg_m"][1].as_f64(),
            doc["sigma"]["l_bg_m"][1].as_f64(),
            cfg.l_bg_m[1],
            1.0,
            "m",
        ),
        (
            "l_bg_z",
            doc["l_bg_m"][2].as_f64(),
            doc["sigma"]["l_bg_m"][2].as_f64(),
            cfg.l_bg_m[2],
            1.0,
            "m",
        ),
        (
            "l_mg_x",
            doc["l_mg_m"][0].as_f64(),
            doc["sigma"]["l_mg_m"][0].as_f64(),
            cfg.l_mg_m[0],
            1.0,
            "m",
        ),
        (
            "l_mg_z",
            doc["l_mg_m"][1].as_f64(),
            doc["sigma"]["l_mg_m"][1].as_f64(),
            cfg.l_mg_m[2],
            1.0,
            "m",
        ),
    ];
    println!("\n== Table 1 (calibrated LDV error parameters)");
    println!(
        "  {:<8} {:>12} {:>10} {:>12} {:>8}",
        "param", "estimate", "1 sigma", "true", "err/sig"
    );
    for (n, e, s, t, _, u) in truth {
        let (e, s) = (
            e.context("calibration.json incomplete")?,
            s.context("calibration.json incomplete")?,
        );
        println!(
            "  {:<8} {:>+12.6} {:>10.2e} {:>+12.6} {:>+8.2}  {u}",
            n,
            e,
            s,
            t,
            (e - t) / s
        );
    }

    println!("\n== deadreckon");
    let dr_args = cmd_deadreckon::Args {
        imu: files.imu.clone(),
        ldv: files.ldv.clone(),
        calibration: cal_json,
        reference: files.reference.clone(),
        site: cal_args.site.clone(),
        init_attitude_deg: None,
        imu_format: nav_io::ImuFormat::Csv,
        out: a.out.join("deadreckon"),
    };
    cmd_deadreckon::run(&dr_args)?;

    // The mechanisation alone: clean IMU, started from the true state.
    let mut clean_cfg = cfg;
    clean_cfg.imu = ImuErrors::none();
    let clean = simulate(&profile, &clean_cfg);
    let t0 = &clean.truth[0];
    let mut sd = Strapdown::new(NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&t0.c_nb),
        v_n: t0.v_b_n,
        pos: t0.pos_b,
    });
    for s in &clean.imu {
        sd.update(s);
    }
    let end = clean.truth.last().context("empty drive")?;
    println!(
        "\n== mechanisation alone on error-free data, 40 min from the true state: horizontal {:.4} m, vertical {:+.4} m",
        earth::horizontal_distance(&end.pos_b, &sd.state().pos),
        sd.state().pos.h_m - end.pos_b.h_m
    );
    println!(
        "\ndemo finished in {:.1} s; outputs under {}",
        wall.elapsed().as_secs_f64(),
        a.out.display()
    );
    Ok(())
}
