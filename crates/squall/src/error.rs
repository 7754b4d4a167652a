//! The crate's single error type.
//!
//! Every variant names the offending parameter and the range it must lie in, so a command
//! line or a scenario loader can show it to a person unchanged.

/// Errors from constructing squall models with invalid parameters, and from reading or
/// writing their files.
///
/// I/O failures carry the file and the operating system's error ([`Error::Io`], with
/// [`std::error::Error::source`]); parse failures carry the file (or the origin of a text)
/// and the line ([`Error::Parse`]), so a caller can point at the place without parsing the
/// message.
#[derive(Debug, Clone, thiserror::Error)]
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
    /// A file could not be opened, read or written.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done: `"read"` or `"write"`.
        action: &'static str,
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's error (shared, so the error stays `Clone`).
        #[source]
        source: std::sync::Arc<std::io::Error>,
    },
    /// The content of a file or text is malformed.
    #[error("{origin}{}: {message}", line.map(|l| format!(" at line {l}")).unwrap_or_default())]
    Parse {
        /// The file's path, or where the text came from (e.g. `"scenario text"`).
        origin: String,
        /// The 1-based line of the fault, when known.
        line: Option<usize>,
        /// What is wrong, in words.
        message: String,
    },
}

impl Error {
    /// An [`Error::Io`] for reading `path`.
    pub fn read(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io { action: "read", path: path.to_path_buf(), source: std::sync::Arc::new(source) }
    }

    /// An [`Error::Io`] for writing `path`.
    pub fn write(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io { action: "write", path: path.to_path_buf(), source: std::sync::Arc::new(source) }
    }
}

/// Equal when of the same kind with the same fields; two [`Error::Io`] compare their
/// action, path and [`std::io::ErrorKind`] (an `io::Error` is not comparable itself).
impl PartialEq for Error {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (
                Self::OutOfRange { name: a, value: v, allowed: r },
                Self::OutOfRange { name: b, value: w, allowed: s },
            ) => a == b && v.to_bits() == w.to_bits() && r == s,
            (Self::Invalid(a), Self::Invalid(b)) => a == b,
            (Self::Io { action: a, path: p, source: e }, Self::Io { action: b, path: q, source: f }) => {
                a == b && p == q && e.kind() == f.kind()
            }
            (Self::Parse { origin: a, line: l, message: m }, Self::Parse { origin: b, line: k, message: n }) => {
                a == b && l == k && m == n
            }
            _ => false,
        }
    }
}

/// A number as a person reads it: plain for ordinary magnitudes, scientific for extreme
/// ones (so an error never prints 300 digits).
pub fn compact(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) { format!("{v}") } else { format!("{v:e}") }
}

/// Result alias for squall.
pub type Result<T> = std::result::Result<T, Error>;

// The `require_*` checks are public on purpose: crates built on squall (squall-sim, a
// user's simulator) check their own inputs with them and report them as squall does,
// `Error::OutOfRange` naming the field and the allowed range.

/// Check that `value` is finite and strictly positive (else [`Error::OutOfRange`] naming
/// `name` and `allowed`).
///
/// ```
/// let e = squall::error::require_positive("mass_kg", -1.0, "finite and > 0 kg").unwrap_err();
/// assert!(e.to_string().contains("mass_kg"));
/// ```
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
