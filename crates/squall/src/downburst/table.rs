//! Look-up tables at constant cost per cell, as Robinson & Reid ran their single- and
//! triple-ring models ("look-up tables of velocities generated offline" so that both cost
//! the same in the simulation).
//!
//! An untilted cell's field (rings plus images) is axisymmetric about its vertical axis, so
//! it is tabulated once on a regular (r, z) grid — r from the axis, z above ground — with
//! the velocity `(u_r, w)` and its exact partial derivatives `∂/∂r`, `∂/∂z` (dual numbers)
//! and cross derivative `∂²/∂r∂z` (central difference of the exact gradient) at every
//! node. Sampling is bicubic Hermite interpolation, C¹ across cells, so the gradient (and
//! the gust rates made from it) is continuous; its cost does not depend on the number of
//! rings. Outside the table's extent the exact field is evaluated (documented: constant
//! cost holds within `r ≤ r_max`, `z ≤ z_max`).
//!
//! When it is built, the table measures its own interpolation error against the exact
//! field at the 3 × 3 interior points of every cell and reports the largest
//! ([`CellTable::error_bound_m_s`]). Smooth cores (Lamb–Oseen, Scully) tabulate to ~1e-3 of
//! the peak speed at a spacing of r_c/3; a Rankine core's velocity has a kink at the core
//! edge, which a C¹ interpolant cannot follow (≈ 3 % of the peak at r_c/10), so Lamb–Oseen
//! is the core to tabulate.

use super::DownburstCell;
use super::ring::cylindrical_to_cartesian;
use crate::autodiff::Dual2;
use crate::error::{Error, Result, require_positive};
use crate::field::{Vec3, WindField, WindSample};

/// A tabulated downburst cell.
#[derive(Debug, Clone)]
pub struct CellTable {
    cell: DownburstCell,
    nr: usize,
    nz: usize,
    dr: f64,
    inv_dr: f64,
    inv_dz: f64,
    /// The strength never changes (skip the profile per sample).
    steady: bool,
    r_max: f64,
    z_max: f64,
    /// Per node: [u, u_s, w, w_s, u_t, u_ts, w_t, w_ts] (u radial, w up; derivatives with
    /// respect to the unit cell coordinates t = r/Δr, s = z/Δz): the values and
    /// s-derivatives first, their t-derivatives after, so the r-Hermite runs on two
    /// 4-vectors.
    nodes: Vec<[f64; 8]>,
    error_bound_m_s: f64,
    peak_speed_m_s: f64,
}

/// Cubic Hermite basis (h00, h10, h01, h11) at t and its derivative, with h01 = 1 − h00
/// and h01' = −h00'.
#[inline(always)]
fn hermite(t: f64) -> ([f64; 4], [f64; 4]) {
    let t2 = t * t;
    let h01 = t2 * (3.0 - 2.0 * t);
    let h11 = t2 * (t - 1.0);
    let d01 = 6.0 * t * (1.0 - t);
    let d11 = t * (3.0 * t - 2.0);
    ([1.0 - h01, t - t2 + h11, h01, h11], [-d01, 1.0 - 4.0 * t + 3.0 * t2, d01, d11])
}

