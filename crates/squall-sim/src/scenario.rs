//! Scenario files (TOML). Every key carries its unit in its name; unknown keys are errors
//! (a `speed_kt` where `speed_m_s` is expected is reported with the key and the file), so
//! a typo never silently falls back to a default.
//!
//! ```toml
//! name = "SR1"
//! seed = 1
//! [task]
//! kind = "approach"            # or "full" (zones 1–7, with its geometry keys)
//! start_distance_m = 9000
//! [pilot]
//! model = "pilot-like"         # or "autopilot-like"
//! [pilot.recovery]
//! trigger = "rule"             # "never", "rule", "at-time"
//! [pilot.population]           # each seed an individual pilot (crate::population);
//! delay_s = [0.2, 0.45]        #   ranges [low, high] default to published values
//! [atmosphere.mean_wind]
//! speed_m_s = 8.0              # at reference_height_m, power law, from the runway heading
//! [atmosphere.turbulence]
//! model = "m1"                 # m1, m2, m3, m4, dryden, von-karman
//! kurtosis = 5.0
//! [[atmosphere.downburst]]
//! model = "single-ring"        # or "triple-ring" (Eq. 18)
//! radius_m = 1000.0
//! height_m = 500.0
//! circulation_m2_s = 25000.0
//! centre_along_m = -3500.0
//! ```
//! The sections `[aircraft]`, `[ils]` and `[sim]` override the defaults of
//! [`AircraftData`], [`IlsGeometry`] and [`SimSettings`] key by key.

use crate::aircraft::{Aircraft, AircraftData};
use crate::pilot::{PilotGains, Recovery};
use crate::sim::{SimError, SimSettings, Simulation};
use crate::task::{IlsGeometry, Task, TaskKind};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use squall::downburst::CoreModel;
use squall::error::{Error, Result, require_within};
use squall::turbulence::{PitchGust, SdgRotary, VonKarmanFilter};
use std::path::{Path, PathBuf};

/// A complete scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name (used in reports and campaign tables).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Master seed; every noise source draws from its own named stream of it.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Aircraft data overrides.
    #[serde(default)]
    pub aircraft: AircraftData,
    /// Runway and ILS.
    #[serde(default)]
    pub ils: IlsGeometry,
    /// The task.
    #[serde(default)]
    pub task: TaskKind,
    /// Run settings.
    #[serde(default)]
    pub sim: SimSettings,
    /// The pilot.
    #[serde(default)]
    pub pilot: PilotConfig,
    /// The atmosphere.
    #[serde(default)]
    pub atmosphere: AtmosphereConfig,
}

fn default_seed() -> u64 {
    1
}

/// Pilot model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PilotModel {
    /// aircraft-747.md §3.2 pilot-like gains with a 0.3 s delay.
    #[default]
    PilotLike,
    /// The tighter autopilot-like gains.
    AutopilotLike,
}

/// `[pilot]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PilotConfig {
    /// Gain set.
    pub model: PilotModel,
    /// A full gains table replacing the model's set (starts from the pilot-like defaults).
    pub gains: Option<PilotGains>,
    /// Per-seed relative variation of the loop gains and the delay, uniform in ±this
    /// (stream `pilot/gains`): 0 = every seed flies the same pilot.
    pub gain_dispersion: f64,
    /// Recovery law.
    pub recovery: Recovery,
    /// A population of individual pilots (`[pilot.population]`, see
    /// [`crate::population`]): each seed draws its delay, neuromuscular lag, loop gains,
    /// remnant and go-around thresholds from these ranges. Replaces `gain_dispersion`.
    pub population: Option<crate::population::PilotPopulation>,
}

impl Default for PilotConfig {
    fn default() -> Self {
        Self {
            model: PilotModel::PilotLike,
            gains: None,
            gain_dispersion: 0.0,
            recovery: Recovery::default(),
            population: None,
        }
    }
}

