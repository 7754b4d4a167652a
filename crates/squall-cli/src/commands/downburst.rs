//! `squall downburst sample|section|fit`.

use crate::error::{CliError, CliResult, fail};
use crate::output::Output;
use crate::plot;
use clap::{Args, Subcommand, ValueEnum};
use squall::downburst::fit::{
    FitOptions, OutflowTarget, ProfilePoint, RingFitModel, fit_rings_with, glide_path_profile,
};
use squall::downburst::grid::read_numeric_csv;
use squall::downburst::hazard::along_path;
use squall::downburst::{CellTable, CoreModel, DownburstCell, OsegueraBowles, Vicroy, VortexRing, triple_ring};
use squall::{Vec3, WindField};
use std::io::Write;

/// `squall downburst …`.
#[derive(Debug, Subcommand)]
pub enum DownburstCommand {
    /// Evaluate a model at the points of a CSV (x_m,y_m,z_m,t_s; NED, z negative above
    /// ground) and write the wind and its nine gradient components.
    Sample(DownburstSampleArgs),
    /// Draw a vertical cross-section through the cell centre with a glide slope.
    Section(DownburstSectionArgs),
    /// Fit single- or triple-ring parameters to a glide-path wind profile.
    Fit(DownburstFitArgs),
}

/// Which downburst model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DownburstModelArg {
    /// One vortex ring and its ground image.
    Ring,
    /// Eq. 18's triple ring and images.
    TripleRing,
    /// Oseguera & Bowles (NASA TM-100632).
    OsegueraBowles,
    /// Vicroy (NASA TM-104053).
    Vicroy,
}

/// Core model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CoreArg {
    /// Rankine (solid body inside r_c).
    Rankine,
    /// Lamb–Oseen.
    LambOseen,
    /// Scully.
    Scully,
    /// No core (singular on the filament; zero there).
    None,
}

/// The parameters of a downburst model (SI, the library's names).
#[derive(Debug, Args, Clone)]
pub struct DownburstModelArgs {
    /// Model.
    #[arg(long, value_enum)]
    pub model: DownburstModelArg,
    /// Ring radius R (ring), reference radius r0 (triple ring), radius R (Oseguera–Bowles)
    /// or peak-outflow radius r_p (Vicroy), m.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub radius_m: f64,
    /// Ring height above ground, m (ring models only) [default: 500].
    #[arg(long, allow_negative_numbers = true)]
    pub height_m: Option<f64>,
    /// Circulation, m²/s; positive is a downburst (ring models only; Γ_ref for the triple
    /// ring) [default: 28000].
    #[arg(long, allow_negative_numbers = true)]
    pub circulation_m2_s: Option<f64>,
    /// Core radius, m (ring models only; of r0 for the triple ring, scaled with each ring)
    /// [default: 100].
    #[arg(long, allow_negative_numbers = true)]
    pub core_radius_m: Option<f64>,
    /// Core model (ring models only) [default: rankine].
    #[arg(long, value_enum)]
    pub core: Option<CoreArg>,
    /// Height of the maximum outflow z_m, m (Oseguera–Bowles and Vicroy only) [default: 75].
    #[arg(long, allow_negative_numbers = true)]
    pub outflow_height_m: Option<f64>,
    /// Maximum outflow, m/s (Oseguera–Bowles and Vicroy only) [default: 11].
    #[arg(long, allow_negative_numbers = true)]
    pub max_outflow_m_s: Option<f64>,
    /// Cell centre, north, m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub x_m: f64,
    /// Cell centre, east, m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub y_m: f64,
    /// Sample through a look-up table (ring models with a smooth or Rankine core) instead
    /// of the exact closed form.
    #[arg(long)]
    pub table: bool,
}

/// `squall downburst sample`.
#[derive(Debug, Args)]
pub struct DownburstSampleArgs {
    /// Model parameters.
    #[command(flatten)]
    pub model: DownburstModelArgs,
    /// Input CSV with columns x_m,y_m,z_m,t_s.
    #[arg(long)]
    pub points: std::path::PathBuf,
    /// Output CSV.
    #[arg(long)]
    pub out: std::path::PathBuf,
}

