//! `squall.turbulence`: a gust time history, as `squall turbulence` writes it to CSV.

use crate::{choice, value_error};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use squall::filters::Discretisation;
use squall::profile::{Esdu85020, MilF8785c, Severity, TurbulenceScales};
use squall::turbulence::{
    Intensity, PitchGust, SdgCalibration, SdgRotary, TimeDomainSettings, TurbulenceKind, VonKarmanFilter,
};

/// Largest record returned, samples (six f64 arrays of this length).
const MAX_SAMPLES: f64 = 1e8;

/// The columns of `squall turbulence`'s CSV (body axes).
pub const COLUMNS: [&str; 7] = ["t_s", "u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s"];

/// The options of `squall turbulence`, as the Python keywords give them.
struct Options<'a> {
    model: &'a str,
    airspeed_m_s: f64,
    duration_s: f64,
    dt_s: f64,
    height_m: Option<f64>,
    height_model: &'a str,
    severity: &'a str,
    sigma_m_s: Option<f64>,
    length_scale_m: Option<f64>,
    span_m: f64,
    tail_arm_m: f64,
    kurtosis: Option<f64>,
    intermittency: Option<f64>,
    patch_time_constant_s: f64,
    pitch_gust: &'a str,
    sdg_rotary: Option<&'a str>,
    tustin: bool,
    von_karman_filter: &'a str,
}

fn finite_positive(name: &str, v: f64, unit: &str) -> Result<(), String> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{name} must be a finite number > 0 {unit}, got {v}")) }
}

/// The model's kind, its intensity, the height and the settings, checked as the CLI checks
/// its options.
fn resolve(o: &Options) -> Result<(TurbulenceKind, Intensity, f64, TimeDomainSettings, usize), String> {
    // the library's one model enum and its names (`m2` also as `sdg`); the boxes are `squall.box`
    let kind: TurbulenceKind = match choice(o.model).parse() {
        Ok(k) if TurbulenceKind::is_time_domain(k) => k,
        _ => {
            return Err(format!(
                "model must be \"dryden\", \"von-karman\", \"m1\" or \"m2\" (or \"sdg\"), got {:?}",
                o.model
            ));
        }
    };
    if !(o.airspeed_m_s.is_finite() && (0.0..=1000.0).contains(&o.airspeed_m_s)) {
        return Err(format!("airspeed_m_s must be within [0, 1000] m/s, got {}", o.airspeed_m_s));
    }
    finite_positive("duration_s", o.duration_s, "s")?;
    finite_positive("dt_s", o.dt_s, "s")?;
    if o.dt_s > o.duration_s {
        return Err(format!("dt_s ({} s) must not exceed duration_s ({} s)", o.dt_s, o.duration_s));
    }
    for (name, v) in [("span_m", o.span_m), ("tail_arm_m", o.tail_arm_m)] {
        if !(v.is_finite() && v > 0.0 && v <= 1000.0) {
            return Err(format!("{name} must be within (0, 1000] m, got {v}"));
        }
    }
    finite_positive("patch_time_constant_s", o.patch_time_constant_s, "s")?;
    let steps = (o.duration_s / o.dt_s).round();
    if steps > MAX_SAMPLES {
        return Err(format!("duration_s / dt_s gives {steps:e} samples; at most {MAX_SAMPLES:e} are allowed"));
    }
    let (intensity, height) = intensity(o, kind)?;
    let sdg = kind == TurbulenceKind::M2;
    let kurtosis = match (o.kurtosis, o.intermittency) {
        (Some(_), Some(_)) => return Err("give kurtosis or intermittency, not both".into()),
        (Some(k), None) => {
            if !(k.is_finite() && (3.0..=9.0).contains(&k)) {
                return Err(format!("kurtosis must be within [3, 9] (3 = Gaussian), got {k}"));
            }
            if sdg && k == 3.0 {
                return Err("kurtosis must be > 3 for m2 (discrete gusts are never Gaussian), got 3".into());
            }
            k
        }
        (None, Some(f)) => {
            if !sdg {
                return Err("intermittency applies to model m2 (sdg) only; use kurtosis for the other models".into());
            }
            SdgCalibration::kurtosis_from_intermittency(f).map_err(|e| e.to_string())?
        }
        (None, None) => match kind {
            TurbulenceKind::M1 | TurbulenceKind::M2 => 5.0,
            _ => 3.0,
        },
    };
    let pitch_gust = match choice(o.pitch_gust).as_str() {
        "tail-delay" => PitchGust::TailDelay,
        "mil-filter" if kind == TurbulenceKind::M1 => PitchGust::MilFilter,
        "mil-filter" => return Err("pitch_gust \"mil-filter\" applies to model m1 only".into()),
        _ => return Err(format!("pitch_gust must be \"tail-delay\" or \"mil-filter\", got {:?}", o.pitch_gust)),
    };
    let sdg_rotary = match o.sdg_rotary.map(choice).as_deref() {
        Some(_) if !sdg => return Err("sdg_rotary applies to model m2 (sdg) only".into()),
        Some("paper-wingtips") => SdgRotary::PaperWingtips,
        Some("gradient-trains") | None => SdgRotary::GradientTrains,
        Some(other) => {
            return Err(format!("sdg_rotary must be \"gradient-trains\" or \"paper-wingtips\", got {other:?}"));
        }
    };
    let von_karman_filter = match choice(o.von_karman_filter).as_str() {
        "accurate" => VonKarmanFilter::Accurate,
        "mil-hdbk1797" | "mil-hdbk-1797" => VonKarmanFilter::MilHdbk1797,
        _ => {
            return Err(format!(
                "von_karman_filter must be \"accurate\" or \"mil-hdbk1797\", got {:?}",
                o.von_karman_filter
            ));
        }
    };
    let settings = TimeDomainSettings {
        sdg_rotary,
        span_m: o.span_m,
        tail_arm_m: o.tail_arm_m,
        kurtosis,
        patch_time_constant_s: o.patch_time_constant_s,
        discretisation: if o.tustin { Discretisation::Tustin } else { Discretisation::Exact },
        pitch_gust,
        von_karman_filter,
        ..TimeDomainSettings::default()
    };
    Ok((kind, intensity, height, settings, steps as usize))
}

