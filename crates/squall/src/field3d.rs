//! 3-D spectral turbulence boxes, M3 and M4 (Robinson & Reid 1990, Eqs. 8–14): a frozen
//! field of homogeneous isotropic von Kármán turbulence synthesised by FFT.
//!
//! `U(k) = G(k) N(k)` (Eq. 11) with `G Gᵀ = Φ` (Eq. 12), Φ the isotropic tensor of Eq. 9:
//! * **M3, uncorrelated** (Eq. 14, as Campbell NASA TP-2313): `G = diag(√Φ11, √Φ22, √Φ33)` —
//!   each component has its isotropic auto-spectrum, no cross-spectra;
//! * **M4, correlated** (Eq. 13): the lower-triangular Cholesky factor in closed form
//!   (model-spec.md §2.1), so the components carry the cross-correlations of Eq. 8 and
//!   `k·U = 0` (divergence-free).
//!
//! ## Discrete synthesis (model-spec.md §2.1)
//! Grid N1 × N2 × N3 with spacings Δ_j, wavenumbers `k_j = fftfreq(N_j, Δ_j)` (cycles/m),
//! `Δk_j = 1/(N_j Δ_j)`. Each mode gets `Û(k) = G(k) ẑ(k) √(Δk1 Δk2 Δk3)` with ẑ a complex
//! standard normal (E|ẑ|² = 1), and `u(x) = Σ_k Û(k) e^{2πi k·x}`. Then
//! `E[u_i(x) u_j(x + r)] = Σ_k Φ_ij(k) cos(2πk·r) Δk³` exactly — the captured variance
//! fraction is `Σ_k Φ_ii Δk³/σ²` ([`BoxPlan::expected_covariance`]).
//! The box is periodic; it is real because Û is Hermitian: only k3 ≥ 0 is stored (real-to-
//! complex layout) and on the k3 = 0 and k3 = Nyquist planes each mode and its partner
//! (−k1, −k2) are made exact conjugates (self-conjugate modes real). Skipping this step is
//! what makes a peer generator's variances drift with N3.
//!
//! ## Noise, determinism and parallelism
//! ẑ comes from one Xoshiro256++ stream per (k3 plane, x1 row), seeded by SplitMix64 from
//! the mixed seed and those indices. On the interior planes a mode draws one complex normal
//! per noise component it uses (two for M4, whose factor has rank 2 there; three for M3);
//! on the two Hermitian planes a row and its partner row (−k1) share one stream, so a mode
//! can take its partner's conjugate. Every mode's noise is fixed independently of
//! evaluation order, and the box is bit-identical for any thread count (rayon over x1
//! slabs and FFT lanes).
//!
//! ## Memory
//! The f32 output (12 bytes per point) holds the spectrum in place: each x1 slab of a
//! component first holds its interior half-spectrum, transformed along x2 and x1 in place,
//! then along x3 complex-to-real slab by slab. The k3 = 0 and Nyquist planes, real after
//! the 2-D transforms, are synthesised in three side planes (24/N3 bytes per point), and
//! the column FFTs gather at most N2·N3/16 columns at a time: about 12.9 bytes per point at
//! peak for N3 = 64 ([`BoxPlan::peak_bytes`]). The FFTs are single precision, the spectral
//! factor double (its fractional power single: see `FactorConstants::radial`).

use crate::error::{Error, Result, require_positive};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use crate::spectra::von_karman_energy;
use rayon::prelude::*;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// Which factorisation of Φ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxComponents {
    /// M4: lower-triangular Cholesky factor (Eq. 13).
    Correlated,
    /// M3: diagonal factor (Eq. 14).
    Uncorrelated,
}

/// The energy spectrum E(k) of the isotropic tensor `Φ_ij = E(k)/(4πk⁴)(k²δ_ij − k_i k_j)`
/// (Eq. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxSpectrum {
    /// von Kármán, Eq. 10 (the paper's M3/M4).
    #[default]
    VonKarman,
    /// Dryden: `E(k) = 16 σ² L x⁴/(1 + x²)³`, `x = 2πLk` (k in cycles/m), the isotropic
    /// energy spectrum whose 1-D longitudinal spectrum is the Dryden form
    /// `F11 = 2σ²L/(1 + (2πLk1)²)` (from `E = ½ k³ d/dk(k⁻¹ dE11/dk)`, the isotropic
    /// relation between E and the one-sided longitudinal spectrum E11; `∫₀^∞ E dk = 1.5 σ²`).
    Dryden,
}

impl BoxSpectrum {
    /// The MIL-F-8785C spectral form whose length scales go with this box spectrum.
    pub fn spectrum_form(self) -> crate::profile::SpectrumForm {
        match self {
            BoxSpectrum::VonKarman => crate::profile::SpectrumForm::VonKarman,
            BoxSpectrum::Dryden => crate::profile::SpectrumForm::Dryden,
        }
    }
}

/// E(k) of `spectrum` for the wavenumber magnitude `k_cyc_m` (cycles/m), σ (m/s) and L (m),
/// in m³/s² per (cycle/m); `∫₀^∞ E dk = 1.5 σ²` for both.
pub fn energy_spectrum(spectrum: BoxSpectrum, k_cyc_m: f64, sigma_m_s: f64, length_scale_m: f64) -> f64 {
    match spectrum {
        BoxSpectrum::VonKarman => von_karman_energy(k_cyc_m, sigma_m_s, length_scale_m),
        BoxSpectrum::Dryden => {
            let x2 = (2.0 * PI * length_scale_m * k_cyc_m).powi(2);
            16.0 * sigma_m_s * sigma_m_s * length_scale_m * x2 * x2 / (1.0 + x2).powi(3)
        }
    }
}

/// The 1-D spectra along x of the continuum, `(F11(k1), F22(k1))` (= F33), two-sided, in
/// m²/s² per (cycle/m), k1 in cycles/m: Φ_11 and Φ_22 integrated over k2 and k3.
/// von Kármán (model-spec.md §2.1): `F11 = 2σ²L/(1 + y²)^{5/6}`,
/// `F22 = σ²L(1 + (8/3)y²)/(1 + y²)^{11/6}`, `y = 2πaLk1`; Dryden: `F11 = 2σ²L/(1 + y²)`,
/// `F22 = σ²L(1 + 3y²)/(1 + y²)²`, `y = 2πLk1`.
pub fn one_dimensional_spectra(
    spectrum: BoxSpectrum,
    k1_cyc_m: f64,
    sigma_m_s: f64,
    length_scale_m: f64,
) -> (f64, f64) {
    let (s2, l) = (sigma_m_s * sigma_m_s, length_scale_m);
    match spectrum {
        BoxSpectrum::VonKarman => {
            let y2 = (2.0 * PI * crate::spectra::VON_KARMAN_A * l * k1_cyc_m).powi(2);
            (2.0 * s2 * l / (1.0 + y2).powf(5.0 / 6.0), s2 * l * (1.0 + 8.0 / 3.0 * y2) / (1.0 + y2).powf(11.0 / 6.0))
        }
        BoxSpectrum::Dryden => {
            let y2 = (2.0 * PI * l * k1_cyc_m).powi(2);
            (2.0 * s2 * l / (1.0 + y2), s2 * l * (1.0 + 3.0 * y2) / (1.0 + y2).powi(2))
        }
    }
}

/// What to synthesise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Points N1, N2, N3 (x north, y east, z down), each ≥ 2.
    pub n: [usize; 3],
    /// Spacings Δ1, Δ2, Δ3, m.
    pub spacing_m: [f64; 3],
    /// σ of the von Kármán spectrum (of the continuum; the box captures a fraction), m/s.
    pub sigma_m_s: f64,
    /// Length scale L, m.
    pub length_scale_m: f64,
    /// M3 or M4.
    pub components: BoxComponents,
    /// The energy spectrum (von Kármán unless set).
    #[serde(default)]
    pub spectrum: BoxSpectrum,
    /// Whether to average the spectral tensor over each wavenumber cell near the origin
    /// instead of sampling it at the cell centre (see [`BoxPlan`], "Low-wavenumber
    /// correction"): needed by boxes narrow across (width ~ L). [`LowWavenumberCorrection::Auto`]
    /// (the default) applies it wherever it changes a component's variance by more than
    /// [`AUTO_CORRECTION_THRESHOLD`] of σ².
    #[serde(default)]
    pub low_wavenumber_correction: LowWavenumberCorrection,
}

/// When a [`BoxPlan`] averages the tensor over the wavenumber cells near the origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LowWavenumberCorrection {
    /// Wherever the plain midpoint rule is off: the plan compares, over the cells near the
    /// origin, the cell-centre tensor with the cell average, and corrects when any
    /// component's variance differs by more than [`AUTO_CORRECTION_THRESHOLD`] σ².
    #[default]
    Auto,
    /// Always.
    On,
    /// Never (the plain synthesis: each cell takes the tensor at its centre).
    Off,
}

