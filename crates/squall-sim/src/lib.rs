//! # squall-sim — the aircraft that flies through squall's atmosphere
//!
//! The 747-class 6-DOF model of Robinson & Reid (1990) and its study: [`aircraft`] (Hanke &
//! Nordwall tables through [`tables`] and [`interp`], Roskam derivatives, engines, ground
//! effect), [`gear`] (struts, tyres, brakes, nose-wheel steering), [`eom`] (rigid body, RK4,
//! the two correct forms of Eq. 5), [`trim`], [`modes`] and [`small_perturbation`] (the
//! linearised aircraft and its five modes), [`pilot`] (ILS coupler, flare, windshear recovery
//! law), [`takeoff_pilot`], [`task`] (zones 1–7, the zone-7 approach and the takeoff),
//! [`track`] (the commanded ground track), [`sim`] (the executive and the run summary),
//! [`takeoff`] (takeoff events and the rollout), [`metrics`] (flight-path deterioration
//! parameters, Eqs. 19–22), [`part60`] (windshear cues in the manner of 14 CFR Part 60),
//! [`scenario`] (TOML files) and [`campaign`] (seeds × scenarios in parallel, in shards).
//! The wind enters only through [`squall::coupling`].
//!
//! Fly a scenario from text and read its summary:
//!
//! ```
//! let text = r#"
//! name = "SR-like"
//! [task]
//! kind = "approach"
//! start_distance_m = 6000.0
//! [pilot.recovery]
//! trigger = "never"
//! [[atmosphere.downburst]]
//! model = "single-ring"
//! radius_m = 1000.0
//! height_m = 600.0
//! circulation_m2_s = 20000.0
//! centre_along_m = -3000.0
//! "#;
//! let scenario = squall_sim::scenario::parse(text, "example")?;
//! let run = scenario.build(1, std::path::Path::new(".")).map_err(|e| e.to_string())?.run().map_err(|e| e.to_string())?;
//! let s = &run.summary;
//! assert!(s.v_minus_m_s.unwrap() < 0.0); // the tailwind costs airspeed (Eq. 22)
//! println!("GS+ {:?}, GS− {:?}, touchdown {:?}", s.gs_plus, s.gs_minus, s.touchdown);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]

pub mod aircraft;
mod approach;
pub mod atmosphere;
pub mod campaign;
pub mod eom;
#[cfg(test)]
#[path = "../../squall/tests/support/test_field.rs"]
mod eom_test_field;
mod frame_log;
pub mod gear;
pub mod interp;
pub mod metrics;
pub mod modes;
pub mod part60;
pub mod pilot;
pub mod population;
pub mod scenario;
pub mod sim;
pub mod small_perturbation;
pub mod tables;
pub mod takeoff;
pub mod takeoff_pilot;
pub mod task;
pub mod track;
pub mod trim;
