//! `squall run`, `squall campaign run|merge` and `squall demo`: the flight simulation of
//! squall-sim driven from scenario files.

use super::campaign::{progress_bar, seed_range, write_json};
use super::report::demo::{self, DemoContext};
use super::report::study::FPDPS;
use super::report::{SHEARS, ending};
use crate::args::at_least_one_u64;
use crate::error::{CliError, CliResult, fail};
use crate::output::StagedDir;
use crate::plot::{BarPanel, Panel, Series, Style, draw, draw_bars};
use clap::Args;
use squall::field::Vec3;
use squall_sim::campaign::{Campaign, Shard};
use squall_sim::scenario::{Scenario, load, parse};
use squall_sim::sim::{Row, RunResult, Summary};
use std::path::{Path, PathBuf};

pub(super) fn werr(p: &Path, e: impl std::fmt::Display) -> CliError {
    CliError(format!("cannot write {}: {e}", p.display()))
}

/// Write the time history with units in the header.
fn write_history(path: &Path, rows: &[Row]) -> CliResult {
    let mut w = csv::Writer::from_path(path).map_err(|e| werr(path, e))?;
    for r in rows {
        w.serialize(r).map_err(|e| werr(path, e))?;
    }
    w.flush().map_err(|e| werr(path, e))
}

fn series(rows: &[Row], label: &str, style: usize, x: impl Fn(&Row) -> f64, y: impl Fn(&Row) -> f64) -> Series {
    Series {
        label: label.to_string(),
        x: rows.iter().map(&x).collect(),
        y: rows.iter().map(&y).collect(),
        style: Style::Line(style),
    }
}

fn panel(title: &str, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel { title: title.into(), x_label: x.into(), y_label: y.into(), series, log_x: false, log_y: false }
}

/// Palette index of the zone boundaries (grey), the downburst centre and the go-around.
const ZONE: usize = 7;
const CENTRE: usize = 6;
const GO_AROUND: usize = 1;
const DISTANCE: &str = "distance from the threshold (m)";
const TIME: &str = "time t (s)";

/// The downburst cells' centres, m along the runway from the threshold.
fn downburst_centres(sc: &Scenario) -> Vec<f64> {
    sc.atmosphere
        .downburst
        .iter()
        .filter_map(|d| match (d.centre_along_m, d.centre_north_m, d.centre_east_m) {
            (Some(a), _, _) => Some(a),
            (None, Some(n), Some(e)) => Some(sc.ils.along_cross_m(&Vec3::new(n, e, 0.0)).0),
            _ => None,
        })
        .collect()
}

/// Where the go-around began: (along-track position m, height m, time s).
type GoAround = (f64, f64, f64);

/// The along-track positions and times where the zone changes, and the go-around's
/// (along, height, time).
fn events(rows: &[Row]) -> (Vec<f64>, Vec<f64>, Option<GoAround>) {
    let (mut along, mut t) = (Vec::new(), Vec::new());
    for w in rows.windows(2).filter(|w| w[1].zone != w[0].zone) {
        along.push(w[1].along_m);
        t.push(w[1].t_s);
    }
    let ga = rows.iter().find(|r| r.recovery != 0).map(|r| (r.along_m, r.height_m, r.t_s));
    (along, t, ga)
}

fn vlines(label: &str, x: Vec<f64>, i: usize) -> Series {
    Series { label: label.into(), y: vec![0.0; x.len()], x, style: Style::VLines(i) }
}

/// The flight path (height against distance) with the glide slope dashed (clipped to the
/// flight), the zone boundaries, the downburst centres and the go-around.
fn flight_path(title: &str, runs: &[(&str, usize, &RunResult)], centres: &[f64]) -> Panel {
    let mut s: Vec<Series> = Vec::new();
    let mut gas = Vec::new();
    for (name, i, r) in runs {
        s.push(series(&r.rows, name, *i, |r| r.along_m, |r| r.height_m));
        if let (_, _, Some(g)) = events(&r.rows) {
            gas.push((g, *i));
        }
    }
    let first = runs[0].2;
    s.push(Series {
        style: Style::Reference,
        ..series(&first.rows, "glide slope", 0, |r| r.along_m, |r| r.glide_slope_height_m)
    });
    if runs.len() == 1 {
        let (za, _, _) = events(&first.rows);
        if !za.is_empty() {
            s.push(vlines("zone boundary", za, ZONE));
        }
    }
    if !centres.is_empty() {
        s.push(vlines("downburst centre", centres.to_vec(), CENTRE));
    }
    for (k, ((a, h, _), i)) in gas.iter().enumerate() {
        let i = if runs.len() == 1 { GO_AROUND } else { *i };
        let label = if k == 0 { "go-around" } else { "" };
        s.push(Series { label: label.into(), x: vec![*a], y: vec![*h], style: Style::Markers(i) });
    }
    panel(title, DISTANCE, "height above the runway H (m)", s)
}

