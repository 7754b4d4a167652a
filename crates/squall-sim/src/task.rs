//! The paper's tasks (Robinson & Reid 1990, "Experimental Design", Fig. 3) and the ILS
//! geometry.
//!
//! * [`TaskKind::Approach`]: zone 7 alone, the ILS approach to touchdown used for the
//!   downburst evaluations and the paired comparisons. The aircraft starts trimmed on the
//!   glide slope and localizer `start_distance_m` before the threshold.
//! * [`TaskKind::Full`]: the full turbulence task, zones 1–7: 1) heading and altitude hold;
//!   2) VOR radial intercept; 3) VOR radial track; 4) deceleration while tracking; 5) descent;
//!   6) sidestep to capture the ILS; 7) ILS approach to touchdown. Fig. 3's dimensions are
//!   not in the text, so the geometry is squall's choice and every number is a scenario key
//!   ([`FullTaskGeometry`]): the VOR radial runs parallel to the runway, offset
//!   `vor_offset_m` to the right, so zone 6 is a true sidestep onto the localizer.
//!
//! Coordinates: `along` is the distance along the runway direction from the threshold (m,
//! negative on the approach), `cross` the distance to the right of the extended centreline
//! (m). Heights are above the runway (at sea level).

use serde::{Deserialize, Serialize};
use squall::error::{Error, Result, require_positive, require_within};
use squall::field::Vec3;

pub use crate::track::TrackLeg;

/// The ILS and runway.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IlsGeometry {
    /// Runway threshold in F_E (north, east), m.
    pub threshold_ned_m: [f64; 2],
    /// Runway heading (direction of landing), rad from north.
    pub runway_heading_rad: f64,
    /// Glide-slope angle, rad (3°).
    pub glide_slope_rad: f64,
    /// Distance of the glide-path intercept point past the threshold, m (300 m).
    pub aim_point_m: f64,
    /// Runway length, m.
    pub runway_length_m: f64,
    /// Touchdown zone: from this far past the threshold …, m.
    pub touchdown_zone_start_m: f64,
    /// … to this far, m (the first 3000 ft of the runway).
    pub touchdown_zone_end_m: f64,
}

impl Default for IlsGeometry {
    fn default() -> Self {
        Self {
            threshold_ned_m: [0.0, 0.0],
            runway_heading_rad: 0.0,
            glide_slope_rad: 3f64.to_radians(),
            aim_point_m: 300.0,
            runway_length_m: 3000.0,
            touchdown_zone_start_m: 60.0,
            touchdown_zone_end_m: 914.4,
        }
    }
}

