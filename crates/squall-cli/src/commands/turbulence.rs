//! `squall turbulence`: a gust time history as CSV, and its PSD against theory.

use crate::args::{ProfileModel, SeverityArg};
use crate::error::{CliError, CliResult, fail};
use crate::output::Output;
use crate::plot::{self, Panel, Series, Style};
use clap::{Args, ValueEnum};
use squall::filters::Discretisation;
use squall::profile::{Esdu85020, MilF8785c, Severity, TurbulenceProfile, TurbulenceScales};
use squall::spectra::Component;
use squall::stats::{Window, welch_psd};
use squall::turbulence::{
    GustSample, Intensity, PitchGust, SdgCalibration, SdgRotary, TimeDomainSettings, TurbulenceKind, VonKarmanFilter,
    sampled_model_psd_per_hz,
};
use std::io::Write;

/// Largest record kept in memory for `--plot` (6 × 8 bytes per sample).
const MAX_PLOT_SAMPLES: f64 = 2e7;
/// Shortest record `--plot` can estimate a PSD from.
const MIN_PLOT_SAMPLES: usize = 32;
/// Largest record written at all.
const MAX_SAMPLES: f64 = 1e9;

fn finite_positive(name: &str, v: f64, unit: &str) -> CliResult {
    if v.is_finite() && v > 0.0 { Ok(()) } else { fail(format!("{name} must be a finite number > 0 {unit}, got {v}")) }
}

/// `squall turbulence`.
#[derive(Debug, Args)]
pub struct TurbulenceArgs {
    /// Model.
    #[arg(long, value_enum)]
    pub model: TurbulenceModelArg,
    /// True airspeed, m/s (finite, ≥ 0; below 0.1 m/s the frozen field is not traversed).
    #[arg(long, default_value_t = 77.0, allow_negative_numbers = true)]
    pub airspeed_m_s: f64,
    /// Record length, s (finite, > 0).
    #[arg(long, default_value_t = 600.0, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Time step, s (finite, > 0, ≤ duration).
    #[arg(long, default_value_t = 0.02, allow_negative_numbers = true)]
    pub dt_s: f64,
    /// Height above ground, m: σ and L from the height model (MIL-F-8785C moderate unless
    /// --severity or --height-model say otherwise).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["sigma_m_s", "length_scale_m"])]
    pub height_m: Option<f64>,
    /// Height model used with --height-m.
    #[arg(long, value_enum, default_value_t = ProfileModel::MilF8785c)]
    pub height_model: ProfileModel,
    /// MIL-F-8785C severity used with --height-m and --height-model mil-f-8785c [default:
    /// moderate]; ESDU 85020 and a fixed σ have no severity.
    #[arg(long, value_enum, conflicts_with = "sigma_m_s")]
    pub severity: Option<SeverityArg>,
    /// The same σ for u, v and w, m/s (finite, > 0); needs --length-scale-m.
    #[arg(long, allow_negative_numbers = true, requires = "length_scale_m")]
    pub sigma_m_s: Option<f64>,
    /// The same length scale L for u, v and w, m (finite, > 0); needs --sigma-m-s.
    #[arg(long, allow_negative_numbers = true, requires = "sigma_m_s")]
    pub length_scale_m: Option<f64>,
    /// Wing span b for the rotary gusts, m.
    #[arg(long, default_value_t = squall::coupling::BOEING_747_SPAN_M, allow_negative_numbers = true)]
    pub span_m: f64,
    /// Tail arm l_h for the Eq. 17 pitch gust, m.
    #[arg(long, default_value_t = squall::coupling::BOEING_747_TAIL_ARM_M, allow_negative_numbers = true)]
    pub tail_arm_m: f64,
    /// Kurtosis of the gusts, within [3, 9] (3 = Gaussian) [default: 3 for dryden and
    /// von-karman, 5 for m1 and sdg, as in the paper]. For sdg it sets the intermittency.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "intermittency")]
    pub kurtosis: Option<f64>,
    /// SDG intermittency F, within (0, 2/3]; kurtosis = 3/(1 − F) (the paper: F = 0.4).
    #[arg(long, allow_negative_numbers = true)]
    pub intermittency: Option<f64>,
    /// Time constant of the σ(t) patch generator, s.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub patch_time_constant_s: f64,
    /// Pitch-gust method for m1 (sdg's pitch gust follows --sdg-rotary).
    #[arg(long, value_enum, default_value_t = PitchGustArg::TailDelay)]
    pub pitch_gust: PitchGustArg,
    /// How sdg makes its rotary gusts p, q, r [default: gradient-trains].
    #[arg(long, value_enum)]
    pub sdg_rotary: Option<SdgRotaryArg>,
    /// Discretise the filters with Tustin's method instead of exactly.
    #[arg(long)]
    pub tustin: bool,
    /// Shaping filters of --model von-karman.
    #[arg(long, value_enum, default_value_t = VonKarmanFilterArg::Accurate)]
    pub von_karman_filter: VonKarmanFilterArg,
    /// Output CSV (header t_s,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s, body axes).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Also draw the estimated PSD of each component over its theoretical spectrum
    /// (.png or .svg).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
    /// Master seed; every noise source draws its own named stream of it [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `--model` of `squall turbulence`: a time-domain model of the library's one model enum
/// ([`squall::turbulence::TurbulenceKind`], whose names and help it shows; the boxes M3 and
/// M4 are made by `squall box`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TurbulenceModelArg(pub TurbulenceKind);

impl ValueEnum for TurbulenceModelArg {
    fn value_variants<'a>() -> &'a [Self] {
        use TurbulenceKind as K;
        &[Self(K::Dryden), Self(K::VonKarman), Self(K::M1), Self(K::M2)]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let k = self.0;
        Some(clap::builder::PossibleValue::new(k.name()).help(k.description()).aliases(k.aliases().iter().copied()))
    }
}

/// Pitch-gust method for M1 (SDG: see --sdg-rotary).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PitchGustArg {
    /// Eq. 17 tail delay.
    TailDelay,
    /// MIL-F-8785C q filter (M1 only).
    MilFilter,
}

