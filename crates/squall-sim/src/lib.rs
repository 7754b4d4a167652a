//! # squall-sim — the aircraft that flies through squall's atmosphere
//!
//! A 747-class 6-DOF rigid-body model, pilot models and the approach tasks of Robinson &
//! Reid (1990) will live here (issue 6). The wind enters only through
//! [`squall::coupling`]. This crate is intentionally empty until then.
#![forbid(unsafe_code)]
