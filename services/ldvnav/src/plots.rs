//! PNG plots: calibration convergence with +/-3 sigma bands (like the
//! paper's Fig. 8) and dead-reckoning error against time (Fig. 9).
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::register_font;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

/// Display names of the 8 calibration parameters, state order (angles in degrees).
pub const CAL_NAMES: [&str; 8] = [
    "phi_x (deg)",
    "phi_z (deg)",
    "dk",
    "l_bg_x (m)",
    "l_bg_y (m)",
    "l_bg_z (m)",
    "l_mg_x (m)",
    "l_mg_z (m)",
];

fn fonts() {
    FONT.call_once(|| {
        // The font ships with the tool, so plots never depend on system fonts.
        let _ = register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        );
    });
}

fn e<E: std::fmt::Debug>(x: E) -> anyhow::Error {
    anyhow!("{x:?}")
}

/// Eight panels, one per calibration parameter: estimate and +/-3 sigma.
/// `rows`: `[t, est x8, sigma x8]` with angles in degrees.
pub fn convergence(path: &Path, rows: &[[f64; 17]]) -> Result<()> {
    fonts();
    let names = CAL_NAMES;
    let root = BitMapBackend::new(path, (1400, 1600)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let panels = root.split_evenly((4, 2));
    for (i, area) in panels.iter().enumerate() {
        if rows.is_empty() {
            break;
        }
        let t0 = rows[0][0];
        let t1 = rows[rows.len() - 1][0].max(t0 + 1.0);
        // Scale to the second half of the run so the converged band is visible.
        let tail = &rows[rows.len() / 2..];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in tail {
            lo = lo.min(r[1 + i] - 4.0 * r[9 + i]);
            hi = hi.max(r[1 + i] + 4.0 * r[9 + i]);
        }
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            lo = -1.0;
            hi = 1.0;
        }
        let mut chart = ChartBuilder::on(area)
            .caption(names[i], ("sans-serif", 22))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(80)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        let band = |k: f64| rows.iter().map(move |r| (r[0], r[1 + i] + k * r[9 + i]));
        chart
            .draw_series(LineSeries::new(band(3.0), RGBColor(150, 150, 220)))
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(band(-3.0), RGBColor(150, 150, 220)))
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(band(0.0), RED.stroke_width(2)))
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Horizontal error against time for each named series, and the tracks.
pub fn dr_errors(
    path: &Path,
    series: &[(&str, Vec<(f64, f64)>)],
    tracks: &[(&str, Vec<(f64, f64)>)],
) -> Result<()> {
    fonts();
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (left, right) = root.split_horizontally(800);
    let colors = [RED, BLUE, GREEN, BLACK];
    let t0 = series
        .iter()
        .flat_map(|s| s.1.first())
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min);
    let t1 = series
        .iter()
        .flat_map(|s| s.1.last())
        .map(|p| p.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let ymax = series
        .iter()
        .flat_map(|s| s.1.iter())
        .map(|p| p.1)
        .fold(1e-3, f64::max);
    if t0.is_finite() && t1 > t0 {
        let mut chart = ChartBuilder::on(&left)
            .caption("dead-reckoning horizontal error", ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, 0.0..ymax * 1.05)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("error (m)")
            .draw()
            .map_err(e)?;
        for (k, (name, pts)) in series.iter().enumerate() {
            let c = colors[k % colors.len()];
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                .map_err(e)?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()
            .map_err(e)?;
    }
    let pts = tracks.iter().flat_map(|t| t.1.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in pts {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if x0.is_finite() && x1 > x0 && y1 > y0 {
        let span = (x1 - x0).max(y1 - y0) * 0.55;
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(&right)
            .caption("track (east/north, m)", ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(cx - span..cx + span, cy - span..cy + span)
            .map_err(e)?;
        chart.configure_mesh().draw().map_err(e)?;
        for (k, (name, pts)) in tracks.iter().enumerate() {
            let c = if k == 0 {
                BLACK
            } else {
                colors[(k - 1) % colors.len()]
            };
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c))
                .map_err(e)?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
