//! `squall verify --out DIR`: every model against its theory, as a table (DIR/verification.md)
//! and plots drawn by the tool. Statistical checks state their standard error, estimated by
//! batch means (32 batches) so that it is honest for correlated and patchy records; a check
//! passes within 4 standard errors. Closed forms are checked against reference values.

use crate::commands::report::table::{Cell, Table};
use crate::commands::turbulence::psd_plot;
use crate::error::{CliError, CliResult, fail};
use crate::plot;
use clap::Args;
use squall::downburst::{CellTable, CoreModel, DownburstCell, triple_ring, triple_ring_strengths};
use squall::field::{Vec3, WindField};
use squall::field3d::{BoxComponents, BoxPlan, BoxSpec, LowWavenumberCorrection};
use squall::profile::TurbulenceScales;
use squall::spectra::Component;
use squall::turbulence::{GustSample, Intensity, TimeDomainSettings, TurbulenceKind, sdg_rotary_reference};
use std::fmt::Write as _;

mod biot_savart;
mod modes;
mod profiles;
mod spectra;

struct Check {
    area: &'static str,
    what: String,
    measured: f64,
    expected: f64,
    /// Allowed |measured − expected| (unused when `at_least`).
    tolerance: f64,
    /// A floor: the check passes when measured ≥ expected.
    at_least: bool,
    basis: String,
}

