//! The ground phases: the takeoff run from brake release (the executive of [`crate::sim`]
//! with the gear model on and the takeoff pilot of [`crate::takeoff_pilot`]), the rollout
//! after an approach's touchdown, and the takeoff's Part 60 cues (docs/aircraft-747.md §8).
//!
//! A takeoff frame runs in the order of the approach's (atmosphere, sensing, pilot,
//! aircraft, log). Events: brake release at t = 0; V_R when the airspeed first reaches it;
//! **liftoff** at the first frame with no strut on the runway after V_R (a wheel touching
//! again before the main gear has been 3 m up cancels it); the **end** when the c.g. is
//! `end_height_m` above the runway. The run also ends at a ground contact after the main
//! gear has been 3 m up ([`Outcome::GroundContactAfterLiftoff`]) or at the runway end on
//! the ground ([`Outcome::Overrun`]).
//!
//! **Survived** ([`TakeoffEvents::survived`]): the end height reached with no ground contact
//! after liftoff and α below the stall α throughout.

use crate::eom::{Commands, Dynamics, EomForm, FrameHold, State};
use crate::gear::{Gear, GearInput};
use crate::sim::{Outcome, Row, RunResult, SimError, Simulation, Summary};
use crate::takeoff_pilot::{Phase, TakeoffInstruments, TakeoffPilot};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};
use squall::downburst::hazard::{CueSummary, FFactorAverage};
use squall::field::Vec3;

/// The takeoff's events and figures (the summary's `takeoff` entry).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct TakeoffEvents {
    /// Brake release, s (the run's t = 0).
    pub brake_release_s: f64,
    /// V_R reached (rotation begins), s.
    pub rotation_s: Option<f64>,
    /// Liftoff, s.
    pub liftoff_s: Option<f64>,
    /// Ground roll from brake release to liftoff (c.g. distance along the runway), m.
    pub liftoff_distance_m: Option<f64>,
    /// Airspeed at liftoff, m/s.
    pub liftoff_airspeed_m_s: Option<f64>,
    /// Airspeed when the main gear passes the 35 ft screen height, m/s.
    pub screen_airspeed_m_s: Option<f64>,
    /// Distance from brake release to the 35 ft screen height (the all-engine takeoff
    /// distance without the FAR 25.113 margin), m.
    pub screen_distance_m: Option<f64>,
    /// The end height reached, s.
    pub end_height_s: Option<f64>,
    /// Lowest main-gear height after the main gear has passed the 35 ft screen height, m.
    pub min_gear_height_after_liftoff_m: Option<f64>,
    /// Highest α, deg.
    pub max_alpha_deg: f64,
    /// Ground contact after liftoff, s.
    pub ground_contact_after_liftoff_s: Option<f64>,
    /// Recovery start, s.
    pub recovery_s: Option<f64>,
    /// Smallest ratio of airspeed gain to ground-speed gain over 3 s of the roll above
    /// 15 m/s ground speed (1 in calm air; the airspeed stagnation cue when ≤ 0.5).
    pub min_roll_airspeed_gain_ratio: Option<f64>,
    /// Airspeed stagnation during the roll (the ratio at or below 0.5).
    pub airspeed_stagnation_cue: bool,
    /// End height reached, no ground contact after liftoff, α below the stall α throughout.
    pub survived: bool,
}

/// Ratio at or below which the roll's airspeed is "stagnating": the wind takes at least
/// half of what the thrust gains (squall's definition of the Part 60 cue).
pub const STAGNATION_RATIO: f64 = 0.5;
/// Window of the stagnation ratio, s.
pub const STAGNATION_WINDOW_S: f64 = 3.0;
/// The screen height of the takeoff distance, 35 ft, m.
pub const SCREEN_HEIGHT_M: f64 = 10.668;
/// Airspeed from which α counts for the highest α and the stick shaker, m/s.
pub const ALPHA_MIN_AIRSPEED_M_S: f64 = 30.0;
/// Main-gear height above which the aircraft counts as airborne for good, m.
pub const AIRBORNE_HEIGHT_M: f64 = 3.0;

