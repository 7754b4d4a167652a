//! `squall.run`, `squall.run_history` and `squall.campaign_shard`: squall-sim's 747 flown
//! through a scenario (its summary, its time history), and one shard of a campaign.

use crate::atmosphere::scenario_source;
use crate::value_error;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use squall_sim::campaign::{Campaign, Shard, ShardResult, merge};
use squall_sim::sim::{Row, RunResult};
use std::path::PathBuf;

/// Fly one scenario (a path to a TOML file, or TOML text) and return its summary as a dict,
/// the `summary.json` of `squall [--seed SEED] run SCENARIO` (outcome, touchdown, `gs_plus`,
/// `gs_minus`, …). `seed=None` takes the scenario's own seed, as the CLI without `--seed`.
#[pyfunction]
#[pyo3(signature = (scenario, seed = None))]
pub fn run<'py>(py: Python<'py>, scenario: &Bound<'py, PyAny>, seed: Option<u64>) -> PyResult<Bound<'py, PyAny>> {
    let (text, origin, base) = scenario_source(scenario)?;
    let json = py
        .detach(|| -> Result<String, String> {
            let r = fly(&text, &origin, &base, seed)?;
            serde_json::to_string(&r.summary).map_err(|e| e.to_string())
        })
        .map_err(value_error)?;
    py.import("json")?.call_method1("loads", (json,))
}

/// Fly one scenario as [`run`] does and return its time history: a dict of 1-D float64
/// arrays keyed by the columns of the `history.csv` that `squall [--seed SEED] run SCENARIO
/// --out DIR` writes (`t_s`, `zone`, …, `along_m`, `height_m`, `airspeed_m_s`,
/// `wind_north_m_s`, …, `f_factor`; units in the names), with its values.
#[pyfunction]
#[pyo3(signature = (scenario, seed = None))]
pub fn run_history<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    let (text, origin, base) = scenario_source(scenario)?;
    let (names, columns) = py
        .detach(|| -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
            let r = fly(&text, &origin, &base, seed)?;
            history_columns(&r.rows)
        })
        .map_err(value_error)?;
    let out = PyDict::new(py);
    for (name, col) in names.iter().zip(columns) {
        out.set_item(name, PyArray1::from_vec(py, col))?;
    }
    Ok(out)
}

/// squall-sim's flight of the scenario text `text` (named `origin`, relative paths against
/// `base`) with `seed`, or the scenario's own seed.
fn fly(text: &str, origin: &str, base: &std::path::Path, seed: Option<u64>) -> Result<RunResult, String> {
    let sc = squall_sim::scenario::parse(text, origin).map_err(|e| e.to_string())?;
    let seed = seed.unwrap_or(sc.seed);
    let sim = sc.build(seed, base).map_err(|e| format!("{origin}: {e}"))?;
    sim.run().map_err(|e| format!("{origin}: {e}"))
}

/// The time history as named columns, through the serialisation `squall run` writes
/// `history.csv` with (the csv crate's serde writer: the header is [`Row`]'s field names,
/// each float in the shortest form that reads back to the same `f64`), so the names and
/// values are the file's.
fn history_columns(rows: &[Row]) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    let mut rd = csv::Reader::from_reader(bytes.as_slice());
    let names: Vec<String> = rd.headers().map_err(|e| e.to_string())?.iter().map(str::to_string).collect();
    let mut columns = vec![Vec::with_capacity(rows.len()); names.len()];
    for rec in rd.records() {
        let rec = rec.map_err(|e| e.to_string())?;
        for (col, field) in columns.iter_mut().zip(rec.iter()) {
            col.push(field.parse::<f64>().map_err(|e| format!("history value {field:?}: {e}"))?);
        }
    }
    Ok((names, columns))
}

/// Run shard `shard` of `of` (1 ≤ shard ≤ of ≤ 10000) of the campaign file `campaign` on
/// `threads` threads (0 = all cores) and return the shard file's JSON text, the same as
/// `squall campaign run CAMPAIGN --shard SHARD/OF --out F` writes: `squall campaign merge`
/// takes it.
#[pyfunction]
#[pyo3(signature = (campaign, shard = 1, of = 1, threads = 0))]
pub fn campaign_shard(py: Python<'_>, campaign: PathBuf, shard: u32, of: u32, threads: usize) -> PyResult<String> {
    py.detach(|| -> Result<String, String> {
        let s = Shard::parse(&format!("{shard}/{of}"))
            .map_err(|_| format!("shard and of must satisfy 1 ≤ shard ≤ of ≤ 10000, got shard {shard} of {of}"))?;
        let camp = Campaign::load(&campaign).map_err(|e| e.to_string())?;
        let r = camp.run_shard(s, threads, &|| {}).map_err(|e| e.to_string())?;
        serde_json::to_string_pretty(&r).map_err(|e| e.to_string())
    })
    .map_err(value_error)
}

/// Merge shard files' JSON texts (as `campaign_shard` returns them) into the campaign's
/// results file text, the same bytes as `squall campaign merge` and `squall campaign run`
/// without `--shard` write. Refuses shards of different campaigns, duplicates and gaps.
#[pyfunction]
pub fn campaign_merge(py: Python<'_>, shards: Vec<String>) -> PyResult<String> {
    py.detach(|| -> Result<String, String> {
        let parsed = shards
            .iter()
            .enumerate()
            .map(|(k, t)| {
                serde_json::from_str::<ShardResult>(t).map_err(|e| format!("shard {k} is not a squall shard file: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let m = merge(&parsed).map_err(|e| e.to_string())?;
        serde_json::to_string_pretty(&m).map_err(|e| e.to_string())
    })
    .map_err(value_error)
}
