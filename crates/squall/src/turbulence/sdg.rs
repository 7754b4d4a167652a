//! M2, statistical discrete gusts.

#[allow(unused_imports)]
use super::*;

/// Gust lengths of the SDG bands as multiples of the component's length scale L:
/// octaves from L/32 to 2L (squall's choice, docs/models.md §2.4).
pub const SDG_BAND_LENGTHS_OVER_L: [f64; 7] = [1.0 / 32.0, 1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5, 1.0, 2.0];

/// Arrivals of a band more than this many gust lengths before the end of a step are not
/// generated: their washout there is below `e^{−(40−1)}` ≈ 1e-17 of their amplitude. The
/// Poisson arrivals restart at that horizon (memoryless), so a step of any length costs at
/// most ~40 × coverage arrivals per band and stays exact.
pub(super) const SDG_HORIZON_LENGTHS: f64 = 40.0;

/// The ramp-and-washout element per unit amplitude, over distance s (m) from its start,
/// gust length H (ramp length = washout length = H): `s/H` on [0, H], `e^{−(s−H)/H}` after.
pub fn sdg_element(s_m: f64, gust_length_m: f64) -> f64 {
    if s_m < 0.0 {
        0.0
    } else if s_m <= gust_length_m {
        s_m / gust_length_m
    } else {
        (-(s_m - gust_length_m) / gust_length_m).exp()
    }
}

/// Campbell-theorem calibration of the SDG trains (docs/models.md §2.4): with ramp =
/// washout = H_j, `∫g² = (5/6)H_j`, `∫g⁴ = 0.45 H_j`. Band amplitudes
/// `A_j = a σ (H_j/L)^{1/3}` and arrival rates per metre `ν_j = c/H_j` (equal coverage)
/// give `var = c a² σ² (5/6) Σh^{2/3}` and excess kurtosis
/// `0.45 Σh^{4/3}/(c (5/6)² (Σh^{2/3})²)`; solving for `c` and `a` sets both exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdgCalibration {
    /// Coverage `c = ν_j H_j` (mean number of gusts of a band starting within one length).
    pub coverage: f64,
    /// Amplitude factor `a` (per unit σ).
    pub amplitude: f64,
}

impl SdgCalibration {
    /// Calibrate for kurtosis K > 3 (and ≤ 9).
    pub fn for_kurtosis(kurtosis: f64) -> Result<Self> {
        check_sdg_kurtosis(kurtosis)?;
        let s23: f64 = SDG_BAND_LENGTHS_OVER_L.iter().map(|h| h.powf(2.0 / 3.0)).sum();
        let s43: f64 = SDG_BAND_LENGTHS_OVER_L.iter().map(|h| h.powf(4.0 / 3.0)).sum();
        let coverage = 0.45 * s43 / ((kurtosis - 3.0) * (25.0 / 36.0) * s23 * s23);
        let amplitude = (1.0 / (coverage * (5.0 / 6.0) * s23)).sqrt();
        Ok(Self { coverage, amplitude })
    }

    /// Intermittency F ↔ kurtosis: `K = 3/(1 − F)` (module docs; F = 0.4 ↔ K = 5).
    pub fn kurtosis_from_intermittency(f: f64) -> Result<f64> {
        require_within("intermittency", f, 0.0, 2.0 / 3.0, "within (0, 2/3] (kurtosis 3/(1 − F) ≤ 9)")?;
        if f == 0.0 {
            return Err(Error::OutOfRange { name: "intermittency", value: f, allowed: "within (0, 2/3]" });
        }
        Ok(3.0 / (1.0 - f))
    }

    /// Theoretical variance per unit σ² (= 1 by construction) and kurtosis of a train.
    pub fn moments(&self) -> (f64, f64) {
        let amps = SDG_BAND_LENGTHS_OVER_L.map(|h| self.amplitude * h.powf(1.0 / 3.0));
        train_moments(self.coverage, &amps)
    }
}

