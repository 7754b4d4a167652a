//! `squall.box`: a 3-D spectral turbulence box, as `squall box --format npy` writes it.

use crate::{choice, value_error};
use numpy::PyArray4;
use numpy::ndarray::Array4;
use pyo3::prelude::*;
use squall::field3d::{BoxComponents, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection};

/// The box's spec from the Python arguments, checked as `squall box` checks its options.
fn spec(
    n: [i64; 3],
    spacing_m: [f64; 3],
    sigma_m_s: f64,
    length_scale_m: f64,
    components: &str,
    spectrum: &str,
    low_wavenumber_correction: &str,
) -> Result<BoxSpec, String> {
    let mut nn = [0usize; 3];
    for (j, v) in n.iter().enumerate() {
        if !(2..=1 << 20).contains(v) {
            return Err(format!("n must be three integers within [2, 1048576], got {v} for N{}", j + 1));
        }
        nn[j] = *v as usize;
    }
    for (j, v) in spacing_m.iter().enumerate() {
        if !(v.is_finite() && (1e-3..=1e5).contains(v)) {
            return Err(format!("spacing_m must be three numbers within [1e-3, 1e5] m, got {v} for D{}", j + 1));
        }
    }
    for (name, v, lo, hi, unit) in
        [("sigma_m_s", sigma_m_s, 0.0, 100.0, "m/s"), ("length_scale_m", length_scale_m, 1e-2, 1e6, "m")]
    {
        if !(v.is_finite() && v > lo && v <= hi) {
            return Err(format!("{name} must be within ({lo}, {hi:e}] {unit}, got {v}"));
        }
    }
    let components = match choice(components).as_str() {
        "correlated" => BoxComponents::Correlated,
        "uncorrelated" => BoxComponents::Uncorrelated,
        _ => return Err(format!("components must be \"correlated\" or \"uncorrelated\", got {components:?}")),
    };
    let spectrum = match choice(spectrum).as_str() {
        "von-karman" => BoxSpectrum::VonKarman,
        "dryden" => BoxSpectrum::Dryden,
        _ => return Err(format!("spectrum must be \"von-karman\" or \"dryden\", got {spectrum:?}")),
    };
    let low_wavenumber_correction = match choice(low_wavenumber_correction).as_str() {
        "auto" => LowWavenumberCorrection::Auto,
        "on" => LowWavenumberCorrection::On,
        "off" => LowWavenumberCorrection::Off,
        _ => {
            return Err(format!(
                "low_wavenumber_correction must be \"auto\", \"on\" or \"off\", got {low_wavenumber_correction:?}"
            ));
        }
    };
    Ok(BoxSpec { n: nn, spacing_m, sigma_m_s, length_scale_m, components, spectrum, low_wavenumber_correction })
}

/// A turbulence box: `float32` array of shape `(3, N1, N2, N3)` (u, v, w in m/s on the
/// grid x north, y east, z down), bit-identical to `squall --seed SEED box --n N1 N2 N3
/// --spacing-m D1 D2 D3 --sigma-m-s σ --length-scale-m L … --out x.npy`.
///
/// `components`: `"correlated"` (M4) or `"uncorrelated"` (M3); `spectrum`: `"von-karman"`
/// or `"dryden"`; `low_wavenumber_correction`: `"auto"`, `"on"` or `"off"`.
#[pyfunction]
#[pyo3(name = "box", signature = (
    n, spacing_m, sigma_m_s, length_scale_m, components = "correlated", seed = 1,
    spectrum = "von-karman", low_wavenumber_correction = "auto"
))]
// one parameter per Python keyword argument (the CLI option names): the signature is the API
#[allow(clippy::too_many_arguments)]
pub fn box_<'py>(
    py: Python<'py>,
    n: [i64; 3],
    spacing_m: [f64; 3],
    sigma_m_s: f64,
    length_scale_m: f64,
    components: &str,
    seed: u64,
    spectrum: &str,
    low_wavenumber_correction: &str,
) -> PyResult<Bound<'py, PyArray4<f32>>> {
    let spec = spec(n, spacing_m, sigma_m_s, length_scale_m, components, spectrum, low_wavenumber_correction)
        .map_err(value_error)?;
    let need = BoxPlan::peak_bytes(&spec);
    if let Some(avail) = squall::limits::available_memory_bytes()
        && need > avail
    {
        return Err(value_error(format!(
            "a {}×{}×{} box needs {:.2} GiB of memory, but only {:.2} GiB is available",
            spec.n[0],
            spec.n[1],
            spec.n[2],
            need as f64 / (1u64 << 30) as f64,
            avail as f64 / (1u64 << 30) as f64
        )));
    }
    let [n1, n2, n3] = spec.n;
    let data = py.detach(|| BoxPlan::new(spec).map(|plan| plan.realise(seed).into_data())).map_err(value_error)?;
    let a = Array4::from_shape_vec((3, n1, n2, n3), data).map_err(value_error)?;
    Ok(PyArray4::from_owned_array(py, a))
}
