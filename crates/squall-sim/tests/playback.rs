//! Gridded wind playback in a flight: the SR2 ring system sampled onto a vertical section
//! along the approach, written as CSV and flown back through `[atmosphere.grid]`, gives the
//! same approach as the ring model itself (the interpolation and the missing cross-track
//! variation are the only differences).

use squall::downburst::grid::VerticalSection;
use squall_sim::scenario::{GridConfig, GridKind, load};
use std::path::Path;

#[test]
fn vertical_section_playback_reproduces_the_ring_approach() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let ring = load(&dir.join("downburst-sr1.toml")).unwrap();
    let start = squall::field::Vec3::new(-9000.0, 0.0, -470.0);
    let atm = squall_sim::atmosphere::build(&ring, 1, start, 77.0, &dir).unwrap();
    let origin = ring.ils.point(-10_000.0, 0.0, 0.0);
    let s: Vec<f64> = (0..=440).map(|i| 25.0 * i as f64).collect();
    let h: Vec<f64> = (0..=80).map(|j| 10.0 * j as f64).collect();
    let section =
        VerticalSection::from_field(atm.field(), s, h, [origin.x, origin.y], ring.ils.runway_heading_rad).unwrap();
    let tmp = std::env::temp_dir().join(format!("squall-playback-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let csv = tmp.join("sr1-section.csv");
    section.write_csv(&csv).unwrap();

    let mut grid = ring.clone();
    grid.atmosphere.downburst.clear();
    grid.atmosphere.grid = Some(GridConfig { kind: GridKind::VerticalSection, path: csv, origin_along_m: -10_000.0 });
    let a = ring.build(1, &dir).unwrap().run().unwrap().summary;
    let b = grid.build(1, &dir).unwrap().run().unwrap().summary;
    eprintln!(
        "ring: GS+ {:?} GS− {:?} V+ {:?} V− {:?}; grid: GS+ {:?} GS− {:?} V+ {:?} V− {:?}",
        a.gs_plus, a.gs_minus, a.v_plus_m_s, a.v_minus_m_s, b.gs_plus, b.gs_minus, b.v_plus_m_s, b.v_minus_m_s
    );
    let d = |x: Option<f64>, y: Option<f64>| (x.unwrap() - y.unwrap()).abs();
    assert_eq!(a.outcome, b.outcome);
    // measured: 5.5e-6 and 5e-7 in GS±, 4.5e-4 and 4.2e-4 m/s in V± (25 m × 10 m grid)
    assert!(d(a.gs_plus, b.gs_plus) < 5e-5 && d(a.gs_minus, b.gs_minus) < 5e-5, "{a:?}\n{b:?}");
    assert!(d(a.v_plus_m_s, b.v_plus_m_s) < 5e-3 && d(a.v_minus_m_s, b.v_minus_m_s) < 5e-3, "{a:?}\n{b:?}");
    assert!((a.min_airspeed_m_s - b.min_airspeed_m_s).abs() < 0.02);
    assert!((a.max_f_factor_1km - b.max_f_factor_1km).abs() < 0.002);
    // and the gridded flight is not trivially the calm one
    assert!(b.v_minus_m_s.unwrap() < -1.0 && b.max_f_factor_1km > 0.05);
}