pub(super) fn check_sdg_kurtosis(kurtosis: f64) -> Result<()> {
    if !(kurtosis > 3.0 && kurtosis <= 9.0) {
        return Err(Error::OutOfRange {
            name: "kurtosis",
            value: kurtosis,
            allowed: "within (3, 9] for discrete gusts",
        });
    }
    Ok(())
}

/// Campbell's variance and kurtosis of a train with coverage `c` and band amplitudes
/// `A_j`: `var = c (5/6) ΣA_j²`, `K = 3 + 0.45 ΣA_j⁴/(c ((5/6) ΣA_j²)²)`.
pub(super) fn train_moments(coverage: f64, amps: &[f64; 7]) -> (f64, f64) {
    let s2: f64 = amps.iter().map(|a| a * a).sum();
    let s4: f64 = amps.iter().map(|a| a.powi(4)).sum();
    let var = coverage * (5.0 / 6.0) * s2;
    (var, 3.0 + coverage * 0.45 * s4 / (var * var))
}

/// How M2 makes its rotary gusts p, q and r.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SdgRotary {
    /// p, q and r are gust trains of their own (streams `sdg/p`, `sdg/q`, `sdg/r`), each
    /// calibrated to the model's kurtosis and to the MIL-F-8785C Dryden variance of its
    /// component ([`sdg_rotary_reference`]); element shapes and bands as the velocity
    /// trains, band weights from [`SdgRotaryCalibration`]. Consistent with the paper's aim
    /// (kurtosis 5 for all gust series) and with MIL's rotary intensities (squall's choice). The trains
    /// are independent of u, v, w (as MIL's p; MIL's q and r share their parents' noise,
    /// a correlation this construction does not reproduce).
    #[default]
    GradientTrains,
    /// The paper's construction: w and u trains generated independently at each wingtip
    /// (streams `sdg/u-left`, `sdg/u-right`, `sdg/w-left`, `sdg/w-right`),
    /// `p_G = (w_R − w_L)/b`, `r1_G = −(u_R − u_L)/b` (Eq. 7), q by Eq. 17. The difference
    /// of two independent kurtosis-K trains has kurtosis `3 + (K − 3)/2` (4 for K = 5) and
    /// variance `2σ²/b²`.
    PaperWingtips,
}

/// Campbell calibration of a rotary gust train of unit variance and kurtosis K: the element
/// of band j is the difference of a gust element of length H_j across a separation ℓ,
/// divided by ℓ, for an element as wide as it is long: amplitude factor
/// `D(x) = x/√(1 + x²/2)`, `x = ℓ/H_j` (the gradient `x` for H_j ≫ ℓ, two independent
/// elements `√2` for H_j ≪ ℓ) (squall's choice). Band weights `w_j = (H_j/L)^{1/3} D(ℓ/H_j)`, coverage
/// and amplitude solved from Campbell's moments as in [`SdgCalibration`]:
/// `c = 0.45 Σw⁴/((K − 3)(5/6)²(Σw²)²)`, `A_j = w_j/√(c (5/6) Σw²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdgRotaryCalibration {
    /// Coverage `c = ν_j H_j`.
    pub coverage: f64,
    /// Band amplitudes `A_j` per unit σ of the train.
    pub band_amplitudes: [f64; 7],
}

impl SdgRotaryCalibration {
    /// Calibrate for kurtosis K ∈ (3, 9], separation `separation_m` (> 0) and length
    /// scale `length_scale_m` (> 0).
    pub fn new(kurtosis: f64, separation_m: f64, length_scale_m: f64) -> Result<Self> {
        check_sdg_kurtosis(kurtosis)?;
        require_positive("separation_m", separation_m, "finite and > 0 m")?;
        require_positive("length_scale_m", length_scale_m, "finite and > 0 m")?;
        Ok(Self::compute(kurtosis - 3.0, separation_m / length_scale_m))
    }

