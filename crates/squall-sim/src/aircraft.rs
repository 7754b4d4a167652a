//! The 747-class aircraft at approach: mass properties, aerodynamics, engines, gear and
//! ground effect, from the public data collected in `docs/aircraft-747.md`.
//!
//! * **Basic coefficients** CL, CD, Cm against body α for flaps 20, 25 and 30: Hanke &
//!   Nordwall, NASA CR-114494 (1970) — the paper's Ref. 22, the data behind the UTIAS 747 —
//!   as digitised by S. McLeod and re-sampled at 2° (docs/aircraft-747.md §1.3), interpolated
//!   in α by Fritsch & Carlson's monotone cubic ([`crate::interp`]) so that every slope is
//!   continuous. Outside the digitised −4° … 22° the end values hold (no post-stall model;
//!   the stall flag is raised at α ≥ 19°).
//! * **Increments** (elevator, stabilizer, pitch rate, α̇) and the **lateral-directional**
//!   derivatives: Roskam, *Airplane Flight Dynamics* Part I App. B, Airplane J, flight
//!   condition 1 "power approach" (§1.4), applied in stability axes: the side force CY is
//!   the stability-axis y force (no −CD·β from a wind-axis rotation), and the speed
//!   derivatives CLu, Cmu act on `(V − V₁)/V₁` about Roskam's V₁ = 67.4 m/s (§1.6).
//! * **Ground effect**: Hanke's flaps-30 increments ΔC_GE(α) times the height factors K_A
//!   (drag) and K_B (lift, moment) of the main-gear height (§1.3); the factors are
//!   piecewise linear through Hanke's quoted points (squall's choice: the shape between the points).
//! * **Engines**: four, at the JSBSim B747 positions, thrust line 2.5° nose up (Etkin &
//!   Reid App. E), each a first-order lag on the throttle demand whose time constant blends
//!   smoothly from spool-down to spool-up across a zero thrust error (§1.5).
//!
//! Frames: body axes F_B (x forward, y right wing, z down), moments about the c.g. at
//! 0.25 c̄. All angles in rad, forces in N, moments in N m.

use serde::{Deserialize, Serialize};
use squall::coupling::RelativeRates;
use squall::error::{Error, Result, require_positive, require_within};
use squall::field::{Mat3, Vec3};

/// Sea-level standard density, kg/m³ (the approach is flown below 1 km; ISA density lapse
/// is applied in [`density_kg_m3`]).
pub const RHO0_KG_M3: f64 = 1.225;
/// Standard gravity, m/s² (squall's [`squall::units::STANDARD_GRAVITY_M_S2`]).
pub const G_M_S2: f64 = squall::units::STANDARD_GRAVITY_M_S2;

/// ISA troposphere: the temperature ratio's lapse `θ = 1 − k h` per metre, k in 1/m.
const ISA_LAPSE_PER_M: f64 = 2.255_77e-5;
/// ISA troposphere: the density exponent, `ρ/ρ0 = θ^4.25588`.
const ISA_DENSITY_EXPONENT: f64 = 4.255_88;
/// The heights over which [`density_kg_m3`] follows the ISA law (clamped outside), m.
const ISA_HEIGHTS_M: (f64, f64) = (-500.0, 11_000.0);

/// ISA troposphere density at geometric height `h_m` above sea level (runway at sea level),
/// kg/m³: `ρ0 (1 − 2.25577e-5 h)^4.25588`, clamped to the troposphere.
pub fn density_kg_m3(h_m: f64) -> f64 {
    let h = h_m.clamp(ISA_HEIGHTS_M.0, ISA_HEIGHTS_M.1);
    RHO0_KG_M3 * (1.0 - ISA_LAPSE_PER_M * h).powf(ISA_DENSITY_EXPONENT)
}

/// The height derivative of [`density_kg_m3`] at `h_m` (m) where the density is `rho_kg_m3`
/// (that function's value there), kg/m⁴: `−4.25588 k ρ/θ`, zero where the height is
/// clamped; the slope of the line that an integrator's stages within one frame take instead
/// of the power law (docs/models.md §1.4).
pub fn density_gradient_kg_m4(h_m: f64, rho_kg_m3: f64) -> f64 {
    let inside = h_m > ISA_HEIGHTS_M.0 && h_m < ISA_HEIGHTS_M.1;
    if inside { -ISA_DENSITY_EXPONENT * ISA_LAPSE_PER_M * rho_kg_m3 / (1.0 - ISA_LAPSE_PER_M * h_m) } else { 0.0 }
}

