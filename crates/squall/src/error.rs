//! The crate's single error type.
//!
//! Every variant names the offending parameter and the range it must lie in, so a command
//! line or a scenario loader can show it to a person unchanged.

/// Errors from constructing squall models with invalid parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric parameter is outside its allowed range (or not finite).
    #[error("{name} must be {allowed}, got {}", compact(*value))]
    OutOfRange {
        /// Parameter name, as spelled in the API and in scenario files (with its unit).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words (e.g. "finite and > 0 m").
        allowed: &'static str,
    },
    /// A parameter combination that cannot be satisfied.
    #[error("{0}")]
    Invalid(String),
}

/// A number as a person reads it: plain for ordinary magnitudes, scientific for extreme
/// ones (so an error never prints 300 digits).
pub fn compact(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) { format!("{v}") } else { format!("{v:e}") }
}

/// Result alias for squall.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite and strictly positive.
pub fn require_positive(name: &'static str, value: f64, allowed: &'static str) -> Result<f64> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(Error::OutOfRange { name, value, allowed }) }
}

/// Check that `value` is finite and not negative.
pub fn require_non_negative(name: &'static str, value: f64, allowed: &'static str) -> Result<f64> {
    if value.is_finite() && value >= 0.0 { Ok(value) } else { Err(Error::OutOfRange { name, value, allowed }) }
}

/// Check that `value` is finite and within `[lo, hi]`.
pub fn require_within(name: &'static str, value: f64, lo: f64, hi: f64, allowed: &'static str) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::OutOfRange { name, value, allowed })
    }
}

/// Check that every component of a 3-vector is finite.
pub fn require_finite_vec(name: &'static str, v: &crate::field::Vec3) -> Result<()> {
    for x in v.iter() {
        if !x.is_finite() {
            return Err(Error::OutOfRange { name, value: *x, allowed: "finite in every component" });
        }
    }
    Ok(())
}