/// [`LowWavenumberCorrection::Auto`] corrects a box when the correction moves the variance
/// of any component by more than this fraction of σ².
pub const AUTO_CORRECTION_THRESHOLD: f64 = 0.01;

impl<'de> Deserialize<'de> for LowWavenumberCorrection {
    /// `"auto"`, `"on"`, `"off"`, or a boolean (`true` = on, `false` = off).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Flag(bool),
            Name(String),
        }
        match Repr::deserialize(d)? {
            Repr::Flag(true) => Ok(Self::On),
            Repr::Flag(false) => Ok(Self::Off),
            Repr::Name(n) => match n.as_str() {
                "auto" => Ok(Self::Auto),
                "on" => Ok(Self::On),
                "off" => Ok(Self::Off),
                other => Err(serde::de::Error::custom(format!(
                    "low-wavenumber correction \"{other}\": expected \"auto\", \"on\", \"off\", true or false"
                ))),
            },
        }
    }
}

impl BoxSpec {
    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        for (j, n) in self.n.iter().enumerate() {
            if *n < 2 || *n > 1 << 20 {
                return Err(Error::OutOfRange {
                    name: ["n1", "n2", "n3"][j],
                    value: *n as f64,
                    allowed: "an integer within [2, 1048576]",
                });
            }
        }
        for (j, d) in self.spacing_m.iter().enumerate() {
            crate::error::require_within(
                ["spacing_1_m", "spacing_2_m", "spacing_3_m"][j],
                *d,
                1e-3,
                1e5,
                "within [1e-3, 1e5] m",
            )?;
        }
        require_positive("sigma_m_s", self.sigma_m_s, "finite and > 0 m/s")?;
        crate::error::require_within("sigma_m_s", self.sigma_m_s, 0.0, 100.0, "within (0, 100] m/s")?;
        crate::error::require_within("length_scale_m", self.length_scale_m, 1e-2, 1e6, "within [0.01, 1e6] m")?;
        Ok(())
    }

    /// Total points.
    pub fn points(&self) -> u64 {
        self.n.iter().map(|&n| n as u64).product()
    }
}

/// `fftfreq` in cycles/m.
fn freq(i: usize, n: usize, d: f64) -> f64 {
    let m = if i <= (n - 1) / 2 { i as f64 } else { i as f64 - n as f64 };
    m / (n as f64 * d)
}

/// The spectral factor G(k) (k in cycles/m) with `G Gᵀ = Φ(k)` (the closed form of
/// model-spec.md §2.1 for M4, the diagonal of Eq. 14 for M3).
pub fn spectral_factor(
    k: [f64; 3],
    sigma_m_s: f64,
    length_scale_m: f64,
    components: BoxComponents,
    spectrum: BoxSpectrum,
) -> [[f64; 3]; 3] {
    let (k1, k2, k3) = (k[0], k[1], k[2]);
    let kk2 = k1 * k1 + k2 * k2 + k3 * k3;
    let mut g = [[0.0; 3]; 3];
    if kk2 == 0.0 {
        return g;
    }
    let f = energy_spectrum(spectrum, kk2.sqrt(), sigma_m_s, length_scale_m) / (4.0 * PI * kk2 * kk2);
    match components {
        BoxComponents::Uncorrelated => {
            for i in 0..3 {
                g[i][i] = (f * (kk2 - k[i] * k[i])).max(0.0).sqrt();
            }
        }
        BoxComponents::Correlated => {
            // model-spec.md §2.1 closed form
            let s = f.sqrt();
            let kk = kk2.sqrt();
            let q = (k2 * k2 + k3 * k3).sqrt();
            if q == 0.0 {
                g[1][1] = s * k1.abs();
                g[2][2] = s * k1.abs();
            } else if k3 == 0.0 {
                g[0][0] = s * q;
                g[1][0] = -s * k1 * k2 / q;
                g[2][1] = -s * kk;
            } else {
                g[0][0] = s * q;
                g[1][0] = -s * k1 * k2 / q;
                g[1][1] = s * k3.abs() * kk / q;
                g[2][0] = -s * k1 * k3 / q;
                g[2][1] = -s * k2 * k3.signum() * kk / q;
            }
        }
    }
    g
}

/// [`spectral_factor`] with the spectrum's constants hoisted out of the mode loop:
/// `√(E(k)/(4πk⁴)) = C (1 + c2 |k|²)^(−p)`, for von Kármán (Eq. 10) `p = 17/12`,
/// `C² = (110/9) σ² L (2πaL)⁴/(4π)`, `c2 = (2πaL)²`; for Dryden `p = 3/2`,
/// `C² = 16 σ² L (2πL)⁴/(4π)`, `c2 = (2πL)²`; so one power and no division by k⁴ per mode.
#[derive(Debug, Clone, Copy)]
struct FactorConstants {
    c: f64,
    c2: f64,
    components: BoxComponents,
    spectrum: BoxSpectrum,
}

impl FactorConstants {
    fn new(sigma_m_s: f64, length_scale_m: f64, components: BoxComponents, spectrum: BoxSpectrum) -> Self {
        let (t, e0) = match spectrum {
            BoxSpectrum::VonKarman => (2.0 * PI * crate::spectra::VON_KARMAN_A * length_scale_m, 110.0 / 9.0),
            BoxSpectrum::Dryden => (2.0 * PI * length_scale_m, 16.0),
        };
        let c2 = t * t;
        let c = (e0 * sigma_m_s * sigma_m_s * length_scale_m * c2 * c2 / (4.0 * PI)).sqrt();
        Self { c, c2, components, spectrum }
    }

    fn of(spec: &BoxSpec) -> Self {
        Self::new(spec.sigma_m_s, spec.length_scale_m, spec.components, spec.spectrum)
    }

    /// The parts of G that depend on k only through k1², k2², k3² (so a row shares them
    /// between ±k2), with `s = C (1 + c2|k|²)^(−17/12)` and `q = √(k2² + k3²)`: correlated
    /// `[s, |k|, q, s/q, 0, 0]`, uncorrelated `[s, 0, 0, √(|k|² − k1²), √(|k|² − k2²),
    /// √(|k|² − k3²)]`. The fractional power is taken in f32: its relative error (≤ 2e-7) is
    /// that of the f32 box it feeds, and f32 `powf` costs half the f64 one.
    #[inline(always)]
    fn radial(&self, k: [f64; 3]) -> [f64; 6] {
        let sq = [k[0] * k[0], k[1] * k[1], k[2] * k[2]];
        let kk2 = sq[0] + sq[1] + sq[2];
        if kk2 == 0.0 {
            return [0.0; 6];
        }
        let x = 1.0 + self.c2 * kk2;
        let s = match self.spectrum {
            // x^(−17/12) = x^(1/12) / (x √x): the fractional power in f32 (1/12 is nearly
            // exact in f32, so ln x times the exponent's rounding stays at 3e-8 even for
            // x ~ 1e6)
            BoxSpectrum::VonKarman => self.c * f64::from((x as f32).powf(1.0 / 12.0)) / (x * x.sqrt()),
            BoxSpectrum::Dryden => self.c / (x * x.sqrt()),
        };
        match self.components {
            BoxComponents::Uncorrelated => [
                s,
                0.0,
                0.0,
                (kk2 - sq[0]).max(0.0).sqrt(),
                (kk2 - sq[1]).max(0.0).sqrt(),
                (kk2 - sq[2]).max(0.0).sqrt(),
            ],
            BoxComponents::Correlated => {
                let q = (sq[1] + sq[2]).sqrt();
                [s, kk2.sqrt(), q, if q > 0.0 { s / q } else { 0.0 }, 0.0, 0.0]
            }
        }
    }

    /// G from k and its [`FactorConstants::radial`] parts.
    #[inline(always)]
    fn assemble(&self, k: [f64; 3], r: &[f64; 6]) -> [[f64; 3]; 3] {
        let (k1, k2, k3) = (k[0], k[1], k[2]);
        let mut g = [[0.0; 3]; 3];
        let s = r[0];
        if s == 0.0 {
            return g;
        }
        match self.components {
            BoxComponents::Uncorrelated => {
                for i in 0..3 {
                    g[i][i] = s * r[3 + i];
                }
            }
            BoxComponents::Correlated => {
                let (kk, q) = (r[1], r[2]);
                if q == 0.0 {
                    g[1][1] = s * k1.abs();
                    g[2][2] = s * k1.abs();
                } else {
                    let sq = r[3];
                    g[0][0] = s * q;
                    g[1][0] = -sq * k1 * k2;
                    if k3 == 0.0 {
                        g[2][1] = -s * kk;
                    } else {
                        g[1][1] = sq * k3.abs() * kk;
                        g[2][0] = -sq * k1 * k3;
                        g[2][1] = -sq * k2 * k3.signum() * kk;
                    }
                }
            }
        }
        g
    }

