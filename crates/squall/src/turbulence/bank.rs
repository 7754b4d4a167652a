//! Shaping-filter groups (one noise source each), their tuning and retuning, and the filter
//! bank shared by the MIL models and M1.

#[allow(unused_imports)]
use super::*;

/// Which σ multiplies an output of a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Sigma {
    U,
    V,
    W,
}

/// Which [`GustSample`] field an output feeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Slot {
    U,
    V,
    W,
    P,
    Q,
    R,
}

/// An output of a filter group: its transfer function (unit σ) and where it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Out {
    DrydenU,
    DrydenV,
    DrydenW,
    VonKarmanU,
    VonKarmanV,
    VonKarmanW,
    /// MIL p on σw, L_w.
    Roll,
    /// r1 (squall's choice, docs/models.md §2.3): first-order filter on the u source, scale L_u, σu.
    YawFromU,
    /// MIL q from w (family from the flag).
    PitchFromW(bool),
    /// MIL r from v (family from the flag).
    YawFromV(bool),
}

impl Out {
    pub(super) fn slot_sigma(self) -> (Slot, Sigma) {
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
    pub(super) fn transfer(self, v: f64, l: [f64; 3], b: f64) -> Result<TransferFunction> {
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
/// variance is 0.9687 for u and 0.9623 for v, w; docs/models.md §2.6): keeps σ exact, raises
/// the PSD by ≈ 3–4 %. The filters are `√T G(Ts)`, so their variance does not depend on T:
/// the gains are computed once (Lyapunov equation at T = 1 s) and cached.
pub(super) fn von_karman_normalisation() -> (f64, f64) {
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

pub(super) fn accurate_bank(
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
pub(super) struct FilterGroup {
    pub(super) outs: Vec<Out>,
    /// Per output: (index into the sample array u v w p q r, index of its σ in σ_u σ_v σ_w).
    pub(super) map: Vec<(usize, usize)>,
    pub(super) filter: GroupFilter,
    pub(super) rng: NoiseRng,
}

/// The recursion of a filter group: a discretised state-space system, or a band-limited
/// von Kármán ladder ([`crate::ladder`]).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // unboxed: a retune copies it, and must not allocate
pub(super) enum GroupFilter {
    Shaping(DiscreteShaping),
    Ladder(LadderBank),
}

impl GroupFilter {
    /// Discretise the group `outs` (a ladder if `ladder`).
    pub(super) fn new(
        outs: &[Out],
        ladder: bool,
        v: f64,
        l: [f64; 3],
        b: f64,
        dt: f64,
        method: Discretisation,
    ) -> Result<Self> {
        Ok(if ladder {
            GroupFilter::Ladder(LadderBank::new(&ladder_spec(outs, v, l, b)?, dt)?)
        } else {
            GroupFilter::Shaping(DiscreteShaping::from_fixed(&group_system(outs, v, l, b)?, dt, method)?)
        })
    }

    pub(super) fn retune(
        &mut self,
        outs: &[Out],
        v: f64,
        l: [f64; 3],
        b: f64,
        dt: f64,
        method: Discretisation,
    ) -> Result<()> {
        match self {
            GroupFilter::Ladder(f) => f.retune(&ladder_spec(outs, v, l, b)?, dt),
            GroupFilter::Shaping(f) => f.retune_fixed(&group_system(outs, v, l, b)?, dt, method),
        }
    }

    pub(super) fn initialise_stationary(&mut self, rng: &mut NoiseRng) {
        match self {
            GroupFilter::Ladder(f) => f.initialise_stationary(rng),
            GroupFilter::Shaping(f) => f.initialise_stationary(rng),
        }
    }

    #[inline]
    pub(super) fn step(&mut self, rng: &mut NoiseRng) {
        match self {
            GroupFilter::Ladder(f) => f.step(rng),
            GroupFilter::Shaping(f) => f.step(rng),
        }
    }

    #[inline]
    pub(super) fn output(&self, i: usize) -> f64 {
        match self {
            GroupFilter::Ladder(f) => f.output(i),
            GroupFilter::Shaping(f) => f.output(i),
        }
    }
}

/// The ladder of an accurate von Kármán group: `[VonKarmanU]`, `[VonKarmanV, YawFromV]`,
/// `[VonKarmanW, PitchFromW]` or `[Roll]` (unit σ; p with MIL-F-8785C's gain
/// `Φ_p(ω) = (σ_w²/(L_w V)) 0.8 (πL_w/(4b))^{1/3}/(1 + (τ_p ω)²)`, τ_p = 4b/(πV)).
pub(super) fn ladder_spec(outs: &[Out], v: f64, l: [f64; 3], b: f64) -> Result<LadderSpec> {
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
pub(super) fn group_system(outs: &[Out], v: f64, l: [f64; 3], b: f64) -> Result<FixedStateSpace> {
    if outs.len() > crate::filters::MAX_OUTPUTS {
        return Err(Error::Invalid(format!("a filter group has at most {} outputs", crate::filters::MAX_OUTPUTS)));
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
    let Some(head) = outs.first() else {
        return Err(Error::Invalid("a filter group needs at least one output".into()));
    };
    let first = FixedStateSpace::from_transfer_function(&head.transfer(v, l, b)?)?;
    if outs.len() == 1 {
        return Ok(first);
    }
    let mut parts = [first; crate::filters::MAX_OUTPUTS];
    for (p, o) in parts.iter_mut().zip(outs).skip(1) {
        *p = FixedStateSpace::from_transfer_function(&o.transfer(v, l, b)?)?;
    }
    FixedStateSpace::sharing_noise(&parts[..outs.len()])
}

/// The tuning point of a filter bank: airspeed, scales, span and step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Tuning {
    pub(super) v: f64,
    pub(super) l: [f64; 3],
    pub(super) dt: f64,
}

impl Tuning {
    /// True when the step changed (beyond rounding: [`super::same_step`]), or V, L/V or b/V
    /// moved by more than `tol` (relative). Multiplications only: this runs every frame.
    #[inline]
    pub(super) fn needs_retune(&self, v: f64, l: [f64; 3], dt: f64, tol: f64) -> bool {
        if !super::same_step(dt, self.dt) || !l.iter().all(|x| x.is_finite() && *x > 0.0) {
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
pub(super) struct FilterBank {
    pub(super) groups: Vec<FilterGroup>,
    pub(super) tuning: Tuning,
    pub(super) settings: TimeDomainSettings,
    pub(super) modulator: PatchModulator,
    /// The first failed retune (sticky: retunes stop, the last good filters keep running).
    pub(super) error: Option<Error>,
}

/// One filter group of a bank layout: stream name, outputs, and whether it is an accurate
/// von Kármán ladder.
pub(super) type GroupLayout<'a> = (&'a str, Vec<Out>, bool);

impl FilterBank {
    /// `prefix` names the modulator's streams (`"{prefix}/sigma/i"`).
    pub(super) fn new(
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
    pub(super) fn step(&mut self, v: f64, scales: &TurbulenceScales, dt: f64) -> GustSample {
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
    pub(super) fn step_filters(&mut self, v: f64, scales: &TurbulenceScales, dt: f64, g: &mut GustSample) {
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

pub(super) fn check_step_inputs(scales: &TurbulenceScales, airspeed_m_s: f64, dt_s: f64) -> Result<()> {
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
pub(super) fn sanitise(v: f64, dt: f64) -> (f64, f64) {
    let v = if v.is_finite() { v.max(0.0) } else { 0.0 };
    let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
    (v, dt)
}
