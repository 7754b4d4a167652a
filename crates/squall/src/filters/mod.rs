//! Shaping filters: continuous state-space models of the gust spectra and their
//! discretisation.
//!
//! A shaping system is `dx = A x dt + b dW`, `y = C x`, driven by **one** white-noise
//! source of unit intensity (`E[n(t)n(t')] = δ(t − t')`). Several outputs may share the
//! source (Robinson & Reid 1990, M1: u_G with r1_G, w_G with p_G), so a system has one `b`
//! and several output rows.
//!
//! Discretisation (docs/models.md §2.3, "Exact discrete time"):
//! * [`Discretisation::Exact`]: `Φ = e^{AΔt}` and the noise covariance
//!   `Q = ∫₀^{Δt} e^{Aτ} b bᵀ e^{Aᵀτ} dτ` by Van Loan's method (*IEEE Trans. Autom. Control*
//!   23(3), 1978): with `M = [[−A, bbᵀ], [0, Aᵀ]]Δt` and `e^M = [[·, F12], [0, F22]]`,
//!   `Φ = F22ᵀ`, `Q = F22ᵀ F12`. Then `x_{k+1} = Φ x_k + G η_k` with `GGᵀ = Q`, η ~ N(0, I):
//!   the sampled process has exactly the continuous autocovariance at the sample lags.
//! * [`Discretisation::Tustin`]: bilinear transform with the noise sampled once per step,
//!   `x_{k+1} = (I − AΔt/2)⁻¹[(I + AΔt/2) x_k + b √Δt η_k]` (as in Yeager, NASA
//!   CR-1998-206937); accurate to O((Δt/T)²).
//!
//! Retuning (new airspeed, height or step) keeps the state's *normalised* coordinates:
//! with `P = S Sᵀ` the stationary state covariance (Cholesky), `x' = S' S⁻¹ x`, so a state
//! that was stationary stays stationary for the new filter — no jump in output variance.
//! Filters start from a draw of their stationary distribution (no warm-up transient).
//!
//! Discretising and retuning allocate nothing: transfer functions ([`TransferFunction`])
//! and systems ([`FixedStateSpace`]) live in fixed storage, and the matrix work (Van
//! Loan's exponential, the eigen-decomposition of Q, the stationary covariance by Smith's
//! doubling, its Cholesky factor) runs on nalgebra's stack matrices of the system's exact
//! size (1 to [`MAX_STATES`] states), so a simulator frame that retunes (airspeed or height
//! changed the scales) stays allocation-free.

use crate::error::{Error, Result};
use crate::rng::{NoiseRng, standard_normal};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use realfft::num_complex::Complex;

/// A continuous-time shaping system `dx = A x dt + b dW`, `y = C x` (unit-intensity noise).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix A (n × n), 1/s.
    pub a: DMatrix<f64>,
    /// Noise input b (n).
    pub b: DVector<f64>,
    /// Output matrix C (m × n).
    pub c: DMatrix<f64>,
}

/// Coefficients per polynomial of a [`TransferFunction`] (degree ≤ [`MAX_STATES`]).
const TF_CAP: usize = MAX_STATES + 1;

/// A rational transfer function `H(s) = (n0 + n1 s + …)/(d0 + d1 s + …)` in fixed storage
/// (ascending coefficients, degree at most [`MAX_STATES`]): `Copy`, built without
/// allocating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferFunction {
    num: [f64; TF_CAP],
    den: [f64; TF_CAP],
    num_len: usize,
    den_len: usize,
}

impl TransferFunction {
    /// From ascending coefficients (each at most `MAX_STATES + 1` long).
    pub fn new(num: &[f64], den: &[f64]) -> Result<Self> {
        if num.is_empty() || den.is_empty() || num.len() > TF_CAP || den.len() > TF_CAP {
            return Err(Error::Invalid(format!(
                "a transfer function has 1 to {TF_CAP} coefficients per polynomial (got {} and {})",
                num.len(),
                den.len()
            )));
        }
        let mut t = Self { num: [0.0; TF_CAP], den: [0.0; TF_CAP], num_len: num.len(), den_len: den.len() };
        t.num[..num.len()].copy_from_slice(num);
        t.den[..den.len()].copy_from_slice(den);
        Ok(t)
    }

    /// Numerator, ascending powers of s.
    pub fn num(&self) -> &[f64] {
        &self.num[..self.num_len]
    }

    /// Denominator, ascending powers of s.
    pub fn den(&self) -> &[f64] {
        &self.den[..self.den_len]
    }

    /// The numerator multiplied by `k`.
    pub fn scaled(mut self, k: f64) -> Self {
        self.num[..self.num_len].iter_mut().for_each(|v| *v *= k);
        self
    }

