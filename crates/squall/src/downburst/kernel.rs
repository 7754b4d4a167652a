//! The hot path of an untilted cell: a ring and its ground image evaluated together, one in
//! each lane of an SSE2 register, with the partial derivatives written out by the chain rule.
//!
//! It computes the same closed form as [`super::ring::ring_velocity`] (docs/models.md §3.1,
//! the radial bracket in `K − E` form, the same core models, filament step and near-axis
//! series) — that generic version, evaluated with dual numbers, is the reference the tests
//! hold this one to (`kernel_equals_dual_numbers`). A ring and its image differ only in the
//! axial coordinate, so every operation pairs up: one `divpd` gives `1/A` for both, one
//! `sqrtpd` gives `√A`. With dual numbers a sample of a ring and its image executed 1.23×
//! the instructions (callgrind: 1235 against 1003 per sample; a scalar value and a two-lane
//! derivative per operation, each with its own broadcasts) and took 98–99 ns against 92–96.

use super::elliptic::de_with_derivatives;
use super::ring::CoreModel;
use std::f64::consts::FRAC_1_PI;
use std::ops::{Add, Mul, Sub};

/// Two lanes, lane-wise arithmetic (the compiler keeps one in an SSE2 register).
#[derive(Clone, Copy, Debug, PartialEq)]
struct L2([f64; 2]);

impl L2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x, x])
    }
    #[inline(always)]
    fn recip(self) -> Self {
        Self([1.0 / self.0[0], 1.0 / self.0[1]])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self([self.0[0].sqrt(), self.0[1].sqrt()])
    }
}

impl Add for L2 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}
impl Sub for L2 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}
impl Mul for L2 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
}
impl Mul<f64> for L2 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        Self([self.0[0] * o, self.0[1] * o])
    }
}

/// One ring's velocity and partials at one point, ring frame (z up the axis, spec sign of
/// Γ): `u = (u_r, u_z)`, `d = [∂u_r/∂r, ∂u_r/∂z, ∂u_z/∂r, ∂u_z/∂z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Partials {
    pub u: [f64; 2],
    pub d: [f64; 4],
}

