//! The run list of `squall part60`: one entry per flight, for the four phases of 14 CFR
//! Part 60 App. A Att. 5 (before rotation, at liftoff, initial climb, final approach below
//! 500 ft) and the intensities calm, survivable and not survivable. A phase is covered by
//! adding its entries here; the report covers whatever the list holds and names the phases
//! it lacks.

/// A phase of flight in which the rule asks for a windshear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Takeoff roll, the shear beginning before rotation.
    BeforeRotation,
    /// At liftoff.
    Liftoff,
    /// Initial climb.
    InitialClimb,
    /// Final approach, below 500 ft.
    FinalApproach,
}

/// Every phase, in the rule's order.
pub const PHASES: [Phase; 4] = [Phase::BeforeRotation, Phase::Liftoff, Phase::InitialClimb, Phase::FinalApproach];

impl Phase {
    /// Name in tables.
    pub fn label(self) -> &'static str {
        match self {
            Phase::BeforeRotation => "before rotation",
            Phase::Liftoff => "at liftoff",
            Phase::InitialClimb => "initial climb",
            Phase::FinalApproach => "final approach below 500 ft",
        }
    }

    /// The cue evaluation reads the history at or above this c.g. height, m: above 30 m on
    /// the approach (the flare alone changes the sink rate by about 500 ft/min), from the
    /// ground for a takeoff.
    pub fn cue_min_height_m(self) -> f64 {
        match self {
            Phase::FinalApproach => 30.0,
            _ => 0.0,
        }
    }

    /// Whether the airspeed stagnation on the takeoff roll applies.
    pub fn has_takeoff_roll(self) -> bool {
        self == Phase::BeforeRotation
    }

    /// A takeoff phase: its cues are read against the calm takeoff
    /// ([`squall_sim::part60::against_calm`]).
    pub fn is_takeoff(self) -> bool {
        self != Phase::FinalApproach
    }
}

/// The shear's intensity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Intensity {
    /// No shear: the reference flight.
    Calm,
    /// A shear the recovery survives.
    Survivable,
    /// A shear that is not survived.
    NotSurvivable,
}

impl Intensity {
    /// Name in tables.
    pub fn label(self) -> &'static str {
        match self {
            Intensity::Calm => "calm",
            Intensity::Survivable => "survivable",
            Intensity::NotSurvivable => "not survivable",
        }
    }
}

/// One flight of the list.
#[derive(Debug, Clone, Copy)]
pub struct RunSpec {
    /// Run name (file names of its plots).
    pub id: &'static str,
    /// Phase.
    pub phase: Phase,
    /// Intensity.
    pub intensity: Intensity,
    /// Scenario file name (scenarios/).
    pub file: &'static str,
    /// Its text, compiled in.
    pub text: &'static str,
    /// Recovery at the initiation point (`true`) or none (the pilot flies the normal law
    /// throughout).
    pub recovery: bool,
}

const APPROACH_CALM: &str = include_str!("../../../scenarios/approach-calm.toml");
const APPROACH_SURVIVABLE: &str = include_str!("../../../scenarios/approach-survivable.toml");
const APPROACH_NOT_SURVIVABLE: &str = include_str!("../../../scenarios/approach-not-survivable.toml");
const TAKEOFF_CALM: &str = include_str!("../../../scenarios/takeoff-calm.toml");
const TAKEOFF_ROLL: &str = include_str!("../../../scenarios/takeoff-survivable-roll.toml");
const TAKEOFF_LIFTOFF: &str = include_str!("../../../scenarios/takeoff-survivable-liftoff.toml");
const TAKEOFF_CLIMB: &str = include_str!("../../../scenarios/takeoff-survivable-climb.toml");
const TAKEOFF_NOT_SURVIVABLE: &str = include_str!("../../../scenarios/takeoff-not-survivable.toml");

const fn run(
    id: &'static str,
    phase: Phase,
    intensity: Intensity,
    file: &'static str,
    text: &'static str,
    recovery: bool,
) -> RunSpec {
    RunSpec { id, phase, intensity, file, text, recovery }
}

use Intensity::{Calm, NotSurvivable, Survivable};
use Phase::{BeforeRotation, FinalApproach, InitialClimb, Liftoff};

