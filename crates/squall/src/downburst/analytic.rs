//! Analytic axisymmetric microbursts for comparison with the ring vortices.
//!
//! * **Oseguera & Bowles**, "A simple, analytic 3-dimensional downburst model based on
//!   boundary layer stagnation flow", NASA TM-100632 (1988): stagnation-point flow fitted to
//!   TASS, satisfying continuity. Formulas as restated in docs/models.md §3.2 (recalled, then
//!   verified for continuity and shape): with `ζ = z/z_m`, `c1 = −0.15`,
//!   `c2 = −3.2175`,
//!   `u = (λR²/(2r))[1 − e^{−(r/R)²}][e^{c1ζ} − e^{c2ζ}]`,
//!   `w = −λ e^{−(r/R)²}[(z_m/c1)(e^{c1ζ} − 1) − (z_m/c2)(e^{c2ζ} − 1)]`.
//! * **Vicroy**, "A simple, analytical, axisymmetric microburst model for downdraft
//!   estimation", NASA TM-104053 (1991), with `c1 = −0.22`, `c2 = −2.75`, α = 2:
//!   `u = (λr/2)[e^{c1ζ} − e^{c2ζ}] e^{[2 − (r/r_p)^{2α}]/(2α)}`,
//!   `w = −λ[(z_m/c1)(e^{c1ζ} − 1) − (z_m/c2)(e^{c2ζ} − 1)][1 − ½(r/r_p)^{2α}] e^{[2 − (r/r_p)^{2α}]/(2α)}`,
//!   `λ = 2u_m/(r_p (e^{c1} − e^{c2}) e^{1/(2α)})` so that `u(r_p, z_m) = u_m`.
//!
//! u is radial outflow, w is up (negative = downdraft); both are [`WindField`]s in F_E with
//! the analytic gradient (dual numbers), centred on the ground point `centre_ned_m`.

use super::ring::axisymmetric_local;
use crate::autodiff::Real;
use crate::error::{Result, require_positive, require_within};
use crate::field::{Mat3, Vec3, WindField, WindSample};

/// `[(z_m/c1)(e^{c1ζ} − 1) − (z_m/c2)(e^{c2ζ} − 1)]` and `[e^{c1ζ} − e^{c2ζ}]`.
#[inline]
fn vertical<T: Real>(z: T, zm: f64, c1: f64, c2: f64) -> (T, T) {
    let a = (z * (c1 / zm)).exp_m1();
    let b = (z * (c2 / zm)).exp_m1();
    (a * (zm / c1) - b * (zm / c2), a - b)
}

fn sample_axisymmetric(
    centre: [f64; 2],
    p: Vec3,
    length: f64,
    f: impl Fn(crate::autodiff::Dual2, crate::autodiff::Dual2) -> (crate::autodiff::Dual2, crate::autodiff::Dual2),
) -> WindSample {
    // local (x, y, z up) = D (p − c), D = diag(1, 1, −1)
    let local = Vec3::new(p.x - centre[0], p.y - centre[1], (-p.z).max(0.0));
    let (v, g) = axisymmetric_local(local, length, f);
    let d = Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    let below = p.z > 0.0;
    WindSample {
        wind_ned_m_s: if below { Vec3::zeros() } else { d * v },
        gradient_ned_per_s: if below { Mat3::zeros() } else { d * g * d },
        time_rate_ned_m_s2: Vec3::zeros(),
    }
}

/// The Oseguera–Bowles microburst.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OsegueraBowles {
    /// Characteristic radius R of the downdraft, m.
    pub radius_m: f64,
    /// Height of the maximum outflow z_m, m.
    pub outflow_height_m: f64,
    /// Scaling λ, 1/s.
    pub lambda_per_s: f64,
    /// Ground point under the centre (x, y), NED m.
    pub centre_ned_m: [f64; 2],
}

impl OsegueraBowles {
    /// `c1`, `c2` of TM-100632.
    pub const C1: f64 = -0.15;
    /// See [`OsegueraBowles::C1`].
    pub const C2: f64 = -3.2175;

    /// `u_max/(λR)`: the product of the radial maximum of `(R/2r)(1 − e^{−r²/R²})` (at
    /// `r²/R² = x`, the root of `e^x = 1 + 2x`) and the vertical maximum of
    /// `e^{c1ζ} − e^{c2ζ}` (at `ζ = ln(c2/c1)/(c1 − c2)`).
    pub fn peak_factor() -> f64 {
        let x = Self::radial_peak_x();
        let radial = (1.0 - (-x).exp()) / (2.0 * x.sqrt());
        let zeta = Self::peak_zeta();
        radial * ((Self::C1 * zeta).exp() - (Self::C2 * zeta).exp())
    }
    /// `x = (r/R)²` at the radial maximum of the outflow: root of `e^x = 1 + 2x`.
    pub fn radial_peak_x() -> f64 {
        let mut x = 1.25;
        for _ in 0..50 {
            x -= (x.exp() - 1.0 - 2.0 * x) / (x.exp() - 2.0);
        }
        x
    }
    /// `z/z_m` at the vertical maximum of the outflow.
    pub fn peak_zeta() -> f64 {
        (Self::C2 / Self::C1).ln() / (Self::C1 - Self::C2)
    }