    /// `H(s) · p(s)/q(s)` (ascending coefficients); an error if a product's degree exceeds
    /// [`MAX_STATES`].
    pub fn times(&self, p: &[f64], q: &[f64]) -> Result<Self> {
        let mul = |a: &[f64], b: &[f64]| -> Result<([f64; TF_CAP], usize)> {
            let len = a.len() + b.len() - 1;
            if a.is_empty() || b.is_empty() || len > TF_CAP {
                return Err(Error::Invalid(format!("a transfer-function product of degree {} is too large", len - 1)));
            }
            let mut r = [0.0; TF_CAP];
            for (i, x) in a.iter().enumerate() {
                for (j, y) in b.iter().enumerate() {
                    r[i + j] += x * y;
                }
            }
            Ok((r, len))
        };
        let (num, num_len) = mul(self.num(), p)?;
        let (den, den_len) = mul(self.den(), q)?;
        Ok(Self { num, den, num_len, den_len })
    }
}

/// A shaping system `dx = A x dt + b dW`, `y = C x` in fixed storage (at most
/// [`MAX_STATES`] states and [`MAX_OUTPUTS`] outputs; entries beyond n and m are zero):
/// what the retunes build, without allocating. [`StateSpace`] is the dynamic form for
/// analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStateSpace {
    n: usize,
    m: usize,
    a: [[f64; MAX_STATES]; MAX_STATES],
    b: [f64; MAX_STATES],
    c: [[f64; MAX_STATES]; MAX_OUTPUTS],
}

impl FixedStateSpace {
    /// An all-zero system of n states and m outputs; an error unless 1 ≤ n ≤
    /// [`MAX_STATES`] and m ≤ [`MAX_OUTPUTS`].
    fn zeros(n: usize, m: usize) -> Result<Self> {
        if n == 0 || n > MAX_STATES || m > MAX_OUTPUTS {
            return Err(Error::Invalid(format!(
                "a shaping system may have 1 to {MAX_STATES} states and at most {MAX_OUTPUTS} outputs (got {n} and {m})"
            )));
        }
        Ok(Self { n, m, a: [[0.0; MAX_STATES]; MAX_STATES], b: [0.0; MAX_STATES], c: [[0.0; MAX_STATES]; MAX_OUTPUTS] })
    }

    /// Controllable canonical realisation of the strictly proper `tf`, balanced by the
    /// diagonal similarity `x'_i = τ^i x_i` with the filter's time scale
    /// `τ = |d_N/d_0|^{1/N}` (so every entry of A is of order 1/τ whatever the scale: the
    /// plain companion form of `1 + c_1 T s + … + c_N T^N s^N` has entries up to `1/T^N`,
    /// which at `T = L/V` of 1e-3 s or 1e4 s left the Van Loan exponential and the
    /// stationary covariance to round-off).
    pub fn from_transfer_function(tf: &TransferFunction) -> Result<Self> {
        let (num, den) = (tf.num(), tf.den());
        let n = den.len().saturating_sub(1);
        if n == 0 || num.len() > n || den[n] == 0.0 || den.iter().chain(num).any(|v| !v.is_finite()) {
            return Err(Error::Invalid(format!(
                "a shaping filter must be strictly proper with finite coefficients (numerator degree {}, denominator degree {n})",
                num.len().saturating_sub(1)
            )));
        }
        let dn = den[n];
        let tau = (dn / den[0]).abs().powf(1.0 / n as f64);
        let tau = if tau.is_finite() && tau > 0.0 { tau } else { 1.0 };
        // τ^k for k = 0..n
        let mut pw = [1.0; TF_CAP];
        for k in 1..=n {
            pw[k] = pw[k - 1] * tau;
        }
        let mut s = Self::zeros(n, 1)?;
        for i in 0..n - 1 {
            s.a[i][i + 1] = 1.0 / tau;
        }
        for j in 0..n {
            // −(d_j/d_N) τ^{n−1}/τ^j
            s.a[n - 1][j] = -den[j] / dn * pw[n - 1] / pw[j];
        }
        s.b[n - 1] = pw[n - 1];
        for (j, v) in num.iter().enumerate() {
            s.c[0][j] = v / dn / pw[j];
        }
        // the entries set above (the rest of the fixed storage is zero)
        let used = s.a[..n].iter().flat_map(|row| &row[..n]).chain(&s.b[..n]).chain(&s.c[0][..num.len()]);
        if used.clone().any(|v| !v.is_finite()) {
            return Err(Error::Invalid(format!(
                "a shaping filter's realisation overflows (time scale {tau:e} s): its coefficients are out of range"
            )));
        }
        Ok(s)
    }

