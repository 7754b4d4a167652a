//! Statistical acceptance of the time-domain turbulence models, with fixed
//! seeds and tolerances derived from the record length (each derivation is written next to
//! its assertion).
//!
//! Standard errors used:
//! * sample variance of a Gaussian process: `SE = sqrt(∫₀^∞ S(f)² df / (N Δt))` with S the
//!   one-sided PSD per Hz (Parseval form of `var(ĉ₀) = (2/N) Σ_k R_k²`);
//! * sample autocorrelation: Bartlett's formula (`stats::series::bartlett_standard_error`);
//! * Welch band means: `1/sqrt(bins × segments × 0.5)` relative (Hann, 50 % overlap,
//!   conservatively counting each segment as half an independent χ²₂ estimate);
//! * replicated records: the t-statistic of independent seeds.

use squall::filters::{FixedStateSpace, TransferFunction, tf};
use squall::profile::SpectrumForm;
use squall::profile::TurbulenceScales;
use squall::spectra::{Component, Spectra1d, integrate_0_inf, temporal_psd_per_hz};
use squall::stats::{Moments, Window, autocorrelation, cross_correlation, welch_psd};
use squall::turbulence::{
    GustSample, M1, MilTurbulence, PatchModulator, PitchGust, SdgCalibration, StatisticalDiscreteGusts,
    TimeDomainSettings, TurbulenceKind, TurbulenceModel, VonKarmanFilter, mil_filter_variance,
    sampled_model_psd_per_hz,
};

const V: f64 = 77.0;
const B: f64 = 59.64;

fn scales() -> TurbulenceScales {
    TurbulenceScales {
        sigma_u_m_s: 2.0,
        sigma_v_m_s: 1.6,
        sigma_w_m_s: 1.3,
        length_u_m: 300.0,
        length_v_m: 220.0,
        length_w_m: 150.0,
    }
}

fn record(model: &mut dyn TurbulenceModel, n: usize, dt: f64) -> Vec<GustSample> {
    (0..n).map(|_| model.step(V, 300.0, dt)).collect()
}

fn series(r: &[GustSample], c: Component) -> Vec<f64> {
    r.iter()
        .map(|g| match c {
            Component::U => g.u_m_s,
            Component::V => g.v_m_s,
            Component::W => g.w_m_s,
            Component::P => g.p_rad_s,
            Component::Q => g.q_rad_s,
            Component::R => g.r_rad_s,
        })
        .collect()
}

/// One-sided temporal PSD per Hz of the sampled process (exact discretisation samples the
/// continuous process, whose spectrum folds at f_s/2).
fn theory_psd(von_karman: bool, c: Component, f: f64, dt: f64) -> f64 {
    let kind = if von_karman { TurbulenceKind::VonKarman } else { TurbulenceKind::Dryden };
    let settings = TimeDomainSettings { von_karman_filter: VonKarmanFilter::MilHdbk1797, ..Default::default() };
    sampled_model_psd_per_hz(kind, c, &scales(), &settings, V, f, dt).unwrap()
}

fn variance_se(sp: &Spectra1d, c: Component, n: usize, dt: f64) -> f64 {
    let int = integrate_0_inf(|f| temporal_psd_per_hz(|om| sp.psd(c, om), V, f).powi(2));
    (int / (n as f64 * dt)).sqrt()
}

