//! Rigid-body equations of motion over a flat earth, F_E = NED, with the wind entering only
//! through [`squall::coupling`] (Robinson & Reid 1990, Eqs. 1–7).
//!
//! ## State (20 numbers, [`State`])
//! c.g. position in F_E (m); a velocity in body axes (m/s, see [`EomForm`]); the attitude
//! quaternion `q_EB` (body → earth; `C_BE = R(q)ᵀ`); body rates ω_B (rad/s); elevator,
//! aileron and rudder actuator positions (rad); the four engines' thrusts (N).
//!
//! ## The two forms of the translational equation ([`EomForm`])
//! * [`EomForm::Inertial`] integrates the **inertial** velocity in body axes,
//!   `V̇_Bi = A_B/m + g_B − ω × V_Bi`, and forms the air velocity `V_B = V_Bi − W_B` (Eq. 3)
//!   wherever it is needed. No wind rate is needed at all, so the Eq. 5 trap cannot occur.
//!   This is the default.
//! * [`EomForm::Eq5`] integrates the **air-relative** velocity with Eq. 5 exactly as the
//!   paper writes it, `V̇_B = A_B/m + g_B − Ẇ_B − ω × (V_B + W_B)`, with `Ẇ_B` the rate of the
//!   body-axis wind components (`Disturbance::wind_component_rate_body_m_s2`).
//! * [`EomForm::Eq5MisusedEarthRate`] is the pitfall of docs/models.md §1.3, kept so the
//!   tests can show it is wrong: Eq. 5 with the earth-frame rate `C_BE dW_E/dt` in place of
//!   `Ẇ_B`, which counts `ω × W` twice.
//!
//! The two correct forms agree to integration error (tested along a downburst approach).
//! Per-frame gusts from time-domain models (M1, M2, MIL, or a box sampled once per frame)
//! and Eq. 7's gust rates (formed at the frame start) are held constant over a frame, and
//! the later RK stages take the field's wind at the c.g. from its first-order expansion about
//! the frame start (docs/models.md §1.4, [`FrameHold`]). With the
//! Eq. 5 form the gusts' frame-to-frame change is applied to the air-velocity state as a
//! jump (`V_B ← V_B − ΔW_B`), which is what the inertial form does implicitly.

use crate::aircraft::{AirState, Aircraft, Controls, G_M_S2, Loads, density_gradient_kg_m4, density_kg_m3};
use nalgebra::{Quaternion, UnitQuaternion};
use serde::{Deserialize, Serialize};
use squall::atmosphere::{Atmosphere, FieldTangent};
use squall::coupling::{AircraftKinematics, Disturbance, GustRates};
use squall::field::{Mat3, Vec3};

/// Number of state variables.
pub const N_STATE: usize = 20;
const POS: usize = 0;
const VEL: usize = 3;
const QUAT: usize = 6;
const RATES: usize = 10;
const ACT: usize = 13;
const THRUST: usize = 16;

/// Which velocity the state carries (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EomForm {
    /// Inertial velocity in body axes (default).
    #[default]
    Inertial,
    /// Air-relative velocity with Eq. 5 as written and Ẇ_B the rate of the body components.
    Eq5,
    /// Eq. 5 with the earth-frame rate misused as Ẇ_B: deliberately wrong (the trap).
    Eq5MisusedEarthRate,
}

/// The aircraft state vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The raw numbers (layout in the module docs).
    pub x: [f64; N_STATE],
}