impl IlsGeometry {
    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        for (i, v) in self.threshold_ned_m.iter().enumerate() {
            require_within(
                if i == 0 { "ils.threshold_ned_m[0]" } else { "ils.threshold_ned_m[1]" },
                *v,
                -1e6,
                1e6,
                "within ±1000 km",
            )?;
        }
        require_within("ils.runway_heading_rad", self.runway_heading_rad, -7.0, 7.0, "within ±2π rad")?;
        require_within("ils.glide_slope_rad", self.glide_slope_rad, 0.01, 0.12, "within [0.01, 0.12] rad (0.6–6.9°)")?;
        require_within("ils.aim_point_m", self.aim_point_m, 0.0, 1000.0, "within [0, 1000] m")?;
        require_positive("ils.runway_length_m", self.runway_length_m, "finite and > 0 m")?;
        if !(self.touchdown_zone_start_m >= 0.0 && self.touchdown_zone_end_m > self.touchdown_zone_start_m) {
            return Err(Error::Invalid(format!(
                "ils.touchdown_zone_start_m ({}) must be ≥ 0 and below ils.touchdown_zone_end_m ({})",
                self.touchdown_zone_start_m, self.touchdown_zone_end_m
            )));
        }
        Ok(())
    }

    /// Unit vector along the runway (NED, horizontal).
    #[inline]
    pub fn direction(&self) -> Vec3 {
        Vec3::new(self.runway_heading_rad.cos(), self.runway_heading_rad.sin(), 0.0)
    }

    /// (along, cross) of a point, m.
    #[inline]
    pub fn along_cross_m(&self, p: &Vec3) -> (f64, f64) {
        self.along_cross_with(p, self.runway_heading_rad.sin_cos())
    }

    /// [`IlsGeometry::along_cross_m`] with the runway heading's sine and cosine given.
    #[inline]
    fn along_cross_with(&self, p: &Vec3, (s, c): (f64, f64)) -> (f64, f64) {
        let dx = p.x - self.threshold_ned_m[0];
        let dy = p.y - self.threshold_ned_m[1];
        (dx * c + dy * s, -dx * s + dy * c)
    }

    /// The point at (along, cross, height), NED.
    pub fn point(&self, along_m: f64, cross_m: f64, height_m: f64) -> Vec3 {
        let (s, c) = self.runway_heading_rad.sin_cos();
        Vec3::new(
            self.threshold_ned_m[0] + along_m * c - cross_m * s,
            self.threshold_ned_m[1] + along_m * s + cross_m * c,
            -height_m,
        )
    }

    /// Glide-slope height H_G/S at along-track position `along_m`, m (zero past the aim
    /// point).
    #[inline]
    pub fn glide_slope_height_m(&self, along_m: f64) -> f64 {
        self.glide_slope_height_with(along_m, self.glide_slope_rad.tan())
    }

    /// [`IlsGeometry::glide_slope_height_m`] with the glide slope's tangent given.
    #[inline]
    fn glide_slope_height_with(&self, along_m: f64, tan_glide_slope: f64) -> f64 {
        ((self.aim_point_m - along_m) * tan_glide_slope).max(0.0)
    }
}

/// An [`IlsGeometry`] with the trigonometric functions of its two fixed angles formed once:
/// the runway heading's sine and cosine and the glide slope's tangent, which a frame loop
/// needs every frame. Its [`IlsFrame::along_cross_m`] and [`IlsFrame::glide_slope_height_m`]
/// give the geometry's bits; everything else of the geometry is reached through `Deref`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IlsFrame {
    geometry: IlsGeometry,
    heading_sin_cos: (f64, f64),
    tan_glide_slope: f64,
}

impl IlsFrame {
    /// The frame of `geometry`.
    pub fn new(geometry: IlsGeometry) -> Self {
        let heading_sin_cos = geometry.runway_heading_rad.sin_cos();
        Self { geometry, heading_sin_cos, tan_glide_slope: geometry.glide_slope_rad.tan() }
    }

    /// The geometry.
    pub fn geometry(&self) -> &IlsGeometry {
        &self.geometry
    }

    /// `(sin, cos)` of the runway heading.
    #[inline]
    pub fn heading_sin_cos(&self) -> (f64, f64) {
        self.heading_sin_cos
    }

    /// `tan` of the glide-slope angle.
    #[inline]
    pub fn tan_glide_slope(&self) -> f64 {
        self.tan_glide_slope
    }

    /// [`IlsGeometry::along_cross_m`], m.
    #[inline]
    pub fn along_cross_m(&self, p: &Vec3) -> (f64, f64) {
        self.geometry.along_cross_with(p, self.heading_sin_cos)
    }

    /// [`IlsGeometry::glide_slope_height_m`], m.
    #[inline]
    pub fn glide_slope_height_m(&self, along_m: f64) -> f64 {
        self.geometry.glide_slope_height_with(along_m, self.tan_glide_slope)
    }
}

impl std::ops::Deref for IlsFrame {
    type Target = IlsGeometry;
    fn deref(&self) -> &IlsGeometry {
        &self.geometry
    }
}

