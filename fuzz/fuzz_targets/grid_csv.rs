//! The numeric CSV readers: `read_numeric_csv` with the grids' and the fit's headers,
//! `Grid3d::read_csv` and `VerticalSection::read_csv`; a grid read is sampled.
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall::downburst::grid::{Grid3d, VerticalSection, read_numeric_csv};

fuzz_target!(|data: &[u8]| {
    let path = squall_fuzz::scratch_file("input.csv", data);
    let _ = read_numeric_csv(&path, &["x_m", "z_m", "wx_m_s", "wz_up_m_s"]);
    let _ = read_numeric_csv(&path, &["x_m", "y_m", "z_m", "t_s"]);
    if let Ok(g) = Grid3d::read_csv(&path) {
        squall_fuzz::sample_all(&g);
    }
    if let Ok(s) = VerticalSection::read_csv(&path, [100.0, -50.0], 0.3) {
        squall_fuzz::sample_all(&s);
    }
});
