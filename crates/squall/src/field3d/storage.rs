//! The synthesised box in memory, its spectra along x, and its files (.npy, HAWC2).

#[allow(unused_imports)]
use super::*;

/// A realised periodic box: three f32 components on the grid, `data[c][i1][i2][i3]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceBox {
    /// Points per axis.
    pub n: [usize; 3],
    /// Spacings, m.
    pub spacing_m: [f64; 3],
    /// σ of the spectrum it was drawn from, m/s.
    pub sigma_m_s: f64,
    pub(super) data: Vec<f32>,
}

impl TurbulenceBox {
    /// Component `c` (0 u, 1 v, 2 w) at grid point (i1, i2, i3), m/s.
    #[inline]
    pub fn get(&self, c: usize, i1: usize, i2: usize, i3: usize) -> f32 {
        let [_, n2, n3] = self.n;
        self.data[((c * self.n[0] + i1) * n2 + i2) * n3 + i3]
    }

    /// All of component `c`, x slowest: `[i1][i2][i3]`.
    pub fn component(&self, c: usize) -> &[f32] {
        let n = self.n[0] * self.n[1] * self.n[2];
        &self.data[c * n..(c + 1) * n]
    }

    /// All three components, `[c][i1][i2][i3]` (the `(3, N1, N2, N3)` C-order layout of
    /// [`TurbulenceBox::write_npy`]), m/s.
    pub fn into_data(self) -> Vec<f32> {
        self.data
    }

    /// The **two-sided** 1-D spectra along x per cycle/m, averaged over every
    /// (y, z) line: `S_c(k1_m) = ⟨|Σ_i u_c(i) e^{−2πi m i/N1}|²⟩ Δ1/N1` for `m = 0..=N1/2`.
    /// Returns `(k1 in cycles/m, [S_u, S_v, S_w])`; compare with F11 and F22 of
    /// [`crate::spectra`] (docs/models.md §2.1).
    pub fn spectra_along_x(&self) -> (Vec<f64>, [Vec<f64>; 3]) {
        let [n1, n2, n3] = self.n;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n1);
        let mut out: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n1 / 2 + 1]);
        let mut line = fft.make_input_vec();
        let mut spec = fft.make_output_vec();
        for (c, acc) in out.iter_mut().enumerate() {
            for i2 in 0..n2 {
                for i3 in 0..n3 {
                    for (i1, x) in line.iter_mut().enumerate() {
                        *x = self.get(c, i1, i2, i3) as f64;
                    }
                    let _ = fft.process(&mut line, &mut spec);
                    for (a, z) in acc.iter_mut().zip(&spec) {
                        *a += z.norm_sqr();
                    }
                }
            }
            let norm = self.spacing_m[0] / n1 as f64 / (n2 * n3) as f64;
            acc.iter_mut().for_each(|a| *a *= norm);
        }
        let k = (0..=n1 / 2).map(|m| m as f64 / (n1 as f64 * self.spacing_m[0])).collect();
        (k, out)
    }

    /// Write `.npy` (NumPy format 1.0, little-endian float32, C order, shape
    /// `(3, N1, N2, N3)`).
    pub fn write_npy(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        Self::write_npy_header(self.n, w)?;
        write_f32_le(&self.data, w)
    }

    /// The `.npy` header of [`TurbulenceBox::write_npy`] for a box of `n` points: followed
    /// by the three components' values ([`write_f32_le`], u then v then w) it is the same
    /// file, so a box can be written component by component as it is made
    /// ([`BoxPlan::realise_streaming`]).
    pub fn write_npy_header(n: [usize; 3], w: &mut impl std::io::Write) -> std::io::Result<()> {
        let header =
            format!("{{'descr': '<f4', 'fortran_order': False, 'shape': (3, {}, {}, {}), }}", n[0], n[1], n[2]);
        // magic (6) + version (2) + header length (2) + header + padding + '\n' ≡ 0 mod 64
        let mut h = header.into_bytes();
        let total = 10 + h.len() + 1;
        h.extend(std::iter::repeat_n(b' ', (64 - total % 64) % 64));
        h.push(b'\n');
        w.write_all(b"\x93NUMPY\x01\x00")?;
        w.write_all(&(h.len() as u16).to_le_bytes())?;
        w.write_all(&h)
    }

    /// Write component `c` in the HAWC2/Mann binary format: headerless little-endian
    /// float32, x (i1) slowest, then y, then z fastest — one file per component (u, v, w).
    pub fn write_hawc2(&self, c: usize, w: &mut impl std::io::Write) -> std::io::Result<()> {
        write_f32_le(self.component(c), w)
    }

    /// Read back a `.npy` written by [`TurbulenceBox::write_npy`].
    pub fn read_npy(bytes: &[u8], spacing_m: [f64; 3], sigma_m_s: f64) -> Result<Self> {
        let bad = |m: &str| Error::Invalid(format!("not a squall .npy box: {m}"));
        if bytes.len() < 10 || &bytes[..8] != b"\x93NUMPY\x01\x00" {
            return Err(bad("bad magic"));
        }
        let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(bytes.get(10..10 + hl).ok_or_else(|| bad("short header"))?)
            .map_err(|_| bad("header not UTF-8"))?;
        if !header.contains("'<f4'") || header.contains("'fortran_order': True") {
            return Err(bad("must be little-endian float32, C order"));
        }
        let shape =
            header.split("'shape': (").nth(1).and_then(|s| s.split(')').next()).ok_or_else(|| bad("no shape"))?;
        let dims: Vec<usize> = shape.split(',').filter_map(|s| s.trim().parse().ok()).collect();
        if dims.len() != 4 || dims[0] != 3 {
            return Err(bad("shape must be (3, N1, N2, N3)"));
        }
        if dims[1..].contains(&0) {
            return Err(bad(&format!(
                "shape (3, {}, {}, {}) has an empty axis; N1, N2 and N3 must be at least 1",
                dims[1], dims[2], dims[3]
            )));
        }
        let body = &bytes[10 + hl..];
        let n = dims.iter().try_fold(4usize, |n, &d| n.checked_mul(d));
        if n != Some(body.len()) {
            return Err(bad("data length does not match the shape"));
        }
        let data = body.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        Ok(Self { n: [dims[1], dims[2], dims[3]], spacing_m, sigma_m_s, data })
    }
}

/// Write `values` as little-endian f32: on a little-endian machine the data's own bytes in one
/// `write_all` (no copy, so a file is written at the disk's speed), elsewhere converted in
/// 64 KiB blocks: the layout of the `.npy` and HAWC2 files.
pub fn write_f32_le(values: &[f32], w: &mut impl std::io::Write) -> std::io::Result<()> {
    if cfg!(target_endian = "little") {
        w.write_all(bytemuck::cast_slice(values))
    } else {
        let mut buf = Vec::with_capacity(1 << 16);
        for chunk in values.chunks(1 << 14) {
            buf.clear();
            for v in chunk {
                buf.extend_from_slice(&v.to_le_bytes());
            }
            w.write_all(&buf)?;
        }
        Ok(())
    }
}
