//! Reference frames and attitude (Robinson & Reid 1990, Nomenclature and Eqs. 1–2;
//! Etkin, *Dynamics of Atmospheric Flight*, 1972, ch. 4).
//!
//! * **F_E** — ground-fixed, flat earth: x north, y east, z down (NED), metres.
//! * **F_B** — body: x forward along the fuselage reference line, y right wing, z down.
//! * **Wind axes F_W** — x along the air-relative velocity; **stability axes F_S** — body
//!   axes rotated by α about y.
//!
//! Attitude is the 3-2-1 Euler sequence (ψ yaw about z_E, then θ pitch, then φ roll). The
//! direction cosine matrix `C_BE = dcm_ned_to_body(ψ, θ, φ)` maps NED components to body
//! components: `v_B = C_BE v_E`. Its transpose maps back.

use crate::field::{Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// Euler angles of F_B relative to F_E, 3-2-1 sequence, radians.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EulerAngles {
    /// Heading ψ, rad, positive nose right (north → east).
    pub psi_rad: f64,
    /// Pitch attitude θ, rad, positive nose up, in [−π/2, π/2].
    pub theta_rad: f64,
    /// Bank angle φ, rad, positive right wing down.
    pub phi_rad: f64,
}

impl EulerAngles {
    /// Angles from heading, pitch and bank, rad.
    pub fn new(psi_rad: f64, theta_rad: f64, phi_rad: f64) -> Self {
        Self { psi_rad, theta_rad, phi_rad }
    }

    /// `C_BE`, the DCM from F_E (NED) to F_B components (Etkin 1972, eq. 4.4,4).
    pub fn dcm_ned_to_body(&self) -> Mat3 {
        dcm_ned_to_body(self.psi_rad, self.theta_rad, self.phi_rad)
    }
}

/// `C_BE` for the 3-2-1 sequence (ψ, θ, φ): `v_B = C_BE v_E`.
pub fn dcm_ned_to_body(psi_rad: f64, theta_rad: f64, phi_rad: f64) -> Mat3 {
    let (sps, cps) = psi_rad.sin_cos();
    let (sth, cth) = theta_rad.sin_cos();
    let (sph, cph) = phi_rad.sin_cos();
    Mat3::new(
        cth * cps,
        cth * sps,
        -sth,
        sph * sth * cps - cph * sps,
        sph * sth * sps + cph * cps,
        sph * cth,
        cph * sth * cps + sph * sps,
        cph * sth * sps - sph * cps,
        cph * cth,
    )
}

/// The angle `atan2(y, x)` (rad, in (−π, π]), taken as `atan(y/x)` where `x > 0`: the same
/// angle to about 2 ulp (the quotient's rounding and atan's) for about half the instructions
/// of glibc's `atan2`, which the per-frame paths call several times a frame (α of every
/// derivative evaluation, the Euler roll angle). `atan2` itself for `x ≤ 0` or non-finite
/// arguments.
#[inline]
pub fn angle_of(y: f64, x: f64) -> f64 {
    let q = y / x;
    if x > 0.0 && q.is_finite() { q.atan() } else { y.atan2(x) }
}

/// Euler angles (ψ, θ, φ) from `C_BE`. At θ = ±π/2 (gimbal lock) φ is set to 0 and the
/// whole rotation about the vertical is put into ψ; ψ is returned in (−π, π].
pub fn euler_from_dcm_ned_to_body(c: &Mat3) -> EulerAngles {
    let s = (-c[(0, 2)]).clamp(-1.0, 1.0);
    let theta = s.asin();
    if (1.0 - s.abs()) < 1e-12 {
        // Gimbal lock: c[(1,0)] = −sin ψ', c[(1,1)] = cos ψ' for φ = 0.
        let psi = (-c[(1, 0)]).atan2(c[(1, 1)]);
        return EulerAngles::new(psi, theta, 0.0);
    }
    let psi = c[(0, 1)].atan2(c[(0, 0)]);
    let phi = angle_of(c[(1, 2)], c[(2, 2)]);
    EulerAngles::new(psi, theta, phi)
}

