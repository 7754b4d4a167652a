//! Unit tests of the shaping filters and their discretisation.

use super::*;
use crate::profile::TurbulenceScales;
use crate::rng::stream;
use crate::spectra::{Component, Spectra1d, integrate_0_inf};
use std::f64::consts::PI;

fn ss(tf: TransferFunction) -> StateSpace {
    StateSpace::from_transfer_function(tf.num(), tf.den()).unwrap()
}

/// docs/verification.md, check 9: Lyapunov variance of the Dryden filters with unit σ is 1; the u AR(1)
/// coefficients at V = 77 m/s, L = 300 m, Δt = 0.02 s are a = 0.99487982 and
/// gain 0.10106505.
#[test]
fn dryden_filters_have_unit_variance_and_the_ar1_coefficients() {
    let t = 300.0 / 77.0;
    for f in [tf::dryden_u(t), tf::dryden_vw(t)] {
        assert!((ss(f).output_covariance().unwrap()[(0, 0)] - 1.0).abs() < 1e-12);
    }
    let d = DiscreteShaping::new(&ss(tf::dryden_u(t)), 0.02, Discretisation::Exact).unwrap();
    let c = d.c[0];
    assert_eq!(d.noise_dimension(), 1);
    assert!((d.phi[0] - 0.99487982).abs() < 1e-8);
    // output gain per unit normal = c·g
    assert!(((c * d.g[0]).abs() - 0.10106505).abs() < 1e-8, "{}", c * d.g[0]);
}

/// docs/verification.md, check 14: the von Kármán rational approximations: variances 0.9687 and 0.9623 σ²,
/// PSD ratios to the exact spectra at ΩL = 0.1, 1, 3, 10.
#[test]
fn von_karman_approximations() {
    let (l, v) = (300.0, 77.0);
    let t = l / v;
    let u = ss(tf::von_karman_u(t));
    let w = ss(tf::von_karman_vw(t));
    assert!((u.output_covariance().unwrap()[(0, 0)] - 0.9687).abs() < 1e-3);
    assert!((w.output_covariance().unwrap()[(0, 0)] - 0.9623).abs() < 1e-3);
    let vk = Spectra1d::von_karman(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
    let ratios_u = [1.0011, 1.0069, 0.9698, 1.0180];
    let ratios_w = [1.0030, 1.0058, 0.9835, 0.9742];
    for (k, ol) in [0.1, 1.0, 3.0, 10.0].iter().enumerate() {
        let om = ol / l; // rad/m
        let omega = om * v; // rad/s
        // One-sided temporal PSD per rad/s of a unit-intensity-driven filter: |H|²/π.
        let s_u = u.frequency_response(0, omega).norm_sqr() / PI;
        let s_w = w.frequency_response(0, omega).norm_sqr() / PI;
        let exact_u = vk.psd(Component::U, om) / v;
        let exact_w = vk.psd(Component::W, om) / v;
        assert!((s_u / exact_u - ratios_u[k]).abs() < 1e-3, "u at ΩL = {ol}: {}", s_u / exact_u);
        assert!((s_w / exact_w - ratios_w[k]).abs() < 1e-3, "w at ΩL = {ol}: {}", s_w / exact_w);
    }
}

/// The filters reproduce the MIL spectra exactly: |H(jω)|²/π = Φ(ω/V)/V for u, w, p, q,
/// r, including the shared-noise products for q and r.
#[test]
fn frequency_responses_equal_the_spectra() {
    let (l, v, b) = (250.0, 70.0, 59.64);
    let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), b);
    let t = l / v;
    let cases = [
        (Component::U, tf::dryden_u(t)),
        (Component::W, tf::dryden_vw(t)),
        (Component::P, tf::roll(v, l, b)),
        (Component::Q, tf::rate_of(tf::dryden_vw(t), -1.0, v, 4.0 * b / (PI * v)).unwrap()),
        (Component::R, tf::rate_of(tf::dryden_vw(t), 1.0, v, 3.0 * b / (PI * v)).unwrap()),
    ];
    for (c, f) in cases {
        let s = ss(f);
        for omega in [1e-3, 0.05, 0.3, 1.0, 5.0, 30.0] {
            let got = s.frequency_response(0, omega).norm_sqr() / PI;
            let want = d.psd(c, omega / v) / v;
            assert!((got / want - 1.0).abs() < 1e-10, "{c:?} at ω = {omega}: {got} vs {want}");
        }
        // and the Lyapunov variance equals the spectral integral
        let var = s.output_covariance().unwrap()[(0, 0)];
        let int = integrate_0_inf(|om| d.psd(c, om));
        assert!((var / int - 1.0).abs() < 1e-6, "{c:?}: {var} vs {int}");
    }
}

