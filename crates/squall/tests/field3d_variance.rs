//! 3-D spectral boxes M3/M4 (docs/models.md §2.1), their variances: odd and degenerate
//! grids, the low-wavenumber correction, the Dryden and von Kármán spectra, the study's box
//! and the intensity it is flown at, and a box carried by the mean wind. (The factor, the
//! synthesis and the sampler are in tests/field3d.rs.)

use squall::Vec3;
use squall::field3d::{BoxComponents, BoxField, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection};
use squall::stats::Moments;
use std::sync::Arc;

mod support;
use support::spec;

/// Odd and degenerate grids (N3 odd: no Nyquist plane; N3 = 2: no interior planes; N2
/// odd): the in-place half-spectrum layout must give each component its expected variance
/// and lag-one covariance. L = 30 m on a 20 m grid spreads the energy over many modes, so
/// the per-seed statistics are close to normal (with L = 100 m a few modes near k = 0
/// carry most of w's energy, the per-seed variance is χ²-skewed — median 1.02 against a
/// mean of 1.14 — and a 24-seed t statistic is badly calibrated: 3000 seeds there give
/// z = 0.9). 24 seeds; each statistic within 4 standard errors of the 24-seed mean
/// (t on 23 degrees of freedom, P(|t| > 4) ≈ 6e-4 per check, 36 checks).
#[test]
fn odd_and_degenerate_grids_have_the_expected_covariance() {
    for n in [[32, 15, 9], [24, 16, 2], [16, 9, 7]] {
        for comp in [BoxComponents::Correlated, BoxComponents::Uncorrelated] {
            let s = BoxSpec { n, ..spec([8, 8, 8], 20.0, 30.0, comp) };
            let plan = BoxPlan::new(s).unwrap();
            for c in 0..3 {
                let want_var = plan.expected_covariance(c, c, [0.0; 3]);
                let want_lag = plan.expected_covariance(c, c, [20.0, 0.0, 0.0]);
                let (mut vars, mut lags) = (Vec::new(), Vec::new());
                for seed in 0..24 {
                    let b = plan.realise(seed);
                    let (mut v, mut l) = (0.0, 0.0);
                    for i1 in 0..n[0] {
                        for i2 in 0..n[1] {
                            for i3 in 0..n[2] {
                                let x = b.get(c, i1, i2, i3) as f64;
                                v += x * x;
                                l += x * b.get(c, (i1 + 1) % n[0], i2, i3) as f64;
                            }
                        }
                    }
                    let np = (n[0] * n[1] * n[2]) as f64;
                    vars.push(v / np);
                    lags.push(l / np);
                }
                for (name, xs, want) in [("variance", &vars, want_var), ("lag-1 covariance", &lags, want_lag)] {
                    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
                    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt();
                    let se = sd / (xs.len() as f64).sqrt();
                    assert!(
                        (mean - want).abs() < 4.0 * se,
                        "{n:?} {comp:?} component {c} {name}: {mean} vs expected {want} (SE {se})"
                    );
                }
            }
        }
    }
}

/// Mean square about zero of each component of a box's realisations for `seeds` seeds,
/// against the plan's exact expectation, within 4 standard errors (as `captured_variance`).
fn variances_match_expectation(plan: &BoxPlan, seeds: u64, what: &str) {
    for c in 0..3 {
        let want = plan.expected_covariance(c, c, [0.0; 3]);
        let vars: Vec<f64> = (0..seeds)
            .map(|seed| {
                let b = plan.realise(seed);
                let x = b.component(c);
                x.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / x.len() as f64
            })
            .collect();
        let m = Moments::of(&vars).unwrap();
        let se = (m.sample_variance() / seeds as f64).sqrt();
        eprintln!("{what} c{c}: {:.4} vs {want:.4} ± {se:.4}", m.mean);
        assert!((m.mean - want).abs() < 4.0 * se.max(1e-3 * want), "{what} c{c}: {} vs {want} (SE {se})", m.mean);
    }
}