/// σ and L from the height model at `height_m`, or fixed ones (at 300 m, as the CLI).
fn intensity(o: &Options, kind: TurbulenceKind) -> Result<(Intensity, f64), String> {
    match (o.height_m, o.sigma_m_s, o.length_scale_m) {
        (Some(h), None, None) => {
            if !(h.is_finite() && h >= 0.0) {
                return Err(format!("height_m must be a finite height above ground ≥ 0 m, got {h}"));
            }
            let i = match choice(o.height_model).as_str() {
                "mil-f-8785c" | "mil-f8785c" => {
                    if h > MilF8785c::TABLE_TOP_M {
                        return Err(format!(
                            "height_m must be within [0, {:.1}] m for MIL-F-8785C, got {h}",
                            MilF8785c::TABLE_TOP_M
                        ));
                    }
                    let sev = match choice(o.severity).as_str() {
                        "light" => Severity::Light,
                        "moderate" => Severity::Moderate,
                        "severe" => Severity::Severe,
                        _ => {
                            return Err(format!(
                                "severity must be \"light\", \"moderate\" or \"severe\", got {:?}",
                                o.severity
                            ));
                        }
                    };
                    Intensity::Mil(MilF8785c::new(sev, kind.spectrum_form()))
                }
                "esdu-85020" => {
                    let e = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).map_err(|e| e.to_string())?;
                    let (lo, hi) = e.valid_heights_m();
                    if h < lo || h > hi {
                        return Err(format!(
                            "height_m must be within [{lo:.2}, {hi:.1}] m for ESDU 85020 (z0 = 0.03 m, 8 m/s at 10 m), got {h}"
                        ));
                    }
                    Intensity::Esdu(e)
                }
                _ => {
                    return Err(format!(
                        "height_model must be \"mil-f-8785c\" or \"esdu-85020\", got {:?}",
                        o.height_model
                    ));
                }
            };
            Ok((i, h))
        }
        (None, Some(s), Some(l)) => {
            if !(s.is_finite() && s > 0.0 && s <= 100.0) {
                return Err(format!("sigma_m_s must be within (0, 100] m/s, got {s}"));
            }
            if !(l.is_finite() && (1.0..=1e5).contains(&l)) {
                return Err(format!("length_scale_m must be within [1, 1e5] m, got {l}"));
            }
            Ok((Intensity::Fixed(TurbulenceScales::isotropic(s, l).map_err(|e| e.to_string())?), 300.0))
        }
        _ => Err("give either height_m (σ and L from the height model) or both sigma_m_s and length_scale_m".into()),
    }
}