/// Exact discretisation: the recursion's autocovariance at lag k equals the continuous
/// correlation at kΔt (Dryden u: e^{−x/L}; w: (1 − x/2L)e^{−x/L}, x = VkΔt).
#[test]
fn exact_discretisation_reproduces_the_continuous_correlation() {
    let (l, v, dt) = (300.0, 77.0, 0.05);
    let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
    for (c, f) in [(Component::U, tf::dryden_u(l / v)), (Component::W, tf::dryden_vw(l / v))] {
        let f = DiscreteShaping::new(&ss(f), dt, Discretisation::Exact).unwrap();
        for lag in [0usize, 1, 5, 20, 78, 200] {
            let want = d.correlation(c, v * dt * lag as f64).unwrap();
            let got = f.autocovariance(0, 0, lag);
            assert!((got - want).abs() < 1e-10, "{c:?} lag {lag}: {got} vs {want}");
        }
    }
    // Tustin with noise scaled by √Δt through (I − AΔt/2)⁻¹ keeps the stationary
    // covariance exactly (Φ P Φᵀ − P = h L(AP + PAᵀ)Lᵀ = −Q), but not the correlation
    // at non-zero lags: close, not exact.
    let t = DiscreteShaping::new(&ss(tf::dryden_vw(l / v)), dt, Discretisation::Tustin).unwrap();
    assert!((t.autocovariance(0, 0, 0) - 1.0).abs() < 1e-12);
    let want = d.correlation(Component::W, v * dt * 20.0).unwrap();
    let err = (t.autocovariance(0, 0, 20) - want).abs();
    assert!(err > 1e-7 && err < 1e-2, "Tustin lag-20 error {err}");
}

/// The same, statistically, from a simulated record (and the stationary start): the
/// sample autocorrelation of 2e5 samples is within 4 Bartlett standard errors of the
/// theory (the estimator's bias (1 − k/N) is < 5e-4 here and neglected).
#[test]
fn simulated_record_matches_the_correlation() {
    let (l, v, dt) = (300.0, 77.0, 0.05);
    let mut f = DiscreteShaping::new(&ss(tf::dryden_vw(l / v)), dt, Discretisation::Exact).unwrap();
    let mut rng = stream(11, "filters/test");
    f.initialise_stationary(&mut rng);
    let n = 200_000;
    let x: Vec<f64> = (0..n)
        .map(|_| {
            f.step(&mut rng);
            f.output(0)
        })
        .collect();
    let r = crate::stats::autocorrelation(&x, 100).unwrap();
    let d = Spectra1d::dryden(TurbulenceScales::isotropic(1.0, l).unwrap(), 60.0);
    let rho = |j: i64| d.correlation(Component::W, v * dt * j as f64).unwrap();
    let var0 = r[0];
    // Variance of a Gaussian process's sample variance: (2/N) Σ_j ρ_j² (σ = 1).
    let sum_rho2: f64 = (-2000..=2000).map(|j| rho(j).powi(2)).sum();
    let se_var = (2.0 * sum_rho2 / n as f64).sqrt();
    assert!((var0 - 1.0).abs() < 4.0 * se_var, "variance {var0} (SE {se_var})");
    for lag in [10usize, 40, 100] {
        let se = crate::stats::series::bartlett_standard_error(rho, lag as i64, n, 2000);
        let want = rho(lag as i64);
        let r = r[lag] / var0;
        assert!((r - want).abs() < 4.0 * se, "lag {lag}: {r} vs {want} (SE {se})");
    }
}

/// Retuning keeps a stationary state stationary: the ensemble variance of the output
/// right after a change of time constant stays σ² (and jumps if the state were copied
/// unmapped).
#[test]
fn retuning_keeps_the_variance() {
    let dt = 0.02;
    let (t1, t2) = (2.0, 6.0);
    let mut mapped = 0.0;
    let mut naive = 0.0;
    let runs = 4000;
    for k in 0..runs {
        let mut rng = stream(k, "filters/retune");
        let mut f = DiscreteShaping::new(&ss(tf::dryden_vw(t1)), dt, Discretisation::Exact).unwrap();
        f.initialise_stationary(&mut rng);
        f.step(&mut rng);
        let x_old = f.x;
        f.retune(&ss(tf::dryden_vw(t2)), dt, Discretisation::Exact).unwrap();
        mapped += f.output(0).powi(2);
        let g = DiscreteShaping::new(&ss(tf::dryden_vw(t2)), dt, Discretisation::Exact).unwrap();
        let y: f64 = (0..g.n).map(|j| g.c[j] * x_old[j]).sum();
        naive += y * y;
    }
    let (mapped, naive) = (mapped / runs as f64, naive / runs as f64);
    // SE of a variance estimate from 4000 Gaussian samples: √(2/4000) = 0.022.
    assert!((mapped - 1.0).abs() < 0.09, "mapped variance {mapped}");
    assert!((naive - 1.0).abs() > 0.2, "unmapped copy should jump: {naive}");
}

