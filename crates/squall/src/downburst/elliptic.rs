//! Complete elliptic integrals K(m) and E(m) by the arithmetic–geometric mean
//! (Abramowitz & Stegun §17.6; parameter convention m = k², **not** the modulus k),
//! taking the complementary parameter `m1 = 1 − m` as input so that accuracy holds near
//! m → 1 (a ring's filament), where `m1 = B/A` comes straight from the geometry.
//!
//! `K = π/(2 AGM(1, √m1))`, `E = K (1 − Σ_{n≥0} 2^{n−1} c_n²)` with `c₀² = m`,
//! `c_{n+1} = (a_n − b_n)/2`. Generic over [`Real`]: the derivatives come from the closed
//! forms of dK/dm and dE/dm.

use crate::autodiff::Real;
use std::f64::consts::PI;

/// `(K(m), E(m))` for `m = 1 − m1`, `0 < m1 ≤ 1` (K is infinite at m1 = 0), with their
/// derivatives carried by `T`: the AGM runs in `f64` and the partials come from the closed
/// forms (DLMF 19.4.1, rewritten for the parameter m = k²)
/// `dK/dm = (E − m1 K)/(2 m m1)`, `dE/dm = (E − K)/(2m)` (so `d/dm1 = −d/dm`), with the
/// Maclaurin series of both below m = 10⁻³, where the closed forms cancel (and are 0/0 at
/// m = 0, the axis): differentiating the iteration itself would cost a dual square root
/// and division per step.
#[inline]
pub fn complete_ke<T: Real>(m1: T) -> (T, T) {
    lift(m1, complete_ke_f64(m1.value()))
}

/// [`complete_ke`] for two parameters at once: the two AGMs run in the two lanes of one
/// SSE2 register (a ring and its image cost little more than the ring alone); each lane
/// stops changing once it has converged, so the values equal two [`complete_ke`] calls to
/// the last bit or two.
#[inline]
pub fn complete_ke_pair<T: Real>(m1: [T; 2]) -> [(T, T); 2] {
    let q = [m1[0].value(), m1[1].value()];
    let ke = complete_ke_f64x2(q);
    [lift(m1[0], ke[0]), lift(m1[1], ke[1])]
}

/// `(K, E)` with their derivatives, from the f64 values at `m1`.
#[inline]
fn lift<T: Real>(m1: T, (k, e): (f64, f64)) -> (T, T) {
    let (dk_dm, de_dm) = dke_dm(m1.value(), k, e);
    (m1.chain(k, -dk_dm), m1.chain(e, -de_dm))
}

/// `(dK/dm, dE/dm)` at `m = 1 − m1` from `K(m)`, `E(m)`; `m1` itself enters the closed
/// form (near the filament `1 − m` rounds to 1 and m1 would be lost).
#[inline]
fn dke_dm(m1: f64, k: f64, e: f64) -> (f64, f64) {
    let m = 1.0 - m1;
    if m < 1e-3 {
        // K = π/2 (1 + m/4 + 9m²/64 + 25m³/256 + 1225m⁴/16384 + …),
        // E = π/2 (1 − m/4 − 3m²/64 − 5m³/256 − 175m⁴/16384 − …), differentiated; the
        // first term left out is below 1e-12 relative at m = 10⁻³.
        let h = PI / 2.0;
        (
            h * (0.25 + m * (9.0 / 32.0 + m * (75.0 / 256.0 + m * (1225.0 / 4096.0)))),
            -h * (0.25 + m * (3.0 / 32.0 + m * (15.0 / 256.0 + m * (175.0 / 4096.0)))),
        )
    } else {
        ((e - m1 * k) / (2.0 * m * m1), (e - k) / (2.0 * m))
    }
}

/// Two AGMs side by side (lane-wise arithmetic on `[f64; 2]`, which the compiler keeps in
/// one register: `sqrtpd`, `mulpd`).
#[inline]
fn complete_ke_f64x2(m1: [f64; 2]) -> [(f64, f64); 2] {
    let mut a = [1.0; 2];
    let mut b = [m1[0].sqrt(), m1[1].sqrt()];
    let mut sum = [(1.0 - m1[0]) * 0.5, (1.0 - m1[1]) * 0.5];
    let mut weight = 0.5;
    for _ in 0..32 {
        let mut done = true;
        weight *= 2.0;
        let mut c = [0.0; 2];
        for l in 0..2 {
            c[l] = (a[l] - b[l]) * 0.5;
            sum[l] += c[l] * c[l] * weight;
            done &= c[l].abs() <= 1e-9 * a[l];
        }
        if done {
            // the last step needs only the arithmetic mean (see `complete_ke_f64`)
            for l in 0..2 {
                a[l] -= c[l];
            }
            break;
        }
        for l in 0..2 {
            let an = a[l] - c[l];
            b[l] = (a[l] * b[l]).sqrt();
            a[l] = an;
        }
    }
    std::array::from_fn(|l| {
        let k = (PI / 2.0) / a[l];
        (k, k * (1.0 - sum[l]))
    })
}

