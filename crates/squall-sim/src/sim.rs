//! The executive: one fixed frame of `dt_s`, always in this order —
//!
//! 1. **atmosphere**: per-frame gust sources (time-domain M1/M2/MIL models, or a 3-D box
//!    sampled at the four points) advance once, at the state at the start of the frame;
//! 2. **sensing**: the first Runge–Kutta stage at the start-of-frame state gives airspeed,
//!    α, β, loads and the wind terms (one evaluation serves both);
//! 3. **task and pilot**: the zone logic gives the guidance, the pilot the commands;
//! 4. **aircraft**: the remaining RK4 stages integrate the equations of motion over the
//!    frame with the commands, the frame gusts and Eq. 7's gust rates held, taking the
//!    continuous wind field (mean wind, downbursts, gridded data) from its frame-start
//!    sample's first-order expansion at each stage (docs/models.md §1.4);
//! 5. **metrics and log**: the frame's sample goes to the accumulators (and, every
//!    `log_every` frames, to the time history).
//!
//! A frame allocates nothing: the time history and the approach samples are reserved for
//! the run's maximum duration up front. A non-finite or runaway state stops the run with
//! [`SimError::Diverged`] before anything non-finite is recorded.

use crate::aircraft::Aircraft;
use crate::approach::{Approach, Sensed};
use crate::eom::{Dynamics, EomForm, State};
pub use crate::metrics::{ChannelStats, ZoneStats};
use crate::pilot::{Pilot, PilotGains, Recovery};
use crate::task::Task;
use crate::trim::{Trim, trim};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};
use squall::coupling::{FourPointGeometry, FourPointModel, GustRateMethod};
use squall::field::Vec3;

pub use squall::atmosphere::{Atmosphere, FrameGustSource, FrameGusts, TimeDomainGusts};

/// Run settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimSettings {
    /// Frame step, s.
    pub dt_s: f64,
    /// Longest run, s.
    pub max_time_s: f64,
    /// Translational equation form.
    pub eom_form: EomForm,
    /// Gust rates by four-point finite differences (the paper's) or the analytic gradient.
    pub gust_rate_method: GustRateMethod,
    /// Time-history row every this many frames.
    pub log_every: usize,
    /// Approach speed V_A, m/s (the paper's 77).
    pub approach_speed_m_s: f64,
    /// FPDP window.
    pub fpdp_min_glide_slope_height_m: f64,
    /// FPDPs stop at the go-around.
    pub fpdp_stop_at_go_around: bool,
    /// After a recovery begins, the run ends this long after (or 300 m higher), s.
    pub climb_out_s: f64,
    /// After a touchdown on the runway, roll out to a stop with the gear model and report
    /// the landing distance (the summary's `rollout`). Off by default: it adds about a
    /// third to an approach run's cost and the touchdown metrics do not depend on it.
    pub rollout: bool,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            dt_s: 0.01,
            max_time_s: 1200.0,
            eom_form: EomForm::Inertial,
            gust_rate_method: GustRateMethod::FourPoint,
            log_every: 10,
            approach_speed_m_s: 77.0,
            fpdp_min_glide_slope_height_m: 30.0,
            fpdp_stop_at_go_around: true,
            climb_out_s: 60.0,
            rollout: false,
        }
    }
}

impl SimSettings {
    /// Check the fields.
    pub fn validate(&self) -> squall::error::Result<()> {
        use squall::error::require_within;
        require_within("sim.dt_s", self.dt_s, 0.001, 0.05, "within [0.001, 0.05] s (RK4 frame step)")?;
        require_within("sim.max_time_s", self.max_time_s, 1.0, 7200.0, "within [1, 7200] s")?;
        require_within("sim.approach_speed_m_s", self.approach_speed_m_s, 50.0, 120.0, "within [50, 120] m/s")?;
        require_within(
            "sim.fpdp_min_glide_slope_height_m",
            self.fpdp_min_glide_slope_height_m,
            0.0,
            500.0,
            "within [0, 500] m",
        )?;
        require_within("sim.climb_out_s", self.climb_out_s, 1.0, 600.0, "within [1, 600] s")?;
        if !(1..=10_000).contains(&self.log_every) {
            return Err(squall::error::Error::Invalid(format!(
                "sim.log_every must be within [1, 10000] frames, got {}",
                self.log_every
            )));
        }
        Ok(())
    }
}

