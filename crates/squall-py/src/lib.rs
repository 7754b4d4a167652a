//! The `squall` Python module: squall's atmosphere, turbulence boxes, gust time histories
//! and flight simulations on numpy arrays.
//!
//! Built by maturin (`pip install ./crates/squall-py`) as an abi3 extension module for
//! CPython ≥ 3.9. Every function mirrors a `squall` CLI command, with the CLI's option names
//! in snake_case, the same defaults and the same seeds, so that its results equal the CLI's:
//!
//! | Python | CLI |
//! | --- | --- |
//! | `Atmosphere(scenario, seed).sample_trajectory(a)` | `squall --seed S atmosphere SCENARIO --trajectory T --out F` |
//! | `box(n, spacing_m, sigma_m_s, length_scale_m, …)` | `squall --seed S box … --out x.npy` |
//! | `turbulence(model, duration_s, dt_s, …)` | `squall --seed S turbulence … --out F.csv` |
//! | `run(scenario, seed)` | `squall [--seed S] run SCENARIO` (its `summary.json`) |
//! | `run_history(scenario, seed)` | `squall [--seed S] run SCENARIO` (its `history.csv`) |
//! | `campaign_shard(campaign, shard, of)` | `squall campaign run CAMPAIGN --shard I/N` |
//! | `campaign_merge([shard_text, …])` | `squall campaign merge SHARD… --out F` |
//!
//! Errors are `ValueError` carrying the library's message. The computations run with the
//! interpreter detached (other Python threads go on meanwhile).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod atmosphere;
mod boxgen;
mod sim;
mod turbulence;

/// A `ValueError` with the message of `e`.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An option's value as the CLI spells it: lower case, `_` read as `-`.
pub(crate) fn choice(s: &str) -> String {
    s.trim().to_ascii_lowercase().replace('_', "-")
}

/// The module: `squall.__version__`, `Atmosphere`, `box`, `turbulence`, `run`,
/// `run_history`, `campaign_shard`, `campaign_merge`.
#[pymodule]
#[pyo3(name = "squall")]
fn squall_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DISTURBANCE_COLUMNS", squall::atmosphere::DisturbanceRecord::COLUMNS.to_vec())?;
    m.add("TRAJECTORY_COLUMNS", atmosphere::TRAJECTORY_COLUMNS.to_vec())?;
    m.add_class::<atmosphere::Atmosphere>()?;
    m.add_function(wrap_pyfunction!(boxgen::box_, m)?)?;
    m.add_function(wrap_pyfunction!(turbulence::turbulence, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run_history, m)?)?;
    m.add_function(wrap_pyfunction!(sim::campaign_shard, m)?)?;
    m.add_function(wrap_pyfunction!(sim::campaign_merge, m)?)?;
    Ok(())
}