/// The thrust error, as a fraction of the maximum thrust per engine, over which the engine
/// time constant blends from spool-down to spool-up ([`Aircraft::thrust_rate_n_s`]; 1 %,
/// squall's choice).
pub const SPOOL_BLEND_FRACTION: f64 = 0.01;

/// Flap setting of the basic coefficient tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Flaps {
    /// Flaps 20.
    F20,
    /// Flaps 25.
    F25,
    /// Flaps 30, the landing flap of the paper's approach (default).
    #[default]
    F30,
}

pub use crate::tables::ground_effect_factors;
use crate::tables::{BASIC, GE_CD, GE_CL, GE_CM};

/// Roskam Airplane J, flight condition 1 "power approach" derivatives (per rad; stability
/// axes; docs/aircraft-747.md §1.4), with the CDα/CDu swap of one transcription resolved.
/// The speed derivatives `cl_u`, `cm_u` are per unit of `(V − V₁)/V₁`, V₁ =
/// `reference_speed_m_s` (Roskam's 67.4 m/s, where Hanke's flaps-30 curve and Roskam's CL
/// agree); CDu is 0 in Roskam's set and not modelled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct Derivatives {
    pub cl_u: f64,
    pub cm_u: f64,
    /// V₁ of the speed derivatives, m/s.
    pub reference_speed_m_s: f64,
    pub cl_q: f64,
    pub cl_alpha_dot: f64,
    pub cl_de: f64,
    pub cl_ih: f64,
    pub cm_q: f64,
    pub cm_alpha_dot: f64,
    pub cm_de: f64,
    pub cm_ih: f64,
    pub cy_beta: f64,
    pub cy_dr: f64,
    pub croll_beta: f64,
    pub croll_p: f64,
    pub croll_r: f64,
    pub croll_da: f64,
    pub croll_dr: f64,
    pub cn_beta: f64,
    pub cn_p: f64,
    pub cn_r: f64,
    pub cn_da: f64,
    pub cn_dr: f64,
}

impl Default for Derivatives {
    fn default() -> Self {
        Self {
            cl_u: -0.22,
            cm_u: 0.071,
            reference_speed_m_s: 67.4,
            cl_q: 5.65,
            cl_alpha_dot: 6.7,
            cl_de: 0.36,
            cl_ih: 0.75,
            cm_q: -21.4,
            cm_alpha_dot: -3.3,
            cm_de: -1.40,
            cm_ih: -3.0,
            cy_beta: -1.08,
            cy_dr: 0.179,
            croll_beta: -0.281,
            croll_p: -0.502,
            croll_r: 0.195,
            croll_da: 0.053,
            croll_dr: 0.0,
            cn_beta: 0.184,
            cn_p: -0.222,
            cn_r: -0.36,
            cn_da: 0.0083,
            cn_dr: -0.113,
        }
    }
}

/// One engine: position and maximum thrust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Engine {
    /// Thrust point in body axes relative to the c.g., m (x fwd, y right, z down).
    pub position_body_m: [f64; 3],
}

