//! `ldvnav deadreckon`: dead reckoning from gyros and the compensated LDV
//! speed, three variants, against a reference of the IMU centre.
use crate::cmd_align::align;
use crate::plots;
use crate::run::progress;
use anyhow::{bail, Context, Result};
use nav_core::calib::{LdvCalibration, LdvModelKind};
use nav_core::dr::{DeadReckoner, DrMetrics, DrVariant};
use nav_core::ldv_meas::MeasOptions;
use nav_core::rotation::{q_nb_from_euler, Euler};
use nav_core::{earth, Geodetic, NavState};
use nav_io::ImuFormat;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// IMU file.
    #[arg(long)]
    pub imu: PathBuf,
    /// LDV file.
    #[arg(long)]
    pub ldv: PathBuf,
    /// calibration.json written by `calibrate`.
    #[arg(long)]
    pub calibration: PathBuf,
    /// Reference positions of the IMU centre, `t,lat_deg,lon_deg,h_m`.
    #[arg(long)]
    pub reference: PathBuf,
    /// Static start: position and length.
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
    /// Initial attitude ROLL,PITCH,YAW in degrees instead of the alignment's.
    #[arg(long, allow_hyphen_values = true)]
    pub init_attitude_deg: Option<String>,
    /// IMU file layout: csv | kfgins.
    #[arg(long, default_value = "csv")]
    pub imu_format: ImuFormat,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

fn field<'a>(v: &'a Value, path: &Path, key: &str) -> Result<&'a Value> {
    v.get(key)
        .with_context(|| format!("{}: missing field '{key}'", path.display()))
}

fn num(v: &Value, path: &Path, key: &str) -> Result<f64> {
    field(v, path, key)?
        .as_f64()
        .with_context(|| format!("{}: field '{key}' is not a number", path.display()))
}

fn arr<const N: usize>(v: &Value, path: &Path, key: &str) -> Result<[f64; N]> {
    let a = field(v, path, key)?
        .as_array()
        .with_context(|| format!("{}: field '{key}' is not an array", path.display()))?;
    if a.len() != N {
        bail!(
            "{}: field '{key}' must have {N} elements, has {}",
            path.display(),
            a.len()
        );
    }
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x
            .as_f64()
            .with_context(|| format!("{}: field '{key}' holds a non-number", path.display()))?;
    }
    Ok(out)
}

/// Read a calibration.json (docs/formats.md section 6).
pub fn read_calibration(path: &Path) -> Result<(LdvCalibration, LdvModelKind)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let v: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", path.display()))?;
    let model: LdvModelKind = field(&v, path, "model")?
        .as_str()
        .with_context(|| format!("{}: field 'model' is not a string", path.display()))?
        .parse::<nav_core::preset::FilterModel>()
        .map_err(|e: String| anyhow::anyhow!("{}: field 'model': {e}", path.display()))?
        .config()
        .meas
        .model;
    let l_bg = arr::<3>(&v, path, "l_bg_m")?;
    let l_mg = arr::<2>(&v, path, "l_mg_m")?;
    let cal = LdvCalibration {
        dk: num(&v, path, "dk")?,
        phi_x: num(&v, path, "phi_x_deg")?.to_radians(),
        phi_z: num(&v, path, "phi_z_deg")?.to_radians(),
        l_bg_m: l_bg.into(),
        l_mg_x: l_mg[0],
        l_mg_z: l_mg[1],
        // The steady-state slip (the realistic model's three gains summed, or
        // the paper model's one slip state).
        slip: v
            .get("slip_total_deg_per_mps2")
            .or_else(|| v.get("slip_deg_per_mps2"))
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
            .to_radians(),
        // Suspension pitch changes only the vertical velocity; DR is horizontal.
        ..LdvCalibration::default()
    };
    if !cal.is_finite() {
        bail!("{}: non-finite calibration value", path.display());
    }
    Ok((cal, model))
}

fn parse_attitude(s: &str) -> Result<Euler> {
    let p: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| {
            format!("--init-attitude-deg '{s}': expected ROLL,PITCH,YAW in degrees")
        })?;
    if p.len() != 3 {
        bail!("--init-attitude-deg '{s}': expected three numbers ROLL,PITCH,YAW");
    }
    Ok(Euler::from_deg(p[0], p[1], p[2]))
}

