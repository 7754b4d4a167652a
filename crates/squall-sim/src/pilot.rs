//! Pilot and autopilot models (docs/aircraft-747.md §3): a classic multi-loop ILS coupler with an
//! autothrottle, a pilot-like variant (pure delay, looser gains) and a tighter
//! autopilot-like variant, the flare, and the windshear recovery law the paper's pilots
//! were trained to fly ("apply full throttle, pitch up to the stick-shaker warning, and not
//! alter the aircraft configuration", Robinson & Reid 1990; FAA Windshear Training Aid).
//!
//! ```text
//! inner  δe = Kθ (θ − θ_c) + Kq q            (deg; + pure delay τ_p for the pilot variant)
//! outer  θ_c = θ_ref + Kh e_h + Khi ∫e_h + Khd (ḣ_ref − ḣ),  e_h = h_ref − h (+ below)
//! speed  lever → thr_trim + Kv (V_c − V) + Kvi ∫(V_c − V)   (rate-limited, anti-windup)
//! roll   δa = Kφ (φ_c − φ) − Kp p;  φ_c = Kψ (χ_c − χ) (|φ_c| ≤ 25°)
//! track  χ_c = χ_rwy − clamp(Ky e_y + Kyd ė_y, ±30°)   (course modes use the ground track)
//! yaw    δr = K_r · washout(r)
//! ```
//! Recovery: lever to full, `θ_c = min(ramp θ_trigger → 15° at 2.5°/s, θ + (α_ss − α))`
//! (the pitch-limit-indicator term holds an intermittent stick shaker), wings level. The
//! trigger is a documented rule (§3.3), a given time or a given point ([`Trigger`]).

use crate::eom::Commands;
use crate::task::{Guidance, Lateral};
use serde::{Deserialize, Serialize};
use squall::error::{Error, Result, require_non_negative, require_positive, require_within};

/// The longest pilot delay a buffer holds, frames.
pub const MAX_DELAY_FRAMES: usize = 256;

/// Gains and limits (units in the names; "deg per deg" means degrees of control per degree
/// of error). A `[pilot.gains]` table starts from the pilot-like set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct PilotGains {
    pub pitch_gain_deg_per_deg: f64,
    pub pitch_rate_gain_deg_per_deg_s: f64,
    /// Pure delay on the elevator and aileron commands, s.
    pub delay_s: f64,
    pub height_gain_deg_per_m: f64,
    pub height_integral_gain_deg_per_m_s: f64,
    pub sink_rate_gain_deg_per_m_s: f64,
    pub speed_gain_per_m_s: f64,
    pub speed_integral_gain_per_m: f64,
    pub throttle_rate_limit_per_s: f64,
    /// Pitch command limits on the approach, deg.
    pub pitch_command_limits_deg: [f64; 2],
    pub bank_gain_deg_per_deg: f64,
    pub roll_rate_gain_deg_per_deg_s: f64,
    pub heading_gain_deg_per_deg: f64,
    pub bank_limit_deg: f64,
    pub cross_track_gain_deg_per_m: f64,
    pub cross_track_rate_gain_deg_per_m_s: f64,
    pub intercept_limit_deg: f64,
    /// Yaw damper gain, rad rudder per rad/s of washed-out yaw rate (s).
    pub yaw_damper_gain_s: f64,
    pub yaw_damper_washout_s: f64,
    /// Main-gear height at which the flare begins, m.
    pub flare_height_m: f64,
    /// Flare law ḣ_ref = −(h_gear/τ + 0.3 m/s), s.
    pub flare_time_constant_s: f64,
    /// Flare sink-rate gain, deg θ per m/s.
    pub flare_gain_deg_per_m_s: f64,
    /// Throttle to idle below this main-gear height, m.
    pub retard_height_m: f64,
    /// Neuromuscular lag T_N on the elevator and aileron commands, s (first order, after the
    /// pure delay; 0 = none). McRuer et al. (1965, AFFDL-TR-65-15) measured ≈ 0.1 s.
    pub neuromuscular_lag_s: f64,
    /// Remnant: standard deviation of a first-order (Gauss–Markov) noise added to the
    /// elevator command, deg (0 = none). The part of a human's control output not linearly
    /// correlated with the displayed error (McRuer & Jex 1967; Levison, Baron & Kleinman
    /// 1969). Stream `pilot/remnant` of the run's seed.
    pub remnant_elevator_deg: f64,
    /// Remnant on the aileron command, deg (standard deviation).
    pub remnant_aileron_deg: f64,
    /// Correlation time of the remnant noise, s.
    pub remnant_time_constant_s: f64,
}