    /// A microburst of radius `radius_m`, maximum outflow `max_outflow_m_s` at height
    /// `outflow_height_m` (λ from [`OsegueraBowles::peak_factor`]).
    pub fn new(radius_m: f64, outflow_height_m: f64, max_outflow_m_s: f64, centre_ned_m: [f64; 2]) -> Result<Self> {
        require_positive("radius_m", radius_m, "finite and > 0 m")?;
        require_positive("outflow_height_m", outflow_height_m, "finite and > 0 m")?;
        require_within("max_outflow_m_s", max_outflow_m_s, -200.0, 200.0, "finite, within ±200 m/s")?;
        require_within("centre x_m", centre_ned_m[0], -1e8, 1e8, "finite (m)")?;
        require_within("centre y_m", centre_ned_m[1], -1e8, 1e8, "finite (m)")?;
        let lambda = max_outflow_m_s / (Self::peak_factor() * radius_m);
        Ok(Self { radius_m, outflow_height_m, lambda_per_s: lambda, centre_ned_m })
    }

    /// `(u, w)` (outflow, up) at radius r and height z (generic for the gradient).
    pub fn velocity<T: Real>(&self, r: T, z: T) -> (T, T) {
        let rr = self.radius_m;
        let (vint, vdiff) = vertical(z, self.outflow_height_m, Self::C1, Self::C2);
        let x = r * r / (rr * rr);
        // (R²/(2r))(1 − e^{−x}) → r/2 as r → 0 (−expm1 keeps it accurate)
        let radial = if r.value() < 1e-9 * rr { r * 0.5 } else { -(-x).exp_m1() * (rr * rr * 0.5) / r };
        let u = radial * vdiff * self.lambda_per_s;
        let w = -(-x).exp() * vint * self.lambda_per_s;
        (u, w)
    }
}

impl WindField for OsegueraBowles {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        sample_axisymmetric(self.centre_ned_m, p, self.radius_m, |r, z| self.velocity(r, z))
    }
}

/// The Vicroy microburst (α = 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vicroy {
    /// Radius of the peak outflow r_p, m.
    pub peak_radius_m: f64,
    /// Height of the peak outflow z_m, m.
    pub outflow_height_m: f64,
    /// Scaling λ, 1/s.
    pub lambda_per_s: f64,
    /// Ground point under the centre (x, y), NED m.
    pub centre_ned_m: [f64; 2],
}

impl Vicroy {
    /// `c1` of TM-104053.
    pub const C1: f64 = -0.22;
    /// `c2` of TM-104053.
    pub const C2: f64 = -2.75;
    /// Shape exponent α.
    pub const ALPHA: f64 = 2.0;

    /// A microburst with outflow `max_outflow_m_s` at `(r_p, z_m)`.
    pub fn new(
        peak_radius_m: f64,
        outflow_height_m: f64,
        max_outflow_m_s: f64,
        centre_ned_m: [f64; 2],
    ) -> Result<Self> {
        require_positive("peak_radius_m", peak_radius_m, "finite and > 0 m")?;
        require_positive("outflow_height_m", outflow_height_m, "finite and > 0 m")?;
        require_within("max_outflow_m_s", max_outflow_m_s, -200.0, 200.0, "finite, within ±200 m/s")?;
        require_within("centre x_m", centre_ned_m[0], -1e8, 1e8, "finite (m)")?;
        require_within("centre y_m", centre_ned_m[1], -1e8, 1e8, "finite (m)")?;
        let a = Self::ALPHA;
        let lambda =
            2.0 * max_outflow_m_s / (peak_radius_m * (Self::C1.exp() - Self::C2.exp()) * (1.0 / (2.0 * a)).exp());
        Ok(Self { peak_radius_m, outflow_height_m, lambda_per_s: lambda, centre_ned_m })
    }

    /// `(u, w)` (outflow, up) at radius r and height z (generic for the gradient).
    pub fn velocity<T: Real>(&self, r: T, z: T) -> (T, T) {
        let a = Self::ALPHA;
        let (vint, vdiff) = vertical(z, self.outflow_height_m, Self::C1, Self::C2);
        let s = (r / self.peak_radius_m).powf(2.0 * a);
        let e = ((s * -1.0 + 2.0) / (2.0 * a)).exp();
        let u = r * 0.5 * vdiff * e * self.lambda_per_s;
        let w = -(vint * (T::cst(1.0) - s * 0.5) * e) * self.lambda_per_s;
        (u, w)
    }
}

impl WindField for Vicroy {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        sample_axisymmetric(self.centre_ned_m, p, self.peak_radius_m, |r, z| self.velocity(r, z))
    }
}