/// One row of the time history (field names carry the units; they are the CSV header).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(missing_docs)]
pub struct Row {
    pub t_s: f64,
    pub zone: u8,
    pub recovery: u8,
    pub north_m: f64,
    pub east_m: f64,
    pub height_m: f64,
    pub along_m: f64,
    pub cross_m: f64,
    pub glide_slope_height_m: f64,
    pub airspeed_m_s: f64,
    pub ground_speed_m_s: f64,
    pub vertical_speed_m_s: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub theta_deg: f64,
    pub phi_deg: f64,
    pub psi_deg: f64,
    pub p_deg_s: f64,
    pub q_deg_s: f64,
    pub r_deg_s: f64,
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    pub rudder_deg: f64,
    pub throttle: f64,
    pub thrust_kn: f64,
    pub wind_north_m_s: f64,
    pub wind_east_m_s: f64,
    pub wind_down_m_s: f64,
    pub f_factor: f64,
    pub load_factor_g: f64,
}

/// Per-zone statistics channels. `gust_*` are the frame gusts held over each frame (body
/// axes, the turbulence alone, without mean wind or downbursts); `intended_sigma_*` the
/// turbulence profile's σ_u, σ_v, σ_w at the aircraft's height (zero without turbulence),
/// so that a zone's gust SD can be read against the mean intended σ. `cross_track_error_m` is
/// the distance from the commanded track ([`crate::track`]: the intercept and the sidestep
/// are flown along it, not counted as errors), 0 while zone 1 holds a heading.
pub const CHANNELS: [&str; 17] = [
    "elevator_deg",
    "aileron_deg",
    "rudder_deg",
    "throttle",
    "theta_deg",
    "phi_deg",
    "airspeed_m_s",
    "alpha_deg",
    "height_error_m",
    "cross_track_error_m",
    "load_factor_g",
    "gust_u_m_s",
    "gust_v_m_s",
    "gust_w_m_s",
    "intended_sigma_u_m_s",
    "intended_sigma_v_m_s",
    "intended_sigma_w_m_s",
];

/// The time of frame `frame` at step `dt_s`, s, formed from the count so that it prints
/// as the decimal it is (frame 57 at 0.01 s is 0.57 s): divided by the frame rate when the
/// step is a whole fraction of a second, else the product.
pub fn frame_time_s(frame: u64, dt_s: f64) -> f64 {
    let rate = (1.0 / dt_s).round();
    if rate >= 1.0 && (rate * dt_s - 1.0).abs() < 1e-12 { frame as f64 / rate } else { frame as f64 * dt_s }
}

/// The touchdown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Touchdown {
    /// Time, s.
    pub t_s: f64,
    /// Distance past the threshold, m.
    pub along_m: f64,
    /// Distance right of the centreline, m.
    pub cross_m: f64,
    /// Sink rate at contact, m/s (positive down).
    pub sink_rate_m_s: f64,
    /// Airspeed at contact, m/s.
    pub airspeed_m_s: f64,
    /// Pitch attitude, deg.
    pub theta_deg: f64,
    /// Within the touchdown zone of the ILS geometry.
    pub in_touchdown_zone: bool,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// Main-gear contact on the runway.
    Landed,
    /// Ground contact before the runway threshold.
    GroundContactShort,
    /// Recovery flown and climbing out.
    GoAround,
    /// The time limit.
    TimeLimit,
    /// Takeoff: the end height reached.
    Climbed,
    /// Takeoff: a wheel on the ground again after liftoff.
    GroundContactAfterLiftoff,
    /// Takeoff: the runway end reached on the ground.
    Overrun,
}

