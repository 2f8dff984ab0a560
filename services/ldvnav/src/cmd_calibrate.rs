//! `ldvnav calibrate`: online calibration of the LDV over a recorded drive.
use crate::plots;
use crate::run::{feed, progress};
use anyhow::{Context, Result};
use nav_core::navigator::{Navigator, NavigatorConfig, NavigatorState};
use nav_core::preset::FilterModel;
use nav_core::settings::NavSettings;
use nav_core::Phase;
use nav_io::ImuFormat;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// IMU file (plain or .gz).
    #[arg(long)]
    pub imu: PathBuf,
    /// LDV file `t,v` (plain or .gz).
    #[arg(long)]
    pub ldv: PathBuf,
    /// Static start: position and length.
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
    /// realistic (default: the paper's 23 states, the car states and the
    /// measured row noise) | paper (the paper's 23-state filter; alias
    /// carrier-centre) | traditional (ref. [13], 21 states).
    #[arg(long, default_value = "realistic")]
    pub model: FilterModel,
    /// IMU file layout: csv | kfgins.
    #[arg(long, default_value = "csv")]
    pub imu_format: ImuFormat,
    /// With --model paper: also estimate the tyre-slip coefficient (24th state).
    #[arg(long)]
    pub slip_state: bool,
    /// With --model paper: also estimate the suspension pitch compliance (25th state).
    #[arg(long)]
    pub pitch_state: bool,
    /// Use the paper's small-angle misalignment I - [phi x] instead of the exact rotation.
    #[arg(long)]
    pub small_angle: bool,
    /// What measured the speed: ldv, or wheel_odometer (the car's wheel
    /// speeds: the odometer's noise and scale prior, docs/ldv-filter.md (L.24)).
    #[arg(long, default_value = "ldv", value_parser = |s: &str| s.parse::<nav_core::settings::SpeedSensor>())]
    pub speed_sensor: nav_core::settings::SpeedSensor,
    /// Lateral NHC noise, m/s (with --model realistic the noise before the
    /// car is measured; the measured one stays above a sixth of it;
    /// default: the model's, 0.012 or 0.02).
    #[arg(long)]
    pub nhc_sigma_lat: Option<f64>,
    /// Vertical NHC noise, m/s (as --nhc-sigma-lat, but the measured noise
    /// stays above it).
    #[arg(long)]
    pub nhc_sigma_up: Option<f64>,
    /// The sensors' data sheets (realistic model).
    #[command(flatten)]
    pub spec: SpecArgs,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

/// Data-sheet values (docs/services.md `[imu]`, `[ldv]`; defaults: the
/// paper's class of sensors).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SpecArgs {
    /// LDV averaging window, ms.
    #[arg(long)]
    pub ldv_window_ms: Option<f64>,
    /// LDV latency from its window's end to its time stamp, ms.
    #[arg(long)]
    pub ldv_latency_ms: Option<f64>,
    /// Gyro and accelerometer scale factor (1 sigma), ppm.
    #[arg(long)]
    pub imu_scale_ppm: Option<f64>,
    /// Gyro and accelerometer non-orthogonality (1 sigma), arcsec.
    #[arg(long)]
    pub imu_nonorth_arcsec: Option<f64>,
    /// Accelerometer bias instability, micro-g.
    #[arg(long)]
    pub accel_drift_ug: Option<f64>,
    /// Gyro bias instability, deg/h.
    #[arg(long)]
    pub gyro_drift_deg_h: Option<f64>,
}

impl SpecArgs {
    /// The data sheet: defaults with the given values.
    pub fn spec(&self) -> nav_core::spec::SensorSpec {
        let mut s = nav_core::spec::SensorSpec::default();
        let set = |x: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *x = v;
            }
        };
        set(&mut s.ldv_window_ms, self.ldv_window_ms);
        set(&mut s.ldv_latency_ms, self.ldv_latency_ms);
        set(&mut s.gyro_scale_ppm, self.imu_scale_ppm);
        set(&mut s.accel_scale_ppm, self.imu_scale_ppm);
        set(&mut s.gyro_nonorth_arcsec, self.imu_nonorth_arcsec);
        set(&mut s.accel_nonorth_arcsec, self.imu_nonorth_arcsec);
        set(&mut s.accel_bias_drift_ug, self.accel_drift_ug);
        set(&mut s.gyro_bias_drift_deg_h, self.gyro_drift_deg_h);
        s
    }
}

