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
        if s.a.iter().flatten().chain(&s.b).chain(s.c.iter().flatten()).any(|v| !v.is_finite()) {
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

/// How a continuous filter is turned into a recursion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Discretisation {
    /// Matrix exponential + Van Loan noise covariance (exact at the samples).
    #[default]
    Exact,
    /// Bilinear (Tustin) transform, one noise draw per step.
    Tustin,
}

/// Largest number of states of one discretised system (one noise source).
pub const MAX_STATES: usize = 8;
/// Largest number of outputs of one discretised system.
pub const MAX_OUTPUTS: usize = 4;

/// A discretised shaping system with its state; stepping, discretising and retuning
/// allocate nothing (fixed-size storage, at most [`MAX_STATES`] states and
/// [`MAX_OUTPUTS`] outputs).
#[derive(Debug, Clone)]
pub struct DiscreteShaping {
    n: usize,
    r: usize,
    m: usize,
    /// Φ, row-major with row stride MAX_STATES.
    phi: [f64; MAX_STATES * MAX_STATES],
    /// G, row-major with row stride MAX_STATES (n × r used).
    g: [f64; MAX_STATES * MAX_STATES],
    /// C, row-major with row stride MAX_STATES (m × n used).
    c: [f64; MAX_OUTPUTS * MAX_STATES],
    x: [f64; MAX_STATES],
    /// Lower Cholesky factor S of the stationary state covariance P = S Sᵀ (stride
    /// MAX_STATES).
    chol_p: [f64; MAX_STATES * MAX_STATES],
    /// P (stride MAX_STATES).
    p: [f64; MAX_STATES * MAX_STATES],
}

/// Φ, G (n × r), r, P and its Cholesky factor, row-major with stride MAX_STATES.
struct Discretised {
    phi: [f64; MAX_STATES * MAX_STATES],
    g: [f64; MAX_STATES * MAX_STATES],
    r: usize,
    p: [f64; MAX_STATES * MAX_STATES],
    chol_p: [f64; MAX_STATES * MAX_STATES],
}

/// Stationary covariance of `x_{k+1} = Φ x_k + w_k`, `E[w wᵀ] = Q`, by Smith's doubling
/// (`P ← P + A P Aᵀ`, `A ← A²` until A vanishes; for the exact discretisation this is the
/// continuous P of `A P + P Aᵀ + b bᵀ = 0`).
fn discrete_lyapunov<const N: usize>(phi: SMatrix<f64, N, N>, q: SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let mut a = phi;
    let mut p = q;
    for _ in 0..80 {
        p += a * p * a.transpose();
        a = a * a;
        if a.amax() < 1e-18 {
            break;
        }
    }
    (p + p.transpose()) * 0.5
}

/// Lower Cholesky factor of a positive **semi**-definite covariance: a pivot whose
/// remaining variance is below 1e-10 of its diagonal entry (a state that is, to 1e-5 in
/// standard deviation, a combination of the earlier ones — as in a group whose q filter
/// contains a copy of the w filter) gets a zero column. A plain Cholesky factor of such a
/// matrix has entries of order `1/√(round-off)`, and `x = S η` then reproduced P only to
/// `|S|² ε` — the frozen states of 40–150 σ (and more) at zero airspeed.
fn cholesky_lower<const N: usize>(p: SMatrix<f64, N, N>) -> Result<SMatrix<f64, N, N>> {
    if p.iter().any(|v| !v.is_finite()) {
        return Err(Error::Invalid("shaping filter has a non-finite stationary covariance (its time constant L/V is extreme against the time step: check the length scale, the airspeed and the time step)".into()));
    }
    let mut l = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let d = p[(j, j)] - (0..j).map(|k| l[(j, k)] * l[(j, k)]).sum::<f64>();
        if p[(j, j)] < 0.0 || d < -1e-8 * p[(j, j)].abs().max(f64::MIN_POSITIVE) {
            return Err(Error::Invalid("shaping filter has an indefinite stationary covariance (its time constant L/V is extreme against the time step: check the length scale, the airspeed and the time step)".into()));
        }
        if d <= 1e-10 * p[(j, j)] {
            continue;
        }
        let djj = d.sqrt();
        l[(j, j)] = djj;
        for i in j + 1..N {
            l[(i, j)] = (p[(i, j)] - (0..j).map(|k| l[(i, k)] * l[(j, k)]).sum::<f64>()) / djj;
        }
    }
    Ok(l)
}

