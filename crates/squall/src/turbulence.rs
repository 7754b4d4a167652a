//! Time-domain turbulence for a simulator frame loop: MIL-F-8785C Dryden and von Kármán
//! filter models, the modulated model M1, statistical discrete gusts M2, and the patchy
//! σ(t) modulation of Robinson & Reid (1990) Eqs. 15–17.
//!
//! Every model implements [`TurbulenceModel`]: each frame the simulator passes airspeed
//! (m/s), height above ground (m) and the step (s) and gets a [`GustSample`] — u, v, w
//! (m/s) and p, q, r (rad/s) along the aircraft's flight path, which the simulator treats
//! as body-axis gusts (Eqs. 1, 3, 6). Intensities and scales follow the height through a
//! [`crate::profile::TurbulenceProfile`]. Each noise source draws from its own named
//! stream of the master seed. A step allocates nothing.
//!
//! ## What is the paper's and what is ours
//! * **M1** (paper: "Modulated Turbulence Model", after Van de Moesdijk, Fokker A161):
//!   Dryden u, v, w; roll and yaw gust filters; pitch gust by the tail delay of Eq. 17; noise
//!   shared as stated (u_G with r1_G, w_G with p_G, v_G alone); all outputs multiplied by the
//!   same σ(t). Van de Moesdijk's p and r filters were not available: p is MIL-F-8785C's,
//!   r1 the analogous first-order filter on the u source (model-spec.md §2.3 \[A\]). The
//!   paper found delay-based pitch gusts unrealistic; [`PitchGust::MilFilter`] switches to
//!   the MIL q filter.
//! * **M2** (paper: RAE statistical discrete gusts, Tomlinson TM FS-46 — not available):
//!   the documented substitute of model-spec.md §2.4 — ramp-plus-exponential-washout
//!   elements in octave bands of gust length, Poisson arrivals, random sign; variance and
//!   kurtosis exact by Campbell's theorem. The paper's intermittency F = 0.4 for kurtosis 5
//!   is mapped as `kurtosis = 3/(1 − F)` (F read as the fraction of time without turbulence;
//!   Tomlinson's definition could not be checked). Rotary gusts ([`SdgRotary`]): by default
//!   p, q and r are gust trains of their own whose elements are the gradients of gust
//!   elements across the span (along the aircraft for q), calibrated by Campbell's theorem to
//!   the same kurtosis and to the MIL-F-8785C (Dryden) p, q, r variances \[A\]; the paper's
//!   construction — p_G and r1_G from independent w and u trains at each wingtip, pitch from
//!   Eq. 17 — is [`SdgRotary::PaperWingtips`]. The difference of two independent trains
//!   halves the excess kurtosis (5 → 4) and has variance 2σ²/b², 5–7 times MIL's.
//! * **σ(t)** (paper: Eqs. 15–16, Press AGARD 115): `w = σ(t) z(t)` with
//!   `σ²/σ0² = (1 − c) + c (y1² + … + yn²)/n`, y_i independent unit-variance
//!   second-order low-pass Gaussian processes (R_yy smooth at 0, Eq. 16). Then
//!   `kurtosis = 3(1 + 2c²/n)` exactly; n = 3, c = 1 gives the paper's 5 (model-spec.md
//!   §2.2). Any kurtosis in [3, 9] is reachable.

use crate::error::{Error, Result, require_positive, require_within};
use crate::filters::{DiscreteShaping, Discretisation, FixedStateSpace, TransferFunction, tf};
use crate::ladder::{LadderBank, LadderShape, LadderSpec, RateFactor};
use crate::profile::{TurbulenceProfile, TurbulenceScales};
use crate::rng::{NoiseRng, stream};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Gusts at the aircraft for one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct GustSample {
    /// u_G, longitudinal gust, m/s.
    pub u_m_s: f64,
    /// v_G, lateral gust, m/s.
    pub v_m_s: f64,
    /// w_G, vertical gust (positive down), m/s.
    pub w_m_s: f64,
    /// p_G, roll gust, rad/s.
    pub p_rad_s: f64,
    /// q_G, pitch gust, rad/s.
    pub q_rad_s: f64,
    /// r_G, yaw gust, rad/s: r1_G (from u) for M1 and M2's [`SdgRotary::PaperWingtips`], MIL's
    /// r (from v, r2-like) for the Dryden and von Kármán models; M2's default rotary trains
    /// carry MIL r's variance.
    pub r_rad_s: f64,
}

/// A time-domain turbulence generator stepped once per simulator frame.
pub trait TurbulenceModel: Send {
    /// Advance by `dt_s` (> 0) at airspeed `airspeed_m_s` (≥ 0) and height `height_m` above
    /// ground, and return the gusts. Documented results for degenerate inputs (below
    /// [`HOLD_AIRSPEED_M_S`] the frozen field is not traversed: the gusts hold). Does not
    /// return an error: if re-tuning the filters for new inputs fails, the model records the
    /// error (sticky: [`TurbulenceModel::error`]), keeps stepping the filters of its last
    /// good tuning and stops retuning; use [`TurbulenceModel::try_step`] to see the failure
    /// at the frame it happens.
    fn step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> GustSample;

    /// The first error a step has met (a failed retune), if any. Once set it stays set.
    fn error(&self) -> Option<&Error> {
        None
    }

    /// [`TurbulenceModel::step`], then `Err` if the model has recorded an error (this
    /// frame's or an earlier one's).
    fn try_step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> Result<GustSample> {
        let g = self.step(airspeed_m_s, height_m, dt_s);
        match self.error() {
            Some(e) => Err(e.clone()),
            None => Ok(g),
        }
    }

    /// Gust elements a discrete-gust model could not represent so far (a full ramp buffer;
    /// expected 0). Filter models have none.
    fn dropped_gusts(&self) -> u64 {
        0
    }
}

/// Below this airspeed (m/s) a frozen turbulence field is not traversed: filter states,
/// gust trains and the σ(t) modulator hold and the outputs stay constant (the continuous
/// limit V → 0 of a frozen field; patches are regions of the air mass).
pub const HOLD_AIRSPEED_M_S: f64 = 0.1;

/// How the pitch gust q_G is produced in M1 (M2: see [`SdgRotary`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PitchGust {
    /// Eq. 17: `q_G = −[w(t) − w(t − l_h/V)]/l_h`, the α_G at the tail delayed by l_h/V
    /// (the paper's method, found unrealistic by its pilots).
    #[default]
    TailDelay,
    /// MIL-F-8785C q filter on the w source.
    MilFilter,
}

