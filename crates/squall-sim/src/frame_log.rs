//! What the executives ([`crate::sim::Simulation::run`], the takeoff's) keep of each frame: the frame's observations
//! ([`FrameView`]), the history row they make, the run statistics they update
//! ([`RunStats`]: per-zone means and SDs, extremes, the approach samples of the FPDPs,
//! Eqs. 19–22) and the main-gear contact interpolated between two frames ([`GearSample`]).
//! Allocates nothing per frame (the approach samples are reserved up front).

use crate::eom::{Commands, Outputs};
use crate::metrics::{ApproachSample, ChannelStats, Fpdp, FpdpWindow, Welford, ZoneStats, fpdp};
use crate::sim::{CHANNELS, Row, SimSettings, Touchdown, frame_time_s};
use crate::task::IlsGeometry;
use squall::downburst::hazard::{CueSummary, FFactorAverage};
use squall::field::Vec3;
use squall::frames::EulerAngles;

/// One frame's observations at its start-of-frame state (F_E positions and velocities, m
/// and m/s; angles rad; the pilot's commands of this frame).
pub(crate) struct FrameView<'a> {
    /// Frame number from 0.
    pub frame: u64,
    /// Time, s (accumulated; the logged time is formed from `frame`).
    pub t_s: f64,
    /// Frame step, s.
    pub dt_s: f64,
    /// The sensing stage's outputs.
    pub out: &'a Outputs,
    /// The task's zone (1–7 on the approach tasks, 0 on a takeoff).
    pub zone: u8,
    /// The guidance is on the glide slope.
    pub on_glide_slope: bool,
    /// The commands the pilot gave.
    pub cmd: &'a Commands,
    /// c.g. position in F_E, m.
    pub position_ned_m: Vec3,
    /// Euler angles.
    pub euler: EulerAngles,
    /// Body rates p, q, r, rad/s.
    pub rates_rad_s: Vec3,
    /// Control-surface positions (elevator, aileron, rudder), rad.
    pub surfaces_rad: [f64; 3],
    /// Along-track and cross-track position, m.
    pub along_m: f64,
    /// Cross-track position, m.
    pub cross_m: f64,
    /// c.g. height above the runway, m.
    pub height_m: f64,
    /// Glide-slope height at `along_m`, m.
    pub glide_slope_height_m: f64,
    /// Normal load factor, g.
    pub load_factor_g: f64,
    /// The recovery (go-around) is flying.
    pub recovery: bool,
}

impl FrameView<'_> {
    /// The history row of this frame.
    pub fn row(&self) -> Row {
        let out = self.out;
        let v_e = out.velocity_ned_m_s;
        let w = out.wind_ned_m_s;
        let (pos, euler, rates, surf) = (self.position_ned_m, self.euler, self.rates_rad_s, self.surfaces_rad);
        Row {
            // from the frame count: the accumulated t carries the rounding of every step
            t_s: frame_time_s(self.frame, self.dt_s),
            zone: self.zone,
            recovery: self.recovery as u8,
            north_m: pos.x,
            east_m: pos.y,
            height_m: self.height_m,
            along_m: self.along_m,
            cross_m: self.cross_m,
            glide_slope_height_m: self.glide_slope_height_m,
            airspeed_m_s: out.airspeed_m_s,
            ground_speed_m_s: Vec3::new(v_e.x, v_e.y, 0.0).norm(),
            vertical_speed_m_s: -v_e.z,
            alpha_deg: out.alpha_rad.to_degrees(),
            beta_deg: out.beta_rad.to_degrees(),
            theta_deg: euler.theta_rad.to_degrees(),
            phi_deg: euler.phi_rad.to_degrees(),
            psi_deg: euler.psi_rad.to_degrees(),
            p_deg_s: rates.x.to_degrees(),
            q_deg_s: rates.y.to_degrees(),
            r_deg_s: rates.z.to_degrees(),
            elevator_deg: surf[0].to_degrees(),
            aileron_deg: surf[1].to_degrees(),
            rudder_deg: surf[2].to_degrees(),
            throttle: self.cmd.throttle,
            thrust_kn: out.loads.thrust_n / 1e3,
            wind_north_m_s: w.x,
            wind_east_m_s: w.y,
            wind_down_m_s: w.z,
            f_factor: out.disturbance.f_factor,
            load_factor_g: self.load_factor_g,
        }
    }

    /// The main gear's state of this frame, for the contact interpolation.
    pub fn gear(&self) -> GearSample {
        GearSample {
            t_s: self.t_s,
            gear_height_m: self.out.gear_height_m,
            position_ned_m: self.position_ned_m,
            climb_rate_m_s: -self.out.velocity_ned_m_s.z,
            airspeed_m_s: self.out.airspeed_m_s,
            theta_deg: self.euler.theta_rad.to_degrees(),
        }
    }
}