    /// Infallible core for validated inputs (excess kurtosis > 0, ℓ/L > 0).
    pub(super) fn compute(excess: f64, separation_over_l: f64) -> Self {
        let w = SDG_BAND_LENGTHS_OVER_L.map(|h| {
            let x = separation_over_l / h;
            h.cbrt() * x / (1.0 + 0.5 * x * x).sqrt()
        });
        let s2: f64 = w.iter().map(|a| a * a).sum();
        let s4: f64 = w.iter().map(|a| a.powi(4)).sum();
        let coverage = 0.45 * s4 / (excess * (25.0 / 36.0) * s2 * s2);
        let a = 1.0 / (coverage * (5.0 / 6.0) * s2).sqrt();
        Self { coverage, band_amplitudes: w.map(|x| a * x) }
    }

    /// Campbell's variance (= 1) and kurtosis of the train.
    pub fn moments(&self) -> (f64, f64) {
        train_moments(self.coverage, &self.band_amplitudes)
    }

    /// One-sided spatial PSD per rad/m of the unit-variance train with length scale `l`
    /// (Campbell: `Φ(Ω) = Σ_j ν_j A_j² |ĝ_j(Ω)|²/π`).
    pub fn unit_psd(&self, l: f64, omega_rad_m: f64) -> f64 {
        train_psd(self.coverage, &self.band_amplitudes, l, omega_rad_m)
    }
}

/// The reference of a rotary gust train of [`SdgRotary::GradientTrains`]: its separation ℓ
/// (the length of the MIL-F-8785C rate filter: 4b/π for p and q, 3b/π for r), the σ and L
/// of its parent component (w for p and q, v for r) and the MIL-F-8785C Dryden variance in
/// closed form (docs/models.md §2.3):
/// * `var p = 0.1π²(π/4)^{1/3} σw²/(Lw^{2/3} b^{4/3})`;
/// * `var q = (σw²/Lw²) (2ρ + 3)/(2ρ(1 + ρ)²)`, ρ = 4b/(π Lw), the integral of
///   `Ω²/(1 + (4bΩ/π)²) Φw` (partial fractions);
/// * `var r` the same with σv, Lv and ρ = 3b/(π Lv).
///
/// `None` for the velocity components.
pub fn sdg_rotary_reference(
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    span_m: f64,
) -> Option<RotaryReference> {
    use crate::spectra::Component as C;
    let b = span_m;
    let rate = |sigma: f64, l: f64, sep: f64| {
        let rho = sep / l;
        sigma * sigma / (l * l) * (2.0 * rho + 3.0) / (2.0 * rho * (1.0 + rho).powi(2))
    };
    let (sw, lw, sv, lv) = (scales.sigma_w_m_s, scales.length_w_m, scales.sigma_v_m_s, scales.length_v_m);
    Some(match c {
        C::P => RotaryReference {
            separation_m: 4.0 * b / PI,
            sigma_m_s: sw,
            length_scale_m: lw,
            variance_rad2_s2: 0.1 * PI * PI * (PI / 4.0).cbrt() * sw * sw / (lw.powf(2.0 / 3.0) * b.powf(4.0 / 3.0)),
        },
        C::Q => RotaryReference {
            separation_m: 4.0 * b / PI,
            sigma_m_s: sw,
            length_scale_m: lw,
            variance_rad2_s2: rate(sw, lw, 4.0 * b / PI),
        },
        C::R => RotaryReference {
            separation_m: 3.0 * b / PI,
            sigma_m_s: sv,
            length_scale_m: lv,
            variance_rad2_s2: rate(sv, lv, 3.0 * b / PI),
        },
        C::U | C::V | C::W => return None,
    })
}

/// See [`sdg_rotary_reference`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotaryReference {
    /// Separation ℓ of the gradient, m.
    pub separation_m: f64,
    /// σ of the parent component, m/s.
    pub sigma_m_s: f64,
    /// L of the parent component, m.
    pub length_scale_m: f64,
    /// MIL-F-8785C Dryden variance, (rad/s)².
    pub variance_rad2_s2: f64,
}

pub(super) const SDG_RAMP_CAPACITY: usize = 16;

