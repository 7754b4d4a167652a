//! The CLI's error: a message for a person, always exit code 2.

use std::fmt;

/// A user-facing error.
#[derive(Debug)]
pub struct CliError(pub String);

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<squall::Error> for CliError {
    fn from(e: squall::Error) -> Self {
        CliError(e.to_string())
    }
}

/// Result alias for commands.
pub type CliResult<T = ()> = Result<T, CliError>;

/// Build an error from anything printable.
pub fn fail<T>(msg: impl Into<String>) -> CliResult<T> {
    Err(CliError(msg.into()))
}