/// The Part 60 cues of a takeoff through a shear: the largest changes within 60 s of the
/// differences between the shear run `shear` and the calm run `calm` of the same scenario
/// (same weight, configuration and pilot), sampled at the same times since brake release —
/// the airspeed, vertical speed and pitch the shear alone changed (a normal takeoff changes
/// all three far beyond the thresholds by itself). Rows are matched by time over the
/// shorter history.
pub fn cues_against_calm(shear: &[Row], calm: &[Row]) -> CueSummary {
    let n = shear.len().min(calm.len());
    let (mut t, mut v, mut h, mut th) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for (a, b) in shear.iter().zip(calm.iter()).take(n) {
        t.push(a.t_s);
        v.push(a.airspeed_m_s - b.airspeed_m_s);
        h.push(a.vertical_speed_m_s - b.vertical_speed_m_s);
        th.push((a.theta_deg - b.theta_deg).to_radians());
    }
    CueSummary::from_history(&t, &v, &h, Some(&th), 60.0)
}

/// Smallest airspeed-gain / ground-speed-gain ratio over `STAGNATION_WINDOW_S` windows of
/// the roll samples `(t, airspeed, ground speed)` above 15 m/s ground speed.
fn min_gain_ratio(roll: &[(f64, f64, f64)]) -> Option<f64> {
    let mut best: Option<f64> = None;
    let mut j = 0;
    for (i, &(ti, vai, vgi)) in roll.iter().enumerate() {
        if vgi < 15.0 {
            continue;
        }
        j = j.max(i);
        while j < roll.len() && roll[j].0 - ti < STAGNATION_WINDOW_S {
            j += 1;
        }
        let Some(&(_, vaj, vgj)) = roll.get(j) else { break };
        if vgj - vgi > 1.0 {
            let r = (vaj - vai) / (vgj - vgi);
            best = Some(best.map_or(r, |b: f64| b.min(r)));
        }
    }
    best
}