/// Which shaping filters the MIL-F-8785C von Kármán model uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VonKarmanFilter {
    /// Band-limited filters fitted to the exact von Kármán spectra ([`crate::ladder`]): the
    /// discrete PSD of u, v, w, p, q, r is the exact MIL-F-8785C PSD from 0 to the frame's
    /// Nyquist frequency within ±2.7 % (plus the q/r factor's warping, module docs), with
    /// no aliasing excess; one normal draw per component group and step.
    #[default]
    Accurate,
    /// The MIL-HDBK-1797 rational approximations (2nd-order u, 3rd-order v, w; variance
    /// normalised to σ²) with the exact discretisation, as in JSBSim and the MATLAB
    /// Aerospace Blockset: the PSD rolls off as f⁻² instead of f⁻⁵ᐟ³ (20–60 % low above
    /// ~1 Hz at L = 533 m, V = 77 m/s).
    MilHdbk1797,
}

/// Settings common to the time-domain models.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeDomainSettings {
    /// Wing span b for the rotary gusts, m (747: 59.64).
    pub span_m: f64,
    /// Tail arm l_h for the Eq. 17 delay, m (747: 32.5).
    pub tail_arm_m: f64,
    /// Target kurtosis of the σ(t) modulation, within [3, 9] (3 = Gaussian). For M2 it is
    /// the kurtosis of the gust trains.
    pub kurtosis: f64,
    /// Time constant T_σ of the σ(t) generator's second-order filters, s (≫ L/V).
    pub patch_time_constant_s: f64,
    /// Filter discretisation.
    pub discretisation: Discretisation,
    /// Retune the filters when L/V or b/V changes by more than this fraction.
    pub retune_tolerance: f64,
    /// Pitch gust method for M1 (M2's q follows [`Self::sdg_rotary`]).
    pub pitch_gust: PitchGust,
    /// Shaping filters of the von Kármán model.
    #[serde(default)]
    pub von_karman_filter: VonKarmanFilter,
    /// How M2 makes p, q and r.
    #[serde(default)]
    pub sdg_rotary: SdgRotary,
}

impl Default for TimeDomainSettings {
    fn default() -> Self {
        Self {
            span_m: 59.64,
            tail_arm_m: 32.5,
            kurtosis: 3.0,
            patch_time_constant_s: 60.0,
            discretisation: Discretisation::Exact,
            retune_tolerance: 0.01,
            pitch_gust: PitchGust::TailDelay,
            von_karman_filter: VonKarmanFilter::Accurate,
            sdg_rotary: SdgRotary::GradientTrains,
        }
    }
}

impl TimeDomainSettings {
    /// Check every field, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        require_positive("span_m", self.span_m, "finite and > 0 m")?;
        require_positive("tail_arm_m", self.tail_arm_m, "finite and > 0 m")?;
        require_within("kurtosis", self.kurtosis, 3.0, 9.0, "within [3, 9] (3 = Gaussian)")?;
        require_positive("patch_time_constant_s", self.patch_time_constant_s, "finite and > 0 s")?;
        require_within("retune_tolerance", self.retune_tolerance, 0.0, 0.5, "within [0, 0.5]")?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// σ(t) modulation, Eqs. 15–16
// ---------------------------------------------------------------------------------------

/// The patchy-turbulence modulator: a slowly varying factor `m(t) = σ(t)/σ0` with
/// `E m² = 1` and `3 E m⁴/(E m²)² = kurtosis` (module docs).
#[derive(Debug, Clone)]
pub struct PatchModulator {
    n: usize,
    c: f64,
    filters: Vec<DiscreteShaping>,
    rngs: Vec<NoiseRng>,
    dt_s: f64,
    time_constant_s: f64,
    method: Discretisation,
    /// The first failed retune (sticky; retunes stop).
    error: Option<Error>,
}

impl PatchModulator {
    /// Number of squared processes n and weight c for a kurtosis K ∈ [3, 9]:
    /// `K = 3(1 + 2c²/n)` with c ≤ 1 (so σ² ≥ 0).
    pub fn chi_parameters(kurtosis: f64) -> Result<(usize, f64)> {
        require_within("kurtosis", kurtosis, 3.0, 9.0, "within [3, 9] (3 = Gaussian)")?;
        let excess = kurtosis / 3.0 - 1.0; // = 2c²/n
        if excess == 0.0 {
            return Ok((3, 0.0));
        }
        let n = ((2.0 / excess + 1e-9).floor() as usize).clamp(1, 3);
        Ok((n, (n as f64 * excess / 2.0).sqrt().min(1.0)))
    }

    /// A modulator for `kurtosis` with filter time constant `time_constant_s`, drawing
    /// from streams `"{prefix}/sigma/1"` … of `seed`.
    pub fn new(
        kurtosis: f64,
        time_constant_s: f64,
        dt_s: f64,
        method: Discretisation,
        seed: u64,
        prefix: &str,
    ) -> Result<Self> {
        let (n, c) = Self::chi_parameters(kurtosis)?;
        require_positive("patch_time_constant_s", time_constant_s, "finite and > 0 s")?;
        let ss = Self::shaping(time_constant_s)?;
        let mut filters = Vec::with_capacity(n);
        let mut rngs = Vec::with_capacity(n);
        for i in 0..n {
            let mut rng = stream(seed, &format!("{prefix}/sigma/{}", i + 1));
            let mut f = DiscreteShaping::from_fixed(&ss, dt_s, method)?;
            f.initialise_stationary(&mut rng);
            filters.push(f);
            rngs.push(rng);
        }
        Ok(Self { n, c, filters, rngs, dt_s, time_constant_s, method, error: None })
    }

    /// Unit-variance `y` filter `2√T/(1 + T s)²`, `R_yy(τ) = (1 + |τ|/T) e^{−|τ|/T}`.
    fn shaping(t: f64) -> Result<FixedStateSpace> {
        FixedStateSpace::from_transfer_function(&TransferFunction::new(&[2.0 * t.sqrt()], &[1.0, 2.0 * t, t * t])?)
    }

    /// The current factor `m = σ(t)/σ0`.
    #[inline]
    pub fn factor(&self) -> f64 {
        if self.c == 0.0 {
            return 1.0;
        }
        let s: f64 = self.filters.iter().map(|f| f.output(0).powi(2)).sum::<f64>() / self.n as f64;
        ((1.0 - self.c) + self.c * s).max(0.0).sqrt()
    }