/// `squall downburst section`.
#[derive(Debug, Args)]
pub struct DownburstSectionArgs {
    /// Model parameters.
    #[command(flatten)]
    pub model: DownburstModelArgs,
    /// Half-width of the section either side of the centre, m.
    #[arg(long, default_value_t = 4000.0, allow_negative_numbers = true)]
    pub half_width_m: f64,
    /// Top of the section, m above ground.
    #[arg(long, default_value_t = 1500.0, allow_negative_numbers = true)]
    pub top_m: f64,
    /// Glide-slope angle, degrees (0 to omit).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub glide_slope_deg: f64,
    /// Where the glide slope meets the ground, m north of the centre (the aircraft flies
    /// north toward it).
    #[arg(long, default_value_t = 3000.0, allow_negative_numbers = true)]
    pub touchdown_x_m: f64,
    /// Plot file (.png or .svg).
    #[arg(long)]
    pub plot: std::path::PathBuf,
    /// Ground speed for the hazard summary along the glide slope (F-factor, Part 60 cues),
    /// m/s.
    #[arg(long, default_value_t = 77.0, allow_negative_numbers = true)]
    pub approach_speed_m_s: f64,
    /// Also write the winds along the glide slope as CSV (distance, height, along-track
    /// and vertical wind), the input format of `squall downburst fit`.
    #[arg(long)]
    pub profile_out: Option<std::path::PathBuf>,
}

