//! Plots drawn by the tool itself (plotters, bitmap and SVG backends, with the bundled
//! DejaVu Sans so no system font library is needed). The output format follows the file
//! extension: `.png` or `.svg`.

use crate::error::{CliError, CliResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure here would only lose text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Solid line in a palette colour.
    Line(usize),
    /// Thick dashed-looking line (drawn thicker) for theory curves.
    Theory,
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Drawing style.
    pub style: Style,
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label (with unit).
    pub x_label: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// Axis tick text: plain for 1e-3 ≤ |v| < 1e4, otherwise scientific with few digits.
fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&a) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

fn colour(i: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
    ];
    P[i % P.len()]
}

/// Check that a plot path ends in `.png` or `.svg` (before any work is done).
pub fn check_extension(path: &Path) -> CliResult {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("png") | Some("svg") => Ok(()),
        _ => Err(CliError(format!("plot file {} must end in .png or .svg", path.display()))),
    }
}

/// Draw `panels` in a grid of `columns` into `path` (.png or .svg).
pub fn draw(path: &Path, title: &str, panels: &[Panel], columns: usize) -> CliResult {
    register_font();
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let size = (520 * columns as u32, 380 * rows as u32 + 50);
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let res = match ext.as_str() {
        "png" => draw_on(BitMapBackend::new(path, size).into_drawing_area(), title, panels, rows, columns),
        "svg" => draw_on(SVGBackend::new(path, size).into_drawing_area(), title, panels, rows, columns),
        _ => {
            return Err(CliError(format!("plot file {} must end in .png or .svg", path.display())));
        }
    };
    res.map_err(|e| CliError(format!("cannot write plot {}: {e}", path.display())))
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    rows: usize,
    columns: usize,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 24)).map_err(err)?;
    let areas = root.split_evenly((rows, columns));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, panel).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() && (!log || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return if log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if hi <= lo {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - d, hi + d);
    }
    if log {
        (lo / 1.5, hi * 1.5)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x0, x1) = range(p.series.iter().flat_map(|s| s.x.iter().copied()), p.log_x);
    let (y0, y1) = range(p.series.iter().flat_map(|s| s.y.iter().copied()), p.log_y);
    let mut b = ChartBuilder::on(area);
    b.caption(&p.title, ("sans-serif", 18)).margin(8).x_label_area_size(36).y_label_area_size(64);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(p.x_label.as_str())
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .y_desc(p.y_label.as_str())
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 13))
                .draw()?;
            for s in &p.series {
                let pts: Vec<(f64, f64)> =
                    s.x.iter()
                        .zip(&s.y)
                        .filter(|(x, y)| {
                            x.is_finite() && y.is_finite() && (!p.log_x || **x > 0.0) && (!p.log_y || **y > 0.0)
                        })
                        .map(|(x, y)| (*x, *y))
                        .collect();
                match s.style {
                    Style::Line(i) => {
                        let c = colour(i);
                        chart
                            .draw_series(LineSeries::new(pts, c.stroke_width(1)))?
                            .label(s.label.as_str())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
                    }
                    Style::Theory => {
                        chart
                            .draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))?
                            .label(s.label.as_str())
                            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
                    }
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()?;
        }};
    }
    match (p.log_x, p.log_y) {
        (true, true) => body!(b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?),
        (true, false) => body!(b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?),
        (false, true) => body!(b.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?),
        (false, false) => body!(b.build_cartesian_2d(x0..x1, y0..y1)?),
    }
    Ok(())
}

/// A vertical cross-section: cells `(x, z, u, w)` on an `nx × nz` grid coloured by the
/// vertical wind w (blue down, red up), arrows `(x, z, u, w)`, and a glide-slope polyline.
pub fn section(
    path: &Path,
    title: &str,
    cells: &[(f64, f64, f64, f64)],
    nx: usize,
    nz: usize,
    arrows: &[(f64, f64, f64, f64)],
    glide: &[(f64, f64)],
) -> CliResult {
    register_font();
    let size = (1400u32, 620u32);
    let res = match path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase().as_str() {
        "svg" => section_on(SVGBackend::new(path, size).into_drawing_area(), title, cells, nx, nz, arrows, glide),
        _ => section_on(BitMapBackend::new(path, size).into_drawing_area(), title, cells, nx, nz, arrows, glide),
    };
    res.map_err(|e| CliError(format!("cannot write plot {}: {e}", path.display())))
}

