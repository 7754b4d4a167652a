//! The atmosphere as one object: everything that makes wind for an aircraft, stepped once a
//! frame (and evaluated again wherever asked), returning one [`Disturbance`].
//!
//! An [`Atmosphere`] holds
//! 1. the **continuous field** (mean wind with height, downburst cells, gridded playback):
//!    a [`WindField`] sampled through the four-point model of Robinson & Reid (1990,
//!    Eqs. 1–7) wherever and whenever it is asked;
//! 2. the **per-frame gust sources** ([`FrameGustSource`]): the time-domain models (M1, M2,
//!    MIL Dryden and von Kármán), the M3/M4 box sampled at the four points and carried by
//!    the mean wind, and the discrete gusts. Each is advanced once a frame by
//!    [`Atmosphere::step`]; their sum ([`FrameGusts`]) is held over the frame.
//!
//! The data path (the one place where wind is made):
//! ```text
//! step(kinematics, t, dt)                      at(kinematics, t)  (any other state)
//!   ├─ field through the four-point model        ├─ field through the four-point model
//!   ├─ airspeed |C_BE V_E − W_B,field|           └─ + the held frame gusts
//!   ├─ every frame source advanced by dt              → Disturbance
//!   ├─ held frame gusts ← their sum
//!   └─ + the held frame gusts → Disturbance (with the F-factor at the total airspeed)
//! ```
//! `step` also keeps the field's c.g. sample ([`Atmosphere::frame_tangent`]): an integrator's
//! later stages within the frame take its first-order expansion
//! ([`Atmosphere::wind_body_m_s_from`]) instead of new samples (docs/models.md §1.4).
//! Conventions of [`Disturbance`]: `wind_ned_m_s`/`wind_body_m_s` are the total wind (field
//! plus frame gusts) at the c.g.; the wind rates (`wind_rate_in_body_m_s2 = C_BE dW_E/dt`,
//! and Eq. 5's `wind_component_rate_body_m_s2 = C_BE dW_E/dt − ω_B × W_B`) are those of the
//! continuous field: the frame gusts are piecewise constant, their change at a frame start a
//! step in the wind that an air-relative state takes as a jump of its velocity (the
//! inertial velocity is continuous). Gust rates `p_G, q_G, r1_G, r2_G` (Eq. 7) are the sum
//! of the field's (four-point or gradient) and the sources'; the time-domain models give
//! r1_G or r2_G as their filters define them ([`crate::turbulence::TurbulenceKind::yaw_gust`]),
//! the box and the field both.
//!
//! Build it from the `[atmosphere]` section of a scenario file
//! ([`Atmosphere::from_scenario_toml`]), from [`config::AtmosphereConfig`] through a
//! seed-independent [`PreparedAtmosphere`] (tables and box plans made once, shared through
//! `Arc` by every seed's instance), or by hand ([`Atmosphere::new`] and
//! [`Atmosphere::with_source`]). Stepping and evaluating allocate nothing.

pub mod config;
mod prepare;
mod shear;

pub use prepare::{AtmosphereContext, PreparedAtmosphere, RunwayFrame, downburst_field};
pub use shear::{KARMAN_CONSTANT, SHEAR_SIGMA_COEFFICIENT, ShearProducedGusts};

use crate::coupling::{AircraftKinematics, Disturbance, FourPointModel, GustRates};
use crate::error::{Error, Result};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use crate::turbulence::{GustSample, Intensity, TurbulenceModel, YawGust};
use std::sync::Arc;

/// The continuous field's sample at one point and time, for its first-order expansion
/// nearby ([`WindSample::wind_near_ned_m_s`]): what an integrator's later stages within one
/// frame take in place of new samples (squall-sim's RK4, docs/models.md §1.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldTangent {
    /// Where the sample was taken, F_E (NED), m.
    pub position_ned_m: Vec3,
    /// When, s.
    pub t_s: f64,
    /// The field's sample there (wind, gradient, time rate; without the frame gusts).
    pub sample: WindSample,
}

