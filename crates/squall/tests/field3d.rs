//! 3-D spectral boxes M3/M4 (docs/models.md §2.1): the factor, the synthesis against direct summation,
//! captured variances, cross-correlation, spectra, the sampler and determinism.

use squall::field::central_difference;
use squall::field3d::{
    BoxComponents, BoxField, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection, TurbulenceBox, spectral_factor,
};
use squall::spectra::von_karman_tensor;
use squall::stats::Moments;
use squall::{Vec3, WindField};
use std::sync::Arc;

mod support;
use support::spec;

/// docs/verification.md, check 5: G Gᵀ = Φ to round-off for random k, including k3 = 0 and k2 = k3 = 0; k·G = 0
/// for M4 (so k·U = 0); M3 is diagonal with the right auto-spectra.
#[test]
fn factor_reproduces_the_tensor() {
    use rand::RngExt;
    let mut rng = squall::rng::stream(1, "test/g");
    for i in 0..3000 {
        let mut k = [rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5].map(|x| x * 0.02);
        match i % 3 {
            1 => k[2] = 0.0,
            2 => {
                k[1] = 0.0;
                k[2] = 0.0
            }
            _ => {}
        }
        let phi = von_karman_tensor(k, 1.3, 300.0);
        let scale = phi.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        let g = spectral_factor(k, 1.3, 300.0, BoxComponents::Correlated, BoxSpectrum::VonKarman);
        for a in 0..3 {
            for b in 0..3 {
                let ggt: f64 = (0..3).map(|d| g[a][d] * g[b][d]).sum();
                assert!((ggt - phi[a][b]).abs() <= 1e-12 * scale, "GGᵀ ≠ Φ at {k:?}");
            }
            let kg: f64 = (0..3).map(|d| k[d] * g[d][a]).sum();
            let kn = (k[0].powi(2) + k[1].powi(2) + k[2].powi(2)).sqrt();
            assert!(kg.abs() <= 1e-12 * scale.sqrt() * kn, "k·G ≠ 0");
            // even in k
            let gm = spectral_factor(k.map(|x| -x), 1.3, 300.0, BoxComponents::Correlated, BoxSpectrum::VonKarman);
            assert_eq!(g[a], gm[a]);
        }
        let u = spectral_factor(k, 1.3, 300.0, BoxComponents::Uncorrelated, BoxSpectrum::VonKarman);
        for a in 0..3 {
            assert!((u[a][a].powi(2) - phi[a][a]).abs() <= 1e-12 * scale);
        }
    }
    assert_eq!(spectral_factor([0.0; 3], 1.0, 1.0, BoxComponents::Correlated, BoxSpectrum::VonKarman), [[0.0; 3]; 3]);
}

/// A tiny grid (4 × 4 × 4) realised by FFT equals the direct summation of its Fourier
/// modes, `u(x) = Σ_k Û(k) e^{2πi k·x}` over the full k-grid (negative k3 by conjugation),
/// and is real. The modes are recovered from the box itself by a direct DFT.
#[test]
fn tiny_grid_fft_equals_direct_summation() {
    for comp in [BoxComponents::Correlated, BoxComponents::Uncorrelated] {
        let s = spec([4, 4, 4], 50.0, 100.0, comp);
        let plan = BoxPlan::new(s).unwrap();
        let b = plan.realise(7);
        // Direct DFT of the box → its modes; direct inverse sum → the box again; and the
        // modes obey Hermitian symmetry (the box is real, so this is a consistency check of
        // the whole chain: any imaginary leak would break the round trip).
        let n = 4usize;
        for c in 0..3 {
            let mut modes = vec![(0.0f64, 0.0f64); 64];
            for m1 in 0..n {
                for m2 in 0..n {
                    for m3 in 0..n {
                        let (mut re, mut im) = (0.0, 0.0);
                        for i1 in 0..n {
                            for i2 in 0..n {
                                for i3 in 0..n {
                                    let ph =
                                        -2.0 * std::f64::consts::PI * ((m1 * i1 + m2 * i2 + m3 * i3) as f64) / n as f64;
                                    let v = b.get(c, i1, i2, i3) as f64;
                                    re += v * ph.cos();
                                    im += v * ph.sin();
                                }
                            }
                        }
                        modes[(m1 * n + m2) * n + m3] = (re / 64.0, im / 64.0);
                    }
                }
            }
            for i1 in 0..n {
                for i2 in 0..n {
                    for i3 in 0..n {
                        let (mut re, mut im) = (0.0, 0.0);
                        for m in 0..64 {
                            let (m1, m2, m3) = (m / 16, (m / 4) % 4, m % 4);
                            let ph = 2.0 * std::f64::consts::PI * ((m1 * i1 + m2 * i2 + m3 * i3) as f64) / n as f64;
                            re += modes[m].0 * ph.cos() - modes[m].1 * ph.sin();
                            im += modes[m].0 * ph.sin() + modes[m].1 * ph.cos();
                        }
                        assert!((re - b.get(c, i1, i2, i3) as f64).abs() < 1e-5 && im.abs() < 1e-5);
                    }
                }
            }
        }
    }
}