/// The aircraft's data. Every field is a scenario key (`[aircraft]` table); the defaults are
/// the paper's 747 at 226,800 kg, flaps 30, gear down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AircraftData {
    /// Mass, kg (paper: 226,800 kg = 500,000 lb).
    pub mass_kg: f64,
    /// Body-axis inertias (Ixx, Iyy, Izz), kg m². Default: Roskam Airplane J FC1 power
    /// approach, unscaled (the upper end of docs/aircraft-747.md §1.2's range; the gains of §3.2
    /// were checked with Iyy = 4.135e7).
    pub inertia_kg_m2: [f64; 3],
    /// Product of inertia Ixz (positive in Roskam's convention, `I = [[Ixx,0,−Ixz],…]`),
    /// kg m².
    pub ixz_kg_m2: f64,
    /// Wing area S, m² (5500 ft²).
    pub wing_area_m2: f64,
    /// Span b, m.
    pub span_m: f64,
    /// Mean aerodynamic chord c̄, m.
    pub chord_m: f64,
    /// Horizontal-tail arm l_h (c.g. to stabilizer), m: the four-point tail point and the
    /// Eq. 17 delay.
    pub tail_arm_m: f64,
    /// Flap setting of the basic tables.
    pub flaps: Flaps,
    /// Landing-gear drag increment ΔCD (Hanke's basic CD is taken without gear, squall's choice).
    pub gear_drag_coefficient: f64,
    /// Gear down (drag increment, ground contact).
    pub gear_down: bool,
    /// Ground effect on (Hanke's increments).
    pub ground_effect: bool,
    /// Main-gear contact point in body axes, m (squall's choice: 747 main gear ≈ 3 m aft of and
    /// 5.8 m below the c.g.).
    pub main_gear_body_m: [f64; 3],
    /// Stability and control derivatives.
    pub derivatives: Derivatives,
    /// The four engines (inboard left, inboard right, outboard left, outboard right).
    pub engines: [Engine; 4],
    /// Thrust-line inclination above the body x axis, rad (2.5°).
    pub thrust_inclination_rad: f64,
    /// Maximum thrust per engine at approach speeds, N (661 kN total, the figure the
    /// 3-DOF check model used: 4 × 193.5 kN static JT9D-3A with the JSBSim lapse and
    /// installation losses, docs/aircraft-747.md §1.5).
    pub max_thrust_per_engine_n: f64,
    /// Flight-idle thrust per engine, N (JSBSim normalised idle 0.05 × 193.5 kN).
    pub idle_thrust_per_engine_n: f64,
    /// Spool-up time constant, s (FAR 33.73 spool-up within 5 s; first order, squall's choice).
    pub spool_up_time_constant_s: f64,
    /// Spool-down time constant, s.
    pub spool_down_time_constant_s: f64,
    /// Control-surface actuator time constant (elevator, aileron, rudder), s.
    pub actuator_time_constant_s: f64,
    /// Elevator travel (trailing edge up = negative = nose up), rad: JSBSim −0.35…0.175.
    pub elevator_limits_rad: [f64; 2],
    /// Aileron travel ±, rad.
    pub aileron_limit_rad: f64,
    /// Rudder travel ±, rad.
    pub rudder_limit_rad: f64,
    /// Stick-shaker angle of attack (body), rad: 13.3° (FAR 25.207 margin on Hanke's
    /// CLmax, docs/aircraft-747.md §4).
    pub stick_shaker_alpha_rad: f64,
    /// Stall angle of attack (CL peak, flaps 30), rad.
    pub stall_alpha_rad: f64,
}

impl Default for AircraftData {
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        let inch = 0.0254;
        // JSBSim B747 structural frame (x aft, z up), CG at x = 1327 in, z = −24 in.
        let eng =
            |x: f64, y: f64, z: f64| Engine { position_body_m: [(1327.0 - x) * inch, y * inch, (-24.0 - z) * inch] };
        Self {
            mass_kg: 226_800.0,
            inertia_kg_m2: [1.857e7, 4.135e7, 5.844e7],
            ixz_kg_m2: 1.125e6,
            wing_area_m2: 511.0,
            span_m: squall::coupling::BOEING_747_SPAN_M,
            chord_m: 8.32,
            tail_arm_m: squall::coupling::BOEING_747_TAIL_ARM_M,
            flaps: Flaps::F30,
            gear_drag_coefficient: 0.020,
            gear_down: true,
            ground_effect: true,
            main_gear_body_m: [-3.0, 0.0, 5.8],
            derivatives: Derivatives::default(),
            engines: [
                eng(996.0, -460.0, -121.0),
                eng(996.0, 460.0, -121.0),
                eng(1356.0, -820.0, -97.0),
                eng(1356.0, 820.0, -97.0),
            ],
            thrust_inclination_rad: 2.5 * deg,
            max_thrust_per_engine_n: 661_000.0 / 4.0,
            idle_thrust_per_engine_n: 0.05 * 193_500.0,
            spool_up_time_constant_s: 2.0,
            spool_down_time_constant_s: 1.5,
            actuator_time_constant_s: 0.1,
            elevator_limits_rad: [-0.35, 0.175],
            aileron_limit_rad: 0.35,
            rudder_limit_rad: 0.35,
            stick_shaker_alpha_rad: 13.3 * deg,
            stall_alpha_rad: 19.0 * deg,
        }
    }
}

/// Control positions (actuator outputs) and stabilizer, rad; throttle demand 0…1.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Controls {
    /// Elevator δe, rad (positive trailing edge down, nose down).
    pub elevator_rad: f64,
    /// Aileron δa, rad (positive gives a right-wing-down rolling moment).
    pub aileron_rad: f64,
    /// Rudder δr, rad (positive trailing edge left, nose-left moment).
    pub rudder_rad: f64,
    /// Stabilizer i_h, rad (set by the trim, then held).
    pub stabilizer_rad: f64,
}

