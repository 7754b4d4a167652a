//! ESDU 85020's intensities and length scales (the formulas in the docs of [`Esdu85020`];
//! docs/models.md §2.5).

use super::{EARTH_RATE_RAD_S, TurbulenceProfile, TurbulenceScales, VON_KARMAN_CONSTANT};
use crate::error::{Error, Result, require_within};
use serde::{Deserialize, Serialize};

/// ESDU 85020: neutral atmospheric boundary layer over uniform terrain (strong winds).
///
/// Built from a reference mean wind `U_ref` at `z_ref`, the surface roughness length z0
/// and the latitude φ. With `f = 2Ω sin φ`:
/// `u* = (κ U_ref − 34.5 f z_ref)/ln(z_ref/z0)`, boundary-layer depth `h = u*/(6f)`,
/// `U(z) = (u*/κ)[ln(z/z0) + 34.5 f z/u*]`, `η = 1 − 6fz/u*`,
/// `σ_u/u* = 7.5η(0.538 + 0.09 ln(z/z0))^(η¹⁶)/(1 + 0.156 ln(u*/(f z0)))` (eq. 4.2),
/// `σ_v/σ_u = 1 − 0.22 cos⁴(πz/2h)`, `σ_w/σ_u = 1 − 0.45 cos⁴(πz/2h)` (4.4, 4.5),
/// `ˣL_u = A^(3/2)(σ_u/u*)³ z/(2.5 K_z^(3/2)(1 − z/h)²(1 + 5.75z/h))` (A2.14) with
/// `A = 0.115[1 + 0.315(1 − z/h)⁶]^(2/3)`, `K_z = 0.19 − (0.19 − K0)exp(−B(z/h)^N)`,
/// `K0 = 0.39/Ro^0.11`, `B = 24 Ro^0.155`, `N = 1.24 Ro^0.008`, `Ro = u*/(f z0)`;
/// `ˣL_v = ½ ˣL_u (σ_v/σ_u)³`, `ˣL_w = ½ ˣL_u (σ_w/σ_u)³` (7.1, 7.2).
///
/// **Range**: heights are clamped to `[z_min, 0.95 h]` with `z_min = max(1 m, 10 z0)`;
/// [`Esdu85020::valid_heights_m`] returns it. (Above the boundary layer σ falls to zero;
/// use MIL-F-8785C's high-altitude model there.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "Parameters")]
pub struct Esdu85020 {
    roughness_length_m: f64,
    reference_speed_m_s: f64,
    reference_height_m: f64,
    latitude_rad: f64,
    coriolis_per_s: f64,
    friction_velocity_m_s: f64,
    depth_m: f64,
    /// The height-independent terms, formed once (`at_height` runs every frame).
    #[serde(skip)]
    constants: Constants,
}

/// The terms of ESDU 85020 that depend on the parameters only, with `Ro = u*/(f z0)`: the
/// denominator `1 + 0.156 ln Ro` of eq. 4.2, and `K0 = 0.39/Ro^0.11`, `B = 24 Ro^0.155`,
/// `N = 1.24 Ro^0.008` of eq. A2.14 — the same expressions (and bits) the formulas had
/// per call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Constants {
    sigma_denominator: f64,
    k0: f64,
    b: f64,
    n: f64,
}

/// `0.115^(3/2)`: eq. A2.14's `A^(3/2)` is `0.115^(3/2) [1 + 0.315(1 − z/h)⁶]` exactly (the
/// powers 2/3 and 3/2 cancel), so `at_height` forms neither.
const A_SCALE_POW_1_5: f64 = 0.038_998_397_402_970_29;

impl Constants {
    fn new(friction_velocity_m_s: f64, coriolis_per_s: f64, roughness_length_m: f64) -> Self {
        let (us, f, z0) = (friction_velocity_m_s, coriolis_per_s, roughness_length_m);
        let ro = us / (f * z0);
        Self {
            sigma_denominator: 1.0 + 0.156 * (us / (f * z0)).ln(),
            k0: 0.39 / ro.powf(0.11),
            b: 24.0 * ro.powf(0.155),
            n: 1.24 * ro.powf(0.008),
        }
    }
}

/// The serialised fields of [`Esdu85020`] (its derived terms are formed on reading).
#[derive(Deserialize)]
struct Parameters {
    roughness_length_m: f64,
    reference_speed_m_s: f64,
    reference_height_m: f64,
    latitude_rad: f64,
    coriolis_per_s: f64,
    friction_velocity_m_s: f64,
    depth_m: f64,
}

