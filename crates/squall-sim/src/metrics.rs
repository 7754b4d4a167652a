//! Flight-path deterioration parameters, Robinson & Reid (1990) Eqs. 19–22 (after Frost,
//! Turkel & McCarthy, AIAA 82-0215), with the typos fixed as in docs/models.md §4.1:
//!
//! `GS+ = (1/T_GS+) ∫_{H ≥ H_G/S} (H/H_G/S) dt`, `GS− = (1/T_GS−) ∫_{H < H_G/S} (H/H_G/S) dt`,
//! `V+ = (1/T_V+) ∫_{V ≥ V_A} (V − V_A) dt`, `V− = (1/T_V−) ∫_{V < V_A} (V − V_A) dt` (m/s),
//! T_• the time spent in each condition; a parameter is undefined (`None`) when its time is
//! zero.
//!
//! **Window** (docs/models.md §4.1): H/H_G/S blows up as the glide-slope height goes to
//! zero, so samples count only while `H_G/S ≥ min_glide_slope_height_m` (default 30 m) and,
//! when a go-around is flagged, only before it (the climb-out would otherwise dominate GS+).

use serde::{Deserialize, Serialize};

/// One sample of an approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproachSample {
    /// Time, s.
    pub t_s: f64,
    /// Aircraft c.g. height above ground H, m.
    pub height_m: f64,
    /// Glide-slope height above ground at the aircraft's position H_G/S, m.
    pub glide_slope_height_m: f64,
    /// Airspeed V, m/s.
    pub airspeed_m_s: f64,
    /// True once the pilot has initiated a go-around or recovery.
    pub go_around: bool,
}

/// The window over which the FPDPs are evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FpdpWindow {
    /// Samples count while H_G/S is at least this, m.
    pub min_glide_slope_height_m: f64,
    /// Stop at the first go-around sample.
    pub stop_at_go_around: bool,
}

impl Default for FpdpWindow {
    fn default() -> Self {
        Self { min_glide_slope_height_m: 30.0, stop_at_go_around: true }
    }
}

/// The four parameters (None = undefined, the condition never held).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fpdp {
    /// GS+ (dimensionless, ≥ 1 when defined).
    pub gs_plus: Option<f64>,
    /// GS− (dimensionless, < 1 when defined).
    pub gs_minus: Option<f64>,
    /// V+, m/s (≥ 0).
    pub v_plus_m_s: Option<f64>,
    /// V−, m/s (< 0).
    pub v_minus_m_s: Option<f64>,
}

/// Eqs. 19–22 over a time history (trapezoidal weights; each sample carries half of the
/// intervals on either side), for the approach speed `approach_speed_m_s` (the paper's
/// V_A = 77 m/s).
pub fn fpdp(samples: &[ApproachSample], approach_speed_m_s: f64, window: FpdpWindow) -> Fpdp {
    let n = samples.len();
    let (mut t_gp, mut i_gp, mut t_gm, mut i_gm) = (0.0, 0.0, 0.0, 0.0);
    let (mut t_vp, mut i_vp, mut t_vm, mut i_vm) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let s = &samples[k];
        if window.stop_at_go_around && s.go_around {
            break;
        }
        if !(s.glide_slope_height_m >= window.min_glide_slope_height_m) {
            continue;
        }
        let dt_prev = if k > 0 { s.t_s - samples[k - 1].t_s } else { 0.0 };
        let dt_next = if k + 1 < n { samples[k + 1].t_s - s.t_s } else { 0.0 };
        let w = 0.5 * (dt_prev + dt_next);
        let ratio = s.height_m / s.glide_slope_height_m;
        // R&R Eqs. 19–20: GS± the time averages of H/H_G/S above and below the glide slope
        if s.height_m >= s.glide_slope_height_m {
            t_gp += w;
            i_gp += w * ratio;
        } else {
            t_gm += w;
            i_gm += w * ratio;
        }
        // R&R Eqs. 21–22: V± the time averages of V − V_A above and below the approach speed
        let dv = s.airspeed_m_s - approach_speed_m_s;
        if dv >= 0.0 {
            t_vp += w;
            i_vp += w * dv;
        } else {
            t_vm += w;
            i_vm += w * dv;
        }
    }
    let q = |i: f64, t: f64| if t > 0.0 { Some(i / t) } else { None };
    Fpdp { gs_plus: q(i_gp, t_gp), gs_minus: q(i_gm, t_gm), v_plus_m_s: q(i_vp, t_vp), v_minus_m_s: q(i_vm, t_vm) }
}

/// Running means and variances (Welford's algorithm) of `K` channels sampled together (the
/// channels of one zone): one count for all, converted to a float once per sample.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Welford<const K: usize> {
    n: u64,
    pub(crate) mean: [f64; K],
    m2: [f64; K],
}