impl FieldTangent {
    /// The expansion's wind in F_E at `p_ned_m` (m), `t_s` (s), m/s: the sample's wind bit
    /// for bit at the sample's own point and time.
    #[inline]
    pub fn wind_ned_m_s(&self, p_ned_m: &Vec3, t_s: f64) -> Vec3 {
        self.sample.wind_near_ned_m_s(&(p_ned_m - self.position_ned_m), t_s - self.t_s)
    }
}

/// Gusts from the per-frame sources, held over one frame: body-axis wind and the Eq. 7
/// rotation rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameGusts {
    /// Gust velocity in F_B, m/s.
    pub wind_body_m_s: Vec3,
    /// Gust rotation rates (p_G, q_G, r1_G, r2_G), rad/s.
    pub rates: GustRates,
}

impl FrameGusts {
    /// The sum of two sets of gusts.
    pub fn plus(&self, other: &FrameGusts) -> FrameGusts {
        FrameGusts {
            wind_body_m_s: self.wind_body_m_s + other.wind_body_m_s,
            rates: add_rates(&self.rates, &other.rates),
        }
    }
}

fn add_rates(a: &GustRates, b: &GustRates) -> GustRates {
    GustRates {
        p_g_rad_s: a.p_g_rad_s + b.p_g_rad_s,
        q_g_rad_s: a.q_g_rad_s + b.q_g_rad_s,
        r1_g_rad_s: a.r1_g_rad_s + b.r1_g_rad_s,
        r2_g_rad_s: a.r2_g_rad_s + b.r2_g_rad_s,
    }
}

/// What a frame source is told of the aircraft at a frame start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameInput<'a> {
    /// Position, velocity over the ground, attitude and body rates.
    pub kinematics: &'a AircraftKinematics,
    /// Airspeed at the c.g. relative to the air the gusts are frozen in: the field's wind
    /// (mean wind, shear, downbursts, grids), not the frame gusts themselves (Taylor's
    /// hypothesis), m/s.
    pub airspeed_m_s: f64,
    /// Height above ground of the c.g., m (`−z`, not clamped).
    pub height_m: f64,
    /// Time at the frame start, s.
    pub t_s: f64,
    /// Step since the last frame, s (`0` on the first call: sample, do not advance).
    pub dt_s: f64,
}

/// A source of per-frame gusts, stepped once a frame by [`Atmosphere::step`].
pub trait FrameGustSource: Send {
    /// Advance by `input.dt_s` and return the gusts to hold over the frame. With
    /// `dt_s = 0` a source returns its current gusts without advancing.
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts;

    /// The first error the source has met (a filter retune that failed), if any.
    fn error(&self) -> Option<&Error> {
        None
    }

    /// Gust elements the source could not represent so far (a discrete-gust model's full
    /// ramp buffer; expected 0).
    fn dropped_gusts(&self) -> u64 {
        0
    }

    /// σ_u, σ_v, σ_w (m/s) of the source's own intensity profile at `height_m` when its
    /// last step was taken at exactly that height (a time-domain model that keeps them:
    /// [`TurbulenceModel::last_sigmas`]); `None` otherwise.
    fn sigmas_at_last_height(&self, height_m: f64) -> Option<[f64; 3]> {
        let _ = height_m;
        None
    }
}

/// A time-domain model (M1, M2, MIL Dryden / von Kármán) as a frame source: u, v, w are
/// body-axis gusts, p and q are p_G and q_G, and the model's one yaw gust goes to r1_G or
/// r2_G as its filters define it (the other is zero: the model does not make it).
pub struct TimeDomainGusts {
    model: Box<dyn TurbulenceModel>,
    yaw: YawGust,
    last: FrameGusts,
}

impl TimeDomainGusts {
    /// Wrap `model`, whose yaw gust is `yaw`.
    pub fn new(model: Box<dyn TurbulenceModel>, yaw: YawGust) -> Self {
        Self { model, yaw, last: FrameGusts::default() }
    }