    #[inline(always)]
    fn factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        self.assemble(k, &self.radial(k))
    }

    /// The same spectrum with G multiplied by `factor` (the noise normalisation folded into
    /// the factor once per radial part instead of once per mode).
    fn scaled(self, factor: f64) -> Self {
        Self { c: self.c * factor, ..self }
    }
}

/// A synthesis plan: the grid, the spectrum and the FFT plans, built once.
///
/// ## Low-wavenumber correction
/// The plain synthesis gives each wavenumber cell the tensor at its centre times the cell
/// volume, `Φ(k) Δk1 Δk2 Δk3`. Where a box is narrow across (N2Δ2 or N3Δ3 of the order
/// of L), the cells near the origin are wide compared with |k| and Φ varies strongly over
/// them, so this midpoint rule is badly off: at N3 = 16, Δ = 20 m, L = 300 m the plain w
/// variance is 1.42 σ² (u: 0.88 σ²), where the continuum holds σ². With
/// [`BoxSpec::low_wavenumber_correction`] every cell whose centre lies within 4 Δk_max of
/// the origin (Δk_max the largest cell side) takes instead the tensor averaged over the
/// cell, `Φ̄ = (1/Δk³) ∫_cell Φ d³k` (a midpoint rule with points 0.05/L apart along
/// every axis, at most 32 per axis), factored by Cholesky (M4: Φ̄ has full rank, so those cells draw three complex
/// normals and are divergence-free only on average) or by square roots of its diagonal
/// (M3). The discrete variance then approaches the band-limited integral of Φ whatever the
/// box's width, the k = 0 cell included (a narrow box's mean is itself random). Mann (1998,
/// "Wind field simulation", Probabilistic Engineering Mechanics 13) discusses the same
/// low-wavenumber deficit of FFT boxes. Off by default: with it the interior M4 modes draw
/// three normals instead of two, and [`BoxPlan::expected_covariance`] uses Φ̄ too.
pub struct BoxPlan {
    spec: BoxSpec,
    /// The closed-form factor's constants.
    fc: FactorConstants,
    /// Cell sides Δk_j = 1/(N_j Δ_j), cycles/m.
    dk: [f64; 3],
    /// Cells with |k|² below this are averaged (0 without the correction).
    corrected_k2: f64,
    /// Whether the low-wavenumber correction is applied (after resolving `Auto`).
    corrected: bool,
    /// Index reach of the corrected region along each axis: |m_a| ≤ reach_a for
    /// k_a = m_a Δk_a.
    reach: [usize; 3],
    /// The averaged cells' factors, computed once (index [`BoxPlan::averaged_index`]);
    /// empty without the correction.
    averaged: Vec<[[f64; 3]; 3]>,
    /// Midpoint-rule points per axis for the cell average: 4 Δk_j/Δk_min (rounded up to a
    /// multiple of 4), so the sub-grid is as fine as Δk_min/4 along every axis.
    sub_points: [usize; 3],
    /// k2 of every i2, cycles/m.
    k2_axis: Vec<f64>,
    fft1: Arc<dyn rustfft::Fft<f32>>,
    fft2: Arc<dyn rustfft::Fft<f32>>,
    c2r3: Arc<dyn realfft::ComplexToReal<f32>>,
}

impl std::fmt::Debug for BoxPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BoxPlan").field("spec", &self.spec).finish_non_exhaustive()
    }
}

/// The master seed spread over all 64 bits (SplitMix64, a bijection) before it is combined
/// with structured keys (row and mode indices): XOR-ing the raw seed with a small row index
/// made seeds n and n ^ i share rows (seeds 0…23 reused each other's noise, found by the
/// odd-grid covariance test).
#[inline]
fn mix_seed(seed: u64) -> u64 {
    let mut s = seed;
    crate::rng::splitmix64(&mut s)
}

