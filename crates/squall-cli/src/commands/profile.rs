//! `squall profile`: σ and L per component and the mean wind at one height.

use crate::args::{ProfileModel, SeverityArg};
use crate::error::{CliResult, fail};
use clap::{Args, ValueEnum};
use squall::profile::{
    Esdu85020, MeanWindLaw, MeanWindProfile, MilF8785c, Severity, SpectrumForm, TurbulenceProfile, counihan_exponent,
};

/// `squall profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Height above ground level, m (finite, ≥ 0).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub height_m: f64,
    /// Intensity and scale model.
    #[arg(long, value_enum, default_value_t = ProfileModel::MilF8785c)]
    pub model: ProfileModel,
    /// MIL-F-8785C severity (sets W20 and the exceedance curve) [default: moderate]; not
    /// with --model esdu-85020.
    #[arg(long, value_enum)]
    pub severity: Option<SeverityArg>,
    /// MIL-F-8785C: W20, wind speed at 20 ft that sets the low-altitude intensity, m/s
    /// (overrides the severity's value; within [0, 100]).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub w20_m_s: Option<f64>,
    /// MIL-F-8785C: spectral form the length scales are for.
    #[arg(long, value_enum, default_value_t = FormArg::Dryden)]
    pub form: FormArg,
    /// Mean wind speed at the reference height, m/s (the paper: 8 m/s at 10 m).
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub reference_wind_m_s: f64,
    /// Reference height of the mean wind, m.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub reference_height_m: f64,
    /// Surface roughness length z0, m (ESDU 85020, log law, Counihan exponent).
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    pub roughness_length_m: f64,
    /// Latitude for ESDU 85020's Coriolis parameter, degrees (|φ| within [5, 90]).
    #[arg(long, default_value_t = 43.7, allow_negative_numbers = true)]
    pub latitude_deg: f64,
    /// Mean-wind law [default: power-law with --model mil-f-8785c, esdu-85020 with
    /// --model esdu-85020].
    #[arg(long, value_enum)]
    pub mean_wind: Option<MeanWindArg>,
    /// Power-law exponent α (default: Counihan's relation for z0); with --mean-wind
    /// power-law only.
    #[arg(long, allow_negative_numbers = true)]
    pub exponent: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Spectral form for the MIL-F-8785C scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormArg {
    /// Dryden (L = 1750 ft above 2000 ft).
    Dryden,
    /// von Kármán (L = 2500 ft above 2000 ft).
    VonKarman,
}

/// Mean-wind law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MeanWindArg {
    /// U = U_ref (h/h_ref)^α, α from Counihan's relation with z0 unless --exponent is given.
    PowerLaw,
    /// U = U_ref ln(h/z0)/ln(h_ref/z0).
    LogLaw,
    /// ESDU 85020 log-linear profile.
    #[value(name = "esdu-85020")]
    Esdu85020,
}

