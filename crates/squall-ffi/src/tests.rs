//! The entry points called from Rust: errors as codes, messages, and a panic caught.

use super::*;
use squall::atmosphere::{FrameGustSource, FrameGusts, FrameInput};
use squall::coupling::{FourPointGeometry, FourPointModel, GustRateMethod};
use squall::field::SteadyWind;
use std::sync::Arc;

const MEAN_WIND: &str = "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n";

fn new(text: &CStr) -> (*mut SquallAtmosphere, String) {
    let mut error = [0 as c_char; 256];
    // SAFETY: `text` is NUL-terminated and `error` holds 256 bytes.
    let atm = unsafe { squall_atmosphere_new(text.as_ptr(), 7, error.as_mut_ptr(), error.len()) };
    // SAFETY: `squall_atmosphere_new` NUL-terminates within the buffer.
    let message = unsafe { CStr::from_ptr(error.as_ptr()) }.to_string_lossy().into_owned();
    (atm, message)
}

fn text(s: &str) -> std::ffi::CString {
    std::ffi::CString::new(s).unwrap()
}

fn kin() -> SquallKinematics {
    SquallKinematics {
        t_s: 0.0,
        position_ned_m: [-3000.0, 0.0, -150.0],
        velocity_ned_m_s: [76.9, 0.0, 4.0],
        euler_rad: [0.0, 0.02, 0.0],
    }
}

fn last_error(atm: *const SquallAtmosphere) -> String {
    // SAFETY: `atm` is live; the returned string is NUL-terminated.
    unsafe { CStr::from_ptr(squall_atmosphere_last_error(atm)) }.to_string_lossy().into_owned()
}

#[test]
fn a_bad_scenario_is_null_with_the_message() {
    let (atm, message) = new(&text("[atmosphere.mean_wind]\nspeed_m_s = -3.0\n"));
    assert!(atm.is_null());
    assert!(message.contains("speed_m_s"), "{message}");
    let (atm, message) = new(&text("[atmosphere\n"));
    assert!(atm.is_null());
    assert!(!message.is_empty());
    // SAFETY: NULL text and NULL error buffer are both allowed.
    let atm = unsafe { squall_atmosphere_new(std::ptr::null(), 1, std::ptr::null_mut(), 0) };
    assert!(atm.is_null());
}

#[test]
fn the_error_buffer_is_cut_and_terminated() {
    let mut error = [1 as c_char; 8];
    let t = text("[atmosphere\n");
    // SAFETY: `t` is NUL-terminated; `error` holds 8 bytes.
    let atm = unsafe { squall_atmosphere_new(t.as_ptr(), 1, error.as_mut_ptr(), error.len()) };
    assert!(atm.is_null());
    assert_eq!(error[7], 0);
    assert!(error[..7].iter().all(|&c| c != 0));
}

#[test]
fn null_and_non_finite_inputs_are_codes() {
    let (atm, message) = new(&text(MEAN_WIND));
    assert!(!atm.is_null(), "{message}");
    let mut out = SquallDisturbance::default();
    let k = kin();
    // SAFETY: for every call below, `atm` is live, the other pointers are NULL or to locals.
    unsafe {
        assert_eq!(squall_atmosphere_step(std::ptr::null_mut(), &k, 0.0, &mut out), 1);
        assert_eq!(squall_atmosphere_step(atm, std::ptr::null(), 0.0, &mut out), 1);
        assert_eq!(squall_atmosphere_step(atm, &k, 0.0, std::ptr::null_mut()), 1);
        assert_eq!(squall_atmosphere_step(atm, &k, f64::NAN, &mut out), SquallStatus::NonFinite.code());
        assert_eq!(squall_atmosphere_step(atm, &k, -0.01, &mut out), SquallStatus::InvalidArgument.code());
        assert!(last_error(atm).contains("negative"), "{}", last_error(atm));
        let bad = SquallKinematics { euler_rad: [0.0, f64::INFINITY, 0.0], ..k };
        assert_eq!(squall_atmosphere_step(atm, &bad, 0.01, &mut out), SquallStatus::NonFinite.code());
        assert_eq!(out, SquallDisturbance::default(), "a failed step does not write");
        assert_eq!(squall_atmosphere_step(atm, &k, 0.0, &mut out), 0);
        assert_eq!(last_error(atm), "");
        assert!(out.wind_ned_m_s[0] < -7.0, "8 m/s at 10 m from the north blows south: {out:?}");
        squall_atmosphere_free(atm);
        squall_atmosphere_free(std::ptr::null_mut());
    }
    assert_eq!(last_error(std::ptr::null()), "");
}

