//! Soak: 10⁸ steps of each time-domain model (Dryden, von Kármán, M1 and the SDG trains,
//! each patchy with kurtosis 5), at 100 Hz along a fixed 77 m/s, 300 m flight (σ = 1.5 m/s,
//! L = 533 m).
//! Not run by `cargo test` (about a minute per model in release):
//!
//! ```sh
//! cargo test --release -p squall --test soak -- --ignored --nocapture
//! SQUALL_SOAK_STEPS=10000000 cargo test --release -p squall --test soak -- --ignored   # shorter
//! ```
//!
//! Each run must stay finite and be stationary: over 10 consecutive blocks the block means
//! and the block variances of u, w and p show no trend. The check is a least-squares slope
//! against the block index, divided by its standard error from the scatter about the line
//! (a t statistic with 8 degrees of freedom); |t| < 5 passes (two-sided p ≈ 0.001 for a
//! stationary record, while a variance drifting by a few standard errors across the run, or
//! a filter slowly going unstable, gives |t| in the tens or more).

use squall::profile::TurbulenceScales;
use squall::turbulence::{TimeDomainSettings, TurbulenceKind};

const BLOCKS: usize = 10;

/// Slope of `y` against 0, 1, …, n − 1 over its standard error.
fn trend_t(y: &[f64]) -> f64 {
    let n = y.len() as f64;
    let xm = (n - 1.0) / 2.0;
    let ym = y.iter().sum::<f64>() / n;
    let sxx: f64 = (0..y.len()).map(|i| (i as f64 - xm).powi(2)).sum();
    let sxy: f64 = y.iter().enumerate().map(|(i, v)| (i as f64 - xm) * (v - ym)).sum();
    let b = sxy / sxx;
    let resid: f64 = y.iter().enumerate().map(|(i, v)| (v - ym - b * (i as f64 - xm)).powi(2)).sum();
    let se = (resid / (n - 2.0) / sxx).sqrt();
    if se > 0.0 { b / se } else { 0.0 }
}

#[test]
fn the_trend_statistic_sees_a_drift_and_not_noise() {
    let flat = [1.0, 1.02, 0.99, 1.01, 0.98, 1.0, 1.03, 0.97, 1.01, 0.99];
    assert!(trend_t(&flat).abs() < 2.0, "{}", trend_t(&flat));
    let drift: Vec<f64> = flat.iter().enumerate().map(|(i, v)| v + 0.05 * i as f64).collect();
    assert!(trend_t(&drift).abs() > 10.0, "{}", trend_t(&drift));
}

#[test]
#[ignore = "soak: 10^8 steps per model, about a minute each in release; see the module docs"]
fn every_time_domain_model_stays_finite_and_stationary_for_1e8_steps() {
    let steps: u64 = std::env::var("SQUALL_SOAK_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000_000);
    let per_block = steps / BLOCKS as u64;
    let (v, h, dt) = (77.0, 300.0, 0.01);
    let scales = TurbulenceScales::isotropic(1.5, 533.0).unwrap();
    for kind in [TurbulenceKind::Dryden, TurbulenceKind::VonKarman, TurbulenceKind::M1, TurbulenceKind::M2] {
        let settings = TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() };
        let mut m = kind.build(scales, settings, v, h, dt, 20261218).unwrap();
        let (mut means, mut vars) = ([[0.0; BLOCKS]; 3], [[0.0; BLOCKS]; 3]);
        for b in 0..BLOCKS {
            let (mut s, mut s2) = ([0.0f64; 3], [0.0f64; 3]);
            for k in 0..per_block {
                let g = m.step(v, h, dt);
                let x = [g.u_m_s, g.w_m_s, g.p_rad_s];
                assert!(x.iter().all(|c| c.is_finite()), "{kind:?}: non-finite at step {}", b as u64 * per_block + k);
                for c in 0..3 {
                    s[c] += x[c];
                    s2[c] += x[c] * x[c];
                }
            }
            for c in 0..3 {
                let mean = s[c] / per_block as f64;
                means[c][b] = mean;
                vars[c][b] = s2[c] / per_block as f64 - mean * mean;
            }
        }
        assert!(m.error().is_none(), "{kind:?}: {:?}", m.error());
        for (c, name) in ["u", "w", "p"].iter().enumerate() {
            let (tm, tv) = (trend_t(&means[c]), trend_t(&vars[c]));
            println!(
                "{kind:?} {name}: block variances {:.4}…{:.4}, trend t of the means {tm:.2}, of the variances {tv:.2}",
                vars[c].iter().cloned().fold(f64::INFINITY, f64::min),
                vars[c].iter().cloned().fold(0.0, f64::max)
            );
            assert!(tm.abs() < 5.0 && tv.abs() < 5.0, "{kind:?} {name}: trend t {tm:.2} (means), {tv:.2} (variances)");
        }
    }
}