/// A run's summary (written as summary JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// How it ended.
    pub outcome: Outcome,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Frames.
    pub frames: u64,
    /// The trim at the start.
    pub trim_alpha_deg: f64,
    /// Trim pitch, deg.
    pub trim_theta_deg: f64,
    /// Trim thrust, kN.
    pub trim_thrust_kn: f64,
    /// Touchdown, if any.
    pub touchdown: Option<Touchdown>,
    /// FPDPs (Eqs. 19–22); `null` when a parameter's condition never held.
    pub gs_plus: Option<f64>,
    /// GS−.
    pub gs_minus: Option<f64>,
    /// V+, m/s.
    pub v_plus_m_s: Option<f64>,
    /// V−, m/s.
    pub v_minus_m_s: Option<f64>,
    /// FPDP window: minimum glide-slope height, m.
    pub fpdp_min_glide_slope_height_m: f64,
    /// Lowest airspeed, m/s.
    pub min_airspeed_m_s: f64,
    /// Highest airspeed, m/s.
    pub max_airspeed_m_s: f64,
    /// Highest α, deg.
    pub max_alpha_deg: f64,
    /// Time with α at or above the stick shaker, s.
    pub stick_shaker_s: f64,
    /// Largest deviation below the glide slope while H_G/S ≥ the FPDP window, m.
    pub max_below_glide_slope_m: f64,
    /// Largest deviation above it, m.
    pub max_above_glide_slope_m: f64,
    /// The encounter's largest deviation below the glide slope while H_G/S ≥ the FPDP
    /// window, the recovery's climb included (the windowed FPDPs stop at the go-around), m.
    pub encounter_max_below_glide_slope_m: f64,
    /// Largest instantaneous F-factor.
    pub max_f_factor: f64,
    /// Largest 1-km average F-factor.
    pub max_f_factor_1km: f64,
    /// Recovery start, s.
    pub recovery_time_s: Option<f64>,
    /// 14 CFR Part 60 windshear cues (largest airspeed, vertical-speed and pitch changes
    /// within 60 s, against 15 kt, 500 ft/min, 5°), over the logged history above the FPDP
    /// window's height (the flare alone changes the sink rate by ≈ 500 ft/min).
    pub part60_cues: squall::downburst::hazard::CueSummary,
    /// Per-zone means and SDs.
    pub zones: Vec<ZoneStats>,
    /// The takeoff's events (takeoff runs only).
    #[serde(default)]
    pub takeoff: Option<crate::takeoff::TakeoffEvents>,
    /// The rollout to a stop after touchdown (`[sim] rollout = true`).
    #[serde(default)]
    pub rollout: Option<crate::takeoff::Rollout>,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// Bad configuration or impossible trim.
    #[error("{0}")]
    Config(#[from] squall::error::Error),
    /// The state became non-finite or ran away.
    #[error("the simulation diverged at t = {t_s:.2} s ({what}); nothing after the last finite frame was recorded")]
    Diverged {
        /// Time, s.
        t_s: f64,
        /// What went wrong.
        what: String,
    },
}

/// A complete run's results.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Summary.
    pub summary: Summary,
    /// Time history (every `log_every` frames).
    pub rows: Vec<Row>,
}

/// A simulation ready to run.
pub struct Simulation {
    pub(crate) aircraft: Aircraft,
    pub(crate) atmosphere: Atmosphere,
    pub(crate) pilot: Pilot,
    pub(crate) task: Task,
    pub(crate) settings: SimSettings,
    pub(crate) trim: Trim,
    pub(crate) state: State,
    /// The gear (the takeoff and the rollout; default gear when `None`).
    pub(crate) gear: Option<crate::gear::Gear>,
    /// The pilot's gains and recovery law (the takeoff pilot is built from them).
    pub(crate) gains: PilotGains,
    pub(crate) recovery: Recovery,
}

impl Simulation {
    /// Trim at the task's start and set up. Errors name the scenario key.
    pub fn new(
        aircraft: Aircraft,
        atmosphere: Atmosphere,
        gains: PilotGains,
        recovery: Recovery,
        task: Task,
        settings: SimSettings,
    ) -> Result<Self, SimError> {
        settings.validate()?;
        let (p0, psi0, v0, gamma0) = task.start();
        // a takeoff sets its stabilizer for the climb: level trim at V₂ + 10 kt, 300 m up
        let tr = match task.kind() {
            crate::task::TaskKind::Takeoff(t) => trim(&aircraft, t.climb_speed_m_s(), 0.0, 300.0)?,
            _ => trim(&aircraft, v0, gamma0, -p0.z)?,
        };
        let pilot = Pilot::new(
            gains,
            recovery,
            settings.approach_speed_m_s,
            tr.alpha_rad,
            tr.throttle,
            aircraft.data().stick_shaker_alpha_rad,
            settings.dt_s,
        )?;
        let geometry = FourPointGeometry::new(0.0, aircraft.data().span_m / 2.0, aircraft.data().tail_arm_m)?;
        let mut atmosphere = atmosphere;
        atmosphere.set_four_point(FourPointModel::new(geometry, settings.gust_rate_method));
        let att = UnitQuaternion::from_euler_angles(0.0, tr.theta_rad, psi0);
        let v_air_body = Vec3::new(v0 * tr.alpha_rad.cos(), 0.0, v0 * tr.alpha_rad.sin());
        let c = att.to_rotation_matrix().matrix().transpose();
        let w_e = atmosphere.wind_ned_m_s(p0, &c, 0.0);
        let vel = match settings.eom_form {
            EomForm::Inertial => v_air_body + c * w_e,
            _ => v_air_body,
        };
        let state = State::new(p0, vel, att, Vec3::zeros(), [0.0; 3], [tr.thrust_per_engine_n; 4]);
        Ok(Self { aircraft, atmosphere, pilot, task, settings, trim: tr, state, gear: None, gains, recovery })
    }