/// The noise stream of row (`i3`, `i1`) of the spectrum, `tag` telling the interior
/// planes from the Hermitian ones: Xoshiro256++ seeded by SplitMix64 from the mixed master
/// seed XOR the hashed row key.
fn row_stream(seed: u64, tag: u64, i3: usize, i1: usize) -> crate::rng::NoiseRng {
    use rand::SeedableRng;
    let key = ((i3 as u64) << 32 | i1 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut st = mix_seed(seed) ^ key ^ (tag << 48);
    let mut bytes = [0u8; 32];
    for ch in bytes.chunks_exact_mut(8) {
        ch.copy_from_slice(&crate::rng::splitmix64(&mut st).to_le_bytes());
    }
    crate::rng::NoiseRng::from_seed(bytes)
}

impl BoxPlan {
    /// Plan a box (FFT plans for the three axes).
    pub fn new(spec: BoxSpec) -> Result<Self> {
        spec.validate()?;
        let mut p = FftPlanner::<f32>::new();
        let fft1 = p.plan_fft_inverse(spec.n[0]);
        let fft2 = p.plan_fft_inverse(spec.n[1]);
        let c2r3 = RealFftPlanner::<f32>::new().plan_fft_inverse(spec.n[2]);
        let k2_axis = (0..spec.n[1]).map(|i| freq(i, spec.n[1], spec.spacing_m[1])).collect();
        let dk = [0, 1, 2].map(|a| 1.0 / (spec.n[a] as f64 * spec.spacing_m[a]));
        let dk_max = dk.iter().cloned().fold(0.0, f64::max);
        let h = 0.05 / spec.length_scale_m;
        let sub_points = dk.map(|d| (d / h).ceil().clamp(1.0, 32.0) as usize);
        let corrected_k2 = 16.0 * dk_max * dk_max;
        let reach = [0, 1, 2].map(|a| ((corrected_k2.sqrt() / dk[a]).ceil() as usize).min(spec.n[a] / 2));
        let mut plan = Self {
            spec,
            fc: FactorConstants::of(&spec),
            dk,
            corrected_k2,
            corrected: false,
            reach,
            averaged: Vec::new(),
            sub_points,
            k2_axis,
            fft1,
            fft2,
            c2r3,
        };
        if spec.low_wavenumber_correction == LowWavenumberCorrection::Off {
            plan.corrected_k2 = 0.0;
            return Ok(plan);
        }
        // the averaged cells, once (parallel over k1, in index order)
        let [r1, r2, r3] = reach.map(|r| r as isize);
        let averaged: Vec<Vec<[[f64; 3]; 3]>> = (-r1..=r1)
            .into_par_iter()
            .map(|m1| {
                let mut row = Vec::with_capacity(((2 * r2 + 1) * (2 * r3 + 1)) as usize);
                for m2 in -r2..=r2 {
                    for m3 in -r3..=r3 {
                        let k = plan.signed_k([m1, m2, m3]);
                        row.push(if plan.is_corrected(k) { plan.cell_average_factor(k) } else { [[0.0; 3]; 3] });
                    }
                }
                row
            })
            .collect();
        plan.averaged = averaged.into_iter().flatten().collect();
        plan.corrected = match spec.low_wavenumber_correction {
            LowWavenumberCorrection::Auto => {
                let s2 = spec.sigma_m_s * spec.sigma_m_s;
                plan.correction_shift().iter().any(|d| d.abs() > AUTO_CORRECTION_THRESHOLD * s2)
            }
            _ => true,
        };
        if !plan.corrected {
            plan.corrected_k2 = 0.0;
            plan.averaged = Vec::new();
        }
        Ok(plan)
    }

    /// Whether this plan applies the low-wavenumber correction ([`BoxSpec::low_wavenumber_correction`]
    /// with `Auto` resolved).
    pub fn low_wavenumber_corrected(&self) -> bool {
        self.corrected
    }

    /// The change the correction makes to each component's variance, m²/s²:
    /// `Σ (Φ̄_ii − Φ_ii(k_cell)) Δk³` over the averaged cells.
    fn correction_shift(&self) -> [f64; 3] {
        let dk3: f64 = self.dk.iter().product();
        // each grid mode once: for an even N reaching its Nyquist index, −N/2 is +N/2
        let lo = [0, 1, 2].map(|a| {
            let r = self.reach[a] as isize;
            if 2 * self.reach[a] == self.spec.n[a] { 1 - r } else { -r }
        });
        let [r1, r2, r3] = self.reach.map(|r| r as isize);
        let mut total = [0.0; 3];
        for m1 in lo[0]..=r1 {
            for m2 in lo[1]..=r2 {
                for m3 in lo[2]..=r3 {
                    let k = self.signed_k([m1, m2, m3]);
                    if !self.is_corrected(k) {
                        continue;
                    }
                    let (g, g0) = (self.averaged_factor(k), self.fc.factor(k));
                    for (c, v) in total.iter_mut().enumerate() {
                        *v += (0..3).map(|d| g[c][d] * g[c][d] - g0[c][d] * g0[c][d]).sum::<f64>();
                    }
                }
            }
        }
        total.map(|v| v * dk3)
    }

    /// The wavenumber (cycles/m) of signed mode indices `m`, `m_a/(N_a Δ_a)`: bit for bit
    /// what `fftfreq` and the special planes' k3 give for the same mode.
    fn signed_k(&self, m: [isize; 3]) -> [f64; 3] {
        let s = &self.spec;
        [0, 1, 2].map(|a| m[a] as f64 / (s.n[a] as f64 * s.spacing_m[a]))
    }

    /// Index into `averaged` of the cell centred on `k` (inside the corrected region).
    #[inline]
    fn averaged_index(&self, k: [f64; 3]) -> usize {
        let m = [0, 1, 2].map(|a| ((k[a] / self.dk[a]).round() as isize + self.reach[a] as isize) as usize);
        let w = self.reach.map(|r| 2 * r + 1);
        (m[0] * w[1] + m[1]) * w[2] + m[2]
    }

    /// Factor of the cell-averaged tensor `Φ̄` for the cell centred on `k` (computed in
    /// [`BoxPlan::new`]).
    #[inline]
    fn averaged_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        self.averaged[self.averaged_index(k)]
    }

    /// True when the cell centred on `k` takes the cell-averaged tensor.
    #[inline(always)]
    fn is_corrected(&self, k: [f64; 3]) -> bool {
        k[0] * k[0] + k[1] * k[1] + k[2] * k[2] < self.corrected_k2
    }

    /// The factor the synthesis uses for the cell centred on `k` (cycles/m): the closed
    /// form, or with the low-wavenumber correction near the origin the factor of the
    /// cell-averaged tensor.
    fn cell_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        if self.is_corrected(k) { self.averaged_factor(k) } else { self.fc.factor(k) }
    }

    /// Factor of `Φ̄`, Φ averaged over the cell centred on `k` by the midpoint rule on
    /// `sub_points` per axis: lower Cholesky (M4) or the square roots of the diagonal (M3).
    fn cell_average_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        let q = self.sub_points;
        let off = |i: usize, n: usize| (i as f64 + 0.5) / n as f64 - 0.5;
        let mut phi = [[0.0; 3]; 3];
        for a in 0..q[0] {
            for b in 0..q[1] {
                for c in 0..q[2] {
                    let kp = [
                        k[0] + off(a, q[0]) * self.dk[0],
                        k[1] + off(b, q[1]) * self.dk[1],
                        k[2] + off(c, q[2]) * self.dk[2],
                    ];
                    let kk2 = kp[0] * kp[0] + kp[1] * kp[1] + kp[2] * kp[2];
                    if kk2 == 0.0 {
                        continue; // Φ(0) = 0
                    }
                    let e =
                        energy_spectrum(self.spec.spectrum, kk2.sqrt(), self.spec.sigma_m_s, self.spec.length_scale_m)
                            / (4.0 * PI * kk2 * kk2);
                    for (i, row) in phi.iter_mut().enumerate() {
                        for (j, v) in row.iter_mut().enumerate() {
                            *v += e * (if i == j { kk2 } else { 0.0 } - kp[i] * kp[j]);
                        }
                    }
                }
            }
        }
        let w = 1.0 / (q[0] * q[1] * q[2]) as f64;
        let mut g = [[0.0; 3]; 3];
        match self.spec.components {
            BoxComponents::Uncorrelated => {
                for (i, row) in g.iter_mut().enumerate() {
                    row[i] = (phi[i][i] * w).max(0.0).sqrt();
                }
            }
            BoxComponents::Correlated => {
                // 3 × 3 Cholesky of the (positive definite) average; a pivot lost to
                // round-off is taken as zero
                for i in 0..3 {
                    for j in 0..=i {
                        let mut v = phi[i][j] * w;
                        for m in 0..j {
                            v -= g[i][m] * g[j][m];
                        }
                        g[i][j] = if i == j {
                            v.max(0.0).sqrt()
                        } else if g[j][j] > 0.0 {
                            v / g[j][j]
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
        g
    }

    /// The specification.
    pub fn spec(&self) -> &BoxSpec {
        &self.spec
    }

    /// Planned peak memory of [`BoxPlan::realise`], bytes: the output (which holds the
    /// spectrum in place), the three side planes for the special k3 planes (one per
    /// component) and the column batches.
    pub fn peak_bytes(spec: &BoxSpec) -> u64 {
        let [n1, n2, n3] = spec.n.map(|n| n as u64);
        let batch = (n2 * n3 / 16).max(1);
        3 * 4 * n1 * n2 * n3 + 3 * 8 * n1 * n2 + 8 * batch * n1
    }

    /// Exact expected covariance `E[u_i(x) u_j(x + r)] = Σ_k Φ_ij(k) cos(2πk·r) Δk³` of the
    /// discrete box, m²/s² (the full k-grid, each mode once).
    pub fn expected_covariance(&self, i: usize, j: usize, r_m: [f64; 3]) -> f64 {
        let s = &self.spec;
        let dk3: f64 = (0..3).map(|a| 1.0 / (s.n[a] as f64 * s.spacing_m[a])).product();
        // per-x1 partial sums in parallel, added in index order (the same result for any
        // thread count)
        let partial: Vec<f64> = (0..s.n[0])
            .into_par_iter()
            .map(|i1| {
                let mut sum = 0.0;
                for i2 in 0..s.n[1] {
                    for i3 in 0..s.n[2] {
                        let k = [
                            freq(i1, s.n[0], s.spacing_m[0]),
                            freq(i2, s.n[1], s.spacing_m[1]),
                            freq(i3, s.n[2], s.spacing_m[2]),
                        ];
                        let g = self.cell_factor(k);
                        let phi: f64 = (0..3).map(|d| g[i][d] * g[j][d]).sum();
                        let ph = 2.0 * PI * (k[0] * r_m[0] + k[1] * r_m[1] + k[2] * r_m[2]);
                        sum += phi * ph.cos();
                    }
                }
                sum
            })
            .collect();
        partial.iter().sum::<f64>() * dk3
    }

    /// Exact expected variances `E[u_c²] = Σ_k Φ_cc(k) Δk³` of the three components of the
    /// discrete box, m²/s² (every mode once, with the tensor the synthesis uses); divided by
    /// σ² they are the fractions of the continuum's variance that the box holds
    /// ([`BoxPlan::captured_fractions`]). One pass over the k-grid, summed per x1 slab in
    /// parallel and added in index order.
    pub fn expected_variances(&self) -> [f64; 3] {
        let s = &self.spec;
        let dk3: f64 = self.dk.iter().product();
        let partial: Vec<[f64; 3]> = (0..s.n[0])
            .into_par_iter()
            .map(|i1| {
                let mut sum = [0.0; 3];
                let k1 = freq(i1, s.n[0], s.spacing_m[0]);
                for i2 in 0..s.n[1] {
                    for i3 in 0..s.n[2] {
                        let g = self.cell_factor([k1, self.k2_axis[i2], freq(i3, s.n[2], s.spacing_m[2])]);
                        for (c, v) in sum.iter_mut().enumerate() {
                            *v += g[c][0] * g[c][0] + g[c][1] * g[c][1] + g[c][2] * g[c][2];
                        }
                    }
                }
                sum
            })
            .collect();
        let mut total = [0.0; 3];
        for p in &partial {
            for c in 0..3 {
                total[c] += p[c];
            }
        }
        total.map(|v| v * dk3)
    }

    /// The fraction of σ² each component of the box holds in expectation (u, v, w):
    /// [`BoxPlan::expected_variances`] over σ². Below 1 by the energy at wavelengths shorter
    /// than two cells and, for a box narrow across, at scales it cannot hold; far above 1
    /// only for a narrow box synthesised without the low-wavenumber correction.
    pub fn captured_fractions(&self) -> [f64; 3] {
        let s2 = self.spec.sigma_m_s * self.spec.sigma_m_s;
        self.expected_variances().map(|v| v / s2)
    }

    /// Row `i1` of a special k3 plane (`i3` = 0 or the Nyquist index), all three
    /// components (`rows[c]`), Hermitian-completed: on these planes the mode at (−k1, −k2)
    /// is the conjugate of the one at (k1, k2), the one with the larger linear index taking
    /// its partner's value, and self-conjugate modes are real. Noise: one Xoshiro256++
    /// stream per (plane, canonical row) — a row and its partner row (−k1) draw the same
    /// numbers — three complex normals per k2 index, shared by the three components.
    fn special_row(
        &self,
        seed: u64,
        i1: usize,
        i3: usize,
        dk: f64,
        noise: &mut Vec<[(f64, f64); 3]>,
        rows: [&mut [f32]; 3],
    ) {
        let s = &self.spec;
        let (n1, n2, n3) = (s.n[0], s.n[1], s.n[2]);
        let p1 = (n1 - i1) % n1;
        let canon = i1.min(p1);
        let mut rng = row_stream(seed, 0x5e1f, i3, canon);
        noise.clear();
        for _ in 0..n2 {
            let mut z = [(0.0, 0.0); 3];
            for zd in z.iter_mut() {
                *zd = (crate::rng::standard_normal(&mut rng), crate::rng::standard_normal(&mut rng));
            }
            noise.push(z);
        }
        let k1 = freq(canon, n1, s.spacing_m[0]);
        let k3 = i3 as f64 / (n3 as f64 * s.spacing_m[2]);
        let [r0, r1, r2] = rows;
        for i2 in 0..n2 {
            let p2 = (n2 - i2) % n2;
            let (own, partner) = (i1 * n2 + i2, p1 * n2 + p2);
            // (j1, j2): the canonical mode; j1 is always `canon`
            let (j2, conj, real) = if partner < own { (p2, true, false) } else { (i2, false, partner == own) };
            let g = self.cell_factor([k1, self.k2_axis[j2], k3]);
            let z = noise[j2].map(|(a, b)| {
                if real { Complex::new(a, 0.0) } else { Complex::new(a, b) * std::f64::consts::FRAC_1_SQRT_2 }
            });
            for (c, row) in [&mut *r0, &mut *r1, &mut *r2].into_iter().enumerate() {
                let u = (z[0] * g[c][0] + z[1] * g[c][1] + z[2] * g[c][2]) * dk;
                let u = if conj { u.conj() } else { u };
                row[2 * i2] = u.re as f32;
                row[2 * i2 + 1] = u.im as f32;
            }
        }
    }

    /// Synthesise the box for `seed`; `progress` is called with the fraction done.
    pub fn realise_with_progress(&self, seed: u64, progress: &(dyn Fn(f64) + Sync)) -> TurbulenceBox {
        self.synthesise(Some(seed), progress)
    }

    /// The same transforms as [`BoxPlan::realise`] on an all-zero spectrum, with the same
    /// memory: the bare-FFT floor that the synthesis is benchmarked against.
    #[doc(hidden)]
    pub fn fft_floor(&self) -> TurbulenceBox {
        self.synthesise(None, &|_| {})
    }

    /// Number of interior k3 planes (0 < i3 < N3/2) of the half spectrum.
    fn interior_planes(&self) -> usize {
        let n3 = self.spec.n[2];
        if n3.is_multiple_of(2) { n3 / 2 - 1 } else { (n3 - 1) / 2 }
    }

    /// Interior modes of all three components for one x1 index `i1`, written into the three
    /// components' blocks (complex `[i3 − 1][i2]` at the start of each block). Noise: one
    /// Xoshiro256++ stream per (i3, i1) row, one complex normal per noise component d and
    /// mode, so the spectral factor and the noise are computed once per k. G is lower
    /// triangular; for M4 its last column is zero wherever k2² + k3² > 0 (the field is
    /// divergence-free, Φ has rank 2), which holds on every interior plane (k3 ≠ 0), so a
    /// correlated mode draws two complex normals, an uncorrelated one three.
    fn interior_modes(&self, seed: u64, i1: usize, dk: f64, blocks: [&mut [f32]; 3]) {
        let s = &self.spec;
        let n2 = s.n[1];
        // z = (a + i b)/√2 · dk with a, b ~ N(0, 1): the constant goes into G
        let norm = std::f64::consts::FRAC_1_SQRT_2 * dk;
        let fc = self.fc.scaled(norm);
        let draws = match s.components {
            BoxComponents::Correlated if !self.corrected => 2,
            _ => 3,
        };
        let k1 = freq(i1, s.n[0], s.spacing_m[0]);
        let k2s = &self.k2_axis;
        let [b0, b1, b2] = blocks;
        // radial parts for |k2| of index j = min(i2, N2 − i2), shared by ±k2
        let mut radial = vec![[0.0; 6]; n2 / 2 + 1];
        for i3 in 1..=self.interior_planes() {
            let mut rng = row_stream(seed, 0x6d34, i3, i1);
            let k3 = i3 as f64 / (s.n[2] as f64 * s.spacing_m[2]);
            for (j, r) in radial.iter_mut().enumerate() {
                *r = fc.radial([k1, k2s[j], k3]);
            }
            for (i2, &k2) in k2s.iter().enumerate() {
                let k = [k1, k2, k3];
                let g = if self.is_corrected(k) {
                    self.averaged_factor(k).map(|row| row.map(|v| v * norm))
                } else {
                    fc.assemble(k, &radial[i2.min(n2 - i2)])
                };
                let mut z = [Complex::new(0.0, 0.0); 3];
                for zd in z.iter_mut().take(draws) {
                    let a = crate::rng::standard_normal(&mut rng);
                    let b = crate::rng::standard_normal(&mut rng);
                    *zd = Complex::new(a, b);
                }
                debug_assert!(draws == 3 || (g[0][2] == 0.0 && g[1][2] == 0.0 && g[2][2] == 0.0));
                // lower-triangular G
                let u =
                    [z[0] * g[0][0], z[0] * g[1][0] + z[1] * g[1][1], z[0] * g[2][0] + z[1] * g[2][1] + z[2] * g[2][2]];
                let f = 2 * ((i3 - 1) * n2 + i2);
                for (blk, u) in [&mut *b0, &mut *b1, &mut *b2].into_iter().zip(u) {
                    blk[f] = u.re as f32;
                    blk[f + 1] = u.im as f32;
                }
            }
        }
    }

    /// Inverse FFT along x1 of every complex column of `data` (n1 blocks of `block` floats;
    /// column j of a block is the complex number at float `offset + 2 j`, j < `columns`),
    /// in rounds of at most `batch` columns gathered into `buf`: gather and transform in
    /// parallel over columns, scatter in parallel over blocks (no shared mutable state).
    #[allow(clippy::too_many_arguments)]
    fn fft_columns(
        &self,
        data: &mut [f32],
        block: usize,
        offset: usize,
        columns: usize,
        batch: usize,
        buf: &mut Vec<Complex<f32>>,
    ) {
        let n1 = self.spec.n[0];
        let scratch_len = self.fft1.get_inplace_scratch_len();
        let mut start = 0;
        while start < columns {
            let nc = batch.min(columns - start);
            buf.clear();
            buf.resize(nc * n1, Complex::new(0.0, 0.0));
            let src: &[f32] = data;
            buf.par_chunks_mut(n1).enumerate().for_each_init(
                || vec![Complex::new(0.0f32, 0.0); scratch_len],
                |scratch, (j, col)| {
                    let f = offset + 2 * (start + j);
                    for (i1, v) in col.iter_mut().enumerate() {
                        let at = i1 * block + f;
                        *v = Complex::new(src[at], src[at + 1]);
                    }
                    self.fft1.process_with_scratch(col, scratch);
                },
            );
            let b: &[Complex<f32>] = buf;
            data.par_chunks_mut(block).enumerate().for_each(|(i1, blk)| {
                for j in 0..nc {
                    let v = b[j * n1 + i1];
                    let f = offset + 2 * (start + j);
                    blk[f] = v.re;
                    blk[f + 1] = v.im;
                }
            });
            start += nc;
        }
    }

    /// Inverse FFT along x2 of complex rows of `n2` numbers at float offsets
    /// `offset + 2 n2 r` (r < `rows`) in every block of `block` floats, in parallel.
    fn fft_rows(&self, data: &mut [f32], block: usize, offset: usize, rows: usize) {
        let n2 = self.spec.n[1];
        let scratch_len = self.fft2.get_inplace_scratch_len();
        data.par_chunks_mut(block).for_each_init(
            || vec![Complex::new(0.0f32, 0.0); scratch_len],
            |scratch, blk| {
                let part = &mut blk[offset..offset + 2 * n2 * rows];
                let cplx: &mut [Complex<f32>] = bytemuck::cast_slice_mut(part);
                for row in cplx.chunks_exact_mut(n2) {
                    self.fft2.process_with_scratch(row, scratch);
                }
            },
        );
    }

    /// Synthesise (or, without a seed, run the same transforms on zeros: the floor).
    ///
    /// Memory: the output itself holds the spectrum. Each component's block for x1 index
    /// i1 (N2·N3 floats) first holds that component's interior half-spectrum modes
    /// (complex `[i3−1][i2]`, 0 < i3 < N3/2) followed by the k3 = 0 and (even N3) Nyquist
    /// planes, which are real after the 2-D transforms because their modes are Hermitian in
    /// (k1, k2); the special planes are synthesised one at a time, the three components
    /// together in three side planes of N1·N2 complex numbers. The complex-to-real transform along x3 then overwrites each
    /// block with its N2·N3 real values through an N2·N3 scratch per thread. Peak: 12 bytes
    /// per point for the output, 24/N3 for the side planes, ≤ 0.5 for the column batches.
    fn synthesise(&self, seed: Option<u64>, progress: &(dyn Fn(f64) + Sync)) -> TurbulenceBox {
        let s = self.spec;
        let (n1, n2, n3) = (s.n[0], s.n[1], s.n[2]);
        let even = n3.is_multiple_of(2);
        let m = self.interior_planes();
        let block = n2 * n3;
        let (dc_off, nyq_off) = (2 * m * n2, 2 * m * n2 + n2);
        let dk = (0..3).map(|a| 1.0 / (s.n[a] as f64 * s.spacing_m[a])).product::<f64>().sqrt();
        let npts = n1 * n2 * n3;
        let mut data = vec![0f32; 3 * npts];
        // 1. interior modes of all three components in one pass (the floor writes its
        //    zeros instead, so both touch the same pages in the same order)
        match seed {
            Some(seed) => {
                let (r0, rest) = data.split_at_mut(npts);
                let (r1, r2) = rest.split_at_mut(npts);
                r0.par_chunks_mut(block)
                    .zip(r1.par_chunks_mut(block))
                    .zip(r2.par_chunks_mut(block))
                    .enumerate()
                    .for_each(|(i1, ((b0, b1), b2))| self.interior_modes(seed, i1, dk, [b0, b1, b2]));
            }
            None => data.par_chunks_mut(block).for_each(|b| b.fill(0.0)),
        }
        let batch = (block / 16).max(1);
        let mut buf = Vec::new();
        // 2. the special planes (k3 = 0, Nyquist), one at a time, all three components at
        //    once (one noise draw and one factor per mode) in three side planes; their real
        //    parts go into the blocks' slots after the interior half-spectrum
        let specials: &[(usize, usize)] = if even { &[(0, dc_off), (n3 / 2, nyq_off)] } else { &[(0, dc_off)] };
        let mut sides = [vec![0f32; 2 * n1 * n2], vec![0f32; 2 * n1 * n2], vec![0f32; 2 * n1 * n2]];
        for &(i3, off) in specials {
            let [p0, p1, p2] = &mut sides;
            match seed {
                Some(seed) => p0
                    .par_chunks_mut(2 * n2)
                    .zip(p1.par_chunks_mut(2 * n2))
                    .zip(p2.par_chunks_mut(2 * n2))
                    .enumerate()
                    .for_each_init(
                        || Vec::with_capacity(n2),
                        |noise, (i1, ((r0, r1), r2))| self.special_row(seed, i1, i3, dk, noise, [r0, r1, r2]),
                    ),
                None => sides.iter_mut().for_each(|p| p.fill(0.0)),
            }
            for (c, side) in sides.iter_mut().enumerate() {
                self.fft_rows(side, 2 * n2, 0, 1);
                self.fft_columns(side, 2 * n2, 0, n2, batch, &mut buf);
                let sd: &[f32] = side;
                data[c * npts..(c + 1) * npts].par_chunks_mut(block).enumerate().for_each(|(i1, blk)| {
                    for i2 in 0..n2 {
                        blk[off + i2] = sd[2 * (i1 * n2 + i2)];
                    }
                });
            }
        }
        drop(sides);
        progress(0.25);
        for c in 0..3 {
            let region = &mut data[c * npts..(c + 1) * npts];
            // 3. interior planes: inverse FFT along x2, then x1
            self.fft_rows(region, block, 0, m);
            self.fft_columns(region, block, 0, m * n2, batch, &mut buf);
            progress(0.25 + 0.75 * (c as f64 + 0.6) / 3.0);
            // 4. complex-to-real along x3, block by block in place (through a scratch copy)
            region.par_chunks_mut(block).for_each_init(
                || {
                    (
                        vec![0f32; block],
                        self.c2r3.make_input_vec(),
                        self.c2r3.make_output_vec(),
                        self.c2r3.make_scratch_vec(),
                    )
                },
                |(tmp, line, res, scratch), blk| {
                    tmp.copy_from_slice(blk);
                    for i2 in 0..n2 {
                        line[0] = Complex::new(tmp[dc_off + i2], 0.0);
                        for i3 in 1..=m {
                            let f = 2 * ((i3 - 1) * n2 + i2);
                            line[i3] = Complex::new(tmp[f], tmp[f + 1]);
                        }
                        if even {
                            line[n3 / 2] = Complex::new(tmp[nyq_off + i2], 0.0);
                        }
                        let _ = self.c2r3.process_with_scratch(line, res, scratch);
                        blk[i2 * n3..(i2 + 1) * n3].copy_from_slice(res);
                    }
                },
            );
            progress(0.25 + 0.75 * (c as f64 + 1.0) / 3.0);
        }
        TurbulenceBox { n: s.n, spacing_m: s.spacing_m, sigma_m_s: s.sigma_m_s, data }
    }

    /// Synthesise the box for `seed`.
    pub fn realise(&self, seed: u64) -> TurbulenceBox {
        self.realise_with_progress(seed, &|_| {})
    }
}

/// A realised periodic box: three f32 components on the grid, `data[c][i1][i2][i3]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceBox {
    /// Points per axis.
    pub n: [usize; 3],
    /// Spacings, m.
    pub spacing_m: [f64; 3],
    /// σ of the spectrum it was drawn from, m/s.
    pub sigma_m_s: f64,
    data: Vec<f32>,
}

impl TurbulenceBox {
    /// Component `c` (0 u, 1 v, 2 w) at grid point (i1, i2, i3), m/s.
    #[inline]
    pub fn get(&self, c: usize, i1: usize, i2: usize, i3: usize) -> f32 {
        let [_, n2, n3] = self.n;
        self.data[((c * self.n[0] + i1) * n2 + i2) * n3 + i3]
    }

    /// All of component `c`, x slowest: `[i1][i2][i3]`.
    pub fn component(&self, c: usize) -> &[f32] {
        let n = self.n[0] * self.n[1] * self.n[2];
        &self.data[c * n..(c + 1) * n]
    }

    /// The **two-sided** 1-D spectra along x per cycle/m, averaged over every
    /// (y, z) line: `S_c(k1_m) = ⟨|Σ_i u_c(i) e^{−2πi m i/N1}|²⟩ Δ1/N1` for `m = 0..=N1/2`.
    /// Returns `(k1 in cycles/m, [S_u, S_v, S_w])`; compare with F11 and F22 of
    /// [`crate::spectra`] (model-spec.md §2.1).
    pub fn spectra_along_x(&self) -> (Vec<f64>, [Vec<f64>; 3]) {
        let [n1, n2, n3] = self.n;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n1);
        let mut out: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n1 / 2 + 1]);
        let mut line = fft.make_input_vec();
        let mut spec = fft.make_output_vec();
        for (c, acc) in out.iter_mut().enumerate() {
            for i2 in 0..n2 {
                for i3 in 0..n3 {
                    for (i1, x) in line.iter_mut().enumerate() {
                        *x = self.get(c, i1, i2, i3) as f64;
                    }
                    let _ = fft.process(&mut line, &mut spec);
                    for (a, z) in acc.iter_mut().zip(&spec) {
                        *a += z.norm_sqr();
                    }
                }
            }
            let norm = self.spacing_m[0] / n1 as f64 / (n2 * n3) as f64;
            acc.iter_mut().for_each(|a| *a *= norm);
        }
        let k = (0..=n1 / 2).map(|m| m as f64 / (n1 as f64 * self.spacing_m[0])).collect();
        (k, out)
    }

    /// Write `.npy` (NumPy format 1.0, little-endian float32, C order, shape
    /// `(3, N1, N2, N3)`).
    pub fn write_npy(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let header = format!(
            "{{'descr': '<f4', 'fortran_order': False, 'shape': (3, {}, {}, {}), }}",
            self.n[0], self.n[1], self.n[2]
        );
        // magic (6) + version (2) + header length (2) + header + padding + '\n' ≡ 0 mod 64
        let mut h = header.into_bytes();
        let total = 10 + h.len() + 1;
        h.extend(std::iter::repeat_n(b' ', (64 - total % 64) % 64));
        h.push(b'\n');
        w.write_all(b"\x93NUMPY\x01\x00")?;
        w.write_all(&(h.len() as u16).to_le_bytes())?;
        w.write_all(&h)?;
        let mut buf = Vec::with_capacity(1 << 16);
        for chunk in self.data.chunks(1 << 14) {
            buf.clear();
            for v in chunk {
                buf.extend_from_slice(&v.to_le_bytes());
            }
            w.write_all(&buf)?;
        }
        Ok(())
    }

    /// Write component `c` in the HAWC2/Mann binary format: headerless little-endian
    /// float32, x (i1) slowest, then y, then z fastest — one file per component (u, v, w).
    pub fn write_hawc2(&self, c: usize, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let mut buf = Vec::with_capacity(1 << 16);
        for chunk in self.component(c).chunks(1 << 14) {
            buf.clear();
            for v in chunk {
                buf.extend_from_slice(&v.to_le_bytes());
            }
            w.write_all(&buf)?;
        }
        Ok(())
    }

    /// Read back a `.npy` written by [`TurbulenceBox::write_npy`].
    pub fn read_npy(bytes: &[u8], spacing_m: [f64; 3], sigma_m_s: f64) -> Result<Self> {
        let bad = |m: &str| Error::Invalid(format!("not a squall .npy box: {m}"));
        if bytes.len() < 10 || &bytes[..8] != b"\x93NUMPY\x01\x00" {
            return Err(bad("bad magic"));
        }
        let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(bytes.get(10..10 + hl).ok_or_else(|| bad("short header"))?)
            .map_err(|_| bad("header not UTF-8"))?;
        if !header.contains("'<f4'") || header.contains("'fortran_order': True") {
            return Err(bad("must be little-endian float32, C order"));
        }
        let shape =
            header.split("'shape': (").nth(1).and_then(|s| s.split(')').next()).ok_or_else(|| bad("no shape"))?;
        let dims: Vec<usize> = shape.split(',').filter_map(|s| s.trim().parse().ok()).collect();
        if dims.len() != 4 || dims[0] != 3 {
            return Err(bad("shape must be (3, N1, N2, N3)"));
        }
        let body = &bytes[10 + hl..];
        let n = 3 * dims[1] * dims[2] * dims[3];
        if body.len() != 4 * n {
            return Err(bad("data length does not match the shape"));
        }
        let data = body.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        Ok(Self { n: [dims[1], dims[2], dims[3]], spacing_m, sigma_m_s, data })
    }
}

