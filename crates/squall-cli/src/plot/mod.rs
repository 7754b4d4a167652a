//! Plots drawn by the tool itself (plotters, bitmap and SVG backends, with the bundled
//! DejaVu Sans so no system font library is needed). The output format follows the file
//! extension, `.png` or `.svg`; commands that name their own figures (`run`, `demo`,
//! `verify`) write the formats of their `--format` option ([`set_format`]).
//!
//! House style: every axis carries its quantity and unit, data lines are 2 px, the grid is
//! light grey, legends sit in a strip right of the data, a scenario has one colour in every
//! figure ([`scenario_colour`]) and vertical wind is positive down (the F_E convention of
//! `wind_down_m_s`), said in the axis label. Reference curves (theory, the glide slope)
//! are clipped to the data's range.

mod bars;
mod section;

pub use bars::{BarPanel, draw_bars};
pub use section::{Section, section_labelled};

use crate::error::{CliError, CliResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;
use std::sync::atomic::{AtomicU8, Ordering};

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

pub(crate) fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure here would only lose text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Figure formats of the commands that name their own figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// PNG only.
    Png,
    /// SVG only.
    Svg,
    /// PNG and SVG beside it.
    Both,
}

impl Format {
    /// The extension a report embeds (PNG when written).
    pub fn embedded(self) -> &'static str {
        if self == Format::Svg { "svg" } else { "png" }
    }

    /// The file names of figure `stem` in this format, e.g. "a.png, a.svg".
    pub fn names(self, stem: &str) -> String {
        match self {
            Format::Png => format!("{stem}.png"),
            Format::Svg => format!("{stem}.svg"),
            Format::Both => format!("{stem}.png, {stem}.svg"),
        }
    }
}

/// 0: follow each path's extension; else 1 + the [`Format`].
static FORMAT: AtomicU8 = AtomicU8::new(0);

/// Write every later figure of this process in `f` (a figure's path names its stem).
pub fn set_format(f: Format) {
    FORMAT.store(1 + f as u8, Ordering::Relaxed);
}

/// The files to write for a figure asked for at `path`.
fn targets(path: &Path) -> Vec<PathBuf> {
    match FORMAT.load(Ordering::Relaxed) {
        1 => vec![path.with_extension("png")],
        2 => vec![path.with_extension("svg")],
        3 => vec![path.with_extension("png"), path.with_extension("svg")],
        _ => vec![path.to_path_buf()],
    }
}

/// Draw with `f` on a PNG or SVG backend of `size` for each target of `path`.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    png: impl Fn(DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
    svg: impl Fn(DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
) -> CliResult {
    register_font();
    for p in targets(path) {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let res = match ext.as_str() {
            "png" => png(BitMapBackend::new(&p, size).into_drawing_area()),
            "svg" => svg(SVGBackend::new(&p, size).into_drawing_area()),
            _ => return Err(CliError(format!("plot file {} must end in .png or .svg", p.display()))),
        };
        res.map_err(|e| CliError(format!("cannot write plot {}: {e}", p.display())))?;
    }
    Ok(())
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Solid 2 px line in a palette colour.
    Line(usize),
    /// Solid black 2 px line for theory curves (clipped to the data's range).
    Theory,
    /// Dashed black 2 px line for references such as the glide slope (clipped to the data's
    /// range).
    Reference,
    /// Dashed 2 px line in a palette colour (data: sets the ranges).
    Dashed(usize),
    /// A filled band: `x` runs along the lower edge and back along the upper edge
    /// (a closed polygon), light palette colour.
    Band(usize),
    /// Vertical dotted lines at each `x` (`y` unused), palette colour: boundaries, events.
    VLines(usize),
    /// Markers at (`x`, `y`), palette colour.
    Markers(usize),
}