    /// Advance by `dt_s` (retuning if the step changed) and return the new factor.
    pub fn step(&mut self, dt_s: f64) -> f64 {
        if self.c == 0.0 {
            return 1.0;
        }
        if dt_s != self.dt_s && self.error.is_none() {
            let retuned = Self::shaping(self.time_constant_s)
                .and_then(|ss| self.filters.iter_mut().try_for_each(|f| f.retune_fixed(&ss, dt_s, self.method)));
            match retuned {
                Ok(()) => self.dt_s = dt_s,
                Err(e) => self.error = Some(e),
            }
        }
        for (f, r) in self.filters.iter_mut().zip(&mut self.rngs) {
            f.step(r);
        }
        self.factor()
    }

    /// The first failed retune, if any (sticky: the modulator then keeps its last good
    /// tuning).
    pub fn error(&self) -> Option<&Error> {
        self.error.as_ref()
    }
}

// ---------------------------------------------------------------------------------------
// Shaping-filter groups (one noise source each)
// ---------------------------------------------------------------------------------------

/// Which σ multiplies an output of a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sigma {
    U,
    V,
    W,
}

/// Which [`GustSample`] field an output feeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    U,
    V,
    W,
    P,
    Q,
    R,
}

/// An output of a filter group: its transfer function (unit σ) and where it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Out {
    DrydenU,
    DrydenV,
    DrydenW,
    VonKarmanU,
    VonKarmanV,
    VonKarmanW,
    /// MIL p on σw, L_w.
    Roll,
    /// r1 \[A\]: first-order filter on the u source, scale L_u, σu.
    YawFromU,
    /// MIL q from w (family from the flag).
    PitchFromW(bool),
    /// MIL r from v (family from the flag).
    YawFromV(bool),
}

impl Out {
    fn slot_sigma(self) -> (Slot, Sigma) {
        match self {
            Out::DrydenU | Out::VonKarmanU => (Slot::U, Sigma::U),
            Out::DrydenV | Out::VonKarmanV => (Slot::V, Sigma::V),
            Out::DrydenW | Out::VonKarmanW => (Slot::W, Sigma::W),
            Out::Roll => (Slot::P, Sigma::W),
            Out::YawFromU => (Slot::R, Sigma::U),
            Out::PitchFromW(_) => (Slot::Q, Sigma::W),
            Out::YawFromV(_) => (Slot::R, Sigma::V),
        }
    }

    /// The unit-σ filter at airspeed v with scales l = [Lu, Lv, Lw] and span b, with the
    /// variance normalisation of the von Kármán approximations. Allocates nothing.
    fn transfer(self, v: f64, l: [f64; 3], b: f64) -> Result<TransferFunction> {
        let (tu, tv, tw) = (l[0] / v, l[1] / v, l[2] / v);
        let (ku, kvw) = von_karman_normalisation();
        let vk_u = |t| tf::von_karman_u(t).scaled(ku);
        let vk_vw = |t| tf::von_karman_vw(t).scaled(kvw);
        Ok(match self {
            Out::DrydenU => tf::dryden_u(tu),
            Out::DrydenV => tf::dryden_vw(tv),
            Out::DrydenW => tf::dryden_vw(tw),
            Out::VonKarmanU => vk_u(tu),
            Out::VonKarmanV => vk_vw(tv),
            Out::VonKarmanW => vk_vw(tw),
            Out::Roll => tf::roll(v, l[2], b),
            Out::YawFromU => tf::roll(v, l[0], b),
            Out::PitchFromW(vk) => {
                let parent = if vk { vk_vw(tw) } else { tf::dryden_vw(tw) };
                tf::rate_of(parent, -1.0, v, 4.0 * b / (PI * v))?
            }
            Out::YawFromV(vk) => {
                let parent = if vk { vk_vw(tv) } else { tf::dryden_vw(tv) };
                tf::rate_of(parent, 1.0, v, 3.0 * b / (PI * v))?
            }
        })
    }
}

/// Gains that scale the von Kármán rational approximations to unit variance (their raw
/// variance is 0.9687 for u and 0.9623 for v, w; model-spec.md §2.6): keeps σ exact, raises
/// the PSD by ≈ 3–4 %. The filters are `√T G(Ts)`, so their variance does not depend on T:
/// the gains are computed once (Lyapunov equation at T = 1 s) and cached.
fn von_karman_normalisation() -> (f64, f64) {
    static GAINS: std::sync::OnceLock<(f64, f64)> = std::sync::OnceLock::new();
    *GAINS.get_or_init(|| {
        let gain = |f: TransferFunction| {
            let var = FixedStateSpace::from_transfer_function(&f)
                .and_then(|s| s.to_dynamic().output_covariance())
                .map(|c| c[(0, 0)])
                .unwrap_or(1.0);
            1.0 / var.sqrt()
        };
        (gain(tf::von_karman_u(1.0)), gain(tf::von_karman_vw(1.0)))
    })
}

/// Stationary variance of one output of the accurate von Kármán model
/// ([`VonKarmanFilter::Accurate`]) at step `dt_s`, from the ladder's coefficients: the
/// in-band variance `∫₀^{1/(2Δt)} S(f) df` of the exact spectrum within the design accuracy
/// ([`crate::ladder`]).
pub fn accurate_von_karman_variance(
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    airspeed_m_s: f64,
    span_m: f64,
    dt_s: f64,
) -> Result<f64> {
    let (bank, i, sigma) = accurate_bank(c, scales, airspeed_m_s, span_m, dt_s)?;
    Ok(bank.variance(i) * sigma * sigma)
}

/// Exact one-sided PSD per Hz at `f_hz` of one output of the accurate von Kármán model
/// ([`VonKarmanFilter::Accurate`]) at step `dt_s`, from the ladder's coefficients
/// (`2Δt |H(e^{j2πfΔt})|²` σ²): what a record's Welch estimate converges to.
pub fn accurate_von_karman_psd_per_hz(
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    airspeed_m_s: f64,
    span_m: f64,
    dt_s: f64,
    f_hz: f64,
) -> Result<f64> {
    let (bank, i, sigma) = accurate_bank(c, scales, airspeed_m_s, span_m, dt_s)?;
    Ok(bank.psd_per_hz(i, f_hz, dt_s) * sigma * sigma)
}