impl From<Parameters> for Esdu85020 {
    fn from(p: Parameters) -> Self {
        Self {
            constants: Constants::new(p.friction_velocity_m_s, p.coriolis_per_s, p.roughness_length_m),
            roughness_length_m: p.roughness_length_m,
            reference_speed_m_s: p.reference_speed_m_s,
            reference_height_m: p.reference_height_m,
            latitude_rad: p.latitude_rad,
            coriolis_per_s: p.coriolis_per_s,
            friction_velocity_m_s: p.friction_velocity_m_s,
            depth_m: p.depth_m,
        }
    }
}

impl Esdu85020 {
    /// Build the profile. `roughness_length_m` in (0, 2] m, `reference_speed_m_s` in
    /// (0, 100] m/s at `reference_height_m` in [1, 300] m (the usual 10 m),
    /// `latitude_rad` with |φ| in [5°, 90°] (the model is not defined near the equator).
    pub fn new(
        roughness_length_m: f64,
        reference_speed_m_s: f64,
        reference_height_m: f64,
        latitude_rad: f64,
    ) -> Result<Self> {
        require_within("roughness_length_m", roughness_length_m, 1e-5, 2.0, "finite, within [1e-5, 2] m")?;
        require_within("reference_speed_m_s", reference_speed_m_s, 1e-3, 100.0, "finite, within [0.001, 100] m/s")?;
        require_within("reference_height_m", reference_height_m, 1.0, 300.0, "finite, within [1, 300] m")?;
        if !(reference_height_m > 10.0 * roughness_length_m) {
            return Err(Error::Invalid(format!(
                "reference_height_m ({reference_height_m} m) must exceed 10 × roughness_length_m ({roughness_length_m} m)"
            )));
        }
        let lat = latitude_rad.abs();
        require_within(
            "latitude_rad",
            lat,
            5f64.to_radians(),
            std::f64::consts::FRAC_PI_2,
            "|φ| within [5°, 90°] (in rad)",
        )?;
        let f = 2.0 * EARTH_RATE_RAD_S * lat.sin();
        let u_star = (VON_KARMAN_CONSTANT * reference_speed_m_s - 34.5 * f * reference_height_m)
            / (reference_height_m / roughness_length_m).ln();
        if !(u_star > 0.0) {
            return Err(Error::Invalid(
                "ESDU 85020: the reference wind is too weak for these parameters (u* ≤ 0)".into(),
            ));
        }
        let depth = u_star / (6.0 * f);
        Ok(Self {
            roughness_length_m,
            reference_speed_m_s,
            reference_height_m,
            latitude_rad,
            coriolis_per_s: f,
            friction_velocity_m_s: u_star,
            depth_m: depth,
            constants: Constants::new(u_star, f, roughness_length_m),
        })
    }

    /// Coriolis parameter `f = 2Ω sin|φ|`, 1/s.
    pub fn coriolis_per_s(&self) -> f64 {
        self.coriolis_per_s
    }
    /// Friction velocity u*, m/s.
    pub fn friction_velocity_m_s(&self) -> f64 {
        self.friction_velocity_m_s
    }
    /// Boundary-layer depth `h = u*/(6f)`, m.
    pub fn depth_m(&self) -> f64 {
        self.depth_m
    }
    /// Heights over which the formulas are evaluated, `[max(1 m, 10 z0), 0.95 h]`, m.
    pub fn valid_heights_m(&self) -> (f64, f64) {
        ((10.0 * self.roughness_length_m).max(1.0), 0.95 * self.depth_m)
    }
    fn clamp(&self, h_m: f64) -> f64 {
        let (lo, hi) = self.valid_heights_m();
        if h_m.is_nan() { lo } else { h_m.clamp(lo, hi) }
    }

    /// Mean wind speed `U(z)` (m/s), z clamped to the valid range.
    pub fn mean_speed_m_s(&self, h_m: f64) -> f64 {
        let z = self.clamp(h_m);
        let us = self.friction_velocity_m_s;
        us / VON_KARMAN_CONSTANT * ((z / self.roughness_length_m).ln() + 34.5 * self.coriolis_per_s * z / us)
    }

    /// `dU/dz` (1/s); zero outside the valid range (where U is held constant).
    pub fn mean_speed_derivative_per_s(&self, h_m: f64) -> f64 {
        let (lo, hi) = self.valid_heights_m();
        if !(h_m > lo && h_m < hi) {
            return 0.0;
        }
        let us = self.friction_velocity_m_s;
        us / VON_KARMAN_CONSTANT * (1.0 / h_m + 34.5 * self.coriolis_per_s / us)
    }
}

