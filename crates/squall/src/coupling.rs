//! Wind in the equations of motion: Robinson & Reid (1990) Eqs. 1–7, with the four-point
//! aircraft model of Etkin (*The Turbulent Wind and its Effect on Flight*, UTIAS Review 44,
//! 1980).
//!
//! This is the one place where wind enters an aircraft model. Given a [`WindField`] and the
//! aircraft's kinematic state it returns, in body axes F_B:
//! * `W_B`, the wind at the c.g. (Eq. 3: `V_E = V + W`, so the air-relative velocity is
//!   `V_B = C_BE V_E − W_B`);
//! * the rate of the wind along the trajectory, in the two forms explained below;
//! * the gust rotation rates `ω_W = (p_G, q_G, r1_G, r2_G)` of Eq. 7, from finite
//!   differences over the four points and from the analytic gradient.
//!
//! ## The frame convention of Ẇ in Eq. 5 (read this)
//! Eq. 5, `V̇_B = A_B/m + g_B − Ẇ_B − ω̃_B (V_B + W_B)`, follows from Eq. 1 only if `Ẇ_B`
//! is the rate of change of the **body-axis components** of the wind,
//! `Ẇ_B = d(C_BE W_E)/dt = C_BE (dW_E/dt) − ω_B × W_B`.
//! The natural quantity to compute is the earth-frame material derivative rotated into body
//! axes, `C_BE dW_E/dt` with `dW_E/dt = ∂W/∂t + (∇W) V_E`; used with Eq. 5 as written it
//! counts `ω × W` twice (≈ 0.05 g at q = 2°/s in a 15 m/s wind — the size of a windshear
//! F-factor). squall therefore returns both and names the equation each belongs in:
//!
//! | field of [`Disturbance`] | symbol | use it in |
//! |---|---|---|
//! | `wind_component_rate_body_m_s2` | `d(W_B)/dt` | Eq. 5: `V̇ = A/m + g − Ẇ_B − ω × (V + W)` |
//! | `wind_rate_in_body_m_s2` | `C_BE dW_E/dt` | `V̇ = A/m + g − C_BE dW_E/dt − ω × V` |
//!
//! [`air_velocity_rate_eq5`] and [`air_velocity_rate_earth_form`] implement the two and are
//! tested equal.
//!
//! ## Four-point model
//! Points, in body axes: F at the c.g. (origin), wing points L/R at `(x_w, ∓s_y, 0)`, tail T at
//! `(−l_h, 0, 0)`. With `u, v, w` the body components of the wind at each point:
//! `p_G = (w_R − w_L)/(2 s_y)`, `r1_G = −(u_R − u_L)/(2 s_y)`,
//! `q_G = −(w_F − w_T)/l_h`, `r2_G = (v_F − v_T)/l_h` — the finite-difference forms of Eq. 7
//! (`p_G = ∂W_z/∂y`, `q_G = −∂W_z/∂x`, `r1_G = −∂W_x/∂y`, `r2_G = ∂W_y/∂x`). The sign
//! convention is fixed by a rigidly rotating air mass `W = ω × r`, which yields
//! `(p_G, q_G, r1_G, r2_G) = (p, q, r, r)` exactly. In a frozen field and straight flight the
//! tail sees the c.g.'s wind `l_h/V` earlier, so `q_G` carries the same information as the
//! pitch-gust time delay of Eq. 17. Etkin's exact point locations were not available; the
//! geometry is configurable and defaults to the 747 (`s_y = b/2 = 29.82 m`,
//! `l_h = 32.5 m`, docs/aircraft-747.md §1.1).
//!
//! # Example
//! The wind and gust rates a 747 at 77 m/s meets in a uniform 5 m/s headwind (no gradient,
//! so no rates):
//! ```
//! use squall::coupling::{AircraftKinematics, FourPointGeometry, FourPointModel, GustRateMethod};
//! use squall::field::SteadyWind;
//! use squall::{Mat3, Vec3};
//!
//! let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
//! let kin = AircraftKinematics {
//!     position_ned_m: Vec3::new(-5000.0, 0.0, -300.0),
//!     velocity_ned_m_s: Vec3::new(77.0, 0.0, 0.0), // flying north
//!     dcm_ned_to_body: Mat3::identity(),
//!     body_rates_rad_s: Vec3::zeros(),
//! };
//! let d = model.evaluate(&SteadyWind { wind_ned_m_s: [-5.0, 0.0, 0.0] }, &kin, 0.0);
//! assert_eq!(d.wind_body_m_s, Vec3::new(-5.0, 0.0, 0.0));
//! assert_eq!(d.gust_rates.p_g_rad_s, 0.0);
//! ```