/// The low-wavenumber correction: boxes narrow across (64 × 64 × N3, Δ = 20 m, L = 300 m,
/// so N3 = 8 is 160 m ≈ L/2 thick) get the band-limited variance of a wide box whatever
/// their width, where the plain midpoint rule is far off (w: 2.57 σ² at N3 = 8, 1.42 at
/// 16). The reference is the plain synthesis on a 256³ box (5120 m ≈ 17 L wide, same Δ,
/// so the same band), 0.9191 σ²; measured with the correction: 0.9183–0.9188 for
/// N3 = 8–32 (±1 % asserted). Realisations of a corrected narrow box (M4 and M3) have the
/// corrected expectation.
#[test]
fn low_wavenumber_correction_makes_narrow_boxes_right() {
    let wide = BoxPlan::new(spec([256, 256, 256], 20.0, 300.0, BoxComponents::Correlated)).unwrap();
    let reference = wide.expected_covariance(0, 0, [0.0; 3]);
    assert!((reference - 0.9191).abs() < 5e-4, "wide-box reference {reference}");
    for n3 in [8usize, 16, 32] {
        let plain = BoxSpec { n: [64, 64, n3], ..spec([64, 64, 64], 20.0, 300.0, BoxComponents::Correlated) };
        let corrected = BoxSpec { low_wavenumber_correction: LowWavenumberCorrection::On, ..plain };
        let (p, q) = (BoxPlan::new(plain).unwrap(), BoxPlan::new(corrected).unwrap());
        let worst_plain =
            (0..3).map(|c| (p.expected_covariance(c, c, [0.0; 3]) / reference - 1.0).abs()).fold(0.0, f64::max);
        assert!(worst_plain > 0.05, "N3 {n3}: the plain box is already right ({worst_plain})");
        for c in 0..3 {
            let v = q.expected_covariance(c, c, [0.0; 3]);
            assert!((v / reference - 1.0).abs() < 0.01, "N3 {n3} c{c}: corrected {v} vs {reference}");
        }
    }
    for comp in [BoxComponents::Correlated, BoxComponents::Uncorrelated] {
        let s = BoxSpec {
            n: [64, 64, 16],
            low_wavenumber_correction: LowWavenumberCorrection::On,
            ..spec([64, 64, 64], 20.0, 300.0, comp)
        };
        variances_match_expectation(&BoxPlan::new(s).unwrap(), 16, &format!("corrected 64×64×16 {comp:?}"));
    }
}

/// The 1-D spectra of both energy spectra equal the tensor Φ_ii integrated over k2 and k3
/// (numerical quadrature in polar coordinates, `F11 = ∫ 2πρ E/(4πk⁴) ρ² dρ`,
/// `F22 = ∫ 2πρ E/(4πk⁴)(k1² + ρ²/2) dρ`), von Kármán also equals the reference values of
/// docs/verification.md, check 3 (σ = L = 1), both E integrate to 1.5 σ², and a Dryden box has its
/// exact expected variance.
#[test]
fn dryden_and_von_karman_spectra() {
    use squall::field3d::{energy_spectrum, one_dimensional_spectra};
    // log-spaced trapezoid on ρ = e^u
    let quad = |f: &dyn Fn(f64) -> f64| {
        let (a, b, n) = (-16.0f64, 16.0f64, 40_000);
        let h = (b - a) / n as f64;
        (0..=n)
            .map(|i| {
                let rho = (a + i as f64 * h).exp();
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                w * f(rho) * rho
            })
            .sum::<f64>()
            * h
    };
    for spectrum in [BoxSpectrum::VonKarman, BoxSpectrum::Dryden] {
        let total = quad(&|k| energy_spectrum(spectrum, k, 1.3, 250.0));
        assert!((total / (1.5 * 1.3 * 1.3) - 1.0).abs() < 1e-5, "{spectrum:?}: ∫E = {total}");
        for k1 in [0.0, 0.05, 0.1, 0.3, 1.0] {
            let phi = |rho: f64| {
                let kk2 = k1 * k1 + rho * rho;
                energy_spectrum(spectrum, kk2.sqrt(), 1.0, 1.0) / (4.0 * std::f64::consts::PI * kk2 * kk2)
            };
            let f11 = quad(&|rho| 2.0 * std::f64::consts::PI * rho * phi(rho) * rho * rho);
            let f22 = quad(&|rho| 2.0 * std::f64::consts::PI * rho * phi(rho) * (k1 * k1 + rho * rho / 2.0));
            let (a11, a22) = one_dimensional_spectra(spectrum, k1, 1.0, 1.0);
            assert!((f11 / a11 - 1.0).abs() < 1e-6, "{spectrum:?} F11({k1}): {f11} vs {a11}");
            assert!((f22 / a22 - 1.0).abs() < 1e-6, "{spectrum:?} F22({k1}): {f22} vs {a22}");
        }
    }
    for (k1, f11, f22) in
        [(0.0, 2.0, 1.0), (0.05, 1.746083, 1.091806), (0.3, 0.378556, 0.461939), (1.0, 0.056802, 0.075076)]
    {
        let (a, b) = one_dimensional_spectra(BoxSpectrum::VonKarman, k1, 1.0, 1.0);
        assert!((a - f11).abs() < 2e-6 && (b - f22).abs() < 2e-6, "von Kármán at {k1}: {a}, {b}");
    }
    let s = BoxSpec { spectrum: BoxSpectrum::Dryden, ..spec([64, 64, 32], 20.0, 300.0, BoxComponents::Correlated) };
    variances_match_expectation(&BoxPlan::new(s).unwrap(), 16, "Dryden 64×64×32 M4");
}