/// Dryden and von Kármán models: variances of u, v, w, p, q, r against σ² and the closed
/// forms of docs/models.md §2.3; Welch PSD within ±10 % per octave over the two decades
/// 0.1 ≤ ΩL ≤ 10 of each component (where the von Kármán rational filters are documented
/// to hold, docs/models.md §2.6); autocorrelation against f and g.
#[test]
fn mil_models_match_their_spectra() {
    // Exact discretisation samples the continuous process, so a coarse step loses nothing
    // at the samples; 2^21 steps of 0.2 s = 4.2e5 s resolve ΩL = 0.1 for L = 300 m.
    let dt = 0.2;
    let n = 1 << 21;
    for von_karman in [false, true] {
        // the MIL-HDBK-1797 rational filters (continuous processes sampled exactly); the
        // accurate, band-limited filters are tested below
        let settings = TimeDomainSettings { von_karman_filter: VonKarmanFilter::MilHdbk1797, ..Default::default() };
        let mut m = MilTurbulence::new(
            if von_karman { SpectrumForm::VonKarman } else { SpectrumForm::Dryden },
            scales(),
            settings,
            V,
            300.0,
            dt,
            2024,
        )
        .unwrap();
        let r = record(&mut m, n, dt);
        let sp = if von_karman { Spectra1d::von_karman(scales(), B) } else { Spectra1d::dryden(scales(), B) };
        for c in [Component::U, Component::V, Component::W, Component::P, Component::Q, Component::R] {
            let x = series(&r, c);
            let var = Moments::of(&x).unwrap().variance;
            // The simulated variance must be the filter's (within 4 SE) …
            let implemented = mil_filter_variance(von_karman, c, &scales(), V, B).unwrap();
            let se = variance_se(&sp, c, n, dt);
            let name = if von_karman { "vK" } else { "Dryden" };
            assert!(
                (var - implemented).abs() < 4.0 * se,
                "{name} {c:?}: variance {var} vs filter {implemented} (SE {se})"
            );
            // … and the filter's the theory's: exactly for Dryden and for the normalised
            // von Kármán u, v, w; the von Kármán q and r inherit the rational
            // approximation's high-frequency deficit (−4.4 % for q, −7.4 % for r from the Lyapunov
            // variances at these scales; bound 10 %).
            let want = sp.variance(c);
            let approx = if von_karman && matches!(c, Component::Q | Component::R) { 0.10 } else { 1e-6 };
            assert!(
                ((implemented - want) / want).abs() < approx,
                "{name} {c:?}: filter {implemented} vs theory {want}"
            );
        }
        // Welch PSD per octave over 0.1 ≤ ΩL ≤ 10, i.e. f from 0.1 V/(2πL) to 100× that.
        for c in [Component::U, Component::V, Component::W] {
            let x = series(&r, c);
            let seg = 1 << 13;
            let p = welch_psd(&x, 1.0 / dt, seg, seg / 2, Window::Hann).unwrap();
            let l = scales().lengths_m()[c as usize];
            let f0 = 0.1 * V / (2.0 * std::f64::consts::PI * l);
            let mut f_lo = f0;
            while f_lo < 100.0 * f0 * (1.0 - 1e-9) {
                let f_hi = (2.0 * f_lo).min(100.0 * f0);
                let (est, bins) = p.band_mean(f_lo, f_hi);
                let th: f64 = p
                    .frequencies_hz
                    .iter()
                    .filter(|f| **f >= f_lo && **f < f_hi)
                    .map(|f| theory_psd(von_karman, c, *f, dt))
                    .sum::<f64>()
                    / bins as f64;
                let rel_se = 1.0 / (bins as f64 * p.segments as f64 * 0.5).sqrt();
                let ratio = est / th;
                // Required ±10 %; the statistical SE is ≤ 3.3 % (asserted below), and the
                // von Kármán rational filters deviate by up to +5 % after variance
                // normalisation (docs/models.md §2.6 ratios ÷ 0.9687 or 0.9623).
                assert!((ratio - 1.0).abs() < 0.10, "{von_karman} {c:?} band {f_lo:.3}–{f_hi:.3} Hz: ratio {ratio:.4}");
                assert!(3.0 * rel_se < 0.10, "band too narrow for a ±10 % test: SE {rel_se}");
                f_lo = f_hi;
            }
        }
        // Autocorrelation against the closed forms (Dryden exact; von Kármán's rational
        // filters only approximately: a documented 0.03 absolute allowance).
        for c in [Component::U, Component::W] {
            let x = series(&r, c);
            let l = if c == Component::U { 300.0 } else { 150.0 };
            let max_lag = (3.0 * l / (V * dt)) as usize;
            let ac = autocorrelation(&x, max_lag).unwrap();
            let rho = |j: i64| sp.correlation(c, V * dt * j as f64).unwrap();
            for frac in [0.5, 1.0, 2.0] {
                let k = (frac * l / (V * dt)).round() as i64;
                let se = squall::stats::series::bartlett_standard_error(rho, k, n, 4 * max_lag as i64);
                let got = ac[k as usize] / ac[0];
                let allow = if von_karman { 0.03 } else { 0.0 };
                assert!(
                    (got - rho(k)).abs() < 4.0 * se + allow,
                    "{von_karman} {c:?} lag {k}: {got} vs {} (SE {se})",
                    rho(k)
                );
            }
        }
    }
}

/// Patchy turbulence: kurtosis 5 ± 0.3 on a long record; the spectrum is kept (PSD of the
/// modulated w over the unmodulated z from the same seed, normalised by the realised mean
/// of σ², within ±5 % per octave over two decades); the variance stays σ².
#[test]
fn patchy_modulation_gives_kurtosis_5_and_keeps_the_spectrum() {
    let dt = 0.1;
    let n = 4_000_000; // 4e5 s
    let mut s = TimeDomainSettings { kurtosis: 5.0, patch_time_constant_s: 20.0, ..TimeDomainSettings::default() };
    let mut m = MilTurbulence::new(SpectrumForm::Dryden, scales(), s, V, 300.0, dt, 77).unwrap();
    s.kurtosis = 3.0;
    let mut z = MilTurbulence::new(SpectrumForm::Dryden, scales(), s, V, 300.0, dt, 77).unwrap();
    let (mut w, mut wz) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        w.push(m.step(V, 300.0, dt).w_m_s);
        wz.push(z.step(V, 300.0, dt).w_m_s);
    }
    let mw = Moments::of(&w).unwrap();
    // SE of the kurtosis for this record: dominated by the slow σ²; with n_p ≈ T/(2.5 T_σ)
    // = 8000 effective patches and var(s²)/E[s²]² = 3.2 for χ²₃/3, SE ≈ 5·√(3.2/8000)
    // = 0.10, so ±0.3 is 3 SE.
    assert!((mw.kurtosis - 5.0).abs() < 0.3, "kurtosis {}", mw.kurtosis);
    let ratio_var = mw.variance / Moments::of(&wz).unwrap().variance;
    // realised mean of σ²/σ0²: E = 1, SE ≈ √(2/3 / 8000) = 0.009 → 4 SE
    assert!((ratio_var - 1.0).abs() < 0.04, "variance ratio {ratio_var}");
    let seg = 4096;
    let pw = welch_psd(&w, 1.0 / dt, seg, seg / 2, Window::Hann).unwrap();
    let pz = welch_psd(&wz, 1.0 / dt, seg, seg / 2, Window::Hann).unwrap();
    let mut f = 0.03;
    while f < 3.0 - 1e-9 {
        let (a, _) = pw.band_mean(f, 2.0 * f);
        let (b, _) = pz.band_mean(f, 2.0 * f);
        let r = a / b / ratio_var;
        assert!((r - 1.0).abs() < 0.05, "PSD ratio in {f:.3}–{:.3} Hz: {r:.4}", 2.0 * f);
        f *= 2.0;
    }
}

