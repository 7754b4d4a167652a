//! The approach executive's frame loop ([`crate::sim::Simulation::run`] for every task but
//! the takeoff): what changes from frame to frame ([`Approach`]) and the steps of one frame
//! in the order of [`crate::sim`]'s module documentation — the atmosphere and the sensing
//! ([`Approach::sense`]), the task and the pilot ([`Approach::command`]), the metrics and the
//! log ([`Approach::log_frame`]), the end of the run ([`Approach::check_end`]) and the
//! aircraft ([`Approach::advance`]); [`Approach::finish`] makes the run's summary.

use crate::aircraft::G_M_S2;
use crate::eom::{Commands, Dynamics, FrameHold, N_STATE, Outputs};
use crate::frame_log::{FrameView, GearSample, RunStats, part60_cues};
use crate::metrics::Fpdp;
use crate::pilot::{Instruments, Mode, wrap};
use crate::sim::{Outcome, Row, RunResult, SimError, Simulation, Summary, Touchdown};
use crate::takeoff::Rollout;
use crate::task::{Guidance, IlsFrame, Nav};
use squall::field::Vec3;
use squall::frames::EulerAngles;

/// One frame's start-of-frame state as sensed, and the task's guidance there.
pub(crate) struct Sensed {
    /// The first RK4 stage (with the new commands' rates once [`Approach::command`] ran).
    k1: [f64; N_STATE],
    /// The sensing stage's outputs.
    out: Outputs,
    /// c.g. position in F_E, m.
    position_ned_m: Vec3,
    /// Euler angles.
    euler: EulerAngles,
    /// Body rates p, q, r, rad/s.
    rates_rad_s: Vec3,
    /// Along-track position, m.
    along_m: f64,
    /// Cross-track position, m.
    cross_m: f64,
    /// c.g. height above the runway, m.
    height_m: f64,
}

impl Sensed {
    /// The frame slot [`Approach::sense`] fills every frame. Until the first frame it holds
    /// the outputs of `sim`'s initial state (the atmosphere evaluated there, not advanced:
    /// nothing of the run changes) and zeros.
    pub fn new(sim: &Simulation) -> Self {
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: sim.settings.eom_form, gear: None };
        let (k1, out) = dynamics.derivative(&sim.state, 0.0, &Commands::default(), sim.trim.stabilizer_rad, 0.0);
        Self {
            k1,
            out,
            position_ned_m: Vec3::zeros(),
            euler: EulerAngles::default(),
            rates_rad_s: Vec3::zeros(),
            along_m: 0.0,
            cross_m: 0.0,
            height_m: 0.0,
        }
    }
}

/// The approach's running state: the frame count and time, the pilot's last commands, the
/// α̇ estimate, the history and statistics so far, and how the run ended.
pub(crate) struct Approach {
    max_frames: u64,
    ils: IlsFrame,
    rows: Vec<Row>,
    stats: RunStats,
    cmd: Commands,
    prev_alpha: f64,
    alpha_dot: f64,
    t: f64,
    frame: u64,
    /// The main gear at the frame before (the touchdown is interpolated from it).
    pub prev_gear: Option<GearSample>,
    outcome: Outcome,
    touchdown: Option<Touchdown>,
    rollout: Option<Rollout>,
}

impl Approach {
    /// The state before the first frame of `sim` (history and samples reserved for the
    /// longest run).
    pub fn new(sim: &Simulation) -> Self {
        let st = sim.settings;
        let max_frames = (st.max_time_s / st.dt_s).ceil() as u64;
        Self {
            max_frames,
            ils: IlsFrame::new(*sim.task.ils()),
            rows: Vec::with_capacity((max_frames as usize) / st.log_every + 2),
            stats: RunStats::new(max_frames),
            cmd: Commands { throttle: sim.trim.throttle, ..Default::default() },
            prev_alpha: sim.trim.alpha_rad,
            alpha_dot: 0.0,
            t: 0.0,
            frame: 0,
            prev_gear: None,
            outcome: Outcome::TimeLimit,
            touchdown: None,
            rollout: None,
        }
    }