/// Copy an N × C static matrix into fixed storage with row stride MAX_STATES.
fn strided<const N: usize, const C: usize>(m: &SMatrix<f64, N, C>) -> [f64; MAX_STATES * MAX_STATES] {
    let mut v = [0.0; MAX_STATES * MAX_STATES];
    for i in 0..N {
        for j in 0..C {
            v[i * MAX_STATES + j] = m[(i, j)];
        }
    }
    v
}

/// Discretise `sys` with N = sys.n states on stack matrices (`$m` = 2N for Van Loan's
/// block matrix): one arm per size, so every matrix has its exact static size.
macro_rules! discretise_sized {
    ($sys:expr, $dt:expr, $method:expr, $($n:literal => $m:literal),*) => {
        match $sys.n {
            $($n => {
                const N: usize = $n;
                let (sys, dt): (&FixedStateSpace, f64) = ($sys, $dt);
                let a = SMatrix::<f64, N, N>::from_fn(|i, j| sys.a[i][j]);
                let b = SVector::<f64, N>::from_fn(|i, _| sys.b[i]);
                let mut g = SMatrix::<f64, N, N>::zeros();
                let (phi, r) = match $method {
                    Discretisation::Exact => {
                        // Van Loan's block exponential holds e^{−AΔt}, which grows like
                        // e^{|λ|Δt}: Q = Φ F12 then cancels catastrophically (the coarse-step
                        // blow-ups, w of 1e22 m/s at ‖A‖Δt ≈ 100) or overflows. So: Van Loan
                        // on h = Δt/2^k with ‖A‖h ≤ 1/2, then k doublings
                        // Φ_{2h} = Φ_h², Q_{2h} = Q_h + Φ_h Q_h Φ_hᵀ (sums of positive
                        // semi-definite terms: no cancellation, exact in exact arithmetic).
                        let norm = a.abs().row_sum().max() * dt;
                        let k = if norm > 0.5 { (norm / 0.5).log2().ceil().min(1100.0) as i32 } else { 0 };
                        let h = dt / 2f64.powi(k);
                        let mut m = SMatrix::<f64, $m, $m>::zeros();
                        for i in 0..N {
                            for j in 0..N {
                                m[(i, j)] = -a[(i, j)] * h;
                                m[(i, N + j)] = b[i] * b[j] * h;
                                m[(N + i, N + j)] = a[(j, i)] * h;
                            }
                        }
                        let e = m.exp();
                        let f12: SMatrix<f64, N, N> = e.fixed_view::<N, N>(0, N).into_owned();
                        let f22: SMatrix<f64, N, N> = e.fixed_view::<N, N>(N, N).into_owned();
                        let mut phi = f22.transpose();
                        let mut q = phi * f12;
                        for _ in 0..k {
                            q += phi * q * phi.transpose();
                            phi = phi * phi;
                        }
                        if phi.iter().chain(q.iter()).any(|v| !v.is_finite()) {
                            return Err(Error::Invalid(format!(
                                "the exact discretisation of a shaping filter is not finite (‖A‖Δt = {norm:e})"
                            )));
                        }
                        let q = (q + q.transpose()) * 0.5;
                        // G with G Gᵀ = Q from the symmetric eigen-decomposition, keeping every
                        // direction of positive variance (dropping those below 1e-15 of the
                        // largest lost up to 6 % of q's variance at V = 0.1 m/s, Δt = 1 s: a
                        // small but slowly decaying direction accumulates)
                        let eig = q.symmetric_eigen();
                        let mut k = 0;
                        for i in 0..N {
                            if eig.eigenvalues[i] > 0.0 {
                                let s = eig.eigenvalues[i].sqrt();
                                for row in 0..N {
                                    g[(row, k)] = eig.eigenvectors[(row, i)] * s;
                                }
                                k += 1;
                            }
                        }
                        (phi, k.max(1))
                    }
                    Discretisation::Tustin => {
                        let i = SMatrix::<f64, N, N>::identity();
                        let left = (i - a * (dt / 2.0))
                            .try_inverse()
                            .ok_or_else(|| Error::Invalid("Tustin transform is singular for this step".into()))?;
                        let phi = left * (i + a * (dt / 2.0));
                        let gb = left * b * dt.sqrt();
                        for row in 0..N {
                            g[(row, 0)] = gb[row];
                        }
                        (phi, 1)
                    }
                };
                let p = discrete_lyapunov(phi, g * g.transpose());
                let chol = cholesky_lower(p)?;
                Ok(Discretised { phi: strided(&phi), g: strided(&g), r, p: strided(&p), chol_p: strided(&chol) })
            })*
            n => Err(Error::Invalid(format!("a shaping system may have 1 to {MAX_STATES} states (got {n})"))),
        }
    };
}

