//! The `[atmosphere]` section of a scenario file (TOML), as plain data. Every key carries
//! its unit in its name; unknown keys are errors. [`super::PreparedAtmosphere`] turns it
//! into fields and gust sources, checking every value against its stated range.

use crate::downburst::CoreModel;
use crate::profile::{Esdu85020, MilF8785c, Severity, SpectrumForm, TurbulenceScales};
use crate::turbulence::{Intensity, PitchGust, SdgRotary, VonKarmanFilter};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// `[atmosphere]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AtmosphereConfig {
    /// Mean wind with height.
    pub mean_wind: Option<MeanWindConfig>,
    /// Continuous turbulence.
    pub turbulence: Option<TurbulenceConfig>,
    /// Downburst cells (`[[atmosphere.downburst]]`).
    pub downburst: Vec<DownburstConfig>,
    /// Measured gridded wind (`[atmosphere.grid]`).
    pub grid: Option<GridConfig>,
    /// Discrete gusts (`[[atmosphere.gust]]`: MIL-F-8785C 1 − cosine or ramp, see
    /// [`crate::gust`]).
    pub gust: Vec<crate::gust::DiscreteGust>,
}

/// `[atmosphere.mean_wind]`: power law (the paper: 8 m/s at 10 m, on a reciprocal heading
/// to the runway, Counihan's exponent for open country).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeanWindConfig {
    /// Speed at the reference height, m/s.
    pub speed_m_s: f64,
    /// Reference height, m.
    pub reference_height_m: f64,
    /// Power-law exponent (default Counihan's for z0 = 0.03 m: 0.1309).
    pub exponent: Option<f64>,
    /// Direction the wind blows from, rad clockwise from north (default: the runway
    /// heading, i.e. a headwind on the approach).
    pub from_direction_rad: Option<f64>,
}

impl Default for MeanWindConfig {
    fn default() -> Self {
        Self { speed_m_s: 8.0, reference_height_m: 10.0, exponent: None, from_direction_rad: None }
    }
}

/// Turbulence model choice: the library's one model enum (the `model` key).
pub use crate::turbulence::TurbulenceKind;

/// Intensity and scale source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntensityKind {
    /// ESDU 85020 (the paper: "the data in Ref. 16"), with the mean-wind speed at 10 m,
    /// z0 = 0.03 m, latitude 43.7° (Toronto).
    #[default]
    Esdu,
    /// MIL-F-8785C light.
    MilLight,
    /// MIL-F-8785C moderate.
    MilModerate,
    /// MIL-F-8785C severe.
    MilSevere,
    /// Fixed `sigma_m_s` and `length_scale_m`.
    Fixed,
    /// ESDU 85020 outside downbursts, plus the turbulence that each downburst's shear
    /// produces ([`super::ShearProducedGusts`]): `σ² = σ_ESDU²(h) + (c_σ ℓ S)²`, with S
    /// the strain rate of the cells' flow at the aircraft and ℓ a Blackadar mixing length.
    Downburst,
}

/// `[atmosphere.turbulence]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// Model.
    pub model: TurbulenceKind,
    /// Intensity source.
    #[serde(default)]
    pub intensity: IntensityKind,
    /// σ for fixed intensity, m/s.
    #[serde(default = "one")]
    pub sigma_m_s: f64,
    /// L for fixed intensity and for the M3/M4 box, m.
    #[serde(default = "three_hundred")]
    pub length_scale_m: f64,
    /// Kurtosis of the σ(t) modulation (the paper: 5).
    #[serde(default = "five")]
    pub kurtosis: f64,
    /// σ(t) time constant, s.
    #[serde(default = "sixty")]
    pub patch_time_constant_s: f64,
    /// Pitch gust method for M1 (M2's follows `sdg_rotary`).
    #[serde(default)]
    pub pitch_gust: PitchGust,
    /// von Kármán shaping filters: "accurate" (default, the exact spectrum up to the
    /// frame's Nyquist frequency) or "mil-hdbk1797" (the rational approximations of
    /// JSBSim and MATLAB).
    #[serde(default)]
    pub von_karman_filter: VonKarmanFilter,
    /// How M2 makes p, q, r: "gradient-trains" (default: kurtosis as asked, MIL-F-8785C
    /// variances) or "paper-wingtips" (the paper's independent wingtip trains).
    #[serde(default)]
    pub sdg_rotary: SdgRotary,
    /// M3/M4 box points (x, y, z).
    #[serde(default = "box_n")]
    pub box_points: [usize; 3],
    /// M3/M4 box spacing, m.
    #[serde(default = "box_spacing")]
    pub box_spacing_m: [f64; 3],
    /// M3/M4 box energy spectrum: "von-karman" (default, the paper's) or "dryden".
    #[serde(default)]
    pub box_spectrum: crate::field3d::BoxSpectrum,
    /// M3/M4: average the tensor over the wavenumber cells near the origin (boxes narrow
    /// across, width ~ L): "auto" (default: wherever it moves a component's variance by more
    /// than 1 % of σ²), "on"/`true`, "off"/`false`.
    #[serde(default)]
    pub box_low_wavenumber_correction: crate::field3d::LowWavenumberCorrection,
    /// M3/M4 sampling: "trilinear" (default) or "tricubic" (C¹: continuous gust rates).
    #[serde(default)]
    pub box_interpolation: crate::field3d::BoxInterpolation,
    /// `intensity = "downburst"`: Blackadar's asymptotic mixing length λ in
    /// `1/ℓ = 1/(κh) + 1/λ`, m (default 30 m).
    #[serde(default = "thirty")]
    pub downburst_mixing_length_m: f64,
}