/// Aerodynamic, propulsive and total loads at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Total external force except gravity, body axes, N.
    pub force_body_n: Vec3,
    /// Total moment about the c.g., body axes, N m.
    pub moment_body_n_m: Vec3,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient.
    pub cm: f64,
    /// Total thrust, N.
    pub thrust_n: f64,
    /// The airspeed `|V_B|` the loads were computed at, m/s.
    pub airspeed_m_s: f64,
    /// The angle of attack they were computed at, `atan2(w, u)` ([`squall::frames::angle_of`]), rad.
    pub alpha_rad: f64,
    /// The sideslip they were computed at, `asin(v/V)` (0 at V = 0), rad.
    pub beta_rad: f64,
}

/// The air-relative state the aerodynamic model needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Air-relative velocity V_B in body axes, m/s (Eq. 3).
    pub v_air_body_m_s: Vec3,
    /// Air-relative body rates of Eq. 6.
    pub rates: RelativeRates,
    /// Rate of the angle of attack, rad/s (for the α̇ derivatives).
    pub alpha_dot_rad_s: f64,
    /// Air density, kg/m³.
    pub density_kg_m3: f64,
    /// Main-gear height above ground, m (ground effect).
    pub gear_height_m: f64,
}

/// The aircraft model: data plus precomputed inertia.
#[derive(Debug, Clone)]
pub struct Aircraft {
    data: AircraftData,
    inertia: Mat3,
    inertia_inv: Mat3,
    flap_row: usize,
    thrust_dir: Vec3,
    engine_pos: [Vec3; 4],
}

