//! Windshear cue evaluation in the manner of 14 CFR Part 60, Appendix A, Attachment 5
//! (docs/part60.md): from an aircraft's flown time history, each cue's value against its
//! threshold, the airspeed stagnation during the takeoff roll, the initiation point and the
//! survival outcome. This is a certification-style check of the model, not a
//! qualification of a training device.
//!
//! * **Rapid changes** (§3.a(1), (3), (4)): the largest airspeed, vertical-speed and pitch
//!   changes within [`CUE_WINDOW_S`] (the window of [`crate::sim::Summary::part60_cues`]),
//!   against 15 kt, 500 ft/min and 5°.
//! * **Airspeed stagnation during the takeoff roll** (§3.a(2)), squall's definition
//!   ([`stagnation_cue`]): over 3 s of the roll the airspeed gains at most half of what the
//!   ground speed gains (the wind takes at least half of the acceleration).
//! * **Initiation point** (§4.b: "where windshear onset is or should be recognized"):
//!   squall places it where the shear run flown without recovery first reaches any of the
//!   rapid-change cues ([`first_cue`]).

use crate::sim::{Outcome, Row, Summary};
use squall::downburst::hazard::{
    PART60_AIRSPEED_CHANGE_M_S, PART60_PITCH_CHANGE_RAD, PART60_VERTICAL_SPEED_CHANGE_M_S,
};
use squall::units::{FOOT_M, KNOT_M_S};

/// Window of a "rapid" change, s (that of the run summary's cues).
pub const CUE_WINDOW_S: f64 = 60.0;

/// The limit descent velocity of the landing gear, m/s (10 ft/s, 14 CFR 25.473): a
/// contact faster than this is a crash in [`survival`].
pub const LIMIT_SINK_RATE_M_S: f64 = 10.0 * FOOT_M;

/// Which cue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CueKind {
    /// Rapid airspeed change ≥ 15 kt.
    Airspeed,
    /// Airspeed stagnation during the takeoff roll.
    Stagnation,
    /// Rapid vertical-speed change ≥ 500 ft/min.
    VerticalSpeed,
    /// Rapid pitch change ≥ 5°.
    Pitch,
}

impl CueKind {
    /// Short name with the threshold, for tables.
    pub fn label(self) -> &'static str {
        match self {
            CueKind::Airspeed => "airspeed change",
            CueKind::Stagnation => "airspeed stagnation on the roll",
            CueKind::VerticalSpeed => "vertical-speed change",
            CueKind::Pitch => "pitch change",
        }
    }

    /// Display unit of [`Cue::value`] and [`Cue::threshold`].
    pub fn unit(self) -> &'static str {
        match self {
            CueKind::Airspeed => "kt",
            CueKind::Stagnation => "share",
            CueKind::VerticalSpeed => "ft/min",
            CueKind::Pitch => "deg",
        }
    }
}

/// One cue's evaluation, in the display unit of its kind (kt, s, ft/min, deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cue {
    /// Which cue.
    pub kind: CueKind,
    /// Measured value (the largest change within the window; the wind's largest share of
    /// the roll's acceleration).
    pub value: f64,
    /// Threshold.
    pub threshold: f64,
    /// `value ≥ threshold`.
    pub pass: bool,
}

/// The rows a cue evaluation reads: those at or above `min_height_m` (c.g. height; the
/// flare alone changes the sink rate by about 500 ft/min, so an approach is read above
/// 30 m) and, with `before_recovery`, those up to the recovery's first row (the cues are
/// those that lead to the recovery, not the recovery's own pitch-up and climb).
pub fn cue_rows(rows: &[Row], min_height_m: f64, before_recovery: bool) -> Vec<&Row> {
    let end = match rows.iter().position(|r| r.recovery != 0) {
        Some(i) if before_recovery => i + 1,
        _ => rows.len(),
    };
    rows[..end].iter().filter(|r| r.height_m >= min_height_m).collect()
}

/// The rapid-change cues of a history (airspeed, vertical speed, pitch), in display units.
pub fn rapid_change_cues(rows: &[&Row]) -> [Cue; 3] {
    let t: Vec<f64> = rows.iter().map(|r| r.t_s).collect();
    let v: Vec<f64> = rows.iter().map(|r| r.airspeed_m_s).collect();
    let h: Vec<f64> = rows.iter().map(|r| r.vertical_speed_m_s).collect();
    let th: Vec<f64> = rows.iter().map(|r| r.theta_deg.to_radians()).collect();
    let c = squall::downburst::hazard::CueSummary::from_history(&t, &v, &h, Some(&th), CUE_WINDOW_S);
    let fpm = 60.0 / FOOT_M;
    let cue = |kind, value: f64, threshold: f64| Cue { kind, value, threshold, pass: value >= threshold };
    [
        cue(CueKind::Airspeed, c.airspeed_change_m_s / KNOT_M_S, PART60_AIRSPEED_CHANGE_M_S / KNOT_M_S),
        cue(CueKind::VerticalSpeed, c.vertical_speed_change_m_s * fpm, PART60_VERTICAL_SPEED_CHANGE_M_S * fpm),
        cue(CueKind::Pitch, c.pitch_change_rad.to_degrees(), PART60_PITCH_CHANGE_RAD.to_degrees()),
    ]
}