/// Shaping filters of the von Kármán model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VonKarmanFilterArg {
    /// Band-limited filters fitted to the exact spectra (up to the frame's Nyquist
    /// frequency).
    Accurate,
    /// MIL-HDBK-1797 rational approximations (as JSBSim and MATLAB).
    MilHdbk1797,
}

/// How SDG makes p, q and r.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SdgRotaryArg {
    /// Rotary gust trains of their own: kurtosis as asked, MIL-F-8785C p, q, r variances.
    GradientTrains,
    /// The paper's: independent trains at each wingtip, q by Eq. 17 (kurtosis 4 for 5,
    /// variance 2σ²/b²).
    PaperWingtips,
}

pub fn run(a: &TurbulenceArgs, seed: u64) -> CliResult {
    if !(a.airspeed_m_s.is_finite() && (0.0..=1000.0).contains(&a.airspeed_m_s)) {
        return fail(format!("--airspeed-m-s must be within [0, 1000] m/s, got {}", a.airspeed_m_s));
    }
    finite_positive("--duration-s", a.duration_s, "s")?;
    finite_positive("--dt-s", a.dt_s, "s")?;
    if a.dt_s > a.duration_s {
        return fail(format!("--dt-s ({} s) must not exceed --duration-s ({} s)", a.dt_s, a.duration_s));
    }
    for (name, v) in [("--span-m", a.span_m), ("--tail-arm-m", a.tail_arm_m)] {
        if !(v.is_finite() && v > 0.0 && v <= 1000.0) {
            return fail(format!("{name} must be within (0, 1000] m, got {v}"));
        }
    }
    finite_positive("--patch-time-constant-s", a.patch_time_constant_s, "s")?;
    let steps = (a.duration_s / a.dt_s).round();
    if steps > MAX_SAMPLES {
        return fail(format!("--duration-s / --dt-s gives {steps:e} samples; at most {MAX_SAMPLES:e} are allowed"));
    }
    if a.plot.is_some() && steps > MAX_PLOT_SAMPLES {
        return fail(format!(
            "with --plot the record is kept in memory: at most {MAX_PLOT_SAMPLES:e} samples, got {steps:e}"
        ));
    }
    let steps = steps as usize;
    if let Some(p) = &a.plot {
        plot::check_extension(p)?;
        if steps < MIN_PLOT_SAMPLES {
            return fail(format!(
                "--plot needs at least {MIN_PLOT_SAMPLES} samples (--duration-s / --dt-s), got {steps}"
            ));
        }
    }

    let (intensity, height) = intensity(a)?;
    let kurtosis = match (a.kurtosis, a.intermittency) {
        (Some(k), _) => {
            if !(k.is_finite() && (3.0..=9.0).contains(&k)) {
                return fail(format!("--kurtosis must be within [3, 9] (3 = Gaussian), got {k}"));
            }
            if a.model.0 == TurbulenceKind::M2 && k == 3.0 {
                return fail("--kurtosis must be > 3 for sdg (discrete gusts are never Gaussian), got 3");
            }
            k
        }
        (None, Some(f)) => {
            if a.model.0 != TurbulenceKind::M2 {
                return fail("--intermittency applies to --model m2 (sdg) only; use --kurtosis for the other models");
            }
            SdgCalibration::kurtosis_from_intermittency(f)
                .map_err(|e| CliError(e.to_string().replace("intermittency", "--intermittency")))?
        }
        (None, None) => match a.model.0 {
            TurbulenceKind::M1 | TurbulenceKind::M2 => 5.0,
            _ => 3.0,
        },
    };
    let pitch_gust = match a.pitch_gust {
        PitchGustArg::TailDelay => PitchGust::TailDelay,
        PitchGustArg::MilFilter => {
            if a.model.0 != TurbulenceKind::M1 {
                return fail("--pitch-gust mil-filter applies to --model m1 only");
            }
            PitchGust::MilFilter
        }
    };
    let sdg_rotary = match (a.sdg_rotary, a.model.0) {
        (Some(_), m) if m != TurbulenceKind::M2 => return fail("--sdg-rotary applies to --model m2 (sdg) only"),
        (Some(SdgRotaryArg::PaperWingtips), _) => SdgRotary::PaperWingtips,
        _ => SdgRotary::GradientTrains,
    };
    let settings = TimeDomainSettings {
        sdg_rotary,
        span_m: a.span_m,
        tail_arm_m: a.tail_arm_m,
        kurtosis,
        patch_time_constant_s: a.patch_time_constant_s,
        discretisation: if a.tustin { Discretisation::Tustin } else { Discretisation::Exact },
        pitch_gust,
        von_karman_filter: match a.von_karman_filter {
            VonKarmanFilterArg::Accurate => VonKarmanFilter::Accurate,
            VonKarmanFilterArg::MilHdbk1797 => VonKarmanFilter::MilHdbk1797,
        },
        ..TimeDomainSettings::default()
    };
    let v = a.airspeed_m_s;
    let kind = a.model.0;
    let mut model = kind.build(intensity, settings, v, height, a.dt_s, seed)?;

    let out = Output::reserve(&a.out)?;
    let plot_out = a.plot.as_deref().map(Output::reserve).transpose()?;
    let mut w = out.writer()?;
    let werr = |e: std::io::Error| CliError(format!("cannot write {}: {e}", a.out.display()));
    writeln!(w, "t_s,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s").map_err(werr)?;
    let mut kept: Vec<GustSample> = if a.plot.is_some() { Vec::with_capacity(steps) } else { Vec::new() };
    for k in 0..steps {
        let g =
            model.try_step(v, height, a.dt_s).map_err(|e| CliError(format!("at t = {} s: {e}", k as f64 * a.dt_s)))?;
        let t = (k + 1) as f64 * a.dt_s;
        writeln!(w, "{t},{},{},{},{},{},{}", g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s)
            .map_err(werr)?;
        if a.plot.is_some() {
            kept.push(g);
        }
    }
    w.flush().map_err(werr)?;
    drop(w);
    if let Some(p) = &plot_out {
        psd_plot(p.path(), &kept, kind, &intensity.at_height(height), &settings, v, a.dt_s).map_err(|e| p.named(e))?;
    }
    out.commit()?;
    eprintln!("wrote {steps} samples to {}", a.out.display());
    if let Some(warning) = dropped_gusts_warning(model.dropped_gusts()) {
        eprintln!("{warning}");
    }
    if let Some(p) = plot_out {
        let shown = p.target().display().to_string();
        p.commit()?;
        eprintln!("wrote {shown}");
    }
    Ok(())
}