/// A ring of radius `radius` and circulation `gamma` (spec sign) seen from `(r[0], z[0])`
/// and `(r[1], z[1])`: the values and partials of [`super::ring::ring_velocity`] at both
/// points (an untilted cell's ring and image share r; a tilted cell's do not). Inlined into
/// the untilted cell's loop over its rings (the triple ring measured 14 % slower when a
/// second call site stopped LLVM from inlining it); tilted cells call it through
/// [`ring_pair_outlined`].
#[inline(always)]
pub(crate) fn ring_pair(
    r: [f64; 2],
    z: [f64; 2],
    radius: f64,
    gamma: f64,
    core: CoreModel,
    core_radius: f64,
) -> [Partials; 2] {
    let rr = radius;
    let eps = 1e-9 * rr;
    let zeta = L2(z);
    // the filament: a bare one (no core) gives zero, a cored one is stepped 2e-9 R outward
    // (as `Geometry::new`)
    let mut rl = L2(r);
    let mut rm = rl - L2::splat(rr);
    let mut b = rm * rm + zeta * zeta;
    let mut bare = [false; 2];
    for l in 0..2 {
        if b.0[l] < eps * eps {
            if core == CoreModel::None {
                bare[l] = true;
                b.0[l] = 1.0; // any finite value; the lane's result is replaced by zero
            } else {
                rl.0[l] = r[l] + 2.0 * eps;
                rm.0[l] = rl.0[l] - rr;
                b.0[l] = rm.0[l] * rm.0[l] + z[l] * z[l];
            }
        }
    }
    let rp = rl + L2::splat(rr);
    let a = rp * rp + zeta * zeta;
    // the core factor f(q) and its partials (first: its transcendental call then has
    // few live values to save around it)
    let rc2 = (core_radius * core_radius).max(f64::MIN_POSITIVE);
    let (q, q_r, q_z) = if core == CoreModel::Scully {
        // d_eff² = A B/(4R²) (see `Geometry::velocity`)
        let c = 1.0 / (4.0 * rr * rr * rc2);
        (a * b * c, (rp * b + rm * a) * (2.0 * c), zeta * (a + b) * (2.0 * c))
    } else {
        let c = 1.0 / rc2;
        (b * c, rm * (2.0 * c), zeta * (2.0 * c))
    };
    let fs = [core.factor_and_slope(q.0[0]), core.factor_and_slope(q.0[1])];
    let f = L2([fs[0].0, fs[1].0]);
    let fq = L2([fs[0].1, fs[1].1]);
    // a flat factor (no core, outside a Rankine core, far out in a Lamb–Oseen one) has no
    // partials, whatever q's are (with no core, q is infinite: 1/r_c² with r_c = 0)
    let flat = |l: usize, x: L2| if fq.0[l] == 0.0 { 0.0 } else { fq.0[l] * x.0[l] };
    let (f_r, f_z) = (L2([flat(0, q_r), flat(1, q_r)]), L2([flat(0, q_z), flat(1, q_z)]));
    let ia = a.recip();
    let ib = b.recip();
    let m1 = b * ia;
    // ∂m1/∂r = (∂B/∂r − m1 ∂A/∂r)/A, ∂m1/∂z = 2z(1 − m1)/A
    let m1_r = (rm - m1 * rp) * ia * 2.0;
    let m1_z = zeta * (L2::splat(1.0) - m1) * ia * 2.0;
    // K − E, E and their m1-derivatives, lane by lane (table look-ups)
    let kde = [de_with_derivatives(m1.0[0]), de_with_derivatives(m1.0[1])];
    let dl = L2([kde[0][0], kde[1][0]]);
    let el = L2([kde[0][1], kde[1][1]]);
    let ddl = L2([kde[0][2], kde[1][2]]);
    let del = L2([kde[0][3], kde[1][3]]);
    let kl = dl + el;
    let dkl = ddl + del;
    // Γ/(2π√A) f and its partials, d(1/√A) = −(1/√A) (∂A/2)/A
    let g = gamma * (0.5 * FRAC_1_PI);
    let isa = a.sqrt() * ia;
    let (isa_r, isa_z) = (isa * rp * ia * -1.0, isa * zeta * ia * -1.0);
    let scale = f * isa * g;
    let scale_r = (f_r * isa + f * isa_r) * g;
    let scale_z = (f_z * isa + f * isa_z) * g;
    // w = E/B
    let w = el * ib;
    let w_r = (del * m1_r - w * rm * 2.0) * ib;
    let w_z = (del * m1_z - w * zeta * 2.0) * ib;
    // u_z = [K + (R² − r² − z²) E/B] Γ f/(2π√A)
    let c = L2::splat(rr * rr) - (rl * rl + zeta * zeta);
    let p = kl + c * w;
    let p_r = dkl * m1_r - rl * w * 2.0 + c * w_r;
    let p_z = dkl * m1_z - zeta * w * 2.0 + c * w_z;
    let uz = p * scale;
    let uz_r = p_r * scale + p * scale_r;
    let uz_z = p_z * scale + p * scale_z;
    // u_r = z [2R E/B − (K − E)/r] Γ f/(2π√A); next to the axis (r < 1e-5 R, the test on
    // the point's own r as in `Geometry::velocity`) the series (3/4) Γ R² z r f/(R² + z²)^{5/2}
    let near_axis = [r[0] < 1e-5 * rr, r[1] < 1e-5 * rr];
    let closed = || {
        let ir = rl.recip();
        let bracket = w * (2.0 * rr) - dl * ir;
        let bracket_r = w_r * (2.0 * rr) - ddl * m1_r * ir + dl * ir * ir;
        let bracket_z = w_z * (2.0 * rr) - ddl * m1_z * ir;
        let ur = zeta * bracket * scale;
        let ur_r = zeta * (bracket_r * scale + bracket * scale_r);
        let ur_z = bracket * scale + zeta * (bracket_z * scale + bracket * scale_z);
        (ur, ur_r, ur_z)
    };
    let (ur, ur_r, ur_z) = if !(near_axis[0] || near_axis[1]) {
        closed()
    } else {
        let s = zeta * zeta + L2::splat(rr * rr);
        let inv = (s * s * s.sqrt()).recip();
        let cst = 0.75 * gamma * rr * rr;
        let series = zeta * rl * inv * f * cst;
        let series_r = zeta * inv * (f + rl * f_r) * cst;
        let series_z = rl * inv * ((L2::splat(1.0) - zeta * zeta * s.recip() * 5.0) * f + zeta * f_z) * cst;
        let (c, c_r, c_z) = closed();
        let pick = |a: L2, b: L2| L2([0, 1].map(|l| if near_axis[l] { a.0[l] } else { b.0[l] }));
        (pick(series, c), pick(series_r, c_r), pick(series_z, c_z))
    };
    std::array::from_fn(|l| {
        if bare[l] {
            Partials { u: [0.0; 2], d: [0.0; 4] }
        } else {
            Partials { u: [ur.0[l], uz.0[l]], d: [ur_r.0[l], ur_z.0[l], uz_r.0[l], uz_z.0[l]] }
        }
    })
}