/// A takeoff's history as the shear alone changed it: each row of `shear` with its airspeed,
/// vertical speed and pitch minus those of the calm run `calm` at the same time since brake
/// release (same scenario, weight, configuration and pilot; matched by `t_s`, rows past
/// the calm run's end dropped). A normal takeoff changes all three far beyond the Part 60
/// thresholds by itself, so the rapid-change cues and the initiation point of a takeoff
/// shear are read from these rows (docs/part60.md); the calm run against itself shows none.
pub fn against_calm(shear: &[&Row], calm: &[Row]) -> Vec<Row> {
    let mut out = Vec::with_capacity(shear.len());
    for r in shear {
        let i = calm.partition_point(|c| c.t_s < r.t_s - 1e-9);
        let Some(c) = calm.get(i).filter(|c| (c.t_s - r.t_s).abs() < 1e-6) else { continue };
        out.push(Row {
            airspeed_m_s: r.airspeed_m_s - c.airspeed_m_s,
            vertical_speed_m_s: r.vertical_speed_m_s - c.vertical_speed_m_s,
            theta_deg: r.theta_deg - c.theta_deg,
            ..**r
        });
    }
    out
}

/// A channel of a row.
type Channel = fn(&Row) -> f64;

/// The rapid-change cues in the order ties are broken: each cue, its threshold (in the
/// channel's unit) and its channel.
const CUES: [(CueKind, f64, Channel); 3] = [
    (CueKind::Airspeed, PART60_AIRSPEED_CHANGE_M_S, |r| r.airspeed_m_s),
    (CueKind::VerticalSpeed, PART60_VERTICAL_SPEED_CHANGE_M_S, |r| r.vertical_speed_m_s),
    (CueKind::Pitch, PART60_PITCH_CHANGE_RAD.to_degrees(), |r| r.theta_deg),
];

/// The first sample at which any rapid-change cue is reached (some earlier sample within
/// [`CUE_WINDOW_S`] differs by at least the threshold): its index and the cue. The sample
/// is found in one pass per channel with the window's running maximum and minimum
/// (monotone deques), O(n) whatever the window holds or the logging rate; the cue at it
/// is the one the nearest earlier sample reaches (ties in the order airspeed, vertical
/// speed, pitch), from a scan of that one window.
pub fn first_cue(rows: &[&Row]) -> Option<(usize, CueKind)> {
    let thresholds = CUES;
    let j = thresholds.iter().filter_map(|(_, thr, f)| first_exceedance(rows, *thr, *f)).min()?;
    for i in (0..j).rev() {
        if rows[j].t_s - rows[i].t_s > CUE_WINDOW_S {
            break;
        }
        for (kind, thr, f) in &thresholds {
            if (f(rows[j]) - f(rows[i])).abs() >= *thr {
                return Some((j, *kind));
            }
        }
    }
    None
}

/// The first index `j` with an earlier sample `i` (`t_j − t_i ≤` [`CUE_WINDOW_S`]) such
/// that `|x_j − x_i| ≥ threshold`, `x` the channel `f`.
fn first_exceedance(rows: &[&Row], threshold: f64, f: Channel) -> Option<usize> {
    use std::collections::VecDeque;
    // earlier samples in the window: candidates for its maximum (values decreasing) and
    // its minimum (values increasing)
    let (mut hi, mut lo): (VecDeque<usize>, VecDeque<usize>) =
        (VecDeque::with_capacity(rows.len()), VecDeque::with_capacity(rows.len()));
    for j in 0..rows.len() {
        let (tj, xj) = (rows[j].t_s, f(rows[j]));
        while hi.front().is_some_and(|&i| tj - rows[i].t_s > CUE_WINDOW_S) {
            hi.pop_front();
        }
        while lo.front().is_some_and(|&i| tj - rows[i].t_s > CUE_WINDOW_S) {
            lo.pop_front();
        }
        let above = hi.front().is_some_and(|&i| f(rows[i]) - xj >= threshold);
        let below = lo.front().is_some_and(|&i| xj - f(rows[i]) >= threshold);
        if above || below {
            return Some(j);
        }
        while hi.back().is_some_and(|&i| f(rows[i]) <= xj) {
            hi.pop_back();
        }
        hi.push_back(j);
        while lo.back().is_some_and(|&i| f(rows[i]) >= xj) {
            lo.pop_back();
        }
        lo.push_back(j);
    }
    None
}