impl CellTable {
    /// Tabulate `cell` (untilted, every ring with a core model) with node spacing
    /// `spacing_m` out to `r_max_m` from the axis and `z_max_m` above ground. Memory:
    /// 64 bytes per node.
    pub fn build(cell: &DownburstCell, spacing_m: f64, r_max_m: f64, z_max_m: f64) -> Result<Self> {
        if cell.is_tilted() {
            return Err(Error::Invalid(
                "a tilted cell is not axisymmetric and cannot be tabulated in (r, z); sample it exactly".into(),
            ));
        }
        if cell.rings().iter().any(|r| r.core == super::CoreModel::None) {
            return Err(Error::Invalid(
                "tabulate only cells whose rings have a core model (the bare filament is singular)".into(),
            ));
        }
        require_positive("spacing_m", spacing_m, "finite and > 0 m")?;
        require_positive("r_max_m", r_max_m, "finite and > 0 m")?;
        require_positive("z_max_m", z_max_m, "finite and > 0 m")?;
        let nr = (r_max_m / spacing_m).ceil() as usize + 1;
        let nz = (z_max_m / spacing_m).ceil() as usize + 1;
        if nr * nz > 20_000_000 {
            return Err(Error::Invalid(format!(
                "a table of {nr} × {nz} nodes is too large (at most 2e7); use a coarser spacing_m"
            )));
        }
        let (dr, dz) = (r_max_m / (nr - 1) as f64, z_max_m / (nz - 1) as f64);
        let grad = |r: f64, z: f64| {
            let (u, w) = cell.cylindrical_unit(Dual2::var0(r), Dual2::var1(z));
            (u, w)
        };
        let mut nodes = Vec::with_capacity(nr * nz);
        let h = 1e-4 * dr.min(dz);
        let mut peak: f64 = 0.0;
        for j in 0..nz {
            for i in 0..nr {
                let (r, z) = (i as f64 * dr, j as f64 * dz);
                let (u, w) = grad(r, z);
                // cross derivative: one-sided differences in z of the exact ∂/∂r, the
                // smaller of the two (minmod) so a node on Rankine's kink at d = r_c, where
                // ∂/∂r jumps, does not get a huge spurious value; one-sided at the ground.
                let (up, wp) = grad(r, z + h);
                let (urz, wrz) = if z < h {
                    ((up.d[0] - u.d[0]) / h, (wp.d[0] - w.d[0]) / h)
                } else {
                    let (um, wm) = grad(r, z - h);
                    let minmod = |a: f64, b: f64| {
                        if a * b <= 0.0 {
                            0.0
                        } else if a.abs() < b.abs() {
                            a
                        } else {
                            b
                        }
                    };
                    (
                        minmod((up.d[0] - u.d[0]) / h, (u.d[0] - um.d[0]) / h),
                        minmod((wp.d[0] - w.d[0]) / h, (w.d[0] - wm.d[0]) / h),
                    )
                };
                peak = peak.max(u.v.hypot(w.v));
                // derivatives stored pre-scaled to the cell's unit coordinates (t = r/Δr,
                // s = z/Δz), so the interpolation needs no Δ factors
                nodes.push([
                    u.v,
                    u.d[1] * dz,
                    w.v,
                    w.d[1] * dz,
                    u.d[0] * dr,
                    urz * dr * dz,
                    w.d[0] * dr,
                    wrz * dr * dz,
                ]);
            }
        }
        let steady = *cell.strength() == super::StrengthProfile::default() && cell.velocity_ned() == Vec3::zeros();
        let mut t = Self {
            cell: cell.clone(),
            nr,
            nz,
            dr,
            inv_dr: 1.0 / dr,
            inv_dz: 1.0 / dz,
            steady,
            r_max: r_max_m,
            z_max: z_max_m,
            nodes,
            error_bound_m_s: 0.0,
            peak_speed_m_s: peak,
        };
        // Self-check at 3 × 3 interior points per cell (unit strength).
        let mut err: f64 = 0.0;
        for j in 0..nz - 1 {
            for i in 0..nr - 1 {
                for a in [0.25, 0.5, 0.75] {
                    for b in [0.25, 0.5, 0.75] {
                        let (r, z) = ((i as f64 + a) * dr, (j as f64 + b) * dz);
                        let (u, w, _) = t.interpolate(r, z);
                        let (ue, we): (f64, f64) = cell.cylindrical_unit(r, z);
                        err = err.max((u - ue).hypot(w - we));
                    }
                }
            }
        }
        t.error_bound_m_s = err;
        Ok(t)
    }

    /// A table with spacing a third of the smallest core radius (a tenth with a Rankine
    /// core, whose velocity has a kink at the core edge), out to 4× the largest ring radius
    /// and 3× the highest ring.
    pub fn build_default(cell: &DownburstCell) -> Result<Self> {
        let rings = cell.rings();
        let per_core = |r: &super::VortexRing| {
            if r.core == super::CoreModel::Rankine { r.core_radius_m / 10.0 } else { r.core_radius_m / 3.0 }
        };
        let spacing = rings.iter().map(per_core).fold(f64::INFINITY, f64::min);
        let rmax = rings.iter().map(|r| r.radius_m).fold(0.0, f64::max);
        let hmax = rings.iter().map(|r| r.height_m).fold(0.0, f64::max);
        Self::build(cell, spacing, 4.0 * rmax, 3.0 * hmax)
    }

    /// The largest interpolation error found at build time, m/s at full strength (the
    /// velocity-vector magnitude of the difference).
    pub fn error_bound_m_s(&self) -> f64 {
        self.error_bound_m_s
    }

    /// The largest tabulated speed, m/s (for relative errors).
    pub fn peak_speed_m_s(&self) -> f64 {
        self.peak_speed_m_s
    }

    /// Nodes in r and z.
    pub fn shape(&self) -> (usize, usize) {
        (self.nr, self.nz)
    }

