//! `squall run`, `squall campaign run|merge` and `squall demo`: the flight simulation of
//! squall-sim driven from scenario files.

use super::campaign::{progress_bar, seed_range, write_json};
use crate::args::{DemoArgs, RunArgs};
use crate::error::{CliError, CliResult, fail};
use crate::output::StagedDir;
use crate::plot::{Panel, Series, Style, draw};
use squall::field::Vec3;
use squall_sim::campaign::{Campaign, Shard, ShardResult};
use squall_sim::scenario::{Scenario, load, parse};
use squall_sim::sim::{Row, RunResult, Summary};
use std::fmt::Write as _;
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

/// The approach and wind plots of a run, into `approach` and `wind`.
fn plot_run(approach: &Path, wind: &Path, name: &str, r: &RunResult) -> CliResult {
    let rows = &r.rows;
    let t = |r: &Row| r.t_s;
    let traj = panel(
        "trajectory vs glide slope",
        "distance from threshold (m)",
        "height (m)",
        vec![
            series(rows, "aircraft", 0, |r| r.along_m, |r| r.height_m),
            Series {
                style: Style::Theory,
                ..series(rows, "glide slope", 1, |r| r.along_m, |r| r.glide_slope_height_m)
            },
        ],
    );
    let speed = panel("airspeed", "t (s)", "m/s", vec![series(rows, "airspeed", 0, t, |r| r.airspeed_m_s)]);
    let alpha = panel(
        "angle of attack and pitch",
        "t (s)",
        "deg",
        vec![series(rows, "alpha", 0, t, |r| r.alpha_deg), series(rows, "theta", 1, t, |r| r.theta_deg)],
    );
    let thrust = panel("thrust", "t (s)", "kN", vec![series(rows, "total thrust", 0, t, |r| r.thrust_kn)]);
    draw(approach, &format!("{name}: approach"), &[traj, speed, alpha, thrust], 2)?;
    let wind_panel = panel(
        "wind at the c.g. (F_E)",
        "t (s)",
        "m/s",
        vec![
            series(rows, "north", 0, t, |r| r.wind_north_m_s),
            series(rows, "east", 1, t, |r| r.wind_east_m_s),
            series(rows, "down", 2, t, |r| r.wind_down_m_s),
        ],
    );
    let ff = panel("F-factor", "t (s)", "-", vec![series(rows, "F", 0, t, |r| r.f_factor)]);
    draw(wind, &format!("{name}: wind"), &[wind_panel, ff], 2)
}

/// `squall run`.
pub fn run(a: &RunArgs, seed: Option<u64>) -> CliResult {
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
        plot_run(&stage.path("approach.png")?, &stage.path("wind.png")?, &sc.name, &r)
    };
    write().map_err(|e| stage.named(e))?;
    stage.commit()?;
    println!("{}", one_line(&sc.name, seed, &r.summary));
    println!("wrote {}/history.csv, summary.json, approach.png, wind.png", a.out.display());
    Ok(())
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_else(|| "–".into())
}

/// The outcome as summary.json spells it (e.g. `go-around`).
fn outcome_name(s: &Summary) -> String {
    match serde_json::to_value(s.outcome) {
        Ok(serde_json::Value::String(v)) => v,
        _ => format!("{:?}", s.outcome),
    }
}