/// One band of a gust train: ramps in progress (fixed capacity FIFO) and the summed
/// washout of finished gusts.
#[derive(Debug, Clone)]
pub(super) struct SdgBand {
    pub(super) ramp_start: [f64; SDG_RAMP_CAPACITY],
    pub(super) ramp_amp: [f64; SDG_RAMP_CAPACITY],
    pub(super) ramp_len: [f64; SDG_RAMP_CAPACITY],
    pub(super) head: usize,
    pub(super) count: usize,
    pub(super) washout: f64,
    pub(super) next_arrival: f64,
    /// `e^{−ds/H}` for the last (ds, H), recomputed only when either changes.
    pub(super) decay_key: (f64, f64),
    pub(super) decay: f64,
}

/// A unit-σ SDG gust train along the flight path (distance domain, so airspeed changes and
/// V → 0 are exact: the train is a frozen spatial pattern).
#[derive(Debug, Clone)]
pub(super) struct SdgTrain {
    pub(super) bands: [SdgBand; 7],
    pub(super) rng: NoiseRng,
    pub(super) distance: f64,
    /// Coverage c = ν_j H_j.
    pub(super) coverage: f64,
    /// Band amplitudes per unit σ.
    pub(super) amps: [f64; 7],
    /// Gusts dropped because a band's ramp FIFO was full (Poisson(c) ramps are in progress
    /// in a band, c ≤ 0.33: probability < 1e-20 per step).
    pub(super) dropped: u64,
}

impl SdgTrain {
    pub(super) fn new(seed: u64, name: &str, coverage: f64, amps: [f64; 7], length_scale_m: f64) -> Self {
        let mut rng = stream(seed, name);
        let bands = std::array::from_fn(|j| {
            let h = SDG_BAND_LENGTHS_OVER_L[j] * length_scale_m;
            let rate = coverage / h;
            SdgBand {
                ramp_start: [0.0; SDG_RAMP_CAPACITY],
                ramp_amp: [0.0; SDG_RAMP_CAPACITY],
                ramp_len: [0.0; SDG_RAMP_CAPACITY],
                head: 0,
                count: 0,
                washout: 0.0,
                next_arrival: -SDG_HORIZON_LENGTHS * h + exp_draw(&mut rng) / rate,
                decay_key: (f64::NAN, f64::NAN),
                decay: 1.0,
            }
        });
        // Start in statistical equilibrium: one step over the horizon of the longest band
        // generates every gust that still matters at s = 0 (steps of any length are exact).
        let warm_up = SDG_HORIZON_LENGTHS * SDG_BAND_LENGTHS_OVER_L[6] * length_scale_m;
        let mut t = Self { bands, rng, distance: -warm_up, coverage, amps, dropped: 0 };
        t.advance(warm_up, length_scale_m);
        t
    }

    pub(super) fn velocity(seed: u64, name: &str, cal: SdgCalibration, length_scale_m: f64) -> Self {
        let amps = SDG_BAND_LENGTHS_OVER_L.map(|h| cal.amplitude * h.powf(1.0 / 3.0));
        Self::new(seed, name, cal.coverage, amps, length_scale_m)
    }