impl State {
    /// Build from parts; `velocity_body_m_s` is inertial or air-relative according to the
    /// form in use.
    pub fn new(
        position_ned_m: Vec3,
        velocity_body_m_s: Vec3,
        attitude: UnitQuaternion<f64>,
        body_rates_rad_s: Vec3,
        surfaces_rad: [f64; 3],
        thrust_n: [f64; 4],
    ) -> Self {
        let mut x = [0.0; N_STATE];
        x[POS..POS + 3].copy_from_slice(position_ned_m.as_slice());
        x[VEL..VEL + 3].copy_from_slice(velocity_body_m_s.as_slice());
        let q = attitude.quaternion();
        x[QUAT..QUAT + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        x[RATES..RATES + 3].copy_from_slice(body_rates_rad_s.as_slice());
        x[ACT..ACT + 3].copy_from_slice(&surfaces_rad);
        x[THRUST..THRUST + 4].copy_from_slice(&thrust_n);
        Self { x }
    }

    /// c.g. position, F_E, m.
    #[inline]
    pub fn position_ned_m(&self) -> Vec3 {
        Vec3::new(self.x[POS], self.x[POS + 1], self.x[POS + 2])
    }

    /// The body-axis velocity state (inertial or air-relative by form), m/s.
    #[inline]
    pub fn velocity_body_m_s(&self) -> Vec3 {
        Vec3::new(self.x[VEL], self.x[VEL + 1], self.x[VEL + 2])
    }

    /// Set the velocity state.
    #[inline]
    pub fn set_velocity_body_m_s(&mut self, v: Vec3) {
        self.x[VEL..VEL + 3].copy_from_slice(v.as_slice());
    }

    /// Attitude, body → earth.
    #[inline]
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::new_normalize(Quaternion::new(
            self.x[QUAT],
            self.x[QUAT + 1],
            self.x[QUAT + 2],
            self.x[QUAT + 3],
        ))
    }

    /// `C_BE`, NED → body.
    #[inline]
    pub fn dcm_ned_to_body(&self) -> Mat3 {
        let (w, i, j, k) = (self.x[QUAT], self.x[QUAT + 1], self.x[QUAT + 2], self.x[QUAT + 3]);
        let n = (w * w + i * i + j * j + k * k).sqrt();
        let (w, i, j, k) = (w / n, i / n, j / n, k / n);
        // R(q) maps body to earth; C_BE is its transpose.
        Mat3::new(
            1.0 - 2.0 * (j * j + k * k),
            2.0 * (i * j + w * k),
            2.0 * (i * k - w * j),
            2.0 * (i * j - w * k),
            1.0 - 2.0 * (i * i + k * k),
            2.0 * (j * k + w * i),
            2.0 * (i * k + w * j),
            2.0 * (j * k - w * i),
            1.0 - 2.0 * (i * i + j * j),
        )
    }

    /// Body rates ω_B, rad/s.
    #[inline]
    pub fn body_rates_rad_s(&self) -> Vec3 {
        Vec3::new(self.x[RATES], self.x[RATES + 1], self.x[RATES + 2])
    }

    /// Elevator, aileron, rudder actuator positions, rad.
    #[inline]
    pub fn surfaces_rad(&self) -> [f64; 3] {
        [self.x[ACT], self.x[ACT + 1], self.x[ACT + 2]]
    }

    /// Engine thrusts, N.
    #[inline]
    pub fn thrust_n(&self) -> [f64; 4] {
        [self.x[THRUST], self.x[THRUST + 1], self.x[THRUST + 2], self.x[THRUST + 3]]
    }

    /// True when every number is finite (all twenty tested without an early exit: the
    /// common case, a finite state, costs no branch per number).
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.iter().fold(true, |all, v| all & v.is_finite())
    }

    fn normalise_quaternion(&mut self) {
        let q = &mut self.x[QUAT..QUAT + 4];
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if n > 0.0 {
            q.iter_mut().for_each(|v| *v /= n);
        }
    }
}

pub use squall::atmosphere::FrameGusts;

/// What the equations of motion take from the executive in one frame: the commands flown,
/// the stabilizer setting (rad) and the α̇ estimate (rad/s) of the pitch-damping term.
#[derive(Debug, Clone, Copy)]
pub struct FrameControls<'a> {
    /// The commands held over the frame.
    pub cmd: &'a Commands,
    /// Stabilizer setting, rad.
    pub stabilizer_rad: f64,
    /// α̇ estimate, rad/s.
    pub alpha_dot_rad_s: f64,
}

impl<'a> FrameControls<'a> {
    /// The controls of commands `cmd`, stabilizer `stabilizer_rad` (rad), α̇ estimate
    /// `alpha_dot_rad_s` (rad/s).
    #[inline]
    pub fn new(cmd: &'a Commands, stabilizer_rad: f64, alpha_dot_rad_s: f64) -> Self {
        Self { cmd, stabilizer_rad, alpha_dot_rad_s }
    }
}

