//! A scenario file: `squall_sim::scenario::parse`, then `Scenario::build` and a run of at
//! most one second of flight.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(mut s) = squall_sim::scenario::parse(text, "fuzz.toml") else { return };
    if squall_fuzz::too_costly(&s.atmosphere) {
        return;
    }
    // Keep a run short; a NaN stays NaN and is refused by the validation.
    s.sim.max_time_s = s.sim.max_time_s.min(1.0);
    let Ok(sim) = s.build(s.seed, squall_fuzz::scratch_dir()) else { return };
    let _ = sim.run();
});
