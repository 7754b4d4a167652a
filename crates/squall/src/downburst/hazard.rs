//! Windshear hazard: the F-factor and the 14 CFR Part 60 cue magnitudes.
//!
//! * **F-factor** (Bowles, NASA Langley; Proctor, Hinton & Bowles 2000, "A windshear hazard
//!   index"): `F = (dW_x/dt)/g − w_h/V`, with W_x the horizontal wind along the track
//!   (tailwind positive), its rate taken along the trajectory (`∂W/∂t + (∇W) V_E`), w_h the
//!   vertical wind (up positive) and V the airspeed. F > 0 is a loss of climb performance
//!   of about F·V; the widely quoted hazard threshold is F averaged over 1 km ≥ 0.105
//!   (docs/models.md §3.5: not confirmed against the primary text). [`FFactorAverage`] keeps
//!   that 1-km average in constant memory and time (10 m bins).
//! * **Part 60 cues** (14 CFR Part 60 App. A Attachment 5; TP 9685 App. 2-D): a windshear
//!   model must be able to produce a rapid airspeed change ≥ 15 kt, a rapid vertical-speed
//!   change ≥ 500 ft/min and a rapid pitch change ≥ 5°. [`CueSummary`] measures the largest
//!   changes within a time window of a history.

use crate::field::{Vec3, WindSample};
use crate::units::{FOOT_M, KNOT_M_S, STANDARD_GRAVITY_M_S2};
use serde::Serialize;

/// Instantaneous F-factor from a wind sample at the aircraft, its inertial velocity `V_E`
/// (NED, m/s) and airspeed (m/s). The track direction is that of the horizontal ground
/// velocity (north if the aircraft is not moving horizontally). Zero airspeed gives the
/// shear term only.
pub fn f_factor(s: &WindSample, velocity_ned_m_s: &Vec3, airspeed_m_s: f64) -> f64 {
    let h = Vec3::new(velocity_ned_m_s.x, velocity_ned_m_s.y, 0.0);
    let n = h.norm();
    let track = if n > 1e-9 { h / n } else { Vec3::new(1.0, 0.0, 0.0) };
    let rate = s.rate_along(velocity_ned_m_s);
    let shear = track.dot(&rate) / STANDARD_GRAVITY_M_S2;
    let w_up = -s.wind_ned_m_s.z;
    let vertical = if airspeed_m_s > 1e-6 { w_up / airspeed_m_s } else { 0.0 };
    shear - vertical
}

/// Number of 10 m bins in the 1 km window.
const BINS: usize = 100;
const BIN_M: f64 = 10.0;

/// The F-factor averaged over the last 1 km of path (distance-weighted), in constant time
/// and memory: F·ds is accumulated into 10 m bins and the window sums the last 100 bins.
#[derive(Debug, Clone)]
pub struct FFactorAverage {
    bins: [f64; BINS],
    lengths: [f64; BINS],
    head: usize,
    filled_m: f64,
    sum: f64,
    length: f64,
}

impl Default for FFactorAverage {
    fn default() -> Self {
        Self { bins: [0.0; BINS], lengths: [0.0; BINS], head: 0, filled_m: 0.0, sum: 0.0, length: 0.0 }
    }
}

impl FFactorAverage {
    /// An empty average.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add the F-factor `f` over a path increment `ds_m` (m, ≥ 0) and return the average
    /// over the last 1 km (or over the path so far when shorter).
    pub fn push(&mut self, f: f64, ds_m: f64) -> f64 {
        let mut ds = if ds_m.is_finite() && ds_m > 0.0 { ds_m } else { 0.0 };
        while ds > 0.0 {
            let room = BIN_M - self.filled_m;
            let take = ds.min(room);
            self.bins[self.head] += f * take;
            self.lengths[self.head] += take;
            self.sum += f * take;
            self.length += take;
            self.filled_m += take;
            ds -= take;
            if self.filled_m >= BIN_M {
                self.head = (self.head + 1) % BINS;
                self.sum -= self.bins[self.head];
                self.length -= self.lengths[self.head];
                self.bins[self.head] = 0.0;
                self.lengths[self.head] = 0.0;
                self.filled_m = 0.0;
            }
            if take == 0.0 {
                break;
            }
        }
        self.average()
    }

    /// The current average (0 before any path).
    pub fn average(&self) -> f64 {
        if self.length > 0.0 { self.sum / self.length } else { 0.0 }
    }
}

/// Largest changes within a time window of a history, against the Part 60 cue thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct CueSummary {
    /// Window, s.
    pub window_s: f64,
    /// Largest |ΔV| of the airspeed within the window, m/s.
    pub airspeed_change_m_s: f64,
    /// Largest |Δ(vertical speed)| within the window, m/s.
    pub vertical_speed_change_m_s: f64,
    /// Largest |Δθ| within the window, rad (NaN when no pitch history was given).
    pub pitch_change_rad: f64,
    /// ≥ 15 kt.
    pub airspeed_cue: bool,
    /// ≥ 500 ft/min.
    pub vertical_speed_cue: bool,
    /// ≥ 5°.
    pub pitch_cue: bool,
}

