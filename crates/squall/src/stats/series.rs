//! Series statistics: moments (Pearson kurtosis, Gaussian = 3), auto- and
//! cross-correlation, and Welch's averaged-periodogram PSD (Welch, IEEE Trans. Audio
//! Electroacoust. AU-15, 1967).
//!
//! Conventions: all estimators remove the sample mean. Correlations are the *biased*
//! estimator `R(k) = (1/N) Σ (x_i − x̄)(y_{i+k} − ȳ)` (positive semidefinite; its expected
//! value is `(1 − k/N) R_true(k)`). The PSD is **one-sided, per Hz**: `∫₀^{f_s/2} S(f) df`
//! equals the variance. A one-sided spectrum per rad/s, `Φ(ω)` with `∫₀^∞ Φ dω = σ²`,
//! converts as `S(f) = 2π Φ(2πf)`.

use crate::error::{Error, Result};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// Central moments of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    /// Number of samples.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Population variance `m2 = (1/N) Σ (x − x̄)²`.
    pub variance: f64,
    /// Skewness `m3 / m2^{3/2}`.
    pub skewness: f64,
    /// Pearson kurtosis `m4 / m2²` (Gaussian = 3), the paper's "ratio of the fourth-order
    /// moment to the square of the second-order moment".
    pub kurtosis: f64,
}

impl Moments {
    /// Two-pass moments of `x`. Errors on an empty series or non-finite values.
    pub fn of(x: &[f64]) -> Result<Self> {
        if x.is_empty() {
            return Err(Error::Invalid("a series needs at least one sample".into()));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::Invalid(format!("sample {i} of the series is not finite ({})", x[i])));
        }
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let (mut m2, mut m3, mut m4) = (0.0, 0.0, 0.0);
        for v in x {
            let d = v - mean;
            let d2 = d * d;
            m2 += d2;
            m3 += d2 * d;
            m4 += d2 * d2;
        }
        let (m2, m3, m4) = (m2 / n, m3 / n, m4 / n);
        let (skewness, kurtosis) = if m2 > 0.0 { (m3 / m2.powf(1.5), m4 / (m2 * m2)) } else { (0.0, 0.0) };
        Ok(Self { count: x.len(), mean, variance: m2, skewness, kurtosis })
    }

    /// Standard deviation `√m2`.
    pub fn std_dev(&self) -> f64 {
        self.variance.sqrt()
    }

    /// Unbiased sample variance `Σ(x − x̄)²/(N − 1)` (0 for one sample).
    pub fn sample_variance(&self) -> f64 {
        if self.count > 1 { self.variance * self.count as f64 / (self.count as f64 - 1.0) } else { 0.0 }
    }
}

/// Biased cross-correlation `R_xy(k) = (1/N) Σ_i (x_i − x̄)(y_{i+k} − ȳ)` for
/// `k = 0..=max_lag` (y lags x by k samples), by FFT in O(N log N).
pub fn cross_correlation(x: &[f64], y: &[f64], max_lag: usize) -> Result<Vec<f64>> {
    if x.len() != y.len() || x.is_empty() {
        return Err(Error::Invalid(format!(
            "cross-correlation needs two equal, non-empty series (got {} and {})",
            x.len(),
            y.len()
        )));
    }
    let n = x.len();
    let max_lag = max_lag.min(n - 1);
    let len = (n + max_lag + 1).next_power_of_two();
    let mut planner = RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let mx = x.iter().sum::<f64>() / n as f64;
    let my = y.iter().sum::<f64>() / n as f64;
    let mut bx = vec![0.0; len];
    let mut by = vec![0.0; len];
    for i in 0..n {
        bx[i] = x[i] - mx;
        by[i] = y[i] - my;
    }
    let mut sx = fwd.make_output_vec();
    let mut sy = fwd.make_output_vec();
    fwd.process(&mut bx, &mut sx).map_err(|e| Error::Invalid(e.to_string()))?;
    fwd.process(&mut by, &mut sy).map_err(|e| Error::Invalid(e.to_string()))?;
    // R_xy(k) = Σ x_i y_{i+k}  ↔  conj(X) Y
    let mut prod: Vec<Complex<f64>> = sx.iter().zip(&sy).map(|(a, b)| a.conj() * b).collect();
    prod[0].im = 0.0;
    if let Some(last) = prod.last_mut() {
        last.im = 0.0;
    }
    let mut out = inv.make_output_vec();
    inv.process(&mut prod, &mut out).map_err(|e| Error::Invalid(e.to_string()))?;
    let scale = 1.0 / (len as f64 * n as f64);
    Ok(out[..=max_lag].iter().map(|v| v * scale).collect())
}

