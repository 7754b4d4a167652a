//! Playback of gridded (measured) winds: a vertical section along a path — distance and
//! height → along-track and vertical wind, like the JAWS corridors AB and CD of 5 Aug 1982
//! that Robinson & Reid flew (triple-Doppler analyses at 150 m resolution, Frost et al.,
//! DOT/FAA PM-85-18) — and a full 3-D grid.
//!
//! **The JAWS tables themselves are not public** (docs/models.md §3.4: no numeric copy in
//! any source available to us), so squall ships none; the readers are tested on fields the
//! library writes itself from its ring models (round trip).
//!
//! ## File formats
//! *Vertical section*, CSV with the header `s_m,height_m,w_along_m_s,w_up_m_s`: one row per
//! node, any order; `s_m` is the distance along the section (m), `height_m` above ground
//! (m), `w_along_m_s` the horizontal wind along the direction of increasing s, `w_up_m_s`
//! the vertical wind, positive **up**. NetCDF-3 (classic): dimensions `s`, `height`,
//! coordinate variables `s(s)`, `height(height)` and `w_along(height, s)`,
//! `w_up(height, s)`, f64, SI.
//! *3-D grid*, CSV with the header `x_m,y_m,height_m,wx_m_s,wy_m_s,wz_m_s` (F_E north, east,
//! height above ground; wind NED, so `wz_m_s` is positive **down**); NetCDF-3: dimensions
//! `x`, `y`, `height`, variables `x`, `y`, `height`, `wx(height, y, x)`, `wy`, `wz`.
//!
//! Axes must be strictly increasing with at least two nodes, every node present exactly
//! once and every value finite; errors name the file and the row. Interpolation is
//! bilinear / trilinear with the gradient of the interpolant (piecewise constant within a
//! cell); outside the grid the nearest edge value is held (zero gradient across the edge).

use crate::error::{Error, Result};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use std::collections::HashMap;
use std::path::Path;

/// A strictly increasing axis with lookup.
#[derive(Debug, Clone, PartialEq)]
struct Axis(Vec<f64>);

impl Axis {
    fn new(name: &str, v: Vec<f64>) -> Result<Self> {
        if v.len() < 2 {
            return Err(Error::Invalid(format!("axis {name} needs at least 2 nodes, got {}", v.len())));
        }
        for w in v.windows(2) {
            if !(w[1] > w[0]) {
                return Err(Error::Invalid(format!(
                    "axis {name} must be strictly increasing ({} then {})",
                    w[0], w[1]
                )));
            }
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(Error::Invalid(format!("axis {name} has a non-finite node")));
        }
        Ok(Self(v))
    }
    /// (cell index, fraction in [0, 1], 1/width, inside?) with clamping outside.
    #[inline]
    fn locate(&self, x: f64) -> (usize, f64, f64, bool) {
        let v = &self.0;
        let n = v.len();
        if !(x > v[0]) {
            return (0, 0.0, 1.0 / (v[1] - v[0]), x == v[0]);
        }
        if x >= v[n - 1] {
            return (n - 2, 1.0, 1.0 / (v[n - 1] - v[n - 2]), x == v[n - 1]);
        }
        let i = v.partition_point(|a| *a <= x) - 1;
        let w = v[i + 1] - v[i];
        (i, (x - v[i]) / w, 1.0 / w, true)
    }
}

/// A vertical section of along-track and vertical wind, placed in F_E along a straight
/// track from `origin_ned_m` in direction `track_rad` (clockwise from north).
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalSection {
    s: Axis,
    h: Axis,
    /// [j * ns + i] for height j, distance i.
    w_along: Vec<f64>,
    w_up: Vec<f64>,
    origin_ned_m: [f64; 2],
    track_rad: f64,
}

/// A 3-D grid of wind (NED) over north, east and height above ground.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid3d {
    x: Axis,
    y: Axis,
    h: Axis,
    /// [(k * ny + j) * nx + i]
    w: Vec<[f64; 3]>,
}

fn check_values(name: &str, v: &[f64]) -> Result<()> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(Error::Invalid(format!("{name}: value {i} is not finite")));
    }
    Ok(())
}

