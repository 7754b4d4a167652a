//! The periodic box sampler with gradient (trilinear or tricubic) as a wind field.

#[allow(unused_imports)]
use super::*;

/// How a [`BoxField`] interpolates between grid points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxInterpolation {
    /// Trilinear on the 8 surrounding points: continuous wind, a gradient that jumps at the
    /// cell faces (so the gust rates made from it step as the aircraft crosses a face).
    #[default]
    Trilinear,
    /// Tricubic on the 4 × 4 × 4 surrounding points with Catmull–Rom (Keys 1981 cubic
    /// convolution, a = −1/2) weights in each axis: interpolating, third-order accurate,
    /// C¹ — the gradient, and the gust rates, are continuous. About 3× the cost.
    Tricubic,
}

/// A realised box as a [`WindField`]: periodic, trilinear (default) or tricubic
/// interpolation with the gradient of the interpolant, fixed in the air (wrap it in
/// [`crate::field::Advected`] with the mean wind for Taylor's frozen-field hypothesis),
/// with its origin at `origin_ned_m` and the amplitude multiplied by `scale` (e.g.
/// σ(h)/σ_box).
#[derive(Debug, Clone)]
pub struct BoxField {
    pub(super) b: Arc<TurbulenceBox>,
    /// Grid origin in F_E, m.
    pub origin_ned_m: Vec3,
    /// Amplitude factor per component.
    pub scale: [f64; 3],
    /// Interpolation between grid points.
    pub interpolation: BoxInterpolation,
}

impl BoxField {
    /// The box, unscaled, with its origin at `origin_ned_m`, trilinear.
    pub fn new(b: Arc<TurbulenceBox>, origin_ned_m: Vec3) -> Self {
        Self { b, origin_ned_m, scale: [1.0; 3], interpolation: BoxInterpolation::Trilinear }
    }

    /// The same field with another interpolation.
    pub fn with_interpolation(mut self, interpolation: BoxInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// Tricubic (Catmull–Rom) sample: per axis the four points i−1 … i+2 around the cell
    /// with weights `w(t)` and their derivatives, separable; the x3 sums run over
    /// contiguous memory.
    pub(super) fn sample_tricubic(&self, p: Vec3) -> WindSample {
        let b = &*self.b;
        let mut ids = [[0usize; 4]; 3];
        let mut w = [[0.0; 4]; 3];
        let mut dw = [[0.0; 4]; 3];
        for a in 0..3 {
            let n = b.n[a];
            let x = (p[a] - self.origin_ned_m[a]) / b.spacing_m[a];
            let f = x.floor();
            let i = (f.rem_euclid(n as f64)) as usize % n;
            let t = if x.is_finite() { x - f } else { 0.0 };
            for (k, id) in ids[a].iter_mut().enumerate() {
                // (i + k − 1) mod n without a division (at most two wraps, even for n = 2)
                let mut j = i + n + k - 1;
                while j >= n {
                    j -= n;
                }
                *id = j;
            }
            let (t2, t3) = (t * t, t * t * t);
            w[a] = [
                0.5 * (-t3 + 2.0 * t2 - t),
                0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                0.5 * (t3 - t2),
            ];
            let inv = 1.0 / b.spacing_m[a];
            dw[a] = [
                0.5 * (-3.0 * t2 + 4.0 * t - 1.0) * inv,
                0.5 * (9.0 * t2 - 10.0 * t) * inv,
                0.5 * (-9.0 * t2 + 8.0 * t + 1.0) * inv,
                0.5 * (3.0 * t2 - 2.0 * t) * inv,
            ];
        }
        let [_, n2, n3] = b.n;
        let plane = b.n[0] * n2 * n3;
        // the 16 (x1, x2) rows: offset and the weights of value, ∂/∂x1, ∂/∂x2 (shared by
        // the three components)
        let mut rows = [0usize; 16];
        let mut wr = [[0.0; 3]; 16];
        for (i, &i1) in ids[0].iter().enumerate() {
            for (j, &i2) in ids[1].iter().enumerate() {
                rows[4 * i + j] = (i1 * n2 + i2) * n3;
                wr[4 * i + j] = [w[0][i] * w[1][j], dw[0][i] * w[1][j], w[0][i] * dw[1][j]];
            }
        }
        let mut out = WindSample::ZERO;
        for c in 0..3 {
            let data = &b.data[c * plane..(c + 1) * plane];
            // [value, ∂/∂x1, ∂/∂x2, ∂/∂x3]
            let mut acc = [0.0; 4];
            for (row, wrow) in rows.iter().zip(&wr) {
                let (mut v, mut vz) = (0.0, 0.0);
                for (k, &i3) in ids[2].iter().enumerate() {
                    let d = data[row + i3] as f64;
                    v += w[2][k] * d;
                    vz += dw[2][k] * d;
                }
                acc[0] += wrow[0] * v;
                acc[1] += wrow[1] * v;
                acc[2] += wrow[2] * v;
                acc[3] += wrow[0] * vz;
            }
            out.wind_ned_m_s[c] = acc[0] * self.scale[c];
            for a in 0..3 {
                out.gradient_ned_per_s[(c, a)] = acc[1 + a] * self.scale[c];
            }
        }
        out
    }
}

impl WindField for BoxField {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        if self.interpolation == BoxInterpolation::Tricubic {
            return self.sample_tricubic(p);
        }
        let b = &*self.b;
        let mut idx = [0usize; 3];
        let mut nxt = [0usize; 3];
        let mut fr = [0.0; 3];
        for a in 0..3 {
            let n = b.n[a];
            let x = (p[a] - self.origin_ned_m[a]) / b.spacing_m[a];
            let f = x.floor();
            let i = (f.rem_euclid(n as f64)) as usize % n;
            idx[a] = i;
            nxt[a] = (i + 1) % n;
            fr[a] = if x.is_finite() { x - f } else { 0.0 };
        }
        // corner offsets and weights, shared by the three components
        let [_, n2, n3] = b.n;
        let plane = b.n[0] * n2 * n3;
        let mut off = [0usize; 8];
        let mut wt = [0.0; 8];
        let mut dw = [[0.0; 3]; 8];
        for corner in 0..8 {
            let pick = |a: usize| if (corner >> a) & 1 == 1 { nxt[a] } else { idx[a] };
            off[corner] = (pick(0) * n2 + pick(1)) * n3 + pick(2);
            let w1 = |a: usize| if (corner >> a) & 1 == 1 { fr[a] } else { 1.0 - fr[a] };
            let s1 = |a: usize| if (corner >> a) & 1 == 1 { 1.0 / b.spacing_m[a] } else { -1.0 / b.spacing_m[a] };
            let (w0, w1v, w2) = (w1(0), w1(1), w1(2));
            wt[corner] = w0 * w1v * w2;
            dw[corner] = [s1(0) * w1v * w2, w0 * s1(1) * w2, w0 * w1v * s1(2)];
        }
        let mut w = Vec3::zeros();
        let mut g = Mat3::zeros();
        for c in 0..3 {
            let data = &b.data[c * plane..(c + 1) * plane];
            let (mut val, mut d) = (0.0, [0.0; 3]);
            for corner in 0..8 {
                let v = data[off[corner]] as f64;
                val += v * wt[corner];
                for a in 0..3 {
                    d[a] += v * dw[corner][a];
                }
            }
            w[c] = val * self.scale[c];
            for a in 0..3 {
                g[(c, a)] = d[a] * self.scale[c];
            }
        }
        WindSample { wind_ned_m_s: w, gradient_ned_per_s: g, time_rate_ned_m_s2: Vec3::zeros() }
    }
}