/// A rate filter's cascade at V = 1e4 m/s, L = 1 m, Δt = 1e-4 s (the MIL-HDBK-1797 von
/// Kármán w with MIL q): its states' variances span 1e20, and the discretised recursion's
/// stationary w and q variances equal the continuous ones (w: σ² after the variance
/// normalisation) to 1e-5 relative — the plain eigen-factor of Q gave w 0.756 σ² here.
#[test]
fn badly_scaled_cascade_keeps_its_variance() {
    let (v, l, dt, b) = (1e4, 1.0, 1e-4, 59.64);
    let t = l / v;
    let raw = FixedStateSpace::from_transfer_function(&tf::von_karman_vw(t)).unwrap();
    let k = 1.0 / raw.to_dynamic().output_covariance().unwrap()[(0, 0)].sqrt();
    let parent = FixedStateSpace::from_transfer_function(&tf::von_karman_vw(t).scaled(k)).unwrap();
    let sys = FixedStateSpace::with_rate_output(&parent, -1.0, v, 4.0 * b / (PI * v)).unwrap();
    let cont = sys.to_dynamic().output_covariance().unwrap();
    let p = sys.to_dynamic().stationary_covariance().unwrap();
    let (lo, hi) = (0..4).map(|i| p[(i, i)]).fold((f64::MAX, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    assert!(hi / lo > 1e19, "the case must stay badly scaled: {}", hi / lo);
    assert!((cont[(0, 0)] - 1.0).abs() < 1e-9);
    let d = DiscreteShaping::from_fixed(&sys, dt, Discretisation::Exact).unwrap();
    for i in 0..2 {
        let got = d.autocovariance(i, i, 0);
        assert!((got / cont[(i, i)] - 1.0).abs() < 1e-5, "output {i}: {got} vs {}", cont[(i, i)]);
    }
}

#[test]
fn bad_filters_are_rejected() {
    assert!(StateSpace::from_transfer_function(&[1.0, 1.0], &[1.0, 1.0]).is_err());
    assert!(StateSpace::from_transfer_function(&[1.0], &[1.0, 0.0]).is_err());
    assert!(DiscreteShaping::new(&ss(tf::dryden_u(1.0)), 0.0, Discretisation::Exact).is_err());
    assert!(DiscreteShaping::new(&ss(tf::dryden_u(1.0)), f64::NAN, Discretisation::Exact).is_err());
}

/// A step draws one normal per state (exact discretisation) even where the noise has fewer
/// directions: two identical first-order states driven by one noise (Q of rank 1 exactly)
/// keep one column of G, and after 50 steps the stream stands where 100 draws leave it, so a
/// direction that round-off keeps or drops cannot shift the rest of a sample path. Tustin
/// draws one normal a step.
#[test]
fn a_step_draws_one_normal_per_state_whatever_the_noise_rank() {
    use nalgebra::{DMatrix, DVector};
    let sys = StateSpace {
        a: DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -1.0]),
        b: DVector::from_row_slice(&[1.0, 1.0]),
        c: DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    };
    for (method, draws) in [(Discretisation::Exact, 2), (Discretisation::Tustin, 1)] {
        let mut d = DiscreteShaping::new(&sys, 0.05, method).unwrap();
        assert_eq!(d.noise_dimension(), 1, "{method:?}");
        assert_eq!(d.draws_per_step(), draws, "{method:?}");
        let (mut stepped, mut drawn) = (stream(3, "draws"), stream(3, "draws"));
        for _ in 0..50 {
            d.step(&mut stepped);
        }
        for _ in 0..50 * draws {
            crate::rng::standard_normal(&mut drawn);
        }
        let next = |r: &mut crate::rng::NoiseRng| crate::rng::standard_normal(r).to_bits();
        assert_eq!(next(&mut stepped), next(&mut drawn), "{method:?}");
    }
}