/// The approach and wind plots of a run, into `approach` and `wind`.
fn plot_run(approach: &Path, wind: &Path, name: &str, sc: &Scenario, r: &RunResult) -> CliResult {
    let rows = &r.rows;
    let t = |r: &Row| r.t_s;
    let (_, zt, ga) = events(rows);
    let marks = |mut v: Vec<Series>| {
        if !zt.is_empty() {
            v.push(vlines("zone boundary", zt.clone(), ZONE));
        }
        if let Some((_, _, tg)) = ga {
            v.push(vlines("go-around", vec![tg], GO_AROUND));
        }
        v
    };
    let traj = flight_path("flight path", &[("aircraft", 0, r)], &downburst_centres(sc));
    let speed = panel("airspeed", TIME, "airspeed V (m/s)", marks(vec![series(rows, "V", 0, t, |r| r.airspeed_m_s)]));
    let alpha = panel(
        "angle of attack and pitch attitude",
        TIME,
        "angle (°)",
        marks(vec![series(rows, "α", 0, t, |r| r.alpha_deg), series(rows, "θ", 2, t, |r| r.theta_deg)]),
    );
    let thrust = panel("thrust", TIME, "total thrust (kN)", marks(vec![series(rows, "thrust", 0, t, |r| r.thrust_kn)]));
    draw(approach, &format!("{name}: approach"), &[traj, speed, alpha, thrust], 2)?;
    let wind_panel = panel(
        "wind at the c.g. (F_E)",
        TIME,
        "wind (m/s; vertical: down positive)",
        marks(vec![
            series(rows, "north", 0, t, |r| r.wind_north_m_s),
            series(rows, "east", 2, t, |r| r.wind_east_m_s),
            series(rows, "down", 3, t, |r| r.wind_down_m_s),
        ]),
    );
    let ff = panel("F-factor", TIME, "F-factor F (–)", marks(vec![series(rows, "F", 0, t, |r| r.f_factor)]));
    draw(wind, &format!("{name}: wind"), &[wind_panel, ff], 2)
}

/// `squall run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML; see scenarios/ for examples).
    pub scenario: std::path::PathBuf,
    /// Output directory (created): history.csv, summary.json, approach.png, wind.png.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Master seed; wins over the scenario file's `seed` (absent: the file's seed, which
    /// defaults to 1).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall run`.
pub fn run(a: &RunArgs, seed: Option<u64>) -> CliResult {
    crate::plot::set_format(a.format);
    let sc = load(&a.scenario)?;
    let seed = seed.unwrap_or(sc.seed);
    let base = a.scenario.parent().unwrap_or(Path::new(".")).to_path_buf();
    let stage = StagedDir::create(&a.out)?;
    let sim = sc.build(seed, &base).map_err(|e| CliError(format!("{}: {e}", a.scenario.display())))?;
    let r = sim.run().map_err(|e| CliError(format!("{}: {e}", a.scenario.display())))?;
    let write = || -> CliResult {
        write_history(&stage.path("history.csv")?, &r.rows)?;
        let sp = stage.path("summary.json")?;
        let json = serde_json::to_string_pretty(&r.summary).map_err(|e| werr(&sp, e))?;
        std::fs::write(&sp, json).map_err(|e| werr(&sp, e))?;
        plot_run(&stage.path("approach.png")?, &stage.path("wind.png")?, &sc.name, &sc, &r)
    };
    write().map_err(|e| stage.named(e))?;
    stage.commit()?;
    println!("{}", one_line(&sc.name, seed, &r.summary));
    println!(
        "wrote {}/history.csv, summary.json, {}, {}",
        a.out.display(),
        a.format.names("approach"),
        a.format.names("wind")
    );
    Ok(())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| super::report::table::num(x, digits)).unwrap_or_else(|| "–".into())
}