/// The airspeed-stagnation cue of a takeoff (§3.a(2); squall's definition,
/// docs/aircraft-747.md §8.5): the largest share of the roll's ground-speed gain over a
/// [`crate::takeoff::STAGNATION_WINDOW_S`] window that the wind took from the airspeed,
/// `1 − min_roll_airspeed_gain_ratio`, against `1 − STAGNATION_RATIO` (0.5): the cue is
/// shown when the airspeed gains at most half of what the ground speed gains. 0 for a
/// roll too short to measure (no ratio), and 0 in calm air (the ratio is 1).
pub fn stagnation_cue(takeoff: &crate::takeoff::TakeoffEvents) -> Cue {
    let value = takeoff.min_roll_airspeed_gain_ratio.map_or(0.0, |r| (1.0 - r).max(0.0));
    let threshold = 1.0 - crate::takeoff::STAGNATION_RATIO;
    Cue { kind: CueKind::Stagnation, value, threshold, pass: value >= threshold }
}

/// Whether a run was survived, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Survival {
    /// Survived.
    pub survived: bool,
    /// One phrase (no `|`): how the run ended.
    pub reason: String,
}

/// Survival of a run (squall's criterion, docs/part60.md): climbing out after the recovery,
/// or a runway contact no faster than [`LIMIT_SINK_RATE_M_S`]; a contact before the
/// threshold, a harder one, an angle of attack at or beyond the stall (`stall_alpha_deg`)
/// or the time limit is not survived.
///
/// A takeoff (its summary has [`crate::takeoff::TakeoffEvents`]) survives by the takeoff's
/// own criterion ([`crate::takeoff::TakeoffEvents::survived`]: the end height reached with no
/// wheel back on the runway after liftoff and α below the stall throughout).
pub fn survival(summary: &Summary, stall_alpha_deg: f64) -> Survival {
    if let Some(ev) = &summary.takeoff {
        let reason = if ev.max_alpha_deg >= stall_alpha_deg {
            format!("stalled (α reached {:.1}°, stall {:.1}°)", ev.max_alpha_deg, stall_alpha_deg)
        } else {
            match summary.outcome {
                Outcome::Climbed => format!("climbed to the end height (highest α {:.1}°)", ev.max_alpha_deg),
                Outcome::GroundContactAfterLiftoff => match ev.ground_contact_after_liftoff_s {
                    Some(t) => format!("back on the runway {t:.1} s after brake release, after liftoff"),
                    None => "back on the runway after liftoff".to_string(),
                },
                Outcome::Overrun => "reached the runway end on the ground".to_string(),
                o => format!("ended without a result ({o:?})"),
            }
        };
        return Survival { survived: ev.survived, reason };
    }
    let (survived, reason) = if summary.max_alpha_deg >= stall_alpha_deg {
        (false, format!("stalled (α reached {:.1}°, stall {:.1}°)", summary.max_alpha_deg, stall_alpha_deg))
    } else {
        match (summary.outcome, summary.touchdown) {
            (Outcome::GoAround, _) => (true, "climbing out after the recovery".to_string()),
            (Outcome::Landed, Some(td)) if td.sink_rate_m_s <= LIMIT_SINK_RATE_M_S => {
                (true, format!("landed {:.0} m past the threshold at {:.2} m/s sink", td.along_m, td.sink_rate_m_s))
            }
            (Outcome::Landed, Some(td)) => (
                false,
                format!(
                    "hit the runway {:.0} m past the threshold at {:.1} m/s sink (limit {:.2} m/s)",
                    td.along_m, td.sink_rate_m_s, LIMIT_SINK_RATE_M_S
                ),
            ),
            (Outcome::GroundContactShort, Some(td)) => (
                false,
                format!("ground contact {:.0} m before the threshold at {:.1} m/s sink", -td.along_m, td.sink_rate_m_s),
            ),
            (o, _) => (false, format!("ended without a result ({o:?})")),
        }
    };
    Survival { survived, reason }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stagnation cue is the wind's share of the roll's acceleration against one half,
    /// the same test as the takeoff's own `airspeed_stagnation_cue`.
    #[test]
    fn stagnation_cue_is_the_winds_share_of_the_acceleration() {
        let mut ev = crate::takeoff::TakeoffEvents { min_roll_airspeed_gain_ratio: Some(1.0), ..Default::default() };
        let calm = stagnation_cue(&ev);
        assert!(calm.kind == CueKind::Stagnation && calm.value == 0.0 && calm.threshold == 0.5 && !calm.pass);
        ev.min_roll_airspeed_gain_ratio = Some(0.34);
        let c = stagnation_cue(&ev);
        assert!((c.value - 0.66).abs() < 1e-12 && c.pass);
        ev.min_roll_airspeed_gain_ratio = Some(0.5);
        assert!(stagnation_cue(&ev).pass, "at the threshold");
        ev.min_roll_airspeed_gain_ratio = Some(0.51);
        assert!(!stagnation_cue(&ev).pass);
        ev.min_roll_airspeed_gain_ratio = None;
        assert_eq!(stagnation_cue(&ev).value, 0.0);
    }

    fn row(t: f64, v: f64, vs: f64, th: f64) -> Row {
        Row {
            t_s: t,
            zone: 7,
            recovery: 0,
            north_m: 0.0,
            east_m: 0.0,
            height_m: 100.0,
            along_m: 77.0 * t,
            cross_m: 0.0,
            glide_slope_height_m: 100.0,
            airspeed_m_s: v,
            ground_speed_m_s: v,
            vertical_speed_m_s: vs,
            alpha_deg: 0.0,
            beta_deg: 0.0,
            theta_deg: th,
            phi_deg: 0.0,
            psi_deg: 0.0,
            p_deg_s: 0.0,
            q_deg_s: 0.0,
            r_deg_s: 0.0,
            elevator_deg: 0.0,
            aileron_deg: 0.0,
            rudder_deg: 0.0,
            throttle: 0.5,
            thrust_kn: 0.0,
            wind_north_m_s: 0.0,
            wind_east_m_s: 0.0,
            wind_down_m_s: 0.0,
            f_factor: 0.0,
            load_factor_g: 1.0,
        }
    }

    /// Airspeed rising 0.5 m/s per s from t = 10 s reaches 15 kt (7.72 m/s) at t ≈ 25.4 s;
    /// the pitch stays within 5° and the vertical speed within 500 ft/min.
    #[test]
    fn first_cue_and_values() {
        let rows: Vec<Row> =
            (0..400).map(|i| i as f64 * 0.1).map(|t| row(t, 77.0 + 0.5 * (t - 10.0).max(0.0), -4.0, 2.0)).collect();
        let refs: Vec<&Row> = rows.iter().collect();
        let (j, kind) = first_cue(&refs).unwrap();
        assert_eq!(kind, CueKind::Airspeed);
        let t_expected = 10.0 + PART60_AIRSPEED_CHANGE_M_S / 0.5;
        assert!((rows[j].t_s - t_expected).abs() <= 0.1 + 1e-9, "{}", rows[j].t_s);
        let [v, h, p] = rapid_change_cues(&refs);
        assert!(v.pass && !h.pass && !p.pass, "{v:?} {h:?} {p:?}");
        assert!((v.value - 0.5 * 29.9 / KNOT_M_S).abs() < 1e-6 && (v.threshold - 15.0).abs() < 1e-12);
        assert!((h.threshold - 500.0).abs() < 1e-9 && (p.threshold - 5.0).abs() < 1e-12);
        let calm: Vec<Row> = (0..400).map(|i| row(i as f64 * 0.1, 77.0, -4.0, 2.0)).collect();
        assert_eq!(first_cue(&calm.iter().collect::<Vec<_>>()), None);
    }

    /// The pairwise scan the one-pass search replaces: the first (j, cue) with an earlier
    /// sample in the window differing by the threshold.
    fn first_cue_pairwise(rows: &[&Row]) -> Option<(usize, CueKind)> {
        let thresholds = CUES;
        for j in 0..rows.len() {
            for i in (0..j).rev() {
                if rows[j].t_s - rows[i].t_s > CUE_WINDOW_S {
                    break;
                }
                for (kind, thr, f) in &thresholds {
                    if (f(rows[j]) - f(rows[i])).abs() >= *thr {
                        return Some((j, *kind));
                    }
                }
            }
        }
        None
    }

    /// On wandering histories (random walks of each channel, uneven steps, rises and falls)
    /// the one-pass search finds the pairwise scan's sample and cue, including histories
    /// with no cue and ones whose first cue comes from a fall.
    #[test]
    fn the_one_pass_first_cue_is_the_pairwise_one() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut found, mut none) = (0, 0);
        for case in 0..200 {
            let scale = 0.2 + 0.02 * case as f64;
            let (mut t, mut v, mut h, mut th) = (0.0, 77.0, -4.0, 2.0);
            let rows: Vec<Row> = (0..600)
                .map(|_| {
                    t += 0.05 + 0.3 * (uniform() + 0.5);
                    v += scale * uniform();
                    h += 0.3 * scale * uniform();
                    th += 0.2 * scale * uniform();
                    row(t, v, h, th)
                })
                .collect();
            let refs: Vec<&Row> = rows.iter().collect();
            let want = first_cue_pairwise(&refs);
            assert_eq!(first_cue(&refs), want, "case {case}");
            if want.is_some() { found += 1 } else { none += 1 }
        }
        assert!(found > 20 && none > 20, "{found} with a cue, {none} without");
    }
}