/// A gust time history: a dict of 1-D float arrays keyed like the columns of `squall
/// turbulence`'s CSV (`t_s, u_m_s, v_m_s, w_m_s, p_rad_s, q_rad_s, r_rad_s`, body axes),
/// equal to `squall --seed SEED turbulence --model MODEL …` with the same options
/// (snake_case; `tustin=True` for `--tustin`).
#[pyfunction]
#[pyo3(signature = (
    model, duration_s = 600.0, dt_s = 0.02, seed = 1, airspeed_m_s = 77.0, *, height_m = None,
    height_model = "mil-f-8785c", severity = "moderate", sigma_m_s = None, length_scale_m = None,
    span_m = squall::coupling::BOEING_747_SPAN_M, tail_arm_m = squall::coupling::BOEING_747_TAIL_ARM_M, kurtosis = None, intermittency = None,
    patch_time_constant_s = 60.0, pitch_gust = "tail-delay", sdg_rotary = None, tustin = false,
    von_karman_filter = "accurate"
))]
// one parameter per Python keyword argument (the CLI option names): the signature is the API
#[allow(clippy::too_many_arguments)]
pub fn turbulence<'py>(
    py: Python<'py>,
    model: &str,
    duration_s: f64,
    dt_s: f64,
    seed: u64,
    airspeed_m_s: f64,
    height_m: Option<f64>,
    height_model: &str,
    severity: &str,
    sigma_m_s: Option<f64>,
    length_scale_m: Option<f64>,
    span_m: f64,
    tail_arm_m: f64,
    kurtosis: Option<f64>,
    intermittency: Option<f64>,
    patch_time_constant_s: f64,
    pitch_gust: &str,
    sdg_rotary: Option<&str>,
    tustin: bool,
    von_karman_filter: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let o = Options {
        model,
        airspeed_m_s,
        duration_s,
        dt_s,
        height_m,
        height_model,
        severity,
        sigma_m_s,
        length_scale_m,
        span_m,
        tail_arm_m,
        kurtosis,
        intermittency,
        patch_time_constant_s,
        pitch_gust,
        sdg_rotary,
        tustin,
        von_karman_filter,
    };
    let (kind, intensity, height, settings, steps) = resolve(&o).map_err(value_error)?;
    let v = airspeed_m_s;
    let columns = py
        .detach(|| -> Result<[Vec<f64>; 7], String> {
            let mut m = kind.build(intensity, settings, v, height, dt_s, seed).map_err(|e| e.to_string())?;
            let mut c: [Vec<f64>; 7] = std::array::from_fn(|_| Vec::with_capacity(steps));
            for k in 0..steps {
                let g = m.try_step(v, height, dt_s).map_err(|e| format!("at t = {} s: {e}", k as f64 * dt_s))?;
                let row = [(k + 1) as f64 * dt_s, g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s];
                for (col, x) in c.iter_mut().zip(row) {
                    col.push(x);
                }
            }
            Ok(c)
        })
        .map_err(value_error)?;
    let out = PyDict::new(py);
    for (name, col) in COLUMNS.iter().zip(columns) {
        out.set_item(*name, PyArray1::from_vec(py, col))?;
    }
    Ok(out)
}
