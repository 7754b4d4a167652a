//! The atmosphere of a run, built by the library ([`squall::atmosphere`]) from the
//! scenario's `[atmosphere]` with the run's context: the runway from `[ils]`, the four
//! points from the aircraft, the frame step and the start of the task.

use crate::aircraft::AircraftData;
use crate::sim::SimSettings;
use crate::task::IlsGeometry;
use squall::atmosphere::{Atmosphere, AtmosphereContext, PreparedAtmosphere, RunwayFrame};
use squall::coupling::FourPointGeometry;
use squall::error::Result;
use squall::field::Vec3;
use std::path::Path;

impl IlsGeometry {
    /// Where runway-relative placements lie in F_E.
    pub fn runway_frame(&self) -> RunwayFrame {
        RunwayFrame { threshold_ned_m: self.threshold_ned_m, runway_heading_rad: self.runway_heading_rad }
    }
}

/// The context of a run: runway, aircraft points, frame step, start of the task.
pub fn context(
    ils: &IlsGeometry,
    aircraft: &AircraftData,
    sim: &SimSettings,
    start_ned_m: Vec3,
    start_airspeed_m_s: f64,
) -> Result<AtmosphereContext> {
    Ok(AtmosphereContext {
        runway: ils.runway_frame(),
        geometry: FourPointGeometry::new(0.0, aircraft.span_m / 2.0, aircraft.tail_arm_m)?,
        gust_rate_method: sim.gust_rate_method,
        frame_dt_s: sim.dt_s,
        start_position_ned_m: start_ned_m,
        start_airspeed_m_s,
    })
}

/// Build the `[atmosphere]` of `scenario` (placed by its `[ils]`, sized by its
/// `[aircraft]`, stepped at its `[sim]` frame) for one run (`seed`), the task starting at
/// `start_ned_m` (m, F_E) and `start_airspeed_m_s` (m/s); grid paths relative to `base_dir`.
pub fn build(
    scenario: &crate::scenario::Scenario,
    seed: u64,
    start_ned_m: Vec3,
    start_airspeed_m_s: f64,
    base_dir: &Path,
) -> Result<Atmosphere> {
    let sc = scenario;
    let ctx = context(&sc.ils, &sc.aircraft, &sc.sim, start_ned_m, start_airspeed_m_s)?;
    PreparedAtmosphere::new(&sc.atmosphere, ctx, base_dir)?.instance(seed)
}