/// Geometry of the full task (zones 1–7) (squall's choice; Fig. 3 gives no numbers in the text).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FullTaskGeometry {
    /// Start along-track position, m.
    pub start_along_m: f64,
    /// Start cross-track position, m.
    pub start_cross_m: f64,
    /// Start heading relative to the runway heading, rad (towards the VOR radial).
    pub start_relative_heading_rad: f64,
    /// Cruise altitude of zones 1–4, m.
    pub cruise_height_m: f64,
    /// Speed of zones 1–3, m/s.
    pub cruise_speed_m_s: f64,
    /// Zone 1 ends at this along-track position, m.
    pub zone1_end_along_m: f64,
    /// VOR radial: parallel to the runway, this far to the right, m.
    pub vor_offset_m: f64,
    /// Zone 3 (radial track) ends here, m.
    pub zone3_end_along_m: f64,
    /// Zone 4 (deceleration) ends here, m.
    pub zone4_end_along_m: f64,
    /// Altitude at the end of the zone-5 descent, m (below the glide slope, so it is
    /// captured from below).
    pub intercept_height_m: f64,
    /// Zone 5 descent rate, m/s.
    pub descent_rate_m_s: f64,
    /// Zone 6 (sidestep) begins no earlier than here, m.
    pub sidestep_along_m: f64,
}

impl Default for FullTaskGeometry {
    fn default() -> Self {
        Self {
            start_along_m: -32_000.0,
            start_cross_m: -4_000.0,
            start_relative_heading_rad: 30f64.to_radians(),
            cruise_height_m: 600.0,
            cruise_speed_m_s: 85.0,
            zone1_end_along_m: -29_500.0,
            vor_offset_m: 300.0,
            zone3_end_along_m: -21_000.0,
            zone4_end_along_m: -17_000.0,
            intercept_height_m: 450.0,
            descent_rate_m_s: 3.5,
            sidestep_along_m: -12_500.0,
        }
    }
}

impl FullTaskGeometry {
    /// Check the fields and their order along the track.
    pub fn validate(&self, ils: &IlsGeometry) -> Result<()> {
        require_within("task.full.cruise_height_m", self.cruise_height_m, 100.0, 3000.0, "within [100, 3000] m")?;
        require_within("task.full.cruise_speed_m_s", self.cruise_speed_m_s, 60.0, 130.0, "within [60, 130] m/s")?;
        require_within(
            "task.full.start_relative_heading_rad",
            self.start_relative_heading_rad,
            -1.2,
            1.2,
            "within ±1.2 rad",
        )?;
        require_within("task.full.vor_offset_m", self.vor_offset_m, -3000.0, 3000.0, "within ±3000 m")?;
        require_within("task.full.descent_rate_m_s", self.descent_rate_m_s, 0.5, 10.0, "within [0.5, 10] m/s")?;
        let order = [
            ("task.full.start_along_m", self.start_along_m),
            ("task.full.zone1_end_along_m", self.zone1_end_along_m),
            ("task.full.zone3_end_along_m", self.zone3_end_along_m),
            ("task.full.zone4_end_along_m", self.zone4_end_along_m),
            ("task.full.sidestep_along_m", self.sidestep_along_m),
        ];
        for w in order.windows(2) {
            if !(w[0].1 < w[1].1) {
                return Err(Error::Invalid(format!(
                    "{} ({} m) must lie before {} ({} m) along the approach",
                    w[0].0, w[0].1, w[1].0, w[1].1
                )));
            }
        }
        if !(self.sidestep_along_m < 0.0) {
            return Err(Error::Invalid("task.full.sidestep_along_m must be before the threshold (< 0 m)".into()));
        }
        let gs_at_start = ils.glide_slope_height_m(self.sidestep_along_m);
        if !(self.intercept_height_m > 50.0 && self.intercept_height_m < self.cruise_height_m) {
            return Err(Error::Invalid(format!(
                "task.full.intercept_height_m must be within (50 m, cruise_height_m = {} m), got {}",
                self.cruise_height_m, self.intercept_height_m
            )));
        }
        if !(self.intercept_height_m < gs_at_start) {
            return Err(Error::Invalid(format!(
                "task.full.intercept_height_m ({} m) must be below the glide slope at the sidestep ({gs_at_start:.0} m) so the glide slope is captured from below",
                self.intercept_height_m
            )));
        }
        Ok(())
    }
}

/// Which task.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case", tag = "kind")]
pub enum TaskKind {
    /// Zone 7 only, from `start_distance_m` before the threshold.
    Approach {
        /// Start distance before the threshold, m.
        start_distance_m: f64,
    },
    /// Zones 1–7.
    Full(FullTaskGeometry),
    /// Takeoff from brake release to 1000 ft above the runway ([`TakeoffTask`]).
    Takeoff(TakeoffTask),
}