impl Check {
    /// The mean of one statistic over independent seeds against its exact expectation,
    /// within 4 standard errors of the mean (`basis` describes the samples).
    fn over_seeds(area: &'static str, what: String, samples: &[f64], expected: f64, basis: &str) -> Self {
        let n = samples.len() as f64;
        let m = samples.iter().sum::<f64>() / n;
        let se = (samples.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() / n.sqrt();
        Check {
            area,
            what,
            measured: m,
            expected,
            tolerance: 4.0 * se,
            at_least: false,
            basis: format!("4 SE ({se:.4}) over {} seeds{basis}", samples.len()),
        }
    }

    fn pass(&self) -> bool {
        if self.at_least {
            return self.measured >= self.expected;
        }
        (self.measured - self.expected).abs() <= self.tolerance
    }
}

fn time_domain(dir: &std::path::Path, seeds: Seeds, checks: &mut Vec<Check>) -> CliResult {
    let scales = TurbulenceScales::isotropic(1.0, 300.0)?;
    let (v, dt, n, n_long) = (77.0, 0.02, 1usize << 18, 1usize << 22);
    for (kind, kurt, label) in [
        (TurbulenceKind::Dryden, 3.0, "Dryden"),
        (TurbulenceKind::VonKarman, 3.0, "von Kármán"),
        (TurbulenceKind::M1, 5.0, "M1"),
        (TurbulenceKind::M2, 5.0, "M2 (SDG)"),
    ] {
        let settings = TimeDomainSettings { kurtosis: kurt, ..Default::default() };
        let mut m = kind.build(Intensity::Fixed(scales), settings, v, 300.0, dt, seeds.nth(1))?;
        // the first 2^18 samples are kept for the PSD plot; the moments use the whole
        // 2^22-sample record (23 h of flight, ≈ 1400 patch time constants), accumulated in
        // 32 batches for the batch-means standard errors
        let mut rec: Vec<GustSample> = Vec::with_capacity(n);
        let batches = 32usize;
        let per = n_long / batches;
        // per batch: Σu², Σv², Σw², Σw⁴, then Σx², Σx⁴ for x = p, q, r
        let mut acc = vec![[0.0f64; 10]; batches];
        for k in 0..n_long {
            let g = m.step(v, 300.0, dt);
            if k < n {
                rec.push(g);
            }
            let a = &mut acc[k / per];
            a[0] += g.u_m_s * g.u_m_s;
            a[1] += g.v_m_s * g.v_m_s;
            a[2] += g.w_m_s * g.w_m_s;
            a[3] += g.w_m_s.powi(4);
            for (i, x) in [g.p_rad_s, g.q_rad_s, g.r_rad_s].into_iter().enumerate() {
                a[4 + 2 * i] += x * x;
                a[5 + 2 * i] += x.powi(4);
            }
        }
        let stat = |f: &dyn Fn(&[f64; 10]) -> f64| {
            let xs: Vec<f64> = acc.iter().map(|a| f(&a.map(|x| x / per as f64))).collect();
            let m = xs.iter().sum::<f64>() / batches as f64;
            let sd = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (batches - 1) as f64).sqrt();
            (m, sd / (batches as f64).sqrt())
        };
        for (i, name) in ["u", "v", "w"].iter().enumerate() {
            let (var, se) = stat(&|a| a[i]);
            checks.push(Check {
                area: "time-domain turbulence",
                what: format!("{label}: variance of {name}_G (σ = 1 m/s)"),
                measured: var,
                expected: 1.0,
                tolerance: 4.0 * se,
                at_least: false,
                basis: format!("4 batch-means SE ({se:.3}); {n_long} samples at V = 77 m/s, L = 300 m"),
            });
        }
        if kurt > 3.0 {
            let (m2, _) = stat(&|a| a[2]);
            let (m4, se4) = stat(&|a| a[3]);
            checks.push(Check {
                area: "time-domain turbulence",
                what: format!("{label}: kurtosis of w_G (paper: 5)"),
                measured: m4 / (m2 * m2),
                expected: 5.0,
                tolerance: 4.0 * se4 / (m2 * m2),
                at_least: false,
                basis: format!("4 batch-means SE ({:.2}) of m4, over m2²", se4 / (m2 * m2)),
            });
        }
        if kind == TurbulenceKind::M2 {
            // M2's rotary gusts: the MIL-F-8785C Dryden variance of the same σ, L and span,
            // and the paper's kurtosis 5 for all gust series
            for (i, (c, name)) in
                [(Component::P, "p"), (Component::Q, "q"), (Component::R, "r")].into_iter().enumerate()
            {
                let want = sdg_rotary_reference(c, &scales, settings.span_m)
                    .map(|r| r.variance_rad2_s2)
                    .ok_or_else(|| CliError("no rotary reference".into()))?;
                let (var, se) = stat(&|a| a[4 + 2 * i]);
                checks.push(Check {
                    area: "time-domain turbulence",
                    what: format!(
                        "{label}: variance of {name}_G / MIL-F-8785C Dryden {name} (b = {} m)",
                        settings.span_m
                    ),
                    measured: var / want,
                    expected: 1.0,
                    tolerance: 4.0 * se / want,
                    at_least: false,
                    basis: format!("4 batch-means SE ({:.3}); reference {want:.3e} (rad/s)²", se / want),
                });
                let (m2, _) = stat(&|a| a[4 + 2 * i]);
                let (m4, se4) = stat(&|a| a[5 + 2 * i]);
                checks.push(Check {
                    area: "time-domain turbulence",
                    what: format!("{label}: kurtosis of {name}_G (paper: 5 for all gust series)"),
                    measured: m4 / (m2 * m2),
                    expected: 5.0,
                    tolerance: 4.0 * se4 / (m2 * m2),
                    at_least: false,
                    basis: format!("4 batch-means SE ({:.2}) of m4, over m2²", se4 / (m2 * m2)),
                });
            }
            checks.push(Check {
                area: "time-domain turbulence",
                what: format!("{label}: gust elements dropped by full ramp buffers"),
                measured: m.dropped_gusts() as f64,
                expected: 0.0,
                tolerance: 0.0,
                at_least: false,
                basis: "exact (every element is represented)".into(),
            });
        }
        let file = dir.join(format!("psd-{}.png", label.split_whitespace().next().unwrap_or("m").to_lowercase()));
        psd_plot(&file, &rec, kind, &scales, &settings, v, dt)?;
    }
    Ok(())
}

/// Mean square of a box component (its variance about zero: the k = 0 mode is zero).
fn mean_square(x: &[f32]) -> f64 {
    x.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / x.len() as f64
}