impl VerticalSection {
    /// From axes and values (`[j * ns + i]`, j over heights), placed along a track.
    pub fn new(
        s_m: Vec<f64>,
        height_m: Vec<f64>,
        w_along_m_s: Vec<f64>,
        w_up_m_s: Vec<f64>,
        origin_ned_m: [f64; 2],
        track_rad: f64,
    ) -> Result<Self> {
        let s = Axis::new("s_m", s_m)?;
        let h = Axis::new("height_m", height_m)?;
        let n = s.0.len() * h.0.len();
        if w_along_m_s.len() != n || w_up_m_s.len() != n {
            return Err(Error::Invalid(format!(
                "a {}×{} section needs {n} values per component",
                s.0.len(),
                h.0.len()
            )));
        }
        check_values("w_along_m_s", &w_along_m_s)?;
        check_values("w_up_m_s", &w_up_m_s)?;
        crate::error::require_within("track_rad", track_rad, -1e3, 1e3, "finite (rad)")?;
        Ok(Self { s, h, w_along: w_along_m_s, w_up: w_up_m_s, origin_ned_m, track_rad })
    }

    /// Sample `field` on a section grid (at t = 0) along the track.
    pub fn from_field(
        field: &dyn WindField,
        s_m: Vec<f64>,
        height_m: Vec<f64>,
        origin_ned_m: [f64; 2],
        track_rad: f64,
    ) -> Result<Self> {
        let (sn, cs) = track_rad.sin_cos();
        let t = Vec3::new(cs, sn, 0.0);
        let mut wa = Vec::with_capacity(s_m.len() * height_m.len());
        let mut wu = Vec::with_capacity(wa.capacity());
        for h in &height_m {
            for s in &s_m {
                let p = Vec3::new(origin_ned_m[0] + s * cs, origin_ned_m[1] + s * sn, -h);
                let w = field.sample(p, 0.0).wind_ned_m_s;
                wa.push(w.dot(&t));
                wu.push(-w.z);
            }
        }
        Self::new(s_m, height_m, wa, wu, origin_ned_m, track_rad)
    }

    /// Read the CSV format (module docs), placing it along a track.
    pub fn read_csv(path: &Path, origin_ned_m: [f64; 2], track_rad: f64) -> Result<Self> {
        let rows = read_numeric_csv(path, &["s_m", "height_m", "w_along_m_s", "w_up_m_s"])?;
        let (axes, values) = grid_from_rows(path, &rows, 2)?;
        let [s, h] = [axes[0].clone(), axes[1].clone()];
        Self::new(s, h, values[0].clone(), values[1].clone(), origin_ned_m, track_rad).map_err(|e| at(path, e))
    }