/// The takeoff run of `sim` (its task is a takeoff).
pub(crate) fn run(mut sim: Simulation) -> Result<RunResult, SimError> {
    let crate::task::TaskKind::Takeoff(task) = *sim.task.kind() else {
        return Err(SimError::Config(squall::error::Error::Invalid("not a takeoff task".into())));
    };
    let st = sim.settings;
    let dt = st.dt_s;
    let gear = match sim.gear.take() {
        Some(g) => g,
        None => Gear::new(Default::default(), sim.aircraft.data())?,
    };
    let data = sim.aircraft.data().clone();
    let mut pilot = TakeoffPilot::new(sim.gains, sim.recovery, task, data.stick_shaker_alpha_rad, dt)?;
    let ils = *sim.task.ils();
    // at rest on the struts, brakes released at t = 0
    let (p0, psi0, _, _) = sim.task.start();
    let (h0, theta0) = gear.static_attitude(data.mass_kg);
    let p0 = Vec3::new(p0.x, p0.y, -h0);
    let att = UnitQuaternion::from_euler_angles(0.0, theta0, psi0);
    let c0 = att.to_rotation_matrix().matrix().transpose();
    let vel = match st.eom_form {
        EomForm::Inertial => Vec3::zeros(),
        _ => -(c0 * sim.atmosphere.wind_ned_m_s(p0, &c0, 0.0)),
    };
    let idle = data.idle_thrust_per_engine_n;
    sim.state = State::new(p0, vel, att, Vec3::zeros(), [0.0; 3], [idle; 4]);
    let stab = sim.trim.stabilizer_rad;
    let max_frames = (st.max_time_s / dt).ceil() as u64;
    let mut rows = Vec::with_capacity((max_frames as usize) / st.log_every + 2);
    let mut roll = Vec::with_capacity((max_frames as usize) / st.log_every + 2);
    let mut f_avg = FFactorAverage::new();
    let (mut min_v, mut max_v, mut max_alpha, mut shaker, mut max_f, mut max_f1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut cmd = Commands { throttle: 1.0, ..Default::default() };
    let (mut prev_alpha, mut alpha_dot) = (0.0, 0.0);
    let (mut t, mut frame) = (0.0, 0u64);
    let mut ev = TakeoffEvents {
        brake_release_s: 0.0,
        rotation_s: None,
        liftoff_s: None,
        liftoff_distance_m: None,
        liftoff_airspeed_m_s: None,
        screen_airspeed_m_s: None,
        screen_distance_m: None,
        end_height_s: None,
        min_gear_height_after_liftoff_m: None,
        max_alpha_deg: f64::NEG_INFINITY,
        ground_contact_after_liftoff_s: None,
        recovery_s: None,
        min_roll_airspeed_gain_ratio: None,
        airspeed_stagnation_cue: false,
        survived: false,
    };
    let (mut airborne, mut screen) = (false, false);
    let mut outcome = Outcome::TimeLimit;
    let start_along = task.start_along_m;
    let (sh, ch) = ils.runway_heading_rad.sin_cos();
    loop {
        let c = sim.state.dcm_ned_to_body();
        let pos = sim.state.position_ned_m();
        let (kin, dist) = sim.step_atmosphere(t, dt, Some(&gear))?;
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: st.eom_form, gear: Some(&gear) };
        let mut k1 = [0.0; crate::eom::N_STATE];
        let out =
            dynamics.sense(&sim.state, &kin, &dist, crate::eom::FrameControls::new(&cmd, stab, alpha_dot), &mut k1);
        if frame > 0 {
            alpha_dot = (out.alpha_rad - prev_alpha) / dt;
        }
        prev_alpha = out.alpha_rad;
        let rates = sim.state.body_rates_rad_s();
        let v_e = out.velocity_ned_m_s;
        let gl = gear.loads(&pos, &c, &v_e, &rates, &GearInput { rudder_rad: sim.state.surfaces_rad()[2], brake: 0.0 });
        let on_ground = gl.on_ground();
        let euler = squall::frames::euler_from_dcm_ned_to_body(&c);
        let (along, cross) = ils.along_cross_m(&pos);
        let along_speed = v_e.x * ch + v_e.y * sh;
        let cross_rate = -v_e.x * sh + v_e.y * ch;
        let height = -pos.z;
        let ff = out.disturbance.f_factor;
        let ins = TakeoffInstruments {
            t_s: t,
            airspeed_m_s: out.airspeed_m_s,
            alpha_rad: out.alpha_rad,
            theta_rad: euler.theta_rad,
            phi_rad: euler.phi_rad,
            relative_heading_rad: crate::pilot::wrap(euler.psi_rad - ils.runway_heading_rad),
            relative_track_rad: crate::pilot::wrap(v_e.y.atan2(v_e.x) - ils.runway_heading_rad),
            rates_rad_s: [rates.x, rates.y, rates.z],
            along_m: along,
            cross_m: cross,
            cross_rate_m_s: cross_rate,
            on_ground,
            f_factor: ff,
        };
        cmd = pilot.step(&ins, dt);
        dynamics.command_rates(&sim.state, &cmd, &mut k1);
        // events
        if ev.rotation_s.is_none() && pilot.phase() != Phase::Roll {
            ev.rotation_s = Some(t);
        }
        if ev.rotation_s.is_some() && !on_ground && ev.liftoff_s.is_none() {
            ev.liftoff_s = Some(t);
            ev.liftoff_distance_m = Some(along - start_along);
            ev.liftoff_airspeed_m_s = Some(out.airspeed_m_s);
        }
        if on_ground && !airborne && ev.liftoff_s.is_some() {
            // a bounce before the aircraft is clear: liftoff not yet
            ev.liftoff_s = None;
            ev.liftoff_distance_m = None;
            ev.liftoff_airspeed_m_s = None;
        }
        if ev.liftoff_s.is_some() && out.gear_height_m > AIRBORNE_HEIGHT_M {
            airborne = true;
        }
        if ev.liftoff_s.is_some() && out.gear_height_m > SCREEN_HEIGHT_M && !screen {
            screen = true;
            ev.screen_airspeed_m_s = Some(out.airspeed_m_s);
            ev.screen_distance_m = Some(along - start_along);
        }
        if screen {
            let m = ev.min_gear_height_after_liftoff_m.map_or(out.gear_height_m, |m| m.min(out.gear_height_m));
            ev.min_gear_height_after_liftoff_m = Some(m);
        }
        min_v = min_v.min(out.airspeed_m_s);
        max_v = max_v.max(out.airspeed_m_s);
        // α means nothing at walking pace: it counts from 30 m/s of airspeed
        if out.airspeed_m_s >= ALPHA_MIN_AIRSPEED_M_S {
            max_alpha = max_alpha.max(out.alpha_rad);
        }
        if out.airspeed_m_s >= ALPHA_MIN_AIRSPEED_M_S && out.alpha_rad >= data.stick_shaker_alpha_rad {
            shaker += dt;
        }
        max_f = max_f.max(ff);
        max_f1 = max_f1.max(f_avg.push(ff, v_e.norm() * dt));
        let surf = sim.state.surfaces_rad();
        let nz = -out.loads.force_body_n.z / (data.mass_kg * crate::aircraft::G_M_S2);
        if frame.is_multiple_of(st.log_every as u64) {
            if on_ground && ev.liftoff_s.is_none() {
                roll.push((t, out.airspeed_m_s, along_speed));
            }
            let view = crate::frame_log::FrameView {
                frame,
                t_s: t,
                dt_s: dt,
                out: &out,
                zone: 0,
                on_glide_slope: false,
                cmd: &cmd,
                position_ned_m: pos,
                euler,
                rates_rad_s: rates,
                surfaces_rad: surf,
                along_m: along,
                cross_m: cross,
                height_m: height,
                glide_slope_height_m: 0.0,
                load_factor_g: nz,
                recovery: pilot.recovery_time_s().is_some(),
            };
            rows.push(view.row());
        }
        // termination on the start-of-frame state
        if airborne && on_ground {
            ev.ground_contact_after_liftoff_s = Some(t);
            outcome = Outcome::GroundContactAfterLiftoff;
            break;
        }
        if on_ground && along > ils.runway_length_m {
            outcome = Outcome::Overrun;
            break;
        }
        if height >= task.end_height_m {
            ev.end_height_s = Some(t);
            outcome = Outcome::Climbed;
            break;
        }
        if frame >= max_frames {
            break;
        }
        let ctl = crate::eom::FrameControls::new(&cmd, stab, alpha_dot);
        let hold = FrameHold::new(&sim.atmosphere, sim.state.position_ned_m(), t, &out);
        dynamics.rk4_step_from(&mut sim.state, &k1, &hold, t, dt, ctl);
        t = crate::sim::frame_time_s(frame + 1, dt);
        frame += 1;
        check_finite(&sim.state, t)?;
    }
    ev.max_alpha_deg = max_alpha.to_degrees();
    ev.recovery_s = pilot.recovery_time_s();
    ev.min_roll_airspeed_gain_ratio = min_gain_ratio(&roll);
    ev.airspeed_stagnation_cue = ev.min_roll_airspeed_gain_ratio.is_some_and(|r| r <= STAGNATION_RATIO);
    ev.survived =
        outcome == Outcome::Climbed && ev.ground_contact_after_liftoff_s.is_none() && max_alpha < data.stall_alpha_rad;
    // the in-run cues over the established climb (20 s after liftoff on): a calm climb
    // shows none; the shear's cues are measured against the calm run (`cues_against_calm`)
    let climb_from = ev.liftoff_s.map_or(f64::INFINITY, |t| t + 20.0);
    let part60_cues = {
        let climb: Vec<&Row> = rows.iter().filter(|r| r.t_s >= climb_from).collect();
        let t: Vec<f64> = climb.iter().map(|r| r.t_s).collect();
        let v: Vec<f64> = climb.iter().map(|r| r.airspeed_m_s).collect();
        let h: Vec<f64> = climb.iter().map(|r| r.vertical_speed_m_s).collect();
        let th: Vec<f64> = climb.iter().map(|r| r.theta_deg.to_radians()).collect();
        CueSummary::from_history(&t, &v, &h, Some(&th), 60.0)
    };
    let summary = Summary {
        outcome,
        duration_s: t,
        frames: frame,
        trim_alpha_deg: sim.trim.alpha_rad.to_degrees(),
        trim_theta_deg: sim.trim.theta_rad.to_degrees(),
        trim_thrust_kn: sim.trim.thrust_total_n / 1e3,
        touchdown: None,
        gs_plus: None,
        gs_minus: None,
        v_plus_m_s: None,
        v_minus_m_s: None,
        fpdp_min_glide_slope_height_m: st.fpdp_min_glide_slope_height_m,
        min_airspeed_m_s: min_v,
        max_airspeed_m_s: max_v,
        max_alpha_deg: max_alpha.to_degrees(),
        stick_shaker_s: shaker,
        max_below_glide_slope_m: 0.0,
        max_above_glide_slope_m: 0.0,
        encounter_max_below_glide_slope_m: 0.0,
        max_f_factor: max_f,
        max_f_factor_1km: max_f1,
        recovery_time_s: pilot.recovery_time_s(),
        part60_cues,
        zones: Vec::new(),
        takeoff: Some(ev),
        rollout: None,
    };
    Ok(RunResult { summary, rows })
}

