//! Intensity sources, the model kinds, and the models' theoretical spectra (verification
//! oracles).

#[allow(unused_imports)]
use super::*;

/// A profile that is either fixed, MIL-F-8785C or ESDU 85020 (for configuration files and
/// the CLI, without dynamic dispatch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Intensity {
    /// Fixed σ and L.
    Fixed(TurbulenceScales),
    /// MIL-F-8785C versus height.
    Mil(crate::profile::MilF8785c),
    /// ESDU 85020 versus height.
    Esdu(crate::profile::Esdu85020),
}

impl TurbulenceProfile for Intensity {
    #[inline]
    fn at_height(&self, h_m: f64) -> TurbulenceScales {
        match self {
            Intensity::Fixed(s) => *s,
            Intensity::Mil(m) => m.at_height(h_m),
            Intensity::Esdu(e) => e.at_height(h_m),
        }
    }

    #[inline]
    fn sigmas_at_height(&self, h_m: f64) -> [f64; 3] {
        match self {
            Intensity::Esdu(e) => e.sigmas_at_height(h_m),
            _ => self.at_height(h_m).sigmas_m_s(),
        }
    }
}

// ---------------------------------------------------------------------------------------
// Theoretical spectra of the models (verification oracles)
// ---------------------------------------------------------------------------------------

/// The turbulence models, one name for each wherever a model is chosen: the scenario
/// files' `model` key (serde), `squall turbulence --model` and the Python package (through
/// [`TurbulenceKind::name`] and [`str::parse`]). Robinson & Reid's M1–M4 and the two
/// MIL-F-8785C models; M2 is also accepted as `sdg` (statistical discrete gusts), its name
/// on the command line before the names were made one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceKind {
    /// Robinson & Reid's M1: the modulated time-domain model (Dryden u, v, w, roll and yaw
    /// filters, the Eq. 17 pitch gust, shared noise sources).
    M1,
    /// M2: statistical discrete gusts (ramp and exponential washout, intermittency F).
    #[serde(alias = "sdg")]
    M2,
    /// M3: the 3-D spectral von Kármán box (Eqs. 8–13), uncorrelated components.
    M3,
    /// M4: the 3-D spectral von Kármán box with the u–w correlation (Eq. 14).
    M4,
    /// MIL-F-8785C Dryden filters.
    Dryden,
    /// MIL-F-8785C von Kármán (shaping filters: accurate, or MIL-HDBK-1797's rational
    /// approximations).
    VonKarman,
}

impl TurbulenceKind {
    /// Every model, in the paper's order then the MIL models.
    pub const ALL: [TurbulenceKind; 6] = [Self::M1, Self::M2, Self::M3, Self::M4, Self::Dryden, Self::VonKarman];

    /// The model's name in scenario files, on the command line and in Python (`m1`, `m2`,
    /// `m3`, `m4`, `dryden`, `von-karman`; the serde name).
    pub fn name(self) -> &'static str {
        match self {
            Self::M1 => "m1",
            Self::M2 => "m2",
            Self::M3 => "m3",
            Self::M4 => "m4",
            Self::Dryden => "dryden",
            Self::VonKarman => "von-karman",
        }
    }

    /// Other names the model is accepted under (`sdg` for M2).
    pub fn aliases(self) -> &'static [&'static str] {
        if self == Self::M2 { &["sdg"] } else { &[] }
    }

    /// A one-line description (the command line's help for each value).
    pub fn description(self) -> &'static str {
        match self {
            Self::M1 => "Robinson & Reid's modulated time-domain model M1",
            Self::M2 => "statistical discrete gusts M2 (also accepted as sdg)",
            Self::M3 => "3-D spectral von Kármán box M3, uncorrelated components",
            Self::M4 => "3-D spectral von Kármán box M4, u–w correlated",
            Self::Dryden => "MIL-F-8785C Dryden filters",
            Self::VonKarman => "MIL-F-8785C von Kármán shaping filters",
        }
    }

    /// A time-domain model (filters or gust trains stepped in time: M1, M2, Dryden, von
    /// Kármán); `false` for the 3-D boxes M3 and M4, which are generated as a field.
    pub fn is_time_domain(self) -> bool {
        !matches!(self, Self::M3 | Self::M4)
    }
}