impl PilotGains {
    /// docs/aircraft-747.md §3.2 "pilot-like" set (lateral values are our starting values).
    pub fn pilot_like() -> Self {
        Self {
            pitch_gain_deg_per_deg: 2.0,
            pitch_rate_gain_deg_per_deg_s: 1.5,
            delay_s: 0.3,
            height_gain_deg_per_m: 0.25,
            height_integral_gain_deg_per_m_s: 0.02,
            sink_rate_gain_deg_per_m_s: 0.8,
            speed_gain_per_m_s: 0.06,
            speed_integral_gain_per_m: 0.01,
            throttle_rate_limit_per_s: 0.10,
            pitch_command_limits_deg: [-5.0, 12.0],
            bank_gain_deg_per_deg: 2.0,
            roll_rate_gain_deg_per_deg_s: 1.0,
            heading_gain_deg_per_deg: 1.0,
            bank_limit_deg: 25.0,
            cross_track_gain_deg_per_m: 0.08,
            cross_track_rate_gain_deg_per_m_s: 1.2,
            intercept_limit_deg: 30.0,
            yaw_damper_gain_s: 1.5,
            yaw_damper_washout_s: 3.0,
            flare_height_m: 15.0,
            flare_time_constant_s: 4.0,
            flare_gain_deg_per_m_s: 1.0,
            retard_height_m: 8.0,
            neuromuscular_lag_s: 0.0,
            remnant_elevator_deg: 0.0,
            remnant_aileron_deg: 0.0,
            remnant_time_constant_s: 0.5,
        }
    }

    /// docs/aircraft-747.md §3.2 "autopilot-like" set.
    pub fn autopilot_like() -> Self {
        Self {
            pitch_gain_deg_per_deg: 3.0,
            pitch_rate_gain_deg_per_deg_s: 2.0,
            delay_s: 0.0,
            height_gain_deg_per_m: 0.5,
            height_integral_gain_deg_per_m_s: 0.01,
            sink_rate_gain_deg_per_m_s: 1.0,
            speed_gain_per_m_s: 0.15,
            speed_integral_gain_per_m: 0.0,
            throttle_rate_limit_per_s: 0.25,
            ..Self::pilot_like()
        }
    }