/// `(K(m), E(m))` for `m = 1 − m1` in `f64` by the AGM.
#[inline]
pub fn complete_ke_f64(m1: f64) -> (f64, f64) {
    let mut a = 1.0;
    let mut b = m1.sqrt();
    let mut sum = (1.0 - m1) * 0.5;
    let mut weight = 0.5;
    for _ in 0..32 {
        let c = (a - b) * 0.5;
        weight *= 2.0;
        sum += c * c * weight;
        // Quadratic convergence: once |c| ≤ 1e-9 a, the next c is ≈ c²/(4a) ≤ 1e-18 a, so
        // the arithmetic mean (a + b)/2 = a − c has converged to double precision (its
        // geometric partner is not needed) and the remaining terms of the sum (∝ c⁴)
        // vanish.
        if c.abs() <= 1e-9 * a {
            a -= c;
            break;
        }
        let an = a - c;
        b = (a * b).sqrt();
        a = an;
    }
    let k = (PI / 2.0) / a;
    (k, k * (1.0 - sum))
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

    /// The dual parts equal central differences of the f64 values (which do not use the
    /// derivative formulas), across the range: the axis (m = 0), the series region
    /// (m < 1e-3), its join, mid-range and near the filament.
    #[test]
    fn derivatives() {
        let (k0, e0) = complete_ke(Dual2::var0(1.0));
        assert!((k0.d[0] + PI / 8.0).abs() < 1e-15 && (e0.d[0] - PI / 8.0).abs() < 1e-15);
        for m in [1e-7, 5e-4, 0.999e-3, 1.001e-3, 0.05, 0.37, 0.9, 0.999] {
            let (k, e) = complete_ke(Dual2::var0(1.0 - m));
            let h = (0.5 * m).min(1e-5).min(1e-4 * (1.0 - m));
            let (kp, ep) = complete_ke_f64(1.0 - m + h);
            let (km, em) = complete_ke_f64(1.0 - m - h);
            let (dk, de) = ((kp - km) / (2.0 * h), (ep - em) / (2.0 * h));
            assert!((k.d[0] - dk).abs() < 1e-7 * dk.abs(), "dK/dm1 at m = {m}: {} vs {dk}", k.d[0]);
            assert!((e.d[0] - de).abs() < 1e-7 * de.abs(), "dE/dm1 at m = {m}: {} vs {de}", e.d[0]);
            assert_eq!((k.v, e.v), complete_ke_f64(1.0 - m));
        }
        // at a core-regularised filament m1 ~ 1e-18 and 1 − m1 rounds to 1: the derivative
        // must still come from m1 (dK/dm1 → −1/(2 m1), dE/dm1 → (K − 1)/2 ≈ ln(4/√m1)/2)
        let (k, e) = complete_ke(Dual2::var0(1e-18));
        assert!((k.d[0] * 2e-18 + 1.0).abs() < 1e-12, "dK/dm1 = {}", k.d[0]);
        assert!((e.d[0] - (k.v - 1.0) / 2.0).abs() < 1e-12, "dE/dm1 = {}", e.d[0]);
    }

    /// Two AGMs side by side give what two single calls give (to a couple of ulps: a lane
    /// that has converged may run one more, inert, iteration), values and derivatives.
    #[test]
    fn pair_equals_singles() {
        for (p, q) in [(0.0556, 0.136), (1e-18, 0.999), (1.0, 1e-6), (0.3, 0.3)] {
            let pair = complete_ke_pair([Dual2::var0(p), Dual2::var1(q)]);
            for (got, want) in pair.iter().zip([complete_ke(Dual2::var0(p)), complete_ke(Dual2::var1(q))]) {
                for (g, w) in [(got.0, want.0), (got.1, want.1)] {
                    let tol = 4.0 * f64::EPSILON * w.v.abs().max(w.d[0].abs()).max(w.d[1].abs());
                    assert!(
                        (g.v - w.v).abs() <= tol && (g.d[0] - w.d[0]).abs() <= tol && (g.d[1] - w.d[1]).abs() <= tol,
                        "m1 = ({p}, {q}): {g:?} vs {w:?}"
                    );
                }
            }
        }
    }
}