    /// Several systems driven by the **same** noise source: block-diagonal A, stacked b,
    /// each output reading its own states; an error beyond [`MAX_STATES`] states or
    /// [`MAX_OUTPUTS`] outputs.
    pub fn sharing_noise(parts: &[FixedStateSpace]) -> Result<Self> {
        let n: usize = parts.iter().map(|p| p.n).sum();
        let m: usize = parts.iter().map(|p| p.m).sum();
        let mut s = Self::zeros(n, m)?;
        let (mut off, mut row) = (0, 0);
        for p in parts {
            for i in 0..p.n {
                s.a[off + i][off..off + p.n].copy_from_slice(&p.a[i][..p.n]);
                s.b[off + i] = p.b[i];
            }
            for r in 0..p.m {
                s.c[row + r][off..off + p.n].copy_from_slice(&p.c[r][..p.n]);
            }
            off += p.n;
            row += p.m;
        }
        Ok(s)
    }

    /// The single-output system `parent` with a second output, the MIL rate filter
    /// `sign (s/V)/(1 + τs)` applied to the parent's output (MIL-F-8785C q on w, r on v),
    /// as a cascade: one extra state `x_f' = (y − x_f)/τ`, rate `= sign (y − x_f)/(Vτ)`.
    /// A minimal realisation: the product transfer function realised next to its parent
    /// (sharing the noise) duplicated the parent's states, which made the group's stationary
    /// covariance singular and its Cholesky factor unbounded. An error if `parent` has more
    /// than one output or [`MAX_STATES`] states, or V, τ are not finite and > 0.
    pub fn with_rate_output(parent: &FixedStateSpace, sign: f64, v: f64, tau: f64) -> Result<Self> {
        if parent.m != 1 || !(v.is_finite() && v > 0.0 && tau.is_finite() && tau > 0.0) {
            return Err(Error::Invalid(format!(
                "a rate filter needs a single-output parent and V, τ > 0 (got {} outputs, V = {v} m/s, τ = {tau} s)",
                parent.m
            )));
        }
        let n = parent.n;
        let mut s = Self::zeros(n + 1, 2)?;
        for i in 0..n {
            s.a[i][..n].copy_from_slice(&parent.a[i][..n]);
            s.b[i] = parent.b[i];
            s.c[0][i] = parent.c[0][i];
            s.a[n][i] = parent.c[0][i] / tau;
            s.c[1][i] = sign * parent.c[0][i] / (v * tau);
        }
        s.a[n][n] = -1.0 / tau;
        s.c[1][n] = -sign / (v * tau);
        Ok(s)
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.n
    }

    /// The dynamic form (allocates: for analysis).
    pub fn to_dynamic(&self) -> StateSpace {
        StateSpace {
            a: DMatrix::from_fn(self.n, self.n, |i, j| self.a[i][j]),
            b: DVector::from_fn(self.n, |i, _| self.b[i]),
            c: DMatrix::from_fn(self.m, self.n, |i, j| self.c[i][j]),
        }
    }

    /// From the dynamic form; an error beyond [`MAX_STATES`] states or [`MAX_OUTPUTS`]
    /// outputs.
    pub fn from_dynamic(ss: &StateSpace) -> Result<Self> {
        let (n, m) = (ss.a.nrows(), ss.c.nrows());
        if ss.a.ncols() != n || ss.b.len() != n || ss.c.ncols() != n {
            return Err(Error::Invalid(format!(
                "inconsistent shaping system: A is {}×{}, b has {} rows, C has {} columns",
                n,
                ss.a.ncols(),
                ss.b.len(),
                ss.c.ncols()
            )));
        }
        let mut s = Self::zeros(n, m)?;
        for i in 0..n {
            for j in 0..n {
                s.a[i][j] = ss.a[(i, j)];
            }
            s.b[i] = ss.b[i];
        }
        for i in 0..m {
            for j in 0..n {
                s.c[i][j] = ss.c[(i, j)];
            }
        }
        Ok(s)
    }
}

