//! `squall.run` and `squall.campaign_shard`: squall-sim's 747 flown through a scenario, and
//! one shard of a campaign.

use crate::atmosphere::scenario_source;
use crate::value_error;
use pyo3::prelude::*;
use squall_sim::campaign::{Campaign, Shard, ShardResult, merge};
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
            let sc = squall_sim::scenario::parse(&text, &origin).map_err(|e| e.to_string())?;
            let seed = seed.unwrap_or(sc.seed);
            let sim = sc.build(seed, &base).map_err(|e| format!("{origin}: {e}"))?;
            let r = sim.run().map_err(|e| format!("{origin}: {e}"))?;
            serde_json::to_string(&r.summary).map_err(|e| e.to_string())
        })
        .map_err(value_error)?;
    py.import("json")?.call_method1("loads", (json,))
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
