//! Mean wind and turbulence intensities and scales as functions of height above ground.
//!
//! Robinson & Reid (1990) varied intensities and length scales with height "according to
//! the data in Ref. 16" (ESDU items 72026, 74030, 74031, 75001) and used a power-law mean
//! wind of 8 m/s at 10 m. Those ESDU items were not available to us; this module offers
//! their successor, **ESDU 85020**, and the military specification **MIL-F-8785C** (with
//! MIL-HDBK-1797's equivalent low-altitude form), which every simulator user knows.
//!
//! Heights are **above ground level** (`h = −z_NED` on squall's flat earth), never above
//! sea level. Every function here takes `h_m` in metres and returns SI values.
//!
//! Sources (formulas restated in `docs/models.md` §2.5):
//! * MIL-F-8785C §3.7.3 (low altitude, `h < 1000 ft`) and Fig. 7 (probability of exceedance
//!   of high-altitude intensity), as digitised in JSBSim `FGWinds.cpp` (`POE_Table`).
//! * ESDU 85020 (1985, amended), eqs. 4.2, 4.4, 4.5, 7.1, 7.2 and A2.14 as restated in the
//!   model specification; Counihan (1975) for the power-law exponent.
//!
//! # Example
//! MIL-F-8785C moderate intensities and the Dryden length scales at 100 m:
//! ```
//! use squall::profile::{MilF8785c, Severity, SpectrumForm, TurbulenceProfile};
//!
//! let s = MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden).at_height(100.0);
//! assert!(s.length_w_m == 100.0); // L_w = h below 1000 ft
//! assert!(s.sigma_u_m_s > s.sigma_w_m_s); // σ_u/σ_w = 1/(0.177 + 0.000823 h_ft)^0.4
//! ```

use crate::error::{Error, Result, require_positive, require_within};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use crate::units::{FOOT_M, KNOT_M_S};
use serde::{Deserialize, Serialize};

mod esdu;
mod mean_wind;
pub use esdu::Esdu85020;
pub use mean_wind::{MeanWindLaw, MeanWindProfile, counihan_exponent};

/// von Kármán's constant used by ESDU 85020 and the log law.
pub const VON_KARMAN_CONSTANT: f64 = 0.4;
/// Earth's angular rate used by ESDU 85020, rad/s.
pub const EARTH_RATE_RAD_S: f64 = 72.9e-6;

/// Turbulence intensities (standard deviations) and integral length scales at one height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurbulenceScales {
    /// σ_u, longitudinal intensity, m/s.
    pub sigma_u_m_s: f64,
    /// σ_v, lateral intensity, m/s.
    pub sigma_v_m_s: f64,
    /// σ_w, vertical intensity, m/s.
    pub sigma_w_m_s: f64,
    /// L_u, longitudinal length scale, m.
    pub length_u_m: f64,
    /// L_v, lateral length scale, m.
    pub length_v_m: f64,
    /// L_w, vertical length scale, m.
    pub length_w_m: f64,
}

impl TurbulenceScales {
    /// The same σ and L for all three components (the MIL-F-8785C convention above
    /// 2000 ft). Errors unless both are finite and > 0.
    pub fn isotropic(sigma_m_s: f64, length_scale_m: f64) -> Result<Self> {
        require_positive("sigma_m_s", sigma_m_s, "finite and > 0 m/s")?;
        require_positive("length_scale_m", length_scale_m, "finite and > 0 m")?;
        Ok(Self {
            sigma_u_m_s: sigma_m_s,
            sigma_v_m_s: sigma_m_s,
            sigma_w_m_s: sigma_m_s,
            length_u_m: length_scale_m,
            length_v_m: length_scale_m,
            length_w_m: length_scale_m,
        })
    }

    /// σ as an array `[σ_u, σ_v, σ_w]`, m/s.
    pub fn sigmas_m_s(&self) -> [f64; 3] {
        [self.sigma_u_m_s, self.sigma_v_m_s, self.sigma_w_m_s]
    }

    /// L as an array `[L_u, L_v, L_w]`, m.
    pub fn lengths_m(&self) -> [f64; 3] {
        [self.length_u_m, self.length_v_m, self.length_w_m]
    }