    /// Map one sample of a model whose yaw gust is `yaw` to frame gusts.
    pub fn frame_gusts(g: &GustSample, yaw: YawGust) -> FrameGusts {
        let (r1, r2) = match yaw {
            YawGust::R1 => (g.r_rad_s, 0.0),
            YawGust::R2 => (0.0, g.r_rad_s),
        };
        FrameGusts {
            wind_body_m_s: Vec3::new(g.u_m_s, g.v_m_s, g.w_m_s),
            rates: GustRates { p_g_rad_s: g.p_rad_s, q_g_rad_s: g.q_rad_s, r1_g_rad_s: r1, r2_g_rad_s: r2 },
        }
    }
}

impl FrameGustSource for TimeDomainGusts {
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts {
        if input.dt_s > 0.0 {
            let g = self.model.step(input.airspeed_m_s, input.height_m.max(0.0), input.dt_s);
            self.last = Self::frame_gusts(&g, self.yaw);
        }
        self.last
    }

    fn error(&self) -> Option<&Error> {
        self.model.error()
    }

    fn dropped_gusts(&self) -> u64 {
        self.model.dropped_gusts()
    }

    fn sigmas_at_last_height(&self, height_m: f64) -> Option<[f64; 3]> {
        self.model.last_sigmas().filter(|(h, _)| h.to_bits() == height_m.to_bits()).map(|(_, s)| s)
    }
}

impl<F: WindField> FrameGustSource for crate::field3d::BoxGusts<F> {
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts {
        let s = crate::field3d::BoxGusts::step(self, input.kinematics, input.t_s, input.dt_s);
        FrameGusts {
            wind_body_m_s: Vec3::from(s.wind_body_m_s),
            rates: GustRates {
                p_g_rad_s: s.p_g_rad_s,
                q_g_rad_s: s.q_g_rad_s,
                r1_g_rad_s: s.r1_g_rad_s,
                r2_g_rad_s: s.r2_g_rad_s,
            },
        }
    }
}

impl FrameGustSource for crate::gust::DiscreteGusts {
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts {
        let g = crate::gust::DiscreteGusts::step(self, input.kinematics, input.airspeed_m_s, input.dt_s);
        FrameGusts { wind_body_m_s: g.wind_body_m_s, rates: g.rates }
    }
}

/// The atmosphere of one run (one seed): the continuous field, the per-frame sources and
/// the gusts they hold. See the module docs for the data path.
pub struct Atmosphere {
    field: Arc<dyn WindField>,
    four_point: FourPointModel,
    sources: Vec<Box<dyn FrameGustSource>>,
    held: FrameGusts,
    /// The field's sample at the c.g. at the last step.
    frame_tangent: Option<FieldTangent>,
    turbulence_profile: Option<Intensity>,
    /// The profile is the one the frame sources were built from ([`Atmosphere::intended_sigmas`]).
    profile_drives_source: bool,
}

impl Atmosphere {
    /// An atmosphere of the continuous `field` alone, evaluated through `four_point`.
    pub fn new(field: Arc<dyn WindField>, four_point: FourPointModel) -> Self {
        Self {
            field,
            four_point,
            sources: Vec::new(),
            held: FrameGusts::default(),
            frame_tangent: None,
            turbulence_profile: None,
            profile_drives_source: false,
        }
    }

    /// Add a per-frame gust source.
    pub fn with_source(mut self, source: Box<dyn FrameGustSource>) -> Self {
        self.sources.push(source);
        self
    }

    /// Record the intensity profile the turbulence was built for (σ_u, σ_v, σ_w against
    /// height), for statistics of the turbulence flown against the intended one.
    pub fn with_turbulence_profile(mut self, profile: Intensity) -> Self {
        self.turbulence_profile = Some(profile);
        self.profile_drives_source = false;
        self
    }

    /// [`Atmosphere::with_turbulence_profile`] for the profile the frame source was built
    /// from, whose σ it may then hand on ([`Atmosphere::intended_sigmas`]).
    pub(crate) fn with_source_profile(mut self, profile: Intensity) -> Self {
        self.turbulence_profile = Some(profile);
        self.profile_drives_source = true;
        self
    }