pub fn run(a: &Args) -> Result<()> {
    let imu = nav_io::read_imu(&a.imu, a.imu_format)?;
    let ldv = nav_io::read_ldv_csv(&a.ldv)?;
    let refs = nav_io::read_reference_csv(&a.reference)?;
    let (cal, model) = read_calibration(&a.calibration)?;
    let init_att = a
        .init_attitude_deg
        .as_deref()
        .map(parse_attitude)
        .transpose()?;
    let pos0 = a.site.position();
    let al = align(&imu, pos0, a.site.static_s)?;
    let st = al.ins.state();
    let q_nb = init_att.map_or(st.nav.q_nb, |e| q_nb_from_euler(&e));
    let init = NavState {
        t_s: st.nav.t_s,
        q_nb,
        v_n: nav_core::Vec3::zeros(),
        pos: pos0,
    };
    let opt = MeasOptions {
        model,
        exact_rotation: true,
        slip_state: cal.slip != 0.0,
        pitch_state: false,
        car_states: false,
    };
    let mut drs: Vec<DeadReckoner> = DrVariant::ALL
        .iter()
        .map(|&v| DeadReckoner::new(init, st.bias_g_b, &cal, v, opt))
        .collect();
    let mut metrics = [DrMetrics::default(); 3];
    let mut err_series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 3];
    let mut tracks: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    let start = imu
        .iter()
        .position(|s| s.t_s > init.t_s + 1e-9)
        .context("no IMU data after the static start")?;
    let (mut j, mut r) = (0, 0);
    while j < ldv.len() && ldv[j].t_s <= init.t_s {
        j += 1;
    }
    while r < refs.len() && refs[r].t_s <= init.t_s {
        r += 1;
    }
    let pb = progress(imu.len() - start, "deadreckon");
    let mut prev_pos: Vec<Geodetic> = drs.iter().map(|d| d.state().pos).collect();
    let mut prev_t = init.t_s;
    for (k, s) in imu[start..].iter().enumerate() {
        while j < ldv.len() && ldv[j].t_s <= s.t_s {
            drs.iter_mut().for_each(|d| d.push_ldv(ldv[j].speed_mps));
            j += 1;
        }
        drs.iter_mut().for_each(|d| d.push_imu(s));
        while r < refs.len() && refs[r].t_s <= s.t_s {
            let alpha = ((refs[r].t_s - prev_t) / (s.t_s - prev_t)).clamp(0.0, 1.0);
            for (i, d) in drs.iter().enumerate() {
                let p0 = prev_pos[i].as_vec();
                let p = Geodetic::from_vec(&(p0 + alpha * (d.state().pos.as_vec() - p0)));
                let err = earth::horizontal_distance(&refs[r].pos, &p);
                metrics[i].push(err);
                if r % 10 == 0 {
                    err_series[i].push((refs[r].t_s, err));
                    let en = earth::enu_offset(&pos0, &p);
                    tracks[i + 1].push((en[0], en[1]));
                }
            }
            if r % 10 == 0 {
                let en = earth::enu_offset(&pos0, &refs[r].pos);
                tracks[0].push((en[0], en[1]));
            }
            r += 1;
        }
        prev_pos = drs.iter().map(|d| d.state().pos).collect();
        prev_t = s.t_s;
        if k % 4096 == 0 {
            pb.set_position(k as u64);
        }
    }
    pb.finish_and_clear();
    if metrics[0].count() == 0 {
        bail!(
            "{}: no reference fix after the static start",
            a.reference.display()
        );
    }
    let distance = drs[2].distance_m();
    let mut variants = serde_json::Map::new();
    println!(
        "dead reckoning over {:.2} km ({} reference fixes), model {}:",
        distance / 1000.0,
        metrics[0].count(),
        model.name()
    );
    println!(
        "  {:<20} {:>9} {:>9} {:>9} {:>10}",
        "variant", "RMS (m)", "max (m)", "final (m)", "% distance"
    );
    for (i, v) in DrVariant::ALL.iter().enumerate() {
        let m = &metrics[i];
        let pct = 100.0 * m.final_m / distance.max(1e-9);
        println!(
            "  {:<20} {:>9.3} {:>9.3} {:>9.3} {:>10.4}",
            v.name(),
            m.rms_m(),
            m.max_m,
            m.final_m,
            pct
        );
        variants.insert(v.name().into(), json!({"rms_m": m.rms_m(), "max_m": m.max_m, "final_m": m.final_m, "pct_distance": pct}));
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let doc = json!({"distance_m": distance, "variants": variants});
    let json_path = a.out.join("deadreckon.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&doc)? + "\n")
        .with_context(|| format!("writing {}", json_path.display()))?;
    let png = a.out.join("deadreckon.png");
    let names = DrVariant::ALL.map(|v| v.name());
    let series: Vec<(&str, Vec<(f64, f64)>)> = names.iter().copied().zip(err_series).collect();
    let track_names = ["reference", names[0], names[1], names[2]];
    let tracks: Vec<(&str, Vec<(f64, f64)>)> = track_names.iter().copied().zip(tracks).collect();
    plots::dr_errors(&png, &series, &tracks)
        .with_context(|| format!("plotting {}", png.display()))?;
    println!("wrote {} and {}", json_path.display(), png.display());
    Ok(())
}
