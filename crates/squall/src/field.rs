//! The `WindField` contract and its combinators.
//!
//! A wind field gives, at a point of F_E (NED, m) and a time (s), the wind `W` (NED, m/s),
//! its spatial gradient `∂W_i/∂x_j` (1/s; row = component, column = direction) and its
//! local time derivative `∂W/∂t` at the fixed point (m/s²). The gradient feeds the gust
//! rotation rates of Robinson & Reid (1990) Eq. 7; gradient and time derivative together
//! give the rate along the trajectory needed in Eq. 5,
//! `dW/dt = ∂W/∂t + (∇W) V_E` (see [`crate::coupling`]).
//!
//! Fields are immutable (`&self`), `Send + Sync` and infallible: every model checks its
//! parameters when it is built and returns documented values everywhere afterwards.
//! Combinators (sum, scale, translate, rotate about the vertical, advect) build composite
//! atmospheres without allocating per sample.

use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A 3-vector of f64 (positions in m, velocities in m/s, as documented at each use).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 matrix of f64 (DCMs, gradients in 1/s).
pub type Mat3 = nalgebra::Matrix3<f64>;

/// What a wind field returns at one point and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSample {
    /// Wind velocity `W` in F_E (NED), m/s.
    pub wind_ned_m_s: Vec3,
    /// Spatial gradient `∂W_i/∂x_j` in F_E, 1/s: `gradient_ned_per_s[(i, j)]`.
    pub gradient_ned_per_s: Mat3,
    /// Local time derivative `∂W/∂t` at the fixed point, NED, m/s². Zero for steady fields.
    pub time_rate_ned_m_s2: Vec3,
}

impl WindSample {
    /// No wind, no gradient.
    pub const ZERO: Self = Self {
        wind_ned_m_s: Vec3::new(0.0, 0.0, 0.0),
        gradient_ned_per_s: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        time_rate_ned_m_s2: Vec3::new(0.0, 0.0, 0.0),
    };

    /// A sample of a steady, spatially uniform wind.
    pub fn uniform(wind_ned_m_s: Vec3) -> Self {
        Self { wind_ned_m_s, ..Self::ZERO }
    }

    /// The rate of change of `W` seen by a point moving with velocity `v_ned_m_s`
    /// (NED, m/s): `∂W/∂t + (∇W) v` (m/s²).
    pub fn rate_along(&self, v_ned_m_s: &Vec3) -> Vec3 {
        self.time_rate_ned_m_s2 + self.gradient_ned_per_s * v_ned_m_s
    }

    /// The sample's first-order expansion: the wind at an offset `dp_ned_m` (NED, m) and a
    /// time `dt_s` (s) from where and when it was taken, `W + (∇W) dp + (∂W/∂t) dt` (m/s);
    /// `W` itself, bit for bit, at zero offset and time.
    #[inline]
    pub fn wind_near_ned_m_s(&self, dp_ned_m: &Vec3, dt_s: f64) -> Vec3 {
        if *dp_ned_m == Vec3::zeros() && dt_s == 0.0 {
            return self.wind_ned_m_s;
        }
        self.wind_ned_m_s + self.gradient_ned_per_s * dp_ned_m + self.time_rate_ned_m_s2 * dt_s
    }
}

impl std::ops::Add for WindSample {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            wind_ned_m_s: self.wind_ned_m_s + o.wind_ned_m_s,
            gradient_ned_per_s: self.gradient_ned_per_s + o.gradient_ned_per_s,
            time_rate_ned_m_s2: self.time_rate_ned_m_s2 + o.time_rate_ned_m_s2,
        }
    }
}

impl std::ops::Mul<f64> for WindSample {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self {
            wind_ned_m_s: self.wind_ned_m_s * k,
            gradient_ned_per_s: self.gradient_ned_per_s * k,
            time_rate_ned_m_s2: self.time_rate_ned_m_s2 * k,
        }
    }
}

/// A wind field over F_E and time.
///
/// Contract: `sample` is pure (same inputs, same output), never panics and never returns
/// NaN for finite inputs; it allocates nothing. `wind_ned_m_s` returns exactly (bit for
/// bit) `sample(p, t).wind_ned_m_s`.
pub trait WindField: Send + Sync {
    /// Wind, gradient and local time rate at `p_ned_m` (F_E, m) and time `t_s` (s).
    fn sample(&self, p_ned_m: Vec3, t_s: f64) -> WindSample;