/// The modulator's construction is exact: E m⁴/(E m²)² = K/3 for K = 4, 5, 7 (docs/verification.md,
/// check 7: 5/3 for χ²₃/3), tested on independent samples (one draw every 10 T_σ).
#[test]
fn modulator_moments_are_exact() {
    for k in [4.0, 5.0, 7.0] {
        let (n, c) = PatchModulator::chi_parameters(k).unwrap();
        assert!((3.0 * (1.0 + 2.0 * c * c / n as f64) - k).abs() < 1e-12);
        let mut m = PatchModulator::new(k, 1.0, 1.0, squall::filters::Discretisation::Exact, 5, "t").unwrap();
        let samples: Vec<f64> = (0..200_000).map(|_| m.step(10.0).powi(2)).collect();
        let mean = samples.iter().sum::<f64>() / samples.len() as f64;
        let m2 = samples.iter().map(|s| s * s).sum::<f64>() / samples.len() as f64;
        let ratio = m2 / (mean * mean);
        // SE of a ratio of moments from 2e5 independent draws: ≤ 0.02 for K ≤ 7.
        assert!((ratio - k / 3.0).abs() < 0.08, "K = {k}: {ratio}");
        assert!((mean - 1.0).abs() < 0.02);
    }
    assert_eq!(PatchModulator::chi_parameters(5.0).unwrap(), (3, 1.0));
    assert!(PatchModulator::chi_parameters(2.9).is_err());
    assert!(PatchModulator::chi_parameters(9.5).is_err());
}

/// M1's shared-noise structure: u with r (one source) and w with p (one source) are
/// correlated as the shared filters predict; u, v and w groups are mutually uncorrelated.
#[test]
fn m1_shared_noise_structure() {
    let dt = 0.05;
    let n = 1 << 20;
    let settings = TimeDomainSettings { pitch_gust: PitchGust::TailDelay, ..TimeDomainSettings::default() };
    let mut m = M1::new(scales(), settings, V, 300.0, dt, 9).unwrap();
    let r = record(&mut m, n, dt);
    let get = |c| series(&r, c);
    let (u, v, w, p, q, rr) = (
        get(Component::U),
        get(Component::V),
        get(Component::W),
        get(Component::P),
        get(Component::Q),
        get(Component::R),
    );
    let corr0 = |a: &[f64], b: &[f64]| {
        let c = cross_correlation(a, b, 0).unwrap()[0];
        c / (Moments::of(a).unwrap().variance * Moments::of(b).unwrap().variance).sqrt()
    };
    // SE of r_xy(0) for independent series: √((1/N) Σ_k ρ_xx(k) ρ_yy(k)), from the sample
    // autocorrelations summed to 20 integral scales.
    let se_indep = |a: &[f64], b: &[f64]| {
        let k = 2000;
        let ra = autocorrelation(a, k).unwrap();
        let rb = autocorrelation(b, k).unwrap();
        let s: f64 = (1..=k).map(|i| 2.0 * ra[i] / ra[0] * rb[i] / rb[0]).sum::<f64>() + 1.0;
        (s.abs() / n as f64).sqrt()
    };
    // Expected correlations from the shared-noise systems' joint stationary covariance.
    let expected = |a: TransferFunction, b: TransferFunction| {
        let sa = FixedStateSpace::from_transfer_function(&a).unwrap();
        let sb = FixedStateSpace::from_transfer_function(&b).unwrap();
        let c = FixedStateSpace::sharing_noise(&[sa, sb]).unwrap().to_dynamic().output_covariance().unwrap();
        c[(0, 1)] / (c[(0, 0)] * c[(1, 1)]).sqrt()
    };
    let s = scales();
    let rho_ur = expected(tf::dryden_u(s.length_u_m / V), tf::roll(V, s.length_u_m, B));
    let rho_wp = expected(tf::dryden_vw(s.length_w_m / V), tf::roll(V, s.length_w_m, B));
    assert!(rho_ur > 0.3 && rho_wp > 0.2, "the shared sources must correlate: {rho_ur}, {rho_wp}");
    for (a, b, want, name) in [(&u, &rr, rho_ur, "u-r"), (&w, &p, rho_wp, "w-p")] {
        let got = corr0(a, b);
        // Correlated pair: Bartlett adds ρ_xy terms; bound the SE by twice the
        // independent-series value.
        let se = 2.0 * se_indep(a, b);
        assert!((got - want).abs() < 4.0 * se, "{name}: {got} vs {want} (SE {se})");
    }
    for (a, b, name) in [
        (&u, &v, "u-v"),
        (&u, &w, "u-w"),
        (&v, &w, "v-w"),
        (&u, &p, "u-p"),
        (&rr, &w, "r-w"),
        (&rr, &p, "r-p"),
        (&v, &p, "v-p"),
        (&v, &rr, "v-r"),
        (&u, &q, "u-q"),
        (&v, &q, "v-q"),
    ] {
        let got = corr0(a, b);
        let se = se_indep(a, b);
        assert!(got.abs() < 4.0 * se, "{name}: {got} should be 0 (SE {se})");
    }
    // q from the tail delay is w differenced over l_h/V: strongly tied to w's derivative.
    assert!(Moments::of(&q).unwrap().variance > 0.0);
}