/// [`ring_pair`] behind a call, for tilted cells (inlining it there as well measured no
/// faster and made the untilted path slower).
#[inline(never)]
pub(crate) fn ring_pair_outlined(
    r: [f64; 2],
    z: [f64; 2],
    radius: f64,
    gamma: f64,
    core: CoreModel,
    core_radius: f64,
) -> [Partials; 2] {
    ring_pair(r, z, radius, gamma, core, core_radius)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::autodiff::Dual2;
    use crate::downburst::ring::ring_velocity;
    use rand::RngExt;

    /// The kernel against the dual-number evaluation of the generic closed form, values and
    /// partials, for every core model: random points (scaled with the ring) and the special
    /// places — the axis, just off it (both sides of the near-axis series), the filament
    /// (bare and cored), the core edge, the ring plane and far away. Both compute the same
    /// expressions in a different order, so they agree to rounding: the bound is 1e-12
    /// relative to the largest value (or partial) at that point, floored by the field's
    /// scale Γ/R (Γ/R²) where all vanish by symmetry, and widened to 8ε/m next to the axis
    /// (m = 4rR/A), where the radial bracket is a difference of O(m) terms and rounding in
    /// either evaluation is amplified by 1/m.
    #[test]
    fn kernel_equals_dual_numbers() {
        let mut rng = crate::rng::stream(5, "test/downburst-kernel");
        let (radius, gamma) = (900.0, -21_000.0);
        let mut points = vec![
            (0.0, 300.0),
            (0.0, -300.0),
            (0.0, 0.0),
            (0.9e-5 * radius, 250.0),
            (1.1e-5 * radius, 250.0),
            (radius, 0.0),
            (radius + 1e-7, 1e-7),
            (radius + 60.0, 0.0),
            (radius, 59.9),
            (radius * 0.5, 0.0),
            (20.0 * radius, 9.0 * radius),
        ];
        for _ in 0..2000 {
            points.push((rng.random::<f64>() * 3.0 * radius, (rng.random::<f64>() - 0.5) * 4.0 * radius));
        }
        for core in [CoreModel::None, CoreModel::Rankine, CoreModel::LambOseen, CoreModel::Scully] {
            for (n, &(r, z)) in points.iter().enumerate() {
                // the second lane at the image height, with the same r (an untilted cell)
                // or, every other point, another one (a tilted cell)
                let zz = [z, -z - 700.0];
                let rs = [r, if n % 2 == 0 { r } else { 0.61 * r + 37.0 }];
                let got = ring_pair(rs, zz, radius, gamma, core, 60.0);
                for l in 0..2 {
                    let r = rs[l];
                    let (ur, uz) = ring_velocity(Dual2::var0(r), Dual2::var1(zz[l]), radius, gamma, core, 60.0);
                    let want = [ur.v, uz.v, ur.d[0], ur.d[1], uz.d[0], uz.d[1]];
                    let have = [got[l].u[0], got[l].u[1], got[l].d[0], got[l].d[1], got[l].d[2], got[l].d[3]];
                    // the field's own scales, Γ/R and Γ/R², floor the sizes where everything
                    // vanishes by symmetry (the centre of the ring)
                    let size = want[..2].iter().map(|x| x.abs()).fold(gamma.abs() / radius, f64::max);
                    let slope = want[2..].iter().map(|x| x.abs()).fold(gamma.abs() / (radius * radius), f64::max);
                    // next to the axis the radial bracket's terms cancel to O(m): rounding ~ε/m
                    let m = 4.0 * r * radius / ((r + radius).powi(2) + zz[l] * zz[l]);
                    // (below r = 1e-5 R both use the series: no widening)
                    let rel = if r < 1e-5 * radius { 1e-12 } else { 1e-12f64.max(8.0 * f64::EPSILON / m) };
                    for i in 0..6 {
                        let tol = rel * if i < 2 { size } else { slope };
                        assert!(
                            (have[i] - want[i]).abs() <= tol,
                            "{core:?} at ({r}, {}): component {i}: {} vs {}",
                            zz[l],
                            have[i],
                            want[i]
                        );
                    }
                }
            }
        }
    }
}