fn accurate_bank(
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    airspeed_m_s: f64,
    span_m: f64,
    dt_s: f64,
) -> Result<(LadderBank, usize, f64)> {
    use crate::spectra::Component as C;
    let (outs, i, sigma): (&[Out], usize, f64) = match c {
        C::U => (&[Out::VonKarmanU], 0, scales.sigma_u_m_s),
        C::V => (&[Out::VonKarmanV, Out::YawFromV(true)], 0, scales.sigma_v_m_s),
        C::R => (&[Out::VonKarmanV, Out::YawFromV(true)], 1, scales.sigma_v_m_s),
        C::W => (&[Out::VonKarmanW, Out::PitchFromW(true)], 0, scales.sigma_w_m_s),
        C::Q => (&[Out::VonKarmanW, Out::PitchFromW(true)], 1, scales.sigma_w_m_s),
        C::P => (&[Out::Roll], 0, scales.sigma_w_m_s),
    };
    let bank = LadderBank::new(&ladder_spec(outs, airspeed_m_s, scales.lengths_m(), span_m)?, dt_s)?;
    Ok((bank, i, sigma))
}

/// Stationary variance of one output of the MIL models' filters as implemented (σ and
/// scales from `scales`, airspeed `airspeed_m_s`, span `span_m`), from the Lyapunov
/// equation of the shaping filter. Equals [`crate::spectra::Spectra1d::variance`] for the
/// Dryden filters; for von Kármán it includes the rational approximation's error (u, v, w
/// exact after normalisation; q and r a few per cent low, because the approximations
/// under-represent the high frequencies that the rate filters weight by Ω²).
pub fn mil_filter_variance(
    von_karman: bool,
    c: crate::spectra::Component,
    scales: &TurbulenceScales,
    airspeed_m_s: f64,
    span_m: f64,
) -> Result<f64> {
    use crate::spectra::Component as C;
    let out = match (c, von_karman) {
        (C::U, false) => Out::DrydenU,
        (C::V, false) => Out::DrydenV,
        (C::W, false) => Out::DrydenW,
        (C::U, true) => Out::VonKarmanU,
        (C::V, true) => Out::VonKarmanV,
        (C::W, true) => Out::VonKarmanW,
        (C::P, _) => Out::Roll,
        (C::Q, vk) => Out::PitchFromW(vk),
        (C::R, vk) => Out::YawFromV(vk),
    };
    let ss = group_system(&[out], airspeed_m_s, scales.lengths_m(), span_m)?.to_dynamic();
    let sigma = match out.slot_sigma().1 {
        Sigma::U => scales.sigma_u_m_s,
        Sigma::V => scales.sigma_v_m_s,
        Sigma::W => scales.sigma_w_m_s,
    };
    Ok(ss.output_covariance()?[(0, 0)] * sigma * sigma)
}

#[derive(Debug, Clone)]
struct FilterGroup {
    outs: Vec<Out>,
    /// Per output: (index into the sample array u v w p q r, index of its σ in σ_u σ_v σ_w).
    map: Vec<(usize, usize)>,
    filter: GroupFilter,
    rng: NoiseRng,
}

/// The recursion of a filter group: a discretised state-space system, or a band-limited
/// von Kármán ladder ([`crate::ladder`]).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // unboxed: a retune copies it, and must not allocate
enum GroupFilter {
    Shaping(DiscreteShaping),
    Ladder(LadderBank),
}

impl GroupFilter {
    /// Discretise the group `outs` (a ladder if `ladder`).
    fn new(outs: &[Out], ladder: bool, v: f64, l: [f64; 3], b: f64, dt: f64, method: Discretisation) -> Result<Self> {
        Ok(if ladder {
            GroupFilter::Ladder(LadderBank::new(&ladder_spec(outs, v, l, b)?, dt)?)
        } else {
            GroupFilter::Shaping(DiscreteShaping::from_fixed(&group_system(outs, v, l, b)?, dt, method)?)
        })
    }

    fn retune(&mut self, outs: &[Out], v: f64, l: [f64; 3], b: f64, dt: f64, method: Discretisation) -> Result<()> {
        match self {
            GroupFilter::Ladder(f) => f.retune(&ladder_spec(outs, v, l, b)?, dt),
            GroupFilter::Shaping(f) => f.retune_fixed(&group_system(outs, v, l, b)?, dt, method),
        }
    }

    fn initialise_stationary(&mut self, rng: &mut NoiseRng) {
        match self {
            GroupFilter::Ladder(f) => f.initialise_stationary(rng),
            GroupFilter::Shaping(f) => f.initialise_stationary(rng),
        }
    }

    #[inline]
    fn step(&mut self, rng: &mut NoiseRng) {
        match self {
            GroupFilter::Ladder(f) => f.step(rng),
            GroupFilter::Shaping(f) => f.step(rng),
        }
    }

    #[inline]
    fn output(&self, i: usize) -> f64 {
        match self {
            GroupFilter::Ladder(f) => f.output(i),
            GroupFilter::Shaping(f) => f.output(i),
        }
    }
}

/// The ladder of an accurate von Kármán group: `[VonKarmanU]`, `[VonKarmanV, YawFromV]`,
/// `[VonKarmanW, PitchFromW]` or `[Roll]` (unit σ; p with MIL-F-8785C's gain
/// `Φ_p(ω) = (σ_w²/(L_w V)) 0.8 (πL_w/(4b))^{1/3}/(1 + (τ_p ω)²)`, τ_p = 4b/(πV)).
fn ladder_spec(outs: &[Out], v: f64, l: [f64; 3], b: f64) -> Result<LadderSpec> {
    let base = |shape, t| LadderSpec { shape, time_scale_s: t, gain: 1.0, airspeed_m_s: v, rate: None };
    let rate = |sign: f64, tau: f64| Some(RateFactor { sign, tau_s: tau });
    Ok(match outs {
        [Out::VonKarmanU] => base(LadderShape::Longitudinal, l[0] / v),
        [Out::VonKarmanV, Out::YawFromV(true)] => {
            LadderSpec { rate: rate(1.0, 3.0 * b / (PI * v)), ..base(LadderShape::Lateral, l[1] / v) }
        }
        [Out::VonKarmanW, Out::PitchFromW(true)] => {
            LadderSpec { rate: rate(-1.0, 4.0 * b / (PI * v)), ..base(LadderShape::Lateral, l[2] / v) }
        }
        [Out::Roll] => {
            let tau = 4.0 * b / (PI * v);
            let lw = l[2];
            let gain = (0.8 * (PI * lw / (4.0 * b)).powf(1.0 / 3.0) / (lw * v) * PI / (2.0 * tau)).sqrt();
            LadderSpec { gain, ..base(LadderShape::FirstOrder, tau) }
        }
        _ => return Err(Error::Invalid(format!("no von Kármán ladder for the filter group {outs:?}"))),
    })
}