/// The warning printed when a discrete-gust model could not represent some gust elements
/// (a full ramp buffer: expected never), `None` when it represented all.
pub(crate) fn dropped_gusts_warning(dropped: u64) -> Option<String> {
    (dropped > 0).then(|| {
        format!(
            "warning: {dropped} gust element(s) were dropped (a ramp buffer was full); the record lacks them and its variance is low"
        )
    })
}

fn intensity(a: &TurbulenceArgs) -> CliResult<(Intensity, f64)> {
    match (a.height_m, a.sigma_m_s, a.length_scale_m) {
        (Some(h), None, None) => {
            if !(h.is_finite() && h >= 0.0) {
                return fail(format!("--height-m must be a finite height above ground ≥ 0 m, got {h}"));
            }
            let i = match a.height_model {
                ProfileModel::MilF8785c => {
                    if h > MilF8785c::TABLE_TOP_M {
                        return fail(format!(
                            "--height-m must be within [0, {:.1}] m for MIL-F-8785C, got {h}",
                            MilF8785c::TABLE_TOP_M
                        ));
                    }
                    let sev = match a.severity.unwrap_or(SeverityArg::Moderate) {
                        SeverityArg::Light => Severity::Light,
                        SeverityArg::Moderate => Severity::Moderate,
                        SeverityArg::Severe => Severity::Severe,
                    };
                    // the form follows the model (the rule the scenarios use too)
                    Intensity::Mil(MilF8785c::new(sev, a.model.0.spectrum_form()))
                }
                ProfileModel::Esdu85020 => {
                    if let Some(s) = a.severity {
                        return fail(format!(
                            "--severity {} applies to --height-model mil-f-8785c only: ESDU 85020 sets σ from the surface wind and roughness, not a severity",
                            s.to_possible_value().map(|v| v.get_name().to_string()).unwrap_or_default()
                        ));
                    }
                    let e = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians())?;
                    let (lo, hi) = e.valid_heights_m();
                    if h < lo || h > hi {
                        return fail(format!(
                            "--height-m must be within [{lo:.2}, {hi:.1}] m for ESDU 85020 (z0 = 0.03 m, 8 m/s at 10 m), got {h}"
                        ));
                    }
                    Intensity::Esdu(e)
                }
            };
            Ok((i, h))
        }
        (None, Some(s), Some(l)) => {
            if !(s.is_finite() && s > 0.0 && s <= 100.0) {
                return fail(format!("--sigma-m-s must be within (0, 100] m/s, got {s}"));
            }
            if !(l.is_finite() && (1.0..=1e5).contains(&l)) {
                return fail(format!("--length-scale-m must be within [1, 1e5] m, got {l}"));
            }
            Ok((Intensity::Fixed(TurbulenceScales::isotropic(s, l)?), 300.0))
        }
        _ => fail("give either --height-m (σ and L from the height model) or both --sigma-m-s and --length-scale-m"),
    }
}