fn one_line(name: &str, seed: u64, s: &Summary) -> String {
    if let Some(ev) = &s.takeoff {
        // the flight-path deterioration parameters are the approach's; a takeoff's figures
        return format!(
            "{name} (seed {seed}): {} after {:.1} s; rotation at {} s, liftoff at {} s, V_LOF {} m/s; {}; max α {:.1}°, max 1-km F {:.3}",
            ending(s),
            s.duration_s,
            opt(ev.rotation_s, 1),
            opt(ev.liftoff_s, 1),
            opt(ev.liftoff_airspeed_m_s, 1),
            if ev.survived { "survived" } else { "not survived" },
            ev.max_alpha_deg,
            s.max_f_factor_1km
        );
    }
    format!(
        "{name} (seed {seed}): {} after {:.1} s; GS+ {} GS− {} V+ {} V− {} m/s; min airspeed {:.1} m/s, max α {:.1}°, max 1-km F {:.3}",
        ending(s),
        s.duration_s,
        opt(s.gs_plus, 3),
        opt(s.gs_minus, 3),
        opt(s.v_plus_m_s, 2),
        opt(s.v_minus_m_s, 2),
        s.min_airspeed_m_s,
        s.max_alpha_deg,
        s.max_f_factor_1km
    )
}

/// The built-in scenarios (the files in scenarios/, compiled in).
pub const BUILT_IN: [(&str, &str); 10] = [
    ("turbulence-nt.toml", include_str!("../../scenarios/turbulence-nt.toml")),
    ("turbulence-m1.toml", include_str!("../../scenarios/turbulence-m1.toml")),
    ("turbulence-m2.toml", include_str!("../../scenarios/turbulence-m2.toml")),
    ("turbulence-m3.toml", include_str!("../../scenarios/turbulence-m3.toml")),
    ("turbulence-m4.toml", include_str!("../../scenarios/turbulence-m4.toml")),
    ("downburst-ns.toml", include_str!("../../scenarios/downburst-ns.toml")),
    ("downburst-sr1.toml", include_str!("../../scenarios/downburst-sr1.toml")),
    ("downburst-tr1.toml", include_str!("../../scenarios/downburst-tr1.toml")),
    ("downburst-sr2.toml", include_str!("../../scenarios/downburst-sr2.toml")),
    ("downburst-tr2.toml", include_str!("../../scenarios/downburst-tr2.toml")),
];

/// `squall demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output directory (created): report.md, plots, campaign results, the scenarios used.
    #[arg(long, default_value = "squall-demo")]
    pub out: std::path::PathBuf,
    /// Pilots (seeds) per scenario, 1–50.
    #[arg(long, default_value_t = 6, allow_negative_numbers = true, value_parser = at_least_one_u64)]
    pub pilots: u64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// First pilot's seed: the pilots are seeds N … N + pilots − 1 (the built-in scenarios'
    /// own `seed` keys are not used) [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall demo`; the pilots are seeds `first` … `first + pilots − 1`.
pub fn demo(a: &DemoArgs, first: u64) -> CliResult {
    crate::plot::set_format(a.format);
    if !(1..=50).contains(&a.pilots) {
        return fail(format!("--pilots must be within [1, 50], got {}", a.pilots));
    }
    let seeds = seed_range(first, a.pilots, "--seed", "--pilots")?;
    squall_sim::campaign::worker_threads(a.threads)?;
    let start = std::time::Instant::now();
    let stage = StagedDir::create(&a.out)?;
    demo_into(a, &seeds, &stage, start).map_err(|e| stage.named(e))?;
    stage.commit()?;
    println!(
        "squall demo: {} runs in {:.1} s; wrote {}",
        10 * a.pilots,
        start.elapsed().as_secs_f64(),
        a.out.join("report.md").display()
    );
    Ok(())
}