/// Navigator configuration from the arguments; a bad data-sheet value
/// names its flag.
pub fn config(a: &Args) -> Result<NavigatorConfig> {
    let s = NavSettings {
        slip_state: a.slip_state,
        pitch_state: a.pitch_state,
        small_angle: a.small_angle,
        nhc_sigma_lat_mps: a.nhc_sigma_lat,
        nhc_sigma_up_mps: a.nhc_sigma_up,
        spec: a.spec.spec(),
        speed_sensor: a.speed_sensor,
        ..NavSettings::new(a.site.position(), a.site.static_s, a.model)
    };
    s.navigator()
        .context("settings (--static-s, --nhc-*, the data sheet --ldv-*, --imu-*, --*-drift-*)")
}

/// The calibration.json document (docs/formats.md section 6): with the
/// model's name and, for the realistic model, the car states and the row
/// diagnostics.
pub fn calibration_json(
    st: &NavigatorState,
    model: &str,
    slip_state: bool,
    pitch_state: bool,
    car_states: bool,
) -> serde_json::Value {
    let c = &st.cal;
    let s = &st.cal_sigma;
    let k = &st.converged;
    let deg = f64::to_degrees;
    let cov: Vec<Vec<f64>> = (0..8)
        .map(|i| (0..8).map(|j| st.cal_cov[(i, j)]).collect())
        .collect();
    let mut v = json!({
        "model": model,
        "dk": c.dk,
        "phi_x_deg": deg(c.phi_x),
        "phi_z_deg": deg(c.phi_z),
        "l_bg_m": [c.l_bg_m[0], c.l_bg_m[1], c.l_bg_m[2]],
        "l_mg_m": [c.l_mg_x, c.l_mg_z],
        "sigma": {
            "dk": s[2], "phi_x_deg": deg(s[0]), "phi_z_deg": deg(s[1]),
            "l_bg_m": [s[3], s[4], s[5]], "l_mg_m": [s[6], s[7]],
        },
        "converged": {
            "dk": k[2], "phi_x_deg": k[0], "phi_z_deg": k[1],
            "l_bg_m": [k[3], k[4], k[5]], "l_mg_m": [k[6], k[7]],
        },
        "updates": st.counters.updates,
        "rejected": st.counters.rejected,
        "screened": st.counters.screened,
        "covariance": cov,
    });
    if slip_state {
        v["slip_deg_per_mps2"] = json!(deg(c.slip));
        v["sigma"]["slip_deg_per_mps2"] = json!(deg(st.car_sigma[0]));
    }
    if pitch_state {
        v["pitch_compliance_deg_per_mps2"] = json!(deg(c.pitch_c));
        v["sigma"]["pitch_compliance_deg_per_mps2"] = json!(deg(st.car_sigma[1]));
    }
    if car_states {
        let names = crate::diagnostics::CAR_STATE_NAMES;
        let vals = c.car_array();
        let car: serde_json::Map<String, serde_json::Value> = (0..names.len())
            .map(|i| {
                (
                    names[i].to_string(),
                    json!({
                        "value": vals[i],
                        "sigma": st.car_sigma[i],
                        // (L.3e): a consider state keeps its prior.
                        "consider": st.car_consider[i],
                    }),
                )
            })
            .collect();
        v["car_states"] = serde_json::Value::Object(car);
        v["slip_total_deg_per_mps2"] = json!(deg(c.slip_total()));
        v["diagnostics"] = crate::diagnostics::diagnostics_json(st);
    }
    v
}

