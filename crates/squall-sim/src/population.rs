//! A population of model pilots: each run's seed (the pilot's number in a campaign) draws
//! one individual — loop gains, time delay, neuromuscular lag, remnant and the go-around
//! decision thresholds — from ranges reported for human pilots, so that a study's pilots
//! differ as the paper's six did and its analysis of variance has subject effects to find.
//!
//! The ranges (defaults of [`PilotPopulation`]) and their sources:
//! * **Effective time delay** τ_e 0.2–0.45 s: the crossover-model fits of McRuer, Graham,
//!   Krendel & Reisener (1965, *Human pilot dynamics in compensatory systems*,
//!   AFFDL-TR-65-15) and McRuer & Krendel (1974, *Mathematical models of human pilot
//!   behavior*, AGARDograph 188) put τ_e at ≈ 0.2–0.5 s across pilots and controlled
//!   elements (≈ 0.33 s for an attitude loop).
//! * **Neuromuscular lag** T_N 0.08–0.15 s (AFFDL-TR-65-15: ≈ 0.1 s, the first-order
//!   approximation of the neuromuscular system at the frequencies that matter here).
//! * **Gains**: the crossover frequency of individual subjects spreads by about a factor of
//!   two for the same task (AFFDL-TR-65-15; McRuer & Jex 1967, *A review of quasi-linear
//!   pilot models*, IEEE Trans. HFE-8): the inner (attitude) loop gains scale by a factor
//!   log-uniform in [0.7, 1.4], the path (glide-slope, sink-rate, integral) and speed loops
//!   each by one log-uniform in [0.5, 2].
//! * **Remnant**: the part of the control output not correlated with the display is 10–30 %
//!   of its power in compensatory tracking (McRuer & Jex 1967; Levison, Baron & Kleinman
//!   1969, *A model for human controller remnant*, IEEE Trans. MMS-10): modelled as a
//!   first-order noise on the elevator (SD 0.1–0.4°) and aileron (0.2–0.8°) commands with a
//!   0.5 s correlation time.
//! * **Go-around decision**: the FAA *Windshear Training Aid* (1987) gives recognition
//!   guidelines of ±15 kt indicated airspeed and one dot of glide slope; pilots who "go
//!   around only when a landing seems impossible" (Robinson & Reid 1990) differ in how far
//!   past those they go: speed-loss threshold 15–20 kt, glide-slope threshold 15–25 m.
//!
//! Every factor is drawn uniformly (log-uniformly for the gain factors) from stream
//! `pilot/population` of the seed, in a fixed order, so pilot N is the same individual in
//! every scenario of a study.

use crate::pilot::{PilotGains, Recovery};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use squall::error::{Error, Result};

/// The ranges a pilot is drawn from (`[pilot.population]`; module docs for the sources).
/// Each is `[low, high]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PilotPopulation {
    /// Pure (effective) time delay τ_e, s.
    pub delay_s: [f64; 2],
    /// Neuromuscular lag T_N, s.
    pub neuromuscular_lag_s: [f64; 2],
    /// Factor on the attitude-loop gains (pitch, pitch rate, bank, roll rate), log-uniform.
    pub inner_gain_factor: [f64; 2],
    /// Factor on the glide-path gains (height, height integral, sink rate) and the lateral
    /// track gains, log-uniform.
    pub path_gain_factor: [f64; 2],
    /// Factor on the speed-loop gains, log-uniform.
    pub speed_gain_factor: [f64; 2],
    /// Remnant SD on the elevator command, deg.
    pub remnant_elevator_deg: [f64; 2],
    /// Remnant SD on the aileron command, deg.
    pub remnant_aileron_deg: [f64; 2],
    /// Go-around when the airspeed is this far below V_A, m/s.
    pub speed_loss_m_s: [f64; 2],
    /// Go-around when this far below the glide slope, m.
    pub below_glide_slope_m: [f64; 2],
}

impl Default for PilotPopulation {
    fn default() -> Self {
        let kt = squall::units::KNOT_M_S;
        Self {
            delay_s: [0.2, 0.45],
            neuromuscular_lag_s: [0.08, 0.15],
            inner_gain_factor: [0.7, 1.4],
            path_gain_factor: [0.5, 2.0],
            speed_gain_factor: [0.5, 2.0],
            remnant_elevator_deg: [0.1, 0.4],
            remnant_aileron_deg: [0.2, 0.8],
            speed_loss_m_s: [15.0 * kt, 20.0 * kt],
            below_glide_slope_m: [15.0, 25.0],
        }
    }
}

/// One drawn individual, as the factors applied (for reports).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PilotIndividual {
    /// τ_e, s.
    pub delay_s: f64,
    /// T_N, s.
    pub neuromuscular_lag_s: f64,
    /// Attitude-loop gain factor.
    pub inner_gain_factor: f64,
    /// Path-loop gain factor.
    pub path_gain_factor: f64,
    /// Speed-loop gain factor.
    pub speed_gain_factor: f64,
    /// Elevator remnant SD, deg.
    pub remnant_elevator_deg: f64,
    /// Aileron remnant SD, deg.
    pub remnant_aileron_deg: f64,
    /// Go-around speed-loss threshold, m/s.
    pub speed_loss_m_s: f64,
    /// Go-around glide-slope threshold, m.
    pub below_glide_slope_m: f64,
}