/// The takeoff (`[task] kind = "takeoff"`): brake release at `start_along_m` on the
/// centreline, ground roll at takeoff thrust, rotation at V_R at `rotation_rate_deg_s` to
/// `rotation_pitch_deg`, liftoff, climb at V₂ + `climb_speed_margin_m_s` to `end_height_m`
/// above the runway. The runway is the `[ils]` runway (its heading is the takeoff
/// direction). Speeds are airspeeds; the defaults are docs/aircraft-747.md §8.3's figures
/// for the 747 at 226,800 kg, flaps 20, derived from the model's own stall speed
/// (V₂ = 1.13 V_SR = 128 kt, V_R = V₂ − 5 kt), not from a published speed table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TakeoffTask {
    /// Brake-release point past the threshold, m.
    pub start_along_m: f64,
    /// Rotation speed V_R, m/s.
    pub rotation_speed_m_s: f64,
    /// Takeoff safety speed V₂, m/s.
    pub v2_m_s: f64,
    /// The climb is flown at V₂ plus this, m/s (10 kt).
    pub climb_speed_margin_m_s: f64,
    /// Pitch rate of the rotation, deg/s.
    pub rotation_rate_deg_s: f64,
    /// Pitch attitude the rotation aims at, deg.
    pub rotation_pitch_deg: f64,
    /// The run ends at this height above the runway, m (1000 ft).
    pub end_height_m: f64,
}

impl Default for TakeoffTask {
    fn default() -> Self {
        let kt = 1852.0 / 3600.0;
        Self {
            start_along_m: 0.0,
            rotation_speed_m_s: 123.0 * kt,
            v2_m_s: 128.0 * kt,
            climb_speed_margin_m_s: 10.0 * kt,
            rotation_rate_deg_s: 2.5,
            rotation_pitch_deg: 12.0,
            end_height_m: 304.8,
        }
    }
}

impl TakeoffTask {
    /// Check the fields against the runway.
    pub fn validate(&self, ils: &IlsGeometry) -> Result<()> {
        require_within(
            "task.start_along_m",
            self.start_along_m,
            0.0,
            ils.runway_length_m - 500.0,
            "within [0, ils.runway_length_m − 500] m",
        )?;
        require_within("task.rotation_speed_m_s", self.rotation_speed_m_s, 30.0, 120.0, "within [30, 120] m/s")?;
        require_within(
            "task.v2_m_s",
            self.v2_m_s,
            self.rotation_speed_m_s,
            130.0,
            "within [task.rotation_speed_m_s, 130] m/s",
        )?;
        require_within("task.climb_speed_margin_m_s", self.climb_speed_margin_m_s, 0.0, 30.0, "within [0, 30] m/s")?;
        require_within("task.rotation_rate_deg_s", self.rotation_rate_deg_s, 0.5, 6.0, "within [0.5, 6] deg/s")?;
        require_within("task.rotation_pitch_deg", self.rotation_pitch_deg, 5.0, 20.0, "within [5, 20] deg")?;
        require_within("task.end_height_m", self.end_height_m, 10.0, 3000.0, "within [10, 3000] m")?;
        Ok(())
    }

    /// The climb speed V₂ + margin, m/s.
    pub fn climb_speed_m_s(&self) -> f64 {
        self.v2_m_s + self.climb_speed_margin_m_s
    }
}

impl Default for TaskKind {
    fn default() -> Self {
        TaskKind::Approach { start_distance_m: 9000.0 }
    }
}

/// What the lateral guidance asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lateral {
    /// Hold a heading, rad.
    Heading(f64),
    /// Track a line parallel to the runway at cross-track offset `offset_m`.
    Course {
        /// Offset of the course line to the right of the centreline, m.
        offset_m: f64,
    },
}

/// What the vertical guidance asks for: a reference height and its rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertical {
    /// Reference height, m.
    pub height_m: f64,
    /// Reference vertical speed (up positive), m/s.
    pub rate_m_s: f64,
    /// True on the glide slope (zone 7): flare and touchdown logic apply.
    pub glide_slope: bool,
}