#[allow(clippy::too_many_arguments)]
fn section_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    cells: &[(f64, f64, f64, f64)],
    nx: usize,
    nz: usize,
    arrows: &[(f64, f64, f64, f64)],
    glide: &[(f64, f64)],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (x0, x1) = cells.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| (a.min(c.0), b.max(c.0)));
    let z1 = cells.iter().fold(0.0f64, |a, c| a.max(c.1));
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
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .margin_bottom(30)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - dx / 2.0)..(x1 + dx / 2.0), 0.0..(z1 + dz / 2.0))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("north, m")
        .y_desc("height above ground, m")
        .label_style(("sans-serif", 13))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(cells.iter().map(|&(x, z, _, w)| {
            let s = (w / wmax).clamp(-1.0, 1.0);
            let c = if s < 0.0 {
                RGBColor((255.0 * (1.0 + s)) as u8, (255.0 * (1.0 + s)) as u8, 255)
            } else {
                RGBColor(255, (255.0 * (1.0 - s)) as u8, (255.0 * (1.0 - s)) as u8)
            };
            Rectangle::new([(x - dx / 2.0, z - dz / 2.0), (x + dx / 2.0, z + dz / 2.0)], c.filled())
        }))
        .map_err(err)?;
    let scale_x = 6.0 * dx / umax;
    let scale_z = scale_x * (z1 / (x1 - x0)) * (1400.0 / 620.0);
    chart
        .draw_series(arrows.iter().map(|&(x, z, u, w)| {
            let k = (umax / u.hypot(w).max(1e-12)).min(1.0);
            PathElement::new(vec![(x, z), (x + u * k * scale_x, z + w * k * scale_z)], BLACK.stroke_width(1))
        }))
        .map_err(err)?;
    chart
        .draw_series(arrows.iter().map(|&(x, z, u, w)| {
            let k = (umax / u.hypot(w).max(1e-12)).min(1.0);
            Circle::new((x + u * k * scale_x, z + w * k * scale_z), 2, BLACK.filled())
        }))
        .map_err(err)?;
    if glide.len() == 2 {
        chart
            .draw_series(LineSeries::new(glide.to_vec(), RGBColor(0, 140, 0).stroke_width(3)))
            .map_err(err)?
            .label("3° glide slope")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RGBColor(0, 140, 0).stroke_width(3)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    root.draw(&Text::new(format!("vertical wind: blue down, red up, full colour at |w| ≥ {wmax:.1} m/s (95th percentile); arrow heads are dots, full length at {umax:.1} m/s"), (80, 600), ("sans-serif", 14)))
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// One panel of a bar chart: a bar per category at its mean, with a ±SD error bar.
#[derive(Debug, Clone)]
pub struct BarPanel {
    /// Panel title.
    pub title: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// Category names (x axis).
    pub categories: Vec<String>,
    /// Bar heights.
    pub mean: Vec<f64>,
    /// Half-lengths of the error bars.
    pub sd: Vec<f64>,
    /// Where the bars start (0 for most quantities, 1 for a ratio such as GS±).
    pub baseline: f64,
}

/// Draw bar panels with error bars in a grid of `columns` into `path` (.png or .svg).
pub fn draw_bars(path: &Path, title: &str, panels: &[BarPanel], columns: usize) -> CliResult {
    register_font();
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let size = (420 * columns as u32, 340 * rows as u32 + 50);
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let res = match ext.as_str() {
        "png" => bars_on(BitMapBackend::new(path, size).into_drawing_area(), title, panels, rows, columns),
        "svg" => bars_on(SVGBackend::new(path, size).into_drawing_area(), title, panels, rows, columns),
        _ => return Err(CliError(format!("plot file {} must end in .png or .svg", path.display()))),
    };
    res.map_err(|e| CliError(format!("cannot write plot {}: {e}", path.display())))
}

fn bars_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[BarPanel],
    rows: usize,
    columns: usize,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    for (p, area) in panels.iter().zip(root.split_evenly((rows, columns)).iter()) {
        bar_panel(area, p).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn bar_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &BarPanel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ends = p.mean.iter().zip(&p.sd).flat_map(|(m, s)| [m - s, m + s]).chain([p.baseline]);
    let (y0, y1) = range(ends, false);
    let n = p.categories.len().max(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 17))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(64)
        .build_cartesian_2d(-0.5f64..n - 0.5, y0..y1)?;
    let cats = p.categories.clone();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .x_labels(p.categories.len())
        .x_label_formatter(&move |v| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                cats.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|v| tick(*v))
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()?;
    for (i, (m, s)) in p.mean.iter().zip(&p.sd).enumerate() {
        if !(m.is_finite() && s.is_finite()) {
            continue;
        }
        let x = i as f64;
        let c = colour(i);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.3, p.baseline), (x + 0.3, *m)],
            c.mix(0.7).filled(),
        )))?;
        let bar = [(x, m - s), (x, m + s)];
        let caps = [[(x - 0.1, m - s), (x + 0.1, m - s)], [(x - 0.1, m + s), (x + 0.1, m + s)]];
        chart.draw_series(std::iter::once(PathElement::new(bar.to_vec(), BLACK.stroke_width(2))))?;
        chart.draw_series(caps.iter().map(|c| PathElement::new(c.to_vec(), BLACK.stroke_width(2))))?;
    }
    Ok(())
}
