//! Forward-mode automatic differentiation with two partial derivatives.
//!
//! Axisymmetric wind models (ring vortices, Oseguera–Bowles, Vicroy) are written once,
//! generic over [`Real`]; evaluated with `f64` they give the field, with [`Dual2`] seeded
//! on (r, z) they give the field and its exact partial derivatives ∂/∂r and ∂/∂z — the
//! analytic gradient, without a second hand-derived formula to keep in step with the first.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number that the generic models can be evaluated with: `f64` or [`Dual2`].
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (zero derivatives).
    fn cst(v: f64) -> Self;
    /// The value part.
    fn value(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// `e^x − 1`, accurate for small x.
    fn exp_m1(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// `self^p` for a constant p (self > 0).
    fn powf(self, p: f64) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// `f(self)` from the value `f = f(x)` and the derivative `df = f'(x)` computed by
    /// the caller in `f64` (the chain rule: the partials become `df · ∂x`), for functions
    /// whose derivative has a closed form cheaper than differentiating their algorithm.
    fn chain(self, f: f64, df: f64) -> Self;
}

impl Real for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        f64::exp_m1(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn chain(self, f: f64, _df: f64) -> Self {
        f
    }
}

/// A value with two partial derivatives: `v + d[0] ε₀ + d[1] ε₁`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual2 {
    /// Value.
    pub v: f64,
    /// Partial derivatives with respect to the two seeded variables.
    pub d: [f64; 2],
}

impl Dual2 {
    /// The first independent variable (∂/∂x₀ = 1).
    pub fn var0(v: f64) -> Self {
        Self { v, d: [1.0, 0.0] }
    }
    /// The second independent variable (∂/∂x₁ = 1).
    pub fn var1(v: f64) -> Self {
        Self { v, d: [0.0, 1.0] }
    }
}

impl Add for Dual2 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { v: self.v + o.v, d: [self.d[0] + o.d[0], self.d[1] + o.d[1]] }
    }
}
impl Sub for Dual2 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self { v: self.v - o.v, d: [self.d[0] - o.d[0], self.d[1] - o.d[1]] }
    }
}
impl Mul for Dual2 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self { v: self.v * o.v, d: [self.d[0] * o.v + self.v * o.d[0], self.d[1] * o.v + self.v * o.d[1]] }
    }
}
impl Div for Dual2 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        Self { v: q, d: [(self.d[0] - q * o.d[0]) * inv, (self.d[1] - q * o.d[1]) * inv] }
    }
}
impl Neg for Dual2 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self { v: -self.v, d: [-self.d[0], -self.d[1]] }
    }
}
impl Add<f64> for Dual2 {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self { v: self.v + o, d: self.d }
    }
}
impl Sub<f64> for Dual2 {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Self { v: self.v - o, d: self.d }
    }
}
impl Mul<f64> for Dual2 {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Self { v: self.v * o, d: [self.d[0] * o, self.d[1] * o] }
    }
}
impl Div<f64> for Dual2 {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        let inv = 1.0 / o;
        Self { v: self.v * inv, d: [self.d[0] * inv, self.d[1] * inv] }
    }
}

impl Real for Dual2 {
    #[inline]
    fn cst(v: f64) -> Self {
        Self { v, d: [0.0, 0.0] }
    }
    #[inline]
    fn value(self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        // d√x = dx/(2√x); at x = 0 the derivative is taken as 0 (never used there).
        let ds = if s > 0.0 { 0.5 / s } else { 0.0 };
        self.chain(s, ds)
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.chain(e, e)
    }
    #[inline]
    fn exp_m1(self) -> Self {
        // (eˣ − 1)' = eˣ = (eˣ − 1) + 1: one transcendental call
        let em1 = self.v.exp_m1();
        self.chain(em1, em1 + 1.0)
    }
    #[inline]
    fn ln(self) -> Self {
        self.chain(self.v.ln(), 1.0 / self.v)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let y = self.v.powf(p);
        self.chain(y, if self.v != 0.0 { p * y / self.v } else { 0.0 })
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.chain(s, c)
    }
    #[inline]
    fn chain(self, f: f64, df: f64) -> Self {
        Self { v: f, d: [df * self.d[0], df * self.d[1]] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Real>(x: T, y: T) -> T {
        (x * y + x.sqrt()).exp() / (y * y + 1.0) - x.ln() * y.powf(1.5) + (x * 2.0).sin()
    }

    #[test]
    fn duals_match_central_differences() {
        let (x, y) = (1.3, 0.7);
        let d = f(Dual2::var0(x), Dual2::var1(y));
        assert!((d.v - f(x, y)).abs() < 1e-15);
        let h = 1e-6;
        let dx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let dy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        assert!((d.d[0] - dx).abs() < 1e-8, "{} vs {dx}", d.d[0]);
        assert!((d.d[1] - dy).abs() < 1e-8, "{} vs {dy}", d.d[1]);
    }
}