/// The turbulence study's box with default options (the scenarios' 4096 × 32 × 32 at
/// Δ = 10 m for L = 300 m: 320 m ≈ L across). Without the correction it would hold
/// u 0.38, v 3.6, w 3.6 σ² (the midpoint rule on cells wide compared with |k|); `Auto`
/// must correct it, and then (a) the fraction of σ² it reports equals the band-limited
/// fraction of a wide box of the same spacing (256³, 2560 m ≈ 8.5 L across, corrected;
/// within 2 %) and is ≥ 0.85, (b) the auto rule leaves alone a box that needs nothing
/// (the 256³ box), and (c) the mean variance of each component over six seeds is
/// within 10 % of σ² × the reported fraction (single seeds scatter by ≈ 8 %: a 320 m
/// box holds few of the scales near L across, so the 10 % bound is ≈ 2.7 standard errors
/// of the six-seed mean).
#[test]
fn the_study_box_holds_the_variance_it_reports() {
    let study = BoxSpec {
        n: [4096, 32, 32],
        low_wavenumber_correction: LowWavenumberCorrection::Auto,
        ..spec([4096, 32, 32], 10.0, 300.0, BoxComponents::Correlated)
    };
    let plan = BoxPlan::new(study).unwrap();
    assert!(plan.low_wavenumber_corrected(), "auto must correct a box 320 m across for L = 300 m");
    let frac = plan.captured_fractions();
    let plain = BoxPlan::new(BoxSpec { low_wavenumber_correction: LowWavenumberCorrection::Off, ..study })
        .unwrap()
        .captured_fractions();
    assert!(plain[1] > 2.0 && plain[0] < 0.5, "uncorrected fractions {plain:?}");
    let wide =
        BoxPlan::new(BoxSpec { n: [256, 256, 256], low_wavenumber_correction: LowWavenumberCorrection::On, ..study })
            .unwrap()
            .captured_fractions();
    let wide_auto = BoxPlan::new(BoxSpec { n: [256, 256, 256], ..study }).unwrap();
    assert!(!wide_auto.low_wavenumber_corrected(), "auto corrected a box 8.5 L across");
    for c in 0..3 {
        assert!(frac[c] >= 0.85, "component {c}: fraction {}", frac[c]);
        assert!((frac[c] / wide[c] - 1.0).abs() < 0.02, "component {c}: {} vs wide {}", frac[c], wide[c]);
    }
    let seeds = 6;
    let mut mean = [0.0; 3];
    for sd in 1..=seeds {
        let b = plan.realise(sd);
        for (c, m) in mean.iter_mut().enumerate() {
            *m += b.component(c).iter().map(|v| (*v as f64).powi(2)).sum::<f64>()
                / b.component(c).len() as f64
                / seeds as f64;
        }
    }
    for c in 0..3 {
        assert!(
            (mean[c] / frac[c] - 1.0).abs() < 0.1,
            "component {c}: mean variance {} vs fraction {}",
            mean[c],
            frac[c]
        );
    }
}