/// A Welch estimate averaged over log-spaced bands (12 per decade): (centre frequency,
/// density, lower and upper 95 % bounds). A band of m bins of a K-segment estimate (50 %
/// Hann overlap: about 1.89 K χ² degrees of freedom per bin, Welch 1967) has ν ≈ 1.89 K m;
/// the bounds are ν S / χ²_ν(0.975) and ν S / χ²_ν(0.025) with the Wilson–Hilferty quantiles.
fn smoothed(p: &squall::stats::series::Psd) -> Vec<(f64, f64, f64, f64)> {
    let nu0 = 1.89 * p.segments.max(1) as f64;
    let chi2 = |nu: f64, z: f64| nu * (1.0 - 2.0 / (9.0 * nu) + z * (2.0 / (9.0 * nu)).sqrt()).powi(3);
    let r = 10f64.powf(1.0 / 12.0);
    let pts: Vec<(f64, f64)> = p
        .frequencies_hz
        .iter()
        .zip(&p.density)
        .skip(1)
        .filter(|(f, d)| **f > 0.0 && d.is_finite())
        .map(|(f, d)| (*f, *d))
        .collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < pts.len() {
        let edge = pts[k].0 * r;
        let start = k;
        while k < pts.len() && (k == start || pts[k].0 < edge) {
            k += 1;
        }
        let band = &pts[start..k];
        let m = band.len() as f64;
        let f = (band.iter().map(|b| b.0.ln()).sum::<f64>() / m).exp();
        let d = band.iter().map(|b| b.1).sum::<f64>() / m;
        let nu = nu0 * m;
        out.push((f, d, nu * d / chi2(nu, 1.96), nu * d / chi2(nu, -1.96).max(1e-12)));
    }
    out
}

