//! # squall-sim — the aircraft that flies through squall's atmosphere
//!
//! The 747-class 6-DOF model ([`aircraft`], [`eom`], [`trim`]) of Robinson & Reid (1990),
//! pilot models, approach tasks and the evaluation metrics of the paper's study
//! ([`metrics`]: flight-path deterioration parameters, Eqs. 19–22). The wind enters only
//! through [`squall::coupling`].
#![forbid(unsafe_code)]

pub mod aircraft;
pub mod campaign;
pub mod eom;
pub mod metrics;
pub mod pilot;
pub mod scenario;
pub mod sim;
pub mod task;
pub mod trim;
