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
use super::ring::{cylindrical_to_cartesian, cylindrical_velocity};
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
    /// The last cell's indices, `(nr − 2, nz − 2)`, as floats (the cell search clamps
    /// before converting).
    last_cell: (f64, f64),
    /// The strength never changes (skip the profile per sample).
    steady: bool,
    r_max: f64,
    z_max: f64,
    /// Per cell (row-major, `j · (nr − 1) + i`): the bicubic Hermite interpolant of the
    /// cell written as a polynomial in the unit cell coordinates t = (r − r_i)/Δr,
    /// s = (z − z_j)/Δz, `c[4 a + b] = [u_ab, w_ab]` the coefficient of tᵃ sᵇ for u (radial)
    /// and w (up). Sampling is then two interleaved Horner schemes (value and both
    /// derivatives) on 256 contiguous bytes: the same four cache lines the four corner
    /// nodes would occupy, half the arithmetic of evaluating the Hermite basis.
    cells: Vec<[[f64; 2]; 16]>,
    error_bound_m_s: f64,
    peak_speed_m_s: f64,
}

/// Monomial coefficients of the cubic Hermite basis on [0, 1]: row α is (h00, h10, h01,
/// h11)[α] = Σᵢ `HERMITE[α][i]` tⁱ (h00 = 1 − 3t² + 2t³, h10 = t − 2t² + t³,
/// h01 = 3t² − 2t³, h11 = t³ − t²).
const HERMITE: [[f64; 4]; 4] =
    [[1.0, 0.0, -3.0, 2.0], [0.0, 1.0, -2.0, 1.0], [0.0, 0.0, 3.0, -2.0], [0.0, 0.0, -1.0, 1.0]];

/// The polynomial coefficients of one cell's bicubic Hermite interpolant, `a = Mᵀ F M` with
/// M = [`HERMITE`] and F the Hermite data of the corner nodes in unit cell coordinates:
/// `F[α][β]`, α over (value at t = 0, ∂/∂t at 0, value at 1, ∂/∂t at 1) and β the same in s.
/// `corner(a, b)` gives `[f, f_t, f_s, f_ts]` at corner (t, s) = (a, b) for one component.
fn cell_coefficients(corner: impl Fn(usize, usize) -> [f64; 4]) -> [f64; 16] {
    let mut f = [[0.0; 4]; 4];
    for (ta, tb) in [(0, 0), (1, 2)] {
        for (sa, sb) in [(0, 0), (1, 2)] {
            let [v, vt, vs, vts] = corner(ta, sa);
            f[tb][sb] = v;
            f[tb + 1][sb] = vt;
            f[tb][sb + 1] = vs;
            f[tb + 1][sb + 1] = vts;
        }
    }
    let mut a = [0.0; 16];
    for i in 0..4 {
        for j in 0..4 {
            let mut sum = 0.0;
            for (al, row) in f.iter().enumerate() {
                for (be, &fab) in row.iter().enumerate() {
                    sum += HERMITE[al][i] * HERMITE[be][j] * fab;
                }
            }
            a[4 * i + j] = sum;
        }
    }
    a
}