impl PilotPopulation {
    /// Check every range, naming the first bad key.
    pub fn validate(&self) -> Result<()> {
        let ranges = [
            ("delay_s", self.delay_s, 0.0, 2.0),
            ("neuromuscular_lag_s", self.neuromuscular_lag_s, 0.0, 1.0),
            ("inner_gain_factor", self.inner_gain_factor, 0.1, 10.0),
            ("path_gain_factor", self.path_gain_factor, 0.1, 10.0),
            ("speed_gain_factor", self.speed_gain_factor, 0.1, 10.0),
            ("remnant_elevator_deg", self.remnant_elevator_deg, 0.0, 5.0),
            ("remnant_aileron_deg", self.remnant_aileron_deg, 0.0, 5.0),
            ("speed_loss_m_s", self.speed_loss_m_s, 0.1, 50.0),
            ("below_glide_slope_m", self.below_glide_slope_m, 0.1, 200.0),
        ];
        for (name, [lo, hi], min, max) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
                return Err(Error::Invalid(format!(
                    "pilot.population.{name} must be [low, high] with {min} ≤ low ≤ high ≤ {max}, got [{lo}, {hi}]"
                )));
            }
        }
        Ok(())
    }

    /// Pilot `seed` of the population (stream `pilot/population`).
    pub fn individual(&self, seed: u64) -> Result<PilotIndividual> {
        self.validate()?;
        let mut rng = squall::rng::stream(seed, "pilot/population");
        let mut uniform = |[lo, hi]: [f64; 2]| lo + (hi - lo) * rng.random::<f64>();
        let log = |[lo, hi]: [f64; 2]| [f64::ln(lo), f64::ln(hi)];
        Ok(PilotIndividual {
            delay_s: uniform(self.delay_s),
            neuromuscular_lag_s: uniform(self.neuromuscular_lag_s),
            inner_gain_factor: uniform(log(self.inner_gain_factor)).exp(),
            path_gain_factor: uniform(log(self.path_gain_factor)).exp(),
            speed_gain_factor: uniform(log(self.speed_gain_factor)).exp(),
            remnant_elevator_deg: uniform(self.remnant_elevator_deg),
            remnant_aileron_deg: uniform(self.remnant_aileron_deg),
            speed_loss_m_s: uniform(self.speed_loss_m_s),
            below_glide_slope_m: uniform(self.below_glide_slope_m),
        })
    }
}

impl PilotIndividual {
    /// Apply this individual to a base gain set and recovery law.
    pub fn apply(&self, base: PilotGains, recovery: Recovery) -> (PilotGains, Recovery) {
        let mut g = base;
        g.delay_s = self.delay_s;
        g.neuromuscular_lag_s = self.neuromuscular_lag_s;
        for k in [
            &mut g.pitch_gain_deg_per_deg,
            &mut g.pitch_rate_gain_deg_per_deg_s,
            &mut g.bank_gain_deg_per_deg,
            &mut g.roll_rate_gain_deg_per_deg_s,
        ] {
            *k *= self.inner_gain_factor;
        }
        for k in [
            &mut g.height_gain_deg_per_m,
            &mut g.height_integral_gain_deg_per_m_s,
            &mut g.sink_rate_gain_deg_per_m_s,
            &mut g.cross_track_gain_deg_per_m,
            &mut g.cross_track_rate_gain_deg_per_m_s,
        ] {
            *k *= self.path_gain_factor;
        }
        for k in [&mut g.speed_gain_per_m_s, &mut g.speed_integral_gain_per_m] {
            *k *= self.speed_gain_factor;
        }
        g.remnant_elevator_deg = self.remnant_elevator_deg;
        g.remnant_aileron_deg = self.remnant_aileron_deg;
        let r =
            Recovery { speed_loss_m_s: self.speed_loss_m_s, below_glide_slope_m: self.below_glide_slope_m, ..recovery };
        (g, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn individuals_are_seeded_and_within_the_ranges() {
        let p = PilotPopulation::default();
        let a = p.individual(1).unwrap();
        assert_eq!(a, p.individual(1).unwrap());
        assert_ne!(a, p.individual(2).unwrap());
        for seed in 1..200 {
            let i = p.individual(seed).unwrap();
            for (v, [lo, hi]) in [
                (i.delay_s, p.delay_s),
                (i.neuromuscular_lag_s, p.neuromuscular_lag_s),
                (i.inner_gain_factor, p.inner_gain_factor),
                (i.path_gain_factor, p.path_gain_factor),
                (i.speed_gain_factor, p.speed_gain_factor),
                (i.remnant_elevator_deg, p.remnant_elevator_deg),
                (i.speed_loss_m_s, p.speed_loss_m_s),
                (i.below_glide_slope_m, p.below_glide_slope_m),
            ] {
                // (log-uniform draws go through ln and exp: a rounding's width of slack)
                assert!(v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12), "seed {seed}: {v} outside [{lo}, {hi}]");
            }
        }
        let bad = PilotPopulation { delay_s: [0.5, 0.2], ..Default::default() };
        let e = bad.individual(1).unwrap_err().to_string();
        assert!(e.contains("pilot.population.delay_s"), "{e}");
    }
}