    /// Write the CSV format.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut w = csv::Writer::from_path(path).map_err(|e| io(path, e))?;
        w.write_record(["s_m", "height_m", "w_along_m_s", "w_up_m_s"]).map_err(|e| io(path, e))?;
        let ns = self.s.0.len();
        for (j, h) in self.h.0.iter().enumerate() {
            for (i, s) in self.s.0.iter().enumerate() {
                let k = j * ns + i;
                w.write_record([s.to_string(), h.to_string(), self.w_along[k].to_string(), self.w_up[k].to_string()])
                    .map_err(|e| io(path, e))?;
            }
        }
        w.flush().map_err(|e| Error::Invalid(format!("{}: {e}", path.display())))
    }

    /// Read the NetCDF-3 format (module docs), placing it along a track.
    #[cfg(feature = "netcdf")]
    pub fn read_netcdf(path: &Path, origin_ned_m: [f64; 2], track_rad: f64) -> Result<Self> {
        let mut r = open_netcdf(path)?;
        let mut get = |name: &str| netcdf_f64(&mut r, path, name);
        let (s, h, wa, wu) = (get("s")?, get("height")?, get("w_along")?, get("w_up")?);
        Self::new(s, h, wa, wu, origin_ned_m, track_rad).map_err(|e| at(path, e))
    }
    /// Read the NetCDF-3 format (module docs), placing it along a track.
    #[cfg(not(feature = "netcdf"))]
    pub fn read_netcdf(path: &Path, _origin_ned_m: [f64; 2], _track_rad: f64) -> Result<Self> {
        Err(no_netcdf(path))
    }

    /// Write the NetCDF-3 format.
    #[cfg(feature = "netcdf")]
    pub fn write_netcdf(&self, path: &Path) -> Result<()> {
        let (ns, nh) = (self.s.0.len(), self.h.0.len());
        let nc = |e| Error::Invalid(format!("{}: {e:?}", path.display()));
        let mut ds = netcdf3::DataSet::new();
        ds.add_fixed_dim("s", ns).map_err(|e| nc(format!("{e:?}")))?;
        ds.add_fixed_dim("height", nh).map_err(|e| nc(format!("{e:?}")))?;
        for (v, dims) in [
            ("s", vec!["s"]),
            ("height", vec!["height"]),
            ("w_along", vec!["height", "s"]),
            ("w_up", vec!["height", "s"]),
        ] {
            ds.add_var_f64(v, &dims).map_err(|e| nc(format!("{e:?}")))?;
        }
        let mut w = netcdf3::FileWriter::open(path).map_err(|e| nc(format!("{e:?}")))?;
        w.set_def(&ds, netcdf3::Version::Classic, 0).map_err(|e| nc(format!("{e:?}")))?;
        for (v, d) in [("s", &self.s.0), ("height", &self.h.0), ("w_along", &self.w_along), ("w_up", &self.w_up)] {
            w.write_var_f64(v, d).map_err(|e| nc(format!("{e:?}")))?;
        }
        w.close().map_err(|e| nc(format!("{e:?}")))
    }
    /// Write the NetCDF-3 format.
    #[cfg(not(feature = "netcdf"))]
    pub fn write_netcdf(&self, path: &Path) -> Result<()> {
        Err(no_netcdf(path))
    }

    /// Bilinear value and partials (∂/∂s, ∂/∂h) of both components.
    #[inline]
    fn interp(&self, s: f64, h: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let (i, a, inv_ds, in_s) = self.s.locate(s);
        let (j, b, inv_dh, in_h) = self.h.locate(h);
        let ns = self.s.0.len();
        let k00 = j * ns + i;
        let (k10, k01, k11) = (k00 + 1, k00 + ns, k00 + ns + 1);
        let mut v = [0.0; 2];
        let mut d = [[0.0; 2]; 2];
        for (c, f) in [&self.w_along, &self.w_up].into_iter().enumerate() {
            let (f00, f10, f01, f11) = (f[k00], f[k10], f[k01], f[k11]);
            v[c] = f00 * (1.0 - a) * (1.0 - b) + f10 * a * (1.0 - b) + f01 * (1.0 - a) * b + f11 * a * b;
            d[c][0] = if in_s { ((f10 - f00) * (1.0 - b) + (f11 - f01) * b) * inv_ds } else { 0.0 };
            d[c][1] = if in_h { ((f01 - f00) * (1.0 - a) + (f11 - f10) * a) * inv_dh } else { 0.0 };
        }
        (v, d)
    }
}

impl WindField for VerticalSection {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        let (sn, cs) = self.track_rad.sin_cos();
        let t = Vec3::new(cs, sn, 0.0);
        let s = (p.x - self.origin_ned_m[0]) * cs + (p.y - self.origin_ned_m[1]) * sn;
        let h = -p.z;
        let (v, d) = self.interp(s, h);
        // W = w_along t − w_up ẑ (NED); ∂s/∂x = t, ∂h/∂x = −ẑ
        let down = Vec3::new(0.0, 0.0, 1.0);
        let w = t * v[0] - down * v[1];
        let ds = t; // gradient of s
        let dh = -down; // gradient of h
        let g = t * (ds * d[0][0] + dh * d[0][1]).transpose() - down * (ds * d[1][0] + dh * d[1][1]).transpose();
        WindSample { wind_ned_m_s: w, gradient_ned_per_s: g, time_rate_ned_m_s2: Vec3::zeros() }
    }
}

impl Grid3d {
    /// From axes and NED wind values `[(k * ny + j) * nx + i]`.
    pub fn new(x_m: Vec<f64>, y_m: Vec<f64>, height_m: Vec<f64>, wind_ned_m_s: Vec<[f64; 3]>) -> Result<Self> {
        let x = Axis::new("x_m", x_m)?;
        let y = Axis::new("y_m", y_m)?;
        let h = Axis::new("height_m", height_m)?;
        let n = x.0.len() * y.0.len() * h.0.len();
        if wind_ned_m_s.len() != n {
            return Err(Error::Invalid(format!(
                "a {}×{}×{} grid needs {n} wind vectors, got {}",
                x.0.len(),
                y.0.len(),
                h.0.len(),
                wind_ned_m_s.len()
            )));
        }
        if let Some(i) = wind_ned_m_s.iter().position(|w| w.iter().any(|c| !c.is_finite())) {
            return Err(Error::Invalid(format!("wind vector {i} is not finite")));
        }
        Ok(Self { x, y, h, w: wind_ned_m_s })
    }