    /// σ_u, σ_v, σ_w (m/s) of the recorded turbulence profile at `height_m`
    /// (`sigmas_at_height`), `None` without a profile. When the profile is the one the only
    /// frame source was built from and that source's last step was at this height, the σ
    /// its filters were scaled by are returned as they are: the same bits, not formed again.
    pub fn intended_sigmas(&self, height_m: f64) -> Option<[f64; 3]> {
        let p = self.turbulence_profile.as_ref()?;
        if self.profile_drives_source
            && let [s] = self.sources.as_slice()
            && let Some(sigmas) = s.sigmas_at_last_height(height_m)
        {
            return Some(sigmas);
        }
        Some(crate::profile::TurbulenceProfile::sigmas_at_height(p, height_m))
    }

    /// Build the `[atmosphere]` section of the scenario file `text` (other sections are
    /// ignored, but for the placement and aircraft keys [`AtmosphereContext::from_scenario_toml`]
    /// reads), for `seed`. `origin` names the text in errors; grid paths resolve against
    /// `base_dir`.
    pub fn from_scenario_toml(text: &str, origin: &str, base_dir: &std::path::Path, seed: u64) -> Result<Self> {
        let config = config::AtmosphereConfig::from_scenario_toml(text, origin)?;
        let context = AtmosphereContext::from_scenario_toml(text, origin)?;
        PreparedAtmosphere::new(&config, context, base_dir)?.instance(seed)
    }

    /// The seed a scenario file states (its top-level `seed` key; 1 when it has none), the
    /// seed `squall run` and `squall atmosphere` fly without `--seed`.
    pub fn scenario_seed(text: &str, origin: &str) -> Result<u64> {
        #[derive(serde::Deserialize)]
        struct SeedDoc {
            seed: Option<u64>,
        }
        toml::from_str::<SeedDoc>(text).map(|d| d.seed.unwrap_or(1)).map_err(|e| config::toml_error(text, origin, &e))
    }

    /// The continuous field.
    pub fn field(&self) -> &dyn WindField {
        self.field.as_ref()
    }

    /// The four-point model the field is evaluated through.
    pub fn four_point(&self) -> &FourPointModel {
        &self.four_point
    }

    /// Evaluate the field through `four_point` from now on (the aircraft's own points).
    pub fn set_four_point(&mut self, four_point: FourPointModel) {
        self.four_point = four_point;
    }

    /// True when the atmosphere has per-frame gust sources.
    pub fn has_frame_sources(&self) -> bool {
        !self.sources.is_empty()
    }

    /// The gusts held over the current frame.
    pub fn frame_gusts(&self) -> FrameGusts {
        self.held
    }

    /// The intensity profile the turbulence was built for, if any.
    pub fn turbulence_profile(&self) -> Option<&Intensity> {
        self.turbulence_profile.as_ref()
    }

    /// Gust elements the sources could not represent so far (expected 0).
    pub fn dropped_gusts(&self) -> u64 {
        self.sources.iter().map(|s| s.dropped_gusts()).sum()
    }

    /// Total wind in F_E at `p_ned_m` for an aircraft of attitude `dcm_ned_to_body`: the
    /// field's plus the held frame gusts, m/s.
    pub fn wind_ned_m_s(&self, p_ned_m: Vec3, dcm_ned_to_body: &Mat3, t_s: f64) -> Vec3 {
        self.field.sample(p_ned_m, t_s).wind_ned_m_s + dcm_ned_to_body.transpose() * self.held.wind_body_m_s
    }

    /// The disturbance at an integrator stage: the field through the four-point model plus
    /// the held frame gusts; does not advance the sources.
    pub fn at(&self, kin: &AircraftKinematics, t_s: f64) -> Disturbance {
        let (d, cg) = self.four_point.evaluate_with_sample(self.field.as_ref(), kin, t_s);
        with_gusts(d, &cg, &self.held, kin)
    }

    /// Of [`Atmosphere::at`], only the total wind at the c.g. in body axes (`W_B`, m/s), with
    /// the same bits: the field's wind alone at the c.g. (no gradient, rates along the path,
    /// four-point samples or F-factor) plus the held frame gusts: what an integrator stage
    /// of an inertial-velocity state needs when it holds Eq. 7's gust rates over the frame
    /// (squall-sim's RK4 takes [`Atmosphere::wind_body_m_s_from`] the frame's tangent
    /// instead, docs/models.md §1.4).
    #[inline]
    pub fn wind_body_m_s(&self, kin: &AircraftKinematics, t_s: f64) -> Vec3 {
        kin.dcm_ned_to_body * self.field.wind_ned_m_s(kin.position_ned_m, t_s) + self.held.wind_body_m_s
    }