/// The main gear at one frame: what the touchdown is interpolated between.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GearSample {
    /// Time, s.
    pub t_s: f64,
    /// Main-gear height above the runway, m.
    pub gear_height_m: f64,
    /// c.g. position in F_E, m.
    pub position_ned_m: Vec3,
    /// Climb rate (−v_down), m/s.
    pub climb_rate_m_s: f64,
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Pitch attitude, deg.
    pub theta_deg: f64,
}

impl GearSample {
    /// The contact linearly interpolated between the frame before, `prev` (above the
    /// runway), and this one (on or below it); without a frame before, this one. The
    /// frame before's pitch defaults to 0° as it always did.
    pub fn touchdown(&self, prev: Option<GearSample>, ils: &IlsGeometry) -> Touchdown {
        let now = self;
        let p = prev.unwrap_or(GearSample { theta_deg: 0.0, ..*now });
        let f = if p.gear_height_m - now.gear_height_m > 1e-12 {
            p.gear_height_m / (p.gear_height_m - now.gear_height_m)
        } else {
            1.0
        };
        let pc = p.position_ned_m + (now.position_ned_m - p.position_ned_m) * f;
        let (a, cr) = ils.along_cross_m(&pc);
        let sink = -(p.climb_rate_m_s + (now.climb_rate_m_s - p.climb_rate_m_s) * f);
        Touchdown {
            t_s: p.t_s + (now.t_s - p.t_s) * f,
            along_m: a,
            cross_m: cr,
            sink_rate_m_s: sink,
            airspeed_m_s: p.airspeed_m_s + (now.airspeed_m_s - p.airspeed_m_s) * f,
            theta_deg: p.theta_deg + (now.theta_deg - p.theta_deg) * f,
            in_touchdown_zone: a >= ils.touchdown_zone_start_m && a <= ils.touchdown_zone_end_m && cr.abs() < 30.0,
        }
    }
}

/// The statistics a run accumulates frame by frame.
pub(crate) struct RunStats {
    zones: [Welford<{ CHANNELS.len() }>; 7],
    zone_time_s: [f64; 7],
    f_average: FFactorAverage,
    approach: Vec<ApproachSample>,
    /// Lowest airspeed, m/s.
    pub min_airspeed_m_s: f64,
    /// Highest airspeed, m/s.
    pub max_airspeed_m_s: f64,
    /// Highest α, rad.
    pub max_alpha_rad: f64,
    /// Time at or beyond the stick-shaker α, s.
    pub stick_shaker_s: f64,
    /// Largest height below the glide slope on the glide slope (recovery excluded), m.
    pub max_below_m: f64,
    /// Largest height above it, m.
    pub max_above_m: f64,
    /// Largest height below it on the glide slope or in the recovery, m.
    pub encounter_below_m: f64,
    /// Highest F-factor.
    pub max_f_factor: f64,
    /// Highest 1-km average F-factor.
    pub max_f_factor_1km: f64,
}

impl RunStats {
    /// Empty statistics for a run of at most `max_frames` frames.
    pub fn new(max_frames: u64) -> Self {
        Self {
            zones: [Welford::default(); 7],
            zone_time_s: [0.0; 7],
            f_average: FFactorAverage::new(),
            approach: Vec::with_capacity(max_frames as usize + 2),
            min_airspeed_m_s: f64::INFINITY,
            max_airspeed_m_s: f64::NEG_INFINITY,
            max_alpha_rad: f64::NEG_INFINITY,
            stick_shaker_s: 0.0,
            max_below_m: 0.0,
            max_above_m: 0.0,
            encounter_below_m: 0.0,
            max_f_factor: f64::NEG_INFINITY,
            max_f_factor_1km: f64::NEG_INFINITY,
        }
    }