impl Aircraft {
    /// A validated aircraft; the error names the `[aircraft]` key and its allowed range.
    pub fn new(data: AircraftData) -> Result<Self> {
        require_within("aircraft.mass_kg", data.mass_kg, 50_000.0, 500_000.0, "within [50 000, 500 000] kg")?;
        for (name, v) in
            ["aircraft.inertia_kg_m2[0] (Ixx)", "aircraft.inertia_kg_m2[1] (Iyy)", "aircraft.inertia_kg_m2[2] (Izz)"]
                .iter()
                .zip(data.inertia_kg_m2)
        {
            require_positive(name, v, "finite and > 0 kg m²")?;
        }
        let [ixx, iyy, izz] = data.inertia_kg_m2;
        let ixz = data.ixz_kg_m2;
        if !(ixz.is_finite() && ixx * izz > ixz * ixz) || ixx + iyy < izz || iyy + izz < ixx || ixx + izz < iyy {
            return Err(Error::Invalid(format!(
                "aircraft.inertia_kg_m2 and aircraft.ixz_kg_m2 must form a physical inertia tensor (positive definite, triangle inequalities), got Ixx {ixx}, Iyy {iyy}, Izz {izz}, Ixz {ixz}"
            )));
        }
        require_positive("aircraft.wing_area_m2", data.wing_area_m2, "finite and > 0 m²")?;
        require_positive("aircraft.span_m", data.span_m, "finite and > 0 m")?;
        require_positive("aircraft.chord_m", data.chord_m, "finite and > 0 m")?;
        require_positive("aircraft.tail_arm_m", data.tail_arm_m, "finite and > 0 m")?;
        require_within("aircraft.gear_drag_coefficient", data.gear_drag_coefficient, 0.0, 0.2, "within [0, 0.2]")?;
        require_positive("aircraft.max_thrust_per_engine_n", data.max_thrust_per_engine_n, "finite and > 0 N")?;
        require_within(
            "aircraft.idle_thrust_per_engine_n",
            data.idle_thrust_per_engine_n,
            0.0,
            data.max_thrust_per_engine_n,
            "within [0, max_thrust_per_engine_n] N",
        )?;
        require_within(
            "aircraft.spool_up_time_constant_s",
            data.spool_up_time_constant_s,
            0.01,
            30.0,
            "within [0.01, 30] s",
        )?;
        require_within(
            "aircraft.spool_down_time_constant_s",
            data.spool_down_time_constant_s,
            0.01,
            30.0,
            "within [0.01, 30] s",
        )?;
        require_within(
            "aircraft.actuator_time_constant_s",
            data.actuator_time_constant_s,
            0.005,
            2.0,
            "within [0.005, 2] s",
        )?;
        require_within(
            "aircraft.thrust_inclination_rad",
            data.thrust_inclination_rad,
            -0.5,
            0.5,
            "within [−0.5, 0.5] rad",
        )?;
        let [elo, ehi] = data.elevator_limits_rad;
        if !(elo.is_finite() && ehi.is_finite() && elo < 0.0 && ehi > 0.0 && elo > -1.0 && ehi < 1.0) {
            return Err(Error::Invalid(format!(
                "aircraft.elevator_limits_rad must be [lower < 0, upper > 0] within ±1 rad, got [{elo}, {ehi}]"
            )));
        }
        require_within("aircraft.aileron_limit_rad", data.aileron_limit_rad, 0.01, 1.0, "within [0.01, 1] rad")?;
        require_within("aircraft.rudder_limit_rad", data.rudder_limit_rad, 0.01, 1.0, "within [0.01, 1] rad")?;
        require_within(
            "aircraft.stick_shaker_alpha_rad",
            data.stick_shaker_alpha_rad,
            0.05,
            0.4,
            "within [0.05, 0.4] rad",
        )?;
        require_within("aircraft.stall_alpha_rad", data.stall_alpha_rad, 0.05, 0.45, "within [0.05, 0.45] rad")?;
        for (i, e) in data.engines.iter().enumerate() {
            if !e.position_body_m.iter().all(|v| v.is_finite() && v.abs() < 100.0) {
                return Err(Error::Invalid(format!(
                    "aircraft.engines[{i}].position_body_m must be finite and within ±100 m, got {:?}",
                    e.position_body_m
                )));
            }
        }
        if !data.main_gear_body_m.iter().all(|v| v.is_finite() && v.abs() < 50.0) || data.main_gear_body_m[2] <= 0.0 {
            return Err(Error::Invalid(format!(
                "aircraft.main_gear_body_m must be finite, within ±50 m, with z > 0 (below the c.g.), got {:?}",
                data.main_gear_body_m
            )));
        }
        for (name, v) in derivative_list(&data.derivatives) {
            require_within(name, v, -100.0, 100.0, "finite, within ±100 per rad")?;
        }
        require_within(
            "aircraft.derivatives.reference_speed_m_s",
            data.derivatives.reference_speed_m_s,
            20.0,
            200.0,
            "within [20, 200] m/s",
        )?;
        let inertia = Mat3::new(ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz);
        let inertia_inv = inertia.try_inverse().ok_or_else(|| Error::Invalid("singular inertia tensor".into()))?;
        let flap_row = match data.flaps {
            Flaps::F20 => 0,
            Flaps::F25 => 1,
            Flaps::F30 => 2,
        };
        let (s, c) = data.thrust_inclination_rad.sin_cos();
        let thrust_dir = Vec3::new(c, 0.0, -s);
        let engine_pos = data.engines.map(|e| Vec3::from(e.position_body_m));
        Ok(Self { data, inertia, inertia_inv, flap_row, thrust_dir, engine_pos })
    }

    /// The data.
    pub fn data(&self) -> &AircraftData {
        &self.data
    }

    /// Inertia tensor about the c.g., body axes, kg m².
    pub fn inertia(&self) -> &Mat3 {
        &self.inertia
    }

    /// Its inverse.
    pub fn inertia_inv(&self) -> &Mat3 {
        &self.inertia_inv
    }

    /// Basic (Hanke) CL, CD, Cm at body α (rad), out of ground effect, without gear.
    #[inline(always)]
    pub fn basic_coefficients(&self, alpha_rad: f64) -> (f64, f64, f64) {
        let a = alpha_rad.to_degrees();
        let [cl, cd, cm] = &BASIC[self.flap_row];
        // the three tables share the α grid (tables.rs): one interval search and basis
        let b = cl.basis(a);
        (cl.eval_basis(&b), cd.eval_basis(&b), cm.eval_basis(&b))
    }

    /// Thrust demand per engine for throttle `throttle` (clamped to 0…1), N.
    pub fn thrust_demand_n(&self, throttle: f64) -> f64 {
        let d = &self.data;
        d.idle_thrust_per_engine_n + throttle.clamp(0.0, 1.0) * (d.max_thrust_per_engine_n - d.idle_thrust_per_engine_n)
    }