use crate::error::{Result, require_finite_vec, require_positive};
use crate::field::{Mat3, Vec3, WindField};
use serde::{Deserialize, Serialize};

/// Wing span b of the 747, m (Hanke & Nordwall, NASA CR-114494: 195.68 ft).
pub const BOEING_747_SPAN_M: f64 = 59.64;

/// Tail arm l_h of the 747, c.g. to the horizontal tail, m (JSBSim B747 `htailarm`,
/// 106.6 ft).
pub const BOEING_747_TAIL_ARM_M: f64 = 32.5;

/// Where the four points sit, in body axes.
///
/// Always valid: the fields are private, [`FourPointGeometry::new`] checks them and
/// deserializing goes through it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FourPointFields")]
pub struct FourPointGeometry {
    /// `x_w`, body-x station of the two wing points relative to the c.g., m (forward +).
    wing_station_x_m: f64,
    /// `s_y`, lateral distance of each wing point from the plane of symmetry, m.
    wing_point_offset_m: f64,
    /// `l_h`, distance from the c.g. aft to the tail point, m.
    tail_arm_m: f64,
}

/// The serialized fields of [`FourPointGeometry`], checked by [`FourPointGeometry::new`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FourPointFields {
    wing_station_x_m: f64,
    wing_point_offset_m: f64,
    tail_arm_m: f64,
}

impl TryFrom<FourPointFields> for FourPointGeometry {
    type Error = crate::error::Error;
    fn try_from(f: FourPointFields) -> Result<Self> {
        Self::new(f.wing_station_x_m, f.wing_point_offset_m, f.tail_arm_m)
    }
}

impl Default for FourPointGeometry {
    fn default() -> Self {
        Self::boeing_747()
    }
}

impl FourPointGeometry {
    /// The 747 of Robinson & Reid: span 59.64 m (Hanke & Nordwall, NASA CR-114494), wing
    /// points at the tips (the paper: "independent gusts at each wingtip"), tail arm
    /// 32.5 m (JSBSim B747 `htailarm`).
    pub fn boeing_747() -> Self {
        Self { wing_station_x_m: 0.0, wing_point_offset_m: BOEING_747_SPAN_M / 2.0, tail_arm_m: BOEING_747_TAIL_ARM_M }
    }

    /// A validated geometry: `wing_point_offset_m` and `tail_arm_m` finite and > 0,
    /// `wing_station_x_m` finite.
    pub fn new(wing_station_x_m: f64, wing_point_offset_m: f64, tail_arm_m: f64) -> Result<Self> {
        crate::error::require_within("wing_station_x_m", wing_station_x_m, -1e4, 1e4, "finite (m)")?;
        require_positive("wing_point_offset_m", wing_point_offset_m, "finite and > 0 m")?;
        require_positive("tail_arm_m", tail_arm_m, "finite and > 0 m")?;
        Ok(Self { wing_station_x_m, wing_point_offset_m, tail_arm_m })
    }

    /// Check the geometry as [`FourPointGeometry::new`] does (always passes: every value
    /// of the type was built through it).
    pub fn validate(&self) -> Result<()> {
        Self::new(self.wing_station_x_m, self.wing_point_offset_m, self.tail_arm_m).map(|_| ())
    }

