//! Discretisation of the shaping systems and the discrete recursion ([`DiscreteShaping`]).

use super::*;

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
    pub(super) n: usize,
    pub(super) r: usize,
    /// Normal draws per step: n for the exact discretisation, 1 for Tustin — fixed by the
    /// method and the size, never by `r`, so that the stream's position after k steps does
    /// not depend on whether round-off kept a direction of tiny variance (the draws beyond
    /// r meet zero columns of G).
    pub(super) draws: usize,
    pub(super) m: usize,
    /// Φ, row-major with row stride MAX_STATES.
    pub(super) phi: [f64; MAX_STATES * MAX_STATES],
    /// G, row-major with row stride MAX_STATES (n × r used).
    pub(super) g: [f64; MAX_STATES * MAX_STATES],
    /// C, row-major with row stride MAX_STATES (m × n used).
    pub(super) c: [f64; MAX_OUTPUTS * MAX_STATES],
    pub(super) x: [f64; MAX_STATES],
    /// Lower Cholesky factor S of the stationary state covariance P = S Sᵀ (stride
    /// MAX_STATES).
    pub(super) chol_p: [f64; MAX_STATES * MAX_STATES],
    /// P (stride MAX_STATES).
    pub(super) p: [f64; MAX_STATES * MAX_STATES],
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

/// Eigenvalues and eigenvectors (columns) of a symmetric N × N matrix.
type Eigen<const N: usize> = (SVector<f64, N>, SMatrix<f64, N, N>);

/// G with G Gᵀ = Q (N × r, r ≥ 1 the number of directions of positive variance) from the
/// symmetric eigen-decomposition, keeping every direction of positive variance (dropping
/// those below 1e-15 of the largest lost up to 6 % of q's variance at V = 0.1 m/s,
/// Δt = 1 s: a small but slowly decaying direction accumulates).
///
/// The eigen-decomposition is accurate to round-off of the **largest** eigenvalue, so a
/// state whose variance is many orders below another's gets garbage: a rate filter's
/// cascade state of order σ next to parent states of order 1e-11 σ (the von Kármán w–q
/// group at V = 1e4 m/s, L = 1 m, Δt = 1e-4 s, whose states' variances span 1e20) had its
/// parent block of Q, 1e-23, replaced by round-off of 1e-20, and w came out at 0.76 σ².
/// So the factor is checked entry by entry against Q relative to its diagonal,
/// `|(G Gᵀ − Q)_ij| ≤ 1e-6 √(Q_ii Q_jj)` (far below any statistical resolution: a variance
/// to 1e-6 takes 1e12 samples), and if it fails, Q is factored equilibrated:
/// `Q = D Q̃ D` with `D = diag(√Q_ii)`, `G = D G̃` (the relative accuracy then no longer
/// depends on how the states are scaled; that case had a residual of 0.41). A Q that
/// passes keeps its plain factor bit for bit (the filters at ordinary scales, whose
/// residuals are 1e-16 to 1e-9: always equilibrating would move their samples by 1e-6
/// relative, by choosing another square root of the same Q, without making them better). `eig` is the symmetric eigen-decomposition (eigenvalues,
/// eigenvectors as columns) at the concrete size.
fn noise_factor<const N: usize>(
    q: SMatrix<f64, N, N>,
    eig: impl Fn(&SMatrix<f64, N, N>) -> Eigen<N>,
) -> (SMatrix<f64, N, N>, usize) {
    let plain = eigen_factor(&q, &eig);
    let scale = SVector::<f64, N>::from_fn(|i, _| q[(i, i)].max(0.0).sqrt());
    let residual = |g: &SMatrix<f64, N, N>| {
        let gg = g * g.transpose();
        (0..N)
            .flat_map(|i| (0..N).map(move |j| (i, j)))
            .map(|(i, j)| (gg[(i, j)] - q[(i, j)]).abs() / (scale[i] * scale[j]).max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max)
    };
    if residual(&plain.0) <= 1e-6 {
        return plain;
    }
    let d = scale.map(|s| if s > 0.0 { s } else { 1.0 });
    let qs = SMatrix::<f64, N, N>::from_fn(|i, j| q[(i, j)] / (d[i] * d[j]));
    let (gs, r) = eigen_factor(&qs, &eig);
    (SMatrix::<f64, N, N>::from_fn(|i, j| d[i] * gs[(i, j)]), r)
}

/// `G` from the eigen-decomposition `Q = V Λ Vᵀ`: the columns `v_i √λ_i` of the positive
/// eigenvalues, packed to the left; the number of columns (at least 1).
fn eigen_factor<const N: usize>(
    q: &SMatrix<f64, N, N>,
    eig: &impl Fn(&SMatrix<f64, N, N>) -> Eigen<N>,
) -> (SMatrix<f64, N, N>, usize) {
    let (values, vectors) = eig(q);
    let mut g = SMatrix::<f64, N, N>::zeros();
    let mut k = 0;
    for i in 0..N {
        if values[i] > 0.0 {
            let s = values[i].sqrt();
            for row in 0..N {
                g[(row, k)] = vectors[(row, i)] * s;
            }
            k += 1;
        }
    }
    (g, k.max(1))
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
                        let r;
                        (g, r) = noise_factor(q, |m| {
                            let e = m.symmetric_eigen();
                            (e.eigenvalues, e.eigenvectors)
                        });
                        (phi, r)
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
        let draws = match method {
            Discretisation::Exact => sys.n,
            Discretisation::Tustin => 1,
        };
        let (phi, g, chol_p, p) = (d.phi, d.g, d.chol_p, d.p);
        Ok(Self { n: sys.n, r: d.r, draws, m: sys.m, phi, g, c, x: [0.0; MAX_STATES], chol_p, p })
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
    /// storage, and so are G's columns beyond the noise dimension r, which the draws beyond
    /// r meet).
    #[inline(always)]
    fn step_fixed<const N: usize>(&mut self, rng: &mut NoiseRng) {
        const S: usize = MAX_STATES;
        let mut eta = [0.0; N];
        for e in eta.iter_mut().take(self.draws) {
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

    /// Number of directions of positive noise variance (the columns of G that are used);
    /// at most [`DiscreteShaping::draws_per_step`].
    pub fn noise_dimension(&self) -> usize {
        self.r
    }

    /// Number of normal draws per step: the number of states for the exact discretisation,
    /// 1 for Tustin, whatever [`DiscreteShaping::noise_dimension`] round-off left.
    pub fn draws_per_step(&self) -> usize {
        self.draws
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