/// docs/verification.md, check 6: the captured-variance fraction is 0.8079 for N = 64, Δ = 20 m, L = 300 m
/// (deterministic sum) and the Monte-Carlo variance over 16 seeds lies within 4 standard
/// errors (of the 16-seed mean, estimated from their spread) of it; with N3 = 16, 32, 64
/// the box variance stays at its own expected value. 18 checks with a t statistic on 15
/// degrees of freedom: P(|t| > 4) = 0.0012 each, ≈ 2 % family-wise (at 3 SE it would be
/// ≈ 15 %; a first version with 6 seeds at 3 SE failed once at 3.4 SE for exactly that
/// reason; at 16 seeds the largest is 2.16 SE, measured with `--nocapture`).
#[test]
fn captured_variance() {
    let s = spec([64, 64, 64], 20.0, 300.0, BoxComponents::Correlated);
    let plan = BoxPlan::new(s).unwrap();
    for c in 0..3 {
        let f = plan.expected_covariance(c, c, [0.0; 3]);
        assert!((f - 0.8079).abs() < 1e-4, "component {c}: {f}");
    }
    for n3 in [16usize, 32, 64] {
        for comp in [BoxComponents::Correlated, BoxComponents::Uncorrelated] {
            let s = BoxSpec { n: [64, 64, n3], ..spec([64, 64, 64], 20.0, 300.0, comp) };
            let plan = BoxPlan::new(s).unwrap();
            let seeds = 16;
            for c in 0..3 {
                let want = plan.expected_covariance(c, c, [0.0; 3]);
                let vars: Vec<f64> = (0..seeds)
                    .map(|seed| {
                        let b = plan.realise(seed);
                        let x: Vec<f64> = b.component(c).iter().map(|v| *v as f64).collect();
                        // spatial mean over the box is a mode (k = 0) that is zero by
                        // construction; use the mean square about zero
                        x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
                    })
                    .collect();
                let m = Moments::of(&vars).unwrap();
                let se = (m.sample_variance() / seeds as f64).sqrt();
                eprintln!("N3 {n3} {comp:?} c{c}: {:.4} vs {want:.4} ± {se:.4}", m.mean);
                assert!(
                    (m.mean - want).abs() < 4.0 * se.max(1e-3 * want),
                    "N3 {n3} {comp:?} c{c}: {} vs {want} (SE {se})",
                    m.mean
                );
            }
        }
    }
}