impl StateSpace {
    /// Controllable canonical realisation of the strictly proper
    /// `H(s) = (n0 + n1 s + …)/(d0 + d1 s + … + d_N s^N)` (ascending coefficients, N ≤
    /// [`MAX_STATES`]).
    pub fn from_transfer_function(num: &[f64], den: &[f64]) -> Result<Self> {
        Ok(FixedStateSpace::from_transfer_function(&TransferFunction::new(num, den)?)?.to_dynamic())
    }

    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// Stationary state covariance P: `A P + P Aᵀ + b bᵀ = 0` (Kronecker form, LU).
    pub fn stationary_covariance(&self) -> Result<DMatrix<f64>> {
        let n = self.states();
        let i = DMatrix::<f64>::identity(n, n);
        let k = self.a.kronecker(&i) + i.kronecker(&self.a);
        let bb = &self.b * self.b.transpose();
        let rhs = DVector::from_iterator(n * n, bb.iter().map(|v| -v));
        let sol = k
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::Invalid("shaping filter is not stable (singular Lyapunov equation) (its time constant L/V is extreme against the time step: check the length scale, the airspeed and the time step)".into()))?;
        let p = DMatrix::from_column_slice(n, n, sol.as_slice());
        Ok((&p + p.transpose()) * 0.5)
    }

    /// Stationary output covariance `C P Cᵀ`.
    pub fn output_covariance(&self) -> Result<DMatrix<f64>> {
        let p = self.stationary_covariance()?;
        Ok(&self.c * p * self.c.transpose())
    }

    /// Frequency response of output `row` at ω (rad/s): `C (jωI − A)⁻¹ b`.
    pub fn frequency_response(&self, row: usize, omega_rad_s: f64) -> Complex<f64> {
        let n = self.states();
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let d = if i == j { Complex::new(0.0, omega_rad_s) } else { Complex::new(0.0, 0.0) };
            d - Complex::new(self.a[(i, j)], 0.0)
        });
        let b = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(self.b[i], 0.0));
        let x = m.lu().solve(&b).unwrap_or_else(|| DVector::zeros(n));
        (0..n).map(|j| x[j] * self.c[(row, j)]).sum()
    }
}

/// Unit-σ transfer functions of the MIL-F-8785C shaping filters for unit-intensity noise
/// (docs/models.md §2.3, the √π of the specification's intensity-π noise folded into the gain). `t`
/// is `L/V` (s), `v` the airspeed (m/s), `b` the span (m). Each returns a
/// [`TransferFunction`] (ascending powers of s, fixed storage: no allocation). Public as
/// the specification's filters themselves, the reference a user checks their own
/// discretisation or another tool's filters against (squall's tests do).
pub mod tf {
    use super::{TF_CAP, TransferFunction};
    use std::f64::consts::PI;

    /// A transfer function from at most four coefficients per polynomial (the built-in
    /// filters; infallible).
    fn of<const A: usize, const B: usize>(num: [f64; A], den: [f64; B]) -> TransferFunction {
        const { assert!(A <= TF_CAP && B <= TF_CAP && A > 0 && B > 0) };
        let mut t = TransferFunction { num: [0.0; TF_CAP], den: [0.0; TF_CAP], num_len: A, den_len: B };
        t.num[..A].copy_from_slice(&num);
        t.den[..B].copy_from_slice(&den);
        t
    }

    /// Dryden u: `√(2T)/(1 + T s)`.
    pub fn dryden_u(t: f64) -> TransferFunction {
        of([(2.0 * t).sqrt()], [1.0, t])
    }
    /// Dryden v, w: `√T (1 + √3 T s)/(1 + T s)²`.
    pub fn dryden_vw(t: f64) -> TransferFunction {
        let k = t.sqrt();
        of([k, k * 3f64.sqrt() * t], [1.0, 2.0 * t, t * t])
    }
    /// von Kármán u, rational approximation (MathWorks Aerospace Blockset):
    /// `√(2T)(1 + 0.25T s)/(1 + 1.357T s + 0.1987T² s²)` (variance 0.9687 σ²).
    pub fn von_karman_u(t: f64) -> TransferFunction {
        let k = (2.0 * t).sqrt();
        of([k, k * 0.25 * t], [1.0, 1.357 * t, 0.1987 * t * t])
    }
    /// von Kármán v, w, rational approximation:
    /// `√T (1 + 2.7478T s + 0.3398T² s²)/(1 + 2.9958T s + 1.9754T² s² + 0.1539T³ s³)`
    /// (variance 0.9623 σ²).
    pub fn von_karman_vw(t: f64) -> TransferFunction {
        let k = t.sqrt();
        of([k, k * 2.7478 * t, k * 0.3398 * t * t], [1.0, 2.9958 * t, 1.9754 * t * t, 0.1539 * t * t * t])
    }
    /// Dryden p for σw = 1: `√(0.8π/V) (π/(4b))^{1/6} / (Lw^{1/3}(1 + (4b/(πV)) s))`.
    pub fn roll(v: f64, lw: f64, b: f64) -> TransferFunction {
        let k = (0.8 * PI / v).sqrt() * (PI / (4.0 * b)).powf(1.0 / 6.0) / lw.powf(1.0 / 3.0);
        of([k], [1.0, 4.0 * b / (PI * v)])
    }
    /// `∓(s/V)/(1 + τ s)` applied to a parent: q uses sign −1 and τ = 4b/(πV) on w; r uses
    /// sign +1 and τ = 3b/(πV) on v. An error only if the parent's degree is already
    /// [`super::MAX_STATES`].
    pub fn rate_of(parent: TransferFunction, sign: f64, v: f64, tau: f64) -> crate::error::Result<TransferFunction> {
        parent.times(&[0.0, sign / v], &[1.0, tau])
    }
}

mod discrete;
pub use discrete::*;

#[cfg(test)]
mod tests;
