//! Helpers shared by the box tests (field3d.rs, field3d_variance.rs).

use squall::field3d::{BoxComponents, BoxSpec, BoxSpectrum, LowWavenumberCorrection};

/// A von Kármán box spec: `n` points at spacing `d` (m) on every axis, σ = 1 m/s, length
/// scale `l` (m), no low-wavenumber correction.
pub fn spec(n: [usize; 3], d: f64, l: f64, c: BoxComponents) -> BoxSpec {
    BoxSpec {
        n,
        spacing_m: [d; 3],
        sigma_m_s: 1.0,
        length_scale_m: l,
        components: c,
        spectrum: BoxSpectrum::VonKarman,
        low_wavenumber_correction: LowWavenumberCorrection::Off,
    }
}