/// The run list. Each shear is flown without recovery (its cues, and where it first shows
/// one: the initiation point) and with the recovery at that point; the calm flight of a
/// phase is flown both ways too, recovering at the survivable shear's initiation point.
/// The takeoff phases share the calm takeoff; only the roll has a not-survivable shear
/// (scenarios/README.md, docs/part60.md).
#[rustfmt::skip]
pub const RUNS: &[RunSpec] = &[
    run("takeoff-roll-calm", BeforeRotation, Calm, "takeoff-calm.toml", TAKEOFF_CALM, false),
    run("takeoff-roll-calm-recovery", BeforeRotation, Calm, "takeoff-calm.toml", TAKEOFF_CALM, true),
    run("takeoff-roll-survivable", BeforeRotation, Survivable, "takeoff-survivable-roll.toml", TAKEOFF_ROLL, false),
    run("takeoff-roll-survivable-recovery", BeforeRotation, Survivable, "takeoff-survivable-roll.toml", TAKEOFF_ROLL, true),
    run("takeoff-roll-not-survivable", BeforeRotation, NotSurvivable, "takeoff-not-survivable.toml", TAKEOFF_NOT_SURVIVABLE, false),
    run("takeoff-roll-not-survivable-recovery", BeforeRotation, NotSurvivable, "takeoff-not-survivable.toml", TAKEOFF_NOT_SURVIVABLE, true),
    run("takeoff-liftoff-calm", Liftoff, Calm, "takeoff-calm.toml", TAKEOFF_CALM, false),
    run("takeoff-liftoff-calm-recovery", Liftoff, Calm, "takeoff-calm.toml", TAKEOFF_CALM, true),
    run("takeoff-liftoff-survivable", Liftoff, Survivable, "takeoff-survivable-liftoff.toml", TAKEOFF_LIFTOFF, false),
    run("takeoff-liftoff-survivable-recovery", Liftoff, Survivable, "takeoff-survivable-liftoff.toml", TAKEOFF_LIFTOFF, true),
    run("takeoff-climb-calm", InitialClimb, Calm, "takeoff-calm.toml", TAKEOFF_CALM, false),
    run("takeoff-climb-calm-recovery", InitialClimb, Calm, "takeoff-calm.toml", TAKEOFF_CALM, true),
    run("takeoff-climb-survivable", InitialClimb, Survivable, "takeoff-survivable-climb.toml", TAKEOFF_CLIMB, false),
    run("takeoff-climb-survivable-recovery", InitialClimb, Survivable, "takeoff-survivable-climb.toml", TAKEOFF_CLIMB, true),
    run("approach-calm", FinalApproach, Calm, "approach-calm.toml", APPROACH_CALM, false),
    run("approach-calm-recovery", FinalApproach, Calm, "approach-calm.toml", APPROACH_CALM, true),
    run("approach-survivable", FinalApproach, Survivable, "approach-survivable.toml", APPROACH_SURVIVABLE, false),
    run("approach-survivable-recovery", FinalApproach, Survivable, "approach-survivable.toml", APPROACH_SURVIVABLE, true),
    run("approach-not-survivable", FinalApproach, NotSurvivable, "approach-not-survivable.toml", APPROACH_NOT_SURVIVABLE, false),
    run("approach-not-survivable-recovery", FinalApproach, NotSurvivable, "approach-not-survivable.toml", APPROACH_NOT_SURVIVABLE, true),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Names are unique, every file parses, and each phase in the list has a calm and a
    /// survivable flight flown both ways (the comparisons and the initiation point need
    /// them).
    #[test]
    fn the_run_list_is_complete_for_each_phase_it_holds() {
        let mut ids: Vec<&str> = RUNS.iter().map(|r| r.id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), RUNS.len());
        for r in RUNS {
            squall_sim::scenario::parse(r.text, r.file).unwrap();
        }
        for p in PHASES {
            if !RUNS.iter().any(|r| r.phase == p) {
                continue;
            }
            for i in [Intensity::Calm, Intensity::Survivable] {
                for rec in [false, true] {
                    assert!(
                        RUNS.iter().any(|r| r.phase == p && r.intensity == i && r.recovery == rec),
                        "{p:?} {i:?} recovery {rec}"
                    );
                }
            }
        }
    }
}