/// How a [`BoxField`] interpolates between grid points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxInterpolation {
    /// Trilinear on the 8 surrounding points: continuous wind, a gradient that jumps at the
    /// cell faces (so the gust rates made from it step as the aircraft crosses a face).
    #[default]
    Trilinear,
    /// Tricubic on the 4 × 4 × 4 surrounding points with Catmull–Rom (Keys 1981 cubic
    /// convolution, a = −1/2) weights in each axis: interpolating, third-order accurate,
    /// C¹ — the gradient, and the gust rates, are continuous. About 3× the cost.
    Tricubic,
}

/// A realised box as a [`WindField`]: periodic, trilinear (default) or tricubic
/// interpolation with the gradient of the interpolant, fixed in the air (wrap it in
/// [`crate::field::Advected`] with the mean wind for Taylor's frozen-field hypothesis),
/// with its origin at `origin_ned_m` and the amplitude multiplied by `scale` (e.g.
/// σ(h)/σ_box).
#[derive(Debug, Clone)]
pub struct BoxField {
    b: Arc<TurbulenceBox>,
    /// Grid origin in F_E, m.
    pub origin_ned_m: Vec3,
    /// Amplitude factor per component.
    pub scale: [f64; 3],
    /// Interpolation between grid points.
    pub interpolation: BoxInterpolation,
}

