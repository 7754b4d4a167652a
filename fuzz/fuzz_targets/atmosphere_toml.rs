//! The `[atmosphere]` section: `Atmosphere::from_scenario_toml`, then `step_point` along a
//! short descending track (and at extreme points).
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall::atmosphere::config::AtmosphereConfig;
use squall::atmosphere::{Atmosphere, TrajectoryPoint};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(config) = AtmosphereConfig::from_scenario_toml(text, "fuzz.toml") else { return };
    if squall_fuzz::too_costly(&config) {
        return;
    }
    let Ok(mut atmosphere) = Atmosphere::from_scenario_toml(text, "fuzz.toml", squall_fuzz::scratch_dir(), 7) else {
        return;
    };
    for (k, p) in squall_fuzz::POINTS.iter().enumerate() {
        let t = k as f64 * 0.05;
        let point = TrajectoryPoint {
            t_s: t,
            position_ned_m: *p,
            velocity_ned_m_s: [77.0, 0.0, 4.0],
            euler_rad: [0.0, -0.05, 0.0],
        };
        let _ = atmosphere.step_point(&point, if k == 0 { 0.0 } else { 0.05 });
    }
    squall_fuzz::sample_all(atmosphere.field());
});
