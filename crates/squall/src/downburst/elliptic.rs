//! Complete elliptic integrals K(m) and E(m) by the arithmetic–geometric mean
//! (Abramowitz & Stegun §17.6; parameter convention m = k², **not** the modulus k),
//! taking the complementary parameter `m1 = 1 − m` as input so that accuracy holds near
//! m → 1 (a ring's filament), where `m1 = B/A` comes straight from the geometry.
//!
//! `K = π/(2 AGM(1, √m1))`, `E = K (1 − Σ_{n≥0} 2^{n−1} c_n²)` with `c₀² = m`,
//! `c_{n+1} = (a_n − b_n)/2`. Generic over [`Real`] so the derivatives come with it.

use crate::autodiff::Real;
use std::f64::consts::PI;

/// `(K(m), E(m))` for `m = 1 − m1`, `0 < m1 ≤ 1` (K is infinite at m1 = 0).
#[inline]
pub fn complete_ke<T: Real>(m1: T) -> (T, T) {
    let mut a = T::cst(1.0);
    let mut b = m1.sqrt();
    let mut sum = (T::cst(1.0) - m1) * 0.5;
    let mut weight = 0.5;
    for _ in 0..32 {
        let c = (a - b) * 0.5;
        let an = (a + b) * 0.5;
        b = (a * b).sqrt();
        a = an;
        weight *= 2.0;
        sum = sum + c * c * weight;
        // Quadratic convergence: once |c| ≤ 1e-9 a, the next c is ≈ c²/(4a) ≤ 1e-18 a, so
        // a has converged to double precision and the remaining terms of the sum
        // (∝ c⁴) vanish; the derivative parts converge at the same rate.
        if c.value().abs() <= 1e-9 * a.value() {
            break;
        }
    }
    let k = T::cst(PI / 2.0) / a;
    (k, k * (T::cst(1.0) - sum))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::autodiff::Dual2;

    /// Check 16: reference values in the parameter convention, and the modulus trap.
    #[test]
    fn reference_values() {
        let cases = [
            (0.0, PI / 2.0, PI / 2.0),
            (0.1, 1.6124413487, 1.5307576369),
            (0.5, 1.8540746773, 1.3506438810),
            (0.9, 2.5780921133, 1.1047747327),
            (0.99, 3.6956373630, 1.0159935450),
        ];
        for (m, k, e) in cases {
            let (kk, ee) = complete_ke(1.0 - m);
            assert!((kk - k).abs() < 1e-10, "K({m}) = {kk}");
            assert!((ee - e).abs() < 1e-10, "E({m}) = {ee}");
        }
        // K with parameter 0.25 (modulus 0.5): 1.6857503548.
        assert!((complete_ke(0.75).0 - 1.6857503548).abs() < 1e-10);
        // Legendre's relation E K' + E' K − K K' = π/2 at m = 0.3.
        let (k, e) = complete_ke(0.7);
        let (k1, e1) = complete_ke(0.3);
        assert!((e * k1 + e1 * k - k * k1 - PI / 2.0).abs() < 1e-13);
        // Near the filament: K ≈ ln(4/√m1) for m1 → 0.
        let (k, e) = complete_ke(1e-20);
        assert!((k - (4.0 / 1e-10f64).ln()).abs() < 1e-9 && (e - 1.0).abs() < 1e-9);
    }

    /// dK/dm = (E − m1 K)/(2 m m1), dE/dm = (E − K)/(2m): the dual parts agree.
    #[test]
    fn derivatives() {
        let m = 0.37;
        let (k, e) = complete_ke(Dual2::var0(1.0 - m));
        let m1 = 1.0 - m;
        // derivative w.r.t. m1 is minus the derivative w.r.t. m
        let dk_dm = (e.v - m1 * k.v) / (2.0 * m * m1);
        let de_dm = (e.v - k.v) / (2.0 * m);
        assert!((-k.d[0] - dk_dm).abs() < 1e-12);
        assert!((-e.d[0] - de_dm).abs() < 1e-12);
    }
}