fn boxes(dir: &std::path::Path, seeds_from: Seeds, checks: &mut Vec<Check>) -> CliResult {
    let spec = BoxSpec {
        n: [512, 32, 32],
        spacing_m: [10.0; 3],
        sigma_m_s: 1.0,
        length_scale_m: 50.0,
        components: BoxComponents::Correlated,
        spectrum: squall::field3d::BoxSpectrum::VonKarman,
        low_wavenumber_correction: LowWavenumberCorrection::Off,
    };
    let plan = BoxPlan::new(spec)?;
    let seeds = 8u64;
    let boxes: Vec<_> = (1..=seeds).map(|s| plan.realise(seeds_from.nth(s))).collect();
    for (c, name) in ["u", "v", "w"].iter().enumerate() {
        let want = plan.expected_covariance(c, c, [0.0; 3]);
        let vars: Vec<f64> = boxes.iter().map(|b| mean_square(b.component(c))).collect();
        checks.push(Check::over_seeds(
            "3-D box (M4)",
            format!("variance of {name} vs the box's exact expectation"),
            &vars,
            want,
            ", 512×32×32, Δ = 10 m, L = 50 m",
        ));
    }
    // u–w correlation of M4 at a separation (Eq. 13's correlated components)
    let r = [10.0, 0.0, 10.0];
    let want = plan.expected_covariance(0, 2, r);
    let cov: Vec<f64> = boxes
        .iter()
        .map(|b| {
            let [n1, n2, n3] = b.n;
            let mut s = 0.0;
            for i1 in 0..n1 {
                for i2 in 0..n2 {
                    for i3 in 0..n3 {
                        s += b.get(0, i1, i2, i3) as f64 * b.get(2, (i1 + 1) % n1, i2, (i3 + 1) % n3) as f64;
                    }
                }
            }
            s / (n1 * n2 * n3) as f64
        })
        .collect();
    checks.push(Check::over_seeds(
        "3-D box (M4)",
        "R_uw(10 m, 0, 10 m) vs the box's exact expectation".into(),
        &cov,
        want,
        "",
    ));
    // spectra along x against F11 / F22 (averaged over the seeds)
    let (k, s0) = boxes[0].spectra_along_x();
    let mut s = s0;
    for b in &boxes[1..] {
        let (_, t) = b.spectra_along_x();
        for c in 0..3 {
            for (a, x) in s[c].iter_mut().zip(&t[c]) {
                *a += x;
            }
        }
    }
    for comp in s.iter_mut() {
        comp.iter_mut().for_each(|v| *v /= seeds as f64);
    }
    crate::commands::boxcmd::spectra_plot(
        &dir.join("box-spectra.png"),
        "M4 box 512×32×32, Δ = 10 m, L = 50 m: 1-D spectra along x vs von Kármán F11, F22",
        &k,
        &s,
        &spec,
        &format!("box, mean of {seeds} seeds"),
    )?;
    // the Dryden tensor: realisations against the box's exact expectation
    let dryden = BoxSpec { spectrum: squall::field3d::BoxSpectrum::Dryden, ..spec };
    let dplan = BoxPlan::new(dryden)?;
    let want = dplan.expected_covariance(0, 0, [0.0; 3]);
    let vars: Vec<f64> = (1..=seeds).map(|sd| mean_square(dplan.realise(seeds_from.nth(sd)).component(0))).collect();
    checks.push(Check::over_seeds(
        "3-D box (M4)",
        "Dryden tensor: variance of u vs the box's exact expectation".into(),
        &vars,
        want,
        ", 512×32×32, Δ = 10 m, L = 50 m",
    ));
    // a box narrow across (320 m × 160 m, L = 300 m) with the low-wavenumber correction
    // has the band-limited variance of a wide box (5120 m ≈ 17 L, same spacing), which the
    // uncorrected box misses by far (its value is reported)
    let wide = BoxSpec {
        n: [256, 256, 256],
        spacing_m: [20.0; 3],
        sigma_m_s: 1.0,
        length_scale_m: 300.0,
        components: BoxComponents::Correlated,
        spectrum: squall::field3d::BoxSpectrum::VonKarman,
        low_wavenumber_correction: LowWavenumberCorrection::Off,
    };
    let reference = BoxPlan::new(wide)?.expected_covariance(2, 2, [0.0; 3]);
    let narrow = BoxSpec { n: [256, 16, 8], low_wavenumber_correction: LowWavenumberCorrection::On, ..wide };
    let nplan = BoxPlan::new(narrow)?;
    let plain = BoxPlan::new(BoxSpec { low_wavenumber_correction: LowWavenumberCorrection::Off, ..narrow })?
        .expected_covariance(2, 2, [0.0; 3]);
    checks.push(Check {
        area: "3-D box (M4)",
        what: "narrow 256×16×8 box, low-wavenumber correction: expected variance of w vs a 256³ box".into(),
        measured: nplan.expected_covariance(2, 2, [0.0; 3]),
        expected: reference,
        tolerance: 0.01 * reference,
        at_least: false,
        basis: format!("1 % (cell-average quadrature); the same box uncorrected: {plain:.3}"),
    });
    // the turbulence study's box (scenario defaults: 4096×32×32, Δ = 10 m, L = 300 m,
    // 320 m ≈ L across) with default options: it holds the band-limited fraction of σ² that
    // a wide box of the same spacing holds (2560 m ≈ 8.5 L across, corrected), and its
    // realisations have the variance it reports
    let study = BoxSpec {
        n: [4096, 32, 32],
        spacing_m: [10.0; 3],
        low_wavenumber_correction: LowWavenumberCorrection::Auto,
        ..wide
    };
    let splan = BoxPlan::new(study)?;
    let frac = splan.captured_fractions();
    let wide_frac =
        BoxPlan::new(BoxSpec { n: [256, 256, 256], low_wavenumber_correction: LowWavenumberCorrection::On, ..study })?
            .captured_fractions();
    let plain = BoxPlan::new(BoxSpec { low_wavenumber_correction: LowWavenumberCorrection::Off, ..study })?
        .captured_fractions();
    checks.push(Check {
        area: "3-D box (M4)",
        what: format!(
            "study box 4096×32×32, Δ = 10 m, L = 300 m, default options: fraction of σ² held by w (low-wavenumber correction {})",
            if splan.low_wavenumber_corrected() { "applied" } else { "not applied" }
        ),
        measured: frac[2],
        expected: wide_frac[2],
        tolerance: 0.02 * wide_frac[2],
        at_least: false,
        basis: format!(
            "2 % of a corrected 256³ box's fraction; ≥ 0.85 required; without the correction: u {:.2}, v {:.2}, w {:.2}",
            plain[0], plain[1], plain[2]
        ),
    });
    let realised: Vec<[f64; 3]> = (1..=4)
        .map(|sd| {
            let b = splan.realise(seeds_from.nth(sd));
            [0, 1, 2].map(|c| mean_square(b.component(c)))
        })
        .collect();
    for (c, name) in ["u", "v", "w"].iter().enumerate() {
        let mean = realised.iter().map(|v| v[c]).sum::<f64>() / realised.len() as f64;
        checks.push(Check {
            area: "3-D box (M4)",
            what: format!(
                "study box, default options: variance of {name} (mean of 4 seeds) vs σ² × its captured fraction"
            ),
            measured: mean,
            expected: frac[c],
            tolerance: 0.1 * frac[c],
            at_least: false,
            basis: format!(
                "10 % (single seeds: {})",
                realised.iter().map(|v| format!("{:.3}", v[c])).collect::<Vec<_>>().join(", ")
            ),
        });
    }
    let (k, sp) = nplan.realise(seeds_from.nth(1)).spectra_along_x();
    crate::commands::boxcmd::spectra_plot(
        &dir.join("box-narrow-spectra.png"),
        "narrow M4 box 256×16×8 (320 m × 160 m across), Δ = 20 m, L = 300 m, low-wavenumber correction: spectra along x",
        &k,
        &sp,
        &narrow,
        "box (one seed)",
    )
}