    /// Advance by `ds` metres with the current scale `l` and return the unit-σ value.
    /// Constant expected work for any `ds` (see [`SDG_HORIZON_LENGTHS`]).
    pub(super) fn advance(&mut self, ds: f64, l: f64) -> f64 {
        let s_new = self.distance + ds;
        let mut total = 0.0;
        for (j, band) in self.bands.iter_mut().enumerate() {
            let h = SDG_BAND_LENGTHS_OVER_L[j] * l;
            let rate = self.coverage / h;
            let amp = self.amps[j];
            // washout decay over the step
            if band.decay_key != (ds, h) {
                band.decay_key = (ds, h);
                band.decay = (-ds / h).exp();
            }
            band.washout *= band.decay;
            // arrivals before the horizon are negligible at s_new: restart there
            let horizon = s_new - SDG_HORIZON_LENGTHS * h;
            if band.next_arrival < horizon {
                band.next_arrival = horizon + exp_draw(&mut self.rng) / rate;
            }
            // spawn arrivals within (s, s_new]; a gust that ends within the step goes
            // straight into the washout, the others into the ramp FIFO
            while band.next_arrival <= s_new {
                let sign = if self.rng.random::<bool>() { amp } else { -amp };
                let end = band.next_arrival + h;
                if end <= s_new {
                    band.washout += sign * (-(s_new - end) / h).exp();
                } else if band.count < SDG_RAMP_CAPACITY {
                    let k = (band.head + band.count) % SDG_RAMP_CAPACITY;
                    band.ramp_start[k] = band.next_arrival;
                    band.ramp_amp[k] = sign;
                    band.ramp_len[k] = h;
                    band.count += 1;
                } else {
                    self.dropped += 1;
                }
                let next = band.next_arrival + exp_draw(&mut self.rng) / rate;
                if next <= band.next_arrival {
                    // So far along that the gap between arrivals is below f64's resolution
                    // of the distance: no further gust can be placed (counted as dropped);
                    // the loop ends instead of spinning on an arrival that never moves.
                    self.dropped += 1;
                    band.next_arrival = s_new.next_up();
                    break;
                }
                band.next_arrival = next;
            }
            // retire finished ramps into the washout (FIFO: starts are ordered)
            while band.count > 0 {
                let k = band.head;
                let end = band.ramp_start[k] + band.ramp_len[k];
                if end > s_new {
                    break;
                }
                band.washout += band.ramp_amp[k] * (-(s_new - end) / band.ramp_len[k]).exp();
                band.head = (band.head + 1) % SDG_RAMP_CAPACITY;
                band.count -= 1;
            }
            let mut ramps = 0.0;
            for i in 0..band.count {
                let k = (band.head + i) % SDG_RAMP_CAPACITY;
                ramps += band.ramp_amp[k] * (s_new - band.ramp_start[k]) / band.ramp_len[k];
            }
            total += band.washout + ramps;
        }
        self.distance = s_new;
        total
    }
}

pub(super) fn exp_draw(rng: &mut NoiseRng) -> f64 {
    // Inverse transform of a uniform in (0, 1].
    let u: f64 = 1.0 - rng.random::<f64>();
    -u.ln()
}

/// Campbell's one-sided spatial PSD per rad/m of a train with coverage `c` and band
/// amplitudes `A_j` at length scale `l`.
pub(super) fn train_psd(coverage: f64, amps: &[f64; 7], l: f64, omega_rad_m: f64) -> f64 {
    SDG_BAND_LENGTHS_OVER_L
        .iter()
        .zip(amps)
        .map(|(hl, a)| {
            let h = hl * l;
            coverage / h * a * a * sdg_element_transform(omega_rad_m, h).norm_sqr() / PI
        })
        .sum()
}

/// A rotary gust train of [`SdgRotary::GradientTrains`] with its calibration, redone when
/// the parent length scale moves by more than the retune tolerance.
#[derive(Debug, Clone)]
pub(super) struct RotaryTrain {
    pub(super) train: SdgTrain,
    pub(super) component: crate::spectra::Component,
    /// L the calibration and `std_per_sigma` are for.
    pub(super) key_l: f64,
    /// `√var_ref/σ` at `key_l`, 1/m (rad/s per m/s).
    pub(super) std_per_sigma: f64,
}

impl RotaryTrain {
    pub(super) fn new(
        seed: u64,
        name: &str,
        component: crate::spectra::Component,
        excess: f64,
        scales: &TurbulenceScales,
        b: f64,
    ) -> Option<Self> {
        let r = sdg_rotary_reference(component, scales, b)?;
        let cal = SdgRotaryCalibration::compute(excess, r.separation_m / r.length_scale_m);
        let train = SdgTrain::new(seed, name, cal.coverage, cal.band_amplitudes, r.length_scale_m);
        Some(Self { train, component, key_l: r.length_scale_m, std_per_sigma: Self::std_per_sigma(&r) })
    }

    pub(super) fn std_per_sigma(r: &RotaryReference) -> f64 {
        if r.sigma_m_s > 0.0 { r.variance_rad2_s2.sqrt() / r.sigma_m_s } else { 0.0 }
    }