/// The guidance for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    /// Zone 1–7.
    pub zone: u8,
    /// Lateral reference.
    pub lateral: Lateral,
    /// Vertical reference.
    pub vertical: Vertical,
    /// Speed reference, m/s.
    pub speed_m_s: f64,
}

/// Navigation quantities the task needs each frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav {
    /// Along-track position, m.
    pub along_m: f64,
    /// Cross-track position, m.
    pub cross_m: f64,
    /// Height above the runway, m.
    pub height_m: f64,
    /// Along-track ground speed, m/s.
    pub along_speed_m_s: f64,
    /// Heading relative to the runway, rad.
    pub relative_heading_rad: f64,
}

/// The task's zone sequencer (no allocation; state is the current zone, the descent
/// reference and the commanded track's current leg).
#[derive(Debug, Clone)]
pub struct Task {
    kind: TaskKind,
    ils: IlsFrame,
    approach_speed_m_s: f64,
    zone: u8,
    descent_ref_m: f64,
    track: Option<TrackLeg>,
}

impl Task {
    /// A task flown at approach speed `approach_speed_m_s` (the paper's V_A = 77 m/s).
    pub fn new(kind: TaskKind, ils: IlsGeometry, approach_speed_m_s: f64) -> Result<Self> {
        ils.validate()?;
        let (zone, track) = match kind {
            TaskKind::Approach { start_distance_m } => {
                require_within("task.start_distance_m", start_distance_m, 1000.0, 30_000.0, "within [1000, 30 000] m")?;
                (7, Some(TrackLeg::course(0.0)))
            }
            TaskKind::Full(g) => {
                g.validate(&ils)?;
                (1, None)
            }
            TaskKind::Takeoff(t) => {
                t.validate(&ils)?;
                (0, Some(TrackLeg::course(0.0)))
            }
        };
        Ok(Self { kind, ils: IlsFrame::new(ils), approach_speed_m_s, zone, descent_ref_m: 0.0, track })
    }

    /// The ILS geometry.
    pub fn ils(&self) -> &IlsGeometry {
        self.ils.geometry()
    }

    /// The task kind.
    pub fn kind(&self) -> &TaskKind {
        &self.kind
    }

    /// The current zone.
    pub fn zone(&self) -> u8 {
        self.zone
    }

    /// The commanded ground track's current leg (`None` while a heading is held: zone 1
    /// commands a heading, not a track).
    pub fn track(&self) -> Option<&TrackLeg> {
        self.track.as_ref()
    }

    /// Start point (NED), heading (rad), airspeed (m/s) and air-relative flight-path angle
    /// (rad).
    pub fn start(&self) -> (Vec3, f64, f64, f64) {
        match self.kind {
            TaskKind::Approach { start_distance_m } => {
                let along = -start_distance_m;
                let h = self.ils.glide_slope_height_m(along);
                (
                    self.ils.point(along, 0.0, h),
                    self.ils.runway_heading_rad,
                    self.approach_speed_m_s,
                    -self.ils.glide_slope_rad,
                )
            }
            TaskKind::Full(g) => (
                self.ils.point(g.start_along_m, g.start_cross_m, g.cruise_height_m),
                self.ils.runway_heading_rad + g.start_relative_heading_rad,
                g.cruise_speed_m_s,
                0.0,
            ),
            // at rest on the runway (the c.g. height is set from the gear)
            TaskKind::Takeoff(t) => (self.ils.point(t.start_along_m, 0.0, 0.0), self.ils.runway_heading_rad, 0.0, 0.0),
        }
    }

