//! Unit conversions, used only where imperial source tables are defined and at I/O edges.

/// One international foot in metres.
pub const FOOT_M: f64 = 0.3048;
/// One knot in m/s (1852 m per hour).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;
/// Standard gravity, m/s² (used for the F-factor and load factors).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;