fn downbursts(dir: &std::path::Path, seeds: Seeds, checks: &mut Vec<Check>) -> CliResult {
    let st = triple_ring_strengths();
    for ((f, g), want) in st.iter().zip([0.0761205, 0.2928932, 0.6173166]) {
        checks.push(Check {
            area: "downburst",
            what: format!("Eq. 18 strength Γ_i/Γ_ref at r_i = {f} r0"),
            measured: *g,
            expected: want,
            tolerance: 1e-7,
            at_least: false,
            basis: "docs/verification.md, check 19".into(),
        });
    }
    // the ring and its ground image against Biot–Savart's law integrated directly around
    // the two filaments (independent of the elliptic-integral closed form)
    let (rr, hr, gr) = (1200.0, 800.0, 25_000.0);
    let ring =
        DownburstCell::new(vec![squall::downburst::VortexRing::new(rr, hr, gr, CoreModel::None, 0.0)?], [0.0, 0.0])?;
    let (worst, peak) = biot_savart::biot_savart_worst(&ring, rr, hr, gr);
    checks.push(Check {
        area: "downburst",
        what: "ring + ground image vs direct Biot–Savart quadrature: largest ΔW (norm) at 400 points ≥ 50 m from the filaments (m/s)"
            .into(),
        measured: worst,
        expected: 0.0,
        tolerance: 1e-9 * peak,
        at_least: false,
        basis: format!(
            "1e-9 of the peak speed there ({peak:.2} m/s); trapezoid rule, 8192 points per filament (spectrally accurate \
             for a periodic integrand)"
        ),
    });
    let cell = DownburstCell::new(triple_ring(1000.0, 500.0, 28_000.0, CoreModel::LambOseen, 100.0)?, [0.0, 0.0])?;
    let table = CellTable::build_default(&cell)?;
    let mut worst: f64 = 0.0;
    let mut s = 0x5eed_u64;
    for _ in 0..20_000 {
        let mut u = || {
            let v = squall::rng::splitmix64(&mut s);
            (v >> 11) as f64 / (1u64 << 53) as f64
        };
        let p = Vec3::new(u() * 7000.0 - 3500.0, u() * 7000.0 - 3500.0, -u() * 1400.0);
        let a = table.sample(p, 0.0).wind_ned_m_s;
        let b = cell.sample(p, 0.0).wind_ned_m_s;
        worst = worst.max((a - b).norm());
    }
    let bound = table.error_bound_m_s();
    checks.push(Check {
        area: "downburst",
        what: "triple-ring table vs exact: largest |ΔW| at 20 000 random points (m/s), within the table's own bound"
            .into(),
        measured: worst,
        expected: 0.0,
        tolerance: bound,
        at_least: false,
        basis: format!("the table's self-measured bound {bound:.4} m/s (peak speed {:.1} m/s)", table.peak_speed_m_s()),
    });
    profiles::plot(dir, seeds.nth(1))
}

