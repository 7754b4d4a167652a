//! Simulation steps per second and approaches per minute.
//! Run: `cargo bench -p squall-sim --bench sim_steps` (figures in BENCHMARKS.md).
//!
//! * Steps: one frame = atmosphere (M1 turbulence, kurtosis 5) → pilot → aircraft (RK4, four
//!   stages, each sampling mean wind + the TR1 triple ring from its look-up table at the
//!   four points) → metrics and log, on one thread; zone-7 approach, median of 5 runs; the
//!   table build is set-up and not timed.
//! * Campaign: the paper's downburst study (5 scenarios × 6 pilots) on 2 threads, including
//!   every run's set-up.

use squall_sim::campaign::{Campaign, Shard};
use squall_sim::scenario::load;
use std::path::Path;
use std::time::Instant;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut sc = load(&dir.join("downburst-tr1.toml")).expect("built-in scenario");
    sc.atmosphere.turbulence =
        Some(toml::from_str("model = \"m1\"\nkurtosis = 5.0\n").expect("valid turbulence table"));
    for (label, mean_wind) in [("TR1 table + M1", false), ("TR1 table + M1 + power-law mean wind", true)] {
        sc.atmosphere.mean_wind = mean_wind.then(Default::default);
        let mut rates = Vec::new();
        for seed in 1..=5 {
            let sim = sc.build(seed, &dir).expect("builds");
            let t = Instant::now();
            let r = sim.run().expect("runs");
            let s = t.elapsed().as_secs_f64();
            rates.push(r.summary.frames as f64 / s);
        }
        rates.sort_by(f64::total_cmp);
        println!(
            "sim steps ({label}; four-point, RK4, dt 0.01 s, 1 thread): median {:.0} steps/s (min {:.0}, max {:.0})",
            rates[2], rates[0], rates[4]
        );
    }
    let camp = Campaign::load(&dir.join("study-downburst.toml")).expect("campaign");
    let t = Instant::now();
    let r = camp.run_shard(Shard::ALL, 2, &|| {}).expect("runs");
    let s = t.elapsed().as_secs_f64();
    println!(
        "campaign {} ({} approaches, 2 threads, set-up included): {:.1} s = {:.0} approaches/minute",
        camp.name,
        r.runs.len(),
        s,
        r.runs.len() as f64 / s * 60.0
    );
}