    /// `x_w`, body-x station of the two wing points relative to the c.g., m (forward +).
    pub fn wing_station_x_m(&self) -> f64 {
        self.wing_station_x_m
    }

    /// `s_y`, lateral distance of each wing point from the plane of symmetry, m.
    pub fn wing_point_offset_m(&self) -> f64 {
        self.wing_point_offset_m
    }

    /// `l_h`, distance from the c.g. aft to the tail point, m.
    pub fn tail_arm_m(&self) -> f64 {
        self.tail_arm_m
    }

    /// Wing points at the elliptic-loading equivalent spacing `s_y = π b/8` for span
    /// `span_m` (an alternative to the wingtips; Etkin 1980).
    pub fn with_effective_span(span_m: f64, tail_arm_m: f64) -> Result<Self> {
        require_positive("span_m", span_m, "finite and > 0 m")?;
        Self::new(0.0, std::f64::consts::PI * span_m / 8.0, tail_arm_m)
    }

    /// The four points in body axes, m, in the order F (c.g.), L, R, T.
    pub fn points_body_m(&self) -> [Vec3; 4] {
        let (xw, s, l) = (self.wing_station_x_m, self.wing_point_offset_m, self.tail_arm_m);
        [Vec3::zeros(), Vec3::new(xw, -s, 0.0), Vec3::new(xw, s, 0.0), Vec3::new(-l, 0.0, 0.0)]
    }
}

/// The aircraft's kinematic state as the atmosphere needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftKinematics {
    /// c.g. position in F_E (NED), m.
    pub position_ned_m: Vec3,
    /// Inertial (ground-relative) velocity `V_E` in F_E components, m/s.
    pub velocity_ned_m_s: Vec3,
    /// `C_BE`, DCM from F_E to F_B components.
    pub dcm_ned_to_body: Mat3,
    /// Body angular rates `ω_B = (p, q, r)` relative to F_E, rad/s.
    pub body_rates_rad_s: Vec3,
}

/// Gust rotation rates of Eq. 7, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GustRates {
    /// `p_G = ∂W_z/∂y` (body), rad/s.
    pub p_g_rad_s: f64,
    /// `q_G = −∂W_z/∂x` (body), rad/s.
    pub q_g_rad_s: f64,
    /// `r1_G = −∂W_x/∂y` (body), rad/s; dominant in the 747's rolling moment.
    pub r1_g_rad_s: f64,
    /// `r2_G = ∂W_y/∂x` (body), rad/s; dominant in the 747's yawing moment and side force.
    pub r2_g_rad_s: f64,
}

impl GustRates {
    /// Eq. 7 from the body-axis gradient `∂W_Bi/∂x_Bj` (1/s).
    pub fn from_body_gradient(g: &Mat3) -> Self {
        // R&R Eq. 7: p_G = ∂w/∂y, q_G = −∂w/∂x, r1_G = −∂u/∂y, r2_G = ∂v/∂x
        Self { p_g_rad_s: g[(2, 1)], q_g_rad_s: -g[(2, 0)], r1_g_rad_s: -g[(0, 1)], r2_g_rad_s: g[(1, 0)] }
    }

    /// Eq. 6, `ω_rel = ω_B − ω_W`, for body rates `body_rates_rad_s` (rad/s).
    pub fn relative_to(&self, body_rates_rad_s: &Vec3) -> RelativeRates {
        // R&R Eq. 6: ω_rel = ω_B − ω_W
        RelativeRates {
            p_rad_s: body_rates_rad_s.x - self.p_g_rad_s,
            q_rad_s: body_rates_rad_s.y - self.q_g_rad_s,
            r_roll_rad_s: body_rates_rad_s.z - self.r1_g_rad_s,
            r_yaw_rad_s: body_rates_rad_s.z - self.r2_g_rad_s,
        }
    }
}