    /// `(u_r, w_up, [∂u/∂r, ∂u/∂z, ∂w/∂r, ∂w/∂z])` at unit strength inside the table.
    /// Separable evaluation: Hermite along r on the two node rows (value and ∂/∂z of each
    /// component, with their r-derivatives), then Hermite along z.
    #[inline(always)]
    fn interpolate(&self, r: f64, z: f64) -> (f64, f64, [f64; 4]) {
        // callers guarantee 0 ≤ r ≤ r_max, 0 ≤ z ≤ z_max; the last cell takes t = 1 at the edge
        let (fi, fj) = (r * self.inv_dr, z * self.inv_dz);
        let i = (fi as usize).min(self.nr - 2);
        let j = (fj as usize).min(self.nz - 2);
        let (t, s) = (fi - i as f64, fj - j as f64);
        let (ht, dt) = hermite(t);
        let (hs, ds) = hermite(s);
        // per row, along r at t: value-type V = [u, u_s, w, w_s] and t-derivative D
        let wts = [ht[0], ht[1], ht[2], ht[3], dt[0], dt[1], dt[2], dt[3]];
        let row = |k: usize| row_hermite(&self.nodes, k * self.nr + i, &wts);
        let ((v0, d0), (v1, d1r)) = (row(j), row(j + 1));
        let [s0, s1, s2, s3] = hs;
        let [e0, e1, e2, e3] = ds;
        let comb = |q: usize| {
            let v = s0 * v0[q] + s1 * v0[q + 1] + s2 * v1[q] + s3 * v1[q + 1];
            let vt = s0 * d0[q] + s1 * d0[q + 1] + s2 * d1r[q] + s3 * d1r[q + 1];
            let vs = e0 * v0[q] + e1 * v0[q + 1] + e2 * v1[q] + e3 * v1[q + 1];
            (v, vt, vs)
        };
        let (u, ut, us) = comb(0);
        let (w, wt, ws) = comb(2);
        // d/dr = (1/Δr) d/dt, d/dz = (1/Δz) d/ds
        let (ir, iz) = (self.inv_dr, self.inv_dz);
        (u, w, [ut * ir, us * iz, wt * ir, ws * iz])
    }
}

/// Hermite along r between nodes `b` and `b + 1`: value-type `[u, u_z, w, w_z]` with
/// weights `w[0..4]` and their t-derivatives with `w[4..8]`.
#[inline(always)]
fn row_hermite(nodes: &[[f64; 8]], b: usize, w: &[f64; 8]) -> ([f64; 4], [f64; 4]) {
    let pair = &nodes[b..b + 2];
    let (a, c) = (&pair[0], &pair[1]);
    let mut v = [0.0; 4];
    let mut d = [0.0; 4];
    for q in 0..4 {
        v[q] = w[0] * a[q] + w[1] * a[q + 4] + w[2] * c[q] + w[3] * c[q + 4];
        d[q] = w[4] * a[q] + w[5] * a[q + 4] + w[6] * c[q] + w[7] * c[q + 4];
    }
    (v, d)
}

impl WindField for CellTable {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let (s, ds) = if self.steady { (1.0, 0.0) } else { self.cell.strength().at(t) };
        if s == 0.0 && ds == 0.0 {
            return WindSample::ZERO;
        }
        let c = if self.steady { self.cell.centre_at(0.0) } else { self.cell.centre_at(t) };
        let local = Vec3::new(p.x - c[0], p.y - c[1], -p.z);
        let r = (local.x * local.x + local.y * local.y).sqrt();
        if r > self.r_max || local.z > self.z_max || local.z < 0.0 {
            return self.cell.sample(p, t);
        }
        let (u, w, d) = self.interpolate(r, local.z);
        let (v, mut gn) = cylindrical_to_cartesian(local, r, self.dr, [u, w], d);
        // back to NED: M v and M g M with M = diag(1, 1, −1) (sign flips of row and column z)
        let vn = Vec3::new(v.x, v.y, -v.z);
        for k in 0..2 {
            gn[(2, k)] = -gn[(2, k)];
            gn[(k, 2)] = -gn[(k, 2)];
        }
        if self.steady {
            return WindSample { wind_ned_m_s: vn, gradient_ned_per_s: gn, time_rate_ned_m_s2: Vec3::zeros() };
        }
        let vel = self.cell.velocity_ned();
        WindSample { wind_ned_m_s: vn * s, gradient_ned_per_s: gn * s, time_rate_ned_m_s2: vn * ds - gn * vel * s }
    }
}