fn discretise(sys: &FixedStateSpace, dt: f64, method: Discretisation) -> Result<Discretised> {
    discretise_sized!(sys, dt, method, 1 => 2, 2 => 4, 3 => 6, 4 => 8, 5 => 10, 6 => 12, 7 => 14, 8 => 16)
}

impl DiscreteShaping {
    /// Discretise `ss` with step `dt_s` (> 0, finite).
    pub fn new(ss: &StateSpace, dt_s: f64, method: Discretisation) -> Result<Self> {
        Self::from_fixed(&FixedStateSpace::from_dynamic(ss)?, dt_s, method)
    }

    /// Discretise the fixed-storage `sys` with step `dt_s` (> 0, finite). Allocates
    /// nothing.
    pub fn from_fixed(sys: &FixedStateSpace, dt_s: f64, method: Discretisation) -> Result<Self> {
        crate::error::require_positive("dt_s", dt_s, "finite and > 0 s")?;
        let d = discretise(sys, dt_s, method)?;
        let mut c = [0.0; MAX_OUTPUTS * MAX_STATES];
        for i in 0..sys.m {
            c[i * MAX_STATES..i * MAX_STATES + sys.n].copy_from_slice(&sys.c[i][..sys.n]);
        }
        Ok(Self { n: sys.n, r: d.r, m: sys.m, phi: d.phi, g: d.g, c, x: [0.0; MAX_STATES], chol_p: d.chol_p, p: d.p })
    }

    /// Draw the state from the stationary distribution, `x = S η`.
    pub fn initialise_stationary(&mut self, rng: &mut NoiseRng) {
        let mut z = [0.0; MAX_STATES];
        for v in z.iter_mut().take(self.n) {
            *v = standard_normal(rng);
        }
        self.x = self.times_chol(&z);
    }

    /// `S z` (S lower triangular).
    fn times_chol(&self, z: &[f64; MAX_STATES]) -> [f64; MAX_STATES] {
        let mut x = [0.0; MAX_STATES];
        for (i, xi) in x.iter_mut().enumerate().take(self.n) {
            *xi = (0..=i).map(|j| self.chol_p[i * MAX_STATES + j] * z[j]).sum();
        }
        x
    }

    /// Re-discretise for a new system or step, mapping the state through normalised
    /// coordinates so that its distribution stays stationary (`x' = S' S⁻¹ x`).
    pub fn retune(&mut self, ss: &StateSpace, dt_s: f64, method: Discretisation) -> Result<()> {
        self.retune_fixed(&FixedStateSpace::from_dynamic(ss)?, dt_s, method)
    }

    /// [`DiscreteShaping::retune`] for a fixed-storage system. Allocates nothing.
    pub fn retune_fixed(&mut self, sys: &FixedStateSpace, dt_s: f64, method: Discretisation) -> Result<()> {
        let mut next = Self::from_fixed(sys, dt_s, method)?;
        if next.n == self.n {
            // z = S⁻¹ x by forward substitution (a zero pivot maps to zero)
            let mut z = [0.0; MAX_STATES];
            for i in 0..self.n {
                let s = self.x[i] - (0..i).map(|j| self.chol_p[i * MAX_STATES + j] * z[j]).sum::<f64>();
                let d = self.chol_p[i * MAX_STATES + i];
                z[i] = if d != 0.0 { s / d } else { 0.0 };
            }
            next.x = next.times_chol(&z);
        }
        *self = next;
        Ok(())
    }

