//! `ldvnav align`: static alignment of an IMU file.
use anyhow::{Context, Result};
use nav_core::{earth, Geodetic, Ins, InsConfig, Phase};
use nav_io::ImuFormat;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// IMU file (plain or .gz).
    #[arg(long)]
    pub imu: PathBuf,
    /// IMU file layout: csv | kfgins.
    #[arg(long, default_value = "csv")]
    pub imu_format: ImuFormat,
    /// Static start: position and length.
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
}

/// Result of aligning a file.
pub struct Aligned {
    pub ins: Ins,
    pub rejected: Vec<String>,
}

/// Run the alignment over the static start of `imu`.
pub fn align(imu: &[nav_core::ImuIncrement], pos: Geodetic, static_s: f64) -> Result<Aligned> {
    let mut cfg = InsConfig::new(pos);
    cfg.static_s = static_s;
    cfg.coarse_s = nav_core::settings::coarse_s_for(static_s);
    let mut ins = Ins::new(cfg).context("alignment configuration")?;
    let mut rejected = Vec::new();
    for s in imu {
        if let Err(e) = ins.push_imu(s) {
            rejected.push(e.to_string());
        }
        if ins.phase() == Phase::Navigating {
            break;
        }
    }
    anyhow::ensure!(
        ins.phase() == Phase::Navigating,
        "the file holds less than the {static_s} s static period"
    );
    Ok(Aligned { ins, rejected })
}

pub fn run(a: &Args) -> Result<()> {
    let imu = nav_io::read_imu(&a.imu, a.imu_format)?;
    let res = align(&imu, a.site.position(), a.site.static_s)?;
    let st = res.ins.state();
    let p = res.ins.covariance().context("no covariance")?;
    let arcsec = |x: f64| x.to_degrees() * 3600.0;
    // Tilt covariance in body axes (b: x right = pitch axis, y forward = roll axis).
    let c_nb = st.nav.c_nb();
    let p_phi = p.fixed_view::<3, 3>(0, 0).into_owned();
    let p_b = c_nb.transpose() * p_phi * c_nb;
    println!(
        "alignment over {:.0} s ({} epochs, {} rejected)",
        a.site.static_s, st.accepted, st.rejected
    );
    println!(
        "  roll  {:+.6} deg  (1 sigma {:.1} arcsec)",
        st.euler.roll.to_degrees(),
        arcsec(p_b[(1, 1)].sqrt())
    );
    println!(
        "  pitch {:+.6} deg  (1 sigma {:.1} arcsec)",
        st.euler.pitch.to_degrees(),
        arcsec(p_b[(0, 0)].sqrt())
    );
    println!(
        "  yaw   {:+.5} deg, true heading {:.5} deg  (1 sigma {:.4} deg)",
        st.euler.yaw.to_degrees(),
        (-st.euler.yaw.to_degrees()).rem_euclid(360.0),
        p[(2, 2)].sqrt().to_degrees()
    );
    let dph = |x: f64| x.to_degrees() * 3600.0;
    println!(
        "  gyro bias  [{:+.4}, {:+.4}, {:+.4}] deg/h",
        dph(st.bias_g_b[0]),
        dph(st.bias_g_b[1]),
        dph(st.bias_g_b[2])
    );
    let ug = |x: f64| x / earth::G0 * 1e6;
    println!(
        "  accel bias [{:+.1}, {:+.1}, {:+.1}] ug",
        ug(st.bias_a_b[0]),
        ug(st.bias_a_b[1]),
        ug(st.bias_a_b[2])
    );
    for r in res.rejected.iter().take(5) {
        println!("  rejected: {r}");
    }
    Ok(())
}