/// Eq. 17: M1's pitch gust equals −[w(t) − w(t − l_h/V)]/l_h sample by sample when the
/// delay is a whole number of steps.
#[test]
fn m1_tail_delay_pitch_gust() {
    let lh = 32.5;
    let dt = lh / V / 10.0; // delay = 10 steps exactly
    let settings = TimeDomainSettings { tail_arm_m: lh, ..TimeDomainSettings::default() };
    let mut m = M1::new(scales(), settings, V, 300.0, dt, 3).unwrap();
    let r: Vec<GustSample> = (0..500).map(|_| m.step(V, 300.0, dt)).collect();
    for k in 10..500 {
        let want = -(r[k].w_m_s - r[k - 10].w_m_s) / lh;
        assert!((r[k].q_rad_s - want).abs() < 1e-9 * (1.0 + want.abs()), "step {k}");
    }
}

/// M2 (statistical discrete gusts): Campbell's theorem gives variance σ² and kurtosis K
/// exactly; 12 replicated records of 3e7 m each, t-test at 4 standard errors of the
/// replicate mean.
#[test]
fn sdg_variance_and_kurtosis_follow_campbell() {
    let k = SdgCalibration::kurtosis_from_intermittency(0.4).unwrap();
    assert!((k - 5.0).abs() < 1e-12);
    let cal = SdgCalibration::for_kurtosis(k).unwrap();
    let (var1, kurt) = cal.moments();
    assert!((var1 - 1.0).abs() < 1e-12 && (kurt - 5.0).abs() < 1e-12);
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let dt = 0.2;
    let n = 2_000_000; // 4e5 s at 77 m/s ≈ 3e7 m
    let (mut vars, mut kurts) = (Vec::new(), Vec::new());
    for seed in 0..12 {
        let mut m = StatisticalDiscreteGusts::new(scales(), settings, 300.0, seed).unwrap();
        let w: Vec<f64> = (0..n).map(|_| m.step(V, 300.0, dt).w_m_s).collect();
        assert_eq!(m.dropped_gusts(), 0);
        let mo = Moments::of(&w).unwrap();
        vars.push(mo.variance / 1.3f64.powi(2));
        kurts.push(mo.kurtosis);
    }
    let t = |xs: &[f64], want: f64| {
        let m = Moments::of(xs).unwrap();
        let se = (m.sample_variance() / xs.len() as f64).sqrt();
        (m.mean, se, (m.mean - want).abs() / se)
    };
    let (mv, sev, tv) = t(&vars, 1.0);
    let (mk, sek, tk) = t(&kurts, 5.0);
    assert!(tv < 4.0 && sev < 0.05, "variance/σ² {mv} ± {sev}");
    assert!(tk < 4.0 && sek < 0.2, "kurtosis {mk} ± {sek}");
}

/// Inputs from a host that are degenerate never produce NaN: zero airspeed holds the
/// gusts, NaN inputs are sanitised.
#[test]
fn degenerate_inputs_are_documented_not_nan() {
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let mut models: Vec<Box<dyn TurbulenceModel>> = vec![
        Box::new(MilTurbulence::new(SpectrumForm::Dryden, scales(), settings, 0.0, 300.0, 0.02, 1).unwrap()),
        Box::new(M1::new(scales(), settings, 0.0, 300.0, 0.02, 1).unwrap()),
        Box::new(StatisticalDiscreteGusts::new(scales(), settings, 300.0, 1).unwrap()),
    ];
    for m in models.iter_mut() {
        let a = m.step(0.0, 300.0, 0.02);
        let b = m.step(0.0, 300.0, 0.02);
        assert_eq!((a.u_m_s, a.v_m_s, a.w_m_s, a.p_rad_s), (b.u_m_s, b.v_m_s, b.w_m_s, b.p_rad_s));
        for (v, h, dt) in [
            (f64::NAN, 300.0, 0.02),
            (77.0, f64::NAN, 0.02),
            (77.0, 300.0, f64::NAN),
            (-5.0, 300.0, 0.02),
            (77.0, 300.0, 0.0),
        ] {
            let g = m.step(v, h, dt);
            for x in [g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s] {
                assert!(x.is_finite(), "{v} {h} {dt}: {g:?}");
            }
        }
    }
    assert!(MilTurbulence::new(SpectrumForm::Dryden, scales(), settings, -1.0, 300.0, 0.02, 1).is_err());
    assert!(MilTurbulence::new(SpectrumForm::Dryden, scales(), settings, 77.0, 300.0, 0.0, 1).is_err());
    let bad = TimeDomainSettings { kurtosis: 2.0, ..settings };
    assert!(M1::new(scales(), bad, 77.0, 300.0, 0.02, 1).is_err());
}