/// Stop a run whose state is non-finite or running away (as the approach's executive).
pub(crate) fn check_finite(s: &State, t: f64) -> Result<(), SimError> {
    if !s.is_finite() {
        return Err(SimError::Diverged { t_s: t, what: "a state variable became non-finite".into() });
    }
    let v = s.velocity_body_m_s().norm();
    if !(v < 400.0) || s.body_rates_rad_s().amax() > 5.0 {
        return Err(SimError::Diverged {
            t_s: t,
            what: format!(
                "runaway state: body speed {v:.1} m/s, largest body rate {:.2} rad/s",
                s.body_rates_rad_s().amax()
            ),
        });
    }
    Ok(())
}

/// The rollout after touchdown to a stop (`[sim] rollout = true` on approach runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rollout {
    /// Nose gear on the runway, s.
    pub nose_gear_down_s: Option<f64>,
    /// Stopped (ground speed below 0.5 m/s), s; `None` when the rollout's 150 s ran out.
    pub stop_s: Option<f64>,
    /// Where the c.g. stopped, m past the threshold.
    pub stop_along_m: f64,
    /// Landing distance: from the threshold to the stop, m.
    pub landing_distance_m: f64,
    /// From the touchdown point to the stop, m.
    pub rollout_distance_m: f64,
    /// Largest deceleration along the runway, m/s².
    pub max_deceleration_m_s2: f64,
}

