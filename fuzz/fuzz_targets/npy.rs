//! `.npy` boxes: `TurbulenceBox::read_npy`; a box read is sampled through `BoxField` with
//! both interpolations.
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall::Vec3;
use squall::field3d::{BoxField, BoxInterpolation, TurbulenceBox};
use std::sync::Arc;

fuzz_target!(|data: &[u8]| {
    let Ok(b) = TurbulenceBox::read_npy(data, [10.0, 5.0, 5.0], 1.5) else { return };
    let b = Arc::new(b);
    for interpolation in [BoxInterpolation::Trilinear, BoxInterpolation::Tricubic] {
        let f = BoxField::new(b.clone(), Vec3::new(-100.0, 0.0, -80.0)).with_interpolation(interpolation);
        squall_fuzz::sample_all(&f);
    }
});