/// The study's box as the simulator flies it in zone 7: a 3° glide path at 70 m/s from
/// 600 m to 10 m, the box (scenario defaults: 4096×32×32 at 10 m, L = 300 m, default
/// options) scaled by ESDU 85020 σ(h) for 8 m/s at 10 m (z0 = 0.03 m, 43.7°), sampled
/// through the 747's four-point model, without σ(t) patchiness. The body-axis gusts' SD
/// over the path, averaged over eight seeds, is within 15 % of the mean ESDU σ along the
/// path for u, v and w (the paper's comparison of M1 with M3/M4 needs the same intensity).
/// Measured: flown/intended 0.99, 1.00, 0.93 (u, v, w); with the correction off the same
/// flight fails (u 0.60 m/s against 0.95).
#[test]
fn the_study_box_flies_at_the_intended_intensity() {
    use squall::coupling::{AircraftKinematics, FourPointGeometry};
    use squall::field3d::{BoxGusts, HeightScaledBox};
    use squall::profile::{Esdu85020, TurbulenceProfile};
    let study = BoxSpec {
        low_wavenumber_correction: LowWavenumberCorrection::Auto,
        ..spec([4096, 32, 32], 10.0, 300.0, BoxComponents::Correlated)
    };
    let plan = BoxPlan::new(study).unwrap();
    let esdu = Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).unwrap();
    let (v, gamma, dt) = (70.0, 3f64.to_radians(), 0.05);
    let steps = ((590.0 / gamma.tan()) / v / dt) as usize;
    let seeds = 8;
    let (mut flown, mut intended) = ([0.0; 3], [0.0; 3]);
    for seed in 1..=seeds {
        let start = Vec3::new(0.0, 0.0, -600.0);
        let field = HeightScaledBox { field: BoxField::new(Arc::new(plan.realise(seed)), start), profile: esdu };
        let geometry = FourPointGeometry::new(0.0, 59.64 / 2.0, 32.5).unwrap();
        let mut gusts = BoxGusts::new(field, geometry, 3.0, 60.0, dt, seed).unwrap();
        let mut m: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        for i in 0..steps {
            let t = i as f64 * dt;
            let kin = AircraftKinematics {
                position_ned_m: start + Vec3::new(v * t, 0.0, v * gamma.tan() * t),
                velocity_ned_m_s: Vec3::new(v, 0.0, v * gamma.tan()),
                dcm_ned_to_body: squall::Mat3::identity(),
                body_rates_rad_s: Vec3::zeros(),
            };
            let g = gusts.step(&kin, t, dt);
            let s = esdu.at_height(-kin.position_ned_m.z).sigmas_m_s();
            for c in 0..3 {
                m[c].push(g.wind_body_m_s[c]);
                intended[c] += s[c] / (steps * seeds as usize) as f64;
            }
        }
        for c in 0..3 {
            flown[c] += Moments::of(&m[c]).unwrap().std_dev() / seeds as f64;
        }
    }
    for c in 0..3 {
        assert!(
            (flown[c] / intended[c] - 1.0).abs() < 0.15,
            "component {c}: flown {} vs intended {}",
            flown[c],
            intended[c]
        );
    }
}

/// The box is frozen in the air: carried by an 8 m/s mean wind, a probe fixed in the
/// ground sees the turbulence pass (its SD over 20 minutes, 9.6 km of box, is that of the
/// box, ≈ σ: between 0.5σ and 1.5σ for one seed), while a probe drifting with the mean wind
/// sees the same eddy all along (SD < 0.1σ; exactly constant up to the rounding of the
/// summed offset).
#[test]
fn a_carried_box_passes_a_fixed_probe_and_moves_with_a_drifting_one() {
    use squall::coupling::{AircraftKinematics, FourPointGeometry};
    use squall::field::SteadyWind;
    use squall::field3d::BoxGusts;
    let plan = BoxPlan::new(BoxSpec {
        low_wavenumber_correction: LowWavenumberCorrection::Auto,
        ..spec([1024, 32, 32], 10.0, 300.0, BoxComponents::Correlated)
    })
    .unwrap();
    let boxed = Arc::new(plan.realise(3));
    let wind = Vec3::new(8.0, 0.0, 0.0);
    let geometry = FourPointGeometry::new(0.0, 30.0, 30.0).unwrap();
    let (dt, steps) = (0.5, 2400);
    let sd_of = |drift: bool| {
        let mut g = BoxGusts::new(BoxField::new(boxed.clone(), Vec3::zeros()), geometry, 3.0, 60.0, dt, 1)
            .unwrap()
            .carried_by(Box::new(SteadyWind::new(wind)));
        let mut w = Vec::with_capacity(steps);
        for i in 0..steps {
            let t = i as f64 * dt;
            let p = Vec3::new(100.0, 50.0, -150.0) + if drift { wind * (t + dt) } else { Vec3::zeros() };
            let kin = AircraftKinematics {
                position_ned_m: p,
                velocity_ned_m_s: if drift { wind } else { Vec3::zeros() },
                dcm_ned_to_body: squall::Mat3::identity(),
                body_rates_rad_s: Vec3::zeros(),
            };
            w.push(g.step(&kin, t, dt).wind_body_m_s[2]);
        }
        Moments::of(&w).unwrap().std_dev()
    };
    let (fixed, drifting) = (sd_of(false), sd_of(true));
    assert!((0.5..1.5).contains(&fixed), "fixed probe SD {fixed}");
    assert!(drifting < 0.1, "drifting probe SD {drifting}");
}