    /// The wind alone at `p_ned_m` (F_E, m) and `t_s` (s), NED, m/s: the same bits as
    /// `sample(p_ned_m, t_s).wind_ned_m_s`. The four-point model's wing and tail points
    /// need no gradient; fields whose value costs less than their full sample (the
    /// downburst table, the combinators) override it.
    #[inline]
    fn wind_ned_m_s(&self, p_ned_m: Vec3, t_s: f64) -> Vec3 {
        self.sample(p_ned_m, t_s).wind_ned_m_s
    }
}

impl<F: WindField + ?Sized> WindField for &F {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        (**self).sample(p, t)
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        (**self).wind_ned_m_s(p, t)
    }
}
impl<F: WindField + ?Sized> WindField for Box<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        (**self).sample(p, t)
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        (**self).wind_ned_m_s(p, t)
    }
}
impl<F: WindField + ?Sized> WindField for Arc<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        (**self).sample(p, t)
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        (**self).wind_ned_m_s(p, t)
    }
}

/// No wind anywhere.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Calm;

impl WindField for Calm {
    fn sample(&self, _p: Vec3, _t: f64) -> WindSample {
        WindSample::ZERO
    }
}

/// A steady, spatially uniform wind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadyWind {
    /// Wind velocity in F_E (NED), m/s.
    pub wind_ned_m_s: [f64; 3],
}

impl SteadyWind {
    /// A steady wind of the given NED velocity, m/s.
    pub fn new(wind_ned_m_s: Vec3) -> Self {
        Self { wind_ned_m_s: wind_ned_m_s.into() }
    }

    /// A horizontal wind of `speed_m_s` blowing **from** `from_direction_rad` (meteorological
    /// convention: clockwise from north; a wind from the north has `W_x < 0`).
    pub fn from_direction(speed_m_s: f64, from_direction_rad: f64) -> Self {
        let (s, c) = from_direction_rad.sin_cos();
        Self::new(Vec3::new(-speed_m_s * c, -speed_m_s * s, 0.0))
    }
}

impl WindField for SteadyWind {
    fn sample(&self, _p: Vec3, _t: f64) -> WindSample {
        WindSample::uniform(Vec3::from(self.wind_ned_m_s))
    }
}

/// The sum of two fields (superposition): `W = W_a + W_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sum<A, B> {
    /// First term.
    pub a: A,
    /// Second term.
    pub b: B,
}

impl<A: WindField, B: WindField> WindField for Sum<A, B> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        self.a.sample(p, t) + self.b.sample(p, t)
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        self.a.wind_ned_m_s(p, t) + self.b.wind_ned_m_s(p, t)
    }
}

/// The sum of any number of fields, built once (the only allocation is at construction).
#[derive(Default)]
pub struct FieldSum {
    terms: Vec<Arc<dyn WindField>>,
}

impl FieldSum {
    /// An empty sum (calm air).
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a term.
    pub fn with(mut self, field: impl WindField + 'static) -> Self {
        self.terms.push(Arc::new(field));
        self
    }
    /// Add a boxed term.
    pub fn push(&mut self, field: Box<dyn WindField>) {
        self.terms.push(Arc::from(field));
    }
    /// Add a shared term (sampled through one indirection, not two).
    pub fn push_shared(&mut self, field: Arc<dyn WindField>) {
        self.terms.push(field);
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// True when the sum has no terms.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

impl WindField for FieldSum {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        match self.terms.split_first() {
            None => WindSample::ZERO,
            Some((first, rest)) => rest.iter().fold(first.sample(p, t), |acc, f| acc + f.sample(p, t)),
        }
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        match self.terms.split_first() {
            None => Vec3::zeros(),
            Some((first, rest)) => rest.iter().fold(first.wind_ned_m_s(p, t), |acc, f| acc + f.wind_ned_m_s(p, t)),
        }
    }
}

/// A field multiplied by a constant factor: `W' = k W` (e.g. intensity scaling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled<F> {
    /// The scaled field.
    pub field: F,
    /// Dimensionless factor `k`.
    pub factor: f64,
}

impl<F: WindField> WindField for Scaled<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        self.field.sample(p, t) * self.factor
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        self.field.wind_ned_m_s(p, t) * self.factor
    }
}