pub fn run(a: &Args) -> Result<()> {
    let t0 = Instant::now();
    let imu = nav_io::read_imu(&a.imu, a.imu_format)?;
    let ldv = nav_io::read_ldv_csv(&a.ldv)?;
    let t_read = t0.elapsed().as_secs_f64();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let cfg = config(a)?;
    let mut nav = Navigator::new(cfg).context("configuration")?;
    let hist_path = a.out.join("calibration_history.csv");
    let mut hist = std::io::BufWriter::new(
        std::fs::File::create(&hist_path)
            .with_context(|| format!("creating {}", hist_path.display()))?,
    );
    writeln!(hist, "t,phi_x_deg,phi_z_deg,dk,l_bg_x,l_bg_y,l_bg_z,l_mg_x,l_mg_z,sd_phi_x_deg,sd_phi_z_deg,sd_dk,sd_l_bg_x,sd_l_bg_y,sd_l_bg_z,sd_l_mg_x,sd_l_mg_z,slip_deg_per_mps2,sd_slip_deg_per_mps2")?;
    let mut series: Vec<[f64; 17]> = Vec::with_capacity(ldv.len() / 10 + 1);
    let mut io_err = None;
    let t1 = Instant::now();
    let pb = progress(imu.len(), "calibrate");
    let errs = feed(&mut nav, &imu, &ldv, &pb, |l, st| {
        let e = st.cal.as_array();
        let s = st.cal_sigma;
        let conv = |i: usize, x: f64| if i < 2 { x.to_degrees() } else { x };
        let mut row = [0.0; 17];
        row[0] = l.t_s;
        for i in 0..8 {
            row[1 + i] = conv(i, e[i]);
            row[9 + i] = conv(i, s[i]);
        }
        // Straight into the buffered file (no per-value String).
        let res = row
            .iter()
            .try_for_each(|x| write!(hist, "{x:.9e},"))
            .and_then(|()| {
                writeln!(
                    hist,
                    "{:.9e},{:.9e}",
                    st.cal.slip_total().to_degrees(),
                    st.car_sigma[0].to_degrees()
                )
            });
        if let Err(e) = res {
            io_err.get_or_insert(e);
        }
        if series.last().is_none_or(|r| l.t_s - r[0] >= 0.1) {
            series.push(row);
        }
    });
    let t_filter = t1.elapsed().as_secs_f64();
    if let Some(e) = io_err {
        return Err(e).with_context(|| format!("writing {}", hist_path.display()));
    }
    hist.flush()?;
    let st = nav.state();
    anyhow::ensure!(
        st.phase == Phase::Navigating,
        "the recording ended before the {} s static alignment finished",
        a.site.static_s
    );
    let doc = calibration_json(
        &st,
        a.model.name(),
        cfg.ldv.any_car_state() && cfg.ldv.meas.slip_state,
        cfg.ldv.any_car_state() && cfg.ldv.meas.pitch_state,
        cfg.ldv.meas.car_states,
    );
    let json_path = a.out.join("calibration.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&doc)? + "\n")
        .with_context(|| format!("writing {}", json_path.display()))?;
    let png = a.out.join("calibration.png");
    plots::convergence(&png, &series).with_context(|| format!("plotting {}", png.display()))?;

    let duration = imu.last().map_or(0.0, |s| s.t_s) - imu.first().map_or(0.0, |s| s.t_s);
    println!("calibration ({}), {} LDV readings used in updates, {} gated ({} of them outliers left out alone, (L.15c)), {} zero-velocity updates, {} IMU / {} LDV samples rejected", a.model.name(), st.counters.updates, st.counters.rejected, st.counters.screened, st.counters.zupts, errs.imu, errs.ldv);
    print_table(&st);
    if cfg.ldv.meas.car_states {
        crate::diagnostics::print_diagnostics(&st);
    }
    println!(
        "wrote {}, {}, {}; read {:.1} s, filter {:.1} s ({:.0}x real time)",
        json_path.display(),
        hist_path.display(),
        png.display(),
        t_read,
        t_filter,
        duration / t_filter.max(1e-9)
    );
    Ok(())
}

/// The Table-1 style summary.
pub fn print_table(st: &NavigatorState) {
    let e = st.cal.as_array();
    let s = st.cal_sigma;
    let names = crate::plots::CAL_NAMES;
    println!(
        "  {:<12} {:>12} {:>11}  status",
        "parameter", "estimate", "1 sigma"
    );
    for i in 0..8 {
        let c = if i < 2 {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        let status = if st.converged[i] {
            "converged"
        } else {
            "unresolved (sigma above threshold)"
        };
        println!(
            "  {:<12} {:>+12.6} {:>11.2e}  {}",
            names[i],
            e[i] * c,
            s[i] * c,
            status
        );
    }
}
