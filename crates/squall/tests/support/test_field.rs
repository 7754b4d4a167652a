//! A wind field for tests, not part of squall's API: smooth, non-uniform, time-varying,
//! with an exact analytic gradient and time rate. Included with `#[path]` by the tests that
//! need it (squall's own unit and integration tests, squall-sim's, the allocation tests),
//! so it is written against squall's public names only.

use squall::field::{Mat3, Vec3, WindField, WindSample};

/// A smooth, non-uniform, time-varying test field with an exact analytic gradient,
/// used to check the field combinators and the coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestField;

impl WindField for TestField {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        // W = [a sin(kx y + w t) + 0.3 z, b cos(kz z) x/100, c x y / 1e4 + 0.5 sin(w t)]
        let (kx, kz, w) = (0.01, 0.004, 0.2);
        let (x, y, z) = (p.x, p.y, p.z);
        let ph = kx * y + w * t;
        let (sp, cp) = ph.sin_cos();
        let (sz, cz) = (kz * z).sin_cos();
        let wind = Vec3::new(5.0 * sp + 0.3 * z, 3.0 * cz * x / 100.0, 2.0 * x * y / 1e4 + 0.5 * (w * t).sin());
        let grad = Mat3::new(
            0.0,
            5.0 * kx * cp,
            0.3,
            3.0 * cz / 100.0,
            0.0,
            -3.0 * kz * sz * x / 100.0,
            2.0 * y / 1e4,
            2.0 * x / 1e4,
            0.0,
        );
        let rate = Vec3::new(5.0 * w * cp, 0.0, 0.5 * w * (w * t).cos());
        WindSample { wind_ned_m_s: wind, gradient_ned_per_s: grad, time_rate_ned_m_s2: rate }
    }
}