impl Esdu85020 {
    /// σ_u, σ_v, σ_w at the clamped height `z` (eqs. 4.2, 4.4, 4.5), m/s.
    #[inline]
    fn sigmas(&self, z: f64) -> [f64; 3] {
        let (z0, us, f, h) = (self.roughness_length_m, self.friction_velocity_m_s, self.coriolis_per_s, self.depth_m);
        let eta = 1.0 - 6.0 * f * z / us;
        // ESDU 85020 eq. 4.2
        let su = us * 7.5 * eta * (0.538 + 0.09 * (z / z0).ln()).powf(eta.powi(16)) / self.constants.sigma_denominator;
        // eqs. 4.4, 4.5
        let c4 = (std::f64::consts::PI * z / (2.0 * h)).cos().powi(4);
        [su, su * (1.0 - 0.22 * c4), su * (1.0 - 0.45 * c4)]
    }
}

impl TurbulenceProfile for Esdu85020 {
    fn at_height(&self, h_m: f64) -> TurbulenceScales {
        let z = self.clamp(h_m);
        let (us, h) = (self.friction_velocity_m_s, self.depth_m);
        let [su, sv, sw] = self.sigmas(z);
        // eq. A2.14
        let Constants { k0, b, n, .. } = self.constants;
        let zh = z / h;
        // A^(3/2) with A = 0.115[1 + 0.315(1 − z/h)⁶]^(2/3), and K_z^(3/2) = K_z √K_z
        let a_pow_1_5 = A_SCALE_POW_1_5 * (1.0 + 0.315 * (1.0 - zh).powi(6));
        let kz = 0.19 - (0.19 - k0) * (-b * zh.powf(n)).exp();
        let kz_pow_1_5 = kz * kz.sqrt();
        let lu = a_pow_1_5 * (su / us).powi(3) * z / (2.5 * kz_pow_1_5 * (1.0 - zh).powi(2) * (1.0 + 5.75 * zh));
        // eqs. 7.1, 7.2
        let lv = 0.5 * lu * (sv / su).powi(3);
        let lw = 0.5 * lu * (sw / su).powi(3);
        TurbulenceScales {
            sigma_u_m_s: su,
            sigma_v_m_s: sv,
            sigma_w_m_s: sw,
            length_u_m: lu,
            length_v_m: lv,
            length_w_m: lw,
        }
    }

    fn sigmas_at_height(&self, h_m: f64) -> [f64; 3] {
        self.sigmas(self.clamp(h_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The σ-only path is `at_height`'s σ bit for bit, and a profile read back from its
    /// serialised form (the derived terms formed on reading) gives the same scales.
    #[test]
    fn sigmas_alone_and_a_round_trip_give_the_same_bits() {
        let e = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).unwrap();
        let back: Esdu85020 = toml::from_str(&toml::to_string(&e).unwrap()).unwrap();
        assert_eq!(back, e);
        let bits = |v: [f64; 3]| v.map(f64::to_bits);
        for i in 0..=400 {
            let h = -5.0 + 2.5 * i as f64;
            assert_eq!(bits(e.sigmas_at_height(h)), bits(e.at_height(h).sigmas_m_s()), "h = {h} m");
            assert_eq!(back.at_height(h), e.at_height(h));
        }
        let intensity = crate::turbulence::Intensity::Esdu(e);
        assert_eq!(A_SCALE_POW_1_5, 0.115f64.powf(1.5));
        // the simplified A^(3/2) and K_z^(3/2) against eq. A2.14 as written
        for i in 0..=100 {
            let z = e.clamp(5.0 * i as f64);
            let (us, h, c) = (e.friction_velocity_m_s, e.depth_m, e.constants);
            let zh = z / h;
            let a = 0.115 * (1.0 + 0.315 * (1.0 - zh).powi(6)).powf(2.0 / 3.0);
            let kz = 0.19 - (0.19 - c.k0) * (-c.b * zh.powf(c.n)).exp();
            let su = e.sigmas(z)[0];
            let lu =
                a.powf(1.5) * (su / us).powi(3) * z / (2.5 * kz.powf(1.5) * (1.0 - zh).powi(2) * (1.0 + 5.75 * zh));
            let got = e.at_height(z).length_u_m;
            assert!((got - lu).abs() <= 4.0 * f64::EPSILON * lu, "z = {z} m: {got} against {lu}");
        }
        assert_eq!(bits(intensity.sigmas_at_height(123.4)), bits(e.at_height(123.4).sigmas_m_s()));
    }
}
