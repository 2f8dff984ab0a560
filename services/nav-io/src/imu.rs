//! IMU files: the project CSV (mean rates) and the KF-GINS 7-column
//! increment file (forward-right-down axes), docs/formats.md sections 1 and 4.
use crate::error::IoError;
use crate::lines::{create_text, parse_fields, DataLines};
use nav_core::{ImuIncrement, Vec3};
use std::io::Write;
use std::path::Path;

/// Which IMU file layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImuFormat {
    /// `t,gx,gy,gz,ax,ay,az`: s, rad/s, m/s^2, b axes R-F-U, mean over (t_{k-1}, t_k].
    Csv,
    /// KF-GINS: `t dthx dthy dthz dvx dvy dvz`, increments in forward-right-down axes.
    KfGins,
}

impl std::str::FromStr for ImuFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "csv" => Ok(Self::Csv),
            "kfgins" => Ok(Self::KfGins),
            o => Err(format!("unknown IMU format '{o}' (expected csv or kfgins)")),
        }
    }
}

/// The one place where forward-right-down body axes become right-forward-up:
/// `x_rfu = y_frd`, `y_rfu = x_frd`, `z_rfu = -z_frd`.
#[inline]
pub fn frd_to_rfu(v: [f64; 3]) -> Vec3 {
    Vec3::new(v[1], v[0], -v[2])
}

/// Read an IMU file in the given format.
pub fn read_imu(path: &Path, format: ImuFormat) -> Result<Vec<ImuIncrement>, IoError> {
    match format {
        ImuFormat::Csv => read_imu_csv(path),
        ImuFormat::KfGins => read_kfgins(path),
    }
}

/// Turn rows of (t, a, b) into increments; `to_inc` maps a row and its dt.
fn build(
    rows: Vec<(usize, [f64; 7])>,
    path: &Path,
    to_inc: impl Fn(&[f64; 7], f64) -> ImuIncrement,
) -> Result<Vec<ImuIncrement>, IoError> {
    if rows.len() < 2 {
        return Err(IoError::Parse {
            path: path.to_path_buf(),
            line: rows.first().map_or(0, |r| r.0),
            field: "t",
            reason: "need at least two rows to know the interval".into(),
        });
    }
    let mut out = Vec::with_capacity(rows.len());
    for k in 0..rows.len() {
        // Row 0 has no predecessor: it takes the interval of row 1 (uniform rate assumed).
        let dt = if k == 0 {
            rows[1].1[0] - rows[0].1[0]
        } else {
            rows[k].1[0] - rows[k - 1].1[0]
        };
        if dt.is_nan() || dt <= 0.0 {
            return Err(IoError::Parse {
                path: path.to_path_buf(),
                line: rows[k.max(1)].0,
                field: "t",
                reason: format!("time does not increase (dt = {dt} s)"),
            });
        }
        out.push(to_inc(&rows[k].1, dt));
    }
    Ok(out)
}

fn read_rows(
    rd: &mut DataLines,
    names: &[&'static str; 7],
) -> Result<Vec<(usize, [f64; 7])>, IoError> {
    let path = &rd.path().to_path_buf();
    let mut rows = Vec::new();
    while let Some((no, text)) = rd.next_line()? {
        rows.push((no, parse_fields(path, no, text, names)?));
    }
    Ok(rows)
}

/// Read the project IMU CSV (mean rates; increments = value x dt).
pub fn read_imu_csv(path: &Path) -> Result<Vec<ImuIncrement>, IoError> {
    read_imu_lines(DataLines::open(path)?, ImuFormat::Csv)
}

/// Read an IMU file of `format` from lines of any reader.
pub fn read_imu_lines(mut rd: DataLines, format: ImuFormat) -> Result<Vec<ImuIncrement>, IoError> {
    match format {
        ImuFormat::Csv => imu_csv_rows(&mut rd),
        ImuFormat::KfGins => kfgins_rows(&mut rd),
    }
}

fn imu_csv_rows(rd: &mut DataLines) -> Result<Vec<ImuIncrement>, IoError> {
    let rows = read_rows(rd, &["t", "gx", "gy", "gz", "ax", "ay", "az"])?;
    build(rows, rd.path(), |r, dt| {
        ImuIncrement::from_rates(
            r[0],
            dt,
            Vec3::new(r[1], r[2], r[3]),
            Vec3::new(r[4], r[5], r[6]),
        )
    })
}

/// Read a KF-GINS increment file (FRD axes), converting to R-F-U.
pub fn read_kfgins(path: &Path) -> Result<Vec<ImuIncrement>, IoError> {
    read_imu_lines(DataLines::open(path)?, ImuFormat::KfGins)
}

fn kfgins_rows(rd: &mut DataLines) -> Result<Vec<ImuIncrement>, IoError> {
    let rows = read_rows(
        rd,
        &[
            "t", "dtheta_x", "dtheta_y", "dtheta_z", "dv_x", "dv_y", "dv_z",
        ],
    )?;
    build(rows, rd.path(), |r, dt| ImuIncrement {
        t_s: r[0],
        dt_s: dt,
        d_theta_b: frd_to_rfu([r[1], r[2], r[3]]),
        d_v_b: frd_to_rfu([r[4], r[5], r[6]]),
    })
}

/// Write the project IMU CSV with a header; shortest round-trip float text.
pub fn write_imu_csv(path: &Path, imu: &[ImuIncrement]) -> Result<(), IoError> {
    let mut w = create_text(path)?;
    let io = |e| IoError::io(path, e);
    writeln!(w, "t,gx,gy,gz,ax,ay,az").map_err(io)?;
    for s in imu {
        let g = s.d_theta_b / s.dt_s;
        let a = s.d_v_b / s.dt_s;
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            s.t_s, g[0], g[1], g[2], a[0], a[1], a[2]
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}
