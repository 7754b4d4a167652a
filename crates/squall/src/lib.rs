//! # squall — the atmosphere for flight simulators
//!
//! squall implements the atmospheric system of Robinson & Reid, *Modeling of Turbulence and
//! Downbursts for Flight Simulators*, J. Aircraft 27(3), 1990 (AIAA 89-3224): continuous
//! turbulence, discrete gusts, wind shear and downbursts, and their coupling into an
//! aircraft's equations of motion (the paper's Eqs. 1–7).
//!
//! ## Conventions a user can get wrong
//! * **Units** are SI everywhere: m, s, m/s, rad, kg. Names carry the unit
//!   (`airspeed_m_s`, `length_scale_m`). Imperial figures from MIL-F-8785C are converted
//!   once, where the table is defined.
//! * **Frames** are named as in the paper: F_E is ground-fixed, flat earth, x north, y east,
//!   z **down** (NED), origin on the ground, so height above ground is `h = −z`.
//!   F_B is the body frame, x forward, y right wing, z down.
//! * **Wind** `W` is the velocity of the air relative to F_E (Eq. 3: `V_E = V + W`). A
//!   downdraft has `W_z > 0` (NED). A "wind from the north" has `W_x < 0`.
//! * **Gradients** are `∂W_i/∂x_j` with row `i` the wind component and column `j` the
//!   direction of differentiation, in 1/s.
//! * **Gust rotation rates** follow Eq. 7: `p_G = ∂W_z/∂y`, `q_G = −∂W_z/∂x`,
//!   `r1_G = −∂W_x/∂y`, `r2_G = ∂W_y/∂x`, in body axes; a rigidly rotating air mass
//!   `W = ω × r` gives exactly `(p_G, q_G, r_G) = ω`.
//! * **The Eq. 5 trap**: see [`coupling`]. `Ẇ_B` in Eq. 5 is the rate of change of the
//!   *body-axis components* of the wind; squall returns it and, separately, the earth-frame
//!   rate rotated into body axes, and says which equation each belongs in.
//!
//! ## Example: the wind terms for one frame
//! ```
//! use squall::coupling::{AircraftKinematics, FourPointGeometry, FourPointModel, GustRateMethod};
//! use squall::downburst::{CoreModel, DownburstCell, VortexRing};
//! use squall::frames::EulerAngles;
//! use squall::profile::MeanWindProfile;
//! use squall::{Vec3, WindFieldExt};
//!
//! // the paper's 8 m/s power-law wind from the north, plus a ring-vortex downburst 3 km ahead
//! let ring = VortexRing::new(1000.0, 500.0, 28_000.0, CoreModel::LambOseen, 100.0)?;
//! let wind = MeanWindProfile::robinson_reid(0.0).plus(DownburstCell::new(vec![ring], [3000.0, 0.0])?);
//! let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
//! let kin = AircraftKinematics {
//!     position_ned_m: Vec3::new(0.0, 0.0, -160.0),
//!     velocity_ned_m_s: Vec3::new(77.0, 0.0, 4.0),
//!     dcm_ned_to_body: EulerAngles::new(0.0, 0.0, 0.0).dcm_ned_to_body(),
//!     body_rates_rad_s: Vec3::zeros(),
//! };
//! let d = model.evaluate(&wind, &kin, 0.0);
//! // V_B = C_BE V_E − W_B (Eq. 3); the aircraft meets the downburst's headwind outflow
//! let v_air = d.air_velocity_body_m_s(&kin);
//! assert!(v_air.x > 77.0);
//! assert!(d.gust_rates.q_g_rad_s.is_finite());
//! # Ok::<(), squall::Error>(())
//! ```
//!
//! ## Example: a scenario's atmosphere along a flight
//! The library behind `squall atmosphere`: a scenario file's `[atmosphere]` (here inline
//! TOML: the paper's mean wind, M1 turbulence and a ring-vortex downburst) for one seed,
//! stepped along a trajectory in time order.
//! ```
//! use squall::atmosphere::{Atmosphere, TrajectoryPoint};
//!
//! let scenario = r#"
//! [atmosphere.mean_wind]
//! speed_m_s = 8.0
//! [atmosphere.turbulence]
//! model = "m1"
//! [[atmosphere.downburst]]
//! model = "single-ring"
//! radius_m = 1000.0
//! height_m = 500.0
//! circulation_m2_s = 28000.0
//! centre_along_m = -3000.0
//! "#;
//! let seed = 7;
//! let mut atm = Atmosphere::from_scenario_toml(scenario, "inline", std::path::Path::new("."), seed)?;
//! let dt_s = 0.1;
//! for k in 0..50 {
//!     let t_s = k as f64 * dt_s;
//!     let p = TrajectoryPoint {
//!         t_s,
//!         // a 3° approach at 77 m/s, heading north toward the runway threshold at x = 0
//!         position_ned_m: [-6000.0 + 77.0 * t_s, 0.0, -330.0 + 4.0 * t_s],
//!         velocity_ned_m_s: [77.0, 0.0, 4.0],
//!         euler_rad: [0.0, 0.0, 0.0],
//!     };
//!     let d = atm.step_point(&p, if k == 0 { 0.0 } else { dt_s })?;
//!     assert!(d.wind_ned_m_s.iter().all(|w| w.is_finite()) && d.f_factor.is_finite());
//! }
//! # Ok::<(), squall::Error>(())
//! ```
//! README.md's Examples use the same call from the command line (`squall atmosphere`).
//!
//! ## Reproducibility
//! Every random process draws from its own named stream of a portable generator
//! ([`rng`]), derived from one master seed with a documented mixing function: the
//! generators' raw bits are the same on every platform. What is promised for the output:
//! * **the same binary on the same platform** gives bit-identical output for the same
//!   scenario and seed, **whatever the thread count** (work is split so that no result
//!   depends on which thread computed it);
//! * **across platforms** the output may differ in the last bits: the models call the
//!   platform's libm (`exp`, `powf`, `sin`, …), whose results are not correctly rounded and
//!   differ between libcs and operating systems, and the FFTs of the 3-D boxes pick their
//!   SIMD kernels from the CPU at run time. Statistics are unaffected; the bits are not.
//!
//! The first samples of each model are pinned to the bit in `tests/value_stability.rs`:
//! a change there changes users' results for the same seed and is called out as such.
#![forbid(unsafe_code)]

