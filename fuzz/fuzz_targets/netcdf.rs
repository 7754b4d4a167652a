//! The NetCDF-3 readers: `Grid3d::read_netcdf` and `VerticalSection::read_netcdf`; a grid
//! read is sampled.
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall::downburst::grid::{Grid3d, VerticalSection};

fuzz_target!(|data: &[u8]| {
    let path = squall_fuzz::scratch_file("input.nc", data);
    if let Ok(g) = Grid3d::read_netcdf(&path) {
        squall_fuzz::sample_all(&g);
    }
    if let Ok(s) = VerticalSection::read_netcdf(&path, [0.0, 0.0], 1.0) {
        squall_fuzz::sample_all(&s);
    }
});