fn thirty() -> f64 {
    30.0
}

fn one() -> f64 {
    1.0
}
fn three_hundred() -> f64 {
    300.0
}
fn five() -> f64 {
    5.0
}
fn sixty() -> f64 {
    60.0
}
fn box_n() -> [usize; 3] {
    [4096, 32, 32]
}
fn box_spacing() -> [f64; 3] {
    [10.0, 10.0, 10.0]
}
fn yes() -> bool {
    true
}

/// Ring system of a downburst cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RingModel {
    /// One ring with its ground image.
    SingleRing,
    /// Eq. 18's three concentric rings with their images.
    TripleRing,
}

/// `[[atmosphere.downburst]]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DownburstConfig {
    /// Ring system.
    pub model: RingModel,
    /// Ring radius (reference radius r0 for the triple ring), m.
    pub radius_m: f64,
    /// Ring-plane height, m.
    pub height_m: f64,
    /// Circulation (Γ_ref for the triple ring), m²/s; positive is a downburst.
    pub circulation_m2_s: f64,
    /// Core model.
    #[serde(default)]
    pub core: CoreModel,
    /// Core radius (of r0 for the triple ring), m (default 0.1 × min(radius, height), the fraction `squall downburst fit` uses).
    pub core_radius_m: Option<f64>,
    /// Cell centre, distance along the runway direction from the threshold, m (with
    /// `centre_cross_m`; or place the cell in F_E with `centre_north_m`, `centre_east_m`).
    #[serde(default)]
    pub centre_along_m: Option<f64>,
    /// Cell centre, distance right of the extended centreline, m (default 0).
    #[serde(default)]
    pub centre_cross_m: Option<f64>,
    /// Cell centre in F_E (x north of the F_E origin), m: with `centre_east_m`, instead of
    /// the runway-axis placement.
    #[serde(default)]
    pub centre_north_m: Option<f64>,
    /// Cell centre in F_E (y east of the F_E origin), m.
    #[serde(default)]
    pub centre_east_m: Option<f64>,
    /// Sample through a constant-cost look-up table (default) or exactly.
    #[serde(default = "yes")]
    pub lookup_table: bool,
}

/// Grid file kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GridKind {
    /// 2-D vertical section (s, height → along-track and vertical wind), placed along the
    /// approach from `origin_along_m`.
    VerticalSection,
    /// 3-D grid over north, east, height.
    Grid3d,
}

/// `[atmosphere.grid]`: measured wind played back by interpolation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    /// Kind.
    pub kind: GridKind,
    /// File (CSV, or NetCDF-3 with `.nc`), relative to the scenario file.
    pub path: PathBuf,
    /// For a vertical section: where s = 0 lies, along the runway direction, m.
    #[serde(default)]
    pub origin_along_m: f64,
}

#[derive(Deserialize)]
struct AtmosphereDoc {
    #[serde(default)]
    atmosphere: AtmosphereConfig,
}

