//! The spectral factor G(k) with G Gᵀ = Φ (Eqs. 12–14): the closed form and its hoisted
//! constants.

#[allow(unused_imports)]
use super::*;

/// The spectral factor G(k) (k in cycles/m) with `G Gᵀ = Φ(k)` (the closed form of
/// docs/models.md §2.1 for M4, the diagonal of Eq. 14 for M3).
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
            // docs/models.md §2.1 closed form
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
pub(super) struct FactorConstants {
    pub(super) c: f64,
    pub(super) c2: f64,
    pub(super) components: BoxComponents,
    pub(super) spectrum: BoxSpectrum,
}

impl FactorConstants {
    pub(super) fn new(sigma_m_s: f64, length_scale_m: f64, components: BoxComponents, spectrum: BoxSpectrum) -> Self {
        let (t, e0) = match spectrum {
            BoxSpectrum::VonKarman => (2.0 * PI * crate::spectra::VON_KARMAN_A * length_scale_m, 110.0 / 9.0),
            BoxSpectrum::Dryden => (2.0 * PI * length_scale_m, 16.0),
        };
        let c2 = t * t;
        let c = (e0 * sigma_m_s * sigma_m_s * length_scale_m * c2 * c2 / (4.0 * PI)).sqrt();
        Self { c, c2, components, spectrum }
    }

    pub(super) fn of(spec: &BoxSpec) -> Self {
        Self::new(spec.sigma_m_s, spec.length_scale_m, spec.components, spec.spectrum)
    }

    /// The parts of G that depend on k only through k1², k2², k3² (so a row shares them
    /// between ±k2), with `s = C (1 + c2|k|²)^(−17/12)` and `q = √(k2² + k3²)`: correlated
    /// `[s, |k|, q, s/q, 0, 0]`, uncorrelated `[s, 0, 0, √(|k|² − k1²), √(|k|² − k2²),
    /// √(|k|² − k3²)]`. The fractional power is taken in f32: its relative error (≤ 2e-7) is
    /// that of the f32 box it feeds, and f32 `powf` costs half the f64 one.
    #[inline(always)]
    pub(super) fn radial(&self, k: [f64; 3]) -> [f64; 6] {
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
    pub(super) fn assemble(&self, k: [f64; 3], r: &[f64; 6]) -> [[f64; 3]; 3] {
        let (k1, k2, k3) = (k[0], k[1], k[2]);
        let mut g = [[0.0; 3]; 3];
        let s = r[0];
        if s == 0.0 {
            return g;
        }
        match self.components {
            // R&R Eq. 14: M3, the diagonal factor √Φ_ii
            BoxComponents::Uncorrelated => {
                for i in 0..3 {
                    g[i][i] = s * r[3 + i];
                }
            }
            // R&R Eq. 13: M4, the lower-triangular (Cholesky) factor of Φ in closed form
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
    pub(super) fn factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        self.assemble(k, &self.radial(k))
    }

    /// The same spectrum with G multiplied by `factor` (the noise normalisation folded into
    /// the factor once per radial part instead of once per mode).
    pub(super) fn scaled(self, factor: f64) -> Self {
        Self { c: self.c * factor, ..self }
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