    /// Sample `field` on a grid at t = 0.
    pub fn from_field(field: &dyn WindField, x_m: Vec<f64>, y_m: Vec<f64>, height_m: Vec<f64>) -> Result<Self> {
        let mut w = Vec::with_capacity(x_m.len() * y_m.len() * height_m.len());
        for h in &height_m {
            for y in &y_m {
                for x in &x_m {
                    w.push(field.sample(Vec3::new(*x, *y, -h), 0.0).wind_ned_m_s.into());
                }
            }
        }
        Self::new(x_m, y_m, height_m, w)
    }

    /// Read the CSV format (module docs).
    pub fn read_csv(path: &Path) -> Result<Self> {
        let rows = read_numeric_csv(path, &["x_m", "y_m", "height_m", "wx_m_s", "wy_m_s", "wz_m_s"])?;
        let (axes, values) = grid_from_rows(path, &rows, 3)?;
        let w = (0..values[0].len()).map(|k| [values[0][k], values[1][k], values[2][k]]).collect();
        Self::new(axes[0].clone(), axes[1].clone(), axes[2].clone(), w).map_err(|e| at(path, e))
    }

    /// Write the CSV format.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut w = csv::Writer::from_path(path).map_err(|e| io(path, e))?;
        w.write_record(["x_m", "y_m", "height_m", "wx_m_s", "wy_m_s", "wz_m_s"]).map_err(|e| io(path, e))?;
        let (nx, ny) = (self.x.0.len(), self.y.0.len());
        for (k, h) in self.h.0.iter().enumerate() {
            for (j, y) in self.y.0.iter().enumerate() {
                for (i, x) in self.x.0.iter().enumerate() {
                    let v = self.w[(k * ny + j) * nx + i];
                    w.write_record([
                        x.to_string(),
                        y.to_string(),
                        h.to_string(),
                        v[0].to_string(),
                        v[1].to_string(),
                        v[2].to_string(),
                    ])
                    .map_err(|e| io(path, e))?;
                }
            }
        }
        w.flush().map_err(|e| Error::Invalid(format!("{}: {e}", path.display())))
    }

    /// Read the NetCDF-3 format (module docs).
    #[cfg(feature = "netcdf")]
    pub fn read_netcdf(path: &Path) -> Result<Self> {
        let mut r = open_netcdf(path)?;
        let mut get = |name: &str| netcdf_f64(&mut r, path, name);
        let (x, y, h) = (get("x")?, get("y")?, get("height")?);
        let (wx, wy, wz) = (get("wx")?, get("wy")?, get("wz")?);
        if wx.len() != wy.len() || wx.len() != wz.len() {
            return Err(Error::Invalid(format!("{}: wx, wy and wz differ in length", path.display())));
        }
        let w = (0..wx.len()).map(|k| [wx[k], wy[k], wz[k]]).collect();
        Self::new(x, y, h, w).map_err(|e| at(path, e))
    }
    /// Read the NetCDF-3 format (module docs).
    #[cfg(not(feature = "netcdf"))]
    pub fn read_netcdf(path: &Path) -> Result<Self> {
        Err(no_netcdf(path))
    }

    /// Write the NetCDF-3 format.
    #[cfg(feature = "netcdf")]
    pub fn write_netcdf(&self, path: &Path) -> Result<()> {
        let nc = |e: String| Error::Invalid(format!("{}: {e}", path.display()));
        let mut ds = netcdf3::DataSet::new();
        for (d, n) in [("x", self.x.0.len()), ("y", self.y.0.len()), ("height", self.h.0.len())] {
            ds.add_fixed_dim(d, n).map_err(|e| nc(format!("{e:?}")))?;
        }
        for (v, dims) in [
            ("x", vec!["x"]),
            ("y", vec!["y"]),
            ("height", vec!["height"]),
            ("wx", vec!["height", "y", "x"]),
            ("wy", vec!["height", "y", "x"]),
            ("wz", vec!["height", "y", "x"]),
        ] {
            ds.add_var_f64(v, &dims).map_err(|e| nc(format!("{e:?}")))?;
        }
        let comp = |c: usize| self.w.iter().map(|v| v[c]).collect::<Vec<f64>>();
        let (wx, wy, wz) = (comp(0), comp(1), comp(2));
        let mut w = netcdf3::FileWriter::open(path).map_err(|e| nc(format!("{e:?}")))?;
        w.set_def(&ds, netcdf3::Version::Classic, 0).map_err(|e| nc(format!("{e:?}")))?;
        for (v, d) in [("x", &self.x.0), ("y", &self.y.0), ("height", &self.h.0), ("wx", &wx), ("wy", &wy), ("wz", &wz)]
        {
            w.write_var_f64(v, d).map_err(|e| nc(format!("{e:?}")))?;
        }
        w.close().map_err(|e| nc(format!("{e:?}")))
    }
    /// Write the NetCDF-3 format.
    #[cfg(not(feature = "netcdf"))]
    pub fn write_netcdf(&self, path: &Path) -> Result<()> {
        Err(no_netcdf(path))
    }
}