impl BoxField {
    /// The box, unscaled, with its origin at `origin_ned_m`, trilinear.
    pub fn new(b: Arc<TurbulenceBox>, origin_ned_m: Vec3) -> Self {
        Self { b, origin_ned_m, scale: [1.0; 3], interpolation: BoxInterpolation::Trilinear }
    }

    /// The same field with another interpolation.
    pub fn with_interpolation(mut self, interpolation: BoxInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// Tricubic (Catmull–Rom) sample: per axis the four points i−1 … i+2 around the cell
    /// with weights `w(t)` and their derivatives, separable; the x3 sums run over
    /// contiguous memory.
    fn sample_tricubic(&self, p: Vec3) -> WindSample {
        let b = &*self.b;
        let mut ids = [[0usize; 4]; 3];
        let mut w = [[0.0; 4]; 3];
        let mut dw = [[0.0; 4]; 3];
        for a in 0..3 {
            let n = b.n[a];
            let x = (p[a] - self.origin_ned_m[a]) / b.spacing_m[a];
            let f = x.floor();
            let i = (f.rem_euclid(n as f64)) as usize % n;
            let t = if x.is_finite() { x - f } else { 0.0 };
            for (k, id) in ids[a].iter_mut().enumerate() {
                // (i + k − 1) mod n without a division (at most two wraps, even for n = 2)
                let mut j = i + n + k - 1;
                while j >= n {
                    j -= n;
                }
                *id = j;
            }
            let (t2, t3) = (t * t, t * t * t);
            w[a] = [
                0.5 * (-t3 + 2.0 * t2 - t),
                0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                0.5 * (t3 - t2),
            ];
            let inv = 1.0 / b.spacing_m[a];
            dw[a] = [
                0.5 * (-3.0 * t2 + 4.0 * t - 1.0) * inv,
                0.5 * (9.0 * t2 - 10.0 * t) * inv,
                0.5 * (-9.0 * t2 + 8.0 * t + 1.0) * inv,
                0.5 * (3.0 * t2 - 2.0 * t) * inv,
            ];
        }
        let [_, n2, n3] = b.n;
        let plane = b.n[0] * n2 * n3;
        // the 16 (x1, x2) rows: offset and the weights of value, ∂/∂x1, ∂/∂x2 (shared by
        // the three components)
        let mut rows = [0usize; 16];
        let mut wr = [[0.0; 3]; 16];
        for (i, &i1) in ids[0].iter().enumerate() {
            for (j, &i2) in ids[1].iter().enumerate() {
                rows[4 * i + j] = (i1 * n2 + i2) * n3;
                wr[4 * i + j] = [w[0][i] * w[1][j], dw[0][i] * w[1][j], w[0][i] * dw[1][j]];
            }
        }
        let mut out = WindSample::ZERO;
        for c in 0..3 {
            let data = &b.data[c * plane..(c + 1) * plane];
            // [value, ∂/∂x1, ∂/∂x2, ∂/∂x3]
            let mut acc = [0.0; 4];
            for (row, wrow) in rows.iter().zip(&wr) {
                let (mut v, mut vz) = (0.0, 0.0);
                for (k, &i3) in ids[2].iter().enumerate() {
                    let d = data[row + i3] as f64;
                    v += w[2][k] * d;
                    vz += dw[2][k] * d;
                }
                acc[0] += wrow[0] * v;
                acc[1] += wrow[1] * v;
                acc[2] += wrow[2] * v;
                acc[3] += wrow[0] * vz;
            }
            out.wind_ned_m_s[c] = acc[0] * self.scale[c];
            for a in 0..3 {
                out.gradient_ned_per_s[(c, a)] = acc[1 + a] * self.scale[c];
            }
        }
        out
    }
}

impl WindField for BoxField {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        if self.interpolation == BoxInterpolation::Tricubic {
            return self.sample_tricubic(p);
        }
        let b = &*self.b;
        let mut idx = [0usize; 3];
        let mut nxt = [0usize; 3];
        let mut fr = [0.0; 3];
        for a in 0..3 {
            let n = b.n[a];
            let x = (p[a] - self.origin_ned_m[a]) / b.spacing_m[a];
            let f = x.floor();
            let i = (f.rem_euclid(n as f64)) as usize % n;
            idx[a] = i;
            nxt[a] = (i + 1) % n;
            fr[a] = if x.is_finite() { x - f } else { 0.0 };
        }
        // corner offsets and weights, shared by the three components
        let [_, n2, n3] = b.n;
        let plane = b.n[0] * n2 * n3;
        let mut off = [0usize; 8];
        let mut wt = [0.0; 8];
        let mut dw = [[0.0; 3]; 8];
        for corner in 0..8 {
            let pick = |a: usize| if (corner >> a) & 1 == 1 { nxt[a] } else { idx[a] };
            off[corner] = (pick(0) * n2 + pick(1)) * n3 + pick(2);
            let w1 = |a: usize| if (corner >> a) & 1 == 1 { fr[a] } else { 1.0 - fr[a] };
            let s1 = |a: usize| if (corner >> a) & 1 == 1 { 1.0 / b.spacing_m[a] } else { -1.0 / b.spacing_m[a] };
            let (w0, w1v, w2) = (w1(0), w1(1), w1(2));
            wt[corner] = w0 * w1v * w2;
            dw[corner] = [s1(0) * w1v * w2, w0 * s1(1) * w2, w0 * w1v * s1(2)];
        }
        let mut w = Vec3::zeros();
        let mut g = Mat3::zeros();
        for c in 0..3 {
            let data = &b.data[c * plane..(c + 1) * plane];
            let (mut val, mut d) = (0.0, [0.0; 3]);
            for corner in 0..8 {
                let v = data[off[corner]] as f64;
                val += v * wt[corner];
                for a in 0..3 {
                    d[a] += v * dw[corner][a];
                }
            }
            w[c] = val * self.scale[c];
            for a in 0..3 {
                g[(c, a)] = d[a] * self.scale[c];
            }
        }
        WindSample { wind_ned_m_s: w, gradient_ned_per_s: g, time_rate_ned_m_s2: Vec3::zeros() }
    }
}