    /// Throttle that gives thrust `thrust_per_engine_n` in the steady state.
    pub fn throttle_for_thrust(&self, thrust_per_engine_n: f64) -> f64 {
        let d = &self.data;
        (thrust_per_engine_n - d.idle_thrust_per_engine_n) / (d.max_thrust_per_engine_n - d.idle_thrust_per_engine_n)
    }

    /// Rate of one engine's thrust towards `demand_n`, N/s: first order, `e/τ(e)` with the
    /// thrust error `e = demand − thrust` and a time constant that blends from spool-down
    /// (e < 0) to spool-up (e > 0) as `τ(e) = τ̄ + ½(τ_up − τ_down) tanh(e/e₀)`, τ̄ their
    /// mean, e₀ = [`SPOOL_BLEND_FRACTION`] of the maximum thrust. The rate is smooth through
    /// e = 0 (slope 1/τ̄ there, no kink at trim); beyond 3 e₀ the time constant is within
    /// 0.5 % of the up or down value.
    #[inline]
    pub fn thrust_rate_n_s(&self, thrust_n: f64, demand_n: f64) -> f64 {
        let d = &self.data;
        let e = demand_n - thrust_n;
        let e0 = SPOOL_BLEND_FRACTION * d.max_thrust_per_engine_n;
        let (up, down) = (d.spool_up_time_constant_s, d.spool_down_time_constant_s);
        let tau = 0.5 * (up + down) + 0.5 * (up - down) * (e / e0).tanh();
        e / tau
    }

    /// Forces and moments (except gravity and gear reaction) in body axes. Inlined into
    /// the equations of motion (`Dynamics::rates`), which keep only what they use of it.
    #[inline(always)]
    pub fn loads(&self, air: &AirState, controls: &Controls, thrust_per_engine_n: &[f64; 4]) -> Loads {
        let d = &self.data;
        let dv = &d.derivatives;
        let v = air.v_air_body_m_s;
        let speed = v.norm();
        let alpha = squall::frames::angle_of(v.z, v.x);
        let beta = if speed > 0.0 { (v.y / speed).clamp(-1.0, 1.0).asin() } else { 0.0 };
        // sin α and cos α from the components, w/√(u² + w²) and u/√(u² + w²), where that is
        // finite and non-zero (the same values as `alpha.sin_cos()` to round-off, without
        // the trigonometry)
        let uw = (v.x * v.x + v.z * v.z).sqrt();
        let (sa, ca) = if uw > 0.0 && uw.is_finite() {
            let inv = 1.0 / uw;
            (v.z * inv, v.x * inv)
        } else {
            alpha.sin_cos()
        };
        let (cl0, cd0, cm0) = self.basic_coefficients(alpha);
        let (ka, kb) = if d.ground_effect { ground_effect_factors(air.gear_height_m) } else { (0.0, 0.0) };
        let a_deg = alpha.to_degrees();
        let (gcl, gcd, gcm) = if ka > 0.0 || kb > 0.0 {
            let b = GE_CL.basis(a_deg);
            (GE_CL.eval_basis(&b), GE_CD.eval_basis(&b), GE_CM.eval_basis(&b))
        } else {
            (0.0, 0.0, 0.0)
        };
        // Rate terms use c̄/2V and b/2V; below 1 m/s the reference speed is held at 1 m/s.
        let vref = speed.max(1.0);
        let (c2v, b2v) = (d.chord_m / (2.0 * vref), d.span_m / (2.0 * vref));
        let rr = &air.rates;
        // stability-axis roll and yaw rates (Eq. 6 rates, r1 for roll, r2 for yaw)
        let p_s_roll = rr.p_rad_s * ca + rr.r_roll_rad_s * sa;
        let r_s_roll = -rr.p_rad_s * sa + rr.r_roll_rad_s * ca;
        let p_s_yaw = rr.p_rad_s * ca + rr.r_yaw_rad_s * sa;
        let r_s_yaw = -rr.p_rad_s * sa + rr.r_yaw_rad_s * ca;
        // speed derivatives about Roskam's V₁ (zero there, where the tables match his CL)
        let du = (speed - dv.reference_speed_m_s) / dv.reference_speed_m_s;
        let cl = cl0
            + dv.cl_u * du
            + dv.cl_de * controls.elevator_rad
            + dv.cl_ih * controls.stabilizer_rad
            + c2v * (dv.cl_q * rr.q_rad_s + dv.cl_alpha_dot * air.alpha_dot_rad_s)
            + kb * gcl;
        let cd = cd0 + if d.gear_down { d.gear_drag_coefficient } else { 0.0 } + ka * gcd;
        let cm = cm0
            + dv.cm_u * du
            + dv.cm_de * controls.elevator_rad
            + dv.cm_ih * controls.stabilizer_rad
            + c2v * (dv.cm_q * rr.q_rad_s + dv.cm_alpha_dot * air.alpha_dot_rad_s)
            + kb * gcm;
        let cy = dv.cy_beta * beta + dv.cy_dr * controls.rudder_rad;
        let croll = dv.croll_beta * beta
            + b2v * (dv.croll_p * p_s_roll + dv.croll_r * r_s_roll)
            + dv.croll_da * controls.aileron_rad
            + dv.croll_dr * controls.rudder_rad;
        let cn = dv.cn_beta * beta
            + b2v * (dv.cn_p * p_s_yaw + dv.cn_r * r_s_yaw)
            + dv.cn_da * controls.aileron_rad
            + dv.cn_dr * controls.rudder_rad;
        let qbar_s = 0.5 * air.density_kg_m3 * speed * speed * d.wing_area_m2;
        // Stability axes (−D, Y, −L) to body: Roskam's CD, CY and CL are stability-axis force
        // coefficients (x_s along the projection of V on the body's plane of symmetry), so
        // the drag has no y component and the side force is CY itself. (A rotation from wind
        // axes would add −CD·β to a CYβ that already includes it.)
        let (x_s, y_s, z_s) = (-cd * qbar_s, cy * qbar_s, -cl * qbar_s);
        let f_aero = Vec3::new(x_s * ca - z_s * sa, y_s, x_s * sa + z_s * ca);
        // stability-axis moments to body
        let (l_s, m_s, n_s) = (croll * qbar_s * d.span_m, cm * qbar_s * d.chord_m, cn * qbar_s * d.span_m);
        let m_aero = Vec3::new(l_s * ca - n_s * sa, m_s, l_s * sa + n_s * ca);
        let mut f = f_aero;
        let mut m = m_aero;
        let mut thrust = 0.0;
        for i in 0..4 {
            let fi = self.thrust_dir * thrust_per_engine_n[i];
            f += fi;
            m += self.engine_pos[i].cross(&fi);
            thrust += thrust_per_engine_n[i];
        }
        Loads {
            force_body_n: f,
            moment_body_n_m: m,
            cl,
            cd,
            cm,
            thrust_n: thrust,
            airspeed_m_s: speed,
            alpha_rad: alpha,
            beta_rad: beta,
        }
    }
}