/// The demo's work, its outputs written into `stage`.
fn demo_into(a: &DemoArgs, seeds: &[u64], stage: &StagedDir, start: std::time::Instant) -> CliResult {
    let first = seeds[0];
    let mut parsed: Vec<Scenario> = Vec::new();
    for (name, text) in BUILT_IN {
        let p = stage.path(&format!("scenarios/{name}"))?;
        std::fs::write(&p, text).map_err(|e| werr(&p, e))?;
        parsed.push(parse(text, &format!("built-in {name}"))?);
    }
    let make = |name: &str, range: std::ops::Range<usize>| Campaign {
        name: name.to_string(),
        scenarios: parsed[range].iter().map(|s| (s.clone(), PathBuf::from("."))).collect(),
        seeds: seeds.to_vec(),
    };
    let turb = make("robinson-reid-1990-turbulence", 0..5);
    let down = make("robinson-reid-1990-downburst", 5..10);
    let total = (turb.len() + down.len()) as u64;
    let bar = progress_bar(total, "paper's study");
    let rt = turb.run_shard(Shard::ALL, a.threads, &|| bar.inc(1))?;
    let rd = down.run_shard(Shard::ALL, a.threads, &|| bar.inc(1))?;
    bar.finish_and_clear();
    write_json(&stage.path("turbulence-results.json")?, &rt)?;
    write_json(&stage.path("downburst-results.json")?, &rd)?;
    // one representative history per downburst scenario (the first pilot) for the plots
    let mut hist: Vec<(String, RunResult)> = Vec::new();
    for s in &parsed[5..10] {
        let r =
            s.build(first, Path::new(".")).and_then(|x| x.run()).map_err(|e| CliError(format!("{}: {e}", s.name)))?;
        hist.push((s.name.clone(), r));
    }
    let nt = parsed[0].build(first, Path::new(".")).and_then(|x| x.run()).map_err(|e| CliError(format!("NT: {e}")))?;
    let m1 = parsed[1].build(first, Path::new(".")).and_then(|x| x.run()).map_err(|e| CliError(format!("M1: {e}")))?;
    let (nt_title, m1_title) = (format!("NT full task, pilot {first}"), format!("M1 full task, pilot {first}"));
    for (tag, title, sc, r) in [("nt", nt_title.as_str(), &parsed[0], &nt), ("m1", m1_title.as_str(), &parsed[1], &m1)]
    {
        let (ap, wp) =
            (stage.path(&format!("full-task-{tag}-approach.png"))?, stage.path(&format!("full-task-{tag}-wind.png"))?);
        plot_run(&ap, &wp, title, sc, r)?;
    }
    let dev = |rows: &[Row]| -> Vec<Row> { rows.iter().filter(|r| r.recovery == 0).copied().collect() };
    let colour = |n: &str, i: usize| crate::plot::scenario_colour(n, i);
    let along = |title: &str, y: &str, f: fn(&Row) -> f64| {
        panel(
            &format!("{title} (pilot {first})"),
            DISTANCE,
            y,
            hist.iter().enumerate().map(|(i, (n, r))| series(&r.rows, n, colour(n, i), |r| r.along_m, f)).collect(),
        )
    };
    let runs: Vec<(&str, usize, &RunResult)> =
        hist.iter().enumerate().map(|(i, (n, r))| (n.as_str(), colour(n, i), r)).collect();
    let centres: Vec<f64> = {
        let mut c: Vec<f64> = parsed[5..10].iter().flat_map(downburst_centres).collect();
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    };
    let panels = vec![
        flight_path(&format!("flight path (pilot {first})"), &runs, &centres),
        panel(
            &format!("height above the glide slope (pilot {first}, up to a go-around)"),
            DISTANCE,
            "H − H_G/S (m)",
            hist.iter()
                .enumerate()
                .map(|(i, (n, r))| {
                    series(&dev(&r.rows), n, colour(n, i), |r| r.along_m, |r| r.height_m - r.glide_slope_height_m)
                })
                .collect(),
        ),
        along("airspeed", "airspeed V (m/s)", |r| r.airspeed_m_s),
        along("F-factor", "F-factor F (–)", |r| r.f_factor),
        along("along-track wind", "along-track wind (m/s; negative = headwind)", |r| r.wind_north_m_s),
        along("vertical wind", "vertical wind w (m/s; down positive)", |r| r.wind_down_m_s),
    ];
    draw(&stage.path("downburst-approaches.png")?, "zone 7 through the shears", &panels, 2)?;
    let coverage = box_coverage(&parsed[3], &nt.rows);
    let extra =
        [(a.pilots != 6).then(|| format!(" --pilots {}", a.pilots)), (first != 1).then(|| format!(" --seed {first}"))];
    let ctx = DemoContext {
        seeds,
        reproduce: format!("--out {}{}", a.out.display(), extra.into_iter().flatten().collect::<String>()),
        seconds: start.elapsed().as_secs_f64(),
        coverage: &coverage,
        ext: a.format.embedded(),
    };
    let (report, bars) = demo::report(&ctx, &rt, &rd);
    let panels: Vec<BarPanel> = FPDPS
        .iter()
        .zip(bars)
        .map(|((t, _), v)| BarPanel {
            title: t.to_string(),
            y_label: if t.starts_with("GS") { "H/H_G/S (1 = on the glide slope)".into() } else { t.to_string() },
            categories: SHEARS.iter().map(|x| x.to_string()).collect(),
            mean: v.iter().map(|x| x.0).collect(),
            sd: v.iter().map(|x| x.1).collect(),
            baseline: if t.starts_with("GS") { 1.0 } else { 0.0 },
        })
        .collect();
    draw_bars(
        &stage.path("downburst-fpdp.png")?,
        "flight-path deterioration parameters per shear (mean ± SD over the pilots; like Fig. 5)",
        &panels,
        2,
    )?;
    let dir = stage.path("report.md")?.parent().map(Path::to_path_buf).unwrap_or_default();
    for t in &report.tables {
        t.write_csv(&dir)?;
    }
    let rp = stage.path("report.md")?;
    std::fs::write(&rp, report.md).map_err(|e| werr(&rp, e))
}