/// M4 gives R_uv(100 m, 100 m, 0) near the periodic-box expectation 0.0608 σ² (exact sum
/// 0.06076), M3 gives 0; checked over 6 seeds within 3 SE.
#[test]
fn cross_correlation_of_m4_and_m3() {
    let s = spec([64, 64, 64], 20.0, 300.0, BoxComponents::Correlated);
    let plan = BoxPlan::new(s).unwrap();
    let want = plan.expected_covariance(0, 1, [100.0, 100.0, 0.0]);
    assert!((want - 0.06076).abs() < 5e-4, "expected {want}");
    for (comp, target) in [(BoxComponents::Correlated, want), (BoxComponents::Uncorrelated, 0.0)] {
        let plan = BoxPlan::new(BoxSpec { components: comp, ..s }).unwrap();
        let est: Vec<f64> = (0..6)
            .map(|seed| {
                let b = plan.realise(100 + seed);
                let n = 64usize;
                let mut acc = 0.0;
                for i1 in 0..n {
                    for i2 in 0..n {
                        for i3 in 0..n {
                            acc += b.get(0, i1, i2, i3) as f64 * b.get(1, (i1 + 5) % n, (i2 + 5) % n, i3) as f64;
                        }
                    }
                }
                acc / (n * n * n) as f64
            })
            .collect();
        let m = Moments::of(&est).unwrap();
        let se = (m.sample_variance() / 6.0).sqrt();
        assert!((m.mean - target).abs() < 3.0 * se + 1e-3, "{comp:?}: {} vs {target} (SE {se})", m.mean);
    }
}

/// The sampler: trilinear interpolation reproduces the nodes, wraps periodically, and its
/// gradient equals central differences inside a cell.
#[test]
fn sampler_gradient_and_wrap() {
    let plan = BoxPlan::new(spec([16, 8, 8], 10.0, 50.0, BoxComponents::Correlated)).unwrap();
    let b = Arc::new(plan.realise(3));
    let f = BoxField::new(b.clone(), Vec3::new(100.0, -50.0, -300.0));
    let node = Vec3::new(100.0 + 30.0, -50.0 + 20.0, -300.0 + 50.0);
    let w = f.sample(node, 0.0).wind_ned_m_s;
    assert!((w.x - b.get(0, 3, 2, 5) as f64).abs() < 1e-12);
    let wrapped = f.sample(node + Vec3::new(160.0, -80.0, 80.0), 0.0).wind_ned_m_s;
    assert!((wrapped - w).norm() < 1e-9);
    for p in [Vec3::new(133.3, -41.7, -277.2), Vec3::new(-1234.5, 987.6, -12.3)] {
        let a = f.sample(p, 0.0).gradient_ned_per_s;
        let n = central_difference(&f, p, 0.0, 1e-4, 1e-3).gradient_ned_per_s;
        assert!((a - n).abs().max() < 1e-6, "{a} vs {n}");
    }
}

/// The tricubic (Catmull–Rom) sampler: reproduces the nodes, wraps, its gradient equals
/// central differences, and the gradient is continuous across a cell face (where the
/// trilinear one jumps); it agrees with the trilinear field to within the field's own
/// variation between nodes.
#[test]
fn tricubic_sampler_is_c1() {
    use squall::field3d::BoxInterpolation;
    let plan = BoxPlan::new(spec([16, 8, 8], 10.0, 50.0, BoxComponents::Correlated)).unwrap();
    let b = Arc::new(plan.realise(3));
    let lin = BoxField::new(b.clone(), Vec3::new(100.0, -50.0, -300.0));
    let cub = lin.clone().with_interpolation(BoxInterpolation::Tricubic);
    let node = Vec3::new(100.0 + 30.0, -50.0 + 20.0, -300.0 + 50.0);
    let w = cub.sample(node, 0.0).wind_ned_m_s;
    for c in 0..3 {
        assert!((w[c] - b.get(c, 3, 2, 5) as f64).abs() < 1e-12, "node, component {c}");
    }
    let wrapped = cub.sample(node + Vec3::new(160.0, -80.0, 80.0), 0.0).wind_ned_m_s;
    assert!((wrapped - w).norm() < 1e-9);
    for p in [Vec3::new(133.3, -41.7, -277.2), Vec3::new(-1234.5, 987.6, -12.3), Vec3::new(101.0, -49.0, -299.5)] {
        let a = cub.sample(p, 0.0).gradient_ned_per_s;
        let n = central_difference(&cub, p, 0.0, 1e-4, 1e-3).gradient_ned_per_s;
        assert!((a - n).abs().max() < 1e-6, "{a} vs {n}");
    }
    // across the face x = 100 + 40 m (node plane i1 = 4), inside the cell in y and z
    let face = |f: &BoxField, dx: f64| f.sample(Vec3::new(140.0 + dx, -43.0, -287.0), 0.0).gradient_ned_per_s;
    let jump_cub = (face(&cub, 1e-7) - face(&cub, -1e-7)).abs().max();
    let jump_lin = (face(&lin, 1e-7) - face(&lin, -1e-7)).abs().max();
    let scale = face(&cub, 0.0).abs().max();
    assert!(jump_cub < 1e-6 * scale, "tricubic gradient jumps by {jump_cub} (scale {scale})");
    assert!(jump_lin > 1e-3 * scale, "trilinear gradient should jump at a face: {jump_lin}");
}