    /// The field's sample at the c.g. where and when the last [`Atmosphere::step`] took it
    /// (`None` before the first step): the frame-start tangent of the continuous field.
    pub fn frame_tangent(&self) -> Option<FieldTangent> {
        self.frame_tangent
    }

    /// The continuous field's tangent at `p_ned_m` (NED, m) and `t_s` (s), sampled now.
    pub fn tangent_at(&self, p_ned_m: Vec3, t_s: f64) -> FieldTangent {
        FieldTangent { position_ned_m: p_ned_m, t_s, sample: self.field.sample(p_ned_m, t_s) }
    }

    /// `W_B` (m/s) at the kinematics' c.g. and `t_s` from the field's tangent `tangent`
    /// (instead of a new sample) plus the held frame gusts: [`Atmosphere::wind_body_m_s`] to
    /// first order in the distance and time from the tangent's point, bit for bit at that
    /// point.
    #[inline]
    pub fn wind_body_m_s_from(&self, tangent: &FieldTangent, kin: &AircraftKinematics, t_s: f64) -> Vec3 {
        kin.dcm_ned_to_body * tangent.wind_ned_m_s(&kin.position_ned_m, t_s) + self.held.wind_body_m_s
    }

    /// Advance every frame source by `dt_s` (s, finite and ≥ 0; `0` on a run's first call)
    /// at the aircraft state `kin` at time `t_s`, and return the disturbance to hold over
    /// the frame. Errors: a non-finite state or step, or a source's failure (a filter
    /// retune that failed); the atmosphere stays usable but the error is sticky for that
    /// source.
    pub fn step(&mut self, kin: &AircraftKinematics, t_s: f64, dt_s: f64) -> Result<Disturbance> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(negative_or_non_finite_step(dt_s));
        }
        if !kinematics_finite(kin) || !t_s.is_finite() {
            return Err(non_finite_state());
        }
        self.advance(kin, t_s, dt_s)
    }

    /// [`Atmosphere::step`] without its input checks: `kin`, `t_s` and `dt_s` are finite and
    /// `dt_s >= 0`.
    fn advance(&mut self, kin: &AircraftKinematics, t_s: f64, dt_s: f64) -> Result<Disturbance> {
        let (d, cg) = self.four_point.evaluate_with_sample(self.field.as_ref(), kin, t_s);
        self.frame_tangent = Some(FieldTangent { position_ned_m: kin.position_ned_m, t_s, sample: cg });
        if !self.sources.is_empty() {
            // Taylor's frozen-field hypothesis: the gusts are frozen in the air mass that the
            // field (mean wind, shear, downbursts, grids) carries, so the filters' L/V and b/V
            // take the speed relative to that air, not the turbulence's own velocity (which
            // would make the filters retune at every held gust past their tolerance)
            let v_air = kin.dcm_ned_to_body * kin.velocity_ned_m_s - d.wind_body_m_s;
            let input =
                FrameInput { kinematics: kin, airspeed_m_s: v_air.norm(), height_m: -kin.position_ned_m.z, t_s, dt_s };
            let mut sum = FrameGusts::default();
            for s in &mut self.sources {
                sum = sum.plus(&s.step(&input));
                if let Some(e) = s.error() {
                    return Err(Error::Invalid(format!("atmosphere turbulence at t = {t_s:.3} s: {e}")));
                }
            }
            self.held = sum;
        }
        Ok(with_gusts(d, &cg, &self.held, kin))
    }
}

#[cold]
fn negative_or_non_finite_step(dt_s: f64) -> Error {
    Error::Invalid(format!("atmosphere step dt_s = {dt_s}: must be finite and >= 0 s"))
}

#[cold]
fn non_finite_state() -> Error {
    Error::Invalid("atmosphere step: the kinematics or time are not finite".into())
}