    /// Advance one step with fresh noise from `rng`. Allocates nothing.
    #[inline]
    pub fn step(&mut self, rng: &mut NoiseRng) {
        // Fixed-size kernels for the common small systems (the loops unroll).
        match self.n {
            1 => self.step_fixed::<1>(rng),
            2 => self.step_fixed::<2>(rng),
            3 => self.step_fixed::<3>(rng),
            4 => self.step_fixed::<4>(rng),
            5 => self.step_fixed::<5>(rng),
            6 => self.step_fixed::<6>(rng),
            7 => self.step_fixed::<7>(rng),
            _ => self.step_fixed::<MAX_STATES>(rng),
        }
    }

    /// `x ← Φ x + G η` for `N ≥ n` (rows and columns beyond n are zero in the fixed
    /// storage, and so are the draws beyond the noise dimension r).
    #[inline(always)]
    fn step_fixed<const N: usize>(&mut self, rng: &mut NoiseRng) {
        const S: usize = MAX_STATES;
        let mut eta = [0.0; N];
        for e in eta.iter_mut().take(self.r) {
            *e = standard_normal(rng);
        }
        let mut xn = [0.0; N];
        for (i, out) in xn.iter_mut().enumerate() {
            let mut s = 0.0;
            for j in 0..N {
                s += self.phi[i * S + j] * self.x[j] + self.g[i * S + j] * eta[j];
            }
            *out = s;
        }
        self.x[..N].copy_from_slice(&xn);
    }

    /// Output `i` for the current state.
    #[inline]
    pub fn output(&self, i: usize) -> f64 {
        let n = self.n;
        let row = &self.c[i * MAX_STATES..i * MAX_STATES + n];
        row.iter().zip(&self.x[..n]).map(|(a, b)| a * b).sum()
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.m
    }

    /// Number of normal draws per step.
    pub fn noise_dimension(&self) -> usize {
        self.r
    }

    /// Exact covariance between output `i` at step k and output `j` at step k + `lag` of the
    /// stationary recursion: `C_j Φ^lag P C_iᵀ`.
    pub fn autocovariance(&self, i: usize, j: usize, lag: usize) -> f64 {
        let at = |m: &[f64; MAX_STATES * MAX_STATES], r: usize, c: usize| m[r * MAX_STATES + c];
        let c = DMatrix::from_fn(self.m, self.n, |i, j| self.c[i * MAX_STATES + j]);
        let phi = DMatrix::from_fn(self.n, self.n, |r, c| at(&self.phi, r, c));
        let mut pk = DMatrix::from_fn(self.n, self.n, |r, c| at(&self.p, r, c));
        for _ in 0..lag {
            pk = &phi * pk;
        }
        (c.row(j) * pk * c.row(i).transpose())[(0, 0)]
    }
}