impl Style {
    /// Whether the series sets the axis ranges (data) or is clipped to them (references).
    fn is_data(self) -> bool {
        matches!(self, Style::Line(_) | Style::Dashed(_) | Style::Band(_) | Style::Markers(_))
    }
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: not in the legend).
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
    /// x-axis label: quantity (unit).
    pub x_label: String,
    /// y-axis label: quantity (unit).
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// Axis tick text, one rule for every figure: plain decimals for 1e-3 ≤ |v| < 1e6 (at most
/// four decimals, trailing zeros dropped), otherwise scientific with one decimal.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        "0".into()
    } else if (1e-3..1e6).contains(&a) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// Palette colour `i` (tab10 order).
pub(crate) fn colour(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
        RGBColor(140, 86, 75),
        RGBColor(127, 127, 127),
    ];
    P[i % P.len()]
}

/// The palette index of a built-in scenario, the same in every figure: the baselines NS and
/// NT 0, then SR1/M1 1, TR1/M2 2, SR2/M3 3, TR2/M4 4; other names `fallback`.
pub fn scenario_colour(name: &str, fallback: usize) -> usize {
    match name {
        "NS" | "NT" => 0,
        "SR1" | "M1" => 1,
        "TR1" | "M2" => 2,
        "SR2" | "M3" => 3,
        "TR2" | "M4" => 4,
        _ => fallback,
    }
}

pub(crate) const GRID_BOLD: RGBColor = RGBColor(214, 214, 214);
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(242, 242, 242);
const LEGEND_W: u32 = 150;

/// Check that a plot path ends in `.png` or `.svg` (before any work is done).
pub fn check_extension(path: &Path) -> CliResult {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("png") | Some("svg") => Ok(()),
        _ => Err(CliError(format!("plot file {} must end in .png or .svg", path.display()))),
    }
}

/// Draw `panels` in a grid of `columns` into `path` (.png or .svg; see [`set_format`]).
pub fn draw(path: &Path, title: &str, panels: &[Panel], columns: usize) -> CliResult {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let size = ((480 + LEGEND_W) * columns as u32, 390 * rows as u32 + 50);
    render(path, size, |a| draw_on(a, title, panels, rows, columns), |a| draw_on(a, title, panels, rows, columns))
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
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((rows, columns));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, panel).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// The axis range of `values` (log: positive values only), padded by 5 % (linear) or a
/// factor 1.5 (log).
pub(crate) fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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