fn kinematics_finite(k: &AircraftKinematics) -> bool {
    k.position_ned_m.iter().all(|v| v.is_finite())
        && k.velocity_ned_m_s.iter().all(|v| v.is_finite())
        && k.dcm_ned_to_body.iter().all(|v| v.is_finite())
        && k.body_rates_rad_s.iter().all(|v| v.is_finite())
}

/// The field's disturbance plus the held gusts, with the F-factor at the total airspeed.
#[inline]
fn with_gusts(
    mut d: Disturbance,
    cg: &crate::field::WindSample,
    g: &FrameGusts,
    kin: &AircraftKinematics,
) -> Disturbance {
    d.wind_body_m_s += g.wind_body_m_s;
    d.wind_ned_m_s += kin.dcm_ned_to_body.transpose() * g.wind_body_m_s;
    d.gust_rates = add_rates(&d.gust_rates, &g.rates);
    d.gust_rates_from_gradient = add_rates(&d.gust_rates_from_gradient, &g.rates);
    let airspeed = (kin.velocity_ned_m_s - d.wind_ned_m_s).norm();
    d.f_factor = crate::downburst::hazard::f_factor(cg, &kin.velocity_ned_m_s, airspeed);
    d
}

/// A trajectory point as recorded (or as a C or Python caller gives it): time, F_E
/// position and ground velocity, and the Euler angles. The body rates are not given: the
/// atmosphere takes them as zero, so its `wind_rate_body_m_s2` is `C_BE dW_E/dt` (equal to
/// Eq. 5's `Ẇ_B` only for a non-rotating aircraft; add `−ω_B × W_B` for Eq. 5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrajectoryPoint {
    /// Time, s.
    pub t_s: f64,
    /// c.g. position in F_E (north, east, down), m.
    pub position_ned_m: [f64; 3],
    /// Velocity over the ground in F_E, m/s.
    pub velocity_ned_m_s: [f64; 3],
    /// Roll φ, pitch θ, yaw ψ (3-2-1 sequence), rad.
    pub euler_rad: [f64; 3],
}

impl TrajectoryPoint {
    /// The column names of a trajectory (`squall atmosphere --trajectory`, Python's
    /// `sample_trajectory`), in the order of the fields.
    pub const COLUMNS: [&'static str; 10] =
        ["t_s", "x_m", "y_m", "z_m", "vn_m_s", "ve_m_s", "vd_m_s", "roll_rad", "pitch_rad", "yaw_rad"];

    /// True when every field is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.t_s.is_finite()
            && self.position_ned_m.iter().chain(&self.velocity_ned_m_s).chain(&self.euler_rad).all(|v| v.is_finite())
    }

    /// The kinematics of the point (body rates zero).
    #[inline]
    pub fn kinematics(&self) -> AircraftKinematics {
        let [phi, theta, psi] = self.euler_rad;
        AircraftKinematics {
            position_ned_m: Vec3::from(self.position_ned_m),
            velocity_ned_m_s: Vec3::from(self.velocity_ned_m_s),
            dcm_ned_to_body: crate::frames::dcm_ned_to_body(psi, theta, phi),
            body_rates_rad_s: Vec3::zeros(),
        }
    }
}

/// The disturbance as flat arrays: what `squall atmosphere` writes per row and what the C
/// ABI, the Python package and the FMU return.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DisturbanceRecord {
    /// Total wind at the c.g. in F_E (north, east, down), m/s.
    pub wind_ned_m_s: [f64; 3],
    /// Total wind at the c.g. in F_B (u, v, w), m/s.
    pub wind_body_m_s: [f64; 3],
    /// p_G, q_G, r1_G, r2_G (Eq. 7), rad/s.
    pub gust_rates_rad_s: [f64; 4],
    /// `C_BE dW_E/dt` of the continuous field along the path, body axes, m/s².
    pub wind_rate_body_m_s2: [f64; 3],
    /// F-factor (dimensionless).
    pub f_factor: f64,
}