fn one_line(name: &str, seed: u64, s: &Summary) -> String {
    let td = s
        .touchdown
        .map(|t| format!(", touchdown {:.0} m past the threshold at {:.2} m/s", t.along_m, t.sink_rate_m_s))
        .unwrap_or_default();
    format!(
        "{name} (seed {seed}): {} after {:.1} s{td}; GS+ {} GS− {} V+ {} V− {} m/s; min airspeed {:.1} m/s, max α {:.1}°, max 1-km F {:.3}",
        outcome_name(s),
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
    ("turbulence-nt.toml", include_str!("../../../../scenarios/turbulence-nt.toml")),
    ("turbulence-m1.toml", include_str!("../../../../scenarios/turbulence-m1.toml")),
    ("turbulence-m2.toml", include_str!("../../../../scenarios/turbulence-m2.toml")),
    ("turbulence-m3.toml", include_str!("../../../../scenarios/turbulence-m3.toml")),
    ("turbulence-m4.toml", include_str!("../../../../scenarios/turbulence-m4.toml")),
    ("downburst-ns.toml", include_str!("../../../../scenarios/downburst-ns.toml")),
    ("downburst-sr1.toml", include_str!("../../../../scenarios/downburst-sr1.toml")),
    ("downburst-tr1.toml", include_str!("../../../../scenarios/downburst-tr1.toml")),
    ("downburst-sr2.toml", include_str!("../../../../scenarios/downburst-sr2.toml")),
    ("downburst-tr2.toml", include_str!("../../../../scenarios/downburst-tr2.toml")),
];

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 { (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() } else { 0.0 };
    (m, sd)
}

fn cell(v: &[f64], digits: usize) -> String {
    if v.is_empty() {
        return "–".into();
    }
    let (m, s) = mean_sd(v);
    format!("{m:.digits$} ± {s:.digits$}")
}

/// `squall demo`; the pilots are seeds `first` … `first + pilots − 1`.
pub fn demo(a: &DemoArgs, first: u64) -> CliResult {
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
    for (tag, title, r) in [("nt", nt_title.as_str(), &nt), ("m1", m1_title.as_str(), &m1)] {
        let (ap, wp) =
            (stage.path(&format!("full-task-{tag}-approach.png"))?, stage.path(&format!("full-task-{tag}-wind.png"))?);
        plot_run(&ap, &wp, title, r)?;
    }
    let dev = |rows: &[Row]| -> Vec<Row> { rows.iter().filter(|r| r.recovery == 0).copied().collect() };
    let panels = vec![
        panel(
            &format!("height above the glide slope (pilot {first}, up to a go-around)"),
            "distance from threshold (m)",
            "m",
            hist.iter()
                .enumerate()
                .map(|(i, (n, r))| series(&dev(&r.rows), n, i, |r| r.along_m, |r| r.height_m - r.glide_slope_height_m))
                .collect(),
        ),
        panel(
            &format!("airspeed (pilot {first})"),
            "distance from threshold (m)",
            "m/s",
            hist.iter()
                .enumerate()
                .map(|(i, (n, r))| series(&r.rows, n, i, |r| r.along_m, |r| r.airspeed_m_s))
                .collect(),
        ),
        panel(
            &format!("along-track wind (pilot {first}; negative = headwind)"),
            "distance from threshold (m)",
            "m/s",
            hist.iter()
                .enumerate()
                .map(|(i, (n, r))| series(&r.rows, n, i, |r| r.along_m, |r| r.wind_north_m_s))
                .collect(),
        ),
        panel(
            &format!("vertical wind (pilot {first}; positive = down)"),
            "distance from threshold (m)",
            "m/s",
            hist.iter()
                .enumerate()
                .map(|(i, (n, r))| series(&r.rows, n, i, |r| r.along_m, |r| r.wind_down_m_s))
                .collect(),
        ),
    ];
    draw(&stage.path("downburst-approaches.png")?, "zone 7 through the shears", &panels, 2)?;
    let coverage = box_coverage(&parsed[3], &nt.rows);
    let report =
        report(a, seeds, &rt, &rd, start.elapsed().as_secs_f64(), &coverage, &stage.path("downburst-fpdp.png")?);
    let rp = stage.path("report.md")?;
    std::fs::write(&rp, report).map_err(|e| werr(&rp, e))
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

fn ok_runs<'a>(r: &'a ShardResult, name: &str) -> Vec<&'a Summary> {
    r.runs.iter().filter(|x| x.scenario == name).filter_map(|x| x.result.as_ref().ok()).collect()
}