    /// Check every gain, naming the first bad key.
    pub fn validate(&self, dt_s: f64) -> Result<()> {
        let pos = |n: &'static str, v: f64| require_within(n, v, 0.0, 100.0, "within [0, 100]").map(|_| ());
        pos("pilot.gains.pitch_gain_deg_per_deg", self.pitch_gain_deg_per_deg)?;
        pos("pilot.gains.pitch_rate_gain_deg_per_deg_s", self.pitch_rate_gain_deg_per_deg_s)?;
        pos("pilot.gains.height_gain_deg_per_m", self.height_gain_deg_per_m)?;
        pos("pilot.gains.height_integral_gain_deg_per_m_s", self.height_integral_gain_deg_per_m_s)?;
        pos("pilot.gains.sink_rate_gain_deg_per_m_s", self.sink_rate_gain_deg_per_m_s)?;
        pos("pilot.gains.speed_gain_per_m_s", self.speed_gain_per_m_s)?;
        pos("pilot.gains.speed_integral_gain_per_m", self.speed_integral_gain_per_m)?;
        pos("pilot.gains.bank_gain_deg_per_deg", self.bank_gain_deg_per_deg)?;
        pos("pilot.gains.roll_rate_gain_deg_per_deg_s", self.roll_rate_gain_deg_per_deg_s)?;
        pos("pilot.gains.heading_gain_deg_per_deg", self.heading_gain_deg_per_deg)?;
        pos("pilot.gains.cross_track_gain_deg_per_m", self.cross_track_gain_deg_per_m)?;
        pos("pilot.gains.cross_track_rate_gain_deg_per_m_s", self.cross_track_rate_gain_deg_per_m_s)?;
        pos("pilot.gains.yaw_damper_gain_s", self.yaw_damper_gain_s)?;
        pos("pilot.gains.flare_gain_deg_per_m_s", self.flare_gain_deg_per_m_s)?;
        require_within(
            "pilot.gains.throttle_rate_limit_per_s",
            self.throttle_rate_limit_per_s,
            0.01,
            10.0,
            "within [0.01, 10] per s",
        )?;
        require_within("pilot.gains.bank_limit_deg", self.bank_limit_deg, 1.0, 45.0, "within [1, 45] deg")?;
        require_within("pilot.gains.intercept_limit_deg", self.intercept_limit_deg, 1.0, 90.0, "within [1, 90] deg")?;
        require_positive("pilot.gains.yaw_damper_washout_s", self.yaw_damper_washout_s, "finite and > 0 s")?;
        require_within("pilot.gains.flare_height_m", self.flare_height_m, 1.0, 50.0, "within [1, 50] m")?;
        require_within(
            "pilot.gains.flare_time_constant_s",
            self.flare_time_constant_s,
            0.5,
            20.0,
            "within [0.5, 20] s",
        )?;
        require_non_negative("pilot.gains.retard_height_m", self.retard_height_m, "finite and ≥ 0 m")?;
        require_within("pilot.gains.neuromuscular_lag_s", self.neuromuscular_lag_s, 0.0, 1.0, "within [0, 1] s")?;
        require_within("pilot.gains.remnant_elevator_deg", self.remnant_elevator_deg, 0.0, 5.0, "within [0, 5] deg")?;
        require_within("pilot.gains.remnant_aileron_deg", self.remnant_aileron_deg, 0.0, 5.0, "within [0, 5] deg")?;
        require_within(
            "pilot.gains.remnant_time_constant_s",
            self.remnant_time_constant_s,
            0.05,
            10.0,
            "within [0.05, 10] s",
        )?;
        let [lo, hi] = self.pitch_command_limits_deg;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && lo >= -30.0 && hi <= 30.0) {
            return Err(Error::Invalid(format!(
                "pilot.gains.pitch_command_limits_deg must be [low < high] within ±30°, got [{lo}, {hi}]"
            )));
        }
        let max_delay = (MAX_DELAY_FRAMES - 1) as f64 * dt_s;
        if !(self.delay_s >= 0.0 && self.delay_s <= max_delay) {
            return Err(Error::Invalid(format!(
                "pilot.gains.delay_s must be within [0, {max_delay:.2}] s at this frame step, got {}",
                self.delay_s
            )));
        }
        Ok(())
    }
}

impl Default for PilotGains {
    fn default() -> Self {
        Self::pilot_like()
    }
}

/// When the recovery (go-around) law takes over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Trigger {
    /// Never (fly the approach to touchdown whatever happens).
    Never,
    /// The rule of docs/aircraft-747.md §3.3 (F-factor, speed loss, below the glide slope).
    #[default]
    Rule,
    /// At `at_time_s`.
    AtTime,
    /// At the shear's initiation point (14 CFR Part 60 App. A Att. 5 §4.b: "where windshear
    /// onset is or should be recognized"), given as an along-track position `at_along_m`
    /// (m from the threshold, negative before it): the recovery begins the first frame the
    /// aircraft is at or past it, in any task phase. A position, not a time, so that a calm
    /// run and a shear run flown through the same point recover at the same place;
    /// `squall part60` places it where the shear run flown without recovery first shows a
    /// Part 60 cue (docs/part60.md).
    AtPoint,
}

/// The recovery law and its trigger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Recovery {
    /// Trigger mode.
    pub trigger: Trigger,
    /// Time for [`Trigger::AtTime`], s.
    pub at_time_s: f64,
    /// Initiation point for [`Trigger::AtPoint`]: along-track position, m from the
    /// threshold (negative on the approach side).
    pub at_along_m: f64,
    /// Rule: F-factor (filtered) above this…
    pub f_factor_threshold: f64,
    /// …with this first-order filter time constant, s.
    pub f_factor_time_constant_s: f64,
    /// Rule: or airspeed below V_A minus this, m/s.
    pub speed_loss_m_s: f64,
    /// Rule: or below the glide slope by more than this (scaled down with distance to
    /// one dot, 0.35°, but not below 6 m), m.
    pub below_glide_slope_m: f64,
    /// The rule fires only above this height, m.
    pub min_height_m: f64,
    /// Target pitch attitude, deg (15°).
    pub target_pitch_deg: f64,
    /// Rotation rate towards it, deg/s.
    pub pitch_rate_deg_s: f64,
}

