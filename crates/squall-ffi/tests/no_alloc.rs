//! The real-time contract's "a successful step allocates nothing": `squall_atmosphere_step`
//! and `squall_atmosphere_sample_field` on the SR1 downburst with M1 turbulence, under
//! allocation-counter's counting global allocator (this test binary only).

use squall_ffi::{
    SquallAtmosphere, SquallDisturbance, SquallKinematics, squall_atmosphere_free, squall_atmosphere_new,
    squall_atmosphere_sample_field, squall_atmosphere_step,
};
use std::ffi::CString;

fn sr1_with_m1() -> CString {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/downburst-sr1.toml");
    let text = std::fs::read_to_string(path).expect("scenarios/downburst-sr1.toml");
    let turbulence = "\n[atmosphere.turbulence]\nmodel = \"m1\"\nintensity = \"esdu\"\nkurtosis = 5.0\n";
    CString::new(text + turbulence).expect("no NUL in the scenario")
}

/// A 3° approach from 6 km at 77 m/s, with the airspeed stepping between 77 and 80 m/s
/// every 5 s so the M1 filters retune.
fn approach(i: usize, dt_s: f64) -> SquallKinematics {
    let gamma = 3.0_f64.to_radians();
    let t = i as f64 * dt_s;
    let v = if (i / 500).is_multiple_of(2) { 77.0 } else { 80.0 };
    SquallKinematics {
        t_s: t,
        position_ned_m: [-6000.0 + 77.0 * gamma.cos() * t, 0.0, -(6000.0 * gamma.tan() - 77.0 * gamma.sin() * t)],
        velocity_ned_m_s: [v * gamma.cos(), 0.0, v * gamma.sin()],
        euler_rad: [0.0, 0.02, 0.0],
    }
}

#[test]
fn the_counter_counts() {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(info.count_total >= 1);
}

#[test]
fn steps_and_field_samples_do_not_allocate() {
    let text = sr1_with_m1();
    let mut error = [0 as std::ffi::c_char; 256];
    // SAFETY: NUL-terminated text, a 256-byte error buffer.
    let atm: *mut SquallAtmosphere = unsafe { squall_atmosphere_new(text.as_ptr(), 3, error.as_mut_ptr(), 256) };
    assert!(!atm.is_null());
    let dt = 0.01;
    let mut out = SquallDisturbance::default();
    let mut positions = [0.0; 3 * 32];
    let mut winds = [0.0; 3 * 32];
    for (k, p) in positions.chunks_mut(3).enumerate() {
        p.copy_from_slice(&[-6000.0 + 150.0 * k as f64, 10.0, -200.0]);
    }
    let mut max_f = 0.0_f64;
    let info = allocation_counter::measure(|| {
        for i in 0..7000 {
            let kin = approach(i, dt);
            // SAFETY: a live handle and pointers to locals.
            let status = unsafe { squall_atmosphere_step(atm, &kin, if i == 0 { 0.0 } else { dt }, &mut out) };
            assert_eq!(status, 0);
            max_f = max_f.max(out.f_factor);
            if i.is_multiple_of(100) {
                // SAFETY: a live handle, arrays of 32 points.
                let s =
                    unsafe { squall_atmosphere_sample_field(atm, kin.t_s, 32, positions.as_ptr(), winds.as_mut_ptr()) };
                assert_eq!(s, 0);
            }
        }
    });
    // SAFETY: the live handle, freed once.
    unsafe { squall_atmosphere_free(atm) };
    assert_eq!(info.count_total, 0, "allocated {} times ({} bytes)", info.count_total, info.bytes_total);
    assert!(max_f > 0.05, "the approach flies through the cell (max F = {max_f})");
    assert!(winds.iter().any(|w| w.abs() > 1.0), "the field was sampled: {winds:?}");
}