/// Commands held over one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Commands {
    /// Elevator command, rad (clamped to the travel).
    pub elevator_rad: f64,
    /// Aileron command, rad.
    pub aileron_rad: f64,
    /// Rudder command, rad.
    pub rudder_rad: f64,
    /// Throttle lever 0…1 (all four engines).
    pub throttle: f64,
    /// Wheel brakes 0…1 (main gears; only with a gear model).
    pub brake: f64,
}

/// Everything computed along with the derivative, for logging and the pilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// The wind terms from the atmosphere (field and held frame gusts).
    pub disturbance: Disturbance,
    /// Total wind at the c.g. in body axes (field + gusts), m/s.
    pub wind_body_m_s: Vec3,
    /// Total wind in F_E, m/s.
    pub wind_ned_m_s: Vec3,
    /// Inertial velocity in F_E, m/s.
    pub velocity_ned_m_s: Vec3,
    /// Air-relative velocity in body axes, m/s.
    pub v_air_body_m_s: Vec3,
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Sideslip, rad.
    pub beta_rad: f64,
    /// Loads.
    pub loads: Loads,
    /// Main-gear height above ground, m.
    pub gear_height_m: f64,
    /// Air density the loads were computed with, kg/m³.
    pub density_kg_m3: f64,
}

/// What an RK4 frame's later stages hold from its start (docs/models.md §1.4): Eq. 7's gust
/// rates of the frame-start disturbance, and the continuous field's sample there, which they
/// expand to first order in place of new samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameHold {
    /// Eq. 7's gust rates, rad/s.
    pub gust_rates: GustRates,
    /// The field's c.g. sample at the frame start.
    pub field: FieldTangent,
    /// The air density at the frame start, kg/m³ (the later stages take its tangent line).
    pub density_kg_m3: f64,
}

impl FrameHold {
    /// The hold of a frame that starts at `position_ned_m` (F_E, m) and `t_s` (s) with the
    /// outputs `start` of its first evaluation: their gust rates and density, and the
    /// field's sample from the atmosphere's step there ([`Atmosphere::frame_tangent`]), or a
    /// new one when the atmosphere was last stepped elsewhere or not at all.
    pub fn new(atmosphere: &Atmosphere, position_ned_m: Vec3, t_s: f64, start: &Outputs) -> Self {
        let field = match atmosphere.frame_tangent() {
            Some(f) if f.position_ned_m == position_ned_m && f.t_s.to_bits() == t_s.to_bits() => f,
            _ => atmosphere.tangent_at(position_ned_m, t_s),
        };
        Self { gust_rates: start.disturbance.gust_rates, field, density_kg_m3: start.density_kg_m3 }
    }
}

/// [`FrameHold`] and the air density as a line in height, for the stages.
struct FrameHeld {
    /// What the executive holds.
    hold: FrameHold,
    /// ρ near the frame-start height.
    density: DensityLine,
}

/// `ρ(h) ≈ ρ(h0) + ρ'(h0)(h − h0)` about a frame's start height `h0` (m): over one frame the
/// height moves by centimetres, where the line's error is ~1e-11 of ρ; at `h0` itself it is
/// [`density_kg_m3`] bit for bit.
#[derive(Clone, Copy)]
struct DensityLine {
    /// h0, m.
    height_m: f64,
    /// ρ(h0), kg/m³.
    density_kg_m3: f64,
    /// dρ/dh at h0, kg/m⁴.
    gradient_kg_m4: f64,
}

impl DensityLine {
    #[cfg(test)]
    fn at(height_m: f64) -> Self {
        Self::through(height_m, density_kg_m3(height_m))
    }

    /// The line at `height_m` (m) where the density is `density_kg_m3` ([`density_kg_m3`]'s
    /// value there, kg/m³).
    fn through(height_m: f64, density_kg_m3: f64) -> Self {
        Self { height_m, density_kg_m3, gradient_kg_m4: density_gradient_kg_m4(height_m, density_kg_m3) }
    }

    #[inline]
    fn at_height(&self, h_m: f64) -> f64 {
        self.density_kg_m3 + self.gradient_kg_m4 * (h_m - self.height_m)
    }
}