impl CellTable {
    /// Tabulate `cell` (untilted, every ring with a core model) with node spacing
    /// `spacing_m` out to `r_max_m` from the axis and `z_max_m` above ground. Memory:
    /// 256 bytes per cell (at most 4e6 cells).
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
        let (nr, nz) = Self::nodes(spacing_m, r_max_m, z_max_m)?;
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
                // Hermite data [f, f_t, f_s, f_ts] in the cell's unit coordinates
                // (t = r/Δr, s = z/Δz), per component
                nodes.push([
                    [u.v, u.d[0] * dr, u.d[1] * dz, urz * dr * dz],
                    [w.v, w.d[0] * dr, w.d[1] * dz, wrz * dr * dz],
                ]);
            }
        }
        let mut cells = Vec::with_capacity((nr - 1) * (nz - 1));
        for j in 0..nz - 1 {
            for i in 0..nr - 1 {
                let per = |q: usize| cell_coefficients(|a, b| nodes[(j + b) * nr + i + a][q]);
                let (cu, cw) = (per(0), per(1));
                cells.push(std::array::from_fn(|k| [cu[k], cw[k]]));
            }
        }
        drop(nodes);
        let steady = *cell.strength() == super::StrengthProfile::default() && cell.velocity_ned() == Vec3::zeros();
        let mut t = Self {
            cell: cell.clone(),
            nr,
            nz,
            dr,
            inv_dr: 1.0 / dr,
            inv_dz: 1.0 / dz,
            last_cell: ((nr - 2) as f64, (nz - 2) as f64),
            steady,
            r_max: r_max_m,
            z_max: z_max_m,
            cells,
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
        let (spacing, r_max, z_max) = Self::default_extent(cell);
        Self::build(cell, spacing, r_max, z_max)
    }

    /// The memory [`CellTable::build_default`] takes for `cell`, bytes (256 per table
    /// cell), without building it; its size errors.
    pub fn default_bytes(cell: &DownburstCell) -> Result<u64> {
        let (spacing, r_max, z_max) = Self::default_extent(cell);
        let (nr, nz) = Self::nodes(spacing, r_max, z_max)?;
        Ok(((nr - 1) * (nz - 1)) as u64 * 256)
    }

    /// Spacing, radial and vertical extent of the default table, m.
    fn default_extent(cell: &DownburstCell) -> (f64, f64, f64) {
        let rings = cell.rings();
        let per_core = |r: &super::VortexRing| {
            if r.core == super::CoreModel::Rankine { r.core_radius_m / 10.0 } else { r.core_radius_m / 3.0 }
        };
        let spacing = rings.iter().map(per_core).fold(f64::INFINITY, f64::min);
        let rmax = rings.iter().map(|r| r.radius_m).fold(0.0, f64::max);
        let hmax = rings.iter().map(|r| r.height_m).fold(0.0, f64::max);
        (spacing, 4.0 * rmax, 3.0 * hmax)
    }

    /// Nodes in r and z for a spacing and extent (m), at most 4e6 cells.
    fn nodes(spacing_m: f64, r_max_m: f64, z_max_m: f64) -> Result<(usize, usize)> {
        require_positive("spacing_m", spacing_m, "finite and > 0 m")?;
        require_positive("r_max_m", r_max_m, "finite and > 0 m")?;
        require_positive("z_max_m", z_max_m, "finite and > 0 m")?;
        let nr = (r_max_m / spacing_m).ceil() as usize + 1;
        let nz = (z_max_m / spacing_m).ceil() as usize + 1;
        if (nr - 1) * (nz - 1) > 4_000_000 {
            return Err(Error::Invalid(format!(
                "a table of {} × {} cells is too large (at most 4e6 cells, 256 bytes each); use a coarser spacing_m",
                nr - 1,
                nz - 1
            )));
        }
        Ok((nr, nz))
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

    /// The cell of unit coordinates `(fi, fj) = (r/Δr, z/Δz)` (both ≥ 0 inside the table),
    /// the last one at the far edges: `min(⌊fi⌋, nr − 2)` and `min(⌊fj⌋, nz − 2)`, clamped
    /// as floats (the same indices for every finite input, two compares instead of a
    /// 64-bit unsigned minimum that baseline x86-64 has no instruction for).
    #[inline(always)]
    fn cell_indices(&self, fi: f64, fj: f64) -> (usize, usize) {
        ((fi.min(self.last_cell.0) as u32) as usize, (fj.min(self.last_cell.1) as u32) as usize)
    }

    /// `(u_r, w_up, [∂u/∂r, ∂u/∂z, ∂w/∂r, ∂w/∂z])` at unit strength inside the table:
    /// Horner in s for each power of t (with the s-derivative), then Horner in t, the two
    /// components side by side.
    #[inline(always)]
    fn interpolate(&self, r: f64, z: f64) -> (f64, f64, [f64; 4]) {
        // callers guarantee 0 ≤ r ≤ r_max, 0 ≤ z ≤ z_max; the last cell takes t = 1 at the edge
        let (fi, fj) = (r * self.inv_dr, z * self.inv_dz);
        let (i, j) = self.cell_indices(fi, fj);
        let (t, s) = (fi - i as f64, fj - j as f64);
        let c = &self.cells[j * (self.nr - 1) + i];
        // b_a(s) = Σ_b c_ab s^b and b_a'(s), for a = 0..3, both components
        let mut b = [[0.0; 2]; 4];
        let mut bs = [[0.0; 2]; 4];
        for a in 0..4 {
            for q in 0..2 {
                let (c0, c1, c2, c3) = (c[4 * a][q], c[4 * a + 1][q], c[4 * a + 2][q], c[4 * a + 3][q]);
                b[a][q] = ((c3 * s + c2) * s + c1) * s + c0;
                bs[a][q] = (3.0 * c3 * s + 2.0 * c2) * s + c1;
            }
        }
        let mut v = [0.0; 2];
        let mut vt = [0.0; 2];
        let mut vs = [0.0; 2];
        for q in 0..2 {
            v[q] = ((b[3][q] * t + b[2][q]) * t + b[1][q]) * t + b[0][q];
            vt[q] = (3.0 * b[3][q] * t + 2.0 * b[2][q]) * t + b[1][q];
            vs[q] = ((bs[3][q] * t + bs[2][q]) * t + bs[1][q]) * t + bs[0][q];
        }
        // d/dr = (1/Δr) d/dt, d/dz = (1/Δz) d/ds
        let (ir, iz) = (self.inv_dr, self.inv_dz);
        (v[0], v[1], [vt[0] * ir, vs[0] * iz, vt[1] * ir, vs[1] * iz])
    }

    /// The value part of [`CellTable::interpolate`] alone, `(u_r, w_up)`: the same
    /// arithmetic, so the same bits, without the derivatives' Horner schemes.
    #[inline(always)]
    fn interpolate_value(&self, r: f64, z: f64) -> (f64, f64) {
        let (fi, fj) = (r * self.inv_dr, z * self.inv_dz);
        let (i, j) = self.cell_indices(fi, fj);
        let (t, s) = (fi - i as f64, fj - j as f64);
        let c = &self.cells[j * (self.nr - 1) + i];
        let mut b = [[0.0; 2]; 4];
        for a in 0..4 {
            for q in 0..2 {
                let (c0, c1, c2, c3) = (c[4 * a][q], c[4 * a + 1][q], c[4 * a + 2][q], c[4 * a + 3][q]);
                b[a][q] = ((c3 * s + c2) * s + c1) * s + c0;
            }
        }
        let v = |q: usize| ((b[3][q] * t + b[2][q]) * t + b[1][q]) * t + b[0][q];
        (v(0), v(1))
    }

    /// Where `p` (F_E, m) lies relative to the cell at time `t`: the strength and its rate,
    /// the offset from the centre with z up, its distance from the axis, and whether the
    /// table covers it. `None` where the strength and its rate are both zero.
    #[inline(always)]
    fn locate(&self, p: Vec3, t: f64) -> Option<((f64, f64), Vec3, f64, bool)> {
        let (s, ds) = if self.steady { (1.0, 0.0) } else { self.cell.strength().at(t) };
        if s == 0.0 && ds == 0.0 {
            return None;
        }
        let c = if self.steady { self.cell.centre_at(0.0) } else { self.cell.centre_at(t) };
        let local = Vec3::new(p.x - c[0], p.y - c[1], -p.z);
        let r = (local.x * local.x + local.y * local.y).sqrt();
        let inside = !(r > self.r_max || local.z > self.z_max || local.z < 0.0);
        Some(((s, ds), local, r, inside))
    }
}