/// Same seed, same bits; different seed, different numbers.
#[test]
fn reproducible() {
    let s = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let run = |seed| {
        let mut m = M1::new(scales(), s, V, 300.0, 0.02, seed).unwrap();
        (0..1000).map(|_| m.step(V, 300.0, 0.02).u_m_s.to_bits()).collect::<Vec<u64>>()
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4), run(5));
}

/// The SDG element transform integrates to the element's moments: ĝ(0) = ∫g = 1.5H and
/// (Parseval) ∫₀^∞|ĝ|²dΩ = π∫g² = (5/6)πH; the Campbell PSD integrates to σ² = 1.
#[test]
fn sdg_spectrum_is_consistent_with_campbell() {
    use squall::turbulence::{sdg_element_transform, sdg_unit_psd};
    let h = 40.0;
    assert!((sdg_element_transform(0.0, h).re - 60.0).abs() < 1e-9);
    let parseval = integrate_0_inf(|om| sdg_element_transform(om, h).norm_sqr());
    assert!((parseval / (5.0 / 6.0 * std::f64::consts::PI * h) - 1.0).abs() < 1e-5, "{parseval}");
    let cal = SdgCalibration::for_kurtosis(5.0).unwrap();
    let var = integrate_0_inf(|om| sdg_unit_psd(&cal, 300.0, om));
    assert!((var - 1.0).abs() < 1e-5, "{var}");
}

/// M2's measured PSD follows Campbell's PSD per octave over 0.1 ≤ ΩL ≤ 10: the trains
/// are strongly non-Gaussian, so the Welch scatter is not the Gaussian one; the band SE
/// comes from 8 disjoint sub-record estimates (t-test at 4 SE).
#[test]
fn sdg_psd_follows_campbell() {
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let dt = 0.2;
    let n = 1 << 21;
    let mut m = StatisticalDiscreteGusts::new(scales(), settings, 300.0, 31).unwrap();
    let w: Vec<f64> = (0..n).map(|_| m.step(V, 300.0, dt).w_m_s).collect();
    let seg = 1 << 12;
    let l = 150.0;
    let f0 = 0.1 * V / (2.0 * std::f64::consts::PI * l);
    // Replicates: 8 disjoint sub-records, each its own Welch estimate.
    let chunk = n / 8;
    let ests: Vec<_> = (0..8)
        .map(|i| welch_psd(&w[i * chunk..(i + 1) * chunk], 1.0 / dt, seg, seg / 2, Window::Hann).unwrap())
        .collect();
    let mut f_lo = f0;
    while f_lo < 100.0 * f0 * (1.0 - 1e-9) {
        let f_hi = (2.0 * f_lo).min(100.0 * f0);
        let vals: Vec<f64> = ests.iter().map(|p| p.band_mean(f_lo, f_hi).0).collect();
        let mo = Moments::of(&vals).unwrap();
        let freqs: Vec<f64> = ests[0].frequencies_hz.iter().copied().filter(|f| *f >= f_lo && *f < f_hi).collect();
        // Theory with the aliasing of the sampled process folded in (the ramps' corners give
        // an Ω⁻⁴ tail that folds back noticeably at f_s = 5 Hz).
        let aliased = |f: f64| {
            sampled_model_psd_per_hz(TurbulenceKind::M2, Component::W, &scales(), &settings, V, f, dt).unwrap()
        };
        let th = freqs.iter().map(|f| aliased(*f)).sum::<f64>() / freqs.len() as f64;
        let se = (mo.sample_variance() / 8.0).sqrt();
        assert!((mo.mean - th).abs() < 4.0 * se, "band {f_lo:.4}: {} vs {th} (SE {se})", mo.mean);
        assert!(se < 0.1 * th, "band {f_lo:.4}: SE {se} too large for a meaningful test");
        f_lo = f_hi;
    }
}