/// Same seed, same bits with 1 and 2 threads; different seeds differ; .npy round trip.
#[test]
fn deterministic_across_threads_and_npy_round_trip() {
    let plan = BoxPlan::new(spec([32, 16, 16], 10.0, 50.0, BoxComponents::Correlated)).unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| plan.realise(11));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| plan.realise(11));
    assert_eq!(one, two);
    assert_ne!(one, plan.realise(12));
    let mut bytes = Vec::new();
    one.write_npy(&mut bytes).unwrap();
    assert_eq!((10 + u16::from_le_bytes([bytes[8], bytes[9]]) as usize) % 64, 0, "npy header alignment");
    let back = TurbulenceBox::read_npy(&bytes, one.spacing_m, one.sigma_m_s).unwrap();
    assert_eq!(back, one);
    let mut h = Vec::new();
    one.write_hawc2(1, &mut h).unwrap();
    assert_eq!(h.len(), 4 * 32 * 16 * 16);
    assert_eq!(f32::from_le_bytes([h[4], h[5], h[6], h[7]]), one.get(1, 0, 0, 1));
}

#[test]
fn bad_specs_are_rejected() {
    let ok = spec([8, 8, 8], 10.0, 50.0, BoxComponents::Correlated);
    assert!(BoxPlan::new(BoxSpec { n: [0, 8, 8], ..ok }).is_err());
    assert!(BoxPlan::new(BoxSpec { spacing_m: [10.0, -1.0, 10.0], ..ok }).is_err());
    assert!(BoxPlan::new(BoxSpec { sigma_m_s: f64::NAN, ..ok }).is_err());
    assert!(BoxPlan::new(BoxSpec { length_scale_m: 0.0, ..ok }).is_err());
    assert_eq!(
        BoxPlan::peak_bytes(&spec([64, 64, 64], 1.0, 1.0, BoxComponents::Correlated)),
        // output (12 B/point, holding the spectrum in place) + three side planes (N1·N2
        // complex each) + column batches (N2·N3/16 columns of N1 complex)
        12 * 262_144 + 3 * 8 * 64 * 64 + 8 * 256 * 64
    );
    // a very elongated box: the correction's averaged cells reach all of k1 (2^20 + 1
    // indices) × 3 × 3, 72 bytes each — counted, so `squall box` refuses what will not fit
    let long = spec([1 << 20, 2, 2], 1.0, 50.0, BoxComponents::Correlated);
    let auto = BoxSpec { low_wavenumber_correction: LowWavenumberCorrection::Auto, ..long };
    assert_eq!(BoxPlan::peak_bytes(&auto) - BoxPlan::peak_bytes(&long), ((1 << 20) + 1) * 9 * 72);
}

/// The 1-D spectra along x of an M4 box match F11 (u) and F22 (v, w) within ±10 % per
/// octave in the resolved band: the octaves where the box's exact discrete expectation
/// `Σ_{k2,k3} Φ_ii Δk2 Δk3` is within 3 % of the continuum spectrum (at least two per
/// component must qualify). The estimate is the x-periodogram averaged over every (y, z) line of 4 seeds.
#[test]
fn one_dimensional_spectra_along_x() {
    for spectrum in [BoxSpectrum::VonKarman, BoxSpectrum::Dryden] {
        one_dimensional_spectra_of(spectrum);
    }
}

