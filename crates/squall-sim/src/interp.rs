//! Monotone piecewise-cubic Hermite interpolation of the aerodynamic tables (Fritsch &
//! Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17(2), 1980).
//!
//! The tables are sampled at a few points in α; linear interpolation between them makes
//! every slope (CLα, Cmα, …) jump at the nodes, so a linearisation about a trim near a node
//! depends on which side it is taken. The Fritsch–Carlson interpolant is C¹ (continuous
//! value and slope), passes through every point, and keeps the data's monotonicity on each
//! interval: it neither overshoots near the stall peak nor adds wiggles.
//!
//! Slopes at the nodes: the mean of the two neighbouring secants (one-sided at the ends), set
//! to zero where the secants change sign or one is zero, then scaled down on any interval
//! where `(m_k/δ_k)² + (m_{k+1}/δ_k)² > 9` (Fritsch & Carlson's sufficient region). Outside
//! the grid the end values hold.

/// A Fritsch–Carlson interpolant on `N` increasing nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pchip<const N: usize> {
    x: [f64; N],
    y: [f64; N],
    m: [f64; N],
}

impl<const N: usize> Pchip<N> {
    /// The interpolant through `(x[k], y[k])`; `x` must be strictly increasing, `N ≥ 2`.
    pub const fn new(x: [f64; N], y: [f64; N]) -> Self {
        let mut d = [0.0; N];
        let mut k = 0;
        while k + 1 < N {
            d[k] = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
            k += 1;
        }
        let mut m = [0.0; N];
        m[0] = d[0];
        m[N - 1] = d[N - 2];
        k = 1;
        while k + 1 < N {
            m[k] = if d[k - 1] * d[k] <= 0.0 { 0.0 } else { 0.5 * (d[k - 1] + d[k]) };
            k += 1;
        }
        k = 0;
        while k + 1 < N {
            if d[k] == 0.0 {
                m[k] = 0.0;
                m[k + 1] = 0.0;
            } else {
                let (a, b) = (m[k] / d[k], m[k + 1] / d[k]);
                let s = a * a + b * b;
                if s > 9.0 {
                    let t = 3.0 / sqrt(s);
                    m[k] = t * a * d[k];
                    m[k + 1] = t * b * d[k];
                }
            }
            k += 1;
        }
        Self { x, y, m }
    }

    /// The value at `x` (end values held outside the grid).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_basis(&self.basis(x))
    }

    /// Where `x` falls on the grid and the cubic Hermite basis there: everything of
    /// [`Pchip::eval`] that depends on the nodes `x` alone, so one basis serves every table
    /// on the same grid ([`Pchip::eval_basis`], the same bits as `eval`).
    #[inline]
    pub fn basis(&self, x: f64) -> Basis {
        if !(x > self.x[0]) {
            return Basis::First;
        }
        if x >= self.x[N - 1] {
            return Basis::Last;
        }
        let mut i = 0;
        while x > self.x[i + 1] {
            i += 1;
        }
        let h = self.x[i + 1] - self.x[i];
        let t = (x - self.x[i]) / h;
        let (t2, t3) = (t * t, t * t * t);
        Basis::Inside {
            i,
            h,
            h00: 2.0 * t3 - 3.0 * t2 + 1.0,
            h10: t3 - 2.0 * t2 + t,
            h01: -2.0 * t3 + 3.0 * t2,
            h11: t3 - t2,
        }
    }

    /// The value for a basis from [`Pchip::basis`] of an interpolant on the same nodes.
    #[inline]
    pub fn eval_basis(&self, b: &Basis) -> f64 {
        match *b {
            Basis::First => self.y[0],
            Basis::Last => self.y[N - 1],
            Basis::Inside { i, h, h00, h10, h01, h11 } => {
                h00 * self.y[i] + h * (h10 * self.m[i] + h11 * self.m[i + 1]) + h01 * self.y[i + 1]
            }
        }
    }

    /// The nodes.
    pub fn nodes(&self) -> &[f64; N] {
        &self.x
    }

    /// The node slopes (per unit of x).
    pub fn slopes(&self) -> &[f64; N] {
        &self.m
    }
}