fn aircraft(seeds: Seeds, checks: &mut Vec<Check>) -> CliResult {
    use squall_sim::aircraft::{Aircraft, AircraftData};
    let ac = Aircraft::new(AircraftData { ground_effect: false, ..Default::default() })?;
    let t = squall_sim::trim::trim(&ac, 77.0, -3f64.to_radians(), 0.0)?;
    for (what, m, e, tol) in [
        ("747 trim at 77 m/s, −3°, sea level: α (deg)", t.alpha_rad.to_degrees(), 3.4, 0.3),
        ("747 trim: θ (deg)", t.theta_rad.to_degrees(), 0.4, 0.3),
        ("747 trim: CL", t.cl, 1.19, 0.03),
        ("747 trim: stabilizer (deg)", t.stabilizer_rad.to_degrees(), -1.6, 0.5),
        ("747 trim: thrust (kN)", t.thrust_total_n / 1e3, 185.0, 15.0),
    ] {
        checks.push(Check {
            area: "aircraft",
            what: what.into(),
            measured: m,
            expected: e,
            tolerance: tol,
            at_least: false,
            basis: "docs/aircraft-747.md §2.1 (derived from the same tables)".into(),
        });
    }
    // the study's pilots are individuals: V− through SR1 spreads over six seeds
    let sr1 = crate::commands::sim::BUILT_IN.iter().find(|(n, _)| *n == "downburst-sr1.toml").map(|(_, t)| *t);
    let sc = squall_sim::scenario::parse(sr1.unwrap_or_default(), "built-in downburst-sr1.toml")?;
    let mut v_minus = Vec::new();
    for k in 1..=6 {
        let r = sc
            .build(seeds.nth(k), std::path::Path::new("."))
            .and_then(|s| s.run())
            .map_err(|e| CliError(format!("SR1: {e}")))?;
        v_minus.push(r.summary.v_minus_m_s.unwrap_or(f64::NAN));
    }
    let n = v_minus.len() as f64;
    let m = v_minus.iter().sum::<f64>() / n;
    let sd = (v_minus.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    checks.push(Check {
        area: "pilots",
        what: "pilot population: SD over the mean magnitude of V− through SR1, six study pilots".into(),
        measured: sd / m.abs(),
        expected: 0.5,
        tolerance: 0.45,
        at_least: false,
        basis: format!(
            "within [5 %, 95 %]: the pilots must differ (±15 % gain dispersion gave 0.2 %) without a runaway; V− {}",
            v_minus.iter().map(|v| format!("{v:.2}")).collect::<Vec<_>>().join(", ")
        ),
    });
    // FPDP sine test (docs/verification.md, check 24): V = V_A + A sin ωt over whole periods → V± = ±2A/π
    let samples: Vec<_> = (0..=40_000)
        .map(|i| {
            let t = i as f64 * 0.01;
            squall_sim::metrics::ApproachSample {
                t_s: t,
                height_m: 100.0,
                glide_slope_height_m: 100.0,
                airspeed_m_s: 77.0 + 5.0 * (2.0 * std::f64::consts::PI * t / 40.0).sin(),
                go_around: false,
            }
        })
        .collect();
    let f = squall_sim::metrics::fpdp(&samples, 77.0, Default::default());
    checks.push(Check {
        area: "metrics",
        what: "FPDP V+ for V = 77 + 5 sin ωt (m/s)".into(),
        measured: f.v_plus_m_s.unwrap_or(f64::NAN),
        expected: 10.0 / std::f64::consts::PI,
        tolerance: 1e-3,
        at_least: false,
        basis: "docs/models.md §4.1: 2A/π".into(),
    });
    // GS±, V− and the window: H = H_G/S (1 + a sin ωt), V = V_A + A sin ωt over whole periods
    // while H_G/S ≥ 30 m and before the go-around, then samples that must not count (H_G/S
    // below the window with H = 2 H_G/S, and a go-around with H = 3 H_G/S, V = V_A − 30)
    let (a_gs, a_v) = (0.1, 5.0);
    let mut hist: Vec<_> = (0..=40_000)
        .map(|i| {
            let t = i as f64 * 0.01;
            let s = (2.0 * std::f64::consts::PI * t / 40.0).sin();
            squall_sim::metrics::ApproachSample {
                t_s: t,
                height_m: 100.0 * (1.0 + a_gs * s),
                glide_slope_height_m: 100.0,
                airspeed_m_s: 77.0 + a_v * s,
                go_around: false,
            }
        })
        .collect();
    let t_end = 400.0;
    hist.extend((1..=1000).map(|i| squall_sim::metrics::ApproachSample {
        t_s: t_end + i as f64 * 0.01,
        height_m: 40.0,
        glide_slope_height_m: 20.0,
        airspeed_m_s: 77.0,
        go_around: false,
    }));
    hist.extend((1..=1000).map(|i| squall_sim::metrics::ApproachSample {
        t_s: t_end + 10.0 + i as f64 * 0.01,
        height_m: 300.0,
        glide_slope_height_m: 100.0,
        airspeed_m_s: 47.0,
        go_around: true,
    }));
    let f = squall_sim::metrics::fpdp(&hist, 77.0, Default::default());
    let two_over_pi = 2.0 / std::f64::consts::PI;
    // each crossing sample (value exactly at the threshold) falls in one condition, so the
    // time in a condition is off by up to one step per half period: dt/(T/2) = 5e-4 of the
    // deviation from the threshold
    let rel = 0.01 / 20.0;
    for (what, m, e, tol) in [
        (
            "FPDP GS+ for H/H_G/S = 1 + 0.1 sin ωt, with excluded low and go-around samples",
            f.gs_plus,
            1.0 + a_gs * two_over_pi,
            rel * a_gs * two_over_pi,
        ),
        ("FPDP GS− (same history)", f.gs_minus, 1.0 - a_gs * two_over_pi, rel * a_gs * two_over_pi),
        (
            "FPDP V− for V = 77 + 5 sin ωt, same window (m/s)",
            f.v_minus_m_s,
            -a_v * two_over_pi,
            rel * a_v * two_over_pi,
        ),
    ] {
        checks.push(Check {
            area: "metrics",
            what: what.into(),
            measured: m.unwrap_or(f64::NAN),
            expected: e,
            tolerance: tol,
            at_least: false,
            basis: "Eqs. 19–22 in closed form: 1 ± 2a/π, −2A/π, within dt/(T/2) of the deviation; the window drops \
                    H_G/S < 30 m and the go-around"
                .into(),
        });
    }
    Ok(())
}

/// `squall verify`.
/// The seeds of the statistical checks: the `k`-th (from 1) is `first + k − 1` (wrapping past
/// the largest seed), so `--seed 1` is the default report.
#[derive(Debug, Clone, Copy)]
pub(super) struct Seeds(u64);

impl Seeds {
    pub(super) fn nth(self, k: u64) -> u64 {
        self.0.wrapping_add(k - 1)
    }
}

/// `squall verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Output directory (created).
    #[arg(long, default_value = "squall-verify")]
    pub out: std::path::PathBuf,
    /// First seed of the statistical checks: they draw from seeds N, N + 1, … where the
    /// default report draws from 1, 2, … [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Figures as png, svg, or both (each PNG with an SVG of the same name beside it).
    #[arg(long, value_enum, default_value_t = crate::plot::Format::Both)]
    pub format: crate::plot::Format,
}

