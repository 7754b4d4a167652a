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
//!   r1 the analogous first-order filter on the u source (docs/models.md §2.3, squall's choice). The
//!   paper found delay-based pitch gusts unrealistic; [`PitchGust::MilFilter`] switches to
//!   the MIL q filter.
//! * **M2** (paper: RAE statistical discrete gusts, Tomlinson TM FS-46 — not available):
//!   the documented substitute of docs/models.md §2.4 — ramp-plus-exponential-washout
//!   elements in octave bands of gust length, Poisson arrivals, random sign; variance and
//!   kurtosis exact by Campbell's theorem. The paper's intermittency F = 0.4 for kurtosis 5
//!   is mapped as `kurtosis = 3/(1 − F)` (F read as the fraction of time without turbulence;
//!   Tomlinson's definition could not be checked). Rotary gusts ([`SdgRotary`]): by default
//!   p, q and r are gust trains of their own whose elements are the gradients of gust
//!   elements across the span (along the aircraft for q), calibrated by Campbell's theorem to
//!   the same kurtosis and to the MIL-F-8785C (Dryden) p, q, r variances (squall's choice); the paper's
//!   construction — p_G and r1_G from independent w and u trains at each wingtip, pitch from
//!   Eq. 17 — is [`SdgRotary::PaperWingtips`]. The difference of two independent trains
//!   halves the excess kurtosis (5 → 4) and has variance 2σ²/b², 5–7 times MIL's.
//! * **σ(t)** (paper: Eqs. 15–16, Press AGARD 115): `w = σ(t) z(t)` with
//!   `σ²/σ0² = (1 − c) + c (y1² + … + yn²)/n`, y_i independent unit-variance
//!   second-order low-pass Gaussian processes (R_yy smooth at 0, Eq. 16). Then
//!   `kurtosis = 3(1 + 2c²/n)` exactly; n = 3, c = 1 gives the paper's 5 (docs/models.md
//!   §2.2). Any kurtosis in [3, 9] is reachable.
//!
//! # Example
//! M1 with the paper's kurtosis, 500 steps of 0.02 s at 77 m/s and 300 m; every model of
//! [`TurbulenceKind`] but the boxes is made the same way.
//! ```
//! use squall::profile::TurbulenceScales;
//! use squall::turbulence::{Intensity, TimeDomainSettings, TurbulenceKind};
//!
//! let scales = TurbulenceScales::isotropic(1.5, 533.0)?; // σ (m/s), L (m)
//! let settings = TimeDomainSettings { kurtosis: 5.0, ..Default::default() };
//! let mut m1 = TurbulenceKind::M1.build(Intensity::Fixed(scales), settings, 77.0, 300.0, 0.02, 1)?;
//! let mut sum_w2 = 0.0;
//! for _ in 0..500 {
//!     let g = m1.try_step(77.0, 300.0, 0.02)?; // u, v, w (m/s); p, q, r (rad/s)
//!     sum_w2 += g.w_m_s * g.w_m_s;
//! }
//! assert!(sum_w2.is_finite() && sum_w2 > 0.0);
//! # Ok::<(), squall::Error>(())
//! ```

use crate::error::{Error, Result, require_positive, require_within};
use crate::filters::{DiscreteShaping, Discretisation, FixedStateSpace, TransferFunction, tf};
use crate::ladder::{LadderBank, LadderShape, LadderSpec, RateFactor};
use crate::profile::{TurbulenceProfile, TurbulenceScales};
use crate::rng::{NoiseRng, stream};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

mod bank;
mod delay;
mod kind;
mod m1;
mod mil;
mod patch;
mod sdg;
pub use bank::*;
use delay::*;
pub use kind::*;
pub use m1::*;
pub use mil::*;
pub use patch::*;
pub use sdg::*;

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

    /// The height given to the last step (m) and the σ_u, σ_v, σ_w (m/s) of the model's
    /// profile there, which that step's filters were scaled by (`profile.at_height(h)`'s
    /// σ): for models that keep them, so that a caller needing the same σ need not form
    /// them again. `None` by default and before the first step.
    fn last_sigmas(&self) -> Option<(f64, [f64; 3])> {
        None
    }
}

/// Below this airspeed (m/s) a frozen turbulence field is not traversed: filter states,
/// gust trains and the σ(t) modulator hold and the outputs stay constant (the continuous
/// limit V → 0 of a frozen field; patches are regions of the air mass).
pub const HOLD_AIRSPEED_M_S: f64 = 0.1;

/// Two time steps closer than this, relative, are the same step for the filters: no retune.
/// A caller that forms its steps from a recorded time column (`squall atmosphere`, the C
/// ABI, Python, an FMU host) gets steps like 0.15 − 0.10 that differ from 0.05 in the last
/// bits; retuning on those made the turbulence depend on the rounding of the time column.
/// A filter discretised for Δt₀ and stepped by Δt = Δt₀(1 + ε) makes a transition error of
/// order ε·Δt/T and a variance error of order ε, below 10⁻⁹ here, against statistical
/// tolerances of 10⁻² and more.
pub(crate) const STEP_RELATIVE_TOLERANCE: f64 = 1e-9;

/// True when `dt` is the step `tuned` within [`STEP_RELATIVE_TOLERANCE`].
#[inline]
pub(crate) fn same_step(dt: f64, tuned: f64) -> bool {
    (dt - tuned).abs() <= STEP_RELATIVE_TOLERANCE * tuned.abs()
}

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
///
/// The fields are public so settings can be written as a literal with
/// `..Default::default()`; nothing can use them unchecked: every model's constructor calls
/// [`TimeDomainSettings::validate`], and deserializing calls it too.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TimeDomainSettingsFields")]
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
            span_m: crate::coupling::BOEING_747_SPAN_M,
            tail_arm_m: crate::coupling::BOEING_747_TAIL_ARM_M,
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

/// The serialized form of [`TimeDomainSettings`], checked on the way in.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TimeDomainSettingsFields {
    span_m: f64,
    tail_arm_m: f64,
    kurtosis: f64,
    patch_time_constant_s: f64,
    discretisation: Discretisation,
    retune_tolerance: f64,
    pitch_gust: PitchGust,
    #[serde(default)]
    von_karman_filter: VonKarmanFilter,
    #[serde(default)]
    sdg_rotary: SdgRotary,
}

impl TryFrom<TimeDomainSettingsFields> for TimeDomainSettings {
    type Error = crate::error::Error;
    fn try_from(f: TimeDomainSettingsFields) -> Result<Self> {
        let s = Self {
            span_m: f.span_m,
            tail_arm_m: f.tail_arm_m,
            kurtosis: f.kurtosis,
            patch_time_constant_s: f.patch_time_constant_s,
            discretisation: f.discretisation,
            retune_tolerance: f.retune_tolerance,
            pitch_gust: f.pitch_gust,
            von_karman_filter: f.von_karman_filter,
            sdg_rotary: f.sdg_rotary,
        };
        s.validate()?;
        Ok(s)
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