impl Default for Recovery {
    fn default() -> Self {
        Self {
            trigger: Trigger::Rule,
            at_time_s: 0.0,
            at_along_m: 0.0,
            f_factor_threshold: 0.10,
            f_factor_time_constant_s: 2.0,
            speed_loss_m_s: 10.0,
            below_glide_slope_m: 20.0,
            min_height_m: 15.0,
            target_pitch_deg: 15.0,
            pitch_rate_deg_s: 2.5,
        }
    }
}

impl Recovery {
    /// Check the fields.
    pub fn validate(&self) -> Result<()> {
        require_non_negative("pilot.recovery.at_time_s", self.at_time_s, "finite and ≥ 0 s")?;
        require_within("pilot.recovery.at_along_m", self.at_along_m, -1e5, 1e5, "within ±100 km of the threshold")?;
        require_within("pilot.recovery.f_factor_threshold", self.f_factor_threshold, 0.0, 1.0, "within [0, 1]")?;
        require_positive("pilot.recovery.f_factor_time_constant_s", self.f_factor_time_constant_s, "finite and > 0 s")?;
        require_positive("pilot.recovery.speed_loss_m_s", self.speed_loss_m_s, "finite and > 0 m/s")?;
        require_positive("pilot.recovery.below_glide_slope_m", self.below_glide_slope_m, "finite and > 0 m")?;
        require_non_negative("pilot.recovery.min_height_m", self.min_height_m, "finite and ≥ 0 m")?;
        require_within("pilot.recovery.target_pitch_deg", self.target_pitch_deg, 5.0, 25.0, "within [5, 25] deg")?;
        require_within("pilot.recovery.pitch_rate_deg_s", self.pitch_rate_deg_s, 0.5, 10.0, "within [0.5, 10] deg/s")?;
        Ok(())
    }
}

/// What the pilot sees each frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Instruments {
    /// Time, s.
    pub t_s: f64,
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Pitch, bank, heading, rad.
    pub theta_rad: f64,
    /// Bank, rad.
    pub phi_rad: f64,
    /// Heading, rad.
    pub psi_rad: f64,
    /// Ground speed, north and east components, m/s (the track angle is
    /// [`Instruments::track_rad`], formed only by the laws that fly a track).
    pub ground_velocity_ne_m_s: [f64; 2],
    /// Body rates p, q, r, rad/s.
    pub rates_rad_s: [f64; 3],
    /// c.g. height above the runway, m.
    pub height_m: f64,
    /// Main-gear height, m.
    pub gear_height_m: f64,
    /// Vertical speed (up positive), m/s.
    pub vertical_speed_m_s: f64,
    /// Along-track position, m.
    pub along_m: f64,
    /// Cross-track position, m.
    pub cross_m: f64,
    /// Cross-track rate, m/s.
    pub cross_rate_m_s: f64,
    /// Runway heading, rad.
    pub runway_heading_rad: f64,
    /// Glide-slope angle, rad.
    pub glide_slope_rad: f64,
    /// Aim point past the threshold, m.
    pub aim_point_m: f64,
    /// F-factor (instantaneous), dimensionless.
    pub f_factor: f64,
}

impl Instruments {
    /// Ground track angle, rad (`atan2(v_east, v_north)`).
    #[inline]
    pub fn track_rad(&self) -> f64 {
        let [north, east] = self.ground_velocity_ne_m_s;
        east.atan2(north)
    }
}

/// Which law is flying.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Following the task's guidance.
    Track,
    /// Flare to touchdown.
    Flare,
    /// Windshear recovery / go-around.
    Recovery,
}

/// A pilot: gains, recovery law and state. Allocates nothing per step.
#[derive(Debug, Clone)]
pub struct Pilot {
    g: PilotGains,
    rec: Recovery,
    approach_speed_m_s: f64,
    alpha_ref_rad: f64,
    throttle_trim: f64,
    stick_shaker_alpha_rad: f64,
    int_h: f64,
    int_v: f64,
    int_flare: f64,
    /// Elevator trim the pilot adds during the recovery (∫ pitch error), deg.
    recovery_trim_deg: f64,
    lever: f64,
    washout: f64,
    f_filtered: f64,
    mode: Mode,
    recovery_start: Option<(f64, f64)>,
    flare_theta_deg: f64,
    last_theta_c_deg: f64,
    delay_frames: usize,
    buf: [[f64; 2]; MAX_DELAY_FRAMES],
    head: usize,
    /// Neuromuscular-lag states (elevator, aileron), rad.
    lagged: [f64; 2],
    /// Remnant states (elevator, aileron), deg.
    remnant: [f64; 2],
    remnant_rng: squall::rng::NoiseRng,
    /// The remnant's and the lag's discretisation factors at the last frame step.
    factors: StepFactors,
}

