//! An independent check of the ring closed form: Biot–Savart's law integrated directly
//! around the ring filament and its ground image.

use squall::downburst::DownburstCell;
use squall::field::{Vec3, WindField};

/// Velocity (NED) induced at `p` by a horizontal ring filament of radius `r` at height `h`
/// above the cell's origin and circulation `g`, by Biot–Savart's law
/// `u = (Γ/4π) ∮ dl × (p − y)/|p − y|³` with the trapezoid rule on `n` points. The filament
/// runs so that a positive Γ blows down through the ring (the downburst convention).
fn biot_savart_ring(p: Vec3, r: f64, h: f64, g: f64, n: usize) -> Vec3 {
    let mut u = Vec3::zeros();
    let dphi = std::f64::consts::TAU / n as f64;
    for i in 0..n {
        let phi = i as f64 * dphi;
        let (s, c) = phi.sin_cos();
        let y = Vec3::new(r * c, r * s, -h);
        // clockwise seen from above (x north, y east, z down: +φ turns north to east)
        let dl = Vec3::new(-r * s, r * c, 0.0) * dphi;
        let d = p - y;
        u += dl.cross(&d) / d.norm().powi(3);
    }
    u * (g / (4.0 * std::f64::consts::PI))
}

/// Largest |closed form − Biot–Savart| of a single uncored ring with its image (the mirror
/// ring at −h with the opposite circulation), over 400 pseudo-random points at least 50 m
/// from either filament, and the peak speed among them.
pub(super) fn biot_savart_worst(cell: &DownburstCell, r: f64, h: f64, g: f64) -> (f64, f64) {
    let mut s = 0xb105_u64;
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    let mut n = 0;
    while n < 400 {
        let mut u = || (squall::rng::splitmix64(&mut s) >> 11) as f64 / (1u64 << 53) as f64;
        let p = Vec3::new(u() * 6000.0 - 3000.0, u() * 6000.0 - 3000.0, -u() * 2000.0);
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let dist = |zr: f64| ((rho - r).powi(2) + (p.z - zr).powi(2)).sqrt();
        if dist(-h) < 50.0 || dist(h) < 50.0 {
            continue;
        }
        let exact = biot_savart_ring(p, r, h, g, 8192) + biot_savart_ring(p, r, -h, -g, 8192);
        let w = cell.sample(p, 0.0).wind_ned_m_s;
        worst = worst.max((w - exact).norm());
        peak = peak.max(exact.norm());
        n += 1;
    }
    (worst, peak)
}