/// The shared-noise system of a filter group, in fixed storage (no allocation: this runs at
/// every retune).
fn group_system(outs: &[Out], v: f64, l: [f64; 3], b: f64) -> Result<FixedStateSpace> {
    let mut parts = [FixedStateSpace::from_transfer_function(&tf::dryden_u(1.0))?; crate::filters::MAX_OUTPUTS];
    if outs.len() > parts.len() {
        return Err(Error::Invalid(format!("a filter group has at most {} outputs", parts.len())));
    }
    // a component and its rate filter (q on w, r on v): the minimal cascade realisation
    if let [parent, rate @ (Out::PitchFromW(_) | Out::YawFromV(_))] = outs {
        let (sign, tau) = match rate {
            Out::PitchFromW(_) => (-1.0, 4.0 * b / (PI * v)),
            _ => (1.0, 3.0 * b / (PI * v)),
        };
        let p = FixedStateSpace::from_transfer_function(&parent.transfer(v, l, b)?)?;
        return FixedStateSpace::with_rate_output(&p, sign, v, tau);
    }
    for (p, o) in parts.iter_mut().zip(outs) {
        *p = FixedStateSpace::from_transfer_function(&o.transfer(v, l, b)?)?;
    }
    FixedStateSpace::sharing_noise(&parts[..outs.len()])
}

/// The tuning point of a filter bank: airspeed, scales, span and step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tuning {
    v: f64,
    l: [f64; 3],
    dt: f64,
}

impl Tuning {
    /// True when the step changed, or V, L/V or b/V moved by more than `tol` (relative).
    /// Multiplications only: this runs every frame.
    #[inline]
    fn needs_retune(&self, v: f64, l: [f64; 3], dt: f64, tol: f64) -> bool {
        if dt != self.dt || !l.iter().all(|x| x.is_finite() && *x > 0.0) {
            // (an invalid scale retunes, so that the retune's error is recorded)
            return true;
        }
        if v == self.v && l == self.l {
            return false;
        }
        // |v − v0| > tol v0  (b/V), and |l v0 − l0 v| > tol l0 v  (L/V)
        (v - self.v).abs() > tol * self.v || (0..3).any(|i| (l[i] * self.v - self.l[i] * v).abs() > tol * self.l[i] * v)
    }
}

/// A bank of filter groups with retuning and the σ(t) modulator shared by all outputs.
#[derive(Debug, Clone)]
struct FilterBank {
    groups: Vec<FilterGroup>,
    tuning: Tuning,
    settings: TimeDomainSettings,
    modulator: PatchModulator,
    /// The first failed retune (sticky: retunes stop, the last good filters keep running).
    error: Option<Error>,
}

/// One filter group of a bank layout: stream name, outputs, and whether it is an accurate
/// von Kármán ladder.
type GroupLayout<'a> = (&'a str, Vec<Out>, bool);

impl FilterBank {
    /// `prefix` names the modulator's streams (`"{prefix}/sigma/i"`).
    fn new(
        layout: &[GroupLayout<'_>],
        scales: &TurbulenceScales,
        v: f64,
        dt: f64,
        settings: TimeDomainSettings,
        seed: u64,
        prefix: &str,
    ) -> Result<Self> {
        let v = v.max(HOLD_AIRSPEED_M_S);
        let l = scales.lengths_m();
        let mut groups = Vec::with_capacity(layout.len());
        for (name, outs, ladder) in layout {
            let mut rng = stream(seed, name);
            let mut filter = GroupFilter::new(outs, *ladder, v, l, settings.span_m, dt, settings.discretisation)?;
            filter.initialise_stationary(&mut rng);
            let map = outs
                .iter()
                .map(|o| {
                    let (slot, sig) = o.slot_sigma();
                    (slot as usize, sig as usize)
                })
                .collect();
            groups.push(FilterGroup { outs: outs.clone(), map, filter, rng });
        }
        let modulator = PatchModulator::new(
            settings.kurtosis,
            settings.patch_time_constant_s,
            dt,
            settings.discretisation,
            seed,
            prefix,
        )?;
        Ok(Self { groups, tuning: Tuning { v, l, dt }, settings, modulator, error: None })
    }

    /// Advance the filters and the modulator and return the σ- and σ(t)-scaled outputs
    /// (slots this bank does not own are zero).
    fn step(&mut self, v: f64, scales: &TurbulenceScales, dt: f64) -> GustSample {
        let mut g = GustSample::default();
        self.step_filters(v, scales, dt, &mut g);
        let m = if dt > 0.0 && v >= HOLD_AIRSPEED_M_S { self.modulator.step(dt) } else { self.modulator.factor() };
        if self.error.is_none()
            && let Some(e) = self.modulator.error()
        {
            self.error = Some(e.clone());
        }
        scale(&mut g, m);
        g
    }

    /// Advance and write σ-scaled outputs into `g` (only the slots this bank owns).
    fn step_filters(&mut self, v: f64, scales: &TurbulenceScales, dt: f64, g: &mut GustSample) {
        let l = scales.lengths_m();
        let moving = v >= HOLD_AIRSPEED_M_S && dt > 0.0;
        if moving && self.error.is_none() && self.tuning.needs_retune(v, l, dt, self.settings.retune_tolerance) {
            let (b, method) = (self.settings.span_m, self.settings.discretisation);
            // every group retunes, or none does: a failure leaves the whole bank at its last
            // good tuning and is recorded (sticky)
            let mut next: [Option<GroupFilter>; 4] = [None, None, None, None];
            let mut failed = None;
            for (slot, grp) in next.iter_mut().zip(&self.groups) {
                let mut f = grp.filter.clone();
                match f.retune(&grp.outs, v, l, b, dt, method) {
                    Ok(()) => *slot = Some(f),
                    Err(e) => {
                        failed = Some(e);
                        break;
                    }
                }
            }
            match failed {
                None => {
                    for (grp, f) in self.groups.iter_mut().zip(next) {
                        if let Some(f) = f {
                            grp.filter = f;
                        }
                    }
                    self.tuning = Tuning { v, l, dt };
                }
                Some(e) => {
                    self.error = Some(Error::Invalid(format!(
                        "turbulence filters could not be re-tuned for airspeed {v} m/s, L = {l:?} m, Δt = {dt} s: {e}"
                    )))
                }
            }
        }
        let sig = scales.sigmas_m_s();
        let mut out = [g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s];
        for grp in &mut self.groups {
            if moving {
                grp.filter.step(&mut grp.rng);
            }
            for (i, &(slot, s)) in grp.map.iter().enumerate() {
                out[slot] = sig[s] * grp.filter.output(i);
            }
        }
        *g = GustSample {
            u_m_s: out[0],
            v_m_s: out[1],
            w_m_s: out[2],
            p_rad_s: out[3],
            q_rad_s: out[4],
            r_rad_s: out[5],
        };
    }
}

fn check_step_inputs(scales: &TurbulenceScales, airspeed_m_s: f64, dt_s: f64) -> Result<()> {
    require_within("airspeed_m_s", airspeed_m_s, 0.0, 1e4, "finite, within [0, 1e4] m/s")?;
    require_positive("dt_s", dt_s, "finite and > 0 s")?;
    for (name, v) in
        [("sigma_u_m_s", scales.sigma_u_m_s), ("sigma_v_m_s", scales.sigma_v_m_s), ("sigma_w_m_s", scales.sigma_w_m_s)]
    {
        crate::error::require_non_negative(name, v, "finite and ≥ 0 m/s")?;
    }
    for (name, v) in
        [("length_u_m", scales.length_u_m), ("length_v_m", scales.length_v_m), ("length_w_m", scales.length_w_m)]
    {
        require_positive(name, v, "finite and > 0 m")?;
    }
    Ok(())
}

/// Sanitise per-frame inputs so that a NaN or negative value from a host can never poison
/// the state: NaN airspeed → hold, non-positive or NaN step → no advance.
#[inline]
fn sanitise(v: f64, dt: f64) -> (f64, f64) {
    let v = if v.is_finite() { v.max(0.0) } else { 0.0 };
    let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
    (v, dt)
}

// ---------------------------------------------------------------------------------------
// MIL-F-8785C Dryden / von Kármán model
// ---------------------------------------------------------------------------------------

/// The MIL-F-8785C continuous turbulence model with Dryden or von Kármán filters:
/// independent noise sources for u, v, w and p (streams `mil/u`, `mil/v`, `mil/w`,
/// `mil/p`); q from w and r from v share their parents' sources; optional σ(t) patchiness.
pub struct MilTurbulence<P: TurbulenceProfile> {
    profile: P,
    bank: FilterBank,
}

impl<P: TurbulenceProfile> MilTurbulence<P> {
    /// Dryden (`von_karman = false`) or von Kármán filters, intensities from `profile`,
    /// starting at `airspeed_m_s`, `height_m` with step `dt_s`.
    pub fn new(
        von_karman: bool,
        profile: P,
        settings: TimeDomainSettings,
        airspeed_m_s: f64,
        height_m: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Self> {
        settings.validate()?;
        let scales = profile.at_height(height_m);
        check_step_inputs(&scales, airspeed_m_s, dt_s)?;
        let (u, v, w) = if von_karman {
            (Out::VonKarmanU, Out::VonKarmanV, Out::VonKarmanW)
        } else {
            (Out::DrydenU, Out::DrydenV, Out::DrydenW)
        };
        let ladder = von_karman && settings.von_karman_filter == VonKarmanFilter::Accurate;
        let layout = [
            ("mil/u", vec![u], ladder),
            ("mil/v", vec![v, Out::YawFromV(von_karman)], ladder),
            ("mil/w", vec![w, Out::PitchFromW(von_karman)], ladder),
            ("mil/p", vec![Out::Roll], ladder),
        ];
        let bank = FilterBank::new(&layout, &scales, airspeed_m_s, dt_s, settings, seed, "mil")?;
        Ok(Self { profile, bank })
    }
}

impl<P: TurbulenceProfile> TurbulenceModel for MilTurbulence<P> {
    fn step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> GustSample {
        let (v, dt) = sanitise(airspeed_m_s, dt_s);
        let scales = self.profile.at_height(height_m);
        self.bank.step(v, &scales, dt)
    }