/// How [`Disturbance::gust_rates`] is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GustRateMethod {
    /// Finite differences over the four points (four field samples per call; the paper's
    /// method).
    #[default]
    FourPoint,
    /// The analytic gradient at the c.g. (one sample per call).
    Gradient,
}

/// Everything the equations of motion need from the atmosphere at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    /// Wind at the c.g., F_E (NED) components, m/s.
    pub wind_ned_m_s: Vec3,
    /// `W_B`, wind at the c.g. in body components, m/s.
    pub wind_body_m_s: Vec3,
    /// `dW_E/dt = ∂W/∂t + (∇W) V_E` along the trajectory, F_E components, m/s².
    pub wind_rate_ned_m_s2: Vec3,
    /// `C_BE dW_E/dt`: the earth-frame rate in body components, m/s². Belongs in
    /// `V̇ = A/m + g − C_BE dW_E/dt − ω × V`.
    pub wind_rate_in_body_m_s2: Vec3,
    /// `d(W_B)/dt = C_BE dW_E/dt − ω_B × W_B`: the rate of the body-axis components, m/s².
    /// This is Eq. 5's `Ẇ_B`, for `V̇ = A/m + g − Ẇ_B − ω × (V + W)`.
    pub wind_component_rate_body_m_s2: Vec3,
    /// Wind gradient at the c.g. in body axes, `∂W_Bi/∂x_Bj`, 1/s.
    pub gradient_body_per_s: Mat3,
    /// `ω_W` by the model's [`GustRateMethod`], rad/s.
    pub gust_rates: GustRates,
    /// `ω_W` from the analytic gradient at the c.g. (always available), rad/s.
    pub gust_rates_from_gradient: GustRates,
    /// The F-factor `F = (dW_x/dt)/g − W_h/V` of the field at the c.g. (NASA's windshear
    /// hazard index, Bowles 1990; [`crate::downburst::hazard::f_factor`]): the rate of the
    /// wind along the ground track over g, minus the updraft over the airspeed
    /// `V = |V_E − W_E|` (dimensionless, positive = performance-decreasing).
    pub f_factor: f64,
}

impl Disturbance {
    /// Air-relative velocity in body axes, `V_B = C_BE V_E − W_B` (Eq. 3), m/s.
    pub fn air_velocity_body_m_s(&self, kin: &AircraftKinematics) -> Vec3 {
        kin.dcm_ned_to_body * kin.velocity_ned_m_s - self.wind_body_m_s
    }

    /// Eq. 6, `ω_rel = ω_B − ω_W`, for the aerodynamic model.
    pub fn relative_rates(&self, body_rates_rad_s: &Vec3) -> RelativeRates {
        self.gust_rates.relative_to(body_rates_rad_s)
    }
}

/// Air-relative body rates of Eq. 6. The yaw rate appears twice because the 747's rolling
/// moment responds to `r1_G` and its yawing moment and side force to `r2_G` (Robinson & Reid,
/// after Eq. 7).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RelativeRates {
    /// `p − p_G`, rad/s.
    pub p_rad_s: f64,
    /// `q − q_G`, rad/s.
    pub q_rad_s: f64,
    /// `r − r1_G`, for the rolling moment, rad/s.
    pub r_roll_rad_s: f64,
    /// `r − r2_G`, for the yawing moment and side force, rad/s.
    pub r_yaw_rad_s: f64,
}

/// The four-point aircraft model: samples a field at the c.g., wing points and tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourPointModel {
    geometry: FourPointGeometry,
    method: GustRateMethod,
    points_body_m: [Vec3; 4],
}