/// `squall verify`; `seed` is the first seed of the statistical checks.
pub fn run(a: &VerifyArgs, seed: u64) -> CliResult {
    plot::set_format(a.format);
    let start = std::time::Instant::now();
    let stage = crate::output::StagedDir::create(&a.out)?;
    let (checks, failed) = report_into(a, Seeds(seed), stage.staging(), start).map_err(|e| stage.named(e))?;
    stage.commit()?;
    let p = a.out.join("verification.md");
    println!("squall verify: {checks} checks, {failed} failed; wrote {}", p.display());
    if failed > 0 {
        return fail(format!("{failed} verification checks failed; see {}", p.display()));
    }
    Ok(())
}

/// The checks and their report, written into `dir`: (checks, failed).
fn report_into(
    a: &VerifyArgs,
    seeds: Seeds,
    dir: &std::path::Path,
    start: std::time::Instant,
) -> CliResult<(usize, usize)> {
    let mut checks = Vec::new();
    let bar = indicatif::ProgressBar::new(4);
    bar.set_style(
        indicatif::ProgressStyle::with_template("verify [{bar:30}] {pos}/{len} {msg}").expect("valid template"),
    );
    bar.set_message("time-domain models");
    time_domain(dir, seeds, &mut checks)?;
    spectra::spectra_per_component(seeds, &mut checks)?;
    spectra::m1_kurtosis(seeds, &mut checks)?;
    bar.inc(1);
    bar.set_message("3-D boxes");
    boxes(dir, seeds, &mut checks)?;
    bar.inc(1);
    bar.set_message("downbursts");
    downbursts(dir, seeds, &mut checks)?;
    bar.inc(1);
    bar.set_message("aircraft and metrics");
    aircraft(seeds, &mut checks)?;
    modes::modes(&mut checks)?;
    bar.finish_and_clear();
    let failed = checks.iter().filter(|c| !c.pass()).count();
    let mut s = String::new();
    let _ = writeln!(s, "# squall verification report\n");
    let _ = writeln!(
        s,
        "{} checks, {} failed ({:.0} s). Statistical checks pass within 4 standard errors (batch means or across seeds, \
         stated per row); closed forms against the reference values cited. Plots (PNG and/or SVG, `--format`): `psd-*` (time-domain models' PSDs \
         against their sampled theory), `box-spectra`, `box-narrow-spectra`, `downburst-profiles`. Seeds from {}. Reproduce with `squall verify --out {}{}`.\n",
        checks.len(),
        failed,
        start.elapsed().as_secs_f64(),
        seeds.nth(1),
        a.out.display(),
        if seeds.nth(1) == 1 { String::new() } else { format!(" --seed {}", seeds.nth(1)) }
    );
    let mut t = Table::new("verification", &["area", "check", "measured", "expected", "tolerance", "basis", "result"]);
    for c in &checks {
        t.row(vec![
            Cell::text(c.area),
            Cell::text(&c.what),
            Cell::Num(c.measured, 5),
            Cell::Num(c.expected, 5),
            Cell::text(if c.at_least { "at least".to_string() } else { format!("±{:.2e}", c.tolerance) }),
            Cell::text(&c.basis),
            Cell::text(if c.pass() { "pass" } else { "**FAIL**" }),
        ]);
    }
    let _ = writeln!(s, "{}\nCSV: [verification.csv](verification.csv)", t.markdown());
    t.write_csv(dir)?;
    let _ = writeln!(
        s,
        "\n{}",
        [
            ("Dryden", "psd-dryden"),
            ("von Kármán", "psd-von"),
            ("M1", "psd-m1"),
            ("M2", "psd-m2"),
            ("box", "box-spectra"),
            ("narrow box", "box-narrow-spectra"),
            ("shears", "downburst-profiles")
        ]
        .map(|(alt, stem)| format!("![{alt}]({stem}.{})", a.format.embedded()))
        .join("\n\n")
    );
    let p = dir.join("verification.md");
    std::fs::write(&p, s).map_err(|e| CliError(format!("cannot write {}: {e}", p.display())))?;
    Ok((checks.len(), failed))
}