/// Intensities and scales follow the height while flying: after a climb from 20 m to
/// 300 m (MIL-F-8785C moderate; σ and L change, so the filters retune with the variance-
/// preserving state map), the ensemble variance of each velocity over 2000 seeds is the
/// profile's σ²(300 m) at once. SE of a variance from 2000 Gaussian draws: √(2/2000) =
/// 3.2 % → bound 4 SE = 12.6 %.
#[test]
fn intensities_follow_height_without_a_variance_jump() {
    use squall::profile::{MilF8785c, Severity, SpectrumForm, TurbulenceProfile};
    let mil = MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden);
    let runs = 2000;
    let (mut su, mut sw) = (0.0, 0.0);
    for seed in 0..runs {
        let mut m = M1::new(mil, TimeDomainSettings::default(), V, 20.0, 0.02, seed).unwrap();
        for k in 0..50 {
            m.step(V, 20.0 + k as f64 * 5.6, 0.02);
        }
        let g = m.step(V, 300.0, 0.02);
        su += g.u_m_s * g.u_m_s;
        sw += g.w_m_s * g.w_m_s;
    }
    let want = mil.at_height(300.0);
    let ru = su / runs as f64 / want.sigma_u_m_s.powi(2);
    let rw = sw / runs as f64 / want.sigma_w_m_s.powi(2);
    assert!((ru - 1.0).abs() < 0.126, "u variance ratio {ru}");
    assert!((rw - 1.0).abs() < 0.126, "w variance ratio {rw}");
}

/// Batch means of per-batch statistics: the record is cut into 32 consecutive batches;
/// for each, the variance and kurtosis about zero (the trains have mean zero) are computed;
/// the standard error of the whole-record statistic is the batch spread / √32 (honest for
/// correlated, patchy records as long as a batch is many correlation lengths).
fn batch_moments(x: &[f64]) -> ((f64, f64), (f64, f64)) {
    let batches = 32;
    let per = x.len() / batches;
    let (mut vars, mut kurts) = (Vec::new(), Vec::new());
    for b in 0..batches {
        let s = &x[b * per..(b + 1) * per];
        let m2 = s.iter().map(|v| v * v).sum::<f64>() / per as f64;
        let m4 = s.iter().map(|v| v.powi(4)).sum::<f64>() / per as f64;
        vars.push(m2);
        kurts.push(m4 / (m2 * m2));
    }
    let mean_se = |xs: &[f64]| {
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt();
        (m, sd / (xs.len() as f64).sqrt())
    };
    (mean_se(&vars), mean_se(&kurts))
}

/// M2's rotary gusts (default gradient trains): p, q and r have the paper's kurtosis 5
/// (within ±0.3) and the MIL-F-8785C Dryden variances of the same σ, L and span. Fixed
/// seed, 2^21 steps of 15.4 m (3.2e7 m, ≥ 1e5 lengths L_w); each check is at 4 batch-means
/// standard errors, and the SE must be small enough that 4 SE resolves the requirement
/// (kurtosis ±0.3, variance ±5 %).
#[test]
fn sdg_rotary_gusts_have_kurtosis_5_and_mil_variances() {
    use squall::turbulence::sdg_rotary_reference;
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let dt = 0.2;
    let n = 1 << 21;
    let mut m = StatisticalDiscreteGusts::new(scales(), settings, 300.0, 77).unwrap();
    let r = record(&mut m, n, dt);
    assert_eq!(m.dropped_gusts(), 0);
    for c in [Component::P, Component::Q, Component::R] {
        let want = sdg_rotary_reference(c, &scales(), B).unwrap().variance_rad2_s2;
        let ((var, se_v), (kurt, se_k)) = batch_moments(&series(&r, c));
        let (rv, se_rv) = (var / want, se_v / want);
        println!("{c:?}: variance/MIL {rv:.4} ± {se_rv:.4}, kurtosis {kurt:.3} ± {se_k:.3}");
        assert!((rv - 1.0).abs() < 4.0 * se_rv, "{c:?}: variance/MIL {rv} ± {se_rv}");
        assert!(4.0 * se_rv < 0.05, "{c:?}: variance SE {se_rv} too large to resolve 5 %");
        assert!((kurt - 5.0).abs() < 4.0 * se_k, "{c:?}: kurtosis {kurt} ± {se_k}");
        assert!(4.0 * se_k <= 0.3, "{c:?}: kurtosis SE {se_k} too large to resolve ±0.3");
    }
}

/// The paper's wingtip construction, kept as an option, behaves as its theory says: the
/// difference of two independent kurtosis-5 trains has kurtosis 4 and variance 2σ²/b²
/// (here 5–7 times MIL's) — the reason it is not the default. Same record and SE rule as
/// above.
#[test]
fn sdg_paper_wingtip_option_has_halved_excess_kurtosis() {
    use squall::turbulence::{SdgRotary, sdg_rotary_reference};
    let settings =
        TimeDomainSettings { kurtosis: 5.0, sdg_rotary: SdgRotary::PaperWingtips, ..TimeDomainSettings::default() };
    let dt = 0.2;
    let n = 1 << 21;
    let mut m = StatisticalDiscreteGusts::new(scales(), settings, 300.0, 77).unwrap();
    let r = record(&mut m, n, dt);
    for (c, sigma) in [(Component::P, 1.3), (Component::R, 2.0)] {
        let want = 2.0 * sigma * sigma / (B * B);
        let ((var, se_v), (kurt, se_k)) = batch_moments(&series(&r, c));
        println!(
            "paper {c:?}: variance/(2σ²/b²) {:.4} ± {:.4}, kurtosis {kurt:.3} ± {se_k:.3}",
            var / want,
            se_v / want
        );
        assert!((var / want - 1.0).abs() < 4.0 * se_v / want, "{c:?}: variance {var} vs 2σ²/b² {want}");
        assert!((kurt - 4.0).abs() < 4.0 * se_k && 4.0 * se_k < 0.3, "{c:?}: kurtosis {kurt} ± {se_k}");
        let mil = sdg_rotary_reference(c, &scales(), B).unwrap().variance_rad2_s2;
        assert!(var / mil > 3.0, "{c:?}: wingtip variance only {} × MIL", var / mil);
    }
}