/// Unit-σ transfer functions of the MIL-F-8785C shaping filters for unit-intensity noise
/// (docs/models.md §2.3, the √π of the specification's intensity-π noise folded into the gain). `t`
/// is `L/V` (s), `v` the airspeed (m/s), `b` the span (m). Each returns a
/// [`TransferFunction`] (ascending powers of s, fixed storage: no allocation).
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::TurbulenceScales;
    use crate::rng::stream;
    use crate::spectra::{Component, Spectra1d, integrate_0_inf};
    use std::f64::consts::PI;

    fn ss(tf: TransferFunction) -> StateSpace {
        StateSpace::from_transfer_function(tf.num(), tf.den()).unwrap()
    }

    /// docs/verification.md, check 9: Lyapunov variance of the Dryden filters with unit σ is 1; the u AR(1)
    /// coefficients at V = 77 m/s, L = 300 m, Δt = 0.02 s are a = 0.99487982 and
    /// gain 0.10106505.
    #[test]
    fn dryden_filters_have_unit_variance_and_the_ar1_coefficients() {
        let t = 300.0 / 77.0;
        for f in [tf::dryden_u(t), tf::dryden_vw(t)] {
            assert!((ss(f).output_covariance().unwrap()[(0, 0)] - 1.0).abs() < 1e-12);
        }
        let d = DiscreteShaping::new(&ss(tf::dryden_u(t)), 0.02, Discretisation::Exact).unwrap();
        let c = d.c[0];
        assert_eq!(d.noise_dimension(), 1);
        assert!((d.phi[0] - 0.99487982).abs() < 1e-8);
        // output gain per unit normal = c·g
        assert!(((c * d.g[0]).abs() - 0.10106505).abs() < 1e-8, "{}", c * d.g[0]);
    }

    /// docs/verification.md, check 14: the von Kármán rational approximations: variances 0.9687 and 0.9623 σ²,
    /// PSD ratios to the exact spectra at ΩL = 0.1, 1, 3, 10.
    #[test]
    fn von_karman_approximations() {
        let (l, v) = (300.0, 77.0);
        let t = l / v;
        let u = ss(tf::von_karman_u(t));
        let w = ss(tf::von_karman_vw(t));
        assert!((u.output_covariance().unwrap()[(0, 0)] - 0.9687).abs() < 1e-3);
        assert!((w.output_covariance().unwrap()[(0, 0)] - 0.9623).abs() < 1e-3);
        let vk = Spectra1d::von_karman(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
        let ratios_u = [1.0011, 1.0069, 0.9698, 1.0180];
        let ratios_w = [1.0030, 1.0058, 0.9835, 0.9742];
        for (k, ol) in [0.1, 1.0, 3.0, 10.0].iter().enumerate() {
            let om = ol / l; // rad/m
            let omega = om * v; // rad/s
            // One-sided temporal PSD per rad/s of a unit-intensity-driven filter: |H|²/π.
            let s_u = u.frequency_response(0, omega).norm_sqr() / PI;
            let s_w = w.frequency_response(0, omega).norm_sqr() / PI;
            let exact_u = vk.psd(Component::U, om) / v;
            let exact_w = vk.psd(Component::W, om) / v;
            assert!((s_u / exact_u - ratios_u[k]).abs() < 1e-3, "u at ΩL = {ol}: {}", s_u / exact_u);
            assert!((s_w / exact_w - ratios_w[k]).abs() < 1e-3, "w at ΩL = {ol}: {}", s_w / exact_w);
        }
    }

    /// The filters reproduce the MIL spectra exactly: |H(jω)|²/π = Φ(ω/V)/V for u, w, p, q,
    /// r, including the shared-noise products for q and r.
    #[test]
    fn frequency_responses_equal_the_spectra() {
        let (l, v, b) = (250.0, 70.0, 59.64);
        let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), b);
        let t = l / v;
        let cases = [
            (Component::U, tf::dryden_u(t)),
            (Component::W, tf::dryden_vw(t)),
            (Component::P, tf::roll(v, l, b)),
            (Component::Q, tf::rate_of(tf::dryden_vw(t), -1.0, v, 4.0 * b / (PI * v)).unwrap()),
            (Component::R, tf::rate_of(tf::dryden_vw(t), 1.0, v, 3.0 * b / (PI * v)).unwrap()),
        ];
        for (c, f) in cases {
            let s = ss(f);
            for omega in [1e-3, 0.05, 0.3, 1.0, 5.0, 30.0] {
                let got = s.frequency_response(0, omega).norm_sqr() / PI;
                let want = d.psd(c, omega / v) / v;
                assert!((got / want - 1.0).abs() < 1e-10, "{c:?} at ω = {omega}: {got} vs {want}");
            }
            // and the Lyapunov variance equals the spectral integral
            let var = s.output_covariance().unwrap()[(0, 0)];
            let int = integrate_0_inf(|om| d.psd(c, om));
            assert!((var / int - 1.0).abs() < 1e-6, "{c:?}: {var} vs {int}");
        }
    }

    /// Exact discretisation: the recursion's autocovariance at lag k equals the continuous
    /// correlation at kΔt (Dryden u: e^{−x/L}; w: (1 − x/2L)e^{−x/L}, x = VkΔt).
    #[test]
    fn exact_discretisation_reproduces_the_continuous_correlation() {
        let (l, v, dt) = (300.0, 77.0, 0.05);
        let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
        for (c, f) in [(Component::U, tf::dryden_u(l / v)), (Component::W, tf::dryden_vw(l / v))] {
            let f = DiscreteShaping::new(&ss(f), dt, Discretisation::Exact).unwrap();
            for lag in [0usize, 1, 5, 20, 78, 200] {
                let want = d.correlation(c, v * dt * lag as f64).unwrap();
                let got = f.autocovariance(0, 0, lag);
                assert!((got - want).abs() < 1e-10, "{c:?} lag {lag}: {got} vs {want}");
            }
        }
        // Tustin with noise scaled by √Δt through (I − AΔt/2)⁻¹ keeps the stationary
        // covariance exactly (Φ P Φᵀ − P = h L(AP + PAᵀ)Lᵀ = −Q), but not the correlation
        // at non-zero lags: close, not exact.
        let t = DiscreteShaping::new(&ss(tf::dryden_vw(l / v)), dt, Discretisation::Tustin).unwrap();
        assert!((t.autocovariance(0, 0, 0) - 1.0).abs() < 1e-12);
        let want = d.correlation(Component::W, v * dt * 20.0).unwrap();
        let err = (t.autocovariance(0, 0, 20) - want).abs();
        assert!(err > 1e-7 && err < 1e-2, "Tustin lag-20 error {err}");
    }

    /// The same, statistically, from a simulated record (and the stationary start): the
    /// sample autocorrelation of 2e5 samples is within 4 Bartlett standard errors of the
    /// theory (the estimator's bias (1 − k/N) is < 5e-4 here and neglected).
    #[test]
    fn simulated_record_matches_the_correlation() {
        let (l, v, dt) = (300.0, 77.0, 0.05);
        let mut f = DiscreteShaping::new(&ss(tf::dryden_vw(l / v)), dt, Discretisation::Exact).unwrap();
        let mut rng = stream(11, "filters/test");
        f.initialise_stationary(&mut rng);
        let n = 200_000;
        let x: Vec<f64> = (0..n)
            .map(|_| {
                f.step(&mut rng);
                f.output(0)
            })
            .collect();
        let r = crate::stats::autocorrelation(&x, 100).unwrap();
        let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
        let rho = |j: i64| d.correlation(Component::W, v * dt * j as f64).unwrap();
        let var0 = r[0];
        // Variance of a Gaussian process's sample variance: (2/N) Σ_j ρ_j² (σ = 1).
        let sum_rho2: f64 = (-2000..=2000).map(|j| rho(j).powi(2)).sum();
        let se_var = (2.0 * sum_rho2 / n as f64).sqrt();
        assert!((var0 - 1.0).abs() < 4.0 * se_var, "variance {var0} (SE {se_var})");
        for lag in [10usize, 40, 100] {
            let se = crate::stats::series::bartlett_standard_error(rho, lag as i64, n, 2000);
            let want = rho(lag as i64);
            let r = r[lag] / var0;
            assert!((r - want).abs() < 4.0 * se, "lag {lag}: {r} vs {want} (SE {se})");
        }
    }

    /// Retuning keeps a stationary state stationary: the ensemble variance of the output
    /// right after a change of time constant stays σ² (and jumps if the state were copied
    /// unmapped).
    #[test]
    fn retuning_keeps_the_variance() {
        let dt = 0.02;
        let (t1, t2) = (2.0, 6.0);
        let mut mapped = 0.0;
        let mut naive = 0.0;
        let runs = 4000;
        for k in 0..runs {
            let mut rng = stream(k, "filters/retune");
            let mut f = DiscreteShaping::new(&ss(tf::dryden_vw(t1)), dt, Discretisation::Exact).unwrap();
            f.initialise_stationary(&mut rng);
            f.step(&mut rng);
            let x_old = f.x;
            f.retune(&ss(tf::dryden_vw(t2)), dt, Discretisation::Exact).unwrap();
            mapped += f.output(0).powi(2);
            let g = DiscreteShaping::new(&ss(tf::dryden_vw(t2)), dt, Discretisation::Exact).unwrap();
            let y: f64 = (0..g.n).map(|j| g.c[j] * x_old[j]).sum();
            naive += y * y;
        }
        let (mapped, naive) = (mapped / runs as f64, naive / runs as f64);
        // SE of a variance estimate from 4000 Gaussian samples: √(2/4000) = 0.022.
        assert!((mapped - 1.0).abs() < 0.09, "mapped variance {mapped}");
        assert!((naive - 1.0).abs() > 0.2, "unmapped copy should jump: {naive}");
    }

    #[test]
    fn bad_filters_are_rejected() {
        assert!(StateSpace::from_transfer_function(&[1.0, 1.0], &[1.0, 1.0]).is_err());
        assert!(StateSpace::from_transfer_function(&[1.0], &[1.0, 0.0]).is_err());
        assert!(DiscreteShaping::new(&ss(tf::dryden_u(1.0)), 0.0, Discretisation::Exact).is_err());
        assert!(DiscreteShaping::new(&ss(tf::dryden_u(1.0)), f64::NAN, Discretisation::Exact).is_err());
    }
}