impl<const K: usize> Default for Welford<K> {
    fn default() -> Self {
        Self { n: 0, mean: [0.0; K], m2: [0.0; K] }
    }
}

impl<const K: usize> Welford<K> {
    /// Add one sample of every channel.
    #[inline]
    pub(crate) fn push(&mut self, x: [f64; K]) {
        self.n += 1;
        let n = self.n as f64;
        for k in 0..K {
            let d = x[k] - self.mean[k];
            self.mean[k] += d / n;
            self.m2[k] += d * (x[k] - self.mean[k]);
        }
    }

    /// The sample standard deviation of channel `k` (0 below two samples).
    pub(crate) fn sd(&self, k: usize) -> f64 {
        if self.n > 1 { (self.m2[k] / (self.n - 1) as f64).sqrt() } else { 0.0 }
    }
}

/// Mean and standard deviation of one channel in one zone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelStats {
    /// Channel name (with unit).
    pub channel: String,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
}

/// Statistics of one zone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZoneStats {
    /// Zone 1–7.
    pub zone: u8,
    /// Time spent in it, s.
    pub duration_s: f64,
    /// Per channel.
    pub channels: Vec<ChannelStats>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn history(f: impl Fn(f64) -> (f64, f64, f64), periods: f64, n: usize) -> Vec<ApproachSample> {
        (0..=n)
            .map(|k| {
                let t = periods * 2.0 * PI * k as f64 / n as f64;
                let (h, hgs, v) = f(t);
                ApproachSample { t_s: t, height_m: h, glide_slope_height_m: hgs, airspeed_m_s: v, go_around: false }
            })
            .collect()
    }

    /// docs/verification.md, check 24: V = V_A + A sin ωt over whole periods ⇒ V± = ±2A/π
    /// (A = 5: 3.18310); H = H_G/S (1 + a sin ωt) ⇒ GS± = 1 ± 2a/π.
    #[test]
    fn sine_tests() {
        let (va, amp, a) = (77.0, 5.0, 0.2);
        let n = 300_000;
        let h = history(|t| (300.0 * (1.0 + a * t.sin()), 300.0, va + amp * t.sin()), 3.0, n);
        let f = fpdp(&h, va, FpdpWindow::default());
        // The samples at the six zero crossings each move about half a step Δt of time
        // between the classes: relative error ~ 6·Δt/(2·3·2π) with Δt = 6π/n, i.e. ≈ 1e-5 —
        // bound 5e-5 relative.
        let tol = |x: f64| 5e-5 * x.abs();
        assert!((f.v_plus_m_s.unwrap() - 2.0 * amp / PI).abs() < tol(3.18), "{f:?}");
        assert!((f.v_minus_m_s.unwrap() + 2.0 * amp / PI).abs() < tol(3.18));
        assert!((2.0 * amp / PI - 3.18310).abs() < 1e-5);
        assert!((f.gs_plus.unwrap() - (1.0 + 2.0 * a / PI)).abs() < tol(1.0));
        assert!((f.gs_minus.unwrap() - (1.0 - 2.0 * a / PI)).abs() < tol(1.0));
    }

    /// Constant H = 1.1 H_G/S ⇒ GS+ = 1.1, GS− undefined; the window drops samples below
    /// 30 m of glide-slope height and after a go-around.
    #[test]
    fn constant_offset_and_window() {
        let mut h = history(|t| (1.1 * (300.0 - t), 300.0 - t, 80.0), 10.0, 1000);
        let f = fpdp(&h, 77.0, FpdpWindow::default());
        assert!((f.gs_plus.unwrap() - 1.1).abs() < 1e-12);
        assert_eq!(f.gs_minus, None);
        assert_eq!(f.v_minus_m_s, None);
        assert!((f.v_plus_m_s.unwrap() - 3.0).abs() < 1e-12);
        // below the window: an excursion under 30 m of glide-slope height is ignored
        let low = history(|t| (0.5 * (20.0 - t / 10.0), 20.0 - t / 10.0, 70.0), 1.0, 100);
        let f = fpdp(&low, 77.0, FpdpWindow::default());
        assert_eq!((f.gs_plus, f.gs_minus, f.v_plus_m_s, f.v_minus_m_s), (None, None, None, None));
        // after a go-around nothing counts
        for s in h.iter_mut().skip(500) {
            s.go_around = true;
            s.height_m = 3.0 * s.glide_slope_height_m;
        }
        let f = fpdp(&h, 77.0, FpdpWindow::default());
        assert!((f.gs_plus.unwrap() - 1.1).abs() < 1e-12);
        let all = fpdp(&h, 77.0, FpdpWindow { stop_at_go_around: false, ..FpdpWindow::default() });
        assert!(all.gs_plus.unwrap() > 1.5);
    }
}