/// The closed-form MIL rate variances behind the rotary trains equal the numerical
/// integrals of the Dryden spectra (`Spectra1d::variance`), and each rotary calibration
/// has unit variance and the asked kurtosis by Campbell's theorem, and its Campbell PSD
/// integrates to 1.
#[test]
fn sdg_rotary_references_and_calibrations_are_exact() {
    use squall::turbulence::{SdgRotaryCalibration, sdg_rotary_reference};
    for (sc, b) in [
        (scales(), B),
        (TurbulenceScales::isotropic(1.0, 30.0).unwrap(), 60.0),
        (scales(), std::f64::consts::PI * 150.0 / 4.0),
    ] {
        let sp = Spectra1d::dryden(sc, b);
        for c in [Component::P, Component::Q, Component::R] {
            let r = sdg_rotary_reference(c, &sc, b).unwrap();
            let num = sp.variance(c);
            assert!((r.variance_rad2_s2 / num - 1.0).abs() < 1e-6, "{c:?} b = {b}: {} vs {num}", r.variance_rad2_s2);
            for k in [4.0, 5.0, 7.5] {
                let cal = SdgRotaryCalibration::new(k, r.separation_m, r.length_scale_m).unwrap();
                let (var, kurt) = cal.moments();
                assert!((var - 1.0).abs() < 1e-12 && (kurt - k).abs() < 1e-12, "{c:?}: {var} {kurt}");
            }
            let cal = SdgRotaryCalibration::new(5.0, r.separation_m, r.length_scale_m).unwrap();
            let var = integrate_0_inf(|om| cal.unit_psd(r.length_scale_m, om));
            assert!((var - 1.0).abs() < 1e-5, "{c:?}: PSD integrates to {var}");
        }
    }
    assert!(sdg_rotary_reference(Component::W, &scales(), B).is_none());
    assert!(SdgRotaryCalibration::new(3.0, 10.0, 100.0).is_err());
    assert!(SdgRotaryCalibration::new(5.0, 0.0, 100.0).is_err());
}

/// Steps far longer than the gusts are exact, not lossy: with L = 1 mm and 77 m per step
/// (77 000 L) no gust is dropped and the samples (independent at this spacing) have
/// variance σ² — SE of a variance from n independent samples of kurtosis 5: σ²√(4/n),
/// 4 SE bound with n = 40 000: 4 %.
#[test]
fn sdg_with_tiny_gusts_is_exact_at_long_steps() {
    let s = TurbulenceScales::isotropic(1.0, 1e-3).unwrap();
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let mut m = StatisticalDiscreteGusts::new(s, settings, 100.0, 1).unwrap();
    let n = 40_000;
    let w: Vec<f64> = (0..n).map(|_| m.step(V, 100.0, 1.0).w_m_s).collect();
    assert_eq!(m.dropped_gusts(), 0);
    let var = w.iter().map(|x| x * x).sum::<f64>() / n as f64;
    let se = (4.0 / n as f64).sqrt();
    assert!((var - 1.0).abs() < 4.0 * se, "variance {var} (SE {se})");
}

/// M1's start: the first sample (one 0.02 s step after construction) over 40 000 seeds has
/// the stationary variance and kurtosis of u, v, w and p. Each filter state starts from
/// its stationary covariance and the σ(t) modulator's filters from theirs, so the sample
/// is `σ m z` with z ~ N(0, 1) and `m² = χ²₃/3` (kurtosis 5, n = 3, c = 1): `E x² = σ²`,
/// kurtosis `3 E m⁴ = 5`. A start without the modulation (m = 1) has kurtosis 3, an
/// unmodulated or too-wide state the wrong variance. Tolerances, 4 SE for N = 40 000 (unit
/// σ): `var(x²) = E x⁴ − 1 = 4`, SE 0.010; kurtosis by the delta method,
/// `var(k̂) ≈ [var(x⁴) − 4 E x⁴ cov(x⁴, x²) + 4 (E x⁴)² var(x²)]/N` with `E x⁶ = 15 E m⁶ =
/// 175/3` and `E x⁸ = 105 E m⁸ = 1225`: `(1200 − 1066.7 + 400)/N`, SE 0.115.
#[test]
fn m1_starts_from_the_stationary_distribution() {
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let n = 40_000u64;
    let s = scales();
    let sigma_p = mil_filter_variance(false, Component::P, &s, V, B).unwrap().sqrt();
    let sig = [s.sigma_u_m_s, s.sigma_v_m_s, s.sigma_w_m_s, sigma_p];
    let mut m2 = [0.0; 4];
    let mut m4 = [0.0; 4];
    for seed in 0..n {
        let mut m = M1::new(s, settings, V, 300.0, 0.02, seed).unwrap();
        let g = m.step(V, 300.0, 0.02);
        for (i, x) in [g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s].iter().enumerate() {
            let z = x / sig[i];
            m2[i] += z * z / n as f64;
            m4[i] += z.powi(4) / n as f64;
        }
    }
    let (se_var, se_kurt) = ((4.0 / n as f64).sqrt(), ((1200.0 - 3200.0 / 3.0 + 400.0) / n as f64).sqrt());
    for (i, c) in ["u", "v", "w", "p"].iter().enumerate() {
        let kurt = m4[i] / (m2[i] * m2[i]);
        eprintln!("M1 start {c}: variance {:.4} σ², kurtosis {kurt:.3}", m2[i]);
        assert!((m2[i] - 1.0).abs() < 4.0 * se_var, "{c}: start variance {} σ² (SE {se_var:.3})", m2[i]);
        assert!((kurt - 5.0).abs() < 4.0 * se_kurt, "{c}: start kurtosis {kurt} (SE {se_kurt:.3})");
    }
}

