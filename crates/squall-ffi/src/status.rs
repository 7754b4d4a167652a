//! Status codes of the C ABI, their messages, and the fixed-size message buffer a handle
//! keeps its last error in (written without allocating).

use std::ffi::{CStr, c_char, c_int};
use std::fmt;

/// The status code every fallible entry point returns (`0` is success). The functions
/// return it as a C `int`; [`squall_error_message`] gives the text of each.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SquallStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument that must not be NULL was NULL.
    NullPointer = 1,
    /// An input was NaN or infinite.
    NonFinite = 2,
    /// An argument was out of its domain (a negative step, an array length whose byte size
    /// overflows, text that is not UTF-8).
    InvalidArgument = 3,
    /// The scenario text could not be parsed or built into an atmosphere.
    InvalidScenario = 4,
    /// A step failed inside the atmosphere (a turbulence filter that could not be retuned);
    /// `squall_atmosphere_last_error` has the message. The handle stays usable.
    StepFailed = 5,
    /// The library panicked; the panic was caught at the boundary. The handle is poisoned.
    Panic = 6,
    /// The handle met a panic earlier and refuses further steps; free it.
    Poisoned = 7,
}

/// Every status, in code order.
const ALL: [SquallStatus; 8] = [
    SquallStatus::Ok,
    SquallStatus::NullPointer,
    SquallStatus::NonFinite,
    SquallStatus::InvalidArgument,
    SquallStatus::InvalidScenario,
    SquallStatus::StepFailed,
    SquallStatus::Panic,
    SquallStatus::Poisoned,
];

impl SquallStatus {
    /// The code as the C functions return it.
    pub const fn code(self) -> c_int {
        self as c_int
    }

    /// The status of `code`, if it is one.
    pub fn from_code(code: c_int) -> Option<SquallStatus> {
        ALL.into_iter().find(|s| s.code() == code)
    }

    /// The message of the status (static, NUL-terminated).
    pub const fn message(self) -> &'static CStr {
        match self {
            SquallStatus::Ok => c"ok",
            SquallStatus::NullPointer => c"a required pointer argument is NULL",
            SquallStatus::NonFinite => c"an input is NaN or infinite",
            SquallStatus::InvalidArgument => c"an argument is out of its domain",
            SquallStatus::InvalidScenario => c"the scenario could not be built into an atmosphere",
            SquallStatus::StepFailed => c"the atmosphere step failed (see squall_atmosphere_last_error)",
            SquallStatus::Panic => c"internal panic caught at the C boundary (the handle is poisoned)",
            SquallStatus::Poisoned => c"the handle is poisoned by an earlier panic; free it",
        }
    }
}

/// The message of a status code returned by any squall function: a static NUL-terminated
/// string, never NULL ("unknown status code" for a code squall does not return).
#[unsafe(no_mangle)]
pub extern "C" fn squall_error_message(code: c_int) -> *const c_char {
    let text = std::panic::catch_unwind(|| match SquallStatus::from_code(code) {
        Some(s) => s.message(),
        None => c"unknown status code",
    });
    text.unwrap_or(c"internal panic caught at the C boundary").as_ptr()
}

/// Capacity of a handle's last-error message, bytes including the terminating NUL.
pub const SQUALL_LAST_ERROR_CAPACITY: usize = 512;

/// A NUL-terminated message of at most [`SQUALL_LAST_ERROR_CAPACITY`] bytes, written through
/// [`fmt::Write`] without allocating; longer text is cut at a UTF-8 character boundary.
pub struct MessageBuffer {
    bytes: [u8; SQUALL_LAST_ERROR_CAPACITY],
    len: usize,
}

impl Default for MessageBuffer {
    fn default() -> Self {
        Self { bytes: [0; SQUALL_LAST_ERROR_CAPACITY], len: 0 }
    }
}

impl MessageBuffer {
    /// Empty the message.
    pub fn clear(&mut self) {
        self.len = 0;
        self.bytes[0] = 0;
    }

    /// The message text.
    pub fn as_str(&self) -> &str {
        // Only whole characters are ever copied in (`write_str`), so this cannot fail.
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }

    /// The message as a C string, valid while the buffer is neither written nor dropped.
    pub fn as_ptr(&self) -> *const c_char {
        self.bytes.as_ptr().cast()
    }
}

impl fmt::Write for MessageBuffer {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = SQUALL_LAST_ERROR_CAPACITY - 1 - self.len;
        let take = floor_char_boundary(s, room);
        self.bytes[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        self.bytes[self.len] = 0;
        Ok(())
    }
}

/// The largest `k ≤ max` at which `s` can be cut (a UTF-8 character boundary).
pub fn floor_char_boundary(s: &str, max: usize) -> usize {
    if max >= s.len() {
        return s.len();
    }
    (0..=max).rev().find(|&k| s.is_char_boundary(k)).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write;

    #[test]
    fn codes_round_trip_and_have_distinct_messages() {
        for (k, s) in ALL.iter().enumerate() {
            assert_eq!(s.code(), k as c_int);
            assert_eq!(SquallStatus::from_code(s.code()), Some(*s));
        }
        assert_eq!(SquallStatus::from_code(99), None);
        let mut msgs: Vec<_> = ALL.iter().map(|s| s.message()).collect();
        msgs.dedup();
        assert_eq!(msgs.len(), ALL.len());
    }

    #[test]
    fn long_messages_are_cut_on_a_character_boundary() {
        let mut m = MessageBuffer::default();
        for _ in 0..300 {
            m.write_str("é").unwrap();
        }
        assert_eq!(m.as_str().len(), SQUALL_LAST_ERROR_CAPACITY - 2);
        assert!(m.as_str().chars().all(|c| c == 'é'));
        m.clear();
        assert_eq!(m.as_str(), "");
        write!(m, "t = {:.1}", 2.5).unwrap();
        assert_eq!(m.as_str(), "t = 2.5");
    }
}