impl From<&Disturbance> for DisturbanceRecord {
    #[inline]
    fn from(d: &Disturbance) -> Self {
        let g = &d.gust_rates;
        Self {
            wind_ned_m_s: d.wind_ned_m_s.into(),
            wind_body_m_s: d.wind_body_m_s.into(),
            gust_rates_rad_s: [g.p_g_rad_s, g.q_g_rad_s, g.r1_g_rad_s, g.r2_g_rad_s],
            wind_rate_body_m_s2: d.wind_rate_in_body_m_s2.into(),
            f_factor: d.f_factor,
        }
    }
}

impl DisturbanceRecord {
    /// The column names of `squall atmosphere`'s output, in the order of
    /// [`DisturbanceRecord::values`].
    pub const COLUMNS: [&'static str; 14] = [
        "wind_north_m_s",
        "wind_east_m_s",
        "wind_down_m_s",
        "wind_u_m_s",
        "wind_v_m_s",
        "wind_w_m_s",
        "p_g_rad_s",
        "q_g_rad_s",
        "r1_g_rad_s",
        "r2_g_rad_s",
        "wind_rate_u_m_s2",
        "wind_rate_v_m_s2",
        "wind_rate_w_m_s2",
        "f_factor",
    ];

    /// The values in the order of [`DisturbanceRecord::COLUMNS`].
    pub fn values(&self) -> [f64; 14] {
        let (w, b, g, r) = (self.wind_ned_m_s, self.wind_body_m_s, self.gust_rates_rad_s, self.wind_rate_body_m_s2);
        [w[0], w[1], w[2], b[0], b[1], b[2], g[0], g[1], g[2], g[3], r[0], r[1], r[2], self.f_factor]
    }
}

/// Why [`FiniteStep::new`] refused its input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepInputError {
    /// A field of the point, or the step, is NaN or infinite.
    NonFinite,
    /// The step is negative.
    NegativeStep,
}

/// A trajectory point and the step to it, checked once: every field finite and the step
/// `dt_s >= 0` s. [`Atmosphere::step_finite`] takes it without checking again, so that a
/// caller that reports the two failures its own way (the C ABI's status codes) makes the
/// checks of [`Atmosphere::step_point`] once, not twice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiniteStep {
    point: TrajectoryPoint,
    dt_s: f64,
}

impl FiniteStep {
    /// Check `point` and `dt_s` (s): a non-finite field or step is
    /// [`StepInputError::NonFinite`], else a negative step is [`StepInputError::NegativeStep`].
    #[inline]
    pub fn new(point: TrajectoryPoint, dt_s: f64) -> std::result::Result<Self, StepInputError> {
        if !point.is_finite() || !dt_s.is_finite() {
            return Err(StepInputError::NonFinite);
        }
        if dt_s < 0.0 {
            return Err(StepInputError::NegativeStep);
        }
        Ok(Self { point, dt_s })
    }

    /// The point.
    pub fn point(&self) -> &TrajectoryPoint {
        &self.point
    }

    /// The step since the last call, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
}

impl Atmosphere {
    /// [`Atmosphere::step`] at a trajectory point, the step being the time since the last
    /// call (`dt_s = 0` on the first). The errors of [`Atmosphere::step`].
    #[inline]
    pub fn step_point(&mut self, point: &TrajectoryPoint, dt_s: f64) -> Result<DisturbanceRecord> {
        if !(dt_s.is_finite() && dt_s >= 0.0) {
            return Err(negative_or_non_finite_step(dt_s));
        }
        // Finite Euler angles give a finite DCM and the body rates are zero, so the point's
        // fields are all that `step` would check.
        if !point.is_finite() {
            return Err(non_finite_state());
        }
        self.advance(&point.kinematics(), point.t_s, dt_s).map(|d| DisturbanceRecord::from(&d))
    }

    /// [`Atmosphere::step_point`] at a point checked by [`FiniteStep::new`]. Errors: a
    /// source's failure only.
    #[inline]
    pub fn step_finite(&mut self, step: &FiniteStep) -> Result<DisturbanceRecord> {
        let p = &step.point;
        self.advance(&p.kinematics(), p.t_s, step.dt_s).map(|d| DisturbanceRecord::from(&d))
    }
}
