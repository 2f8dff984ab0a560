//! Named simulated drives and writing a recording to disk.
use anyhow::{Context, Result};
use nav_io::{LdvRow, RefRow};
use nav_sim::profile::Profile;
use nav_sim::{drives, Recording};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The drives the tools know by name.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum DriveName {
    /// 40 min: 15 min static, 25 min of turns, U-turns and hills.
    Paper,
    /// About 6.5 min: 60 s static and a few manoeuvres.
    Short,
    /// Control: 15 min static, then straight at constant speed for 10 min.
    Straight,
    /// One hour: 5 min static, the paper drive's manoeuvres twice, standing to the hour.
    Hour,
    /// About 16 min for restarts: 60 s static, then three times the short drive's
    /// manoeuvres, each followed by a 60 s stop.
    Stops,
}

impl DriveName {
    /// The profile and its static duration, s.
    pub fn profile(self) -> (Profile, f64) {
        match self {
            Self::Paper => (drives::paper_drive(30.0), 900.0),
            Self::Short => (drives::short_drive(60.0, 30.0), 60.0),
            Self::Straight => (drives::straight_drive(900.0, 600.0, 30.0), 900.0),
            Self::Hour => (drives::hour_drive(30.0), 300.0),
            Self::Stops => (drives::stops_drive(60.0, 60.0, 3, 30.0), 60.0),
        }
    }
}

/// File names a written recording uses.
pub struct RecordingFiles {
    pub imu: PathBuf,
    pub ldv: PathBuf,
    pub reference: PathBuf,
    pub truth_csv: PathBuf,
    pub truth_json: PathBuf,
}

/// Write `rec` into `dir` in the documented formats.
pub fn write_recording(
    rec: &Recording,
    dir: &Path,
    static_s: f64,
    gz: bool,
    name: &str,
) -> Result<RecordingFiles> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let ext = if gz { ".csv.gz" } else { ".csv" };
    let files = RecordingFiles {
        imu: dir.join(format!("imu{ext}")),
        ldv: dir.join(format!("ldv{ext}")),
        reference: dir.join(format!("reference{ext}")),
        truth_csv: dir.join(format!("truth{ext}")),
        truth_json: dir.join("truth.json"),
    };
    nav_io::write_imu_csv(&files.imu, &rec.imu)?;
    let ldv: Vec<LdvRow> = rec
        .ldv
        .iter()
        .map(|r| LdvRow {
            t_s: r.t_s,
            speed_mps: r.speed_mps,
        })
        .collect();
    nav_io::write_ldv_csv(&files.ldv, &ldv)?;
    let refs: Vec<RefRow> = rec
        .reference
        .iter()
        .map(|r| RefRow {
            t_s: r.t_s,
            pos: r.pos,
        })
        .collect();
    nav_io::write_reference_csv(&files.reference, &refs)?;
    let mut w = nav_io::create_text(&files.truth_csv)?;
    writeln!(
        w,
        "t,lat_deg,lon_deg,h_m,ve,vn,vu,roll_deg,pitch_deg,yaw_deg"
    )?;
    let every = (rec.config.imu_rate_hz / 10.0).round() as usize;
    for t in rec.truth.iter().step_by(every.max(1)) {
        let e = t.euler();
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{}",
            t.t_s,
            t.pos_b.lat_rad.to_degrees(),
            t.pos_b.lon_rad.to_degrees(),
            t.pos_b.h_m,
            t.v_b_n[0],
            t.v_b_n[1],
            t.v_b_n[2],
            e.roll.to_degrees(),
            e.pitch.to_degrees(),
            e.yaw.to_degrees()
        )?;
    }
    w.flush()?;
    let c = &rec.config;
    let json = serde_json::json!({
        "drive": name,
        "seed": c.seed,
        "static_s": static_s,
        "duration_s": rec.imu.len() as f64 / c.imu_rate_hz,
        "distance_m": rec.distance_m(),
        "start": {"lat_deg": c.start.lat_rad.to_degrees(), "lon_deg": c.start.lon_rad.to_degrees(), "h_m": c.start.h_m},
        "dk": c.ldv.dk,
        "phi_x_deg": c.ldv.phi_x.to_degrees(),
        "phi_z_deg": c.ldv.phi_z.to_degrees(),
        "l_bg_m": [c.l_bg_m[0], c.l_bg_m[1], c.l_bg_m[2]],
        "l_mg_m": [c.l_mg_m[0], c.l_mg_m[2]],
        "l_mg_m_forward_unobservable": c.l_mg_m[1],
        "gyro_bias_deg_per_h": c.imu.gyro_bias_b.iter().map(|x| x.to_degrees() * 3600.0).collect::<Vec<_>>(),
        "accel_bias_ug": c.imu.accel_bias_b.iter().map(|x| x / nav_core::earth::G0 * 1e6).collect::<Vec<_>>(),
        "ldv_time_offset_s": c.ldv.t_offset_s,
    });
    std::fs::write(&files.truth_json, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("writing {}", files.truth_json.display()))?;
    Ok(files)
}
