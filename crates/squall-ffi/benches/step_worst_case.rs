//! Worst-case time of `squall_atmosphere_step` (the real-time contract in `squall.h`):
//! 10^5 steps at 100 Hz of a 3° approach through the SR1 downburst with M1 turbulence,
//! each step timed alone; the path restarts 6 km out every 7,000 steps (a height jump the
//! M1 filters retune for). Prints the maximum, the 99.99th, 99.9th and 50th percentiles and
//! the mean of the per-step minimum over three repetitions, for three seeds. Run: `cargo bench -p squall-ffi --bench step_worst_case`.

use squall_ffi::{
    SquallDisturbance, SquallKinematics, squall_atmosphere_free, squall_atmosphere_new, squall_atmosphere_step,
};
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

const STEPS: usize = 100_000;
const DT_S: f64 = 0.01;

fn kinematics(i: usize) -> SquallKinematics {
    let gamma = 3.0_f64.to_radians();
    let t = (i % 7000) as f64 * DT_S;
    SquallKinematics {
        t_s: i as f64 * DT_S,
        position_ned_m: [-6000.0 + 77.0 * gamma.cos() * t, 5.0, -(6000.0 * gamma.tan() - 77.0 * gamma.sin() * t)],
        velocity_ned_m_s: [77.0 * gamma.cos(), 0.0, 77.0 * gamma.sin()],
        euler_rad: [0.01, 0.02, 0.005],
    }
}

/// Wall time of each step of one run, ns.
fn run(text: &CString, path: &[SquallKinematics], seed: u64) -> Vec<u64> {
    // SAFETY: NUL-terminated text; no error buffer.
    let atm = unsafe { squall_atmosphere_new(text.as_ptr(), seed, std::ptr::null_mut(), 0) };
    assert!(!atm.is_null(), "the scenario builds");
    let mut out = SquallDisturbance::default();
    let mut ns = Vec::with_capacity(path.len());
    for (i, kin) in path.iter().enumerate() {
        let dt = if i == 0 { 0.0 } else { DT_S };
        let start = Instant::now();
        // SAFETY: a live handle used by this thread only; pointers to live values.
        let status = unsafe { squall_atmosphere_step(atm, black_box(kin), dt, &mut out) };
        let elapsed = start.elapsed();
        assert_eq!(status, 0, "step {i}");
        black_box(&out);
        ns.push(elapsed.as_nanos() as u64);
    }
    // SAFETY: the live handle, freed once.
    unsafe { squall_atmosphere_free(atm) };
    ns
}

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/downburst-sr1.toml");
    let text = std::fs::read_to_string(path).expect("scenarios/downburst-sr1.toml");
    let text = text + "\n[atmosphere.turbulence]\nmodel = \"m1\"\nintensity = \"esdu\"\nkurtosis = 5.0\n";
    let text = CString::new(text).expect("no NUL");
    let path: Vec<SquallKinematics> = (0..STEPS).map(kinematics).collect();
    // A run is deterministic for its seed, so the same step costs the same work each time:
    // the per-step minimum over three repetitions removes preemption by other processes
    // (the raw maximum is printed too).
    for seed in 1..=3 {
        let runs: Vec<Vec<u64>> = (0..3).map(|_| run(&text, &path, seed)).collect();
        let raw_max = runs.iter().flatten().max().copied().unwrap_or(0);
        let mut ns: Vec<u64> = (0..STEPS).map(|i| runs.iter().map(|r| r[i]).min().unwrap_or(0)).collect();
        let (worst_step, _) = ns.iter().enumerate().max_by_key(|(_, v)| **v).unwrap_or((0, &0));
        let mean = ns.iter().sum::<u64>() as f64 / STEPS as f64;
        ns.sort_unstable();
        let pct = |p: f64| ns[((STEPS as f64 * p) as usize).min(STEPS - 1)];
        println!(
            "seed {seed}: {STEPS} steps, per-step min of 3 runs: max {} ns (step {worst_step}), p99.99 {} ns, \
             p99.9 {} ns, median {} ns, mean {mean:.0} ns; raw max over the 3 runs {raw_max} ns",
            ns[STEPS - 1],
            pct(0.9999),
            pct(0.999),
            pct(0.5)
        );
    }
}