    fn error(&self) -> Option<&Error> {
        self.bank.error.as_ref()
    }
}

fn scale(g: &mut GustSample, m: f64) {
    g.u_m_s *= m;
    g.v_m_s *= m;
    g.w_m_s *= m;
    g.p_rad_s *= m;
    g.q_rad_s *= m;
    g.r_rad_s *= m;
}

// ---------------------------------------------------------------------------------------
// Eq. 17 tail delay
// ---------------------------------------------------------------------------------------

/// A fixed-capacity history of w for the Eq. 17 pitch gust, linear interpolation between
/// samples. The delay `l_h/V` is capped at the history length (documented: with 8192 frames
/// of history, V ≥ l_h/(8192 Δt), e.g. ≥ 4 m/s at 1 kHz for the 747).
#[derive(Debug, Clone)]
struct DelayLine {
    w: Vec<f64>,
    t: Vec<f64>,
    head: usize,
    len: usize,
    now: f64,
    last_dt: f64,
    /// Age found by the last lookup: the next lookup starts there (constant delay and step
    /// ⇒ two comparisons).
    last_age: usize,
}

impl DelayLine {
    const CAPACITY: usize = 8192;

    fn new() -> Self {
        Self {
            w: vec![0.0; Self::CAPACITY],
            t: vec![0.0; Self::CAPACITY],
            head: 0,
            len: 0,
            now: 0.0,
            last_dt: 0.0,
            last_age: 0,
        }
    }

    fn push(&mut self, dt: f64, w: f64) {
        self.now += dt;
        self.last_dt = dt;
        self.head = (self.head + 1) % Self::CAPACITY;
        self.w[self.head] = w;
        self.t[self.head] = self.now;
        self.len = (self.len + 1).min(Self::CAPACITY);
    }

    /// Index of the sample of age `a` (0 = newest).
    #[inline]
    fn idx(&self, a: usize) -> usize {
        (self.head + Self::CAPACITY - a) % Self::CAPACITY
    }