    fn lerp(a: &Self, b: &Self, s: f64) -> Self {
        let l = |x: f64, y: f64| x + s * (y - x);
        Self {
            sigma_u_m_s: l(a.sigma_u_m_s, b.sigma_u_m_s),
            sigma_v_m_s: l(a.sigma_v_m_s, b.sigma_v_m_s),
            sigma_w_m_s: l(a.sigma_w_m_s, b.sigma_w_m_s),
            length_u_m: l(a.length_u_m, b.length_u_m),
            length_v_m: l(a.length_v_m, b.length_v_m),
            length_w_m: l(a.length_w_m, b.length_w_m),
        }
    }
}

/// A model of turbulence intensity and scale versus height above ground.
pub trait TurbulenceProfile: Send + Sync {
    /// σ and L at height `h_m` above ground (m). Defined for every finite `h_m`: heights
    /// outside the model's range are clamped to it (see each model's docs).
    fn at_height(&self, h_m: f64) -> TurbulenceScales;

    /// `[σ_u, σ_v, σ_w]` at height `h_m` (m/s): the same bits as
    /// `at_height(h_m).sigmas_m_s()`, for callers that need no length scales (a model may
    /// skip forming them).
    #[inline]
    fn sigmas_at_height(&self, h_m: f64) -> [f64; 3] {
        self.at_height(h_m).sigmas_m_s()
    }
}

/// Height-independent σ and L (a turbulence box or filter with fixed parameters).
impl TurbulenceProfile for TurbulenceScales {
    fn at_height(&self, _h_m: f64) -> TurbulenceScales {
        *self
    }
}

/// Which spectral form the length scales are for: MIL-F-8785C gives different
/// medium/high-altitude scales for the Dryden (1750 ft) and von Kármán (2500 ft) forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumForm {
    /// Dryden rational spectra.
    #[default]
    Dryden,
    /// von Kármán spectra.
    VonKarman,
}

/// Turbulence severity as MIL-F-8785C names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Severity {
    /// W20 = 15 kt; exceedance probability 10⁻².
    Light,
    /// W20 = 30 kt; exceedance probability 10⁻³.
    #[default]
    Moderate,
    /// W20 = 45 kt; exceedance probability 10⁻⁵.
    Severe,
}

impl Severity {
    /// Wind speed at 20 ft AGL that sets the low-altitude intensity (MIL-F-8785C
    /// §3.7.3.2), m/s.
    pub fn wind_at_20_ft_m_s(self) -> f64 {
        KNOT_M_S
            * match self {
                Severity::Light => 15.0,
                Severity::Moderate => 30.0,
                Severity::Severe => 45.0,
            }
    }
    /// The probability-of-exceedance curve of MIL-F-8785C Fig. 7 for this severity.
    pub fn exceedance(self) -> Exceedance {
        match self {
            Severity::Light => Exceedance::P1e2,
            Severity::Moderate => Exceedance::P1e3,
            Severity::Severe => Exceedance::P1e5,
        }
    }
}

/// The seven probability-of-exceedance curves of MIL-F-8785C Fig. 7 (rows of JSBSim's
/// `POE_Table`; the row-to-probability labels are as JSBSim documents them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum Exceedance {
    #[serde(rename = "2e-1")]
    P2e1,
    #[serde(rename = "1e-1")]
    P1e1,
    #[serde(rename = "1e-2")]
    P1e2,
    #[serde(rename = "1e-3")]
    P1e3,
    #[serde(rename = "1e-4")]
    P1e4,
    #[serde(rename = "1e-5")]
    P1e5,
    #[serde(rename = "1e-6")]
    P1e6,
}

impl Exceedance {
    fn row(self) -> usize {
        self as usize
    }
}

