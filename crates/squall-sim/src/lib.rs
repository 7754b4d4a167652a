//! # squall-sim — the aircraft that flies through squall's atmosphere
//!
//! The 747-class 6-DOF model, pilot models and approach tasks of Robinson & Reid (1990)
//! will live here (issue 6); the wind enters only through [`squall::coupling`]. So far the
//! crate holds the evaluation metrics of the paper's downburst study
//! ([`metrics`]: flight-path deterioration parameters, Eqs. 19–22).
#![forbid(unsafe_code)]

pub mod metrics;