    /// Advance the zone logic with `nav` over `dt_s` and return the guidance.
    pub fn guidance(&mut self, nav: &Nav, dt_s: f64) -> Guidance {
        let va = self.approach_speed_m_s;
        let gs = |ils: &IlsFrame| Vertical {
            height_m: ils.glide_slope_height_m(nav.along_m),
            rate_m_s: -nav.along_speed_m_s * ils.tan_glide_slope(),
            glide_slope: true,
        };
        let TaskKind::Full(g) = self.kind else {
            return Guidance {
                zone: 7,
                lateral: Lateral::Course { offset_m: 0.0 },
                vertical: gs(&self.ils),
                speed_m_s: va,
            };
        };
        let hold = |h: f64| Vertical { height_m: h, rate_m_s: 0.0, glide_slope: false };
        // zone transitions (each zone ends once; never goes back)
        match self.zone {
            1 if nav.along_m >= g.zone1_end_along_m => {
                self.zone = 2;
                self.track = Some(TrackLeg::intercept(nav.along_m, nav.cross_m, g.vor_offset_m));
            }
            2 if (nav.cross_m - g.vor_offset_m).abs() < 50.0 && nav.relative_heading_rad.abs() < 5f64.to_radians() => {
                self.zone = 3
            }
            3 if nav.along_m >= g.zone3_end_along_m => self.zone = 4,
            4 if nav.along_m >= g.zone4_end_along_m => {
                self.zone = 5;
                self.descent_ref_m = nav.height_m;
            }
            5 if self.descent_ref_m <= g.intercept_height_m && nav.along_m >= g.sidestep_along_m => {
                self.zone = 6;
                self.track = Some(TrackLeg::intercept(nav.along_m, g.vor_offset_m, 0.0));
            }
            6 if nav.height_m >= self.ils.glide_slope_height_m(nav.along_m) => self.zone = 7,
            _ => {}
        }
        let heading = self.ils.runway_heading_rad;
        match self.zone {
            1 => Guidance {
                zone: 1,
                lateral: Lateral::Heading(heading + g.start_relative_heading_rad),
                vertical: hold(g.cruise_height_m),
                speed_m_s: g.cruise_speed_m_s,
            },
            2 | 3 => Guidance {
                zone: self.zone,
                lateral: Lateral::Course { offset_m: g.vor_offset_m },
                vertical: hold(g.cruise_height_m),
                speed_m_s: g.cruise_speed_m_s,
            },
            4 => Guidance {
                zone: 4,
                lateral: Lateral::Course { offset_m: g.vor_offset_m },
                vertical: hold(g.cruise_height_m),
                speed_m_s: va,
            },
            5 | 6 => {
                if self.descent_ref_m > g.intercept_height_m {
                    self.descent_ref_m = (self.descent_ref_m - g.descent_rate_m_s * dt_s).max(g.intercept_height_m);
                }
                let rate = if self.descent_ref_m > g.intercept_height_m { -g.descent_rate_m_s } else { 0.0 };
                let offset = if self.zone == 6 { 0.0 } else { g.vor_offset_m };
                Guidance {
                    zone: self.zone,
                    lateral: Lateral::Course { offset_m: offset },
                    vertical: Vertical { height_m: self.descent_ref_m, rate_m_s: rate, glide_slope: false },
                    speed_m_s: va,
                }
            }
            _ => {
                Guidance { zone: 7, lateral: Lateral::Course { offset_m: 0.0 }, vertical: gs(&self.ils), speed_m_s: va }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_round_trips_and_glide_slope_height() {
        let ils = IlsGeometry { runway_heading_rad: 0.7, threshold_ned_m: [100.0, -50.0], ..Default::default() };
        let p = ils.point(-5000.0, 120.0, 300.0);
        let (a, c) = ils.along_cross_m(&p);
        assert!((a + 5000.0).abs() < 1e-9 && (c - 120.0).abs() < 1e-9);
        // 5300 m from the aim point at 3°: 277.77 m
        assert!((ils.glide_slope_height_m(-5000.0) - 5300.0 * 3f64.to_radians().tan()).abs() < 1e-9);
        assert_eq!(ils.glide_slope_height_m(400.0), 0.0);
    }

    #[test]
    fn full_task_geometry_is_checked() {
        let g = FullTaskGeometry { zone3_end_along_m: -30_000.0, ..Default::default() };
        let e = Task::new(TaskKind::Full(g), IlsGeometry::default(), 77.0).unwrap_err().to_string();
        assert!(e.contains("zone1_end_along_m") && e.contains("zone3_end_along_m"), "{e}");
        assert!(Task::new(TaskKind::Full(FullTaskGeometry::default()), IlsGeometry::default(), 77.0).is_ok());
    }
}