pub fn run(a: &ProfileArgs) -> CliResult {
    let h = a.height_m;
    if !(h.is_finite() && h >= 0.0) {
        return fail(format!("--height-m must be a finite height above ground ≥ 0 m, got {h}"));
    }
    let (scales, model_desc) = match a.model {
        ProfileModel::MilF8785c => {
            if h > MilF8785c::TABLE_TOP_M {
                return fail(format!(
                    "--height-m must be within [0, {:.1}] m for MIL-F-8785C (its exceedance table ends at 80000 ft), got {h}",
                    MilF8785c::TABLE_TOP_M
                ));
            }
            let severity = match a.severity.unwrap_or(SeverityArg::Moderate) {
                SeverityArg::Light => Severity::Light,
                SeverityArg::Moderate => Severity::Moderate,
                SeverityArg::Severe => Severity::Severe,
            };
            let form = match a.form {
                FormArg::Dryden => SpectrumForm::Dryden,
                FormArg::VonKarman => SpectrumForm::VonKarman,
            };
            let mut m = MilF8785c::new(severity, form);
            if let Some(w20) = a.w20_m_s {
                m = MilF8785c::try_custom(w20, m.exceedance(), form)
                    .map_err(|e| cli_name(e, "wind_at_20_ft_m_s", "--w20-m-s"))?;
            }
            (
                m.at_height(h),
                format!(
                    "MIL-F-8785C, {} turbulence, {} form, W20 = {:.3} m/s",
                    format!("{:?}", a.severity.unwrap_or(SeverityArg::Moderate)).to_lowercase(),
                    match a.form {
                        FormArg::Dryden => "Dryden",
                        FormArg::VonKarman => "von Kármán",
                    },
                    m.wind_at_20_ft_m_s()
                ),
            )
        }
        ProfileModel::Esdu85020 => {
            for (given, opt) in [(a.severity.is_some(), "--severity"), (a.w20_m_s.is_some(), "--w20-m-s")] {
                if given {
                    return fail(format!(
                        "{opt} applies to --model mil-f-8785c only: ESDU 85020 sets σ from --reference-wind-m-s and --roughness-length-m"
                    ));
                }
            }
            let e = esdu(a)?;
            let (lo, hi) = e.valid_heights_m();
            if h < lo || h > hi {
                return fail(format!(
                    "--height-m must be within [{lo:.2}, {hi:.1}] m for ESDU 85020 with these parameters (boundary-layer depth {:.1} m), got {h}",
                    e.depth_m()
                ));
            }
            (
                e.at_height(h),
                format!(
                    "ESDU 85020, z0 = {} m, u* = {:.4} m/s, depth {:.1} m",
                    a.roughness_length_m,
                    e.friction_velocity_m_s(),
                    e.depth_m()
                ),
            )
        }
    };
    let mean_wind = a.mean_wind.unwrap_or(match a.model {
        ProfileModel::MilF8785c => MeanWindArg::PowerLaw,
        ProfileModel::Esdu85020 => MeanWindArg::Esdu85020,
    });
    if a.exponent.is_some() && mean_wind != MeanWindArg::PowerLaw {
        return fail(format!(
            "--exponent applies to --mean-wind power-law only, not {} (which has no exponent)",
            if mean_wind == MeanWindArg::LogLaw { "log-law" } else { "esdu-85020" }
        ));
    }
    if mean_wind == MeanWindArg::LogLaw {
        check_z0(a.roughness_length_m)?;
        if h < a.roughness_length_m {
            return fail(format!(
                "--height-m {h} m is below the roughness length z0 = {} m (--roughness-length-m), where the log law is undefined (it would give a reversed wind)",
                a.roughness_length_m
            ));
        }
    }
    let law = match mean_wind {
        MeanWindArg::PowerLaw => {
            let exponent = match a.exponent {
                Some(x) => x,
                None => {
                    check_z0(a.roughness_length_m)?;
                    counihan_exponent(a.roughness_length_m)
                }
            };
            MeanWindLaw::PowerLaw { exponent }
        }
        MeanWindArg::LogLaw => MeanWindLaw::LogLaw { roughness_length_m: a.roughness_length_m },
        MeanWindArg::Esdu85020 => MeanWindLaw::Esdu85020 {
            // checked here too: --mean-wind esdu-85020 may come with --model mil-f-8785c
            latitude_rad: {
                check_latitude(a.latitude_deg)?;
                a.latitude_deg.to_radians()
            },
            roughness_length_m: a.roughness_length_m,
        },
    };
    let wind = MeanWindProfile::new(a.reference_wind_m_s, a.reference_height_m, law, 0.0).map_err(cli_names)?;
    let (u, shear) = wind.speed_and_shear(h);
    let law_desc = match law {
        MeanWindLaw::PowerLaw { exponent } => format!("power law, exponent {exponent:.4}"),
        MeanWindLaw::LogLaw { roughness_length_m } => format!("log law, z0 = {roughness_length_m} m"),
        MeanWindLaw::Esdu85020 { .. } => "ESDU 85020 log-linear law".to_string(),
    };
    if a.json {
        let v = serde_json::json!({
            "height_m": h,
            "model": model_desc,
            "sigma_u_m_s": scales.sigma_u_m_s, "sigma_v_m_s": scales.sigma_v_m_s, "sigma_w_m_s": scales.sigma_w_m_s,
            "length_u_m": scales.length_u_m, "length_v_m": scales.length_v_m, "length_w_m": scales.length_w_m,
            "mean_wind_m_s": u, "mean_wind_shear_per_s": shear, "mean_wind_law": law_desc,
        });
        println!("{}", serde_json::to_string_pretty(&v).expect("a JSON value always serialises"));
        return Ok(());
    }
    println!("height {h} m above ground — {model_desc}");
    println!("{:<10} {:>12} {:>16}", "component", "sigma_m_s", "length_scale_m");
    for (c, s, l) in [
        ("u", scales.sigma_u_m_s, scales.length_u_m),
        ("v", scales.sigma_v_m_s, scales.length_v_m),
        ("w", scales.sigma_w_m_s, scales.length_w_m),
    ] {
        println!("{c:<10} {s:>12.4} {l:>16.2}");
    }
    println!(
        "mean wind {u:.3} m/s, shear dU/dh {shear:.5} 1/s ({law_desc}; {} m/s at {} m)",
        a.reference_wind_m_s, a.reference_height_m
    );
    Ok(())
}

fn esdu(a: &ProfileArgs) -> CliResult<Esdu85020> {
    check_latitude(a.latitude_deg)?;
    Esdu85020::new(a.roughness_length_m, a.reference_wind_m_s, a.reference_height_m, a.latitude_deg.to_radians())
        .map_err(cli_names)
}

/// ESDU 85020's Coriolis parameter needs |φ| within [5°, 90°]; said in the degrees given.
fn check_latitude(deg: f64) -> CliResult {
    if !(deg.is_finite() && (5.0..=90.0).contains(&deg.abs())) {
        return fail(format!(
            "--latitude-deg must be within [5, 90] degrees north or south (|φ| ≥ 5°: ESDU 85020's Coriolis parameter vanishes at the equator), got {deg}"
        ));
    }
    Ok(())
}

fn check_z0(z0: f64) -> CliResult {
    if !(z0.is_finite() && z0 > 0.0 && z0 <= 2.0) {
        return fail(format!("--roughness-length-m must be finite, within (0, 2] m, got {z0}"));
    }
    Ok(())
}

/// Rename library parameter names to the CLI's option names in an error message.
fn cli_names(e: squall::Error) -> crate::error::CliError {
    let mut msg = e.to_string();
    for (lib, opt) in [
        ("roughness_length_m", "--roughness-length-m"),
        ("reference_speed_m_s", "--reference-wind-m-s"),
        ("reference_height_m", "--reference-height-m"),
        ("latitude_rad", "--latitude-deg (converted to rad)"),
        ("exponent", "--exponent"),
    ] {
        msg = msg.replace(lib, opt);
    }
    crate::error::CliError(msg)
}

fn cli_name(e: squall::Error, lib: &str, opt: &str) -> crate::error::CliError {
    crate::error::CliError(e.to_string().replace(lib, opt))
}