/// Steps formed from a recorded time column (t_k = k·0.05 s, Δt_k = t_k − t_{k−1}, which
/// differ from 0.05 in the last bits) fly the same turbulence as the exact constant step:
/// a step within rounding of the tuned one does not retune the filters or the σ(t)
/// modulator. Before that rule every rounded step retuned, and the two M1 records parted
/// beyond 1e-12 m/s at the fourth step and kept drifting. Checked for M1 with
/// kurtosis 5 and for MIL Dryden, to 1e-12 m/s (and rad/s) over 2000 steps.
#[test]
fn steps_from_a_time_column_fly_the_same_turbulence_as_the_exact_step() {
    let s = scales();
    let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
    let dt = 0.05;
    let steps: Vec<f64> = (1..=2000).map(|k| k as f64 * dt - (k - 1) as f64 * dt).collect();
    assert!(steps.iter().any(|&d| d != dt), "the time column must carry rounding for this test to mean anything");
    let gusts = |g: GustSample| [g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s];
    let mut exact = M1::new(s, settings, V, 300.0, dt, 3).unwrap();
    let mut column = M1::new(s, settings, V, 300.0, dt, 3).unwrap();
    let mut mil_exact = MilTurbulence::new(SpectrumForm::Dryden, s, settings, V, 300.0, dt, 3).unwrap();
    let mut mil_column = MilTurbulence::new(SpectrumForm::Dryden, s, settings, V, 300.0, dt, 3).unwrap();
    for (k, &d) in steps.iter().enumerate() {
        let (a, b) = (gusts(exact.step(V, 300.0, dt)), gusts(column.step(V, 300.0, d)));
        let (c, e) =
            (gusts(mil_exact.try_step(V, 300.0, dt).unwrap()), gusts(mil_column.try_step(V, 300.0, d).unwrap()));
        for i in 0..6 {
            assert!((a[i] - b[i]).abs() < 1e-12, "M1 step {k}, output {i}: {} vs {}", a[i], b[i]);
            assert!((c[i] - e[i]).abs() < 1e-12, "MIL step {k}, output {i}: {} vs {}", c[i], e[i]);
        }
    }
}

/// One model enum, one name each: the serde name (scenario files) is `name()`, `str::parse`
/// takes it and the aliases (`sdg` for M2) and nothing else, and only M3 and M4 are not
/// time-domain models (their `build` is an error naming `squall box`).
#[test]
fn each_turbulence_model_has_one_name_everywhere() {
    use squall::turbulence::TurbulenceKind;
    #[derive(serde::Deserialize)]
    struct Key {
        model: TurbulenceKind,
    }
    let read = |name: &str| toml::from_str::<Key>(&format!("model = \"{name}\"")).map(|k| k.model);
    for k in TurbulenceKind::ALL {
        assert_eq!(toml::Value::try_from(k).unwrap(), toml::Value::String(k.name().into()), "{k:?}");
        assert_eq!(k.name().parse::<TurbulenceKind>().unwrap(), k);
        assert_eq!(read(k.name()).unwrap(), k);
        for a in k.aliases() {
            assert_eq!(a.parse::<TurbulenceKind>().unwrap(), k);
            assert_eq!(read(a).unwrap(), k);
        }
        assert_eq!(k.is_time_domain(), !matches!(k, TurbulenceKind::M3 | TurbulenceKind::M4));
    }
    assert_eq!("sdg".parse::<TurbulenceKind>().unwrap(), TurbulenceKind::M2);
    let e = "m5".parse::<TurbulenceKind>().unwrap_err().to_string();
    assert!(e.contains("m1, m2, m3, m4, dryden, von-karman"), "{e}");
    let e = TurbulenceKind::M4
        .build(squall::turbulence::Intensity::Fixed(scales()), TimeDomainSettings::default(), 77.0, 300.0, 0.01, 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("M4 is a 3-D spectral box") && e.contains("squall box"), "{e}");
}