    /// Advance by `ds` and return the rate gust (rad/s).
    #[inline]
    pub(super) fn advance(&mut self, ds: f64, scales: &TurbulenceScales, settings: &TimeDomainSettings) -> f64 {
        use crate::spectra::Component as C;
        let (sigma, l) = match self.component {
            C::R => (scales.sigma_v_m_s, scales.length_v_m),
            _ => (scales.sigma_w_m_s, scales.length_w_m),
        };
        if (l - self.key_l).abs() > settings.retune_tolerance * self.key_l {
            self.recalibrate(scales, settings);
        }
        sigma * self.std_per_sigma * self.train.advance(ds, l)
    }

    #[cold]
    pub(super) fn recalibrate(&mut self, scales: &TurbulenceScales, settings: &TimeDomainSettings) {
        if let Some(r) = sdg_rotary_reference(self.component, scales, settings.span_m) {
            let cal = SdgRotaryCalibration::compute(settings.kurtosis - 3.0, r.separation_m / r.length_scale_m);
            self.train.coverage = cal.coverage;
            self.train.amps = cal.band_amplitudes;
            self.key_l = r.length_scale_m;
            self.std_per_sigma = Self::std_per_sigma(&r);
        }
    }
}

/// M2's rotary gust generators. One lives inline in each model, so the size difference of
/// the variants costs nothing, and boxing either would add an indirection to every step.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub(super) enum Rotary {
    Gradient([RotaryTrain; 3]),
    /// Trains u-left, u-right, w-left, w-right and the Eq. 17 delay line.
    Wingtips([SdgTrain; 4], DelayLine),
}

/// M2, statistical discrete gusts (module docs): independent unit-σ trains for u, v, w
/// (streams `sdg/u`, `sdg/v`, `sdg/w`) scaled by σ(h), and the rotary gusts of
/// [`TimeDomainSettings::sdg_rotary`].
pub struct StatisticalDiscreteGusts<P: TurbulenceProfile> {
    pub(super) profile: P,
    pub(super) trains: [SdgTrain; 3],
    pub(super) rotary: Rotary,
    pub(super) settings: TimeDomainSettings,
    pub(super) calibration: SdgCalibration,
}

impl<P: TurbulenceProfile> StatisticalDiscreteGusts<P> {
    /// Build M2 for `settings.kurtosis` (> 3; the paper's F = 0.4 is kurtosis 5).
    pub fn new(profile: P, settings: TimeDomainSettings, height_m: f64, seed: u64) -> Result<Self> {
        use crate::spectra::Component as C;
        settings.validate()?;
        if settings.pitch_gust == PitchGust::MilFilter {
            return Err(Error::Invalid(
                "pitch_gust mil-filter applies to M1 only; M2's pitch gust follows sdg_rotary".into(),
            ));
        }
        let cal = SdgCalibration::for_kurtosis(settings.kurtosis)?;
        let scales = profile.at_height(height_m);
        check_step_inputs(&scales, 0.0, 1.0)?;
        let l = scales.lengths_m();
        let names = ["sdg/u", "sdg/v", "sdg/w"];
        let trains = std::array::from_fn(|i| SdgTrain::velocity(seed, names[i], cal, l[i]));
        let rotary = match settings.sdg_rotary {
            SdgRotary::GradientTrains => {
                let excess = settings.kurtosis - 3.0;
                let b = settings.span_m;
                let make = |name, c| {
                    RotaryTrain::new(seed, name, c, excess, &scales, b)
                        .ok_or_else(|| Error::Invalid("not a rotary component".into()))
                };
                Rotary::Gradient([make("sdg/p", C::P)?, make("sdg/q", C::Q)?, make("sdg/r", C::R)?])
            }
            SdgRotary::PaperWingtips => {
                let names = ["sdg/u-left", "sdg/u-right", "sdg/w-left", "sdg/w-right"];
                let tips = std::array::from_fn(|i| SdgTrain::velocity(seed, names[i], cal, l[[0, 0, 2, 2][i]]));
                Rotary::Wingtips(tips, DelayLine::new())
            }
        };
        Ok(Self { profile, trains, rotary, settings, calibration: cal })
    }

