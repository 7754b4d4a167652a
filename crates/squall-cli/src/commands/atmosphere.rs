//! `squall atmosphere`: a scenario's `[atmosphere]` sampled along a recorded trajectory,
//! in time order, through [`squall::atmosphere::Atmosphere::step_point`] — the reference
//! the C ABI, the Python package and the FMU are held to.

use crate::error::{CliError, CliResult, fail};
use crate::output::Output;
use clap::Args;
use squall::atmosphere::{Atmosphere, DisturbanceRecord, TrajectoryPoint};
use std::io::Write;

/// The trajectory columns, in the order [`TrajectoryPoint`] takes them.
pub const TRAJECTORY_COLUMNS: [&str; 10] = squall::atmosphere::TrajectoryPoint::COLUMNS;

/// `squall atmosphere`.
#[derive(Debug, Args)]
pub struct AtmosphereArgs {
    /// Scenario file (TOML); its [atmosphere] section is used (and the [ils] runway and
    /// [aircraft] span/tail-arm keys that place and size it; other sections ignored).
    pub scenario: std::path::PathBuf,
    /// Trajectory CSV with the header columns t_s,x_m,y_m,z_m,vn_m_s,ve_m_s,vd_m_s,roll_rad,
    /// pitch_rad,yaw_rad (F_E north-east-down position in m, ground velocity in m/s, Euler
    /// angles in rad; any order, extra columns passed through), rows in time order.
    #[arg(long)]
    pub trajectory: std::path::PathBuf,
    /// Output CSV: the trajectory's columns, then wind_north_m_s … f_factor (written to a
    /// temporary file and renamed on success).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Master seed; wins over the scenario file's top-level `seed` (absent: the file's
    /// seed, which defaults to 1).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `seed` is `--seed`; `None` takes the scenario file's `seed` (1 when it has none).
pub fn run(a: &AtmosphereArgs, seed: Option<u64>) -> CliResult {
    // bounded like every other text input (a line past 1 MiB, e.g. /dev/zero, is an error)
    let text = squall::limits::read_text(&a.scenario).map_err(|e| CliError(format!("scenario: {e}")))?;
    let shown_scenario = a.scenario.display().to_string();
    let seed = match seed {
        Some(s) => s,
        None => Atmosphere::scenario_seed(&text, &shown_scenario)?,
    };
    let base = a.scenario.parent().unwrap_or(std::path::Path::new("."));
    // reserved before the work: written beside the target, renamed on success
    let out = Output::reserve(&a.out)?;
    let mut atm = Atmosphere::from_scenario_toml(&text, &a.scenario.display().to_string(), base, seed)?;
    let shown = a.trajectory.display().to_string();
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(&a.trajectory)
        .map_err(|e| CliError(format!("cannot read {shown}: {e}")))?;
    let headers: Vec<String> =
        r.headers().map_err(|e| CliError(format!("{shown}: {e}")))?.iter().map(str::to_string).collect();
    let mut index = [0usize; 10];
    for (k, c) in TRAJECTORY_COLUMNS.iter().enumerate() {
        index[k] = headers.iter().position(|h| h == c).ok_or_else(|| {
            CliError(format!("{shown}: missing column {c} (the header needs {})", TRAJECTORY_COLUMNS.join(",")))
        })?;
    }
    let n = write_rows(&mut r, &headers, &index, &shown, &out, &mut atm)?;
    out.commit()?;
    eprintln!("wrote {n} rows to {}", a.out.display());
    Ok(())
}

fn write_rows(
    r: &mut csv::Reader<std::fs::File>,
    headers: &[String],
    index: &[usize; 10],
    shown: &str,
    out: &Output,
    atm: &mut Atmosphere,
) -> CliResult<usize> {
    let mut w = out.writer()?;
    let werr = |e: std::io::Error| CliError(format!("cannot write {}: {e}", out.target().display()));
    writeln!(w, "{},{}", headers.join(","), DisturbanceRecord::COLUMNS.join(",")).map_err(werr)?;
    let mut last_t: Option<f64> = None;
    let mut n = 0;
    let mut rec = csv::StringRecord::new();
    loop {
        let more = r.read_record(&mut rec).map_err(|e| match e.kind() {
            csv::ErrorKind::UnequalLengths { pos, expected_len, len } => CliError(format!(
                "{shown} line {}: has {len} fields, expected {expected_len}",
                pos.as_ref().map_or(0, |p| p.line())
            )),
            _ => CliError(format!("{shown}: {e}")),
        })?;
        if !more {
            break;
        }
        let line = rec.position().map_or(0, |p| p.line());
        let mut v = [0.0f64; 10];
        for (k, &i) in index.iter().enumerate() {
            let field = rec.get(i).unwrap_or("");
            v[k] = field.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                CliError(format!("{shown} line {line}: {} = {field:?} is not a finite number", TRAJECTORY_COLUMNS[k]))
            })?;
        }
        let dt = match last_t {
            None => 0.0,
            Some(t0) if v[0] >= t0 => v[0] - t0,
            Some(t0) => {
                return fail(format!("{shown} line {line}: t_s = {} goes back in time (previous row {t0})", v[0]));
            }
        };
        last_t = Some(v[0]);
        let point = TrajectoryPoint {
            t_s: v[0],
            position_ned_m: [v[1], v[2], v[3]],
            velocity_ned_m_s: [v[4], v[5], v[6]],
            euler_rad: [v[7], v[8], v[9]],
        };
        let d = atm.step_point(&point, dt).map_err(|e| CliError(format!("{shown} line {line}: {e}")))?;
        let mut row = rec.iter().collect::<Vec<_>>().join(",");
        for x in d.values() {
            row.push(',');
            row.push_str(&x.to_string());
        }
        writeln!(w, "{row}").map_err(werr)?;
        n += 1;
    }
    w.flush().map_err(werr)?;
    w.into_inner().map_err(|e| werr(e.into_error()))?.sync_all().map_err(werr)?;
    Ok(n)
}