    /// Add frame `v` with its channel values `values` (in [`CHANNELS`] order); the zone's
    /// statistics leave out the recovery.
    #[inline]
    pub fn record(
        &mut self,
        v: &FrameView,
        values: [f64; CHANNELS.len()],
        st: &SimSettings,
        stick_shaker_alpha_rad: f64,
    ) {
        let (out, dt) = (v.out, v.dt_s);
        let zi = (v.zone.clamp(1, 7) - 1) as usize;
        if !v.recovery {
            self.zones[zi].push(values);
            self.zone_time_s[zi] += dt;
        }
        self.min_airspeed_m_s = self.min_airspeed_m_s.min(out.airspeed_m_s);
        self.max_airspeed_m_s = self.max_airspeed_m_s.max(out.airspeed_m_s);
        self.max_alpha_rad = self.max_alpha_rad.max(out.alpha_rad);
        if out.alpha_rad >= stick_shaker_alpha_rad {
            self.stick_shaker_s += dt;
        }
        let (h_gs, height) = (v.glide_slope_height_m, v.height_m);
        if h_gs >= st.fpdp_min_glide_slope_height_m && (v.on_glide_slope || v.recovery) {
            self.encounter_below_m = self.encounter_below_m.max(h_gs - height);
        }
        if v.on_glide_slope && h_gs >= st.fpdp_min_glide_slope_height_m && !v.recovery {
            self.max_below_m = self.max_below_m.max(h_gs - height);
            self.max_above_m = self.max_above_m.max(height - h_gs);
        }
        let ff = out.disturbance.f_factor;
        self.max_f_factor = self.max_f_factor.max(ff);
        self.max_f_factor_1km = self.max_f_factor_1km.max(self.f_average.push(ff, out.velocity_ned_m_s.norm() * dt));
        if v.on_glide_slope {
            self.approach.push(ApproachSample {
                t_s: v.t_s,
                height_m: height,
                glide_slope_height_m: h_gs,
                airspeed_m_s: out.airspeed_m_s,
                go_around: v.recovery,
            });
        }
    }

    /// The flight-path deterioration parameters (Eqs. 19–22) over the approach samples.
    pub fn fpdp(&self, st: &SimSettings) -> Fpdp {
        let window = FpdpWindow {
            min_glide_slope_height_m: st.fpdp_min_glide_slope_height_m,
            stop_at_go_around: st.fpdp_stop_at_go_around,
        };
        fpdp(&self.approach, st.approach_speed_m_s, window)
    }

    /// Means and SDs per zone flown.
    pub fn zone_stats(&self) -> Vec<ZoneStats> {
        (0..7)
            .filter(|&i| self.zone_time_s[i] > 0.0)
            .map(|i| ZoneStats {
                zone: i as u8 + 1,
                duration_s: self.zone_time_s[i],
                channels: CHANNELS
                    .iter()
                    .enumerate()
                    .map(|(k, n)| ChannelStats {
                        channel: (*n).to_string(),
                        mean: self.zones[i].mean[k],
                        sd: self.zones[i].sd(k),
                    })
                    .collect(),
            })
            .collect()
    }
}

/// The Part 60 cues of a history's rows at or above `min_height_m` (c.g. height).
pub(crate) fn part60_cues(rows: &[Row], min_height_m: f64) -> CueSummary {
    // sized up front: a run allocates the same number of times whatever its length
    let mut above: Vec<&Row> = Vec::with_capacity(rows.len());
    above.extend(rows.iter().filter(|r| r.height_m >= min_height_m));
    let t: Vec<f64> = above.iter().map(|r| r.t_s).collect();
    let v: Vec<f64> = above.iter().map(|r| r.airspeed_m_s).collect();
    let h: Vec<f64> = above.iter().map(|r| r.vertical_speed_m_s).collect();
    let th: Vec<f64> = above.iter().map(|r| r.theta_deg.to_radians()).collect();
    CueSummary::from_history(&t, &v, &h, Some(&th), 60.0)
}