/// The exact-discretisation factors of the remnant and the neuromuscular lag at frame step
/// `dt_s`: they depend on the gains and the step alone, so they are formed once, not every
/// frame (the same bits).
#[derive(Debug, Clone, Copy)]
struct StepFactors {
    /// The frame step they were formed at, s.
    dt_s: f64,
    /// Remnant `a = exp(−Δt/T)`.
    remnant_a: f64,
    /// Remnant `b = √(1 − a²)`.
    remnant_b: f64,
    /// Neuromuscular lag `exp(−Δt/T_N)`.
    lag_a: f64,
}

impl StepFactors {
    fn new(g: &PilotGains, dt_s: f64) -> Self {
        let remnant_a = (-dt_s / g.remnant_time_constant_s).exp();
        Self {
            dt_s,
            remnant_a,
            remnant_b: (1.0 - remnant_a * remnant_a).sqrt(),
            lag_a: (-dt_s / g.neuromuscular_lag_s).exp(),
        }
    }
}

/// An angle wrapped into [−π, π), rad.
pub(crate) fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

impl Pilot {
    /// A pilot with gains `gains` and recovery law `recovery`, flying at approach speed
    /// `approach_speed_m_s` from a trim of angle of attack `alpha_trim_rad` and throttle
    /// `throttle_trim`, at frame step `dt_s`.
    pub fn new(
        gains: PilotGains,
        recovery: Recovery,
        approach_speed_m_s: f64,
        alpha_trim_rad: f64,
        throttle_trim: f64,
        stick_shaker_alpha_rad: f64,
        dt_s: f64,
    ) -> Result<Self> {
        gains.validate(dt_s)?;
        recovery.validate()?;
        let delay_frames = (gains.delay_s / dt_s).round() as usize;
        Ok(Self {
            g: gains,
            rec: recovery,
            approach_speed_m_s,
            alpha_ref_rad: alpha_trim_rad,
            throttle_trim,
            stick_shaker_alpha_rad,
            int_h: 0.0,
            int_v: 0.0,
            int_flare: 0.0,
            recovery_trim_deg: 0.0,
            lever: throttle_trim,
            washout: 0.0,
            f_filtered: 0.0,
            mode: Mode::Track,
            recovery_start: None,
            flare_theta_deg: 0.0,
            last_theta_c_deg: (alpha_trim_rad).to_degrees(),
            delay_frames,
            buf: [[0.0; 2]; MAX_DELAY_FRAMES],
            head: 0,
            lagged: [0.0; 2],
            remnant: [0.0; 2],
            remnant_rng: squall::rng::stream(0, "pilot/remnant"),
            factors: StepFactors::new(&gains, dt_s),
        })
    }

    /// Draw the remnant from stream `pilot/remnant` of `seed` (the run's seed), starting
    /// from its stationary distribution.
    pub fn seed_remnant(&mut self, seed: u64) {
        self.remnant_rng = squall::rng::stream(seed, "pilot/remnant");
        let sd = [self.g.remnant_elevator_deg, self.g.remnant_aileron_deg];
        for (x, s) in self.remnant.iter_mut().zip(sd) {
            *x = s * squall::rng::standard_normal(&mut self.remnant_rng);
        }
    }

    /// The law now flying.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Time the recovery began, s.
    pub fn recovery_time_s(&self) -> Option<f64> {
        self.recovery_start.map(|(t, _)| t)
    }

    /// The filtered F-factor the trigger rule watches.
    pub fn filtered_f_factor(&self) -> f64 {
        self.f_filtered
    }

    /// The gains.
    pub fn gains(&self) -> &PilotGains {
        &self.g
    }