/// Biased autocorrelation `R(k)`, `k = 0..=max_lag` (see [`cross_correlation`]).
pub fn autocorrelation(x: &[f64], max_lag: usize) -> Result<Vec<f64>> {
    cross_correlation(x, x, max_lag)
}

/// Bartlett's (1946) large-sample standard error of the sample autocorrelation at lag `k`
/// of a Gaussian process with theoretical autocorrelation `rho(j)` (`rho(0) = 1`) from `n`
/// samples: `var r_k ≈ (1/n) Σ_j [ρ_j² + ρ_{j+k}ρ_{j−k} − 4ρ_kρ_jρ_{j−k} + 2ρ_k²ρ_j²]`,
/// the sum over |j| ≤ `horizon`.
pub fn bartlett_standard_error(rho: impl Fn(i64) -> f64, k: i64, n: usize, horizon: i64) -> f64 {
    let rk = rho(k);
    let mut s = 0.0;
    for j in -horizon..=horizon {
        let rj = rho(j);
        s += rj * rj + rho(j + k) * rho(j - k) - 4.0 * rk * rj * rho(j - k) + 2.0 * rk * rk * rj * rj;
    }
    (s.max(0.0) / n as f64).sqrt()
}

/// Data window for Welch's method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Periodic Hann window `0.5 − 0.5 cos(2πi/N)`.
    #[default]
    Hann,
    /// No window.
    Rectangular,
}

impl Window {
    fn weights(self, n: usize) -> Vec<f64> {
        match self {
            Window::Hann => {
                (0..n).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos()).collect()
            }
            Window::Rectangular => vec![1.0; n],
        }
    }
}

/// A one-sided power spectral density estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Frequencies `f_k = k f_s / N_seg`, Hz, from 0 to the Nyquist frequency.
    pub frequencies_hz: Vec<f64>,
    /// One-sided density, (unit of x)²/Hz.
    pub density: Vec<f64>,
    /// Number of segments averaged (the estimate at each interior frequency has about
    /// `2 × segments` χ² degrees of freedom for 50 % Hann overlap, less the overlap
    /// correlation).
    pub segments: usize,
}

impl Psd {
    /// Mean of the density over `f_lo ≤ f < f_hi` and the number of bins averaged.
    pub fn band_mean(&self, f_lo_hz: f64, f_hi_hz: f64) -> (f64, usize) {
        let (mut s, mut c) = (0.0, 0usize);
        for (f, d) in self.frequencies_hz.iter().zip(&self.density) {
            if *f >= f_lo_hz && *f < f_hi_hz {
                s += d;
                c += 1;
            }
        }
        if c == 0 { (f64::NAN, 0) } else { (s / c as f64, c) }
    }
}