#[test]
fn the_batch_field_sample_matches_the_field_and_rejects_bad_input() {
    let (atm, message) = new(&text(MEAN_WIND));
    assert!(!atm.is_null(), "{message}");
    let mut p = [0.0, 0.0, -10.0, 100.0, 50.0, -300.0];
    let mut w = [0.0; 6];
    // SAFETY: for every call below, `atm` is live, the arrays hold 2 points.
    unsafe {
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, 2, p.as_ptr(), w.as_mut_ptr()), 0);
        for i in 0..2 {
            let expected = (*atm).field_wind_ned_m_s([p[3 * i], p[3 * i + 1], p[3 * i + 2]], 0.0);
            assert_eq!(w[3 * i..3 * i + 3], expected);
        }
        assert!((w[0] + 8.0).abs() < 1e-12, "8 m/s at the 10 m reference height: {w:?}");
        // In place.
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, 2, p.as_ptr(), p.as_mut_ptr()), 0);
        assert_eq!(p, w);
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, 0, std::ptr::null(), std::ptr::null_mut()), 0);
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, 1, std::ptr::null(), w.as_mut_ptr()), 1);
        assert_eq!(squall_atmosphere_sample_field(std::ptr::null(), 0.0, 1, p.as_ptr(), w.as_mut_ptr()), 1);
        assert_eq!(squall_atmosphere_sample_field(atm, f64::NAN, 1, p.as_ptr(), w.as_mut_ptr()), 2);
        let huge = usize::MAX / 2;
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, huge, p.as_ptr(), w.as_mut_ptr()), 3);
        p[4] = f64::NAN;
        assert_eq!(squall_atmosphere_sample_field(atm, 0.0, 2, p.as_ptr(), w.as_mut_ptr()), 2);
        squall_atmosphere_free(atm);
    }
}

/// A frame source that panics once the aircraft is below 100 m.
struct PanicBelow100m;

impl FrameGustSource for PanicBelow100m {
    fn step(&mut self, input: &FrameInput<'_>) -> FrameGusts {
        assert!(input.height_m >= 100.0, "test source: below 100 m");
        FrameGusts::default()
    }
}

#[test]
fn a_panic_is_a_code_and_poisons_the_handle() {
    let field = Arc::new(SteadyWind::new(Vec3::new(-5.0, 0.0, 0.0)));
    let four_point = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    let atmosphere = Atmosphere::new(field, four_point).with_source(Box::new(PanicBelow100m));
    let atm =
        Box::into_raw(Box::new(SquallAtmosphere { atmosphere, last_error: MessageBuffer::default(), poisoned: false }));
    let mut out = SquallDisturbance::default();
    let mut k = kin();
    // SAFETY: for every call below, `atm` is live, the other pointers to locals.
    unsafe {
        assert_eq!(squall_atmosphere_step(atm, &k, 0.0, &mut out), 0);
        assert_eq!(out.wind_ned_m_s, [-5.0, 0.0, 0.0]);
        k.position_ned_m[2] = -50.0;
        assert_eq!(squall_atmosphere_step(atm, &k, 0.01, &mut out), SquallStatus::Panic.code());
        assert!(last_error(atm).contains("panic"), "{}", last_error(atm));
        k.position_ned_m[2] = -150.0;
        assert_eq!(squall_atmosphere_step(atm, &k, 0.01, &mut out), SquallStatus::Poisoned.code());
        squall_atmosphere_free(atm);
    }
}

#[test]
fn version_and_messages_are_c_strings() {
    // SAFETY: both return static NUL-terminated strings.
    let v = unsafe { CStr::from_ptr(squall_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    for code in -1..10 {
        // SAFETY: as above.
        let m = unsafe { CStr::from_ptr(squall_error_message(code)) };
        assert!(!m.to_bytes().is_empty());
    }
    // SAFETY: as above.
    let unknown = unsafe { CStr::from_ptr(squall_error_message(42)) };
    assert_eq!(unknown.to_str().unwrap(), "unknown status code");
}