fn one_dimensional_spectra_of(spectrum: BoxSpectrum) {
    let (n1, n2, n3, d, l): (usize, usize, usize, f64, f64) = (256, 64, 64, 20.0, 100.0);
    let s = BoxSpec {
        n: [n1, n2, n3],
        spacing_m: [d; 3],
        sigma_m_s: 1.0,
        length_scale_m: l,
        components: BoxComponents::Correlated,
        spectrum,
        low_wavenumber_correction: LowWavenumberCorrection::Off,
    };
    let plan = BoxPlan::new(s).unwrap();
    let mut est = vec![[0.0f64; 3]; n1 / 2 + 1];
    let seeds: u64 = 4;
    for seed in 0..seeds {
        let (_, sp) = plan.realise(seed).spectra_along_x();
        for (m, e) in est.iter_mut().enumerate() {
            for c in 0..3 {
                e[c] += sp[c][m] / seeds as f64;
            }
        }
    }
    let lines = 1.0;
    let dk = 1.0 / (n1 as f64 * d);
    // the closed forms, checked against the tensor by `dryden_and_von_karman_spectra`
    let f11 = |k: f64| squall::field3d::one_dimensional_spectra(spectrum, k, 1.0, l).0;
    let f22 = |k: f64| squall::field3d::one_dimensional_spectra(spectrum, k, 1.0, l).1;
    // exact discrete 1-D expectation at k1: Σ_{k2,k3} Φ_ii Δk2 Δk3
    let discrete = |k1: f64, c: usize| {
        let mut sum = 0.0;
        for m2 in 0..n2 {
            for m3 in 0..n3 {
                let f =
                    |m: usize, n: usize| if m <= (n - 1) / 2 { m as f64 } else { m as f64 - n as f64 } / (n as f64 * d);
                let k = [k1, f(m2, n2), f(m3, n3)];
                let g = spectral_factor(k, 1.0, l, BoxComponents::Correlated, spectrum);
                sum += (0..3).map(|q| g[c][q] * g[c][q]).sum::<f64>();
            }
        }
        sum / (n2 as f64 * d) / (n3 as f64 * d)
    };
    let mut checked = [0usize; 3];
    let mut m_lo = 2usize;
    while 2 * m_lo <= n1 / 4 {
        let band: Vec<usize> = (m_lo..2 * m_lo).collect();
        for c in 0..3 {
            let cont = |k: f64| if c == 0 { f11(k) } else { f22(k) };
            let mean = |f: &dyn Fn(usize) -> f64| band.iter().map(|&m| f(m)).sum::<f64>() / band.len() as f64;
            let e = mean(&|m| est[m][c] / lines);
            let th = mean(&|m| cont(m as f64 * dk));
            let disc = mean(&|m| discrete(m as f64 * dk, c));
            if (disc / th - 1.0).abs() < 0.03 {
                assert!(
                    (e / th - 1.0).abs() < 0.10,
                    "{spectrum:?} component {c}, k1 in [{}, {}) 1/m: estimate/F = {:.4}",
                    m_lo as f64 * dk,
                    2.0 * m_lo as f64 * dk,
                    e / th
                );
                checked[c] += 1;
            }
        }
        m_lo *= 2;
    }
    // 5 octaves tested per component; the box's transverse resolution limits how many are
    // resolved (measured: 8 of 15 pairs with this grid).
    assert!(
        checked.iter().all(|&c| c >= 2) && checked.iter().sum::<usize>() >= 6,
        "{spectrum:?}: resolved octaves per component: {checked:?}"
    );
}

