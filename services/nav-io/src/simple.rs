//! LDV and reference CSV files, docs/formats.md sections 2 and 3.
use crate::error::IoError;
use crate::lines::{create_text, parse_fields, DataLines};
use nav_core::Geodetic;
use std::io::Write;
use std::path::Path;

/// One LDV reading: `t,v` (s, m/s, instantaneous at t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvRow {
    /// Time, s.
    pub t_s: f64,
    /// Forward speed, m/s.
    pub speed_mps: f64,
}

/// One reference fix: `t,lat_deg,lon_deg,h_m` (instantaneous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefRow {
    /// Time, s.
    pub t_s: f64,
    /// Position.
    pub pos: Geodetic,
}

fn check_time(path: &Path, line: usize, t: f64, prev: Option<f64>) -> Result<(), IoError> {
    match prev {
        Some(p) if t <= p => Err(IoError::Parse {
            path: path.to_path_buf(),
            line,
            field: "t",
            reason: format!("time does not increase ({t} after {p})"),
        }),
        _ => Ok(()),
    }
}

/// Read an LDV CSV.
pub fn read_ldv_csv(path: &Path) -> Result<Vec<LdvRow>, IoError> {
    read_ldv_lines(DataLines::open(path)?)
}

/// Read an LDV CSV from lines of any reader.
pub fn read_ldv_lines(mut rd: DataLines) -> Result<Vec<LdvRow>, IoError> {
    let path = &rd.path().to_path_buf();
    let mut out: Vec<LdvRow> = Vec::new();
    while let Some((no, text)) = rd.next_line()? {
        let [t, v] = parse_fields(path, no, text, &["t", "v"])?;
        check_time(path, no, t, out.last().map(|r| r.t_s))?;
        out.push(LdvRow {
            t_s: t,
            speed_mps: v,
        });
    }
    Ok(out)
}

/// Read a reference CSV.
pub fn read_reference_csv(path: &Path) -> Result<Vec<RefRow>, IoError> {
    read_reference_lines(DataLines::open(path)?)
}

/// Read a reference CSV from lines of any reader.
pub fn read_reference_lines(mut rd: DataLines) -> Result<Vec<RefRow>, IoError> {
    let path = &rd.path().to_path_buf();
    let mut out: Vec<RefRow> = Vec::new();
    while let Some((no, text)) = rd.next_line()? {
        let [t, la, lo, h] = parse_fields(path, no, text, &["t", "lat_deg", "lon_deg", "h_m"])?;
        if la.abs() > 90.0 {
            return Err(IoError::Parse {
                path: path.to_path_buf(),
                line: no,
                field: "lat_deg",
                reason: format!("{la} is outside [-90, 90]"),
            });
        }
        check_time(path, no, t, out.last().map(|r| r.t_s))?;
        out.push(RefRow {
            t_s: t,
            pos: Geodetic::from_deg(la, lo, h),
        });
    }
    Ok(out)
}

/// Write an LDV CSV with a header.
pub fn write_ldv_csv(path: &Path, rows: &[LdvRow]) -> Result<(), IoError> {
    let mut w = create_text(path)?;
    let io = |e| IoError::io(path, e);
    writeln!(w, "t,v").map_err(io)?;
    for r in rows {
        writeln!(w, "{},{}", r.t_s, r.speed_mps).map_err(io)?;
    }
    w.flush().map_err(io)
}

/// Write a reference CSV with a header.
pub fn write_reference_csv(path: &Path, rows: &[RefRow]) -> Result<(), IoError> {
    let mut w = create_text(path)?;
    let io = |e| IoError::io(path, e);
    writeln!(w, "t,lat_deg,lon_deg,h_m").map_err(io)?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{}",
            r.t_s,
            r.pos.lat_rad.to_degrees(),
            r.pos.lon_rad.to_degrees(),
            r.pos.h_m
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}
