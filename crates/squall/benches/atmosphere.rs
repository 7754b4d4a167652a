//! `Atmosphere::step` per source: one frame of the atmosphere for an aircraft on a 3°
//! approach at 100 Hz (the field through the four-point model, the frame sources advanced,
//! the Disturbance with its F-factor). Run: `cargo bench -p squall --bench atmosphere`
//! (figures in BENCHMARKS.md).

use criterion::{Criterion, criterion_group, criterion_main};
use squall::atmosphere::{Atmosphere, TrajectoryPoint};
use std::hint::black_box;
use std::path::Path;

const MEAN: &str = "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n";
const TR1: &str = "[[atmosphere.downburst]]\nmodel = \"triple-ring\"\ncirculation_m2_s = 25000.0\nradius_m = 1000.0\n\
                   height_m = 500.0\ncentre_along_m = -3500.0\ncore = \"lamb-oseen\"\n";

fn cases(dir: &Path) -> Vec<(&'static str, String)> {
    let s: Vec<f64> = (0..=200).map(|i| 50.0 * i as f64).collect();
    let h: Vec<f64> = (0..=40).map(|j| 20.0 * j as f64).collect();
    let ring = squall::downburst::DownburstCell::new(
        vec![
            squall::downburst::VortexRing::new(1000.0, 500.0, 25_000.0, squall::downburst::CoreModel::LambOseen, 100.0)
                .expect("ring"),
        ],
        [-3500.0, 0.0],
    )
    .expect("cell");
    squall::downburst::grid::VerticalSection::from_field(&ring, s, h, [-10_000.0, 0.0], 0.0)
        .expect("section")
        .write_csv(&dir.join("section.csv"))
        .expect("writes");
    let t = |m: &str| format!("{MEAN}[atmosphere.turbulence]\nmodel = \"{m}\"\n");
    vec![
        ("power-law mean wind only", MEAN.to_string()),
        ("mean wind + M1", t("m1")),
        ("mean wind + M2", t("m2")),
        (
            "mean wind + Dryden (MIL)",
            format!("{MEAN}[atmosphere.turbulence]\nmodel = \"dryden\"\nintensity = \"mil-moderate\"\n"),
        ),
        ("mean wind + von Kármán (accurate)", t("von-karman")),
        ("mean wind + M4 box (4096×32×32, carried)", t("m4")),
        (
            "discrete 1 − cos gust",
            "[[atmosphere.gust]]\nshape = \"one-minus-cosine\"\ncomponent = \"w\"\namplitude_m_s = 5.0\n\
             gradient_distance_m = 100.0\nstart_time_s = 0.0\n"
                .to_string(),
        ),
        ("TR1 table", TR1.to_string()),
        ("TR1 table + M1", format!("{TR1}[atmosphere.turbulence]\nmodel = \"m1\"\n")),
        (
            "TR1 table + M1, intensity = downburst",
            format!("{TR1}[atmosphere.turbulence]\nmodel = \"m1\"\nintensity = \"downburst\"\n"),
        ),
        (
            "grid playback (vertical section)",
            "[atmosphere.grid]\nkind = \"vertical-section\"\npath = \"section.csv\"\norigin_along_m = -10000.0\n"
                .to_string(),
        ),
    ]
}

fn step(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("squall-bench-atm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut g = c.benchmark_group("Atmosphere::step (four-point, 100 Hz approach)");
    for (name, section) in cases(&dir) {
        let mut atm =
            Atmosphere::from_scenario_toml(&format!("name = \"b\"\n{section}"), name, &dir, 1).expect("builds");
        let mut k = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                // along the approach, wrapping every 90 s so the path stays in the cell
                let t = (k % 9000) as f64 * 0.01;
                k += 1;
                let p = TrajectoryPoint {
                    t_s: t,
                    position_ned_m: [-9000.0 + 77.0 * t, 0.0, -470.0 + 4.0 * t],
                    velocity_ned_m_s: [77.0, 0.0, 4.0],
                    euler_rad: [0.0, 0.03, 0.0],
                };
                black_box(atm.step_point(black_box(&p), 0.01).expect("steps"))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
