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
//! trigger = "rule"             # "never", "rule", "at-time", "at-point" (with at_along_m)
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
use squall::error::{Error, Result, require_within};
use std::path::Path;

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
    /// The landing gear on the ground (takeoff and rollout; [`crate::gear::GearData`]).
    #[serde(default)]
    pub gear: crate::gear::GearData,
}

fn default_seed() -> u64 {
    1
}

/// Pilot model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PilotModel {
    /// docs/aircraft-747.md §3.2 pilot-like gains with a 0.3 s delay.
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

pub use squall::atmosphere::config::{
    AtmosphereConfig, DownburstConfig, GridConfig, GridKind, IntensityKind, MeanWindConfig, RingModel,
    TurbulenceConfig, TurbulenceKind,
};

/// Parse a scenario from TOML text; `origin` names the file in errors.
pub fn parse(text: &str, origin: &str) -> Result<Scenario> {
    let sc = toml::from_str::<Scenario>(text).map_err(|e| squall::atmosphere::config::toml_error(text, origin, &e))?;
    sc.atmosphere.check_keys_apply(text, origin)?;
    check_recovery_keys(&sc, text, origin)?;
    Ok(sc)
}

/// Refuse `[pilot.recovery]` keys its trigger ignores: the rule's thresholds with
/// `trigger = "never"`, `"at-time"` or `"at-point"`, `at_time_s` without `"at-time"`,
/// `at_along_m` without `"at-point"`, and every key but `trigger` with `"never"`.
fn check_recovery_keys(sc: &Scenario, text: &str, origin: &str) -> Result<()> {
    use crate::pilot::Trigger;
    let table: toml::Table = text.parse().map_err(|e| squall::atmosphere::config::toml_error(text, origin, &e))?;
    let Some(rec) = table.get("pilot").and_then(|p| p.get("recovery")).and_then(|r| r.as_table()) else {
        return Ok(());
    };
    const RULE: [&str; 5] =
        ["f_factor_threshold", "f_factor_time_constant_s", "speed_loss_m_s", "below_glide_slope_m", "min_height_m"];
    let (trigger, ignored): (&str, Vec<&str>) = match sc.pilot.recovery.trigger {
        Trigger::Never => ("never", rec.keys().map(String::as_str).filter(|k| *k != "trigger").collect()),
        Trigger::AtTime => {
            ("at-time", RULE.iter().copied().chain(["at_along_m"]).filter(|k| rec.contains_key(*k)).collect())
        }
        Trigger::AtPoint => {
            ("at-point", RULE.iter().copied().chain(["at_time_s"]).filter(|k| rec.contains_key(*k)).collect())
        }
        Trigger::Rule => {
            ("rule", ["at_time_s", "at_along_m"].iter().copied().filter(|k| rec.contains_key(*k)).collect())
        }
    };
    match ignored.first() {
        None => Ok(()),
        Some(key) => Err(Error::Invalid(format!(
            "{origin}{}: [pilot.recovery] {key} has no effect with trigger = {trigger:?} ({}); remove it or change the trigger",
            squall::atmosphere::config::key_line(text, "pilot.recovery", key)
                .map(|l| format!(" at line {l}"))
                .unwrap_or_default(),
            match sc.pilot.recovery.trigger {
                Trigger::Never => "the go-around never happens",
                Trigger::AtTime => "the go-around starts at at_time_s, not by the rule",
                Trigger::AtPoint => "the go-around starts at at_along_m, not by the rule or a time",
                Trigger::Rule => "at_time_s is for trigger = \"at-time\", at_along_m for \"at-point\"",
            }
        ))),
    }
}

/// Read a scenario file.
pub fn load(path: &Path) -> Result<Scenario> {
    // Bounded: a device or binary file named as a scenario is an error, not an endless read.
    let text = squall::limits::read_text(path).map_err(|e| Error::Invalid(format!("scenario: {e}")))?;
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
        let atmosphere = crate::atmosphere::build(self, seed, p0, v0, base_dir)?;
        Ok(Simulation::new(aircraft, atmosphere, gains, recovery, task, self.sim)?
            .with_gear(self.gear)?
            .with_remnant_seed(seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// A device named as a scenario or a campaign is refused after a bounded read (it was
    /// read to the end: forever, for /dev/zero).
    #[cfg(target_os = "linux")]
    #[test]
    fn device_files_are_refused_not_read_forever() {
        let e = load(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(e.contains("/dev/zero") && e.contains("longer than"), "{e}");
        let e = crate::campaign::Campaign::load(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(e.contains("campaign") && e.contains("/dev/zero"), "{e}");
    }

    /// `at_along_m` belongs to `trigger = "at-point"` alone, and the rule's thresholds do
    /// not apply to it.
    #[test]
    fn at_point_trigger_keys() {
        let sc =
            parse("name = \"x\"\n[pilot.recovery]\ntrigger = \"at-point\"\nat_along_m = -1500\n", "s.toml").unwrap();
        assert_eq!(sc.pilot.recovery.trigger, crate::pilot::Trigger::AtPoint);
        assert_eq!(sc.pilot.recovery.at_along_m, -1500.0);
        let e = parse("name = \"x\"\n[pilot.recovery]\ntrigger = \"rule\"\nat_along_m = -1500\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("at_along_m") && e.contains("line 4"), "{e}");
        let e = parse(
            "name = \"x\"\n[pilot.recovery]\ntrigger = \"at-point\"\nat_along_m = 0\nspeed_loss_m_s = 5\n",
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("speed_loss_m_s") && e.contains("at-point"), "{e}");
        let bad =
            parse("name = \"x\"\n[pilot.recovery]\ntrigger = \"at-point\"\nat_along_m = 1e9\n", "s.toml").unwrap();
        let e = bad.build(1, Path::new(".")).err().unwrap().to_string();
        assert!(e.contains("pilot.recovery.at_along_m"), "{e}");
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