/// A point's place on a [`Pchip`] grid: held at an end, or inside interval `i` (width `h`)
/// with the cubic Hermite basis values h00, h10, h01, h11 at its unit coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub enum Basis {
    /// At or below the first node (and NaN): the first value.
    First,
    /// At or above the last node: the last value.
    Last,
    /// Inside interval `i`.
    Inside { i: usize, h: f64, h00: f64, h10: f64, h01: f64, h11: f64 },
}

/// √s for `const` evaluation (Newton's iteration from s, exact to rounding for s > 9 here).
const fn sqrt(s: f64) -> f64 {
    let mut r = s;
    let mut i = 0;
    while i < 60 {
        r = 0.5 * (r + s / r);
        i += 1;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_nodes_and_is_c1() {
        let p = Pchip::new([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 1.5, 1.4, 3.0]);
        for (x, y) in [(0.0, 0.0), (1.0, 1.0), (2.0, 1.5), (3.0, 1.4), (4.0, 3.0)] {
            assert!((p.eval(x) - y).abs() < 1e-15, "node {x}");
        }
        // one-sided difference quotients agree at each interior node: the slope is continuous
        let h = 1e-6;
        for (k, x) in [1.0, 2.0, 3.0].into_iter().enumerate() {
            let left = (p.eval(x) - p.eval(x - h)) / h;
            let right = (p.eval(x + h) - p.eval(x)) / h;
            assert!((left - right).abs() < 1e-4, "slope jump at {x}: {left} vs {right}");
            assert!((left - p.slopes()[k + 1]).abs() < 1e-4, "node slope at {x}");
        }
        // the local extremum at x = 2 stays an extremum: no overshoot above 1.5 between 1 and 3
        let top = (0..=2000).map(|i| p.eval(1.0 + i as f64 * 1e-3)).fold(f64::MIN, f64::max);
        assert!(top <= 1.5 + 1e-12, "overshoot {top}");
    }

    #[test]
    fn monotone_data_give_a_monotone_curve_even_with_steps() {
        // a step that a natural cubic spline would overshoot
        let p = Pchip::new([0.0, 1.0, 2.0, 3.0, 4.0, 5.0], [0.0, 0.0, 0.1, 5.0, 5.1, 5.1]);
        let mut prev = p.eval(-1.0);
        for i in 0..=6000 {
            let v = p.eval(-0.5 + i as f64 * 1e-3);
            assert!(v >= prev - 1e-12, "not monotone at {}", -0.5 + i as f64 * 1e-3);
            prev = v;
        }
        assert!((sqrt(10.0) - 10f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn one_basis_serves_every_table_on_the_grid_bit_for_bit() {
        let x = [-4.0, -2.0, 0.0, 2.0, 4.0, 6.0];
        let (p, q) = (Pchip::new(x, [0.0, 1.0, 1.5, 1.4, 3.0, -0.0]), Pchip::new(x, [-0.0, 2.0, -1.0, 0.3, 0.3, 7.0]));
        assert_eq!(p.nodes(), q.nodes());
        for i in 0..=1300 {
            let a = -5.0 + i as f64 * 0.01;
            for a in [a, a.next_up(), a.next_down()] {
                let b = p.basis(a);
                assert_eq!(q.eval_basis(&b).to_bits(), q.eval(a).to_bits(), "{a}");
                assert_eq!(p.eval_basis(&b).to_bits(), p.eval(a).to_bits(), "{a}");
            }
        }
        assert_eq!(q.eval(f64::NAN).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn reproduces_a_straight_line_exactly() {
        let p = Pchip::new([-4.0, -2.0, 0.0, 2.0], [1.0, 2.0, 3.0, 4.0]);
        for i in 0..=60 {
            let x = -4.0 + i as f64 * 0.1;
            assert!((p.eval(x) - (3.0 + 0.5 * x)).abs() < 1e-14);
        }
    }
}