/// Altitudes of MIL-F-8785C Fig. 7 as digitised by JSBSim, ft.
const POE_ALTITUDE_FT: [f64; 12] =
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];
/// σ (ft/s) of MIL-F-8785C Fig. 7 per exceedance curve (rows) and altitude (columns).
const POE_SIGMA_FT_S: [[f64; 12]; 7] = [
    [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
];

/// MIL-F-8785C turbulence intensities and scales versus height.
///
/// * `h < 1000 ft` (low altitude, §3.7.3.3, h clipped at ≥ 10 ft): `L_w = h`,
///   `L_u = L_v = h/(0.177 + 0.000823 h)^1.2`, `σ_w = 0.1 W20`,
///   `σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4` (h in ft). The same scales serve the Dryden
///   and von Kármán forms, as in MIL-F-8785C.
/// * `h ≥ 2000 ft`: `L = 1750 ft` (Dryden) or `2500 ft` (von Kármán) for all components,
///   `σ_u = σ_v = σ_w` from Fig. 7, linear in altitude between its points and held
///   constant beyond 80 000 ft.
/// * `1000 ≤ h < 2000 ft`: **the outputs** (σ and L per component) are interpolated
///   linearly in height between the low-altitude values at 1000 ft and the high-altitude
///   values at 2000 ft (the MathWorks Aerospace Blockset choice; JSBSim instead
///   interpolates its parameters — documented difference, ≤ 3 % in σ at 1500 ft).
///
/// The low-altitude form is also MIL-HDBK-1797's, whose `L_v = L_u/2, L_w = h/2` with
/// doubled scales in the spectra give the same spectra (docs/models.md §2.3).
///
/// The fields are private so every value is valid: build it with [`MilF8785c::new`] or
/// [`MilF8785c::try_custom`]; deserializing goes through the same check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MilF8785cFields")]
pub struct MilF8785c {
    /// W20, mean wind speed at 20 ft (6.096 m) AGL that sets the low-altitude intensity, m/s.
    wind_at_20_ft_m_s: f64,
    /// Which Fig. 7 curve sets the high-altitude intensity.
    exceedance: Exceedance,
    /// Which spectral form the scales are for.
    form: SpectrumForm,
}

/// The serialized fields of [`MilF8785c`], checked by [`MilF8785c::try_custom`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MilF8785cFields {
    wind_at_20_ft_m_s: f64,
    exceedance: Exceedance,
    form: SpectrumForm,
}

impl TryFrom<MilF8785cFields> for MilF8785c {
    type Error = crate::error::Error;
    fn try_from(f: MilF8785cFields) -> Result<Self> {
        Self::try_custom(f.wind_at_20_ft_m_s, f.exceedance, f.form)
    }
}

impl MilF8785c {
    /// 1000 ft in metres: top of the low-altitude model.
    pub const LOW_ALTITUDE_TOP_M: f64 = 1000.0 * FOOT_M;
    /// 2000 ft in metres: bottom of the high-altitude model.
    pub const HIGH_ALTITUDE_BOTTOM_M: f64 = 2000.0 * FOOT_M;
    /// 80 000 ft in metres: top of Fig. 7; σ is held constant above.
    pub const TABLE_TOP_M: f64 = 80_000.0 * FOOT_M;

    /// The standard light/moderate/severe set.
    pub fn new(severity: Severity, form: SpectrumForm) -> Self {
        Self { wind_at_20_ft_m_s: severity.wind_at_20_ft_m_s(), exceedance: severity.exceedance(), form }
    }

    /// A custom W20 (finite, ≥ 0 and ≤ 100 m/s) with any exceedance curve.
    pub fn try_custom(wind_at_20_ft_m_s: f64, exceedance: Exceedance, form: SpectrumForm) -> Result<Self> {
        require_within("wind_at_20_ft_m_s", wind_at_20_ft_m_s, 0.0, 100.0, "finite, within [0, 100] m/s")?;
        Ok(Self { wind_at_20_ft_m_s, exceedance, form })
    }

    /// W20, the mean wind speed at 20 ft (6.096 m) AGL that sets the low-altitude
    /// intensity, m/s.
    pub fn wind_at_20_ft_m_s(&self) -> f64 {
        self.wind_at_20_ft_m_s
    }

    /// The Fig. 7 curve that sets the high-altitude intensity.
    pub fn exceedance(&self) -> Exceedance {
        self.exceedance
    }

    /// The spectral form the length scales are for.
    pub fn form(&self) -> SpectrumForm {
        self.form
    }