/// A box whose amplitude follows the height: `W_c(p) = s_c(h) B_c(p)` with
/// `s_c(h) = σ_c(h)/σ_box` from a [`crate::profile::TurbulenceProfile`] (model-spec.md §2.1:
/// the paper does not say how a homogeneous box meets height-varying intensity \[A\]); the
/// gradient includes `B_c ∂s_c/∂z` (central difference of the profile over ±0.5 m).
/// Length scales stay those of the box.
#[derive(Debug, Clone)]
pub struct HeightScaledBox<P: crate::profile::TurbulenceProfile> {
    /// The box (origin, no scaling of its own).
    pub field: BoxField,
    /// The intensity profile.
    pub profile: P,
}

impl<P: crate::profile::TurbulenceProfile> HeightScaledBox<P> {
    fn factors(&self, h: f64) -> [f64; 3] {
        let s = self.profile.at_height(h).sigmas_m_s();
        let sb = self.field.b.sigma_m_s;
        [s[0] / sb, s[1] / sb, s[2] / sb]
    }
}

impl<P: crate::profile::TurbulenceProfile> WindField for HeightScaledBox<P> {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let b = self.field.sample(p, t);
        let h = -p.z;
        let s = self.factors(h);
        let (sp, sm) = (self.factors(h + 0.5), self.factors(h - 0.5));
        let mut out = WindSample::ZERO;
        for c in 0..3 {
            out.wind_ned_m_s[c] = s[c] * b.wind_ned_m_s[c];
            for a in 0..3 {
                out.gradient_ned_per_s[(c, a)] = s[c] * b.gradient_ned_per_s[(c, a)];
            }
            // ∂s/∂z = −∂s/∂h
            out.gradient_ned_per_s[(c, 2)] += -(sp[c] - sm[c]) * b.wind_ned_m_s[c];
        }
        out
    }
}