impl PilotConfig {
    /// The gains and recovery law of pilot `seed`: the population's individual where a
    /// population is given, else the gains with `gain_dispersion`.
    pub fn pilot_for_seed(&self, seed: u64) -> Result<(PilotGains, Recovery)> {
        match &self.population {
            Some(p) => {
                if self.gain_dispersion > 0.0 {
                    return Err(Error::Invalid(
                        "pilot.gain_dispersion and [pilot.population] both vary the pilots: give one".into(),
                    ));
                }
                Ok(p.individual(seed)?.apply(self.gains_for_seed(seed)?, self.recovery))
            }
            None => Ok((self.gains_for_seed(seed)?, self.recovery)),
        }
    }

    /// The gains for `seed`.
    pub fn gains_for_seed(&self, seed: u64) -> Result<PilotGains> {
        require_within("pilot.gain_dispersion", self.gain_dispersion, 0.0, 0.5, "within [0, 0.5]")?;
        let mut g = self.gains.unwrap_or(match self.model {
            PilotModel::PilotLike => PilotGains::pilot_like(),
            PilotModel::AutopilotLike => PilotGains::autopilot_like(),
        });
        if self.gain_dispersion > 0.0 {
            let mut rng = squall::rng::stream(seed, "pilot/gains");
            let d = self.gain_dispersion;
            let mut f = || 1.0 + d * (2.0 * rng.random::<f64>() - 1.0);
            g.pitch_gain_deg_per_deg *= f();
            g.pitch_rate_gain_deg_per_deg_s *= f();
            g.delay_s *= f();
            g.height_gain_deg_per_m *= f();
            g.height_integral_gain_deg_per_m_s *= f();
            g.sink_rate_gain_deg_per_m_s *= f();
            g.speed_gain_per_m_s *= f();
            g.speed_integral_gain_per_m *= f();
            g.bank_gain_deg_per_deg *= f();
            g.heading_gain_deg_per_deg *= f();
            g.cross_track_gain_deg_per_m *= f();
        }
        Ok(g)
    }
}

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
    /// [`squall::gust`]).
    pub gust: Vec<squall::gust::DiscreteGust>,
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

/// Turbulence model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceKind {
    /// M1, the modulated time-domain model.
    M1,
    /// M2, statistical discrete gusts.
    M2,
    /// M3, 3-D spectral von Kármán, uncorrelated components.
    M3,
    /// M4, 3-D spectral von Kármán with the u–w correlation.
    M4,
    /// MIL-F-8785C Dryden.
    Dryden,
    /// MIL-F-8785C von Kármán.
    VonKarman,
}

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
    pub box_spectrum: squall::field3d::BoxSpectrum,
    /// M3/M4: average the tensor over the wavenumber cells near the origin (boxes narrow
    /// across, width ~ L): "auto" (default: wherever it moves a component's variance by more
    /// than 1 % of σ²), "on"/`true`, "off"/`false`.
    #[serde(default)]
    pub box_low_wavenumber_correction: squall::field3d::LowWavenumberCorrection,
    /// M3/M4 sampling: "trilinear" (default) or "tricubic" (C¹: continuous gust rates).
    #[serde(default)]
    pub box_interpolation: squall::field3d::BoxInterpolation,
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

/// Parse a scenario from TOML text; `origin` names the file in errors.
pub fn parse(text: &str, origin: &str) -> Result<Scenario> {
    toml::from_str::<Scenario>(text).map_err(|e| {
        let msg = e.message().to_string();
        let hint = if msg.contains("unknown field") {
            " (squall's keys carry SI units in their names, e.g. `_m`, `_m_s`, `_rad`, `_s`, `_kg`)"
        } else {
            ""
        };
        let loc = e.span().map(|s| {
            let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
            format!(" at line {line}")
        });
        Error::Invalid(format!("{origin}{}: {msg}{hint}", loc.unwrap_or_default()))
    })
}

/// Read a scenario file.
pub fn load(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Invalid(format!("cannot read scenario {}: {e}", path.display())))?;
    parse(&text, &path.display().to_string())
}