/// Reads one component of a gust sample.
type Getter = fn(&GustSample) -> f64;

pub(crate) fn psd_plot(
    path: &std::path::Path,
    r: &[GustSample],
    kind: TurbulenceKind,
    scales: &TurbulenceScales,
    settings: &TimeDomainSettings,
    v: f64,
    dt: f64,
) -> CliResult {
    let comps: [(Component, &str, &str, Getter); 6] = [
        (Component::U, "u_G", "m²/s²/Hz", |g| g.u_m_s),
        (Component::V, "v_G", "m²/s²/Hz", |g| g.v_m_s),
        (Component::W, "w_G", "m²/s²/Hz", |g| g.w_m_s),
        (Component::P, "p_G", "rad²/s²/Hz", |g| g.p_rad_s),
        (Component::Q, "q_G", "rad²/s²/Hz", |g| g.q_rad_s),
        (Component::R, "r_G", "rad²/s²/Hz", |g| g.r_rad_s),
    ];
    let seg = (r.len() / 16).clamp(16, 1 << 14).next_power_of_two().min(r.len());
    if r.len() < MIN_PLOT_SAMPLES {
        return fail(format!("--plot needs at least {MIN_PLOT_SAMPLES} samples (--duration-s / --dt-s)"));
    }
    let fs = 1.0 / dt;
    let mut panels = Vec::new();
    // the band-limited von Kármán filters differ from the exact spectrum near the Nyquist
    // frequency (and within their ±2.7 % fit): both are drawn
    let own_filter = kind == TurbulenceKind::VonKarman
        && settings.von_karman_filter == squall::turbulence::VonKarmanFilter::Accurate;
    for (c, name, unit, get) in comps {
        let x: Vec<f64> = r.iter().map(get).collect();
        let p = welch_psd(&x, fs, seg, seg / 2, Window::Hann)?;
        let sm = smoothed(&p);
        let f: Vec<f64> = sm.iter().map(|b| b.0).collect();
        let th: Vec<f64> = f
            .iter()
            .map(|f| sampled_model_psd_per_hz(kind, c, scales, settings, v, *f, dt).unwrap_or(f64::NAN))
            .collect();
        let band_x: Vec<f64> = f.iter().chain(f.iter().rev()).copied().collect();
        let band_y: Vec<f64> = sm.iter().map(|b| b.2).chain(sm.iter().rev().map(|b| b.3)).collect();
        let mut series = vec![
            Series { label: "95 % confidence".into(), x: band_x, y: band_y, style: Style::Band(0) },
            Series {
                label: "Welch, smoothed".into(),
                x: f.clone(),
                y: sm.iter().map(|b| b.1).collect(),
                style: Style::Line(0),
            },
        ];
        if own_filter {
            let own: Vec<f64> = f
                .iter()
                .map(|f| {
                    squall::turbulence::accurate_von_karman_psd_per_hz(c, scales, v, settings.span_m, dt, *f)
                        .unwrap_or(f64::NAN)
                })
                .collect();
            series.push(Series { label: "exact von Kármán".into(), x: f.clone(), y: th, style: Style::Theory });
            series.push(Series { label: "the filters' own PSD".into(), x: f, y: own, style: Style::Dashed(1) });
        } else {
            series.push(Series { label: "theory".into(), x: f, y: th, style: Style::Theory });
        }
        panels.push(Panel {
            title: name.to_string(),
            x_label: "frequency f (Hz)".into(),
            y_label: format!("PSD ({unit})"),
            series,
            log_x: true,
            log_y: true,
        });
    }
    let title = format!(
        "turbulence --model {}: V = {v} m/s, σ_w = {:.2} m/s, L_w = {:.0} m, kurtosis {}",
        kind.name(),
        scales.sigma_w_m_s,
        scales.length_w_m,
        settings.kurtosis
    ) + if own_filter {
        "; red dashed: the filters' own PSD (band-limited, within 2.7 % of the exact)"
    } else {
        ""
    };
    plot::draw(path, &title, &panels, 3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::args::{Cli, Command};
    use clap::Parser;
    use squall::profile::SpectrumForm;
    use squall_sim::scenario::TurbulenceConfig;

    /// One rule for the MIL-F-8785C length scales: at 900 m (above 2000 ft, where the
    /// Dryden and von Kármán scales differ: 1750 ft vs 2500 ft) `squall turbulence` and a
    /// scenario with `intensity = "mil-moderate"` give the same σ and L for each model.
    #[test]
    fn cli_and_scenario_use_the_same_mil_scales() {
        let h = 900.0;
        let (dry, vk) = (
            MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden).at_height(h),
            MilF8785c::new(Severity::Moderate, SpectrumForm::VonKarman).at_height(h),
        );
        assert!((vk.length_w_m - dry.length_w_m).abs() > 100.0, "the forms must differ here");
        for (cli, scenario, want) in
            [("dryden", "dryden", dry), ("von-karman", "von-karman", vk), ("m1", "m1", dry), ("sdg", "m2", dry)]
        {
            let parsed =
                Cli::try_parse_from(["squall", "turbulence", "--model", cli, "--height-m", "900", "--out", "x.csv"])
                    .unwrap();
            let Command::Turbulence(a) = parsed.command else { panic!("not a turbulence command") };
            let (i, _) = intensity(&a).unwrap();
            let t: TurbulenceConfig =
                serde_json::from_str(&format!("{{\"model\": \"{scenario}\", \"intensity\": \"mil-moderate\"}}"))
                    .unwrap();
            let s = t.intensity(8.0).unwrap();
            assert_eq!(i.at_height(h), s.at_height(h), "{cli} vs {scenario}");
            assert_eq!(i.at_height(h), want, "{cli}");
        }
        // (the scenario's rule for the boxes)
        for m in ["m3", "m4"] {
            let t: TurbulenceConfig =
                serde_json::from_str(&format!("{{\"model\": \"{m}\", \"intensity\": \"mil-moderate\"}}")).unwrap();
            assert_eq!(t.intensity(8.0).unwrap().at_height(h), vk, "{m}");
        }
    }

    #[test]
    fn dropped_gusts_are_reported() {
        assert_eq!(dropped_gusts_warning(0), None);
        let w = dropped_gusts_warning(3).unwrap();
        assert!(w.starts_with("warning: 3 gust element(s) were dropped"), "{w}");
    }
}
