//! Turbulence inside downbursts (Robinson & Reid's "future work"): the gusts of a frame
//! source scaled by the intensity that the cells' own shear produces where the aircraft is.
//!
//! **Law.** In a shear flow where turbulence production balances dissipation (the
//! equilibrium of the standard k–ε model: Launder & Spalding 1974; Pope, *Turbulent Flows*,
//! 2000, §10.4), the turbulent kinetic energy is `k = ℓ² S² / √C_μ` with `C_μ = 0.09`, ℓ the
//! mixing length and `S = √(2 S_ij S_ij)` the mean strain rate, `S_ij = (∂U_i/∂x_j +
//! ∂U_j/∂x_i)/2`. For isotropic turbulence `σ² = 2k/3`, so
//! `σ_S = c_σ ℓ S`, `c_σ = √(2/3) C_μ^(−1/4) = 1.491`.
//! The mixing length is Blackadar's (1962), `1/ℓ = 1/(κ h) + 1/λ`, κ = 0.4, λ the
//! asymptotic length (`downburst_mixing_length_m`, default 30 m), so it grows as κh near
//! the ground and saturates aloft.
//!
//! **Use.** Each component's intensity becomes `σ_c' = √(σ_c(h)² + σ_S²)` (the ambient
//! turbulence and the cell's add in variance), applied as the slowly varying modulation of
//! Eq. 15, `w(t) = σ(t) z(t)`: the source's unit-shape gusts scaled by `σ_c'/σ_c` (p_G and
//! q_G with w's factor, r1_G with u's, r2_G with v's). The length scales stay the
//! ambient ones. S is taken from the downburst cells alone (not the mean wind, whose
//! surface shear the ambient intensities already describe).

use super::{FrameGustSource, FrameGusts, FrameInput};
use crate::error::{Error, Result, require_within};
use crate::field::WindField;
use crate::profile::TurbulenceProfile;
use crate::turbulence::Intensity;
use std::sync::Arc;

/// c_σ = √(2/3) C_μ^(−1/4) with C_μ = 0.09.
pub const SHEAR_SIGMA_COEFFICIENT: f64 = 1.490_711_984_999_859_8;
/// von Kármán's constant in Blackadar's mixing length.
pub const KARMAN_CONSTANT: f64 = 0.4;

/// A frame source whose gusts are scaled by the shear-produced intensity of a field (the
/// module docs give the law).
pub struct ShearProducedGusts {
    inner: Box<dyn FrameGustSource>,
    cells: Arc<dyn WindField>,
    ambient: Intensity,
    mixing_length_m: f64,
}

impl ShearProducedGusts {
    /// Scale `inner` (built for the ambient intensities `ambient`) by the turbulence the
    /// shear of `cells` produces, with Blackadar's asymptotic mixing length
    /// `mixing_length_m` (m, within [1, 1000]).
    pub fn new(
        inner: Box<dyn FrameGustSource>,
        cells: Arc<dyn WindField>,
        ambient: Intensity,
        mixing_length_m: f64,
    ) -> Result<Self> {
        require_within("downburst_mixing_length_m", mixing_length_m, 1.0, 1000.0, "within [1, 1000] m")
            .map_err(|e| Error::Invalid(format!("atmosphere.turbulence.{e}")))?;
        Ok(Self { inner, cells, ambient, mixing_length_m })
    }

    /// The shear-produced σ_S at F_E point `p_ned_m` and time `t_s`, m/s.
    pub fn shear_sigma_m_s(&self, p_ned_m: crate::field::Vec3, t_s: f64) -> f64 {
        let h = (-p_ned_m.z).max(0.0);
        let g = self.cells.sample(p_ned_m, t_s).gradient_ned_per_s;
        let s = 0.5 * (g + g.transpose());
        let strain = (2.0 * s.iter().map(|x| x * x).sum::<f64>()).sqrt();
        let ell = if h > 0.0 { 1.0 / (1.0 / (KARMAN_CONSTANT * h) + 1.0 / self.mixing_length_m) } else { 0.0 };
        SHEAR_SIGMA_COEFFICIENT * ell * strain
    }

    /// The factors σ_c'/σ_c for u, v, w at the aircraft.
    pub fn factors(&self, input: &FrameInput<'_>) -> [f64; 3] {
        let sig = self.shear_sigma_m_s(input.kinematics.position_ned_m, input.t_s);
        let amb = self.ambient.at_height(input.height_m.max(0.0)).sigmas_m_s();
        let f = |a: f64| if a > 0.0 { (a * a + sig * sig).sqrt() / a } else { 1.0 };
        [f(amb[0]), f(amb[1]), f(amb[2])]
    }
}

impl FrameGustSource for ShearProducedGusts {
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts {
        let g = self.inner.step(input);
        let [fu, fv, fw] = self.factors(input);
        let mut out = g;
        out.wind_body_m_s.x *= fu;
        out.wind_body_m_s.y *= fv;
        out.wind_body_m_s.z *= fw;
        out.rates.p_g_rad_s *= fw;
        out.rates.q_g_rad_s *= fw;
        out.rates.r1_g_rad_s *= fu;
        out.rates.r2_g_rad_s *= fv;
        out
    }

    fn error(&self) -> Option<&Error> {
        self.inner.error()
    }

    fn dropped_gusts(&self) -> u64 {
        self.inner.dropped_gusts()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_coefficient_is_the_k_epsilon_equilibrium() {
        let c_mu: f64 = 0.09;
        assert!((SHEAR_SIGMA_COEFFICIENT - (2.0f64 / 3.0).sqrt() / c_mu.powf(0.25)).abs() < 1e-15);
    }
}