/// A field whose origin is moved to `offset_ned_m`: `W'(x, t) = W(x − offset, t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Translated<F> {
    /// The translated field.
    pub field: F,
    /// Where the field's origin now lies in F_E (NED), m.
    pub offset_ned_m: Vec3,
}

impl<F: WindField> WindField for Translated<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        self.field.sample(p - self.offset_ned_m, t)
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        self.field.wind_ned_m_s(p - self.offset_ned_m, t)
    }
}

/// A field rotated about the vertical (z_E, down) axis by `angle_rad`, positive from north
/// toward east: `W'(x) = R W(Rᵀ x)`, `∇W' = R ∇W Rᵀ`. Heights are unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotatedAboutVertical<F> {
    field: F,
    rot: Mat3,
}

impl<F> RotatedAboutVertical<F> {
    /// Rotate `field` by `angle_rad` about z_E.
    pub fn new(field: F, angle_rad: f64) -> Self {
        let (s, c) = angle_rad.sin_cos();
        Self { field, rot: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0) }
    }
}

impl<F: WindField> WindField for RotatedAboutVertical<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let r = &self.rot;
        let s = self.field.sample(r.transpose() * p, t);
        WindSample {
            wind_ned_m_s: r * s.wind_ned_m_s,
            gradient_ned_per_s: r * s.gradient_ned_per_s * r.transpose(),
            time_rate_ned_m_s2: r * s.time_rate_ned_m_s2,
        }
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        let r = &self.rot;
        r * self.field.wind_ned_m_s(r.transpose() * p, t)
    }
}

/// A frozen pattern carried with the air at a constant velocity (Taylor's hypothesis):
/// `W'(x, t) = W(x − c t, t)`, so `∂W'/∂t = ∂W/∂t − (∇W) c`.
///
/// This moves the *pattern* only; the mean wind `c` itself is not added (sum the field
/// with a [`SteadyWind`] or a mean-wind profile for that).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advected<F> {
    /// The advected field.
    pub field: F,
    /// Advection velocity `c` in F_E (NED), m/s.
    pub velocity_ned_m_s: Vec3,
}

impl<F: WindField> WindField for Advected<F> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let mut s = self.field.sample(p - self.velocity_ned_m_s * t, t);
        s.time_rate_ned_m_s2 -= s.gradient_ned_per_s * self.velocity_ned_m_s;
        s
    }
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        self.field.wind_ned_m_s(p - self.velocity_ned_m_s * t, t)
    }
}

/// Builder-style combinators on every wind field.
pub trait WindFieldExt: WindField + Sized {
    /// `self + other`.
    fn plus<B: WindField>(self, other: B) -> Sum<Self, B> {
        Sum { a: self, b: other }
    }
    /// `k · self`.
    fn scaled(self, factor: f64) -> Scaled<Self> {
        Scaled { field: self, factor }
    }
    /// Origin moved to `offset_ned_m` (m).
    fn translated(self, offset_ned_m: Vec3) -> Translated<Self> {
        Translated { field: self, offset_ned_m }
    }
    /// Rotated by `angle_rad` about the vertical, north toward east.
    fn rotated_about_vertical(self, angle_rad: f64) -> RotatedAboutVertical<Self> {
        RotatedAboutVertical::new(self, angle_rad)
    }
    /// Carried with velocity `velocity_ned_m_s` (m/s).
    fn advected(self, velocity_ned_m_s: Vec3) -> Advected<Self> {
        Advected { field: self, velocity_ned_m_s }
    }
}

impl<F: WindField + Sized> WindFieldExt for F {}