/// README.md's Rust example, compiled and run with the doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

// The test wind field lives with the integration tests (crates/squall/tests/support);
// the unit tests include it too, through `squall::` paths that name this crate.
#[cfg(test)]
extern crate self as squall;
#[cfg(test)]
#[path = "../tests/support/test_field.rs"]
mod test_field;

pub mod atmosphere;
pub(crate) mod autodiff;
pub mod coupling;
pub mod downburst;
pub mod error;
pub mod field;
pub mod field3d;
pub mod filters;
pub mod frames;
pub mod gust;
pub mod ladder;
mod ladder_table;
pub mod limits;
mod par;
pub mod profile;
pub mod rng;
pub mod spectra;
pub mod stats;
pub mod turbulence;
pub mod units;

pub use error::{Error, Result};
pub use field::{Mat3, Vec3, WindField, WindFieldExt, WindSample};
/// The linear-algebra crate of squall's signatures ([`Vec3`], [`Mat3`] are its
/// `Vector3<f64>`, `Matrix3<f64>`), re-exported so a user's version always matches.
pub use nalgebra;

/// The names most programs need, in one `use squall::prelude::*;`: the atmosphere and its
/// inputs and outputs, the wind-field contract, the model choices, the error type.
pub mod prelude {
    pub use crate::atmosphere::{Atmosphere, PreparedAtmosphere, TrajectoryPoint};
    pub use crate::coupling::{AircraftKinematics, Disturbance, FourPointGeometry, GustRates};
    pub use crate::error::{Error, Result};
    pub use crate::field::{Mat3, Vec3, WindField, WindFieldExt, WindSample};
    pub use crate::turbulence::{TurbulenceKind, TurbulenceModel};
}