impl std::fmt::Display for TurbulenceKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TurbulenceKind {
    type Err = Error;

    /// A model by its [`name`](TurbulenceKind::name) or an alias; the error lists the names.
    fn from_str(s: &str) -> Result<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s || k.aliases().contains(&s)).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
            Error::Invalid(format!("unknown turbulence model {s:?}: one of {}", names.join(", ")))
        })
    }
}

/// Which of Eq. 7's two yaw gusts a time-domain model's one yaw output is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum YawGust {
    /// `r1_G = −∂W_x/∂y`, the spanwise gradient of u (the 747's rolling-moment term).
    R1,
    /// `r2_G = ∂W_y/∂x`, the along-path gradient of v (MIL-F-8785C's `r_g`; yawing moment
    /// and side force).
    R2,
}

impl TurbulenceKind {
    /// Which yaw gust the model's `r` output is: r1_G for M1 (filtered from the u source,
    /// Robinson & Reid's "yawing gust r1_G") and for M2 with the paper's wingtip trains
    /// (`−(u_R − u_L)/b`); r2_G for the MIL-F-8785C Dryden and von Kármán models (MIL's
    /// `r_g = ∂v_g/∂x`) and M2's default gradient trains (which carry MIL's r).
    /// `None` for the boxes M3 and M4, whose gust rates come from the four-point model's
    /// differences (both r1_G and r2_G).
    pub fn yaw_gust(self, sdg_rotary: SdgRotary) -> Option<YawGust> {
        match self {
            Self::M1 => Some(YawGust::R1),
            Self::M2 if sdg_rotary == SdgRotary::PaperWingtips => Some(YawGust::R1),
            Self::M2 | Self::Dryden | Self::VonKarman => Some(YawGust::R2),
            Self::M3 | Self::M4 => None,
        }
    }

    /// The MIL-F-8785C spectral form whose length scales go with this model (the one rule
    /// for the CLI and the scenarios; the scales differ above 2000 ft, 1750 ft vs 2500 ft):
    /// Dryden for the Dryden model, M1 (Dryden filters) and M2 (Dryden reference
    /// intensities), von Kármán for the von Kármán model and for the boxes M3 and M4 (the
    /// paper's box spectrum; a scenario's `box_spectrum = "dryden"` chooses the other).
    pub fn spectrum_form(self) -> crate::profile::SpectrumForm {
        match self {
            Self::VonKarman | Self::M3 | Self::M4 => crate::profile::SpectrumForm::VonKarman,
            Self::Dryden | Self::M1 | Self::M2 => crate::profile::SpectrumForm::Dryden,
        }
    }

    /// The model of this kind with intensities from `profile`, started at `airspeed_m_s`,
    /// `height_m` with step `dt_s` and master seed `seed` (the one place that maps a kind to
    /// its constructor, for the CLI, scenarios and reports). The boxes M3 and M4 are not
    /// time-domain models: an error (they are generated by [`crate::field3d`]).
    pub fn build<P: TurbulenceProfile + 'static>(
        self,
        profile: P,
        settings: TimeDomainSettings,
        airspeed_m_s: f64,
        height_m: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Box<dyn TurbulenceModel>> {
        let (v, h) = (airspeed_m_s, height_m);
        Ok(match self {
            TurbulenceKind::Dryden => {
                Box::new(MilTurbulence::new(crate::profile::SpectrumForm::Dryden, profile, settings, v, h, dt_s, seed)?)
            }
            TurbulenceKind::VonKarman => Box::new(MilTurbulence::new(
                crate::profile::SpectrumForm::VonKarman,
                profile,
                settings,
                v,
                h,
                dt_s,
                seed,
            )?),
            TurbulenceKind::M1 => Box::new(M1::new(profile, settings, v, h, dt_s, seed)?),
            TurbulenceKind::M2 => Box::new(StatisticalDiscreteGusts::new(profile, settings, h, seed)?),
            TurbulenceKind::M3 | TurbulenceKind::M4 => return Err(not_time_domain(self)),
        })
    }
}