/// Welch PSD of `x` sampled at `sample_rate_hz`: segments of `segment_len` samples
/// overlapping by `overlap` samples, each mean-removed and windowed; one-sided density
/// scaled so that `Σ S_k Δf` equals the mean windowed-segment power (≈ the variance).
pub fn welch_psd(x: &[f64], sample_rate_hz: f64, segment_len: usize, overlap: usize, window: Window) -> Result<Psd> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(Error::OutOfRange { name: "sample_rate_hz", value: sample_rate_hz, allowed: "finite and > 0 Hz" });
    }
    if segment_len < 2 || overlap >= segment_len || x.len() < segment_len {
        return Err(Error::Invalid(format!(
            "Welch PSD needs 2 ≤ segment_len ≤ series length and overlap < segment_len (got segment_len {segment_len}, overlap {overlap}, length {})",
            x.len()
        )));
    }
    let w = window.weights(segment_len);
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(segment_len);
    let mut buf = fft.make_input_vec();
    let mut spec = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut acc = vec![0.0; spec.len()];
    let step = segment_len - overlap;
    let mut segments = 0;
    let mut start = 0;
    while start + segment_len <= x.len() {
        let seg = &x[start..start + segment_len];
        let mean = seg.iter().sum::<f64>() / segment_len as f64;
        for i in 0..segment_len {
            buf[i] = (seg[i] - mean) * w[i];
        }
        fft.process_with_scratch(&mut buf, &mut spec, &mut scratch).map_err(|e| Error::Invalid(e.to_string()))?;
        for (a, c) in acc.iter_mut().zip(&spec) {
            *a += c.norm_sqr();
        }
        segments += 1;
        start += step;
    }
    let scale = 1.0 / (sample_rate_hz * wss * segments as f64);
    let nyquist_bin = if segment_len.is_multiple_of(2) { Some(acc.len() - 1) } else { None };
    let density: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(k, a)| if k == 0 || Some(k) == nyquist_bin { a * scale } else { 2.0 * a * scale })
        .collect();
    let frequencies_hz = (0..acc.len()).map(|k| k as f64 * sample_rate_hz / segment_len as f64).collect();
    Ok(Psd { frequencies_hz, density, segments })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{standard_normal, stream};

    #[test]
    fn moments_by_hand() {
        // x = 1, 2, 3, 4, 10: mean 4, deviations −3 −2 −1 0 6; Σd² = 50, Σd³ = 180, Σd⁴ = 1394.
        let m = Moments::of(&[1.0, 2.0, 3.0, 4.0, 10.0]).unwrap();
        assert_eq!(m.mean, 4.0);
        assert!((m.variance - 50.0 / 5.0).abs() < 1e-12);
        assert!((m.skewness - (180.0 / 5.0) / 10f64.powf(1.5)).abs() < 1e-12);
        assert!((m.kurtosis - (1394.0 / 5.0) / 100.0).abs() < 1e-12);
        assert!((m.sample_variance() - 12.5).abs() < 1e-12);
        assert!(Moments::of(&[]).is_err());
        assert!(Moments::of(&[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn gaussian_kurtosis_is_three() {
        // N = 4e5: SE of the kurtosis estimate ≈ √(24/N) = 0.0077; 5 SE bound.
        let mut r = stream(3, "stats/test");
        let x: Vec<f64> = (0..400_000).map(|_| standard_normal(&mut r)).collect();
        let m = Moments::of(&x).unwrap();
        assert!((m.kurtosis - 3.0).abs() < 5.0 * (24.0f64 / 4e5).sqrt(), "{}", m.kurtosis);
        assert!((m.variance - 1.0).abs() < 5.0 * (2.0f64 / 4e5).sqrt());
    }

    #[test]
    fn correlation_matches_direct_sum() {
        let mut r = stream(4, "stats/xc");
        let x: Vec<f64> = (0..1000).map(|_| standard_normal(&mut r)).collect();
        let y: Vec<f64> = (0..1000).map(|i| x[(i + 997) % 1000] + 0.3 * standard_normal(&mut r)).collect();
        let fast = cross_correlation(&x, &y, 20).unwrap();
        let (mx, my) = (x.iter().sum::<f64>() / 1e3, y.iter().sum::<f64>() / 1e3);
        for k in 0..=20 {
            let direct: f64 = (0..1000 - k).map(|i| (x[i] - mx) * (y[i + k] - my)).sum::<f64>() / 1e3;
            assert!((fast[k] - direct).abs() < 1e-12, "lag {k}");
        }
        // y is x delayed by 3 samples: the peak is at lag 3.
        let peak = (0..=20).max_by(|&a, &b| fast[a].total_cmp(&fast[b])).unwrap();
        assert_eq!(peak, 3);
    }

    #[test]
    fn welch_of_white_noise_is_flat_and_integrates_to_the_variance() {
        // White noise of variance σ² at f_s has one-sided density 2σ²/f_s.
        let (fs, sigma) = (50.0, 2.0);
        let mut r = stream(5, "stats/welch");
        let x: Vec<f64> = (0..200_000).map(|_| sigma * standard_normal(&mut r)).collect();
        let p = welch_psd(&x, fs, 1024, 512, Window::Hann).unwrap();
        let expected = 2.0 * sigma * sigma / fs;
        // Band of 100 bins over ~390 segments: relative SE ≈ 1/√(100·390·~1.9) ≈ 0.4 %.
        let (m, c) = p.band_mean(2.0, 6.0);
        assert!(c > 50);
        assert!((m / expected - 1.0).abs() < 0.03, "{m} vs {expected}");
        let df = fs / 1024.0;
        let total: f64 = p.density.iter().sum::<f64>() * df;
        assert!((total / (sigma * sigma) - 1.0).abs() < 0.01, "∫S df = {total}");
    }

    #[test]
    fn welch_finds_a_sinusoid() {
        // A sinusoid of amplitude A has power A²/2, concentrated at its frequency.
        let (fs, f0, a) = (100.0, 12.5, 3.0);
        let x: Vec<f64> = (0..8192).map(|i| a * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs).sin()).collect();
        let p = welch_psd(&x, fs, 1024, 512, Window::Hann).unwrap();
        let df = fs / 1024.0;
        let power: f64 = p.density.iter().sum::<f64>() * df;
        assert!((power - a * a / 2.0).abs() < 1e-3 * a * a);
        let k = (0..p.density.len()).max_by(|&i, &j| p.density[i].total_cmp(&p.density[j])).unwrap();
        assert!((p.frequencies_hz[k] - f0).abs() < 1e-9);
        assert!(welch_psd(&x, fs, 1024, 1024, Window::Hann).is_err());
        assert!(welch_psd(&x, -1.0, 1024, 0, Window::Hann).is_err());
    }
}