    fn trigger_fires(&self, ins: &Instruments, guidance: &Guidance) -> bool {
        if self.rec.trigger == Trigger::AtPoint {
            return ins.along_m >= self.rec.at_along_m;
        }
        if !guidance.vertical.glide_slope {
            return false;
        }
        match self.rec.trigger {
            Trigger::Never => false,
            Trigger::AtPoint => ins.along_m >= self.rec.at_along_m,
            Trigger::AtTime => ins.t_s >= self.rec.at_time_s,
            Trigger::Rule => {
                if ins.height_m <= self.rec.min_height_m || self.mode == Mode::Flare {
                    return false;
                }
                let dist = (ins.aim_point_m - ins.along_m).max(0.0);
                let dot = dist * 0.35f64.to_radians().tan();
                let below_limit = self.rec.below_glide_slope_m.min(dot).max(6.0);
                self.f_filtered > self.rec.f_factor_threshold
                    || ins.airspeed_m_s < self.approach_speed_m_s - self.rec.speed_loss_m_s
                    || guidance.vertical.height_m - ins.height_m > below_limit
            }
        }
    }

    /// One frame: the commands for the instruments `ins` and the task's `guidance`.
    pub fn step(&mut self, ins: &Instruments, guidance: &Guidance, dt_s: f64) -> Commands {
        let g = self.g;
        let deg = std::f64::consts::PI / 180.0;
        let a = dt_s / (self.rec.f_factor_time_constant_s + dt_s);
        self.f_filtered += a * (ins.f_factor - self.f_filtered);
        if self.mode != Mode::Recovery && self.trigger_fires(ins, guidance) {
            self.mode = Mode::Recovery;
            self.recovery_start = Some((ins.t_s, ins.theta_rad.to_degrees()));
        }
        if self.mode == Mode::Track && guidance.vertical.glide_slope && ins.gear_height_m < g.flare_height_m {
            self.mode = Mode::Flare;
            self.flare_theta_deg = self.last_theta_c_deg;
        }
        let theta_deg = ins.theta_rad.to_degrees();
        let v = ins.airspeed_m_s.max(1.0);
        let (theta_c_deg, lever_target, phi_c_deg) = match self.mode {
            Mode::Recovery => {
                let (t0, th0) = self.recovery_start.unwrap_or((ins.t_s, theta_deg));
                let ramp = (th0 + self.rec.pitch_rate_deg_s * (ins.t_s - t0)).min(self.rec.target_pitch_deg);
                let pli = theta_deg + (self.stick_shaker_alpha_rad - ins.alpha_rad).to_degrees();
                (ramp.min(pli), 1.0, 0.0)
            }
            Mode::Flare => {
                let href = -(ins.gear_height_m.max(0.0) / g.flare_time_constant_s + 0.3);
                let e = href - ins.vertical_speed_m_s;
                self.int_flare += e * dt_s;
                let th = self.flare_theta_deg + g.flare_gain_deg_per_m_s * e + 0.3 * self.int_flare;
                let lever =
                    if ins.gear_height_m < g.retard_height_m { 0.0 } else { self.lever_law(ins, guidance, dt_s) };
                (th.clamp(-2.0, 10.0), lever, self.bank_command_deg(ins, guidance).clamp(-3.0, 3.0))
            }
            Mode::Track => {
                let vert = &guidance.vertical;
                let e_h = vert.height_m - ins.height_m;
                let i_lim = 3.0 / g.height_integral_gain_deg_per_m_s.max(1e-9);
                self.int_h = (self.int_h + e_h * dt_s).clamp(-i_lim, i_lim);
                let gamma_ref = (vert.rate_m_s / v).clamp(-0.3, 0.3).asin();
                let theta_ref = (self.alpha_ref_rad + gamma_ref).to_degrees();
                let th = theta_ref
                    + g.height_gain_deg_per_m * e_h
                    + g.height_integral_gain_deg_per_m_s * self.int_h
                    + g.sink_rate_gain_deg_per_m_s * (vert.rate_m_s - ins.vertical_speed_m_s);
                let [lo, hi] = g.pitch_command_limits_deg;
                (th.clamp(lo, hi), self.lever_law(ins, guidance, dt_s), self.bank_command_deg(ins, guidance))
            }
        };
        self.last_theta_c_deg = theta_c_deg;
        // lever, rate-limited
        let dl =
            (lever_target - self.lever).clamp(-g.throttle_rate_limit_per_s * dt_s, g.throttle_rate_limit_per_s * dt_s);
        self.lever = (self.lever + dl).clamp(0.0, 1.0);
        let [p, q, r] = ins.rates_rad_s;
        // In the recovery the pilot also trims out the pitch error (full thrust below the c.g.
        // needs a large steady elevator that the proportional loop alone leaves as a ≈ 1–2°
        // overshoot of the 15° target): 0.3 deg of elevator per deg·s, within ±10°.
        // Integrates only near the target (|error| < 1°), so the rotation itself does not wind
        // it up.
        if self.mode == Mode::Recovery && (theta_deg - theta_c_deg).abs() < 1.0 {
            self.recovery_trim_deg =
                (self.recovery_trim_deg + 0.3 * (theta_deg - theta_c_deg) * dt_s).clamp(-10.0, 10.0);
        }
        // remnant: x ← a x + σ √(1 − a²) η, stationary with SD σ (exact discretisation of a
        // first-order Gauss–Markov process)
        if self.factors.dt_s.to_bits() != dt_s.to_bits() {
            self.factors = StepFactors::new(&g, dt_s);
        }
        if g.remnant_elevator_deg > 0.0 || g.remnant_aileron_deg > 0.0 {
            let (a, b) = (self.factors.remnant_a, self.factors.remnant_b);
            for (x, s) in self.remnant.iter_mut().zip([g.remnant_elevator_deg, g.remnant_aileron_deg]) {
                *x = a * *x + s * b * squall::rng::standard_normal(&mut self.remnant_rng);
            }
        }
        let de_deg = g.pitch_gain_deg_per_deg * (theta_deg - theta_c_deg)
            + g.pitch_rate_gain_deg_per_deg_s * q.to_degrees()
            + self.recovery_trim_deg
            + self.remnant[0];
        let da_deg = g.bank_gain_deg_per_deg * (phi_c_deg - ins.phi_rad.to_degrees())
            - g.roll_rate_gain_deg_per_deg_s * p.to_degrees()
            + self.remnant[1];
        // washout: x follows r with τ; the damper acts on r − x
        self.washout += dt_s / g.yaw_damper_washout_s * (r - self.washout);
        let dr = g.yaw_damper_gain_s * (r - self.washout);
        // pure delay on the manual controls
        self.buf[self.head] = [de_deg * deg, da_deg * deg];
        let out_idx = (self.head + MAX_DELAY_FRAMES - self.delay_frames) % MAX_DELAY_FRAMES;
        let [de, da] = self.buf[out_idx];
        self.head = (self.head + 1) % MAX_DELAY_FRAMES;
        // neuromuscular lag 1/(1 + T_N s), exact for a command held over the frame
        let [de, da] = if g.neuromuscular_lag_s > 0.0 {
            let a = self.factors.lag_a;
            for (y, u) in self.lagged.iter_mut().zip([de, da]) {
                *y = a * *y + (1.0 - a) * u;
            }
            self.lagged
        } else {
            [de, da]
        };
        Commands { elevator_rad: de, aileron_rad: da, rudder_rad: dr, throttle: self.lever, brake: 0.0 }
    }