    /// Low-altitude σ and L (MIL-F-8785C §3.7.3.3), valid below 1000 ft; `h_m` is clipped
    /// to ≥ 10 ft.
    pub fn low_altitude(&self, h_m: f64) -> TurbulenceScales {
        let h_ft = (h_m / FOOT_M).clamp(10.0, 1000.0);
        let d = 0.177 + 0.000823 * h_ft;
        let l_uv_ft = h_ft / d.powf(1.2);
        let sigma_w = 0.1 * self.wind_at_20_ft_m_s;
        let sigma_uv = sigma_w / d.powf(0.4);
        TurbulenceScales {
            sigma_u_m_s: sigma_uv,
            sigma_v_m_s: sigma_uv,
            sigma_w_m_s: sigma_w,
            length_u_m: l_uv_ft * FOOT_M,
            length_v_m: l_uv_ft * FOOT_M,
            length_w_m: h_ft * FOOT_M,
        }
    }

    /// High-altitude σ (Fig. 7, linear interpolation in altitude) and L, valid above
    /// 2000 ft; held constant above 80 000 ft and below 500 ft.
    pub fn high_altitude(&self, h_m: f64) -> TurbulenceScales {
        let sigma = linear_in_table(&POE_ALTITUDE_FT, &POE_SIGMA_FT_S[self.exceedance.row()], h_m / FOOT_M) * FOOT_M;
        let l = match self.form {
            SpectrumForm::Dryden => 1750.0,
            SpectrumForm::VonKarman => 2500.0,
        } * FOOT_M;
        TurbulenceScales {
            sigma_u_m_s: sigma,
            sigma_v_m_s: sigma,
            sigma_w_m_s: sigma,
            length_u_m: l,
            length_v_m: l,
            length_w_m: l,
        }
    }
}

impl TurbulenceProfile for MilF8785c {
    fn at_height(&self, h_m: f64) -> TurbulenceScales {
        if h_m.is_nan() || h_m < Self::LOW_ALTITUDE_TOP_M {
            self.low_altitude(if h_m.is_nan() { 0.0 } else { h_m })
        } else if h_m >= Self::HIGH_ALTITUDE_BOTTOM_M {
            self.high_altitude(h_m)
        } else {
            let s = (h_m - Self::LOW_ALTITUDE_TOP_M) / (Self::HIGH_ALTITUDE_BOTTOM_M - Self::LOW_ALTITUDE_TOP_M);
            TurbulenceScales::lerp(
                &self.low_altitude(Self::LOW_ALTITUDE_TOP_M),
                &self.high_altitude(Self::HIGH_ALTITUDE_BOTTOM_M),
                s,
            )
        }
    }
}

