//! Box generation time against the bare FFTs on the same grid, and peak memory.
//! Run: `cargo bench -p squall --bench box_generation` (2 rayon threads; figures in
//! BENCHMARKS.md). Median of 5 runs per size (the machine is a shared VM: single runs vary by
//! ±15 %); peak memory is the process high-water mark
//! (VmHWM) after each size, sizes ascending, so it is that size's peak.

use squall::field3d::{BoxComponents, BoxPlan, BoxSpec, LowWavenumberCorrection};
use std::time::Instant;

fn hwm_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kib| kib * 1024)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // criterion-style arguments (e.g. --bench) are accepted and ignored
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().expect("thread pool");
    let base = hwm_bytes();
    println!(
        "| grid | points | generation (s) | bare FFTs (s) | ratio | peak memory (MiB) | bytes/point (peak − baseline) | planned bytes/point |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for n1 in [1024usize, 4096, 8192] {
        let spec = BoxSpec {
            n: [n1, 64, 64],
            spacing_m: [10.0; 3],
            sigma_m_s: 1.0,
            length_scale_m: 100.0,
            components: BoxComponents::Correlated,
            spectrum: squall::field3d::BoxSpectrum::VonKarman,
            low_wavenumber_correction: LowWavenumberCorrection::Off,
        };
        let plan = BoxPlan::new(spec).expect("valid spec");
        let time = |f: &dyn Fn()| {
            median(
                (0..5)
                    .map(|_| {
                        let t = Instant::now();
                        f();
                        t.elapsed().as_secs_f64()
                    })
                    .collect(),
            )
        };
        let synth = pool.install(|| time(&|| drop(std::hint::black_box(plan.realise(1)))));
        let fft = pool.install(|| time(&|| drop(std::hint::black_box(plan.fft_floor()))));
        let hwm = hwm_bytes();
        let pts = spec.points() as f64;
        println!(
            "| {n1}×64×64 | {:.2e} | {synth:.3} | {fft:.3} | {:.2} | {:.0} | {:.1} | {:.2} |",
            pts,
            synth / fft,
            hwm as f64 / (1u64 << 20) as f64,
            (hwm - base) as f64 / pts,
            BoxPlan::peak_bytes(&spec) as f64 / pts
        );
    }
}