    /// Frame steps 1 and 2: the atmosphere advances and the first RK stage at the
    /// start-of-frame state senses it (with the last frame's commands), written into the
    /// frame's slot `s` (one slot for the whole run: nothing this size is moved per frame);
    /// the α̇ estimate follows.
    pub fn sense(&mut self, sim: &mut Simulation, s: &mut Sensed) -> Result<(), SimError> {
        let dt = sim.settings.dt_s;
        // 1. atmosphere: the frame sources advance, the disturbance at the frame start
        let (kin, dist) = sim.step_atmosphere(self.t, dt, None)?;
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: sim.settings.eom_form, gear: None };
        // 2. sensing (first RK stage)
        let stab = sim.trim.stabilizer_rad;
        let ctl = crate::eom::FrameControls::new(&self.cmd, stab, self.alpha_dot);
        dynamics.sense_into(&sim.state, &kin, &dist, ctl, &mut s.k1, &mut s.out);
        if self.frame > 0 {
            self.alpha_dot = (s.out.alpha_rad - self.prev_alpha) / dt;
        }
        self.prev_alpha = s.out.alpha_rad;
        // the frame-start attitude and position (kinematics of the state, which the
        // atmosphere step leaves as they were)
        let pos = kin.position_ned_m;
        s.euler = squall::frames::euler_from_dcm_ned_to_body(&kin.dcm_ned_to_body);
        (s.along_m, s.cross_m) = self.ils.along_cross_m(&pos);
        s.position_ned_m = pos;
        s.rates_rad_s = sim.state.body_rates_rad_s();
        s.height_m = -pos.z;
        Ok(())
    }

    /// Frame step 3: the task's guidance and the pilot's commands for the sensed frame
    /// `s`, whose first stage takes the commands' actuator and engine rates.
    pub fn command(&mut self, sim: &mut Simulation, s: &mut Sensed) -> Guidance {
        let (dt, ils, out) = (sim.settings.dt_s, &self.ils, &s.out);
        let v_e = out.velocity_ned_m_s;
        let (sh, ch) = ils.heading_sin_cos();
        let along_speed = v_e.x * ch + v_e.y * sh;
        let cross_rate = -v_e.x * sh + v_e.y * ch;
        let (euler, rates, height) = (s.euler, s.rates_rad_s, s.height_m);
        let nav = Nav {
            along_m: s.along_m,
            cross_m: s.cross_m,
            height_m: height,
            along_speed_m_s: along_speed,
            relative_heading_rad: wrap(euler.psi_rad - ils.runway_heading_rad),
        };
        let guidance: Guidance = sim.task.guidance(&nav, dt);
        let ins = Instruments {
            t_s: self.t,
            airspeed_m_s: out.airspeed_m_s,
            alpha_rad: out.alpha_rad,
            theta_rad: euler.theta_rad,
            phi_rad: euler.phi_rad,
            psi_rad: euler.psi_rad,
            ground_velocity_ne_m_s: [v_e.x, v_e.y],
            rates_rad_s: [rates.x, rates.y, rates.z],
            height_m: height,
            gear_height_m: out.gear_height_m,
            vertical_speed_m_s: -v_e.z,
            along_m: s.along_m,
            cross_m: s.cross_m,
            cross_rate_m_s: cross_rate,
            runway_heading_rad: ils.runway_heading_rad,
            glide_slope_rad: ils.glide_slope_rad,
            aim_point_m: ils.aim_point_m,
            f_factor: out.disturbance.f_factor,
        };
        self.cmd = sim.pilot.step(&ins, &guidance, dt);
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: sim.settings.eom_form, gear: None };
        dynamics.command_rates(&sim.state, &self.cmd, &mut s.k1);
        guidance
    }

    /// Frame step 5 for the start-of-frame state: the frame's channels to the statistics,
    /// every `log_every` frames its row to the history. Returns the main gear's sample.
    pub fn log_frame(&mut self, sim: &Simulation, s: &Sensed, guidance: &Guidance) -> GearSample {
        let (st, out, height) = (&sim.settings, &s.out, s.height_m);
        let h_gs = self.ils.glide_slope_height_m(s.along_m);
        let recovery = sim.pilot.mode() == Mode::Recovery;
        let surf = sim.state.surfaces_rad();
        let nz = -out.loads.force_body_n.z / (sim.aircraft.data().mass_kg * G_M_S2);
        let h_err = guidance.vertical.height_m - height;
        // against the commanded track (intercepts and the sidestep included); zone 1 holds
        // a heading and commands no track
        let cross_err = sim.task.track().map_or(0.0, |l| l.error_m(s.along_m, s.cross_m));
        let intended = sim.atmosphere.intended_sigmas(height.max(0.0)).unwrap_or([0.0; 3]);
        let held = sim.atmosphere.frame_gusts();
        let vals = [
            surf[0].to_degrees(),
            surf[1].to_degrees(),
            surf[2].to_degrees(),
            self.cmd.throttle,
            s.euler.theta_rad.to_degrees(),
            s.euler.phi_rad.to_degrees(),
            out.airspeed_m_s,
            out.alpha_rad.to_degrees(),
            h_err,
            cross_err,
            nz,
            held.wind_body_m_s.x,
            held.wind_body_m_s.y,
            held.wind_body_m_s.z,
            intended[0],
            intended[1],
            intended[2],
        ];
        let view = FrameView {
            frame: self.frame,
            t_s: self.t,
            dt_s: st.dt_s,
            out,
            zone: guidance.zone,
            on_glide_slope: guidance.vertical.glide_slope,
            cmd: &self.cmd,
            position_ned_m: s.position_ned_m,
            euler: s.euler,
            rates_rad_s: s.rates_rad_s,
            surfaces_rad: surf,
            along_m: s.along_m,
            cross_m: s.cross_m,
            height_m: height,
            glide_slope_height_m: h_gs,
            load_factor_g: nz,
            recovery,
        };
        self.stats.record(&view, vals, st, sim.aircraft.data().stick_shaker_alpha_rad);
        if self.frame.is_multiple_of(st.log_every as u64) {
            self.rows.push(view.row());
        }
        view.gear()
    }

    /// The termination checks on the start-of-frame state: main-gear contact (interpolated
    /// between the frame before and `gear`; the rollout flown after a landing when asked),
    /// the climb-out after a recovery, the time limit. True when the run ends here.
    pub fn check_end(&mut self, sim: &mut Simulation, s: &Sensed, gear: GearSample) -> Result<bool, SimError> {
        let st = sim.settings;
        if s.out.gear_height_m <= 0.0 && -s.out.velocity_ned_m_s.z <= 0.0 && self.frame > 0 {
            // interpolate the contact between the previous frame and this one
            let td = gear.touchdown(self.prev_gear, &self.ils);
            let a = td.along_m;
            self.touchdown = Some(td);
            self.outcome = if a >= 0.0 { Outcome::Landed } else { Outcome::GroundContactShort };
            if st.rollout && self.outcome == Outcome::Landed {
                self.rollout = Some(crate::takeoff::rollout(sim, self.t, a)?);
            }
            return Ok(true);
        }
        if let Some(tr) = sim.pilot.recovery_time_s()
            && self.t - tr >= st.climb_out_s
        {
            self.outcome = Outcome::GoAround;
            return Ok(true);
        }
        Ok(self.frame >= self.max_frames)
    }

    /// Frame step 4: the remaining RK4 stages over the frame with the commands and the
    /// frame gusts held; a non-finite or runaway state stops the run.
    pub fn advance(&mut self, sim: &mut Simulation, s: &Sensed) -> Result<(), SimError> {
        let dt = sim.settings.dt_s;
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: sim.settings.eom_form, gear: None };
        let stab = sim.trim.stabilizer_rad;
        let hold = FrameHold::new(&sim.atmosphere, sim.state.position_ned_m(), self.t, &s.out);
        dynamics.rk4_step_from(
            &mut sim.state,
            &s.k1,
            &hold,
            self.t,
            dt,
            crate::eom::FrameControls::new(&self.cmd, stab, self.alpha_dot),
        );
        self.t += dt;
        self.frame += 1;
        let state = &sim.state;
        if !state.is_finite() {
            return Err(SimError::Diverged { t_s: self.t, what: "a state variable became non-finite".into() });
        }
        let v = state.velocity_body_m_s().norm();
        if !(v < 400.0) || state.body_rates_rad_s().amax() > 5.0 {
            return Err(SimError::Diverged {
                t_s: self.t,
                what: format!(
                    "runaway state: body speed {v:.1} m/s, largest body rate {:.2} rad/s",
                    state.body_rates_rad_s().amax()
                ),
            });
        }
        Ok(())
    }

    /// The run's result: its summary (outcome, trim, touchdown, FPDPs, extremes, cues, zone
    /// statistics, rollout) and time history.
    pub fn finish(self, sim: &Simulation) -> RunResult {
        let (st, stats, trim) = (&sim.settings, &self.stats, &sim.trim);
        let f: Fpdp = stats.fpdp(st);
        let summary = Summary {
            outcome: self.outcome,
            duration_s: self.t,
            frames: self.frame,
            trim_alpha_deg: trim.alpha_rad.to_degrees(),
            trim_theta_deg: trim.theta_rad.to_degrees(),
            trim_thrust_kn: trim.thrust_total_n / 1e3,
            touchdown: self.touchdown,
            gs_plus: f.gs_plus,
            gs_minus: f.gs_minus,
            v_plus_m_s: f.v_plus_m_s,
            v_minus_m_s: f.v_minus_m_s,
            fpdp_min_glide_slope_height_m: st.fpdp_min_glide_slope_height_m,
            min_airspeed_m_s: stats.min_airspeed_m_s,
            max_airspeed_m_s: stats.max_airspeed_m_s,
            max_alpha_deg: stats.max_alpha_rad.to_degrees(),
            stick_shaker_s: stats.stick_shaker_s,
            max_below_glide_slope_m: stats.max_below_m,
            max_above_glide_slope_m: stats.max_above_m,
            encounter_max_below_glide_slope_m: stats.encounter_below_m,
            max_f_factor: stats.max_f_factor,
            max_f_factor_1km: stats.max_f_factor_1km,
            recovery_time_s: sim.pilot.recovery_time_s(),
            part60_cues: part60_cues(&self.rows, st.fpdp_min_glide_slope_height_m),
            zones: stats.zone_stats(),
            takeoff: None,
            rollout: self.rollout,
        };
        RunResult { summary, rows: self.rows }
    }
}
