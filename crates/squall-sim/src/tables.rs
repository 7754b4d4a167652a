//! The Hanke & Nordwall (NASA CR-114494, 1970) flaps 20/25/30 basic coefficient tables and
//! flaps-30 ground-effect increments (docs/aircraft-747.md §1.3), as Fritsch–Carlson
//! monotone cubics in α ([`crate::interp`]), and the ground-effect height factors.

use crate::interp::Pchip;

/// α grid of the Hanke tables, deg.
pub(crate) const ALPHA_DEG: [f64; 14] = [-4.0, -2.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0];
/// Hanke & Nordwall CL vs α (docs/aircraft-747.md §1.3), rows flaps 20, 25, 30.
pub(crate) const CL_TABLE: [[f64; 14]; 3] = [
    [-0.139, 0.114, 0.354, 0.578, 0.805, 1.031, 1.241, 1.455, 1.648, 1.824, 1.958, 2.056, 2.086, 2.062],
    [0.097, 0.338, 0.591, 0.806, 1.010, 1.207, 1.407, 1.623, 1.823, 2.018, 2.161, 2.251, 2.257, 2.184],
    [0.342, 0.618, 0.861, 1.090, 1.299, 1.506, 1.704, 1.922, 2.129, 2.279, 2.377, 2.454, 2.452, 2.350],
];
/// Hanke & Nordwall CD vs α, rows flaps 20, 25, 30.
pub(crate) const CD_TABLE: [[f64; 14]; 3] = [
    [0.093, 0.074, 0.061, 0.058, 0.066, 0.081, 0.103, 0.129, 0.160, 0.196, 0.233, 0.277, 0.325, 0.393],
    [0.087, 0.074, 0.071, 0.075, 0.089, 0.108, 0.133, 0.167, 0.204, 0.250, 0.306, 0.372, 0.441, 0.524],
    [0.128, 0.117, 0.116, 0.128, 0.149, 0.176, 0.211, 0.249, 0.290, 0.335, 0.381, 0.444, 0.529, 0.601],
];
/// Hanke & Nordwall Cm (0.25 c̄) vs α, rows flaps 20, 25, 30.
pub(crate) const CM_TABLE: [[f64; 14]; 3] = [
    [0.167, 0.115, 0.061, 0.006, -0.046, -0.100, -0.155, -0.210, -0.261, -0.308, -0.350, -0.357, -0.303, -0.357],
    [0.124, 0.077, 0.030, -0.016, -0.066, -0.117, -0.171, -0.228, -0.284, -0.333, -0.376, -0.347, -0.307, -0.403],
    [0.090, 0.036, -0.021, -0.076, -0.140, -0.204, -0.273, -0.336, -0.389, -0.429, -0.456, -0.432, -0.359, -0.465],
];
/// Hanke flaps-30 ground-effect increments at α = 0, 4, 8, 12° (§1.3): ΔCL, ΔCD, ΔCm.
const GE_ALPHA_DEG: [f64; 4] = [0.0, 4.0, 8.0, 12.0];
pub(crate) const GE_CL: Pchip<4> = Pchip::new(GE_ALPHA_DEG, [0.20, 0.20, 0.15, 0.04]);
pub(crate) const GE_CD: Pchip<4> = Pchip::new(GE_ALPHA_DEG, [-0.010, -0.014, -0.020, -0.027]);
pub(crate) const GE_CM: Pchip<4> = Pchip::new(GE_ALPHA_DEG, [-0.065, -0.097, -0.103, -0.12]);

/// The basic tables as monotone cubics in α (deg), one `[CL, CD, Cm]` per flap row.
pub(crate) const BASIC: [[Pchip<14>; 3]; 3] = {
    let mut out = [[Pchip::new(ALPHA_DEG, CL_TABLE[0]); 3]; 3];
    let mut r = 0;
    while r < 3 {
        out[r] = [
            Pchip::new(ALPHA_DEG, CL_TABLE[r]),
            Pchip::new(ALPHA_DEG, CD_TABLE[r]),
            Pchip::new(ALPHA_DEG, CM_TABLE[r]),
        ];
        r += 1;
    }
    out
};

/// Ground-effect height factors of Hanke & Nordwall against main-gear height, (K_A, K_B):
/// K_B (lift, moment) 1 on the ground, 0.5 at 34 ft, 0 at 90 ft; K_A (drag) reaches 0 at
/// 82 ft (docs/aircraft-747.md §1.3), piecewise linear between those points (squall's choice).
pub fn ground_effect_factors(gear_height_m: f64) -> (f64, f64) {
    let h = gear_height_m.max(0.0);
    let kb = squall::profile::linear_in_table(&[0.0, 10.36, 27.43], &[1.0, 0.5, 0.0], h);
    let ka = squall::profile::linear_in_table(&[0.0, 9.44, 24.99], &[1.0, 0.5, 0.0], h);
    (ka, kb)
}