    fn lever_law(&mut self, ins: &Instruments, guidance: &Guidance, dt_s: f64) -> f64 {
        let g = &self.g;
        let e_v = guidance.speed_m_s - ins.airspeed_m_s;
        let unclamped = self.throttle_trim + g.speed_gain_per_m_s * e_v + g.speed_integral_gain_per_m * self.int_v;
        // anti-windup: integrate only while the demand is inside the lever range or the error
        // drives it back inside
        let saturated_high = unclamped >= 1.0 && e_v > 0.0;
        let saturated_low = unclamped <= 0.0 && e_v < 0.0;
        if !(saturated_high || saturated_low) {
            self.int_v += e_v * dt_s;
        }
        unclamped.clamp(0.0, 1.0)
    }

    fn bank_command_deg(&self, ins: &Instruments, guidance: &Guidance) -> f64 {
        let g = &self.g;
        let err = match guidance.lateral {
            Lateral::Heading(psi_c) => wrap(psi_c - ins.psi_rad),
            Lateral::Course { offset_m } => {
                let e = ins.cross_m - offset_m;
                let corr = (g.cross_track_gain_deg_per_m * e
                    + g.cross_track_rate_gain_deg_per_m_s * ins.cross_rate_m_s)
                    .clamp(-g.intercept_limit_deg, g.intercept_limit_deg);
                wrap(ins.runway_heading_rad - corr.to_radians() - ins.track_rad())
            }
        };
        (g.heading_gain_deg_per_deg * err.to_degrees()).clamp(-g.bank_limit_deg, g.bank_limit_deg)
    }
}