/// The skew-symmetric matrix `ω̃` of Eq. 2, such that `ω̃ v = ω × v`.
pub fn skew(w: &Vec3) -> Mat3 {
    Mat3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Euler-angle rates (ψ̇, θ̇, φ̇) from body rates (p, q, r), rad/s (Etkin 1972, eq. 4.4,8).
/// Singular at θ = ±π/2; the caller integrating attitude near the vertical should use a
/// quaternion.
pub fn euler_rates_from_body_rates(euler: &EulerAngles, body_rates_rad_s: &Vec3) -> Vec3 {
    let (p, q, r) = (body_rates_rad_s.x, body_rates_rad_s.y, body_rates_rad_s.z);
    let (sph, cph) = euler.phi_rad.sin_cos();
    let (tth, cth) = (euler.theta_rad.tan(), euler.theta_rad.cos());
    let phi_dot = p + (q * sph + r * cph) * tth;
    let theta_dot = q * cph - r * sph;
    let psi_dot = (q * sph + r * cph) / cth;
    Vec3::new(psi_dot, theta_dot, phi_dot)
}

/// Air data from the air-relative velocity in body axes `V_B = [u, v, w]` (Eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirData {
    /// True airspeed `V = |V_B|`, m/s.
    pub airspeed_m_s: f64,
    /// Angle of attack `α = atan2(w, u)`, rad.
    pub alpha_rad: f64,
    /// Sideslip `β = asin(v / V)`, rad.
    pub beta_rad: f64,
}

impl AirData {
    /// α, β and V from the air-relative body velocity. At zero airspeed α = β = 0
    /// (documented degenerate result, never NaN).
    pub fn from_air_velocity_body(v_air_body_m_s: &Vec3) -> Self {
        let airspeed = v_air_body_m_s.norm();
        if airspeed == 0.0 || !airspeed.is_finite() {
            return Self {
                airspeed_m_s: if airspeed.is_finite() { 0.0 } else { airspeed },
                alpha_rad: 0.0,
                beta_rad: 0.0,
            };
        }
        let alpha = angle_of(v_air_body_m_s.z, v_air_body_m_s.x);
        let beta = (v_air_body_m_s.y / airspeed).clamp(-1.0, 1.0).asin();
        Self { airspeed_m_s: airspeed, alpha_rad: alpha, beta_rad: beta }
    }
}

/// `C_SB`, body to stability axes: rotation by α about the body y axis.
pub fn dcm_body_to_stability(alpha_rad: f64) -> Mat3 {
    let (sa, ca) = alpha_rad.sin_cos();
    Mat3::new(ca, 0.0, sa, 0.0, 1.0, 0.0, -sa, 0.0, ca)
}

/// `C_WB`, body to wind axes (α about y, then β about z): `v_W = C_WB v_B`, and
/// `C_WB V_B = [V, 0, 0]`.
pub fn dcm_body_to_wind(alpha_rad: f64, beta_rad: f64) -> Mat3 {
    dcm_body_to_wind_sin_cos(alpha_rad.sin_cos(), beta_rad.sin_cos())
}

