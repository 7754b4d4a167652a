//! The vertical cross-section of a downburst: vertical wind as colour with a colour bar,
//! wind arrows, the glide slope.

use super::{GRID_BOLD, GRID_LIGHT, legend, render, tick};
use crate::error::CliResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A vertical cross-section: cells `(x, z, u, w)` on an `nx × nz` grid coloured by the
/// vertical wind w (m/s, positive down: blue down, red up), arrows `(x, z, u, w)`, and a
/// glide-slope polyline with legend entry `glide_label`.
pub struct Section<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// The field's cells `(x, z, u, w)`, m and m/s, row by row (`nx` per row, `nz` rows).
    pub cells: &'a [(f64, f64, f64, f64)],
    /// Cells along x.
    pub nx: usize,
    /// Cells along z.
    pub nz: usize,
    /// Wind arrows `(x, z, u, w)`, m and m/s.
    pub arrows: &'a [(f64, f64, f64, f64)],
    /// The glide slope `(x, z)`, m.
    pub glide: &'a [(f64, f64)],
    /// The glide slope's legend entry.
    pub glide_label: &'a str,
}

/// Draw `section` to `path` (PNG or SVG by extension): a colour bar right of the field, the
/// legend below it.
pub fn section_labelled(path: &Path, section: &Section) -> CliResult {
    let size = (1400u32, 640u32);
    render(path, size, |a| section_on(a, section), |a| section_on(a, section))
}

/// The diverging colour of `s` in [−1, 1]: blue for positive (down), red for negative (up).
fn diverging(s: f64) -> RGBColor {
    let s = s.clamp(-1.0, 1.0);
    let f = |v: f64| (255.0 * (1.0 - v.abs())) as u8;
    if s >= 0.0 { RGBColor(f(s), f(s), 255) } else { RGBColor(255, f(s), f(s)) }
}

fn section_on<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, a: &Section) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (cells, nx, nz, arrows) = (a.cells, a.nx, a.nz, a.arrows);
    let (x0, x1) = cells.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(p, q), c| (p.min(c.0), q.max(c.0)));
    let z1 = cells.iter().fold(0.0f64, |p, c| p.max(c.1));
    let dx = (x1 - x0) / (nx - 1).max(1) as f64;
    let dz = z1 / (nz as f64 - 0.5).max(1.0);
    // Colour and arrow scales from the 95th percentile, so that a small intense core does
    // not wash out the broad flow (values beyond are clamped).
    let p95 = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(((v.len() as f64) * 0.95) as usize).copied().unwrap_or(1.0).max(1e-9)
    };
    let wmax = p95(cells.iter().map(|c| c.3.abs()).collect());
    let umax = p95(arrows.iter().map(|c| c.2.hypot(c.3)).collect());
    let (w, _) = root.dim_in_pixel();
    let (field, side) = root.split_horizontally(w - 230);
    let (field, foot) = field.split_vertically(590);
    let mut chart = ChartBuilder::on(&field)
        .caption(a.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(66)
        .build_cartesian_2d((x0 - dx / 2.0)..(x1 + dx / 2.0), 0.0..(z1 + dz / 2.0))
        .map_err(err)?;
    chart
        .configure_mesh()
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .x_desc("distance north of the cell centre x (m)")
        .y_desc("height above ground z (m)")
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(cells.iter().map(|&(x, z, _, w)| {
            Rectangle::new([(x - dx / 2.0, z - dz / 2.0), (x + dx / 2.0, z + dz / 2.0)], diverging(w / wmax).filled())
        }))
        .map_err(err)?;
    // arrows: up on the page is up, so a down-positive w is drawn negated
    let scale_x = 6.0 * dx / umax;
    let scale_z = scale_x * (z1 / (x1 - x0)) * (1170.0 / 540.0);
    let tip = |&(x, z, u, w): &(f64, f64, f64, f64)| {
        let k = (umax / u.hypot(w).max(1e-12)).min(1.0);
        (x + u * k * scale_x, z - w * k * scale_z)
    };
    chart
        .draw_series(arrows.iter().map(|c| PathElement::new(vec![(c.0, c.1), tip(c)], BLACK.stroke_width(1))))
        .map_err(err)?;
    chart.draw_series(arrows.iter().map(|c| Circle::new(tip(c), 2, BLACK.filled()))).map_err(err)?;
    let green = RGBColor(0, 140, 0);
    if a.glide.len() == 2 {
        chart.draw_series(LineSeries::new(a.glide.to_vec(), green.stroke_width(3))).map_err(err)?;
    }
    // colour bar
    let bar = side.margin(60, 130, 20, 120);
    let (_, bh) = bar.dim_in_pixel();
    let steps = 100;
    for k in 0..steps {
        let s = 1.0 - 2.0 * (k as f64 + 0.5) / steps as f64;
        let y0 = (bh as f64 * k as f64 / steps as f64) as i32;
        let y1 = (bh as f64 * (k + 1) as f64 / steps as f64).ceil() as i32;
        bar.draw(&Rectangle::new([(0, y0), (24, y1)], diverging(s).filled())).map_err(err)?;
    }
    bar.draw(&Rectangle::new([(0, 0), (24, bh as i32)], BLACK.stroke_width(1))).map_err(err)?;
    for k in 0..=4 {
        let v = wmax * (1.0 - 0.5 * k as f64);
        let y = (bh as f64 * k as f64 / 4.0) as i32;
        bar.draw(&PathElement::new(vec![(24, y), (30, y)], BLACK.stroke_width(1))).map_err(err)?;
        bar.draw(&Text::new(format!("{v:.1}"), (34, y - 7), ("sans-serif", 13))).map_err(err)?;
    }
    side.draw(&Text::new("vertical wind w (m/s)", (10, 20), ("sans-serif", 14))).map_err(err)?;
    side.draw(&Text::new("positive down", (10, 38), ("sans-serif", 14))).map_err(err)?;
    side.draw(&Text::new("blue down, red up;", (10, 540), ("sans-serif", 12))).map_err(err)?;
    side.draw(&Text::new(format!("clamped at ±{wmax:.1} m/s"), (10, 556), ("sans-serif", 12))).map_err(err)?;
    side.draw(&Text::new("(95th percentile of |w|)", (10, 572), ("sans-serif", 12))).map_err(err)?;
    let mut entries = vec![];
    if a.glide.len() == 2 {
        entries.push((a.glide_label.to_string(), super::Glyph::Line(green, false)));
    }
    entries.push((format!("wind, arrow ≤ {umax:.1} m/s"), super::Glyph::Line(BLACK, false)));
    let (left, right) = foot.split_horizontally(420);
    legend(&left.margin(0, 0, 80, 0), &entries[..1], 18).map_err(err)?;
    legend(&right, &entries[1..], 18).map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