/// How the M3/M4 box of `scenario` covers the flight of `rows` (the same task flown in
/// calm air): the box's extent against the flight's, and how often the flight crosses the
/// box's period across and vertically.
fn box_coverage(scenario: &Scenario, rows: &[Row]) -> String {
    let Some(t) = &scenario.atmosphere.turbulence else {
        return String::new();
    };
    let extent = [0, 1, 2].map(|a| t.box_points[a] as f64 * t.box_spacing_m[a]);
    // the path relative to the air mass: position minus the integrated (mean) wind, as the
    // box's offset integrates it (rows of the calm-air run carry the mean wind only)
    let mut drift = Vec3::zeros();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (k, r) in rows.iter().enumerate() {
        if k > 0 {
            let q = &rows[k - 1];
            let w = |r: &Row| Vec3::new(r.wind_north_m_s, r.wind_east_m_s, r.wind_down_m_s);
            drift += (w(r) + w(q)) * 0.5 * (r.t_s - q.t_s);
        }
        let p = [r.north_m - drift.x, r.east_m - drift.y, r.height_m];
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let span = [0, 1, 2].map(|a| hi[a] - lo[a]);
    let carried = scenario.atmosphere.mean_wind.is_some();
    format!(
        "How the M3/M4 box covers the flight: the box is {:.0} m × {:.0} m × {:.0} m (north × east × down, {}×{}×{} \
         points at {} m) and periodic, {}; relative to {} the full task spans {:.0} m north, {:.0} m east and {:.0} m \
         in height, so the aircraft wraps through the box {:.1} times along, {:.1} times across and {:.1} times \
         vertically. Across and vertically it therefore meets the same eddies again (a period of {:.0} m, about {:.1} L \
         for L = {:.0} m).",
        extent[0],
        extent[1],
        extent[2],
        t.box_points[0],
        t.box_points[1],
        t.box_points[2],
        t.box_spacing_m[0],
        if carried {
            "carried by the mean wind at the aircraft's height (frozen in the air: the aircraft crosses it at its \
             airspeed)"
        } else {
            "fixed to the ground (no mean wind)"
        },
        if carried { "the air mass" } else { "the ground" },
        span[0],
        span[1],
        span[2],
        span[0] / extent[0],
        span[1] / extent[1],
        span[2] / extent[2],
        extent[1].min(extent[2]),
        extent[1].min(extent[2]) / t.length_scale_m,
        t.length_scale_m
    )
}