/// The error for a box model (M3, M4) where a time-domain model is needed.
fn not_time_domain(kind: TurbulenceKind) -> Error {
    Error::Invalid(format!(
        "{} is a 3-D spectral box, not a time-domain model: make it with `squall box` or a scenario's \
         [atmosphere.turbulence] (time-domain models: m1, m2, dryden, von-karman)",
        kind.name().to_uppercase()
    ))
}

/// Fourier transform of the unit SDG element of length H at wavenumber Ω (rad/m):
/// `ĝ = [e^{−iΩH}(1 + iΩH) − 1]/(HΩ²) + H e^{−iΩH}/(1 + iΩH)` (ĝ(0) = 1.5 H).
pub fn sdg_element_transform(omega_rad_m: f64, gust_length_m: f64) -> realfft::num_complex::Complex<f64> {
    use realfft::num_complex::Complex;
    let h = gust_length_m;
    let k = omega_rad_m;
    if (k * h).abs() < 1e-6 {
        return Complex::new(1.5 * h, -k * h * h * (1.0 / 3.0 + 1.0));
    }
    let e = Complex::new(0.0, -k * h).exp();
    let ikh = Complex::new(0.0, k * h);
    (e * (Complex::new(1.0, 0.0) + ikh) - 1.0) / (h * k * k) + e * h / (Complex::new(1.0, 0.0) + ikh)
}

/// One-sided spatial PSD per rad/m of a unit-σ SDG train with length scale `l`
/// (Campbell: `Φ(Ω) = Σ_j ν_j A_j² |ĝ_j(Ω)|²/π`).
pub fn sdg_unit_psd(cal: &SdgCalibration, l: f64, omega_rad_m: f64) -> f64 {
    let amps = SDG_BAND_LENGTHS_OVER_L.map(|h| cal.amplitude * h.powf(1.0 / 3.0));
    train_psd(cal.coverage, &amps, l, omega_rad_m)
}

/// The theoretical one-sided temporal PSD per Hz of component `c` of a model at airspeed
/// `airspeed_m_s` (continuous process, no aliasing): the target spectra (exact von Kármán
/// for the von Kármán model, so plots show the rational filters' error), squall's r1 filter (docs/models.md §2.3)
/// and the Eq. 17 delay for M1 (`|1 − e^{−iωτ}|² Φ_w / l_h²`, τ = l_h/V), Campbell's PSD
/// for the discrete gusts. σ(t) modulation leaves these unchanged (Eq. 15).
pub fn model_psd_per_hz(
    kind: TurbulenceKind,
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    settings: &TimeDomainSettings,
    airspeed_m_s: f64,
    f_hz: f64,
) -> Result<f64> {
    use crate::spectra::{Component as C, Spectra1d, temporal_psd_per_hz};
    let v = airspeed_m_s;
    let b = settings.span_m;
    let lh = settings.tail_arm_m;
    let omega = 2.0 * PI * f_hz;
    let delay_q = |phi_w: &dyn Fn(f64) -> f64| {
        let tau = lh / v;
        2.0 * (1.0 - (omega * tau).cos()) / (lh * lh) * temporal_psd_per_hz(phi_w, v, f_hz)
    };
    let yaw_from_u = |om: f64| {
        let (su, lu) = (scales.sigma_u_m_s, scales.length_u_m);
        (su * su / lu) * 0.8 * (PI * lu / (4.0 * b)).powf(1.0 / 3.0) / (1.0 + (4.0 * b * om / PI).powi(2))
    };
    Ok(match kind {
        TurbulenceKind::Dryden => temporal_psd_per_hz(|om| Spectra1d::dryden(*scales, b).psd(c, om), v, f_hz),
        TurbulenceKind::VonKarman => temporal_psd_per_hz(|om| Spectra1d::von_karman(*scales, b).psd(c, om), v, f_hz),
        TurbulenceKind::M1 => {
            let d = Spectra1d::dryden(*scales, b);
            match (c, settings.pitch_gust) {
                (C::R, _) => temporal_psd_per_hz(yaw_from_u, v, f_hz),
                (C::Q, PitchGust::TailDelay) => delay_q(&|om| d.psd(C::W, om)),
                _ => temporal_psd_per_hz(|om| d.psd(c, om), v, f_hz),
            }
        }
        TurbulenceKind::M2 => {
            let cal = SdgCalibration::for_kurtosis(settings.kurtosis)?;
            let unit = |l: f64, om: f64| sdg_unit_psd(&cal, l, om);
            let s = scales;
            match c {
                C::U => temporal_psd_per_hz(|om| s.sigma_u_m_s.powi(2) * unit(s.length_u_m, om), v, f_hz),
                C::V => temporal_psd_per_hz(|om| s.sigma_v_m_s.powi(2) * unit(s.length_v_m, om), v, f_hz),
                C::W => temporal_psd_per_hz(|om| s.sigma_w_m_s.powi(2) * unit(s.length_w_m, om), v, f_hz),
                C::P | C::Q | C::R if settings.sdg_rotary == SdgRotary::GradientTrains => {
                    let r = sdg_rotary_reference(c, s, b).ok_or_else(|| Error::Invalid("rotary".into()))?;
                    let rc = SdgRotaryCalibration::new(settings.kurtosis, r.separation_m, r.length_scale_m)?;
                    temporal_psd_per_hz(|om| r.variance_rad2_s2 * rc.unit_psd(r.length_scale_m, om), v, f_hz)
                }
                C::P => {
                    temporal_psd_per_hz(|om| 2.0 * s.sigma_w_m_s.powi(2) * unit(s.length_w_m, om) / (b * b), v, f_hz)
                }
                C::R => {
                    temporal_psd_per_hz(|om| 2.0 * s.sigma_u_m_s.powi(2) * unit(s.length_u_m, om) / (b * b), v, f_hz)
                }
                C::Q => delay_q(&|om| s.sigma_w_m_s.powi(2) * unit(s.length_w_m, om)),
            }
        }
        TurbulenceKind::M3 | TurbulenceKind::M4 => return Err(not_time_domain(kind)),
    })
}