fn report(
    a: &DemoArgs,
    seeds: &[u64],
    rt: &ShardResult,
    rd: &ShardResult,
    secs: f64,
    coverage: &str,
    fpdp_png: &Path,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# squall demo: the study of Robinson & Reid (1990)\n");
    let _ = writeln!(
        s,
        "{} pilots (seeds {}–{}: each an individual drawn from published human-pilot ranges of delay, neuromuscular \
         lag, loop gains, remnant and go-around thresholds, `squall_sim::population`) flew every built-in scenario \
         ({} runs, {secs:.0} s on this machine). Scenario files are in `scenarios/`, raw results in \
         `downburst-results.json` and `turbulence-results.json`. Reproduce with `squall demo --out {}{}`.\n",
        a.pilots,
        seeds[0],
        seeds[seeds.len() - 1],
        rt.runs.len() + rd.runs.len(),
        a.out.display(),
        [
            (a.pilots != 6).then(|| format!(" --pilots {}", a.pilots)),
            (seeds[0] != 1).then(|| format!(" --seed {}", seeds[0]))
        ]
        .into_iter()
        .flatten()
        .collect::<String>()
    );
    let failed: Vec<&str> =
        rt.runs.iter().chain(&rd.runs).filter_map(|r| r.result.as_ref().err().map(|e| e.as_str())).collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "**{} runs failed:** {}\n", failed.len(), failed.join("; "));
    }
    let _ = writeln!(s, "## Flight-path deterioration parameters per wind shear (like Fig. 5)\n");
    let _ = writeln!(
        s,
        "Eqs. 19–22 with the typos fixed (docs/models.md §4.1), evaluated while the glide-slope height is ≥ 30 m and up \
         to the go-around, if any; mean ± SD over the pilots. SR/TR 1 and 2 are single and triple rings fitted to two \
         shear profiles (`scenarios/profiles/`), substitutes for the JAWS AB and CD sets, which are not public.\n"
    );
    let _ = writeln!(
        s,
        "GS+ and GS− are the mean of H/H_G/S while on or above, and below, the glide slope; V+ and V− the mean of V − V_A \
         while at or above, and below, V_A = 77 m/s (Eqs. 19–22). The windowed FPDPs stop at the go-around, so for the \
         shears that force one they describe the approach before it; the encounter columns follow the whole encounter, \
         the recovery's climb included.\n"
    );
    let _ = writeln!(
        s,
        "| shear | GS+ | GS− | V+ (m/s) | V− (m/s) | go-arounds | touchdown-zone landings | encounter: min airspeed (m/s) | \
         encounter: largest below G/S (m) | max α (°) | max 1-km F | Part 60 ΔV (kt) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    let shears = ["NS", "SR1", "TR1", "SR2", "TR2"];
    let mut bars: Vec<crate::plot::BarPanel> = ["GS+", "GS−", "V+ (m/s)", "V− (m/s)"]
        .iter()
        .map(|t| crate::plot::BarPanel {
            title: t.to_string(),
            y_label: if t.starts_with("GS") { "H/H_G/S".into() } else { "m/s".into() },
            categories: shears.iter().map(|x| x.to_string()).collect(),
            mean: Vec::new(),
            sd: Vec::new(),
            baseline: if t.starts_with("GS") { 1.0 } else { 0.0 },
        })
        .collect();
    for name in shears {
        let runs = ok_runs(rd, name);
        let col = |f: &dyn Fn(&Summary) -> Option<f64>| runs.iter().filter_map(|r| f(r)).collect::<Vec<f64>>();
        let ga = runs.iter().filter(|r| r.recovery_time_s.is_some()).count();
        let landed = runs.iter().filter(|r| r.touchdown.is_some_and(|t| t.in_touchdown_zone)).count();
        let fp = [col(&|r| r.gs_plus), col(&|r| r.gs_minus), col(&|r| r.v_plus_m_s), col(&|r| r.v_minus_m_s)];
        for (b, v) in bars.iter_mut().zip(&fp) {
            let (m, sd) = mean_sd(v);
            b.mean.push(m);
            b.sd.push(sd);
        }
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} | {ga}/{} | {landed}/{} | {} | {} | {} | {} | {} |",
            cell(&fp[0], 3),
            cell(&fp[1], 3),
            cell(&fp[2], 2),
            cell(&fp[3], 2),
            runs.len(),
            runs.len(),
            cell(&col(&|r| Some(r.min_airspeed_m_s)), 1),
            cell(&col(&|r| Some(r.encounter_max_below_glide_slope_m)), 1),
            cell(&col(&|r| Some(r.max_alpha_deg)), 1),
            cell(&col(&|r| Some(r.max_f_factor_1km)), 3),
            cell(&col(&|r| Some(r.part60_cues.airspeed_change_m_s / squall::units::KNOT_M_S)), 1),
        );
    }
    if let Err(e) = crate::plot::draw_bars(
        fpdp_png,
        "flight-path deterioration parameters per shear (mean ± SD over the pilots; like Fig. 5)",
        &bars,
        2,
    ) {
        let _ = writeln!(s, "\n(the FPDP chart could not be drawn: {})", e.0);
    }
    let _ = writeln!(s, "\n![FPDPs per shear](downburst-fpdp.png)\n");
    let _ = writeln!(s, "### Between-pilot variance (two-way ANOVA, pilots × shears SR1–TR2)\n");
    let _ = writeln!(
        s,
        "`squall stats anova` on the campaign's FPDPs: subjects are the pilots (one individual per seed, drawn from \
         published human-pilot ranges: `squall_sim::population`), treatments the four shears. P(x>F) below 5 % is \
         significant in the paper's bands. The spread columns give the SD over the pilots relative to the mean, averaged \
         over the shears, of the parameter and, for GS±, of its deterioration GS± − 1.\n"
    );
    let _ = writeln!(
        s,
        "| FPDP | subjects F | subjects P(x>F) % | shears F | shears P(x>F) % | spread (SD/mean) | spread of the deterioration GS± − 1 |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    type Fpdp = fn(&Summary) -> Option<f64>;
    let pick: [(&str, Fpdp, bool); 4] = [
        ("GS+", |r| r.gs_plus, true),
        ("GS−", |r| r.gs_minus, true),
        ("V+", |r| r.v_plus_m_s, false),
        ("V−", |r| r.v_minus_m_s, false),
    ];
    for (label, f, ratio) in pick {
        let obs: Vec<squall::stats::anova::Observation> = rd
            .runs
            .iter()
            .filter(|x| x.scenario != "NS")
            .filter_map(|x| {
                let v = f(x.result.as_ref().ok()?)?;
                Some(squall::stats::anova::Observation {
                    row: x.index,
                    subject: format!("pilot {}", x.seed),
                    treatment: x.scenario.clone(),
                    value: v,
                })
            })
            .collect();
        let spread = |g: &dyn Fn(f64) -> f64| {
            let per: Vec<f64> = shears[1..]
                .iter()
                .map(|n| {
                    let v: Vec<f64> = ok_runs(rd, n).iter().filter_map(|r| f(r)).map(g).collect();
                    let (m, sd) = mean_sd(&v);
                    sd / m.abs()
                })
                .collect();
            format!("{:.1} %", 100.0 * mean_sd(&per).0)
        };
        let dev = if ratio { spread(&|v: f64| (v - 1.0).abs()) } else { "–".into() };
        match squall::stats::anova::TwoWayAnova::from_observations(&obs) {
            Ok(t) => {
                let num = |v: Option<f64>, d: usize| v.map_or("–".to_string(), |x| format!("{x:.d$}"));
                let _ = writeln!(
                    s,
                    "| {label} | {} | {} | {} | {} | {} | {dev} |",
                    num(t.subject_effect.f_value, 2),
                    num(t.subject_effect.p_percent, 1),
                    num(t.treatment_effect.f_value, 2),
                    num(t.treatment_effect.p_percent, 1),
                    spread(&|v| v)
                );
            }
            Err(e) => {
                let _ = writeln!(s, "| {label} | (no table: {e}) | | | | | |");
            }
        }
    }
    let _ = writeln!(s, "\n![approaches](downburst-approaches.png)\n");
    let _ = writeln!(s, "## Means and standard deviations per turbulence model (full task)\n");
    let _ = writeln!(
        s,
        "Per run, the standard deviation of each channel over zone 7 (ILS approach) and over zones 1–6; the table gives \
         their mean ± SD over the pilots. NT is the no-turbulence baseline (mean wind only).\n"
    );
    let chans = [
        ("elevator_deg", "δe (°)"),
        ("aileron_deg", "δa (°)"),
        ("theta_deg", "θ (°)"),
        ("phi_deg", "φ (°)"),
        ("airspeed_m_s", "V (m/s)"),
        ("height_error_m", "height error (m)"),
        ("cross_track_error_m", "cross-track error (m)"),
        ("load_factor_g", "n_z (g)"),
    ];
    for (title, zones) in [("zone 7", 7..=7u8), ("zones 1–6", 1..=6u8)] {
        let _ = writeln!(s, "### SD per run, {title}\n");
        let _ = write!(s, "| model |");
        for (_, h) in chans {
            let _ = write!(s, " {h} |");
        }
        let _ = writeln!(s, "\n|---|{}", "---|".repeat(chans.len()));
        for name in ["NT", "M1", "M2", "M3", "M4"] {
            let runs = ok_runs(rt, name);
            let _ = write!(s, "| {name} |");
            for (c, _) in chans {
                let v: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| {
                        // time-weighted pooled SD over the zones in range
                        let (mut w, mut acc) = (0.0, 0.0);
                        for z in r.zones.iter().filter(|z| zones.contains(&z.zone)) {
                            if let Some(ch) = z.channels.iter().find(|x| x.channel == c) {
                                w += z.duration_s;
                                acc += z.duration_s * ch.sd * ch.sd;
                            }
                        }
                        (w > 0.0).then(|| (acc / w).sqrt())
                    })
                    .collect();
                let _ = write!(s, " {} |", cell(&v, 2));
            }
            let _ = writeln!(s);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "### Turbulence flown in zone 7 against the intended intensity\n");
    let _ = writeln!(
        s,
        "Per run, the SD of the frame gusts over zone 7 (body axes: u along the flight path into the mean wind, v to \
         the right, w down), and the mean over the zone of the ESDU 85020 σ at the aircraft's height; mean ± SD over the \
         pilots, and the ratio flown/intended of the means. The σ(t) patchiness (kurtosis 5, 60 s time constant) makes \
         single runs scatter: a zone-7 approach lasts about three patch time constants.\n"
    );
    let _ = writeln!(
        s,
        "| model | σ_u flown | σ_u intended | σ_v flown | σ_v intended | σ_w flown | σ_w intended | ratio u, v, w |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for name in ["M1", "M2", "M3", "M4"] {
        let runs = ok_runs(rt, name);
        let zone7 = |c: &str, sd: bool| -> Vec<f64> {
            runs.iter()
                .filter_map(|r| r.zones.iter().find(|z| z.zone == 7))
                .filter_map(|z| z.channels.iter().find(|x| x.channel == c).map(|x| if sd { x.sd } else { x.mean }))
                .collect()
        };
        let mut cells = Vec::new();
        let mut ratios = Vec::new();
        for c in ["u", "v", "w"] {
            let flown = zone7(&format!("gust_{c}_m_s"), true);
            let intended = zone7(&format!("intended_sigma_{c}_m_s"), false);
            ratios.push(format!("{:.2}", mean_sd(&flown).0 / mean_sd(&intended).0));
            cells.push(cell(&flown, 2));
            cells.push(cell(&intended, 2));
        }
        let _ = writeln!(s, "| {name} | {} | {} |", cells.join(" | "), ratios.join(", "));
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "{coverage}\n");
    let _ = writeln!(s, "| model | landed | touchdown past threshold (m) | sink rate (m/s) |\n|---|---|---|---|");
    for name in ["NT", "M1", "M2", "M3", "M4"] {
        let runs = ok_runs(rt, name);
        let td: Vec<_> = runs.iter().filter_map(|r| r.touchdown).collect();
        let _ = writeln!(
            s,
            "| {name} | {}/{} | {} | {} |",
            td.iter().filter(|t| t.in_touchdown_zone).count(),
            runs.len(),
            cell(&td.iter().map(|t| t.along_m).collect::<Vec<_>>(), 0),
            cell(&td.iter().map(|t| t.sink_rate_m_s).collect::<Vec<_>>(), 2)
        );
    }
    let _ = writeln!(s, "\n![full task NT](full-task-nt-approach.png)\n\n![full task M1](full-task-m1-approach.png)\n");
    let _ = writeln!(
        s,
        "## What this is and is not\n\nThe pilots are models (docs/aircraft-747.md §3), not the paper's six airline pilots, so \
         these numbers show the models' effect on a closed-loop 747 rather than reproduce Fig. 5's values, which are \
         only given graphically. The recovery is the windshear law of docs/aircraft-747.md §3.3 \
         triggered by its documented rule."
    );
    s
}