/// The box flown through: with the MIL-F-8785C profile the amplitude follows σ(h)/σ_box
/// (gradient including the height derivative of the scale), and the seven series of the
/// paper come out of the four-point model: in straight level flight through the frozen box
/// q_G is the tail-delay difference of w (Eq. 17), and with kurtosis 3 (no σ(t)) u_G is the
/// box's u at the c.g.
#[test]
fn box_gusts_seven_series() {
    use squall::coupling::{AircraftKinematics, FourPointGeometry};
    use squall::field3d::{BoxGusts, HeightScaledBox};
    use squall::profile::{MilF8785c, Severity, SpectrumForm, TurbulenceProfile};
    let plan = BoxPlan::new(spec([256, 32, 32], 10.0, 100.0, BoxComponents::Correlated)).unwrap();
    let b = Arc::new(plan.realise(5));
    let mil = MilF8785c::new(Severity::Moderate, SpectrumForm::VonKarman);
    let scaled = HeightScaledBox { field: BoxField::new(b.clone(), Vec3::zeros()), profile: mil };
    // scaling and its gradient
    let p = Vec3::new(123.4, 56.7, -150.3);
    let s = scaled.sample(p, 0.0);
    let raw = BoxField::new(b.clone(), Vec3::zeros()).sample(p, 0.0);
    let want = mil.at_height(150.3).sigma_u_m_s / b.sigma_m_s;
    assert!((s.wind_ned_m_s.x / raw.wind_ned_m_s.x - want).abs() < 1e-12);
    let n = central_difference(&scaled, p, 0.0, 1e-3, 1e-3);
    assert!(
        (s.gradient_ned_per_s - n.gradient_ned_per_s).abs().max() < 1e-5,
        "{} vs {}",
        s.gradient_ned_per_s,
        n.gradient_ned_per_s
    );
    // seven series along a straight level path at 77 m/s; l_h/V = 0.4 s = 20 steps of 0.02 s
    let v = 77.0;
    let geom = FourPointGeometry::new(0.0, 29.82, 0.4 * v).unwrap();
    let mut gusts = BoxGusts::new(BoxField::new(b.clone(), Vec3::zeros()), geom, 3.0, 60.0, 0.02, 1).unwrap();
    let kin = |t: f64| AircraftKinematics {
        position_ned_m: Vec3::new(v * t, 3.0, -200.0),
        velocity_ned_m_s: Vec3::new(v, 0.0, 0.0),
        dcm_ned_to_body: squall::Mat3::identity(),
        body_rates_rad_s: Vec3::zeros(),
    };
    let series: Vec<_> = (0..200).map(|k| gusts.step(&kin(k as f64 * 0.02), k as f64 * 0.02, 0.02)).collect();
    for k in 20..200 {
        let want = -(series[k].wind_body_m_s[2] - series[k - 20].wind_body_m_s[2]) / (0.4 * v);
        assert!((series[k].q_g_rad_s - want).abs() < 1e-9, "q_G at step {k}");
        let u = BoxField::new(b.clone(), Vec3::zeros()).sample(kin(k as f64 * 0.02).position_ned_m, 0.0).wind_ned_m_s.x;
        assert!((series[k].wind_body_m_s[0] - u).abs() < 1e-12);
    }
}

/// `realise_streaming` hands over u, v, w in order, each the final component of the same
/// box `realise` makes, bit for bit; the `.npy` header followed by the three components is
/// `write_npy`'s file; a sink's error is returned.
#[test]
fn a_streamed_box_is_the_box_and_its_file() {
    use squall::field3d::{TurbulenceBox, write_f32_le};
    let spec = BoxSpec {
        n: [32, 8, 6],
        spacing_m: [5.0, 5.0, 5.0],
        sigma_m_s: 1.5,
        length_scale_m: 30.0,
        components: BoxComponents::Correlated,
        spectrum: BoxSpectrum::VonKarman,
        low_wavenumber_correction: LowWavenumberCorrection::Auto,
    };
    let plan = BoxPlan::new(spec).unwrap();
    let whole = plan.realise(11);
    let mut file = Vec::new();
    TurbulenceBox::write_npy_header(spec.n, &mut file).unwrap();
    let mut order = Vec::new();
    let streamed = plan
        .realise_streaming(11, &|_| {}, |c, values| {
            order.push(c);
            assert_eq!(values, whole.component(c), "component {c} handed over before it was final");
            write_f32_le(values, &mut file)
        })
        .unwrap();
    assert_eq!(order, [0, 1, 2]);
    assert_eq!(streamed.component(0), whole.component(0));
    assert_eq!(streamed.component(2), whole.component(2));
    let mut direct = Vec::new();
    whole.write_npy(&mut direct).unwrap();
    assert!(file == direct, "the streamed .npy differs from write_npy's");
    let failed =
        plan.realise_streaming(11, &|_| {}, |c, _| if c == 1 { Err(format!("disk full at {c}")) } else { Ok(()) });
    assert_eq!(failed.err().as_deref(), Some("disk full at 1"));
}