impl Scenario {
    /// Build the simulation for `seed` (overriding the file's seed), resolving grid paths
    /// against `base_dir`.
    pub fn build(&self, seed: u64, base_dir: &Path) -> std::result::Result<Simulation, SimError> {
        let aircraft = Aircraft::new(self.aircraft.clone())?;
        let task = Task::new(self.task, self.ils, self.sim.approach_speed_m_s)?;
        let (p0, _, v0, _) = task.start();
        let (gains, recovery) = self.pilot.pilot_for_seed(seed)?;
        let atmosphere = self.atmosphere.build(&self.ils, &self.aircraft, &self.sim, seed, p0, v0, base_dir)?;
        Ok(Simulation::new(aircraft, atmosphere, gains, recovery, task, self.sim)?.with_remnant_seed(seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::downburst_field;
    use squall::field::{Vec3, WindField};

    /// A downburst placed in F_E by `centre_north_m`/`centre_east_m` is the same field as
    /// one placed along the runway at the point those coordinates name; mixing the two
    /// placements is an error naming both.
    #[test]
    fn downbursts_are_placed_along_the_runway_or_in_f_e() {
        let ils = IlsGeometry::default();
        let base = "model = \"single-ring\"\nradius_m = 1000.0\nheight_m = 500.0\ncirculation_m2_s = 25000.0\n\
                    lookup_table = false\n";
        let along: DownburstConfig =
            toml::from_str(&format!("{base}centre_along_m = -3500.0\ncentre_cross_m = 200.0\n")).unwrap();
        let c = ils.point(-3500.0, 200.0, 0.0);
        let fe: DownburstConfig =
            toml::from_str(&format!("{base}centre_north_m = {}\ncentre_east_m = {}\n", c.x, c.y)).unwrap();
        let (a, b) = (downburst_field(&along, &ils).unwrap(), downburst_field(&fe, &ils).unwrap());
        for p in [Vec3::new(-3000.0, 100.0, -200.0), Vec3::new(-5000.0, -400.0, -50.0)] {
            assert_eq!(a.sample(p, 0.0).wind_ned_m_s, b.sample(p, 0.0).wind_ned_m_s);
        }
        let mixed: DownburstConfig =
            toml::from_str(&format!("{base}centre_along_m = -3500.0\ncentre_north_m = 0.0\ncentre_east_m = 0.0\n"))
                .unwrap();
        let e = downburst_field(&mixed, &ils).err().unwrap().to_string();
        assert!(e.contains("centre_along_m") && e.contains("centre_north_m"), "{e}");
    }

    #[test]
    fn unknown_keys_and_wrong_units_are_named() {
        let e = parse("name = \"x\"\n[aircraft]\nmass_lb = 500000\n", "s.toml").unwrap_err().to_string();
        assert!(e.contains("s.toml") && e.contains("mass_lb") && e.contains("line 3") && e.contains("SI units"), "{e}");
        let e = parse("name = \"x\"\n[task]\nkind = \"approach\"\nstart_distance_nm = 5\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("start_distance_nm"), "{e}");
    }

    #[test]
    fn negative_mass_and_impossible_trim_are_reported() {
        let s = parse("name = \"x\"\n[aircraft]\nmass_kg = -5\n", "s.toml").unwrap();
        let e = s.build(1, Path::new(".")).err().unwrap().to_string();
        assert!(e.contains("aircraft.mass_kg"), "{e}");
        let s = parse("name = \"x\"\n[sim]\napproach_speed_m_s = 50\n", "s.toml").unwrap();
        let e = s.build(1, Path::new(".")).err().unwrap().to_string();
        assert!(e.contains("impossible trim"), "{e}");
    }

    #[test]
    fn pilot_dispersion_is_seeded() {
        let p = PilotConfig { gain_dispersion: 0.2, ..Default::default() };
        let a = p.gains_for_seed(1).unwrap();
        assert_eq!(a, p.gains_for_seed(1).unwrap());
        assert_ne!(a, p.gains_for_seed(2).unwrap());
        let r = a.pitch_gain_deg_per_deg / PilotGains::pilot_like().pitch_gain_deg_per_deg;
        assert!((0.8..=1.2).contains(&r));
    }
}
