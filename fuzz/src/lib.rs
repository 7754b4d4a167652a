//! Helpers shared by the fuzz targets: a per-process scratch directory (the readers under
//! test take paths), the bounds that keep one input cheap enough to fuzz, and a fixed set
//! of sample points.
//!
//! A target's contract: any `Err` is a correct answer to bad input; only a panic, an
//! abort, a timeout or running out of memory (`-rss_limit_mb`) is a failure.

use squall::atmosphere::config::{AtmosphereConfig, RingModel, TurbulenceKind};
use squall::{Vec3, WindField};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Box points a fuzz input may ask for (the library accepts far more; a large box is slow,
/// not wrong, and would only make the fuzzer report timeouts).
pub const MAX_BOX_POINTS: usize = 1 << 15;

/// Downburst cells an input may ask for (each builds a look-up table).
pub const MAX_CELLS: usize = 3;

/// Rings sampled through look-up tables an input may ask for.
pub const MAX_TABLE_RINGS: usize = 1;

/// A grid file the TOML targets' scenarios may name (`grid3d.csv`, `section.csv`).
const GRID3D_CSV: &str = "x_m,y_m,height_m,wx_m_s,wy_m_s,wz_m_s\n\
-1000,-1000,0,1,0,0\n1000,-1000,0,1,0,0\n-1000,1000,0,1,0,0\n1000,1000,0,1,0,0\n\
-1000,-1000,500,2,0,1\n1000,-1000,500,2,0,1\n-1000,1000,500,2,0,1\n1000,1000,500,2,0,1\n";
const SECTION_CSV: &str = "s_m,height_m,w_along_m_s,w_up_m_s\n\
0,0,0,0\n2000,0,-5,0\n0,600,1,-3\n2000,600,-4,-2\n";

/// The scratch directory of this process, made once, with the grid files above and the
/// repository's scenarios in it.
pub fn scratch_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("squall-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("a scratch directory");
        let files: [(&str, &str); 6] = [
            ("grid3d.csv", GRID3D_CSV),
            ("section.csv", SECTION_CSV),
            ("turbulence-nt.toml", include_str!("../../scenarios/turbulence-nt.toml")),
            ("turbulence-m1.toml", include_str!("../../scenarios/turbulence-m1.toml")),
            ("downburst-sr1.toml", include_str!("../../scenarios/downburst-sr1.toml")),
            ("downburst-tr1.toml", include_str!("../../scenarios/downburst-tr1.toml")),
        ];
        for (name, text) in files {
            std::fs::write(d.join(name), text).expect("a scratch file");
        }
        d
    })
}

/// Write `bytes` to the scratch file `name` and return its path.
pub fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let p = scratch_dir().join(name);
    std::fs::write(&p, bytes).expect("a scratch file");
    p
}

/// True when an `[atmosphere]` would be slow to build but not wrong: a box larger than
/// [`MAX_BOX_POINTS`], more than [`MAX_CELLS`] cells or [`MAX_TABLE_RINGS`] tabulated rings, or a grid file other than one of the
/// scratch directory's (an absolute path could name a device).
pub fn too_costly(a: &AtmosphereConfig) -> bool {
    let big_box = a.turbulence.as_ref().is_some_and(|t| {
        matches!(t.model, TurbulenceKind::M3 | TurbulenceKind::M4)
            && t.box_points.iter().try_fold(1usize, |n, &k| n.checked_mul(k)).is_none_or(|n| n > MAX_BOX_POINTS)
    });
    let foreign_grid = a.grid.as_ref().is_some_and(|g| {
        let name = g.path.to_string_lossy();
        name != "grid3d.csv" && name != "section.csv"
    });
    // A look-up table is built per ring: a triple ring's takes seconds under ASan.
    let table_rings: usize = a
        .downburst
        .iter()
        .filter(|d| d.lookup_table)
        .map(|d| if d.model == RingModel::TripleRing { 3 } else { 1 })
        .sum();
    big_box || a.downburst.len() > MAX_CELLS || table_rings > MAX_TABLE_RINGS || foreign_grid
}

/// Points the targets sample a field at: on the approach, far away, underground, at
/// extreme and non-finite coordinates.
pub const POINTS: [[f64; 3]; 8] = [
    [0.0, 0.0, -50.0],
    [-3000.0, 10.0, -160.0],
    [500.0, -700.0, -400.0],
    [1.0e7, 1.0e7, -1.0e5],
    [0.0, 0.0, 10.0],
    [-1.0e300, 1.0e300, -1.0e300],
    [f64::NAN, 0.0, -100.0],
    [f64::INFINITY, f64::NEG_INFINITY, -100.0],
];

/// Sample `field` at every point of [`POINTS`] (the results are not checked: a panic is the
/// failure looked for).
pub fn sample_all(field: &dyn WindField) {
    for p in POINTS {
        let s = field.sample(Vec3::from(p), 1.0);
        std::hint::black_box(s);
    }
}