    /// The velocity trains' calibration.
    pub fn calibration(&self) -> SdgCalibration {
        self.calibration
    }

    /// Gusts dropped by full ramp buffers so far (expected 0; also
    /// [`TurbulenceModel::dropped_gusts`]).
    pub fn dropped_gusts(&self) -> u64 {
        let rotary: u64 = match &self.rotary {
            Rotary::Gradient(r) => r.iter().map(|t| t.train.dropped).sum(),
            Rotary::Wingtips(t, _) => t.iter().map(|t| t.dropped).sum(),
        };
        self.trains.iter().map(|t| t.dropped).sum::<u64>() + rotary
    }
}

impl<P: TurbulenceProfile> TurbulenceModel for StatisticalDiscreteGusts<P> {
    fn step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> GustSample {
        let (v, dt) = sanitise(airspeed_m_s, dt_s);
        let s = self.profile.at_height(height_m);
        let ds = if v >= HOLD_AIRSPEED_M_S { v * dt } else { 0.0 };
        let l = s.lengths_m();
        let mut x = [0.0; 3];
        for (i, t) in self.trains.iter_mut().enumerate() {
            x[i] = t.advance(ds, l[i]);
        }
        let mut g = GustSample {
            u_m_s: s.sigma_u_m_s * x[0],
            v_m_s: s.sigma_v_m_s * x[1],
            w_m_s: s.sigma_w_m_s * x[2],
            ..GustSample::default()
        };
        let settings = &self.settings;
        match &mut self.rotary {
            Rotary::Gradient([p, q, r]) => {
                g.p_rad_s = p.advance(ds, &s, settings);
                g.q_rad_s = q.advance(ds, &s, settings);
                g.r_rad_s = r.advance(ds, &s, settings);
            }
            Rotary::Wingtips(tips, delay) => {
                let mut y = [0.0; 4];
                for (i, t) in tips.iter_mut().enumerate() {
                    y[i] = t.advance(ds, l[[0, 0, 2, 2][i]]);
                }
                let b = settings.span_m;
                g.p_rad_s = s.sigma_w_m_s * (y[3] - y[2]) / b;
                g.r_rad_s = -s.sigma_u_m_s * (y[1] - y[0]) / b;
                if dt > 0.0 {
                    delay.push(dt, g.w_m_s);
                }
                g.q_rad_s = tail_delay_q(delay, g.w_m_s, v, settings.tail_arm_m);
            }
        }
        g
    }

    fn dropped_gusts(&self) -> u64 {
        StatisticalDiscreteGusts::dropped_gusts(self)
    }
}

#[cfg(test)]
mod sdg_tests {
    use super::*;

    /// A gust that finds its band's ramp buffer full is counted, and the count reaches a
    /// host through the trait object (the buffer is filled by hand: at the model's
    /// coverage an overflow is too rare to provoke).
    #[test]
    fn a_full_ramp_buffer_is_counted_and_reported() {
        let scales = TurbulenceScales::isotropic(1.0, 300.0).unwrap();
        let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
        let mut m = StatisticalDiscreteGusts::new(scales, settings, 300.0, 1).unwrap();
        assert_eq!(TurbulenceModel::dropped_gusts(&m), 0);
        let band = &mut m.trains[2].bands[0];
        let s = m.trains[2].distance;
        band.head = 0;
        band.count = SDG_RAMP_CAPACITY;
        for k in 0..SDG_RAMP_CAPACITY {
            band.ramp_start[k] = s;
            band.ramp_len[k] = 1e9;
            band.ramp_amp[k] = 0.0;
        }
        band.next_arrival = s + 1e-3;
        let boxed: &mut dyn TurbulenceModel = &mut m;
        boxed.step(77.0, 300.0, 0.02);
        assert!(boxed.dropped_gusts() >= 1);
    }
}