/// 15 kt in m/s.
pub const PART60_AIRSPEED_CHANGE_M_S: f64 = 15.0 * KNOT_M_S;
/// 500 ft/min in m/s.
pub const PART60_VERTICAL_SPEED_CHANGE_M_S: f64 = 500.0 * FOOT_M / 60.0;
/// 5° in rad.
pub const PART60_PITCH_CHANGE_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The largest `|x[j] − x[i]|` with `i < j` and `t[j] − t[i] ≤ window`: one pass with the
/// window's running maximum and minimum in monotone deques, O(n) whatever the window
/// holds.
fn max_change(t: &[f64], x: &[f64], window: f64) -> f64 {
    use std::collections::VecDeque;
    let n = t.len().min(x.len());
    let mut best: f64 = 0.0;
    // indices of the window's candidates for its maximum (values decreasing) and minimum
    // (values increasing); reserved once, so the allocations do not depend on the history
    let (mut hi, mut lo): (VecDeque<usize>, VecDeque<usize>) = (VecDeque::with_capacity(n), VecDeque::with_capacity(n));
    let mut start = 0;
    for j in 0..n {
        while start < j && t[j] - t[start] > window {
            start += 1;
        }
        for q in [&mut hi, &mut lo] {
            while q.front().is_some_and(|&i| i < start) {
                q.pop_front();
            }
        }
        if let (Some(&i), Some(&k)) = (hi.front(), lo.front()) {
            best = best.max((x[i] - x[j]).abs()).max((x[j] - x[k]).abs());
        }
        while hi.back().is_some_and(|&i| x[i] <= x[j]) {
            hi.pop_back();
        }
        hi.push_back(j);
        while lo.back().is_some_and(|&i| x[i] >= x[j]) {
            lo.pop_back();
        }
        lo.push_back(j);
    }
    best
}

impl CueSummary {
    /// From a history of times (s, increasing), airspeed (m/s), vertical speed (m/s, any
    /// sign convention) and optionally pitch attitude (rad).
    pub fn from_history(
        t_s: &[f64],
        airspeed_m_s: &[f64],
        vertical_speed_m_s: &[f64],
        pitch_rad: Option<&[f64]>,
        window_s: f64,
    ) -> Self {
        let dv = max_change(t_s, airspeed_m_s, window_s);
        let dh = max_change(t_s, vertical_speed_m_s, window_s);
        let dp = pitch_rad.map_or(f64::NAN, |p| max_change(t_s, p, window_s));
        Self {
            window_s,
            airspeed_change_m_s: dv,
            vertical_speed_change_m_s: dh,
            pitch_change_rad: dp,
            airspeed_cue: dv >= PART60_AIRSPEED_CHANGE_M_S,
            vertical_speed_cue: dh >= PART60_VERTICAL_SPEED_CHANGE_M_S,
            pitch_cue: dp >= PART60_PITCH_CHANGE_RAD,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Mat3;

    /// F from its definition: a steady along-track shear dW_x/dx = 0.002 1/s flown at
    /// 77 m/s gives 0.154/g; a 5 m/s downdraft at 77 m/s adds 5/77.
    #[test]
    fn f_factor_by_hand() {
        let mut g = Mat3::zeros();
        g[(0, 0)] = 0.002;
        let s = WindSample {
            wind_ned_m_s: Vec3::new(0.0, 0.0, 5.0),
            gradient_ned_per_s: g,
            time_rate_ned_m_s2: Vec3::zeros(),
        };
        let f = f_factor(&s, &Vec3::new(77.0, 0.0, 0.0), 77.0);
        assert!((f - (0.002 * 77.0 / STANDARD_GRAVITY_M_S2 + 5.0 / 77.0)).abs() < 1e-12);
        // Flying south, W_x falls along the track, so the tailwind −W_x grows: same F.
        let f2 = f_factor(&s, &Vec3::new(-77.0, 0.0, 0.0), 77.0);
        assert!((f2 - f).abs() < 1e-12);
    }

    #[test]
    fn one_km_average() {
        let mut a = FFactorAverage::new();
        // 500 m at F = 0.2, then 1500 m at F = 0.05: after 1 km of the latter the average
        // is 0.05; midway (500 m into it) it is (0.2·500 + 0.05·500)/1000 = 0.125.
        for _ in 0..500 {
            a.push(0.2, 1.0);
        }
        assert!((a.average() - 0.2).abs() < 1e-12);
        for _ in 0..500 {
            a.push(0.05, 1.0);
        }
        assert!((a.average() - 0.125).abs() < 0.01 * 0.125 + 0.2 * BIN_M / 1000.0, "{}", a.average());
        for _ in 0..1000 {
            a.push(0.05, 1.0);
        }
        assert!((a.average() - 0.05).abs() < 1e-9);
        assert_eq!(FFactorAverage::new().push(1.0, f64::NAN), 0.0);
    }

    /// The one-pass window maximum agrees with the pairwise scan, and a long history
    /// whose window holds every sample stays linear (the pairwise scan would take 10¹¹
    /// differences here).
    #[test]
    fn max_change_matches_the_pairwise_scan_in_linear_time() {
        let brute = |t: &[f64], x: &[f64], w: f64| {
            let mut best: f64 = 0.0;
            for j in 0..t.len() {
                for i in 0..j {
                    if t[j] - t[i] <= w {
                        best = best.max((x[j] - x[i]).abs());
                    }
                }
            }
            best
        };
        let mut s = 12345u64;
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.05).collect();
        let x: Vec<f64> =
            (0..2000).map(|_| (crate::rng::splitmix64(&mut s) >> 11) as f64 / (1u64 << 53) as f64).collect();
        for w in [0.0, 0.05, 0.3, 7.0, 1e9] {
            assert_eq!(max_change(&t, &x, w), brute(&t, &x, w), "window {w}");
        }
        let n: usize = 400_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let x: Vec<f64> = (0..n).map(|i| ((i * 7919) % 1000) as f64).collect();
        let start = std::time::Instant::now();
        assert_eq!(max_change(&t, &x, 1e12), 999.0);
        assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    }

    #[test]
    fn cue_thresholds() {
        let t: Vec<f64> = (0..600).map(|i| i as f64 * 0.1).collect();
        let v: Vec<f64> = t.iter().map(|t| 77.0 - 8.0 * (t / 10.0).min(1.0)).collect();
        let h: Vec<f64> = t.iter().map(|t| -3.0 - 0.3 * t).collect();
        let c = CueSummary::from_history(&t, &v, &h, None, 30.0);
        assert!((c.airspeed_change_m_s - 8.0).abs() < 1e-9 && c.airspeed_cue); // 8 m/s > 7.72 m/s
        assert!((c.vertical_speed_change_m_s - 9.0).abs() < 1e-6 && c.vertical_speed_cue);
        assert!(c.pitch_change_rad.is_nan() && !c.pitch_cue);
        assert!((PART60_AIRSPEED_CHANGE_M_S - 7.7167).abs() < 1e-4);
        assert!((PART60_VERTICAL_SPEED_CHANGE_M_S - 2.54).abs() < 1e-9);
    }
}

/// The hazard a wind field presents along a straight glide path flown at a constant
/// inertial speed, with no pilot or aircraft response: the F-factor history, its 1-km
/// average, and the Part 60 cue magnitudes of the wind itself (the airspeed change is the
/// change of the headwind along the track, the vertical-speed change that of the vertical
/// wind) over `window_s`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathHazard {
    /// Distance flown, m, per sample.
    pub distance_m: Vec<f64>,
    /// Instantaneous F-factor per sample.
    pub f_factor: Vec<f64>,
    /// 1-km average F-factor per sample.
    pub f_factor_1km: Vec<f64>,
    /// Largest 1-km average.
    pub max_f_factor_1km: f64,
    /// Part 60 cue summary of the wind along the path.
    pub cues: CueSummary,
}