impl WindField for Grid3d {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        let (i, a, ix, inx) = self.x.locate(p.x);
        let (j, b, iy, iny) = self.y.locate(p.y);
        let (k, c, ih, inh) = self.h.locate(-p.z);
        let (nx, ny) = (self.x.0.len(), self.y.0.len());
        let idx = |di: usize, dj: usize, dk: usize| (k + dk) * ny * nx + (j + dj) * nx + i + di;
        let mut w = Vec3::zeros();
        let mut g = Mat3::zeros();
        for dk in 0..2 {
            for dj in 0..2 {
                for di in 0..2 {
                    let v = Vec3::from(self.w[idx(di, dj, dk)]);
                    let (wa, wb, wc) = (
                        if di == 1 { a } else { 1.0 - a },
                        if dj == 1 { b } else { 1.0 - b },
                        if dk == 1 { c } else { 1.0 - c },
                    );
                    let (sa, sb, sc) = (
                        if di == 1 { 1.0 } else { -1.0 },
                        if dj == 1 { 1.0 } else { -1.0 },
                        if dk == 1 { 1.0 } else { -1.0 },
                    );
                    w += v * (wa * wb * wc);
                    let dx = if inx { sa * ix * wb * wc } else { 0.0 };
                    let dy = if iny { sb * iy * wa * wc } else { 0.0 };
                    // height increases upward: ∂/∂z_NED = −∂/∂h
                    let dz = if inh { -sc * ih * wa * wb } else { 0.0 };
                    g += v * Vec3::new(dx, dy, dz).transpose();
                }
            }
        }
        WindSample { wind_ned_m_s: w, gradient_ned_per_s: g, time_rate_ned_m_s2: Vec3::zeros() }
    }
}

/// The error of a NetCDF call in a build without the `netcdf` feature.
#[cfg(not(feature = "netcdf"))]
fn no_netcdf(path: &Path) -> Error {
    Error::Invalid(format!(
        "{}: this build of squall reads and writes no NetCDF (cargo feature `netcdf`, on by default)",
        path.display()
    ))
}

#[cfg(feature = "netcdf")]
fn open_netcdf(path: &Path) -> Result<netcdf3::FileReader> {
    check_netcdf_header(path)?;
    netcdf3::FileReader::open(path).map_err(|e| Error::Invalid(format!("cannot read {}: {e:?}", path.display())))
}

#[cfg(feature = "netcdf")]
/// Walk a NetCDF-3 (classic or 64-bit offset) header without allocating, and refuse it
/// where a count or a length runs past the end of the file: the `netcdf3` parser reserves
/// each list's capacity from the header's count before reading the list (a corrupted count
/// asked for gigabytes).
fn check_netcdf_header(path: &Path) -> Result<()> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| Error::read(path, e))?;
    // The header comes first; squall reads no header longer than 64 MiB.
    let mut bytes = Vec::new();
    file.take(1 << 26).read_to_end(&mut bytes).map_err(|e| Error::read(path, e))?;
    walk_netcdf_header(&mut Cursor { b: &bytes, at: 0 }).ok_or_else(|| {
        Error::Invalid(format!(
            "{}: not a NetCDF-3 file, or a corrupted header (a count or length runs past the file's {} bytes)",
            path.display(),
            bytes.len()
        ))
    })
}