impl AtmosphereConfig {
    /// The `[atmosphere]` section of a scenario file's text (other sections ignored; an
    /// absent section is still air). Unknown keys inside it are errors naming the key and
    /// line of `origin`.
    pub fn from_scenario_toml(text: &str, origin: &str) -> crate::error::Result<Self> {
        let c =
            toml::from_str::<AtmosphereDoc>(text).map(|d| d.atmosphere).map_err(|e| toml_error(text, origin, &e))?;
        c.check_keys_apply(text, origin)?;
        Ok(c)
    }

    /// Refuse keys that the chosen model ignores (given, they would be silently unused):
    /// the `box_*` keys of `[atmosphere.turbulence]` apply to the M3/M4 boxes only. `text`
    /// is the scenario the config was parsed from, for the key's line.
    pub fn check_keys_apply(&self, text: &str, origin: &str) -> crate::error::Result<()> {
        let Some(t) = &self.turbulence else { return Ok(()) };
        if matches!(t.model, TurbulenceKind::M3 | TurbulenceKind::M4) {
            return Ok(());
        }
        let table: toml::Table = text.parse().map_err(|e| toml_error(text, origin, &e))?;
        let turb = table.get("atmosphere").and_then(|a| a.get("turbulence")).and_then(|t| t.as_table());
        for key in ["box_points", "box_spacing_m", "box_spectrum", "box_low_wavenumber_correction", "box_interpolation"]
        {
            if turb.is_some_and(|t| t.contains_key(key)) {
                return Err(crate::error::Error::Invalid(format!(
                    "{origin}{}: [atmosphere.turbulence] {key} applies to model = \"m3\" or \"m4\" (the 3-D boxes) only, not {:?}; remove it",
                    key_line(text, "atmosphere.turbulence", key).map(|l| format!(" at line {l}")).unwrap_or_default(),
                    t.model
                )));
            }
        }
        Ok(())
    }
}

/// The 1-based line of `key = …` in the `[section]` table of the TOML `text`, when it is
/// written there in the usual form (a header line, then the key at the start of a line).
pub fn key_line(text: &str, section: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if let Some(h) = l.strip_prefix('[') {
            current = h.trim_start_matches('[').split(']').next().unwrap_or("").trim().to_string();
            continue;
        }
        if current == section
            && let Some(rest) = l.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            return Some(i + 1);
        }
    }
    None
}

/// A TOML error as squall reports it: the file, the line, the message, and a hint when a
/// key is unknown (squall's keys carry SI units in their names).
pub fn toml_error(text: &str, origin: &str, e: &toml::de::Error) -> crate::error::Error {
    let msg = e.message().to_string();
    let hint = if msg.contains("unknown field") {
        " (squall's keys carry SI units in their names, e.g. `_m`, `_m_s`, `_rad`, `_s`, `_kg`)"
    } else {
        ""
    };
    let line = e.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    crate::error::Error::Parse { origin: origin.to_string(), line, message: format!("{msg}{hint}") }
}

impl TurbulenceConfig {
    /// The MIL-F-8785C spectral form whose length scales this model uses — the form
    /// follows the model: [`TurbulenceKind::spectrum_form`] for the time-domain models
    /// (the rule `squall turbulence` uses too), the box spectrum for M3/M4 (von Kármán
    /// unless `box_spectrum = "dryden"`).
    pub fn spectrum_form(&self) -> SpectrumForm {
        if self.model.is_time_domain() { self.model.spectrum_form() } else { self.box_spectrum.spectrum_form() }
    }

    /// The intensity and scale source, with `surface_wind_m_s` at 10 m for ESDU 85020
    /// (z0 = 0.03 m, latitude 43.7°, Toronto, as the paper's data).
    pub fn intensity(&self, surface_wind_m_s: f64) -> crate::error::Result<Intensity> {
        let form = self.spectrum_form();
        Ok(match self.intensity {
            IntensityKind::Esdu | IntensityKind::Downburst => {
                Intensity::Esdu(Esdu85020::new(0.03, surface_wind_m_s, 10.0, 43.7f64.to_radians())?)
            }
            IntensityKind::MilLight => Intensity::Mil(MilF8785c::new(Severity::Light, form)),
            IntensityKind::MilModerate => Intensity::Mil(MilF8785c::new(Severity::Moderate, form)),
            IntensityKind::MilSevere => Intensity::Mil(MilF8785c::new(Severity::Severe, form)),
            IntensityKind::Fixed => Intensity::Fixed(TurbulenceScales::isotropic(self.sigma_m_s, self.length_scale_m)?),
        })
    }
}