/// Piecewise-linear interpolation in a table on an increasing grid, the end values held
/// outside it (and for a NaN `x`): the one linear table lookup of squall (the MIL-F-8785C
/// high-altitude table here, the 747's ground-effect factors in squall-sim). `grid` and
/// `values` have the same length ≥ 1.
#[inline]
pub fn linear_in_table(grid: &[f64], values: &[f64], x: f64) -> f64 {
    let n = grid.len();
    if !(x > grid[0]) {
        return values[0];
    }
    if x >= grid[n - 1] {
        return values[n - 1];
    }
    let mut i = 0;
    while x > grid[i + 1] {
        i += 1;
    }
    let f = (x - grid[i]) / (grid[i + 1] - grid[i]);
    values[i] + f * (values[i + 1] - values[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deserialized_mil_model_is_checked_like_a_built_one() {
        let good = MilF8785c::new(Severity::Severe, SpectrumForm::VonKarman);
        let text = toml::to_string(&good).unwrap();
        assert_eq!(toml::from_str::<MilF8785c>(&text).unwrap(), good);
        let w20 = good.wind_at_20_ft_m_s();
        for bad in ["-1.0", "150.0", "nan"] {
            let t = text.replace(&format!("wind_at_20_ft_m_s = {w20:?}"), &format!("wind_at_20_ft_m_s = {bad}"));
            assert_ne!(t, text, "the field was replaced");
            let e = toml::from_str::<MilF8785c>(&t).unwrap_err().to_string();
            assert!(e.contains("wind_at_20_ft_m_s must be finite, within [0, 100] m/s"), "{bad}: {e}");
        }
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    /// docs/verification.md, check 12: MIL-F-8785C low-altitude table (moderate, W20 = 30 kt).
    #[test]
    fn mil_low_altitude_table() {
        let m = MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden);
        let sigma_w_ft_s = 5.0634; // 0.1 × 30 kt in ft/s
        let table = [
            (10.0, 75.64, 1.9630),
            (50.0, 310.79, 1.8386),
            (100.0, 505.17, 1.7158),
            (200.0, 725.79, 1.5367),
            (300.0, 840.24, 1.4096),
            (500.0, 944.66, 1.2362),
            (1000.0, 1000.00, 1.0000),
        ];
        for (h_ft, lu_ft, ratio) in table {
            let s = m.at_height(h_ft * FOOT_M - if h_ft == 1000.0 { 1e-9 } else { 0.0 });
            assert!(close(s.length_u_m / FOOT_M, lu_ft, 1e-4), "Lu at {h_ft} ft: {}", s.length_u_m / FOOT_M);
            assert!(close(s.length_v_m, s.length_u_m, 1e-15));
            assert!(close(s.length_w_m / FOOT_M, h_ft, 1e-6));
            assert!(close(s.sigma_w_m_s / FOOT_M, sigma_w_ft_s, 1e-4));
            assert!(close(s.sigma_u_m_s / s.sigma_w_m_s, ratio, 1e-4), "σu/σw at {h_ft} ft");
        }
        // SI anchor: h = 100 m → Lu = 262.794 m, σu/σw = 1.37998.
        let s = m.at_height(100.0);
        assert!(close(s.length_u_m, 262.794, 1e-5));
        assert!(close(s.sigma_u_m_s / s.sigma_w_m_s, 1.37998, 1e-5));
        // Below 10 ft the height is clipped.
        assert_eq!(m.at_height(0.0), m.at_height(10.0 * FOOT_M));
    }

    #[test]
    fn mil_continuity_at_1000_and_2000_ft() {
        for sev in [Severity::Light, Severity::Moderate, Severity::Severe] {
            for form in [SpectrumForm::Dryden, SpectrumForm::VonKarman] {
                let m = MilF8785c::new(sev, form);
                for edge in [MilF8785c::LOW_ALTITUDE_TOP_M, MilF8785c::HIGH_ALTITUDE_BOTTOM_M] {
                    let a = m.at_height(edge - 1e-7);
                    let b = m.at_height(edge + 1e-7);
                    for (x, y) in
                        a.sigmas_m_s().iter().zip(b.sigmas_m_s()).chain(a.lengths_m().iter().zip(b.lengths_m()))
                    {
                        assert!((x - y).abs() < 1e-6, "{sev:?} {form:?} jump at {edge} m: {x} vs {y}");
                    }
                }
                // At 1000 ft the low-altitude model is isotropic (σu = σv = σw, L = 1000 ft).
                let s = m.low_altitude(MilF8785c::LOW_ALTITUDE_TOP_M);
                assert!(close(s.sigma_u_m_s, s.sigma_w_m_s, 1e-3));
                assert!(close(s.length_u_m, 1000.0 * FOOT_M, 1e-3));
            }
        }
    }

    /// docs/verification.md, check 13: POE table values and interpolation at 2000 ft.
    #[test]
    fn mil_exceedance_interpolation() {
        let at = |sev: Severity, h_ft: f64| {
            MilF8785c::new(sev, SpectrumForm::Dryden).at_height(h_ft * FOOT_M).sigma_u_m_s / FOOT_M
        };
        assert!(close(at(Severity::Light, 2000.0), 6.9625, 1e-9));
        assert!(close(at(Severity::Moderate, 2000.0), 9.7250, 1e-9));
        assert!(close(at(Severity::Severe, 2000.0), 18.2750, 1e-9));
        assert!(close(at(Severity::Light, 10000.0), 6.0, 1e-9));
        assert!(close(at(Severity::Moderate, 10000.0), 9.4, 1e-9));
        assert!(close(at(Severity::Severe, 10000.0), 23.1, 1e-9));
        // Table points are reproduced and the end is held.
        assert!(close(at(Severity::Severe, 25000.0), 20.0, 1e-12));
        assert!(close(at(Severity::Severe, 90000.0), 5.1, 1e-12));
        let m = MilF8785c::new(Severity::Light, SpectrumForm::VonKarman).at_height(3000.0);
        assert!(close(m.length_w_m, 2500.0 * FOOT_M, 1e-12));
        let m = MilF8785c::new(Severity::Light, SpectrumForm::Dryden).at_height(3000.0);
        assert!(close(m.length_w_m, 1750.0 * FOOT_M, 1e-12));
    }

    #[test]
    fn mil_interpolates_outputs_between_1000_and_2000_ft() {
        let m = MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden);
        let lo = m.low_altitude(MilF8785c::LOW_ALTITUDE_TOP_M);
        let hi = m.high_altitude(MilF8785c::HIGH_ALTITUDE_BOTTOM_M);
        let mid = m.at_height(1500.0 * FOOT_M);
        assert!(close(mid.sigma_w_m_s, 0.5 * (lo.sigma_w_m_s + hi.sigma_w_m_s), 1e-12));
        assert!(close(mid.length_u_m, 0.5 * (lo.length_u_m + hi.length_u_m), 1e-12));
        // (5.0634 + 9.7250)/2 ft/s = 7.3942 ft/s, the value docs/models.md §2.5 gives for 1500 ft.
        assert!(close(mid.sigma_w_m_s / FOOT_M, 7.3942, 1e-4));
    }

    #[test]
    fn mil_rejects_bad_custom_w20() {
        assert!(MilF8785c::try_custom(-1.0, Exceedance::P1e3, SpectrumForm::Dryden).is_err());
        assert!(MilF8785c::try_custom(f64::NAN, Exceedance::P1e3, SpectrumForm::Dryden).is_err());
        assert!(MilF8785c::try_custom(10.0, Exceedance::P1e6, SpectrumForm::Dryden).is_ok());
    }

    /// docs/verification.md, check 15: ESDU 85020 example (z0 = 0.03 m, U10 = 8 m/s, φ = 43.7°).
    #[test]
    fn esdu_85020_example_profile() {
        let e = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).unwrap();
        assert!(close(e.coriolis_per_s(), 1.0073e-4, 1e-4));
        assert!(close(e.friction_velocity_m_s(), 0.5449, 1e-3));
        assert!(close(e.depth_m(), 901.5, 1e-3));
        let rows = [
            (10.0, 8.000, 1.4702, 0.8090, 83.5, 7.0),
            (30.0, 9.670, 1.4911, 0.8238, 153.7, 13.0),
            (100.0, 11.918, 1.3044, 0.7522, 230.8, 22.1),
            (300.0, 15.153, 0.9446, 0.7050, 233.3, 48.5),
        ];
        for (z, u, su, sw, lu, lw) in rows {
            let s = e.at_height(z);
            assert!(close(e.mean_speed_m_s(z), u, 1e-3), "U({z})");
            assert!(close(s.sigma_u_m_s, su, 1e-3), "σu({z}) = {}", s.sigma_u_m_s);
            assert!(close(s.sigma_w_m_s, sw, 1e-3), "σw({z}) = {}", s.sigma_w_m_s);
            assert!(close(s.length_u_m, lu, 1e-3), "Lu({z}) = {}", s.length_u_m);
            // xLw is quoted to 0.1 m: allow half a unit in the last place.
            assert!((s.length_w_m - lw).abs() <= 0.05 + 1e-9, "Lw({z}) = {}", s.length_w_m);
        }
    }

    #[test]
    fn esdu_clamps_and_rejects() {
        let e = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).unwrap();
        let (lo, hi) = e.valid_heights_m();
        assert_eq!(e.at_height(5000.0), e.at_height(hi));
        assert_eq!(e.at_height(-3.0), e.at_height(lo));
        let s = e.at_height(f64::NAN);
        assert!(s.sigma_u_m_s.is_finite());
        assert!(Esdu85020::new(0.0, 8.0, 10.0, 0.7).is_err());
        assert!(Esdu85020::new(0.03, 8.0, 10.0, 0.0).is_err());
        assert!(Esdu85020::new(0.03, f64::NAN, 10.0, 0.7).is_err());
    }
}