#[cfg(feature = "netcdf")]
struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
}

#[cfg(feature = "netcdf")]
impl Cursor<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.b.len())?;
        let s = &self.b[self.at..end];
        self.at = end;
        Some(s)
    }

    fn u32(&mut self) -> Option<usize> {
        self.take(4).map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]) as usize)
    }

    /// A 4-byte-padded block of `n` items of `size` bytes.
    fn padded(&mut self, n: usize, size: usize) -> Option<()> {
        let len = n.checked_mul(size)?.checked_add(3)? & !3;
        self.take(len).map(|_| ())
    }

    /// A list (`tag`, count, elements), `ABSENT` being two zero words; every element is at
    /// least 4 bytes, so a count beyond a quarter of the bytes left is refused up front.
    fn list(&mut self, mut element: impl FnMut(&mut Self) -> Option<()>) -> Option<()> {
        let (tag, n) = (self.u32()?, self.u32()?);
        if tag == 0 && n == 0 {
            return Some(());
        }
        if n > (self.b.len() - self.at) / 4 {
            return None;
        }
        (0..n).try_for_each(|_| element(self))
    }

    fn name(&mut self) -> Option<()> {
        let n = self.u32()?;
        self.padded(n, 1)
    }

    fn attribute(&mut self) -> Option<()> {
        self.name()?;
        let size = match self.u32()? {
            1 | 2 => 1,
            3 => 2,
            4 | 5 => 4,
            6 => 8,
            _ => return None,
        };
        let n = self.u32()?;
        self.padded(n, size)
    }
}

#[cfg(feature = "netcdf")]
fn walk_netcdf_header(c: &mut Cursor) -> Option<()> {
    let magic = c.take(4)?;
    if &magic[..3] != b"CDF" || !(magic[3] == 1 || magic[3] == 2) {
        return None;
    }
    let offset_bytes = if magic[3] == 2 { 8 } else { 4 };
    c.u32()?; // number of records
    c.list(|c| c.name().and_then(|_| c.u32()).map(|_| ()))?; // dimensions
    c.list(Cursor::attribute)?; // global attributes
    c.list(|c| {
        c.name()?;
        let dims = c.u32()?;
        c.padded(dims, 4)?;
        c.list(Cursor::attribute)?;
        c.u32()?; // type
        c.u32()?; // size
        c.take(offset_bytes).map(|_| ())
    }) // variables
}

#[cfg(feature = "netcdf")]
fn netcdf_f64(r: &mut netcdf3::FileReader, path: &Path, name: &str) -> Result<Vec<f64>> {
    // The header's dimensions set the size of the array read: check it against the data
    // the file actually holds before anything is allocated (a corrupted header can ask
    // for far more).
    let var = r
        .data_set()
        .get_var(name)
        .ok_or_else(|| Error::Invalid(format!("{}: variable {name} is not defined", path.display())))?;
    if var.data_type() != netcdf3::DataType::F64 {
        return Err(Error::Invalid(format!("{}: variable {name} must be f64", path.display())));
    }
    let bytes = var.get_dims().iter().try_fold(8u64, |n, d| n.checked_mul(d.size() as u64));
    let file_bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    if bytes.is_none_or(|b| b > file_bytes) {
        let shape: Vec<String> = var.get_dims().iter().map(|d| d.size().to_string()).collect();
        return Err(Error::Invalid(format!(
            "{}: variable {name} ({}) needs {} bytes, more than the file's {file_bytes} bytes: a corrupted header",
            path.display(),
            shape.join(" × "),
            bytes.map_or("over 2^64".to_string(), |b| b.to_string())
        )));
    }
    r.read_var(name)
        .map_err(|e| Error::Invalid(format!("{}: variable {name}: {e:?}", path.display())))?
        .get_f64_into()
        .map_err(|_| Error::Invalid(format!("{}: variable {name} must be f64", path.display())))
}

fn io(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("cannot write {}: {e}", path.display()))
}

fn at(path: &Path, e: Error) -> Error {
    Error::Invalid(format!("{}: {e}", path.display()))
}