/// [`model_psd_per_hz`] for the process as sampled every `dt_s`: the continuous spectrum
/// folded at `f_s = 1/dt` (Σ_k S(f + k f_s), |k| ≤ 40), except for the accurate von
/// Kármán filters, which are band-limited by design ([`crate::ladder`]): for them it is
/// the continuous spectrum itself (0 ≤ f ≤ 1/(2Δt)). For the Eq. 17 pitch gust the
/// folding applies to w, which is what is sampled, and the delay filter
/// `|1 − e^{−iωτ}|²/l_h²` multiplies the folded spectrum (linear interpolation of the delayed
/// sample is neglected).
pub fn sampled_model_psd_per_hz(
    kind: TurbulenceKind,
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    settings: &TimeDomainSettings,
    airspeed_m_s: f64,
    f_hz: f64,
    dt_s: f64,
) -> Result<f64> {
    use crate::spectra::Component as C;
    let fs = 1.0 / dt_s;
    let fold = |c: C| -> Result<f64> {
        let mut s = model_psd_per_hz(kind, c, scales, settings, airspeed_m_s, f_hz.abs())?;
        for k in 1..=40 {
            let k = k as f64 * fs;
            s += model_psd_per_hz(kind, c, scales, settings, airspeed_m_s, (f_hz + k).abs())?;
            s += model_psd_per_hz(kind, c, scales, settings, airspeed_m_s, (f_hz - k).abs())?;
        }
        Ok(s)
    };
    if kind == TurbulenceKind::VonKarman && settings.von_karman_filter == VonKarmanFilter::Accurate {
        // band-limited by design: the exact spectrum in band, nothing folded
        return model_psd_per_hz(kind, c, scales, settings, airspeed_m_s, f_hz.abs());
    }
    let delay_q = c == C::Q
        && ((kind == TurbulenceKind::M2 && settings.sdg_rotary == SdgRotary::PaperWingtips)
            || (kind == TurbulenceKind::M1 && settings.pitch_gust == PitchGust::TailDelay));
    if delay_q {
        let lh = settings.tail_arm_m;
        let tau = lh / airspeed_m_s;
        let omega = 2.0 * PI * f_hz;
        Ok(2.0 * (1.0 - (omega * tau).cos()) / (lh * lh) * fold(C::W)?)
    } else {
        fold(c)
    }
}