    /// w at `now − delay`, linearly interpolated; the oldest sample beyond the history.
    /// Constant time for a constant step (the age is estimated from the last step and
    /// corrected by at most a few samples when the step varies).
    fn at_delay(&mut self, delay: f64) -> f64 {
        if self.len == 0 {
            return 0.0;
        }
        let target = self.now - delay;
        let oldest = self.len - 1;
        let mut a = self.last_age.min(oldest);
        if a == 0 || self.t[self.idx(a)] > target || self.t[self.idx(a - 1)] <= target {
            // the cached age is off (delay or step changed): estimate from the last step
            let guess = if self.last_dt > 0.0 { (delay / self.last_dt).ceil() } else { 0.0 };
            a = if guess.is_finite() { (guess as usize).min(oldest) } else { oldest };
        }
        // the sample of age a must be at or before the target …
        while a < oldest && self.t[self.idx(a)] > target {
            a += 1;
        }
        // … and the one after it (age a − 1) strictly after the target.
        while a > 0 && self.t[self.idx(a - 1)] <= target {
            a -= 1;
        }
        self.last_age = a;
        let (i0, t0) = (self.idx(a), self.t[self.idx(a)]);
        if a == 0 || t0 > target {
            return self.w[i0];
        }
        let i1 = self.idx(a - 1);
        let t1 = self.t[i1];
        let s = if t1 > t0 { (target - t0) / (t1 - t0) } else { 0.0 };
        self.w[i0] + s * (self.w[i1] - self.w[i0])
    }
}

/// Eq. 17 pitch gust from the delay line: `q_G = −[w(t) − w(t − l_h/V)]/l_h`.
fn tail_delay_q(line: &mut DelayLine, w_now: f64, v: f64, l_h: f64) -> f64 {
    if v < HOLD_AIRSPEED_M_S {
        return 0.0;
    }
    -(w_now - line.at_delay(l_h / v)) / l_h
}

// ---------------------------------------------------------------------------------------
// M1, the modulated model
// ---------------------------------------------------------------------------------------

/// M1, Robinson & Reid's modulated turbulence model (module docs): Dryden u, v, w, p and
/// r1 with shared noise (streams `m1/u-r1`, `m1/w-p`, `m1/v`), q by Eq. 17 (or the MIL
/// filter), all outputs multiplied by one σ(t) (streams `m1/sigma/*`).
pub struct M1<P: TurbulenceProfile> {
    profile: P,
    bank: FilterBank,
    delay: DelayLine,
    settings: TimeDomainSettings,
}

impl<P: TurbulenceProfile> M1<P> {
    /// Build M1; `settings.kurtosis` defaults to 3 in [`TimeDomainSettings::default`] —
    /// the paper used 5.
    pub fn new(
        profile: P,
        settings: TimeDomainSettings,
        airspeed_m_s: f64,
        height_m: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Self> {
        settings.validate()?;
        let scales = profile.at_height(height_m);
        check_step_inputs(&scales, airspeed_m_s, dt_s)?;
        let mut w_group = vec![Out::DrydenW, Out::Roll];
        if settings.pitch_gust == PitchGust::MilFilter {
            w_group.push(Out::PitchFromW(false));
        }
        let layout = [
            ("m1/u-r1", vec![Out::DrydenU, Out::YawFromU], false),
            ("m1/w-p", w_group, false),
            ("m1/v", vec![Out::DrydenV], false),
        ];
        let bank = FilterBank::new(&layout, &scales, airspeed_m_s, dt_s, settings, seed, "m1")?;
        Ok(Self { profile, bank, delay: DelayLine::new(), settings })
    }
}

impl<P: TurbulenceProfile> TurbulenceModel for M1<P> {
    fn step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> GustSample {
        let (v, dt) = sanitise(airspeed_m_s, dt_s);
        let scales = self.profile.at_height(height_m);
        let mut g = self.bank.step(v, &scales, dt);
        if self.settings.pitch_gust == PitchGust::TailDelay {
            if dt > 0.0 {
                self.delay.push(dt, g.w_m_s);
            }
            g.q_rad_s = tail_delay_q(&mut self.delay, g.w_m_s, v, self.settings.tail_arm_m);
        }
        g
    }