/// The air of one derivative evaluation: the wind terms and the density.
struct StageAir {
    /// `W_B`, m/s.
    wind_body_m_s: Vec3,
    /// Eq. 7's gust rates, rad/s.
    gust_rates: squall::coupling::GustRates,
    /// The wind rate the translational form subtracts (zero for the inertial form), m/s².
    wind_rate_m_s2: Vec3,
    /// Air density, kg/m³.
    density_kg_m3: f64,
}

/// The right-hand side: aircraft and atmosphere.
pub struct Dynamics<'a> {
    /// The aircraft.
    pub aircraft: &'a Aircraft,
    /// The atmosphere: stepped at the frame start by the executive; the later stages take
    /// its field's tangent, its held frame gusts and the held gust rates ([`FrameHold`]).
    pub atmosphere: &'a Atmosphere,
    /// The translational form.
    pub form: EomForm,
    /// The landing gear on the runway ([`crate::gear`]); `None` in flight-only runs (the
    /// approach to touchdown), where the ground is never touched before the run ends.
    pub gear: Option<&'a crate::gear::Gear>,
}

impl Dynamics<'_> {
    /// Main-gear height above ground for a state, m.
    pub fn gear_height_m(&self, s: &State, c_be: &Mat3) -> f64 {
        let g = Vec3::from(self.aircraft.data().main_gear_body_m);
        -(s.position_ned_m() + c_be.transpose() * g).z
    }

    /// The kinematics of state `s` at `t_s` as the atmosphere needs them (with the
    /// air-relative forms, the inertial velocity needs the wind first).
    #[inline(always)]
    pub fn kinematics(&self, s: &State, t_s: f64) -> AircraftKinematics {
        let c = s.dcm_ned_to_body();
        let pos = s.position_ned_m();
        let vel = s.velocity_body_m_s();
        let v_ned = match self.form {
            EomForm::Inertial => c.transpose() * vel,
            _ => c.transpose() * vel + self.atmosphere.wind_ned_m_s(pos, &c, t_s),
        };
        AircraftKinematics {
            position_ned_m: pos,
            velocity_ned_m_s: v_ned,
            dcm_ned_to_body: c,
            body_rates_rad_s: s.body_rates_rad_s(),
        }
    }

    /// State derivative and outputs at time `t_s` (the atmosphere evaluated at the state,
    /// with its held frame gusts), commands `cmd`, stabilizer `stabilizer_rad` and the α̇
    /// estimate `alpha_dot_rad_s`.
    pub fn derivative(
        &self,
        s: &State,
        t_s: f64,
        cmd: &Commands,
        stabilizer_rad: f64,
        alpha_dot_rad_s: f64,
    ) -> ([f64; N_STATE], Outputs) {
        let kin = self.kinematics(s, t_s);
        let dist = self.atmosphere.at(&kin, t_s);
        self.derivative_with(s, &kin, &dist, cmd, stabilizer_rad, alpha_dot_rad_s)
    }

    /// [`Dynamics::derivative`] with the kinematics and the atmosphere's disturbance
    /// already known (from [`Atmosphere::step`] at the frame start).
    pub fn derivative_with(
        &self,
        s: &State,
        kin: &AircraftKinematics,
        dist: &Disturbance,
        cmd: &Commands,
        stabilizer_rad: f64,
        alpha_dot_rad_s: f64,
    ) -> ([f64; N_STATE], Outputs) {
        let mut dx = [0.0; N_STATE];
        let ctl = FrameControls::new(cmd, stabilizer_rad, alpha_dot_rad_s);
        let out = self.outputs_into(s, kin, dist, ctl, &mut dx, true);
        (dx, out)
    }

    /// [`Dynamics::derivative_with`] for an executive that senses with one command and flies
    /// another: the same outputs and the same derivative bits in `dx`, except the actuator
    /// and engine entries, left zero for [`Dynamics::command_rates`] with the command flown
    /// (`cmd` serves the wheel brakes alone).
    #[inline]
    pub fn sense(
        &self,
        s: &State,
        kin: &AircraftKinematics,
        dist: &Disturbance,
        ctl: FrameControls,
        dx: &mut [f64; N_STATE],
    ) -> Outputs {
        *dx = [0.0; N_STATE];
        self.outputs_into(s, kin, dist, ctl, dx, false)
    }

    /// [`Dynamics::sense`] with the outputs written into `out` (an executive's frame slot).
    #[inline]
    pub fn sense_into(
        &self,
        s: &State,
        kin: &AircraftKinematics,
        dist: &Disturbance,
        ctl: FrameControls,
        dx: &mut [f64; N_STATE],
        out: &mut Outputs,
    ) {
        *out = self.sense(s, kin, dist, ctl, dx);
    }

    /// The body of [`Dynamics::derivative_with`] and [`Dynamics::sense`].
    #[inline(always)]
    fn outputs_into(
        &self,
        s: &State,
        kin: &AircraftKinematics,
        dist: &Disturbance,
        ctl: FrameControls,
        dx: &mut [f64; N_STATE],
        with_commands: bool,
    ) -> Outputs {
        let wind = StageAir {
            wind_body_m_s: dist.wind_body_m_s,
            gust_rates: dist.gust_rates,
            wind_rate_m_s2: self.wind_rate(dist),
            density_kg_m3: density_kg_m3(-kin.position_ned_m.z),
        };
        let (loads, v_air, gear_h) = self.rates(s, kin, &wind, ctl, dx, with_commands);
        Outputs {
            disturbance: *dist,
            wind_body_m_s: dist.wind_body_m_s,
            wind_ned_m_s: kin.dcm_ned_to_body.transpose() * dist.wind_body_m_s,
            velocity_ned_m_s: kin.velocity_ned_m_s,
            v_air_body_m_s: v_air,
            airspeed_m_s: loads.airspeed_m_s,
            alpha_rad: loads.alpha_rad,
            beta_rad: loads.beta_rad,
            loads,
            gear_height_m: gear_h,
            density_kg_m3: wind.density_kg_m3,
        }
    }

    /// The state derivative alone at an integrator stage (state `s` at `t_s`) with what the
    /// frame holds, `hold` (its gust rates, and the field's tangent for the wind at the c.g.;
    /// the air-relative forms sample the whole disturbance at the stage for their wind
    /// rates, and take the held gust rates): what [`Dynamics::derivative`] returns first,
    /// with the same bits when `hold` is of the derivative's own state and disturbance
    /// (docs/models.md §1.4).
    pub fn stage_derivative(
        &self,
        s: &State,
        t_s: f64,
        hold: &FrameHold,
        cmd: &Commands,
        stabilizer_rad: f64,
        alpha_dot_rad_s: f64,
    ) -> [f64; N_STATE] {
        let mut dx = [0.0; N_STATE];
        let ctl = FrameControls::new(cmd, stabilizer_rad, alpha_dot_rad_s);
        let held = FrameHeld { hold: *hold, density: DensityLine::through(-s.position_ned_m().z, hold.density_kg_m3) };
        self.stage_derivative_into(s, t_s, &held, ctl, &mut dx);
        dx
    }

    /// [`Dynamics::stage_derivative`] written into `dx` (the integrator's own stage arrays).
    #[inline]
    fn stage_derivative_into(
        &self,
        s: &State,
        t_s: f64,
        held: &FrameHeld,
        ctl: FrameControls,
        dx: &mut [f64; N_STATE],
    ) {
        let kin = self.kinematics(s, t_s);
        let density_kg_m3 = held.density.at_height(-kin.position_ned_m.z);
        let wind = match self.form {
            EomForm::Inertial => {
                let wind_body_m_s = self.atmosphere.wind_body_m_s_from(&held.hold.field, &kin, t_s);
                let gust_rates = held.hold.gust_rates;
                StageAir { wind_body_m_s, gust_rates, wind_rate_m_s2: Vec3::zeros(), density_kg_m3 }
            }
            _ => {
                let dist = self.atmosphere.at(&kin, t_s);
                StageAir {
                    wind_body_m_s: dist.wind_body_m_s,
                    gust_rates: held.hold.gust_rates,
                    wind_rate_m_s2: self.wind_rate(&dist),
                    density_kg_m3,
                }
            }
        };
        self.rates(s, &kin, &wind, ctl, dx, true);
    }

    /// The wind rate the translational form subtracts: zero for the inertial form, `Ẇ_B`
    /// for Eq. 5, `C_BE dW_E/dt` for its misuse.
    #[inline]
    fn wind_rate(&self, dist: &Disturbance) -> Vec3 {
        match self.form {
            EomForm::Inertial => Vec3::zeros(),
            EomForm::Eq5 => dist.wind_component_rate_body_m_s2,
            EomForm::Eq5MisusedEarthRate => dist.wind_rate_in_body_m_s2,
        }
    }

    /// The one function where wind enters the equations of motion: the derivative, the
    /// loads, the air-relative velocity and the main-gear height for the wind terms `wind`,
    /// the derivative written into `dx` (its actuator and engine entries only
    /// `with_commands`). Inlined into its callers: an integrator stage drops the loads, so
    /// they are never copied out.
    #[inline(always)]
    fn rates(
        &self,
        s: &State,
        kin: &AircraftKinematics,
        wind: &StageAir,
        ctl: FrameControls,
        dx: &mut [f64; N_STATE],
        with_commands: bool,
    ) -> (Loads, Vec3, f64) {
        let FrameControls { cmd, stabilizer_rad, alpha_dot_rad_s } = ctl;
        let ac = self.aircraft;
        let data = ac.data();
        let c = &kin.dcm_ned_to_body;
        let pos = kin.position_ned_m;
        let w_rates = kin.body_rates_rad_s;
        let vel = s.velocity_body_m_s();
        let v_ned = kin.velocity_ned_m_s;
        let wind_body = wind.wind_body_m_s;
        let v_air = match self.form {
            EomForm::Inertial => vel - wind_body,
            _ => vel,
        };
        let rel = wind.gust_rates.relative_to(&w_rates);
        let gear_h = self.gear_height_m(s, c);
        let surf = s.surfaces_rad();
        let controls = Controls { elevator_rad: surf[0], aileron_rad: surf[1], rudder_rad: surf[2], stabilizer_rad };
        let air = AirState {
            v_air_body_m_s: v_air,
            rates: rel,
            alpha_dot_rad_s,
            density_kg_m3: wind.density_kg_m3,
            gear_height_m: gear_h,
        };
        let thrust = s.thrust_n();
        let mut loads = ac.loads(&air, &controls, &thrust);
        // the gear reaction: the one place where the ground enters the equations of motion
        if let Some(gear) = self.gear {
            let input = crate::gear::GearInput { rudder_rad: surf[2], brake: cmd.brake };
            let gl = gear.loads(&pos, c, &v_ned, &w_rates, &input);
            loads.force_body_n += gl.force_body_n;
            loads.moment_body_n_m += gl.moment_body_n_m;
        }
        let g_body = c * Vec3::new(0.0, 0.0, G_M_S2);
        let a_spec = loads.force_body_n / data.mass_kg;
        let vdot = match self.form {
            EomForm::Inertial => a_spec + g_body - w_rates.cross(&vel),
            // Ẇ_B for Eq. 5, C_BE dW_E/dt for the misuse (`wind_rate_m_s2` holds the one)
            _ => a_spec + g_body - wind.wind_rate_m_s2 - w_rates.cross(&(vel + wind_body)),
        };
        let i = ac.inertia();
        let wdot = ac.inertia_inv() * (loads.moment_body_n_m - w_rates.cross(&(i * w_rates)));
        let (qw, qi, qj, qk) = (s.x[QUAT], s.x[QUAT + 1], s.x[QUAT + 2], s.x[QUAT + 3]);
        let (p, q, r) = (w_rates.x, w_rates.y, w_rates.z);
        // q̇ = ½ q ⊗ (0, ω)
        let qdot = [
            0.5 * (-qi * p - qj * q - qk * r),
            0.5 * (qw * p + qj * r - qk * q),
            0.5 * (qw * q + qk * p - qi * r),
            0.5 * (qw * r + qi * q - qj * p),
        ];
        dx[POS..POS + 3].copy_from_slice(v_ned.as_slice());
        dx[VEL..VEL + 3].copy_from_slice(vdot.as_slice());
        dx[QUAT..QUAT + 4].copy_from_slice(&qdot);
        dx[RATES..RATES + 3].copy_from_slice(wdot.as_slice());
        if with_commands {
            self.command_rates(s, cmd, dx);
        }
        (loads, v_air, gear_h)
    }

    /// The actuator and engine rates for commands `cmd` (the only part of the derivative
    /// that depends on the commands; the executive senses with one command and flies
    /// another without a second evaluation).
    #[inline(always)]
    pub fn command_rates(&self, s: &State, cmd: &Commands, dx: &mut [f64; N_STATE]) {
        let ac = self.aircraft;
        let data = ac.data();
        let surf = s.surfaces_rad();
        let tau = data.actuator_time_constant_s;
        let [elo, ehi] = data.elevator_limits_rad;
        let de_c = cmd.elevator_rad.clamp(elo, ehi);
        let da_c = cmd.aileron_rad.clamp(-data.aileron_limit_rad, data.aileron_limit_rad);
        let dr_c = cmd.rudder_rad.clamp(-data.rudder_limit_rad, data.rudder_limit_rad);
        let demand = ac.thrust_demand_n(cmd.throttle);
        dx[ACT] = (de_c - surf[0]) / tau;
        dx[ACT + 1] = (da_c - surf[1]) / tau;
        dx[ACT + 2] = (dr_c - surf[2]) / tau;
        // One demand for all four engines, so engines at the same thrust (all of them, unless
        // their thrusts were set apart) have the same rate: the lag's `tanh` once per
        // distinct thrust, the same bits as once per engine.
        let thrust = s.thrust_n();
        dx[THRUST] = ac.thrust_rate_n_s(thrust[0], demand);
        for e in 1..4 {
            dx[THRUST + e] = if thrust[e].to_bits() == thrust[e - 1].to_bits() {
                dx[THRUST + e - 1]
            } else {
                ac.thrust_rate_n_s(thrust[e], demand)
            };
        }
    }

    /// The rest of an RK4 step whose first stage `k1` (with `cmd`'s rates) is already known,
    /// with what the frame holds from its start, `hold` ([`FrameHold::new`] at `s` and
    /// `t_s` with `k1`'s gust rates).
    pub fn rk4_step_from(
        &self,
        s: &mut State,
        k1: &[f64; N_STATE],
        hold: &FrameHold,
        t_s: f64,
        dt_s: f64,
        ctl: FrameControls,
    ) {
        let held = FrameHeld { hold: *hold, density: DensityLine::through(-s.position_ned_m().z, hold.density_kg_m3) };
        let f = |st: &State, t: f64, k: &mut [f64; N_STATE]| self.stage_derivative_into(st, t, &held, ctl, k);
        let add = |a: &State, k: &[f64; N_STATE], h: f64| State { x: std::array::from_fn(|i| a.x[i] + h * k[i]) };
        let (mut k2, mut k3, mut k4) = ([0.0; N_STATE], [0.0; N_STATE], [0.0; N_STATE]);
        f(&add(s, k1, 0.5 * dt_s), t_s + 0.5 * dt_s, &mut k2);
        f(&add(s, &k2, 0.5 * dt_s), t_s + 0.5 * dt_s, &mut k3);
        f(&add(s, &k3, dt_s), t_s + dt_s, &mut k4);
        for i in 0..N_STATE {
            s.x[i] += dt_s / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        s.normalise_quaternion();
    }

    /// One classical fourth-order Runge–Kutta step of `dt_s` from `s` at `t_s`; returns the
    /// outputs at the start of the step (the k1 evaluation). Allocates nothing.
    pub fn rk4_step(
        &self,
        s: &mut State,
        t_s: f64,
        dt_s: f64,
        cmd: &Commands,
        stabilizer_rad: f64,
        alpha_dot_rad_s: f64,
    ) -> Outputs {
        let (k1, out) = self.derivative(s, t_s, cmd, stabilizer_rad, alpha_dot_rad_s);
        let ctl = FrameControls::new(cmd, stabilizer_rad, alpha_dot_rad_s);
        let hold = FrameHold::new(self.atmosphere, s.position_ned_m(), t_s, &out);
        self.rk4_step_from(s, &k1, &hold, t_s, dt_s, ctl);
        out
    }
}

#[cfg(test)]
mod tests;