impl FourPointModel {
    /// A model with the given geometry and gust-rate method.
    ///
    /// The geometry is valid by construction ([`FourPointGeometry::new`]). As a second
    /// guard the rates stay finite even so: where the wing points are not a finite,
    /// non-zero distance apart, p_G and r1_G come from the analytic gradient at the c.g. —
    /// the limit of the wing difference as the spacing goes to zero — and likewise q_G and
    /// r2_G where the tail arm is not.
    pub fn new(geometry: FourPointGeometry, method: GustRateMethod) -> Self {
        Self { geometry, method, points_body_m: geometry.points_body_m() }
    }

    /// [`FourPointModel::new`] after [`FourPointGeometry::validate`] (kept for callers
    /// written when the geometry's fields were public; every geometry passes now).
    pub fn try_new(geometry: FourPointGeometry, method: GustRateMethod) -> Result<Self> {
        geometry.validate()?;
        Ok(Self::new(geometry, method))
    }

    /// The geometry.
    pub fn geometry(&self) -> &FourPointGeometry {
        &self.geometry
    }

    /// The wind terms at time `t_s` (s) for an aircraft in state `kin`. Allocates nothing;
    /// one field sample for [`GustRateMethod::Gradient`], four for
    /// [`GustRateMethod::FourPoint`].
    pub fn evaluate<F: WindField + ?Sized>(&self, field: &F, kin: &AircraftKinematics, t_s: f64) -> Disturbance {
        let (mut d, cg) = self.evaluate_with_sample(field, kin, t_s);
        let airspeed = (kin.velocity_ned_m_s - cg.wind_ned_m_s).norm();
        d.f_factor = crate::downburst::hazard::f_factor(&cg, &kin.velocity_ned_m_s, airspeed);
        d
    }

    /// [`FourPointModel::evaluate`] without the F-factor (left 0: the caller forms it at its
    /// own airspeed, as the atmosphere does with its frame gusts), also returning the field's
    /// sample at the c.g.
    pub(crate) fn evaluate_with_sample<F: WindField + ?Sized>(
        &self,
        field: &F,
        kin: &AircraftKinematics,
        t_s: f64,
    ) -> (Disturbance, crate::field::WindSample) {
        let c = &kin.dcm_ned_to_body;
        let cg = field.sample(kin.position_ned_m, t_s);
        let wind_body = c * cg.wind_ned_m_s;
        let rate_ned = cg.rate_along(&kin.velocity_ned_m_s);
        let rate_in_body = c * rate_ned;
        // R&R Eq. 5's Ẇ_B, the rate of the body-axis components: C_BE dW_E/dt − ω_B × W_B
        let component_rate = rate_in_body - kin.body_rates_rad_s.cross(&wind_body);
        let grad_body = c * cg.gradient_ned_per_s * c.transpose();
        let from_gradient = GustRates::from_body_gradient(&grad_body);
        let gust_rates = match self.method {
            GustRateMethod::Gradient => from_gradient,
            GustRateMethod::FourPoint => self.point_rates(field, kin, t_s, &wind_body, from_gradient),
        };
        let d = Disturbance {
            wind_ned_m_s: cg.wind_ned_m_s,
            wind_body_m_s: wind_body,
            wind_rate_ned_m_s2: rate_ned,
            wind_rate_in_body_m_s2: rate_in_body,
            wind_component_rate_body_m_s2: component_rate,
            gradient_body_per_s: grad_body,
            gust_rates,
            gust_rates_from_gradient: from_gradient,
            f_factor: 0.0,
        };
        (d, cg)
    }

