//! 3-D spectral turbulence boxes, M3 and M4 (Robinson & Reid 1990, Eqs. 8–14): a frozen
//! field of homogeneous isotropic von Kármán turbulence synthesised by FFT.
//!
//! `U(k) = G(k) N(k)` (Eq. 11) with `G Gᵀ = Φ` (Eq. 12), Φ the isotropic tensor of Eq. 9:
//! * **M3, uncorrelated** (Eq. 14, as Campbell NASA TP-2313): `G = diag(√Φ11, √Φ22, √Φ33)` —
//!   each component has its isotropic auto-spectrum, no cross-spectra;
//! * **M4, correlated** (Eq. 13): the lower-triangular Cholesky factor in closed form
//!   (docs/models.md §2.1), so the components carry the cross-correlations of Eq. 8 and
//!   `k·U = 0` (divergence-free).
//!
//! ## Discrete synthesis (docs/models.md §2.1)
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
//!
//! # Example
//! A small M4 box (u–w correlated von Kármán), planned once and realised for a seed; the
//! plan says what fraction of σ² the box can hold.
//! ```
//! use squall::field3d::{BoxComponents, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection};
//!
//! let spec = BoxSpec {
//!     n: [64, 16, 16],
//!     spacing_m: [10.0, 10.0, 10.0],
//!     sigma_m_s: 1.5,
//!     length_scale_m: 100.0,
//!     components: BoxComponents::Correlated,
//!     spectrum: BoxSpectrum::VonKarman,
//!     low_wavenumber_correction: LowWavenumberCorrection::Auto,
//! };
//! let plan = BoxPlan::new(spec)?;
//! let field = plan.realise(7); // the same seed gives the same box, bit for bit
//! let w = field.get(2, 10, 3, 4); // component w (index 2) at grid point (10, 3, 4), m/s
//! assert!(w.is_finite());
//! # Ok::<(), squall::Error>(())
//! ```

use crate::error::{Error, Result, require_positive};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use crate::par::*;
use crate::spectra::von_karman_energy;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

mod factor;
mod gusts;
mod plan;
mod sampler;
mod storage;
mod turbsim;
pub use factor::*;
pub use gusts::*;
pub use plan::*;
pub use sampler::*;
pub use storage::*;
pub use turbsim::*;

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
/// von Kármán (docs/models.md §2.1): `F11 = 2σ²L/(1 + y²)^{5/6}`,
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
        // the box's three f32 components must be addressable at all
        let bytes = self.n.iter().try_fold(12usize, |b, &n| b.checked_mul(n)).filter(|b| *b <= isize::MAX as usize);
        if bytes.is_none() {
            return Err(Error::Invalid(format!(
                "a {}×{}×{} box ({:e} points) is too large to address: its three float32 components need more than \
                 {} bytes",
                self.n[0],
                self.n[1],
                self.n[2],
                self.n.iter().map(|&n| n as f64).product::<f64>(),
                isize::MAX
            )));
        }
        require_positive("sigma_m_s", self.sigma_m_s, "finite and > 0 m/s")?;
        crate::error::require_within("sigma_m_s", self.sigma_m_s, 0.0, 100.0, "within (0, 100] m/s")?;
        crate::error::require_within("length_scale_m", self.length_scale_m, 1e-2, 1e6, "within [0.01, 1e6] m")?;
        Ok(())
    }

    /// Total points (saturating at `u64::MAX` for a box too large to exist).
    pub fn points(&self) -> u64 {
        self.n.iter().fold(1u64, |p, &n| p.saturating_mul(n as u64))
    }
}

/// `fftfreq` in cycles/m.
pub(super) fn freq(i: usize, n: usize, d: f64) -> f64 {
    let m = if i <= (n - 1) / 2 { i as f64 } else { i as f64 - n as f64 };
    m / (n as f64 * d)
}