/// `squall downburst fit`.
#[derive(Debug, Args)]
pub struct DownburstFitArgs {
    /// Profile CSV: x_m (along track, north), z_m (height above ground, positive up),
    /// wx_m_s (along-track wind), wz_up_m_s (vertical wind, positive up).
    #[arg(long)]
    pub profile: std::path::PathBuf,
    /// Ring model to fit.
    #[arg(long, value_enum)]
    pub model: DownburstModelArg,
    /// Core model of the fitted rings.
    #[arg(long, value_enum, default_value_t = CoreArg::LambOseen)]
    pub core: CoreArg,
    /// Near-ground outflow target: the peak horizontal outflow, m/s, at
    /// --near-ground-height-m (e.g. the source microburst's maximum outflow).
    #[arg(long, allow_negative_numbers = true, requires = "near_ground_height_m")]
    pub near_ground_outflow_m_s: Option<f64>,
    /// Height of the near-ground outflow target, m above ground.
    #[arg(long, allow_negative_numbers = true, requires = "near_ground_outflow_m_s")]
    pub near_ground_height_m: Option<f64>,
    /// Physical bound on the fitted field's highest speed (at the ring cores), m/s: the fit
    /// is penalised above it and a fit still above it is rejected.
    #[arg(long, default_value_t = squall::downburst::fit::DEFAULT_MAX_SPEED_M_S, allow_negative_numbers = true)]
    pub max_speed_m_s: f64,
    /// Fit the glide path alone (core radius 0.1 min(R, h), no speed bound): the old fit,
    /// for comparison; the peaks are still reported.
    #[arg(long, conflicts_with_all = ["near_ground_outflow_m_s", "near_ground_height_m"])]
    pub glide_path_only: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(c: &DownburstCommand) -> CliResult {
    match c {
        DownburstCommand::Sample(a) => sample(a),
        DownburstCommand::Section(a) => section(a),
        DownburstCommand::Fit(a) => fit(a),
    }
}

fn core(c: CoreArg) -> CoreModel {
    match c {
        CoreArg::Rankine => CoreModel::Rankine,
        CoreArg::LambOseen => CoreModel::LambOseen,
        CoreArg::Scully => CoreModel::Scully,
        CoreArg::None => CoreModel::None,
    }
}

/// Library parameter names → CLI option names in error messages.
fn named(e: squall::Error) -> CliError {
    let mut m = e.to_string();
    // Longer names first, so that "radius_m" does not match inside "core_radius_m".
    for (lib, opt) in [
        ("core_radius_m", "--core-radius-m"),
        ("peak_radius_m", "--radius-m"),
        ("outflow_height_m", "--outflow-height-m"),
        ("max_outflow_m_s", "--max-outflow-m-s"),
        ("circulation_m2_s", "--circulation-m2-s"),
        ("radius_m", "--radius-m"),
        ("height_m", "--height-m"),
        ("centre x_m", "--x-m"),
        ("centre y_m", "--y-m"),
    ] {
        if let Some(i) = m.find(lib) {
            // replace only a whole word (not preceded by a letter, '_' or '-')
            let before = m[..i].chars().last();
            if !matches!(before, Some(c) if c.is_alphanumeric() || c == '_' || c == '-') {
                m = format!("{}{}{}", &m[..i], opt, &m[i + lib.len()..]);
            }
        }
    }
    CliError(m)
}

/// Refuse the options of the other family of models (ring options on Oseguera–Bowles or
/// Vicroy, outflow options on a ring), naming them.
fn check_applicable(a: &DownburstModelArgs) -> CliResult {
    let ring = matches!(a.model, DownburstModelArg::Ring | DownburstModelArg::TripleRing);
    let (model, family) = match a.model {
        DownburstModelArg::Ring => ("ring", "Oseguera–Bowles and Vicroy"),
        DownburstModelArg::TripleRing => ("triple-ring", "Oseguera–Bowles and Vicroy"),
        DownburstModelArg::OsegueraBowles => ("oseguera-bowles", "the ring models"),
        DownburstModelArg::Vicroy => ("vicroy", "the ring models"),
    };
    let given: Vec<&str> = if ring {
        [(a.outflow_height_m.is_some(), "--outflow-height-m"), (a.max_outflow_m_s.is_some(), "--max-outflow-m-s")]
            .iter()
            .filter_map(|(g, n)| g.then_some(*n))
            .collect()
    } else {
        [
            (a.height_m.is_some(), "--height-m"),
            (a.circulation_m2_s.is_some(), "--circulation-m2-s"),
            (a.core_radius_m.is_some(), "--core-radius-m"),
            (a.core.is_some(), "--core"),
            (a.table, "--table"),
        ]
        .iter()
        .filter_map(|(g, n)| g.then_some(*n))
        .collect()
    };
    if given.is_empty() {
        return Ok(());
    }
    fail(format!(
        "{} {} to {family} only, not --model {model}",
        given.join(", "),
        if given.len() == 1 { "applies" } else { "apply" }
    ))
}

fn build(a: &DownburstModelArgs) -> CliResult<Box<dyn WindField>> {
    check_applicable(a)?;
    let centre = [a.x_m, a.y_m];
    let height_m = a.height_m.unwrap_or(500.0);
    let circulation_m2_s = a.circulation_m2_s.unwrap_or(28_000.0);
    let core_radius_m = a.core_radius_m.unwrap_or(100.0);
    let core_arg = a.core.unwrap_or(CoreArg::Rankine);
    let outflow_height_m = a.outflow_height_m.unwrap_or(75.0);
    let max_outflow_m_s = a.max_outflow_m_s.unwrap_or(11.0);
    if a.table && core_arg == CoreArg::None {
        return fail(
            "--table needs a core model: --core none is a bare filament, singular on the ring (use --core rankine, lamb-oseen or scully, or drop --table)",
        );
    }
    let ring_cell = |rings: Vec<VortexRing>| -> CliResult<Box<dyn WindField>> {
        let cell = DownburstCell::new(rings, centre).map_err(named)?;
        if a.table {
            let t = CellTable::build_default(&cell).map_err(named)?;
            eprintln!(
                "look-up table {:?} nodes, interpolation error ≤ {:.3e} m/s (peak {:.2} m/s)",
                t.shape(),
                t.error_bound_m_s(),
                t.peak_speed_m_s()
            );
            Ok(Box::new(t))
        } else {
            Ok(Box::new(cell))
        }
    };
    match a.model {
        DownburstModelArg::Ring => {
            let r = VortexRing::new(a.radius_m, height_m, circulation_m2_s, core(core_arg), core_radius_m)
                .map_err(named)?;
            ring_cell(vec![r])
        }
        DownburstModelArg::TripleRing => {
            // each ring is checked in the user's terms: its radius and core are fractions f of
            // --radius-m and --core-radius-m, so f·c < min(f·R, h) for every f is c < min(R, h/f_max)
            let f_max = squall::downburst::triple_ring_strengths()[0].0;
            let limit = a.radius_m.min(height_m / f_max);
            if core_arg != CoreArg::None && core_radius_m.is_finite() && limit.is_finite() && core_radius_m >= limit {
                return fail(format!(
                    "--core-radius-m must be smaller than {} m for this triple ring (--radius-m {} and --height-m {}: \
                     each ring's core, f × --core-radius-m for f = 0.75, 0.5, 0.25, must be smaller than its radius \
                     f × --radius-m and its height), got {core_radius_m}",
                    squall::error::compact(limit),
                    a.radius_m,
                    height_m
                ));
            }
            for (f, g) in squall::downburst::triple_ring_strengths() {
                VortexRing::new(f * a.radius_m, height_m, g * circulation_m2_s, core(core_arg), f * core_radius_m)
                    .map_err(|e| {
                        CliError(format!(
                            "the triple ring's {f}·r0 ring (radius {} m and core radius {} m: {f} × --radius-m {} and {f} × --core-radius-m {}) is invalid: {}",
                            f * a.radius_m,
                            f * core_radius_m,
                            a.radius_m,
                            core_radius_m,
                            e.to_string().replace("core_radius_m", "core radius").replace("radius_m", "radius")
                        ))
                    })?;
            }
            ring_cell(
                triple_ring(a.radius_m, height_m, circulation_m2_s, core(core_arg), core_radius_m).map_err(named)?,
            )
        }
        DownburstModelArg::OsegueraBowles => {
            Ok(Box::new(OsegueraBowles::new(a.radius_m, outflow_height_m, max_outflow_m_s, centre).map_err(named)?))
        }
        DownburstModelArg::Vicroy => {
            Ok(Box::new(Vicroy::new(a.radius_m, outflow_height_m, max_outflow_m_s, centre).map_err(named)?))
        }
    }
}

const GRAD: [&str; 9] = [
    "dwx_dx_per_s",
    "dwx_dy_per_s",
    "dwx_dz_per_s",
    "dwy_dx_per_s",
    "dwy_dy_per_s",
    "dwy_dz_per_s",
    "dwz_dx_per_s",
    "dwz_dy_per_s",
    "dwz_dz_per_s",
];

fn sample(a: &DownburstSampleArgs) -> CliResult {
    let field = build(&a.model)?;
    let rows = read_numeric_csv(&a.points, &["x_m", "y_m", "z_m", "t_s"]).map_err(|e| CliError(e.to_string()))?;
    let out = Output::reserve(&a.out)?;
    let mut w = out.writer()?;
    let werr = |e: std::io::Error| CliError(format!("cannot write {}: {e}", a.out.display()));
    writeln!(w, "x_m,y_m,z_m,t_s,wx_m_s,wy_m_s,wz_m_s,{}", GRAD.join(",")).map_err(werr)?;
    let n = rows.len();
    if let Some((line, v)) = rows.iter().find(|(_, v)| v[2] > 0.0) {
        return fail(format!(
            "{} at line {line}: z_m = {} is below ground (NED: z is down, negative above ground, 0 on it); nothing was written",
            a.points.display(),
            v[2]
        ));
    }
    for (line, v) in &rows {
        let s = field.sample(Vec3::new(v[0], v[1], v[2]), v[3]);
        let g = &s.gradient_ned_per_s;
        if s.wind_ned_m_s.iter().chain(g.iter()).any(|x| !x.is_finite()) {
            return fail(format!(
                "{} at line {line}: the model gives a non-finite wind or gradient at ({}, {}, {}) m, t = {} s; \
                 nothing was written",
                a.points.display(),
                v[0],
                v[1],
                v[2],
                v[3]
            ));
        }
        let grads: Vec<String> =
            (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| g[(i, j)].to_string()).collect();
        writeln!(
            w,
            "{},{},{},{},{},{},{},{}",
            v[0],
            v[1],
            v[2],
            v[3],
            s.wind_ned_m_s.x,
            s.wind_ned_m_s.y,
            s.wind_ned_m_s.z,
            grads.join(",")
        )
        .map_err(werr)?;
    }
    w.flush().map_err(werr)?;
    drop(w);
    out.commit()?;
    eprintln!("wrote {n} samples to {}", a.out.display());
    Ok(())
}

/// Most samples of the hazard summary along the glide slope (every 0.05 s).
const MAX_PATH_SAMPLES: f64 = 2e6;
/// Hazard summary time step, s.
const PATH_STEP_S: f64 = 0.05;
/// Profile spacing of --profile-out, m.
const PROFILE_STEP_M: f64 = 25.0;

fn section(a: &DownburstSectionArgs) -> CliResult {
    for (name, v, hi) in [("--half-width-m", a.half_width_m, 1e6), ("--top-m", a.top_m, 1e5)] {
        if !(v.is_finite() && (10.0..=hi).contains(&v)) {
            return fail(format!("{name} must be within [10, {hi:e}] m, got {v}"));
        }
    }
    if !(a.glide_slope_deg.is_finite() && (0.0..=20.0).contains(&a.glide_slope_deg)) {
        return fail(format!("--glide-slope-deg must be within [0, 20] degrees, got {}", a.glide_slope_deg));
    }
    let (xc, yc) = (a.model.x_m, a.model.y_m);
    let (left, right) = (xc - a.half_width_m, xc + a.half_width_m);
    let gs = a.glide_slope_deg.to_radians();
    // Every option before the work: the glide slope must touch down within the section
    // (from the left edge, so the path is above ground and as long as the section at most).
    if gs > 0.0 {
        if !(a.touchdown_x_m.is_finite() && a.touchdown_x_m > left && a.touchdown_x_m <= right) {
            return fail(format!(
                "--touchdown-x-m must be within the section, ({left}, {right}] m (--x-m ± --half-width-m), got {}",
                a.touchdown_x_m
            ));
        }
        if !(a.approach_speed_m_s.is_finite() && a.approach_speed_m_s > 1.0 && a.approach_speed_m_s <= 1000.0) {
            return fail(format!(
                "--approach-speed-m-s must be a finite speed within (1, 1000] m/s, got {}",
                a.approach_speed_m_s
            ));
        }
    } else if a.profile_out.is_some() {
        return fail("--profile-out needs a glide slope (--glide-slope-deg > 0)");
    }
    let start = (a.touchdown_x_m - a.top_m / gs.tan()).max(left);
    let path_m = (a.touchdown_x_m - start) / gs.cos();
    let samples = path_m / (a.approach_speed_m_s * PATH_STEP_S);
    if gs > 0.0 && samples > MAX_PATH_SAMPLES {
        return fail(format!(
            "the glide path of {path_m:.0} m at --approach-speed-m-s {} needs {samples:.3e} samples of {PATH_STEP_S} s; \
             at most {MAX_PATH_SAMPLES:e} are allowed (raise --glide-slope-deg or --approach-speed-m-s, or narrow \
             --half-width-m)",
            a.approach_speed_m_s
        ));
    }
    plot::check_extension(&a.plot)?;
    let plot_out = Output::reserve(&a.plot)?;
    let profile_out = a.profile_out.as_deref().map(Output::reserve).transpose()?;
    let field = build(&a.model)?;
    let nx = 200;
    let nz = 80;
    let mut cells = Vec::with_capacity(nx * nz);
    for j in 0..nz {
        for i in 0..nx {
            let x = left + 2.0 * a.half_width_m * (i as f64 + 0.5) / nx as f64;
            let z = a.top_m * (j as f64 + 0.5) / nz as f64;
            let w = field.sample(Vec3::new(x, yc, -z), 0.0).wind_ned_m_s;
            // w down positive, the house convention of every figure
            cells.push((x, z, w.x, w.z));
        }
    }
    let arrows: Vec<(f64, f64, f64, f64)> =
        cells.iter().enumerate().filter(|(k, _)| (k % nx) % 8 == 4 && (k / nx) % 6 == 3).map(|(_, c)| *c).collect();
    let glide: Vec<(f64, f64)> =
        if gs > 0.0 { vec![(start, (a.touchdown_x_m - start) * gs.tan()), (a.touchdown_x_m, 0.0)] } else { vec![] };
    let name = match a.model.model {
        DownburstModelArg::Ring => "ring",
        DownburstModelArg::TripleRing => "triple-ring",
        DownburstModelArg::OsegueraBowles => "oseguera-bowles",
        DownburstModelArg::Vicroy => "vicroy",
    };
    let title = format!("squall downburst section --model {name}: vertical wind (colour), wind (arrows), glide slope");
    let glide_label = format!("{}° glide slope", a.glide_slope_deg);
    plot::section_labelled(
        plot_out.path(),
        &plot::Section {
            title: &title,
            cells: &cells,
            nx,
            nz,
            arrows: &arrows,
            glide: &glide,
            glide_label: &glide_label,
        },
    )
    .map_err(|e| plot_out.named(e))?;
    if let Some(p) = &profile_out {
        let prof = glide_path_profile(field.as_ref(), gs, a.touchdown_x_m, start, PROFILE_STEP_M)
            .map_err(|e| CliError(format!("--profile-out {}: {e}", p.target().display())))?;
        let mut w = csv::Writer::from_writer(p.writer()?);
        let werr = |e: csv::Error| CliError(format!("cannot write {}: {e}", p.target().display()));
        w.write_record(["x_m", "z_m", "wx_m_s", "wz_up_m_s"]).map_err(werr)?;
        for q in prof {
            w.write_record([q.x_m.to_string(), q.z_m.to_string(), q.wx_m_s.to_string(), q.w_up_m_s.to_string()])
                .map_err(werr)?;
        }
        w.flush().map_err(|e| CliError(format!("cannot write {}: {e}", p.target().display())))?;
    }
    let shown = a.plot.display();
    plot_out.commit()?;
    eprintln!("wrote {shown}");
    if let Some(p) = profile_out {
        let shown = p.target().display().to_string();
        p.commit()?;
        eprintln!("wrote {shown}");
    }
    if gs > 0.0 {
        let from = Vec3::new(start, yc, -(a.touchdown_x_m - start) * gs.tan());
        let to = Vec3::new(a.touchdown_x_m, yc, 0.0);
        let h = along_path(field.as_ref(), from, to, a.approach_speed_m_s, PATH_STEP_S, 60.0);
        let knots = |v: f64| v / squall::units::KNOT_M_S;
        let fpm = |v: f64| v / squall::units::FOOT_M * 60.0;
        println!(
            "along the {}° glide slope at {} m/s (wind only, no aircraft response):",
            a.glide_slope_deg, a.approach_speed_m_s
        );
        println!("  largest 1-km average F-factor {:.3} (hazard threshold ≈ 0.105)", h.max_f_factor_1km);
        println!(
            "  airspeed change within 60 s {:.1} m/s = {:.1} kt (Part 60 cue ≥ 15 kt: {})",
            h.cues.airspeed_change_m_s,
            knots(h.cues.airspeed_change_m_s),
            if h.cues.airspeed_cue { "yes" } else { "no" }
        );
        println!(
            "  vertical-wind change within 60 s {:.1} m/s = {:.0} ft/min (Part 60 cue ≥ 500 ft/min: {})",
            h.cues.vertical_speed_change_m_s,
            fpm(h.cues.vertical_speed_change_m_s),
            if h.cues.vertical_speed_cue { "yes" } else { "no" }
        );
    }
    Ok(())
}

fn fit(a: &DownburstFitArgs) -> CliResult {
    let shown = a.profile.display();
    let model = match a.model {
        DownburstModelArg::Ring => RingFitModel::Single,
        DownburstModelArg::TripleRing => RingFitModel::Triple,
        _ => return fail("--model must be ring or triple-ring for a fit"),
    };
    let rows =
        read_numeric_csv(&a.profile, &["x_m", "z_m", "wx_m_s", "wz_up_m_s"]).map_err(|e| CliError(e.to_string()))?;
    let mut data = Vec::with_capacity(rows.len());
    for (line, v) in rows {
        if v[1] < 0.0 {
            return fail(format!("{shown} at line {line}: z_m = {} is below ground (heights are positive up)", v[1]));
        }
        data.push(ProfilePoint { x_m: v[0], z_m: v[1], wx_m_s: v[2], w_up_m_s: v[3] });
    }
    if data.iter().all(|p| p.wx_m_s == 0.0 && p.w_up_m_s == 0.0) {
        return fail(format!(
            "{shown}: every wind in the profile is zero (wx_m_s and wz_up_m_s): there is no downburst to fit"
        ));
    }
    let options = if a.glide_path_only {
        FitOptions::glide_path_only()
    } else {
        if !(a.max_speed_m_s.is_finite() && a.max_speed_m_s > 0.0) {
            return fail(format!("--max-speed-m-s must be a finite speed > 0 m/s, got {}", a.max_speed_m_s));
        }
        let near_ground = match (a.near_ground_outflow_m_s, a.near_ground_height_m) {
            (Some(u), Some(h)) => {
                if !(u.is_finite() && u > 0.0 && u < a.max_speed_m_s) {
                    return fail(format!("--near-ground-outflow-m-s must be within (0, --max-speed-m-s), got {u}"));
                }
                if !(h.is_finite() && h > 0.0 && h <= 1000.0) {
                    return fail(format!("--near-ground-height-m must be within (0, 1000] m, got {h}"));
                }
                Some(OutflowTarget { height_m: h, peak_outflow_m_s: u })
            }
            _ => None,
        };
        FitOptions { near_ground, max_speed_m_s: a.max_speed_m_s, ..FitOptions::default() }
    };
    let f =
        fit_rings_with(&data, model, core(a.core), None, &options).map_err(|e| CliError(format!("{shown}: {e}")))?;
    let p = &f.peaks;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&f).expect("serialisable"));
    } else {
        let name = match f.model {
            RingFitModel::Single => "single-ring model (--model ring)",
            RingFitModel::Triple => "triple-ring model (--model triple-ring, Eq. 18)",
        };
        println!("fitted {name} ({} profile points, {} evaluations)", data.len(), f.evaluations);
        println!("  circulation_m2_s  {:.1}", f.circulation_m2_s);
        println!("  radius_m          {:.2}", f.radius_m);
        println!("  height_m          {:.2}", f.height_m);
        println!("  centre x_m        {:.2}", f.centre_x_m);
        println!("  core_radius_m     {:.2}", f.core_radius_m);
        println!("  residual rms {:.4} m/s, max {:.4} m/s (glide path)", f.rms_residual_m_s, f.max_residual_m_s);
        let target = f.near_ground_target.map_or(String::new(), |t| format!(" (target {:.2} m/s)", t.peak_outflow_m_s));
        println!("  peak outflow at {:.0} m  {:.2} m/s{target}", p.outflow_height_m, p.outflow_m_s);
        println!("  peak downdraft (axis)   {:.2} m/s", p.downdraft_m_s);
        println!("  highest speed (cores)   {:.2} m/s", p.max_speed_m_s);
    }
    if !a.glide_path_only && !f.within_speed_bound {
        return fail(format!(
            "{shown}: rejected: the fitted field reaches {:.1} m/s at the ring cores, above --max-speed-m-s {} m/s",
            p.max_speed_m_s, a.max_speed_m_s
        ));
    }
    if a.glide_path_only && p.max_speed_m_s > squall::downburst::fit::DEFAULT_MAX_SPEED_M_S {
        eprintln!(
            "warning: the fitted field reaches {:.1} m/s at the ring cores (above {} m/s): not a physical downburst",
            p.max_speed_m_s,
            squall::downburst::fit::DEFAULT_MAX_SPEED_M_S
        );
    }
    Ok(())
}