/// [`dcm_body_to_wind`] from `(sin α, cos α)` and `(sin β, cos β)` already known (the same
/// bits).
#[inline]
pub fn dcm_body_to_wind_sin_cos((sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> Mat3 {
    let c_ws = Mat3::new(cb, sb, 0.0, -sb, cb, 0.0, 0.0, 0.0, 1.0);
    c_ws * Mat3::new(ca, 0.0, sa, 0.0, 1.0, 0.0, -sa, 0.0, ca)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `angle_of` is `atan2` to 2 ulp where x > 0 (a sweep of angles within ±89.9° and
    /// magnitudes from 1e-3 to 1e3), and `atan2` bit for bit where x ≤ 0, at zero and with
    /// infinities and NaN.
    #[test]
    fn angle_of_is_atan2() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut worst = 0;
        for i in 0..=20_000 {
            let a = (-89.9 + 179.8 * i as f64 / 20_000.0).to_radians();
            for m in [1e-3, 0.7, 77.0, 1e3] {
                let (y, x) = (m * a.sin(), m * a.cos());
                let (got, want) = (angle_of(y, x), y.atan2(x));
                if want != 0.0 {
                    worst = worst.max(ulps(got, want));
                }
                assert!((got - want).abs() <= 4.0 * f64::EPSILON * want.abs().max(f64::MIN_POSITIVE), "{y}, {x}");
            }
        }
        assert!(worst <= 2, "largest difference {worst} ulp");
        for (y, x) in [
            (1.0, -1.0),
            (-1.0, -2.0),
            (0.5, 0.0),
            (-0.5, -0.0),
            (0.0, 0.0),
            (1.0, f64::INFINITY),
            (f64::INFINITY, 1.0),
            (f64::NAN, 1.0),
            (1.0, f64::NAN),
        ] {
            let (got, want) = (angle_of(y, x), y.atan2(x));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{y}, {x}: {got} against {want}"
            );
        }
    }

    #[test]
    fn dcm_is_orthonormal_and_round_trips() {
        for &(psi, th, ph) in &[(0.3, -0.2, 1.1), (-2.9, 1.2, -0.4), (3.0, 0.0, -3.0)] {
            let c = dcm_ned_to_body(psi, th, ph);
            assert!((c * c.transpose() - Mat3::identity()).abs().max() < 1e-14);
            assert!((c.determinant() - 1.0).abs() < 1e-14);
            let e = euler_from_dcm_ned_to_body(&c);
            assert!((e.psi_rad - psi).abs() < 1e-12);
            assert!((e.theta_rad - th).abs() < 1e-12);
            assert!((e.phi_rad - ph).abs() < 1e-12);
        }
    }

    #[test]
    fn dcm_matches_elementary_rotations() {
        // Heading 90°: north in NED is −y in body (the nose points east).
        let c = dcm_ned_to_body(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        let north_b = c * Vec3::new(1.0, 0.0, 0.0);
        assert!((north_b - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
        // Pitch up 30°: gravity (down) has a negative body-x component −g sin θ.
        let th = 30f64.to_radians();
        let g_b = dcm_ned_to_body(0.0, th, 0.0) * Vec3::new(0.0, 0.0, 1.0);
        assert!((g_b - Vec3::new(-th.sin(), 0.0, th.cos())).norm() < 1e-15);
    }

    #[test]
    fn gimbal_lock_gives_finite_angles_reproducing_the_dcm() {
        let c = dcm_ned_to_body(0.7, std::f64::consts::FRAC_PI_2, 0.2);
        let e = euler_from_dcm_ned_to_body(&c);
        assert!(e.psi_rad.is_finite() && e.phi_rad == 0.0);
        assert!((e.dcm_ned_to_body() - c).abs().max() < 1e-9);
    }

    #[test]
    fn skew_is_cross_product() {
        let w = Vec3::new(0.1, -0.7, 2.0);
        let v = Vec3::new(3.0, 0.5, -1.0);
        assert!((skew(&w) * v - w.cross(&v)).norm() < 1e-15);
    }

    #[test]
    fn air_data_and_wind_axes() {
        let v = Vec3::new(76.0, 2.0, 4.0);
        let a = AirData::from_air_velocity_body(&v);
        assert!((a.airspeed_m_s - v.norm()).abs() < 1e-12);
        assert!((a.alpha_rad - (4.0f64 / 76.0).atan()).abs() < 1e-15);
        let vw = dcm_body_to_wind(a.alpha_rad, a.beta_rad) * v;
        assert!((vw - Vec3::new(a.airspeed_m_s, 0.0, 0.0)).norm() < 1e-12);
        let zero = AirData::from_air_velocity_body(&Vec3::zeros());
        assert_eq!((zero.airspeed_m_s, zero.alpha_rad, zero.beta_rad), (0.0, 0.0, 0.0));
    }

    #[test]
    fn euler_rates_pure_yaw() {
        let e = EulerAngles::new(0.3, 0.0, 0.0);
        let d = euler_rates_from_body_rates(&e, &Vec3::new(0.0, 0.0, 0.05));
        assert!((d - Vec3::new(0.05, 0.0, 0.0)).norm() < 1e-15);
    }
}