/// The seven gust series of Robinson & Reid for M3/M4 ("As the aircraft flies through this
/// field, the turbulence velocity components at its c.g. are determined and transformed
/// from F_E into F_B … three velocities and the four gradients of Eq. 7"), each multiplied
/// by the shared σ(t) of Eqs. 15–16.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SevenSeries {
    /// u_G, v_G, w_G: box wind at the c.g., body axes, m/s.
    pub wind_body_m_s: [f64; 3],
    /// p_G, rad/s.
    pub p_g_rad_s: f64,
    /// q_G, rad/s.
    pub q_g_rad_s: f64,
    /// r1_G, rad/s.
    pub r1_g_rad_s: f64,
    /// r2_G, rad/s.
    pub r2_g_rad_s: f64,
}

/// Samples a box field through the four-point model and applies σ(t).
///
/// **Frozen in the air** ([`BoxGusts::carried_by`]): with a mean wind given, the box is
/// carried by it (Taylor's hypothesis, as the paper's frozen field): each frame the box's
/// offset advances by the mean wind at the aircraft's height times the step, `o ← o + W̄(p) Δt`,
/// and the box is sampled at `p − o`. The aircraft then crosses the eddies at its
/// airspeed, as the time-domain models M1/M2 assume, instead of at its ground speed. The
/// offset integrates the mean wind along the flight (so a height-varying mean wind shears
/// the pattern only through the path flown: a documented approximation of a box that has
/// one advection velocity).
pub struct BoxGusts<F: WindField> {
    field: F,
    model: crate::coupling::FourPointModel,
    modulator: crate::turbulence::PatchModulator,
    /// The mean wind that carries the box, and the box's offset in F_E, m.
    carrier: Option<(Box<dyn WindField>, Vec3)>,
}

impl<F: WindField> BoxGusts<F> {
    /// `field` (a [`BoxField`], [`HeightScaledBox`] or either advected with the mean wind),
    /// the four-point `geometry`, and the σ(t) modulator for `kurtosis` (3 = none) with time
    /// constant `patch_time_constant_s`, streams `"box/sigma/*"` of `seed`.
    pub fn new(
        field: F,
        geometry: crate::coupling::FourPointGeometry,
        kurtosis: f64,
        patch_time_constant_s: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Self> {
        let modulator = crate::turbulence::PatchModulator::new(
            kurtosis,
            patch_time_constant_s,
            dt_s,
            crate::filters::Discretisation::Exact,
            seed,
            "box",
        )?;
        Ok(Self {
            field,
            model: crate::coupling::FourPointModel::new(geometry, crate::coupling::GustRateMethod::FourPoint),
            modulator,
            carrier: None,
        })
    }

    /// Carry the box with `mean_wind` (a mean-wind profile, sampled at the aircraft's
    /// c.g. each frame): the box is frozen in the air rather than in the ground (type docs).
    pub fn carried_by(mut self, mean_wind: Box<dyn WindField>) -> Self {
        self.carrier = Some((mean_wind, Vec3::zeros()));
        self
    }

    /// The box's offset in F_E carried by the mean wind so far, m (zero without a carrier).
    pub fn offset_ned_m(&self) -> Vec3 {
        self.carrier.as_ref().map_or(Vec3::zeros(), |(_, o)| *o)
    }

    /// Advance σ(t) (and the box's offset) by `dt_s` and return the seven series for the
    /// aircraft state `kin` at time `t_s`.
    pub fn step(&mut self, kin: &crate::coupling::AircraftKinematics, t_s: f64, dt_s: f64) -> SevenSeries {
        let m = self.modulator.step(dt_s);
        let mut at = *kin;
        if let Some((wind, offset)) = &mut self.carrier {
            if dt_s.is_finite() && dt_s > 0.0 {
                *offset += wind.sample(kin.position_ned_m, t_s).wind_ned_m_s * dt_s;
            }
            at.position_ned_m -= *offset;
        }
        let d = self.model.evaluate(&self.field, &at, t_s);
        let g = d.gust_rates;
        SevenSeries {
            wind_body_m_s: [d.wind_body_m_s.x * m, d.wind_body_m_s.y * m, d.wind_body_m_s.z * m],
            p_g_rad_s: g.p_g_rad_s * m,
            q_g_rad_s: g.q_g_rad_s * m,
            r1_g_rad_s: g.r1_g_rad_s * m,
            r2_g_rad_s: g.r2_g_rad_s * m,
        }
    }
}

#[cfg(test)]
mod fast_factor_tests {
    use super::*;

    #[test]
    fn hoisted_factor_equals_the_reference_factor() {
        use rand::{RngExt, SeedableRng};
        let mut rng = crate::rng::NoiseRng::seed_from_u64(5);
        for (comp, spectrum) in [
            (BoxComponents::Correlated, BoxSpectrum::VonKarman),
            (BoxComponents::Uncorrelated, BoxSpectrum::VonKarman),
            (BoxComponents::Correlated, BoxSpectrum::Dryden),
            (BoxComponents::Uncorrelated, BoxSpectrum::Dryden),
        ] {
            let fc = FactorConstants::new(1.7, 230.0, comp, spectrum);
            let mut ks: Vec<[f64; 3]> =
                (0..2000).map(|_| [0, 1, 2].map(|_| (rng.random::<f64>() - 0.5) * 0.05)).collect();
            ks.extend([[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.003, -0.01, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.04]]);
            for k in ks {
                let a = fc.factor(k);
                let b = spectral_factor(k, 1.7, 230.0, comp, spectrum);
                let scale = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
                for i in 0..3 {
                    for j in 0..3 {
                        // the fractional power is an f32 powf (≤ 1 ulp = 1.2e-7) of an
                        // f32-rounded argument (5e-9 after the 1/12 power) with the f32
                        // exponent 1/12 (ln x · 2.5e-9 ≤ 2.2e-8 here): ≤ 1.5e-7 relative
                        assert!(
                            (a[i][j] - b[i][j]).abs() <= 2e-7 * scale,
                            "{comp:?} {k:?} [{i}][{j}]: {} vs {}",
                            a[i][j],
                            b[i][j]
                        );
                    }
                }
            }
        }
    }
}