/// Central-difference gradient and time rate of a field, for tests and for checking
/// analytic gradients of user fields: returns a sample whose gradient and time rate are
/// numerical (step `h_m` in space, `h_s` in time).
pub fn central_difference(field: &(impl WindField + ?Sized), p: Vec3, t: f64, h_m: f64, h_s: f64) -> WindSample {
    let mut g = Mat3::zeros();
    for j in 0..3 {
        let mut dp = Vec3::zeros();
        dp[j] = h_m;
        let wp = field.sample(p + dp, t).wind_ned_m_s;
        let wm = field.sample(p - dp, t).wind_ned_m_s;
        g.set_column(j, &((wp - wm) / (2.0 * h_m)));
    }
    let rate = (field.sample(p, t + h_s).wind_ned_m_s - field.sample(p, t - h_s).wind_ned_m_s) / (2.0 * h_s);
    WindSample { wind_ned_m_s: field.sample(p, t).wind_ned_m_s, gradient_ned_per_s: g, time_rate_ned_m_s2: rate }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::test_field::TestField;
    use proptest::prelude::*;

    fn assert_consistent(f: &impl WindField, p: Vec3, t: f64) {
        let a = f.sample(p, t);
        assert_same_bits(f.wind_ned_m_s(p, t), a.wind_ned_m_s);
        let n = central_difference(f, p, t, 1e-3, 1e-4);
        let scale = 1.0 + a.gradient_ned_per_s.abs().max();
        assert!(
            (a.gradient_ned_per_s - n.gradient_ned_per_s).abs().max() < 1e-7 * scale,
            "gradient mismatch at {p:?}: {} vs {}",
            a.gradient_ned_per_s,
            n.gradient_ned_per_s
        );
        assert!(
            (a.time_rate_ned_m_s2 - n.time_rate_ned_m_s2).abs().max() < 1e-6 * (1.0 + a.time_rate_ned_m_s2.abs().max())
        );
    }

    /// `wind_ned_m_s` is the sample's wind, bit for bit (the sign of a zero included).
    pub(crate) fn assert_same_bits(a: Vec3, b: Vec3) {
        assert!(a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits()), "wind {a:?} vs the sample's {b:?}");
    }

    #[test]
    fn test_field_gradient_is_exact() {
        assert_consistent(&TestField, Vec3::new(120.0, -40.0, -300.0), 3.0);
    }

    proptest! {
        #[test]
        fn combinator_gradients_match_central_differences(
            x in -2000.0..2000.0f64, y in -2000.0..2000.0f64, z in -1500.0..0.0f64,
            t in 0.0..100.0f64, ang in -3.2..3.2f64, k in -3.0..3.0f64,
            cx in -20.0..20.0f64, cy in -20.0..20.0f64, ox in -500.0..500.0f64,
        ) {
            let p = Vec3::new(x, y, z);
            let c = Vec3::new(cx, cy, 0.5);
            assert_consistent(&TestField.scaled(k), p, t);
            assert_consistent(&TestField.translated(Vec3::new(ox, -ox, 10.0)), p, t);
            assert_consistent(&TestField.rotated_about_vertical(ang), p, t);
            assert_consistent(&TestField.advected(c), p, t);
            assert_consistent(&TestField.advected(c).rotated_about_vertical(ang).plus(SteadyWind::new(c)), p, t);
            let sum = FieldSum::new().with(TestField).with(TestField.rotated_about_vertical(ang));
            assert_consistent(&sum, p, t);
        }
    }

    #[test]
    fn rotation_maps_directions() {
        // A steady northerly-blowing (W_x > 0) wind rotated by 90° blows east.
        let f = SteadyWind::new(Vec3::new(10.0, 0.0, 0.0)).rotated_about_vertical(std::f64::consts::FRAC_PI_2);
        let w = f.sample(Vec3::zeros(), 0.0).wind_ned_m_s;
        assert!((w - Vec3::new(0.0, 10.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn advection_carries_the_pattern() {
        let c = Vec3::new(7.0, -3.0, 0.0);
        let f = TestField.advected(c);
        let p = Vec3::new(10.0, 20.0, -100.0);
        // Pattern at p at t=0 is found at p + c t at time t (TestField's own time
        // dependence aside, compare against the underlying field at the same t).
        let t = 4.0;
        assert_eq!(f.sample(p + c * t, t).wind_ned_m_s, TestField.sample(p, t).wind_ned_m_s);
    }

    #[test]
    fn from_direction_convention() {
        let w = SteadyWind::from_direction(8.0, 0.0).sample(Vec3::zeros(), 0.0).wind_ned_m_s;
        assert!((w - Vec3::new(-8.0, 0.0, 0.0)).norm() < 1e-12, "a wind from the north blows south");
    }

    #[test]
    fn fields_are_send_sync() {
        fn check<T: Send + Sync>() {}
        check::<FieldSum>();
        check::<Advected<SteadyWind>>();
        check::<Box<dyn WindField>>();
    }
}