fn derivative_list(d: &Derivatives) -> [(&'static str, f64); 22] {
    [
        ("aircraft.derivatives.cl_u", d.cl_u),
        ("aircraft.derivatives.cm_u", d.cm_u),
        ("aircraft.derivatives.cl_q", d.cl_q),
        ("aircraft.derivatives.cl_alpha_dot", d.cl_alpha_dot),
        ("aircraft.derivatives.cl_de", d.cl_de),
        ("aircraft.derivatives.cl_ih", d.cl_ih),
        ("aircraft.derivatives.cm_q", d.cm_q),
        ("aircraft.derivatives.cm_alpha_dot", d.cm_alpha_dot),
        ("aircraft.derivatives.cm_de", d.cm_de),
        ("aircraft.derivatives.cm_ih", d.cm_ih),
        ("aircraft.derivatives.cy_beta", d.cy_beta),
        ("aircraft.derivatives.cy_dr", d.cy_dr),
        ("aircraft.derivatives.croll_beta", d.croll_beta),
        ("aircraft.derivatives.croll_p", d.croll_p),
        ("aircraft.derivatives.croll_r", d.croll_r),
        ("aircraft.derivatives.croll_da", d.croll_da),
        ("aircraft.derivatives.croll_dr", d.croll_dr),
        ("aircraft.derivatives.cn_beta", d.cn_beta),
        ("aircraft.derivatives.cn_p", d.cn_p),
        ("aircraft.derivatives.cn_r", d.cn_r),
        ("aircraft.derivatives.cn_da", d.cn_da),
        ("aircraft.derivatives.cn_dr", d.cn_dr),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hanke_tables_reproduce_the_quoted_slopes_and_cl_max() {
        let ac = Aircraft::new(AircraftData::default()).unwrap();
        // docs/aircraft-747.md §1.3: CLα ≈ 6.3 /rad and Cmα ≈ −1.7 /rad near trim (0–4°)
        let (cl0, _, cm0) = ac.basic_coefficients(0.0);
        let (cl4, _, cm4) = ac.basic_coefficients(4f64.to_radians());
        let cla = (cl4 - cl0) / 4f64.to_radians();
        let cma = (cm4 - cm0) / 4f64.to_radians();
        assert!((cla - 6.3).abs() < 0.1, "CLα {cla}");
        assert!((cma - (-1.7)).abs() < 0.1, "Cmα {cma}");
        // CLmax ≈ 2.46 near 19°
        let max = (0..=220).map(|i| ac.basic_coefficients((i as f64 * 0.1).to_radians()).0).fold(0.0, f64::max);
        assert!((max - 2.454).abs() < 1e-9, "CLmax {max}");
    }

    /// The coefficient tables of one flap row (and the ground-effect increments) share their
    /// α nodes, so [`Aircraft::basic_coefficients`] and the loads find the basis once.
    #[test]
    fn the_tables_of_one_basis_share_their_nodes() {
        for [cl, cd, cm] in &BASIC {
            assert!(cl.nodes() == cd.nodes() && cl.nodes() == cm.nodes());
        }
        assert!(GE_CL.nodes() == GE_CD.nodes() && GE_CL.nodes() == GE_CM.nodes());
    }

    #[test]
    fn ground_effect_factors_pass_through_hankes_points() {
        assert_eq!(ground_effect_factors(0.0), (1.0, 1.0));
        assert!((ground_effect_factors(10.36).1 - 0.5).abs() < 1e-12);
        assert_eq!(ground_effect_factors(30.0), (0.0, 0.0));
        assert_eq!(ground_effect_factors(-3.0), (1.0, 1.0));
    }

    #[test]
    fn thrust_below_the_cg_pitches_nose_up() {
        let ac = Aircraft::new(AircraftData::default()).unwrap();
        let air = AirState {
            v_air_body_m_s: Vec3::new(77.0, 0.0, 0.0),
            rates: RelativeRates::default(),
            alpha_dot_rad_s: 0.0,
            density_kg_m3: RHO0_KG_M3,
            gear_height_m: 500.0,
        };
        let c = Controls::default();
        let a = ac.loads(&air, &c, &[0.0; 4]);
        let b = ac.loads(&air, &c, &[45_000.0; 4]);
        let dm = b.moment_body_n_m.y - a.moment_body_n_m.y;
        // arm ≈ 2.2 m (docs/aircraft-747.md §1.1) plus the inclination: 180 kN × ≈ 2.4 m
        assert!(dm > 180e3 * 2.0 && dm < 180e3 * 2.8, "thrust pitching moment {dm}");
        assert!((b.moment_body_n_m.x - a.moment_body_n_m.x).abs() < 1e-6, "symmetric thrust rolls");
    }

    #[test]
    fn the_engine_lag_is_smooth_through_trim_and_keeps_its_two_time_constants() {
        let ac = Aircraft::new(AircraftData::default()).unwrap();
        let (t0, e0) = (50_000.0, SPOOL_BLEND_FRACTION * ac.data().max_thrust_per_engine_n);
        let rate = |e: f64| ac.thrust_rate_n_s(t0, t0 + e);
        // slope through zero error: 1/τ̄ from either side (the old law jumped from 1/1.5 to 1/2)
        let h = 1e-3 * e0;
        let (left, right) = ((rate(0.0) - rate(-h)) / h, (rate(h) - rate(0.0)) / h);
        let mean = 2.0 / (2.0 + 1.5);
        assert!((left - mean).abs() < 1e-3 * mean && (right - mean).abs() < 1e-3 * mean, "{left} {right}");
        assert_eq!(rate(0.0), 0.0);
        // beyond 3 e₀ the spool-up and spool-down constants within 0.5 %
        for (e, tau) in [(3.0 * e0, 2.0), (-3.0 * e0, 1.5), (100e3, 2.0), (-100e3, 1.5)] {
            let got = e / rate(e);
            assert!((got - tau).abs() < 0.005 * tau, "τ({e}) = {got}");
        }
    }

    #[test]
    fn bad_data_names_the_key() {
        let d = AircraftData { mass_kg: -1.0, ..Default::default() };
        let e = Aircraft::new(d).unwrap_err().to_string();
        assert!(e.contains("aircraft.mass_kg"), "{e}");
    }
}
