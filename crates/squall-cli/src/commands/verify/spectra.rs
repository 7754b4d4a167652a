//! Verification of the time-domain models' spectra per component and of M1's kurtosis for
//! every gust series.

use super::{Check, Seeds};
use crate::error::CliResult;
use squall::profile::TurbulenceScales;
use squall::turbulence::{Intensity, TimeDomainSettings, TurbulenceKind};

/// PSD shape per component: the Welch PSD of each of u, v, w, p, q, r in octave bands up
/// to the Nyquist frequency against its theory — for the von Kármán model (the accurate,
/// band-limited filters) the exact MIL-F-8785C spectrum itself, for Dryden (exact
/// discretisation of rational filters: samples of the continuous process) the exact
/// spectrum aliased about the sampling frequency, `Σ_k S(f + k f_s)`. The record is cut
/// into 16 independent batches; a band passes within the design's accuracy (±2.7 % for the
/// accurate filters' own PSD, 0 for Dryden) plus 4 standard errors of the batch mean. The
/// bands start at the first octave with ≥ 16 Welch bins (below, the filters' exact PSD is
/// checked against the spectrum in the library's tests down to 1e-3 Hz).
pub(super) fn spectra_per_component(seeds: Seeds, checks: &mut Vec<Check>) -> CliResult {
    use squall::spectra::Component as C;
    use squall::stats::{Window, welch_psd};
    let scales = TurbulenceScales::isotropic(1.5, 533.0)?;
    let (v, dt, n, seg, batches) = (77.0, 0.01, 1usize << 21, 4096usize, 16usize);
    let fs = 1.0 / dt;
    let df = fs / seg as f64;
    for (kind, label, aliased, design) in [
        (TurbulenceKind::VonKarman, "von Kármán (accurate filters)", false, 0.027),
        (TurbulenceKind::Dryden, "Dryden", true, 0.0),
    ] {
        let settings = TimeDomainSettings::default();
        let mut m = kind.build(Intensity::Fixed(scales), settings, v, 300.0, dt, seeds.nth(7))?;
        let mut rec: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(n)).collect();
        for _ in 0..n {
            let g = m.step(v, 300.0, dt);
            for (r, x) in rec.iter_mut().zip([g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s]) {
                r.push(x);
            }
        }
        for (c, name) in [(C::U, "u"), (C::V, "v"), (C::W, "w"), (C::P, "p"), (C::Q, "q"), (C::R, "r")] {
            let x = &rec[c as usize];
            let psds = x
                .chunks(n / batches)
                .map(|b| welch_psd(b, fs, seg, seg / 2, Window::Hann))
                .collect::<squall::Result<Vec<_>>>()?;
            let theory = |f: f64| -> squall::Result<f64> {
                let s = |f: f64| squall::turbulence::model_psd_per_hz(kind, c, &scales, &settings, v, f);
                let mut sum = s(f)?;
                if aliased {
                    for k in 1..=50 {
                        sum += s(k as f64 * fs + f)? + s(k as f64 * fs - f)?;
                    }
                }
                Ok(sum)
            };
            // (deviation, tolerance, band start) of the band closest to failing
            let mut worst = (0.0f64, 1.0f64, 0.0f64);
            let mut f_lo = 16.0 * df;
            while f_lo < fs / 2.0 - 1e-9 {
                let f_hi = (2.0 * f_lo).min(fs / 2.0 + 1e-9);
                let freqs: Vec<f64> =
                    psds[0].frequencies_hz.iter().copied().filter(|f| *f >= f_lo && *f < f_hi).collect();
                let want = freqs.iter().map(|f| theory(*f)).sum::<squall::Result<f64>>()? / freqs.len() as f64;
                let ratios: Vec<f64> = psds.iter().map(|p| p.band_mean(f_lo, f_hi).0 / want).collect();
                let mean = ratios.iter().sum::<f64>() / batches as f64;
                let se = (ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (batches - 1) as f64).sqrt()
                    / (batches as f64).sqrt();
                let tol = design + 4.0 * se;
                if (mean - 1.0).abs() / tol > worst.0.abs() / worst.1 {
                    worst = (mean - 1.0, tol, f_lo);
                }
                f_lo = f_hi;
            }
            checks.push(Check {
                area: "time-domain turbulence",
                what: format!("{label}: Welch PSD of {name}_G over its theory, octaves from {:.2} Hz to Nyquist", 16.0 * df),
                measured: worst.0,
                expected: 0.0,
                tolerance: worst.1,
                at_least: false,
                basis: format!(
                    "the octave closest to failing (from {:.3} Hz): {} + 4 SE over {batches} batches; {n} samples at {fs} \
                     Hz, V = 77 m/s, σ = 1.5 m/s, L = 533 m; theory {}",
                    worst.2,
                    if design > 0.0 { "±2.7 % design" } else { "0" },
                    if aliased { "aliased about f_s (exact sampling)" } else { "in band (band-limited design)" }
                ),
            });
        }
    }
    Ok(())
}

/// M1's kurtosis for every component: σ(t) multiplies all six outputs, so each has the
/// kurtosis of the modulation, 5 (Eqs. 15–16).
pub(super) fn m1_kurtosis(seeds: Seeds, checks: &mut Vec<Check>) -> CliResult {
    let scales = TurbulenceScales::isotropic(1.0, 300.0)?;
    let (v, dt, n) = (77.0, 0.02, 1usize << 22);
    let settings = TimeDomainSettings { kurtosis: 5.0, ..Default::default() };
    let mut m = TurbulenceKind::M1.build(Intensity::Fixed(scales), settings, v, 300.0, dt, seeds.nth(11))?;
    let batches = 32usize;
    let per = n / batches;
    // per batch and component: Σx², Σx⁴
    let mut acc = vec![[[0.0f64; 2]; 6]; batches];
    for k in 0..n {
        let g = m.step(v, 300.0, dt);
        for (a, x) in acc[k / per].iter_mut().zip([g.u_m_s, g.v_m_s, g.w_m_s, g.p_rad_s, g.q_rad_s, g.r_rad_s]) {
            a[0] += x * x;
            a[1] += x.powi(4);
        }
    }
    for (c, name) in ["u", "v", "w", "p", "q", "r"].iter().enumerate() {
        let ks: Vec<f64> = acc
            .iter()
            .map(|b| {
                let (m2, m4) = (b[c][0] / per as f64, b[c][1] / per as f64);
                m4 / (m2 * m2)
            })
            .collect();
        let mean = ks.iter().sum::<f64>() / batches as f64;
        let se = (ks.iter().map(|k| (k - mean).powi(2)).sum::<f64>() / (batches - 1) as f64).sqrt()
            / (batches as f64).sqrt();
        checks.push(Check {
            area: "time-domain turbulence",
            what: format!("M1: kurtosis of {name}_G (paper: 5 for every gust series)"),
            measured: mean,
            expected: 5.0,
            tolerance: 4.0 * se,
            at_least: false,
            basis: format!("4 batch-means SE ({se:.3}) of the per-batch kurtosis; {n} samples"),
        });
    }
    Ok(())
}