/// Brake setting of the rollout (a medium autobrake: μ ≈ 0.3 with the default gear).
pub const ROLLOUT_BRAKE: f64 = 0.6;

/// Roll out from the touchdown state of `sim` at `t0_s` (main gear at `touchdown_along_m`)
/// to a stop: idle thrust, elevator neutral so the nose comes down, then brakes at
/// [`ROLLOUT_BRAKE`] with the nose gear on the runway, pedals on the centreline. No ground
/// spoilers or reversers are modelled, so the distance is an upper figure.
pub(crate) fn rollout(sim: &mut Simulation, t0_s: f64, touchdown_along_m: f64) -> Result<Rollout, SimError> {
    let st = sim.settings;
    let dt = st.dt_s;
    let gear = match sim.gear.take() {
        Some(g) => g,
        None => Gear::new(Default::default(), sim.aircraft.data())?,
    };
    let ils = *sim.task.ils();
    let stab = sim.trim.stabilizer_rad;
    let (sh, ch) = ils.runway_heading_rad.sin_cos();
    let (mut t, mut alpha_dot, mut prev_alpha) = (t0_s, 0.0, f64::NAN);
    let mut cmd = Commands::default();
    let mut out = Rollout {
        nose_gear_down_s: None,
        stop_s: None,
        stop_along_m: 0.0,
        landing_distance_m: 0.0,
        rollout_distance_m: 0.0,
        max_deceleration_m_s2: 0.0,
    };
    let mut prev_speed: Option<f64> = None;
    while t - t0_s < 150.0 {
        let (kin, dist) = sim.step_atmosphere(t, dt, Some(&gear))?;
        let dynamics =
            Dynamics { aircraft: &sim.aircraft, atmosphere: &sim.atmosphere, form: st.eom_form, gear: Some(&gear) };
        let mut k1 = [0.0; crate::eom::N_STATE];
        let o = dynamics.sense(&sim.state, &kin, &dist, crate::eom::FrameControls::new(&cmd, stab, alpha_dot), &mut k1);
        if prev_alpha.is_finite() {
            alpha_dot = (o.alpha_rad - prev_alpha) / dt;
        }
        prev_alpha = o.alpha_rad;
        let pos = sim.state.position_ned_m();
        let c = sim.state.dcm_ned_to_body();
        let rates = sim.state.body_rates_rad_s();
        let v_e = o.velocity_ned_m_s;
        let gl = gear.loads(&pos, &c, &v_e, &rates, &GearInput { rudder_rad: sim.state.surfaces_rad()[2], brake: 0.0 });
        let (along, cross) = ils.along_cross_m(&pos);
        let along_speed = v_e.x * ch + v_e.y * sh;
        let cross_rate = -v_e.x * sh + v_e.y * ch;
        if out.nose_gear_down_s.is_none() && gl.normal_n[0] > 0.0 {
            out.nose_gear_down_s = Some(t);
        }
        if let Some(v0) = prev_speed {
            out.max_deceleration_m_s2 = out.max_deceleration_m_s2.max((v0 - along_speed) / dt);
        }
        prev_speed = Some(along_speed);
        out.stop_along_m = along;
        if along_speed < 0.5 {
            out.stop_s = Some(t);
            break;
        }
        let euler = squall::frames::euler_from_dcm_ned_to_body(&c);
        let rel = crate::pilot::wrap(euler.psi_rad - ils.runway_heading_rad);
        cmd = Commands {
            elevator_rad: 0.0,
            aileron_rad: (-2.0 * euler.phi_rad - rates.x).clamp(-0.35, 0.35),
            rudder_rad: (0.02 * cross + 0.1 * cross_rate + 2.0 * rel).clamp(-0.35, 0.35),
            throttle: 0.0,
            brake: if out.nose_gear_down_s.is_some() { ROLLOUT_BRAKE } else { 0.0 },
        };
        dynamics.command_rates(&sim.state, &cmd, &mut k1);
        let ctl = crate::eom::FrameControls::new(&cmd, stab, alpha_dot);
        let hold = FrameHold::new(&sim.atmosphere, sim.state.position_ned_m(), t, &o);
        dynamics.rk4_step_from(&mut sim.state, &k1, &hold, t, dt, ctl);
        t += dt;
        check_finite(&sim.state, t)?;
    }
    out.landing_distance_m = out.stop_along_m;
    out.rollout_distance_m = out.stop_along_m - touchdown_along_m;
    sim.gear = Some(gear);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In calm air the airspeed gains what the ground speed gains (ratio 1); a tailwind
    /// growing at half the acceleration halves it; the window is 3 s and starts at 15 m/s.
    #[test]
    fn roll_gain_ratio_by_hand() {
        let calm: Vec<_> = (0..300).map(|k| (0.1 * k as f64, 2.0 * 0.1 * k as f64, 2.0 * 0.1 * k as f64)).collect();
        assert!((min_gain_ratio(&calm).unwrap() - 1.0).abs() < 1e-12);
        // from t = 10 s (20 m/s) the tailwind grows at 1.2 m/s² against a 2 m/s² acceleration
        let shear: Vec<_> = (0..300)
            .map(|k| {
                let t = 0.1 * k as f64;
                (t, 2.0 * t - 1.2 * (t - 10.0).max(0.0), 2.0 * t)
            })
            .collect();
        let r = min_gain_ratio(&shear).unwrap();
        assert!((r - 0.4).abs() < 1e-9, "{r}");
        // nothing above 15 m/s: no ratio
        assert_eq!(min_gain_ratio(&calm[..70]), None);
    }
}