/// Fly `field` at time-frozen `t_s` along the straight line from `start_ned_m` to
/// `end_ned_m` at `speed_m_s` (inertial, constant; also used as the airspeed in F),
/// sampling every `step_s`.
pub fn along_path(
    field: &dyn crate::field::WindField,
    start_ned_m: Vec3,
    end_ned_m: Vec3,
    speed_m_s: f64,
    step_s: f64,
    window_s: f64,
) -> PathHazard {
    let d = end_ned_m - start_ned_m;
    let len = d.norm();
    let dir = if len > 0.0 { d / len } else { Vec3::new(1.0, 0.0, 0.0) };
    let v = dir * speed_m_s;
    let track = Vec3::new(dir.x, dir.y, 0.0).try_normalize(1e-12).unwrap_or(Vec3::new(1.0, 0.0, 0.0));
    let n = if speed_m_s > 0.0 && step_s > 0.0 { (len / (speed_m_s * step_s)).floor() as usize + 1 } else { 1 };
    let mut avg = FFactorAverage::new();
    let (mut dist, mut ff, mut f1, mut t, mut head, mut up) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    for k in 0..n {
        let s = (k as f64 * speed_m_s * step_s).min(len);
        let p = start_ned_m + dir * s;
        let w = field.sample(p, k as f64 * step_s);
        let f = f_factor(&w, &v, speed_m_s);
        dist.push(s);
        ff.push(f);
        f1.push(avg.push(f, if k == 0 { 0.0 } else { speed_m_s * step_s }));
        t.push(k as f64 * step_s);
        // airspeed = speed + headwind = speed − W·track
        head.push(speed_m_s - w.wind_ned_m_s.dot(&track));
        up.push(-w.wind_ned_m_s.z);
    }
    let cues = CueSummary::from_history(&t, &head, &up, None, window_s);
    let max_f = f1.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    PathHazard { distance_m: dist, f_factor: ff, f_factor_1km: f1, max_f_factor_1km: max_f, cues }
}