/// Rows `(line number, values)` of a numeric CSV whose header is exactly `columns`;
/// `#` starts a comment line. Errors name the file, the row and the column: a wrong header,
/// a ragged row, a value that is not a finite number.
pub fn read_numeric_csv(path: &Path, columns: &[&str]) -> Result<Vec<(usize, Vec<f64>)>> {
    let shown = path.display();
    let mut r =
        csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(crate::limits::open_text(path)?);
    let headers: Vec<String> = r.headers().map_err(|e| csv_error(path, e))?.iter().map(str::to_string).collect();
    if headers != columns {
        return Err(Error::Invalid(format!(
            "{shown}: the header must be {} (found {})",
            columns.join(","),
            headers.join(",")
        )));
    }
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| match e.kind() {
            csv::ErrorKind::UnequalLengths { pos, expected_len, len } => Error::Parse {
                origin: shown.to_string(),
                line: pos.as_ref().map(|p| p.line() as usize),
                message: format!("has {len} fields, expected {expected_len} (ragged row)"),
            },
            _ => csv_error(path, e),
        })?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        let mut v = Vec::with_capacity(columns.len());
        for (c, field) in rec.iter().enumerate() {
            let x: f64 = field.parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| Error::Parse {
                origin: shown.to_string(),
                line: Some(line),
                message: format!("{} = {field:?} is not a finite number", columns[c]),
            })?;
            v.push(x);
        }
        rows.push((line, v));
    }
    Ok(rows)
}

/// A CSV error naming the file (an I/O error, such as an overlong line, says it itself).
fn csv_error(path: &Path, e: csv::Error) -> Error {
    match e.kind() {
        csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::InvalidData => Error::Invalid(io.to_string()),
        csv::ErrorKind::Io(io) => Error::read(path, std::io::Error::new(io.kind(), io.to_string())),
        _ => Error::Invalid(format!("{}: {e}", path.display())),
    }
}

/// Build sorted axes (the first `dims` columns) and complete value arrays (the remaining
/// columns) from rows; errors on repeated or missing nodes.
/// Axes and value columns of a grid read from rows.
type AxesAndValues = (Vec<Vec<f64>>, Vec<Vec<f64>>);

fn grid_from_rows(path: &Path, rows: &[(usize, Vec<f64>)], dims: usize) -> Result<AxesAndValues> {
    let shown = path.display();
    if rows.is_empty() {
        return Err(Error::Invalid(format!("{shown}: no data rows after the header")));
    }
    let mut axes: Vec<Vec<f64>> = (0..dims)
        .map(|d| {
            let mut a: Vec<f64> = rows.iter().map(|r| r.1[d]).collect();
            a.sort_by(f64::total_cmp);
            a.dedup();
            a
        })
        .collect();
    // Every node once: a complete grid has exactly as many rows as nodes, so a grid with
    // more nodes than rows is incomplete whatever the rows hold (checked before the
    // values are allocated: a few sparse rows can span an enormous grid).
    let shape = || axes.iter().map(|a| a.len().to_string()).collect::<Vec<_>>().join(" × ");
    let n = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len())).filter(|n| *n <= rows.len());
    let Some(n) = n else {
        let nodes: f64 = axes.iter().map(|a| a.len() as f64).product();
        return Err(Error::Invalid(format!(
            "{shown}: the grid is incomplete: {} rows for {nodes} nodes ({})",
            rows.len(),
            shape()
        )));
    };
    let ncomp = rows[0].1.len() - dims;
    let mut values = vec![vec![f64::NAN; n]; ncomp];
    let mut seen: HashMap<usize, usize> = HashMap::with_capacity(rows.len());
    for (line, r) in rows {
        let mut k = 0;
        for d in (0..dims).rev() {
            let i = axes[d].partition_point(|a| *a < r[d]);
            k = k * axes[d].len() + i;
        }
        if let Some(first) = seen.insert(k, *line) {
            return Err(Error::Parse {
                origin: shown.to_string(),
                line: Some(*line),
                message: format!("repeats the node of line {first}"),
            });
        }
        for c in 0..ncomp {
            values[c][k] = r[dims + c];
        }
    }
    if seen.len() != n {
        return Err(Error::Invalid(format!(
            "{shown}: the grid is incomplete: {} of {n} nodes ({}) are present",
            seen.len(),
            shape()
        )));
    }
    for a in axes.iter_mut() {
        a.shrink_to_fit();
    }
    Ok((axes, values))
}