/// The polyline `pts` clipped to the box (in axis space: log10 of a log axis), as runs of
/// points inside it (Liang–Barsky per segment).
pub(crate) fn clip(pts: &[(f64, f64)], b: [f64; 4], log: (bool, bool)) -> Vec<Vec<(f64, f64)>> {
    let to = |(x, y): (f64, f64)| (if log.0 { x.log10() } else { x }, if log.1 { y.log10() } else { y });
    let from = |(x, y): (f64, f64)| (if log.0 { 10f64.powf(x) } else { x }, if log.1 { 10f64.powf(y) } else { y });
    let [x0, x1, y0, y1] = [
        if log.0 { b[0].log10() } else { b[0] },
        if log.0 { b[1].log10() } else { b[1] },
        if log.1 { b[2].log10() } else { b[2] },
        if log.1 { b[3].log10() } else { b[3] },
    ];
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    // whether `cur` ends at the previous segment's end (inside the box)
    let mut open = false;
    for w in pts.windows(2) {
        let (p, q) = (to(w[0]), to(w[1]));
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut inside = dx.is_finite() && dy.is_finite();
        for (pe, qe) in [(-dx, p.0 - x0), (dx, x1 - p.0), (-dy, p.1 - y0), (dy, y1 - p.1)] {
            if pe == 0.0 {
                if qe < 0.0 {
                    inside = false;
                }
            } else {
                let r = qe / pe;
                if pe < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if !inside || t0 > t1 {
            if cur.len() > 1 {
                runs.push(std::mem::take(&mut cur));
            }
            cur.clear();
            open = false;
            continue;
        }
        if !(open && t0 == 0.0) {
            if cur.len() > 1 {
                runs.push(std::mem::take(&mut cur));
            }
            cur.clear();
            cur.push(if t0 == 0.0 { w[0] } else { from((p.0 + t0 * dx, p.1 + t0 * dy)) });
        }
        cur.push(if t1 == 1.0 { w[1] } else { from((p.0 + t1 * dx, p.1 + t1 * dy)) });
        open = t1 == 1.0;
        if !open {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs
}

/// A legend entry's sample glyph.
#[derive(Clone, Copy)]
pub(crate) enum Glyph {
    Line(RGBColor, bool),
    Patch(RGBColor),
    Dot(RGBColor),
}

/// Draw legend entries down the strip `area`.
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Glyph)],
    top: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for (k, (label, g)) in entries.iter().enumerate() {
        let y = top + 18 * k as i32;
        match *g {
            Glyph::Line(c, dashed) => {
                if dashed {
                    for s in 0..3 {
                        area.draw(&PathElement::new(vec![(6 + 8 * s, y), (11 + 8 * s, y)], c.stroke_width(2)))?;
                    }
                } else {
                    area.draw(&PathElement::new(vec![(6, y), (28, y)], c.stroke_width(2)))?;
                }
            }
            Glyph::Patch(c) => area.draw(&Rectangle::new([(6, y - 5), (28, y + 5)], c.mix(0.3).filled()))?,
            Glyph::Dot(c) => area.draw(&Circle::new((17, y), 4, c.filled()))?,
        }
        let text: String = label.chars().take(22).collect();
        area.draw(&Text::new(text, (34, y - 7), ("sans-serif", 13)))?;
    }
    Ok(())
}

fn glyph(s: Style) -> Glyph {
    match s {
        Style::Line(i) => Glyph::Line(colour(i), false),
        Style::Theory => Glyph::Line(BLACK, false),
        Style::Reference => Glyph::Line(BLACK, true),
        Style::Dashed(i) | Style::VLines(i) => Glyph::Line(colour(i), true),
        Style::Band(i) => Glyph::Patch(colour(i)),
        Style::Markers(i) => Glyph::Dot(colour(i)),
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let data: Vec<&Series> = if p.series.iter().any(|s| s.style.is_data()) {
        p.series.iter().filter(|s| s.style.is_data()).collect()
    } else {
        p.series.iter().collect()
    };
    let (x0, x1) = range(data.iter().flat_map(|s| s.x.iter().copied()), p.log_x);
    let (y0, y1) = range(data.iter().flat_map(|s| s.y.iter().copied()), p.log_y);
    let (w, _) = area.dim_in_pixel();
    let (plot, strip) = area.split_horizontally(w.saturating_sub(LEGEND_W));
    let mut b = ChartBuilder::on(&plot);
    b.caption(&p.title, ("sans-serif", 16)).margin(8).x_label_area_size(40).y_label_area_size(66);
    let bounds = [x0, x1, y0, y1];
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .bold_line_style(GRID_BOLD)
                .light_line_style(GRID_LIGHT)
                .x_desc(p.x_label.as_str())
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .y_desc(p.y_label.as_str())
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 14))
                .draw()?;
            // bands and references under the data, then the rest in the given order
            let layer = |s: &Series| match s.style {
                Style::Band(_) => 0,
                Style::Reference | Style::VLines(_) => 1,
                _ => 2,
            };
            let mut order: Vec<&Series> = p.series.iter().collect();
            order.sort_by_key(|s| layer(s));
            for s in order {
                let pts: Vec<(f64, f64)> =
                    s.x.iter()
                        .zip(&s.y)
                        .filter(|(x, y)| {
                            x.is_finite() && y.is_finite() && (!p.log_x || **x > 0.0) && (!p.log_y || **y > 0.0)
                        })
                        .map(|(x, y)| (*x, *y))
                        .collect();
                match s.style {
                    Style::Line(_) | Style::Theory | Style::Reference | Style::Dashed(_) => {
                        let (c, dashed) = match s.style {
                            Style::Line(i) => (colour(i), false),
                            Style::Theory => (BLACK, false),
                            Style::Reference => (BLACK, true),
                            Style::Dashed(i) => (colour(i), true),
                            _ => unreachable!("matched above"),
                        };
                        for run in clip(&pts, bounds, (p.log_x, p.log_y)) {
                            if dashed {
                                chart.draw_series(DashedLineSeries::new(run, 8, 6, c.stroke_width(2)))?;
                            } else {
                                chart.draw_series(LineSeries::new(run, c.stroke_width(2)))?;
                            }
                        }
                    }
                    Style::Band(i) => {
                        let clamped: Vec<(f64, f64)> =
                            pts.iter().map(|&(x, y)| (x.clamp(x0, x1), y.clamp(y0, y1))).collect();
                        chart.draw_series(std::iter::once(Polygon::new(clamped, colour(i).mix(0.25).filled())))?;
                    }
                    Style::VLines(i) => {
                        for x in s.x.iter().filter(|x| (x0..=x1).contains(*x)) {
                            chart.draw_series(DashedLineSeries::new(
                                vec![(*x, y0), (*x, y1)],
                                3,
                                4,
                                colour(i).stroke_width(2),
                            ))?;
                        }
                    }
                    Style::Markers(i) => {
                        chart.draw_series(pts.iter().map(|&q| Circle::new(q, 5, colour(i).filled())))?;
                    }
                }
            }
        }};
    }
    match (p.log_x, p.log_y) {
        (true, true) => body!(b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?),
        (true, false) => body!(b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?),
        (false, true) => body!(b.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?),
        (false, false) => body!(b.build_cartesian_2d(x0..x1, y0..y1)?),
    }
    let entries: Vec<(String, Glyph)> =
        p.series.iter().filter(|s| !s.label.is_empty()).map(|s| (s.label.clone(), glyph(s.style))).collect();
    legend(&strip, &entries, 44)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_follow_one_rule() {
        assert_eq!(tick(-30000.0), "-30000");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(1e-5), "1.0e-5");
        assert_eq!(tick(2.5e6), "2.5e6");
        assert_eq!(tick(-1e-15), "0");
    }

    #[test]
    fn clipping_keeps_the_inside_and_cuts_at_the_edges() {
        let b = [0.0, 10.0, 0.0, 1.0];
        // a line rising through the top edge at x = 5
        let runs = clip(&[(0.0, 0.0), (10.0, 2.0)], b, (false, false));
        assert_eq!(runs.len(), 1);
        assert_eq!(runs[0], vec![(0.0, 0.0), (5.0, 1.0)]);
        // out and back in: two runs
        let runs = clip(&[(1.0, 0.5), (2.0, 3.0), (3.0, 0.5)], b, (false, false));
        assert_eq!(runs.len(), 2, "{runs:?}");
        // wholly outside: nothing
        assert!(clip(&[(1.0, 5.0), (2.0, 6.0)], b, (false, false)).is_empty());
        // a log axis clips in log space: 1 → 100 crosses 10 at the middle of the segment
        let runs = clip(&[(0.0, 1.0), (2.0, 100.0)], [0.0, 2.0, 0.5, 10.0], (false, true));
        assert!((runs[0][1].0 - 1.0).abs() < 1e-12 && (runs[0][1].1 - 10.0).abs() < 1e-9, "{runs:?}");
    }

    #[test]
    fn scenarios_keep_their_colour() {
        assert_eq!(scenario_colour("SR1", 7), scenario_colour("M1", 7));
        assert_ne!(scenario_colour("SR1", 7), scenario_colour("TR2", 7));
        assert_eq!(scenario_colour("custom", 7), 7);
    }
}