    /// Use the gear `data` on the ground (takeoff, rollout) instead of the default gear.
    pub fn with_gear(mut self, data: crate::gear::GearData) -> Result<Self, SimError> {
        self.gear = Some(crate::gear::Gear::new(data, self.aircraft.data())?);
        Ok(self)
    }

    /// Draw the pilot's remnant (if its gains have one) from stream `pilot/remnant` of
    /// `seed`.
    pub fn with_remnant_seed(mut self, seed: u64) -> Self {
        self.pilot.seed_remnant(seed);
        self
    }

    /// The trim at the start.
    pub fn trim(&self) -> &Trim {
        &self.trim
    }

    /// Frame step 1 of every executive (approach, takeoff, rollout): the atmosphere's frame
    /// sources advance at the start-of-frame state (`t_s`, step `dt_s`, s) and its
    /// disturbance there; with the Eq. 5 form the held gusts' jump moves the air-relative
    /// velocity state (the inertial one does not).
    #[inline]
    pub(crate) fn step_atmosphere(
        &mut self,
        t_s: f64,
        dt_s: f64,
        gear: Option<&crate::gear::Gear>,
    ) -> Result<(squall::coupling::AircraftKinematics, squall::coupling::Disturbance), SimError> {
        let form = self.settings.eom_form;
        let kin = Dynamics { aircraft: &self.aircraft, atmosphere: &self.atmosphere, form, gear }
            .kinematics(&self.state, t_s);
        let before = self.atmosphere.frame_gusts().wind_body_m_s;
        let dist = self
            .atmosphere
            .step(&kin, t_s, dt_s)
            .map_err(|e| SimError::Config(squall::error::Error::Invalid(e.to_string())))?;
        if form != EomForm::Inertial {
            let jump = self.atmosphere.frame_gusts().wind_body_m_s - before;
            self.state.set_velocity_body_m_s(self.state.velocity_body_m_s() - jump);
        }
        Ok((kin, dist))
    }

    /// Fly the task to its end: the frame loop of the module documentation, one frame
    /// after another until the approach ends (the takeoff has its executive of its own).
    pub fn run(mut self) -> Result<RunResult, SimError> {
        if matches!(self.task.kind(), crate::task::TaskKind::Takeoff(_)) {
            return crate::takeoff::run(self);
        }
        let mut approach = Approach::new(&self);
        let mut frame = Sensed::new(&self);
        loop {
            // 1.–2. atmosphere and sensing at the start-of-frame state
            approach.sense(&mut self, &mut frame)?;
            // 3. task and pilot
            let guidance = approach.command(&mut self, &mut frame);
            // 5. metrics and log (for the start-of-frame state)
            let gear = approach.log_frame(&self, &frame, &guidance);
            // termination checks on the start-of-frame state
            if approach.check_end(&mut self, &frame, gear)? {
                break;
            }
            approach.prev_gear = Some(gear);
            // 4. aircraft
            approach.advance(&mut self, &frame)?;
        }
        Ok(approach.finish(&self))
    }
}

#[cfg(test)]
mod tests {
    use super::frame_time_s;

    #[test]
    fn frame_times_print_as_their_decimals() {
        // accumulated, 0.01 s steps drift (57 × 0.01 is 0.5700000000000001); from the count not
        assert_eq!(frame_time_s(57, 0.01).to_string(), "0.57");
        assert_eq!(frame_time_s(10, 0.01).to_string(), "0.1");
        assert!((0..100_000).all(|k| frame_time_s(k, 0.01) == k as f64 / 100.0));
        assert_eq!(frame_time_s(3, 0.0625), 0.1875);
        // a step that is no whole fraction of a second: the product
        assert_eq!(frame_time_s(3, 0.03), 3.0 * 0.03);
    }
}