    /// Eq. 7's rates from the four points where the geometry allows (the wing pair and the
    /// tail separately, see [`FourPointModel::new`]); elsewhere `rates` is kept. The c.g.'s
    /// wind in body axes is `wind_body`; the other three points need the wind alone.
    #[inline]
    fn point_rates<F: WindField + ?Sized>(
        &self,
        field: &F,
        kin: &AircraftKinematics,
        t_s: f64,
        wind_body: &Vec3,
        mut rates: GustRates,
    ) -> GustRates {
        let c = &kin.dcm_ned_to_body;
        let at = |i: usize| {
            let p = kin.position_ned_m + c.transpose() * self.points_body_m[i];
            c * field.wind_ned_m_s(p, t_s)
        };
        let (wings, tail) = self.usable_arms();
        if wings {
            let s2 = 2.0 * self.geometry.wing_point_offset_m;
            let (wl, wr) = (at(1), at(2));
            // R&R Eq. 7 by the four-point model: differences across the wing points
            rates.p_g_rad_s = (wr.z - wl.z) / s2;
            rates.r1_g_rad_s = -(wr.x - wl.x) / s2;
        }
        if tail {
            let (wf, wt, lh) = (wind_body, at(3), self.geometry.tail_arm_m);
            // R&R Eq. 7 by the four-point model: differences between the c.g. and the tail
            rates.q_g_rad_s = -(wf.z - wt.z) / lh;
            rates.r2_g_rad_s = (wf.y - wt.y) / lh;
        }
        rates
    }

    /// Whether the wing points and the tail point are usable for finite differences
    /// (finite, non-zero spacing; the wings at a finite station).
    #[inline]
    fn usable_arms(&self) -> (bool, bool) {
        let g = &self.geometry;
        let usable = |d: f64| d.is_finite() && d != 0.0;
        (usable(2.0 * g.wing_point_offset_m) && g.wing_station_x_m.is_finite(), usable(g.tail_arm_m))
    }
}

/// Eq. 5 as the paper writes it: `V̇_B = A_B/m + g_B − Ẇ_B − ω̃_B (V_B + W_B)` with `Ẇ_B`
/// the rate of the body-axis wind components. All vectors in body axes; `specific_force`
/// is `A_B/m` (m/s²), `gravity_body` is `g_B` (m/s²), `v_air_body` is `V_B` (m/s).
pub fn air_velocity_rate_eq5(
    specific_force_body_m_s2: &Vec3,
    gravity_body_m_s2: &Vec3,
    body_rates_rad_s: &Vec3,
    v_air_body_m_s: &Vec3,
    d: &Disturbance,
) -> Vec3 {
    // R&R Eq. 5: V̇_B = A_B/m + g_B − Ẇ_B − ω̃_B (V_B + W_B), Ẇ_B = d(W_B)/dt
    specific_force_body_m_s2 + gravity_body_m_s2
        - d.wind_component_rate_body_m_s2
        - body_rates_rad_s.cross(&(v_air_body_m_s + d.wind_body_m_s))
}

/// The equivalent earth-rate form: `V̇_B = A_B/m + g_B − C_BE dW_E/dt − ω̃_B V_B`.
pub fn air_velocity_rate_earth_form(
    specific_force_body_m_s2: &Vec3,
    gravity_body_m_s2: &Vec3,
    body_rates_rad_s: &Vec3,
    v_air_body_m_s: &Vec3,
    d: &Disturbance,
) -> Vec3 {
    specific_force_body_m_s2 + gravity_body_m_s2 - d.wind_rate_in_body_m_s2 - body_rates_rad_s.cross(v_air_body_m_s)
}

/// Check a kinematic state for finiteness (used by simulators before calling
/// [`FourPointModel::evaluate`]; the evaluation itself never fails).
pub fn validate_kinematics(kin: &AircraftKinematics) -> Result<()> {
    require_finite_vec("position_ned_m", &kin.position_ned_m)?;
    require_finite_vec("velocity_ned_m_s", &kin.velocity_ned_m_s)?;
    require_finite_vec("body_rates_rad_s", &kin.body_rates_rad_s)?;
    let orth = (kin.dcm_ned_to_body * kin.dcm_ned_to_body.transpose() - Mat3::identity()).abs().max();
    if !(orth <= 1e-6) {
        return Err(crate::error::Error::Invalid(format!(
            "dcm_ned_to_body must be orthonormal (|C Cᵀ − I| ≤ 1e-6), got an error of {orth:e}"
        )));
    }
    Ok(())
}
