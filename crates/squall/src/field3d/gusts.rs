//! The box as the aircraft meets it: height-scaled intensity, the box carried by the mean wind,
//! and the seven gust series through the four-point model with σ(t).

#[allow(unused_imports)]
use super::*;

/// A box whose amplitude follows the height: `W_c(p) = s_c(h) B_c(p)` with
/// `s_c(h) = σ_c(h)/σ_box` from a [`crate::profile::TurbulenceProfile`] (docs/models.md §2.1:
/// the paper does not say how a homogeneous box meets height-varying intensity; squall's choice); the
/// gradient includes `B_c ∂s_c/∂z` (central difference of the profile over ±0.5 m).
/// Length scales stay those of the box.
#[derive(Debug, Clone)]
pub struct HeightScaledBox<P: crate::profile::TurbulenceProfile> {
    /// The box (origin, no scaling of its own).
    pub field: BoxField,
    /// The intensity profile.
    pub profile: P,
}

impl<P: crate::profile::TurbulenceProfile> HeightScaledBox<P> {
    pub(super) fn factors(&self, h: f64) -> [f64; 3] {
        let s = self.profile.at_height(h).sigmas_m_s();
        let sb = self.field.b.sigma_m_s;
        [s[0] / sb, s[1] / sb, s[2] / sb]
    }
}

impl<P: crate::profile::TurbulenceProfile> WindField for HeightScaledBox<P> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let b = self.field.sample(p, t);
        let h = -p.z;
        let s = self.factors(h);
        let (sp, sm) = (self.factors(h + 0.5), self.factors(h - 0.5));
        let mut out = WindSample::ZERO;
        for c in 0..3 {
            out.wind_ned_m_s[c] = s[c] * b.wind_ned_m_s[c];
            for a in 0..3 {
                out.gradient_ned_per_s[(c, a)] = s[c] * b.gradient_ned_per_s[(c, a)];
            }
            // ∂s/∂z = −∂s/∂h
            out.gradient_ned_per_s[(c, 2)] += -(sp[c] - sm[c]) * b.wind_ned_m_s[c];
        }
        out
    }
}

/// The seven gust series of Robinson & Reid for M3/M4 ("As the aircraft flies through this
/// field, the turbulence velocity components at its c.g. are determined and transformed
/// from F_E into F_B … three velocities and the four gradients of Eq. 7"), each multiplied
/// by the shared σ(t) of Eqs. 15–16.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SevenSeries {
    /// u_G, v_G, w_G: box wind at the c.g., body axes, m/s.
    pub wind_body_m_s: [f64; 3],
    /// p_G, rad/s.
    pub p_g_rad_s: f64,
    /// q_G, rad/s.
    pub q_g_rad_s: f64,
    /// r1_G, rad/s.
    pub r1_g_rad_s: f64,
    /// r2_G, rad/s.
    pub r2_g_rad_s: f64,
}

/// Samples a box field through the four-point model and applies σ(t).
///
/// **Frozen in the air** ([`BoxGusts::carried_by`]): with a mean wind given, the box is
/// carried by it (Taylor's hypothesis, as the paper's frozen field): each frame the box's
/// offset advances by the mean wind at the aircraft's height times the step, `o ← o + W̄(p) Δt`,
/// and the box is sampled at `p − o`. The aircraft then crosses the eddies at its
/// airspeed, as the time-domain models M1/M2 assume, instead of at its ground speed. The
/// offset integrates the mean wind along the flight (so a height-varying mean wind shears
/// the pattern only through the path flown: a documented approximation of a box that has
/// one advection velocity).
pub struct BoxGusts<F: WindField> {
    pub(super) field: F,
    pub(super) model: crate::coupling::FourPointModel,
    pub(super) modulator: crate::turbulence::PatchModulator,
    /// The mean wind that carries the box, and the box's offset in F_E, m.
    pub(super) carrier: Option<(Box<dyn WindField>, Vec3)>,
}

impl<F: WindField> BoxGusts<F> {
    /// `field` (a [`BoxField`], [`HeightScaledBox`] or either advected with the mean wind),
    /// the four-point `geometry`, and the σ(t) modulator for `kurtosis` (3 = none) with time
    /// constant `patch_time_constant_s`, streams `"box/sigma/*"` of `seed`.
    pub fn new(
        field: F,
        geometry: crate::coupling::FourPointGeometry,
        kurtosis: f64,
        patch_time_constant_s: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Self> {
        let modulator = crate::turbulence::PatchModulator::new(
            kurtosis,
            patch_time_constant_s,
            dt_s,
            crate::filters::Discretisation::Exact,
            seed,
            "box",
        )?;
        Ok(Self {
            field,
            model: crate::coupling::FourPointModel::new(geometry, crate::coupling::GustRateMethod::FourPoint),
            modulator,
            carrier: None,
        })
    }

    /// Carry the box with `mean_wind` (a mean-wind profile, sampled at the aircraft's
    /// c.g. each frame): the box is frozen in the air rather than in the ground (type docs).
    pub fn carried_by(mut self, mean_wind: Box<dyn WindField>) -> Self {
        self.carrier = Some((mean_wind, Vec3::zeros()));
        self
    }

    /// The box's offset in F_E carried by the mean wind so far, m (zero without a carrier).
    pub fn offset_ned_m(&self) -> Vec3 {
        self.carrier.as_ref().map_or(Vec3::zeros(), |(_, o)| *o)
    }

    /// Advance σ(t) (and the box's offset) by `dt_s` and return the seven series for the
    /// aircraft state `kin` at time `t_s`.
    pub fn step(&mut self, kin: &crate::coupling::AircraftKinematics, t_s: f64, dt_s: f64) -> SevenSeries {
        let m = self.modulator.step(dt_s);
        let mut at = *kin;
        if let Some((wind, offset)) = &mut self.carrier {
            if dt_s.is_finite() && dt_s > 0.0 {
                *offset += wind.sample(kin.position_ned_m, t_s).wind_ned_m_s * dt_s;
            }
            at.position_ned_m -= *offset;
        }
        let d = self.model.evaluate(&self.field, &at, t_s);
        let g = d.gust_rates;
        SevenSeries {
            wind_body_m_s: [d.wind_body_m_s.x * m, d.wind_body_m_s.y * m, d.wind_body_m_s.z * m],
            p_g_rad_s: g.p_g_rad_s * m,
            q_g_rad_s: g.q_g_rad_s * m,
            r1_g_rad_s: g.r1_g_rad_s * m,
            r2_g_rad_s: g.r2_g_rad_s * m,
        }
    }
}