    fn error(&self) -> Option<&Error> {
        self.bank.error.as_ref()
    }
}

// ---------------------------------------------------------------------------------------
// M2, statistical discrete gusts
// ---------------------------------------------------------------------------------------

/// Gust lengths of the SDG bands as multiples of the component's length scale L:
/// octaves from L/32 to 2L \[A\].
pub const SDG_BAND_LENGTHS_OVER_L: [f64; 7] = [1.0 / 32.0, 1.0 / 16.0, 1.0 / 8.0, 0.25, 0.5, 1.0, 2.0];

/// Arrivals of a band more than this many gust lengths before the end of a step are not
/// generated: their washout there is below `e^{−(40−1)}` ≈ 1e-17 of their amplitude. The
/// Poisson arrivals restart at that horizon (memoryless), so a step of any length costs at
/// most ~40 × coverage arrivals per band and stays exact.
const SDG_HORIZON_LENGTHS: f64 = 40.0;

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

/// Campbell-theorem calibration of the SDG trains (model-spec.md §2.4): with ramp =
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

fn check_sdg_kurtosis(kurtosis: f64) -> Result<()> {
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
fn train_moments(coverage: f64, amps: &[f64; 7]) -> (f64, f64) {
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
    /// (kurtosis 5 for all gust series) and with MIL's rotary intensities \[A\]. The trains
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
/// elements `√2` for H_j ≪ ℓ) \[A\]. Band weights `w_j = (H_j/L)^{1/3} D(ℓ/H_j)`, coverage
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
    fn compute(excess: f64, separation_over_l: f64) -> Self {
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
/// closed form (model-spec.md §2.3):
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

const SDG_RAMP_CAPACITY: usize = 16;

/// One band of a gust train: ramps in progress (fixed capacity FIFO) and the summed
/// washout of finished gusts.
#[derive(Debug, Clone)]
struct SdgBand {
    ramp_start: [f64; SDG_RAMP_CAPACITY],
    ramp_amp: [f64; SDG_RAMP_CAPACITY],
    ramp_len: [f64; SDG_RAMP_CAPACITY],
    head: usize,
    count: usize,
    washout: f64,
    next_arrival: f64,
    /// `e^{−ds/H}` for the last (ds, H), recomputed only when either changes.
    decay_key: (f64, f64),
    decay: f64,
}

/// A unit-σ SDG gust train along the flight path (distance domain, so airspeed changes and
/// V → 0 are exact: the train is a frozen spatial pattern).
#[derive(Debug, Clone)]
struct SdgTrain {
    bands: [SdgBand; 7],
    rng: NoiseRng,
    distance: f64,
    /// Coverage c = ν_j H_j.
    coverage: f64,
    /// Band amplitudes per unit σ.
    amps: [f64; 7],
    /// Gusts dropped because a band's ramp FIFO was full (Poisson(c) ramps are in progress
    /// in a band, c ≤ 0.33: probability < 1e-20 per step).
    dropped: u64,
}

impl SdgTrain {
    fn new(seed: u64, name: &str, coverage: f64, amps: [f64; 7], length_scale_m: f64) -> Self {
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

    fn velocity(seed: u64, name: &str, cal: SdgCalibration, length_scale_m: f64) -> Self {
        let amps = SDG_BAND_LENGTHS_OVER_L.map(|h| cal.amplitude * h.powf(1.0 / 3.0));
        Self::new(seed, name, cal.coverage, amps, length_scale_m)
    }

    /// Advance by `ds` metres with the current scale `l` and return the unit-σ value.
    /// Constant expected work for any `ds` (see [`SDG_HORIZON_LENGTHS`]).
    fn advance(&mut self, ds: f64, l: f64) -> f64 {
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
                band.next_arrival += exp_draw(&mut self.rng) / rate;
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

fn exp_draw(rng: &mut NoiseRng) -> f64 {
    // Inverse transform of a uniform in (0, 1].
    let u: f64 = 1.0 - rng.random::<f64>();
    -u.ln()
}

/// Campbell's one-sided spatial PSD per rad/m of a train with coverage `c` and band
/// amplitudes `A_j` at length scale `l`.
fn train_psd(coverage: f64, amps: &[f64; 7], l: f64, omega_rad_m: f64) -> f64 {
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
struct RotaryTrain {
    train: SdgTrain,
    component: crate::spectra::Component,
    /// L the calibration and `std_per_sigma` are for.
    key_l: f64,
    /// `√var_ref/σ` at `key_l`, 1/m (rad/s per m/s).
    std_per_sigma: f64,
}

impl RotaryTrain {
    fn new(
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

    fn std_per_sigma(r: &RotaryReference) -> f64 {
        if r.sigma_m_s > 0.0 { r.variance_rad2_s2.sqrt() / r.sigma_m_s } else { 0.0 }
    }

    /// Advance by `ds` and return the rate gust (rad/s).
    #[inline]
    fn advance(&mut self, ds: f64, scales: &TurbulenceScales, settings: &TimeDomainSettings) -> f64 {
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
    fn recalibrate(&mut self, scales: &TurbulenceScales, settings: &TimeDomainSettings) {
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
enum Rotary {
    Gradient([RotaryTrain; 3]),
    /// Trains u-left, u-right, w-left, w-right and the Eq. 17 delay line.
    Wingtips([SdgTrain; 4], DelayLine),
}

/// M2, statistical discrete gusts (module docs): independent unit-σ trains for u, v, w
/// (streams `sdg/u`, `sdg/v`, `sdg/w`) scaled by σ(h), and the rotary gusts of
/// [`TimeDomainSettings::sdg_rotary`].
pub struct StatisticalDiscreteGusts<P: TurbulenceProfile> {
    profile: P,
    trains: [SdgTrain; 3],
    rotary: Rotary,
    settings: TimeDomainSettings,
    calibration: SdgCalibration,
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
}

// ---------------------------------------------------------------------------------------
// Theoretical spectra of the models (verification oracles)
// ---------------------------------------------------------------------------------------

/// The four time-domain models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeDomainKind {
    /// MIL-F-8785C Dryden filters.
    Dryden,
    /// MIL-F-8785C von Kármán (rational filter approximations).
    VonKarman,
    /// Robinson & Reid's M1.
    M1,
    /// Statistical discrete gusts (M2).
    Sdg,
}

impl TimeDomainKind {
    /// The MIL-F-8785C spectral form whose length scales go with this model (the one rule
    /// for the CLI and the scenarios; the scales differ above 2000 ft, 1750 ft vs 2500 ft):
    /// Dryden for the Dryden model, M1 (Dryden filters) and M2 (Dryden reference
    /// intensities), von Kármán for the von Kármán model.
    pub fn spectrum_form(self) -> crate::profile::SpectrumForm {
        match self {
            TimeDomainKind::VonKarman => crate::profile::SpectrumForm::VonKarman,
            TimeDomainKind::Dryden | TimeDomainKind::M1 | TimeDomainKind::Sdg => crate::profile::SpectrumForm::Dryden,
        }
    }

    /// The model of this kind with intensities from `profile`, started at `airspeed_m_s`,
    /// `height_m` with step `dt_s` and master seed `seed` (the one place that maps a kind to
    /// its constructor, for the CLI, scenarios and reports).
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
            TimeDomainKind::Dryden => Box::new(MilTurbulence::new(false, profile, settings, v, h, dt_s, seed)?),
            TimeDomainKind::VonKarman => Box::new(MilTurbulence::new(true, profile, settings, v, h, dt_s, seed)?),
            TimeDomainKind::M1 => Box::new(M1::new(profile, settings, v, h, dt_s, seed)?),
            TimeDomainKind::Sdg => Box::new(StatisticalDiscreteGusts::new(profile, settings, h, seed)?),
        })
    }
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
/// for the von Kármán model, so plots show the rational filters' error), the \[A\] r1 filter
/// and the Eq. 17 delay for M1 (`|1 − e^{−iωτ}|² Φ_w / l_h²`, τ = l_h/V), Campbell's PSD
/// for the discrete gusts. σ(t) modulation leaves these unchanged (Eq. 15).
pub fn model_psd_per_hz(
    kind: TimeDomainKind,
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
        TimeDomainKind::Dryden => temporal_psd_per_hz(|om| Spectra1d::dryden(*scales, b).psd(c, om), v, f_hz),
        TimeDomainKind::VonKarman => temporal_psd_per_hz(|om| Spectra1d::von_karman(*scales, b).psd(c, om), v, f_hz),
        TimeDomainKind::M1 => {
            let d = Spectra1d::dryden(*scales, b);
            match (c, settings.pitch_gust) {
                (C::R, _) => temporal_psd_per_hz(yaw_from_u, v, f_hz),
                (C::Q, PitchGust::TailDelay) => delay_q(&|om| d.psd(C::W, om)),
                _ => temporal_psd_per_hz(|om| d.psd(c, om), v, f_hz),
            }
        }
        TimeDomainKind::Sdg => {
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
    kind: TimeDomainKind,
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
    if kind == TimeDomainKind::VonKarman && settings.von_karman_filter == VonKarmanFilter::Accurate {
        // band-limited by design: the exact spectrum in band, nothing folded
        return model_psd_per_hz(kind, c, scales, settings, airspeed_m_s, f_hz.abs());
    }
    let delay_q = c == C::Q
        && ((kind == TimeDomainKind::Sdg && settings.sdg_rotary == SdgRotary::PaperWingtips)
            || (kind == TimeDomainKind::M1 && settings.pitch_gust == PitchGust::TailDelay));
    if delay_q {
        let lh = settings.tail_arm_m;
        let tau = lh / airspeed_m_s;
        let omega = 2.0 * PI * f_hz;
        Ok(2.0 * (1.0 - (omega * tau).cos()) / (lh * lh) * fold(C::W)?)
    } else {
        fold(c)
    }
}