impl WindField for CellTable {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let Some(((s, ds), local, r, inside)) = self.locate(p, t) else {
            return WindSample::ZERO;
        };
        if !inside {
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

    /// The table's value alone: one Horner scheme per power of r instead of three.
    fn wind_ned_m_s(&self, p: Vec3, t: f64) -> Vec3 {
        let Some(((s, _), local, r, inside)) = self.locate(p, t) else {
            return Vec3::zeros();
        };
        if !inside {
            return self.cell.wind_ned_m_s(p, t);
        }
        let (u, w) = self.interpolate_value(r, local.z);
        let v = cylindrical_velocity(local, r, self.dr, [u, w]);
        let vn = Vec3::new(v.x, v.y, -v.z);
        if self.steady { vn } else { vn * s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::downburst::{CoreModel, StrengthProfile, triple_ring};
    use crate::field::tests::assert_same_bits;
    use crate::rng::stream;
    use rand::RngExt;

    /// The value-only path gives the full sample's wind bit for bit: inside the table,
    /// outside it (the exact field), on the axis, before the onset (zero) and during the
    /// rise and decay of a moving cell.
    #[test]
    fn wind_alone_is_the_samples_wind() {
        let rings = triple_ring(800.0, 300.0, 2e4, CoreModel::LambOseen, 80.0).unwrap();
        let steady = DownburstCell::new(rings.clone(), [-2000.0, 100.0]).unwrap();
        let profile = StrengthProfile { onset_s: 5.0, rise_s: 20.0, hold_s: 30.0, decay_s: 20.0 };
        let moving = DownburstCell::new(rings, [-2000.0, 100.0])
            .unwrap()
            .with_strength(profile)
            .unwrap()
            .moving([4.0, -2.0], 0.0)
            .unwrap();
        let mut rng = stream(7, "table-wind-test");
        for cell in [steady, moving] {
            let table = CellTable::build(&cell, 40.0, 3200.0, 900.0).unwrap();
            let check = |p: Vec3, t: f64| assert_same_bits(table.wind_ned_m_s(p, t), table.sample(p, t).wind_ned_m_s);
            check(Vec3::new(-2000.0, 100.0, -150.0), 30.0);
            for _ in 0..2000 {
                let p = Vec3::new(
                    rng.random_range(-6000.0..2000.0),
                    rng.random_range(-3000.0..3000.0),
                    rng.random_range(-1200.0..10.0),
                );
                check(p, rng.random_range(0.0..100.0));
            }
        }
    }
}
