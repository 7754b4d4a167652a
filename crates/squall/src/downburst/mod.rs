//! Thunderstorm downbursts: ring-vortex systems with their ground image (Robinson & Reid
//! 1990, "Thunderstorm Downburst Modeling", Eq. 18, after Zhu & Etkin UTIAS 271, Bray NASA
//! TM-85969 and Ivan 1986), cells placed, moving, tilted, growing and decaying; analytic
//! microbursts for comparison; tables at constant cost; gridded-data playback.
//!
//! Conventions at the API: positions in F_E (NED, m), ring heights above ground, and a
//! **positive circulation is a downburst** (downflow on the axis: `W_z > 0` NED; outflow at
//! the ground). Internally the ring formulas use the convention of docs/models.md §3.1 (z up, Γ > 0
//! upward through the centre), so a downburst ring carries `Γ_spec = −circulation`.
//!
//! The ground image: each ring's field is mirrored through the ground plane,
//! `u_img(p) = M u(M p)`, `M = diag(1, 1, −1)`, which makes `W_z = 0` on the ground
//! exactly (docs/models.md §3.1).
//!
//! # Example
//! A single ring with its ground image (R 1000 m at 500 m, Γ 20 000 m²/s, Lamb–Oseen core):
//! beneath the centre the air goes down, on the ground beside it outward.
//! ```
//! use squall::downburst::{CoreModel, DownburstCell, VortexRing};
//! use squall::{Vec3, WindField};
//!
//! let ring = VortexRing::new(1000.0, 500.0, 20_000.0, CoreModel::LambOseen, 100.0)?;
//! let cell = DownburstCell::new(vec![ring], [0.0, 0.0])?; // centre north, east (m)
//! let centre = cell.sample(Vec3::new(0.0, 0.0, -300.0), 0.0).wind_ned_m_s; // 300 m up
//! assert!(centre.z > 0.0); // down is positive in F_E
//! let beside = cell.sample(Vec3::new(1000.0, 0.0, -10.0), 0.0).wind_ned_m_s;
//! assert!(beside.x > 0.0); // outflow north of a centre at the origin
//! # Ok::<(), squall::Error>(())
//! ```

pub mod analytic;
pub(crate) mod elliptic;
#[cfg(feature = "fit")]
pub mod fit;
pub mod grid;
pub mod hazard;
mod kernel;
pub mod ring;
pub mod table;

pub use analytic::{OsegueraBowles, Vicroy};

/// Core radius as a fraction of min(R, h) where none is given: a scenario's rings and the
/// glide-path-only fits of `downburst::fit`.
pub const FIT_CORE_FRACTION: f64 = 0.1;
pub use ring::CoreModel;
pub use table::CellTable;

use crate::error::{Error, Result, require_positive, require_within};
use crate::field::{Mat3, Vec3, WindField, WindSample};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One vortex ring of a downburst cell, centred on the cell axis.
///
/// Always valid: outside the crate the fields are read through their getters, a ring is
/// built by [`VortexRing::new`], and deserializing goes through it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "VortexRingFields")]
pub struct VortexRing {
    /// Ring radius R, m (> 0).
    pub(crate) radius_m: f64,
    /// Height of the ring plane above ground h, m (> 0).
    pub(crate) height_m: f64,
    /// Circulation, m²/s: positive is a downburst (downflow through the ring).
    pub(crate) circulation_m2_s: f64,
    /// Core model.
    pub(crate) core: CoreModel,
    /// Core radius r_c, m (> 0 with a core model; ignored with none).
    pub(crate) core_radius_m: f64,
}

/// The serialized fields of [`VortexRing`], checked by [`VortexRing::new`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VortexRingFields {
    radius_m: f64,
    height_m: f64,
    circulation_m2_s: f64,
    core: CoreModel,
    core_radius_m: f64,
}

impl TryFrom<VortexRingFields> for VortexRing {
    type Error = Error;
    fn try_from(f: VortexRingFields) -> Result<Self> {
        Self::new(f.radius_m, f.height_m, f.circulation_m2_s, f.core, f.core_radius_m)
    }
}

/// The smallest core radius a [`VortexRing`] with a core model accepts, as a fraction of
/// its radius (the closed form resolves the filament to 10⁻⁹ R).
pub const MIN_CORE_FRACTION: f64 = 1e-9;

impl VortexRing {
    /// A validated ring.
    pub fn new(
        radius_m: f64,
        height_m: f64,
        circulation_m2_s: f64,
        core: CoreModel,
        core_radius_m: f64,
    ) -> Result<Self> {
        let r = Self { radius_m, height_m, circulation_m2_s, core, core_radius_m };
        r.validate()?;
        Ok(r)
    }

    /// Ring radius R, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Height of the ring plane above ground h, m.
    pub fn height_m(&self) -> f64 {
        self.height_m
    }

    /// Circulation, m²/s: positive is a downburst (downflow through the ring).
    pub fn circulation_m2_s(&self) -> f64 {
        self.circulation_m2_s
    }

    /// Core model.
    pub fn core(&self) -> CoreModel {
        self.core
    }

    /// Core radius r_c, m (> 0 with a core model; ignored with none).
    pub fn core_radius_m(&self) -> f64 {
        self.core_radius_m
    }

    /// Check the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        require_positive("radius_m", self.radius_m, "finite and > 0 m")?;
        require_positive("height_m", self.height_m, "finite and > 0 m (the ring must be above ground)")?;
        require_within("circulation_m2_s", self.circulation_m2_s, -1e9, 1e9, "finite (m²/s; positive is a downburst)")?;
        match self.core {
            CoreModel::None => {
                crate::error::require_non_negative("core_radius_m", self.core_radius_m, "finite and ≥ 0 m")?;
            }
            _ => {
                require_positive("core_radius_m", self.core_radius_m, "finite and > 0 m with a core model")?;
            }
        }
        if self.core != CoreModel::None && self.core_radius_m < MIN_CORE_FRACTION * self.radius_m {
            return Err(Error::Invalid(format!(
                "core_radius_m ({} m) must be at least {MIN_CORE_FRACTION:e} of the ring radius ({} m), i.e. ≥ {} m: \
                 a thinner core is below the resolution of the ring's closed form (its core factor overflows)",
                crate::error::compact(self.core_radius_m),
                self.radius_m,
                MIN_CORE_FRACTION * self.radius_m
            )));
        }
        if self.core != CoreModel::None && self.core_radius_m >= self.radius_m.min(self.height_m) {
            return Err(Error::Invalid(format!(
                "core_radius_m ({} m) must be smaller than the ring radius and height ({} m, {} m)",
                self.core_radius_m, self.radius_m, self.height_m
            )));
        }
        Ok(())
    }
}

/// Eq. 18's strength distribution: `Γ_i/Γ_ref = 1 − sin(π r_i/(2 r0))` for
/// `r_i = 0.75, 0.5, 0.25 r0` (0.0761205, 0.2928932, 0.6173166).
pub fn triple_ring_strengths() -> [(f64, f64); 3] {
    [0.75, 0.5, 0.25].map(|f| (f, 1.0 - (PI * f / 2.0).sin())) // R&R Eq. 18
}

/// Eq. 18: the triple ring of reference radius `r0` and circulation `gamma_ref`, all three
/// in the plane at `height_m` (squall's choice, docs/models.md §3.1: the paper does not say), sharing the
/// core model; core radii scale with the ring radius (`core_radius_m` is that of r0).
pub fn triple_ring(
    r0_m: f64,
    height_m: f64,
    gamma_ref_m2_s: f64,
    core: CoreModel,
    core_radius_m: f64,
) -> Result<Vec<VortexRing>> {
    triple_ring_strengths()
        .iter()
        .map(|(f, g)| VortexRing::new(f * r0_m, height_m, g * gamma_ref_m2_s, core, core_radius_m * f))
        .collect()
}

/// Strength versus time: zero before `onset_s`, a raised-cosine rise over `rise_s`, full
/// strength for `hold_s` (infinite by default), a raised-cosine decay over `decay_s`.
/// Smooth (C¹), so `∂W/∂t` is continuous.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrengthProfile {
    /// Start of the rise, s.
    pub onset_s: f64,
    /// Rise duration, s (0 = instantaneous).
    pub rise_s: f64,
    /// Duration at full strength, s (infinite = never decays).
    pub hold_s: f64,
    /// Decay duration, s.
    pub decay_s: f64,
}

impl Default for StrengthProfile {
    fn default() -> Self {
        Self { onset_s: f64::NEG_INFINITY, rise_s: 0.0, hold_s: f64::INFINITY, decay_s: 0.0 }
    }
}

impl StrengthProfile {
    /// `(s(t), ds/dt)`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let cosine = |tau: f64, len: f64| {
            if len <= 0.0 {
                (1.0, 0.0)
            } else {
                let x = (tau / len).clamp(0.0, 1.0);
                let rate = if tau > 0.0 && tau < len { 0.5 * PI / len * (PI * x).sin() } else { 0.0 };
                (0.5 * (1.0 - (PI * x).cos()), rate)
            }
        };
        let t1 = self.onset_s + self.rise_s;
        let t2 = t1 + self.hold_s;
        if t < self.onset_s {
            (0.0, 0.0)
        } else if t < t1 {
            cosine(t - self.onset_s, self.rise_s)
        } else if t < t2 || !t2.is_finite() {
            (1.0, 0.0)
        } else {
            let (s, r) = cosine(t - t2, self.decay_s);
            (1.0 - s, -r)
        }
    }

    fn validate(&self) -> Result<()> {
        if self.onset_s.is_nan() || self.onset_s == f64::INFINITY {
            return Err(Error::OutOfRange { name: "onset_s", value: self.onset_s, allowed: "a time in s (or −∞)" });
        }
        crate::error::require_non_negative("rise_s", self.rise_s, "finite and ≥ 0 s")?;
        if !(self.hold_s >= 0.0) {
            return Err(Error::OutOfRange { name: "hold_s", value: self.hold_s, allowed: "≥ 0 s (∞ allowed)" });
        }
        crate::error::require_non_negative("decay_s", self.decay_s, "finite and ≥ 0 s")?;
        Ok(())
    }
}

/// How a cell is tilted: the ring axis leans `angle_rad` from the vertical toward the
/// horizontal direction `azimuth_rad` (clockwise from north).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tilt {
    /// Tilt from the vertical, rad, within [0, 60°].
    pub angle_rad: f64,
    /// Direction the top of the axis leans toward, rad.
    pub azimuth_rad: f64,
}

/// A downburst cell: rings on one axis over the ground point `centre_ned_m` (x, y), moving
/// with `velocity_ned_m_s` (x, y) from time `reference_time_s`, tilted, with a strength
/// profile, and its ground image. A [`WindField`] with analytic gradient.
#[derive(Debug, Clone, PartialEq)]
pub struct DownburstCell {
    rings: Vec<VortexRing>,
    centre_ned_m: [f64; 2],
    velocity_ned_m_s: [f64; 2],
    reference_time_s: f64,
    strength: StrengthProfile,
    /// Rows e1, e2, a: local ring coordinates (z up the axis) = q (p − c).
    q: Mat3,
    image: bool,
    /// The smallest ring radius: below 1e-12 of it from the axis a point counts as on the
    /// axis (where u_r/r → ∂u_r/∂r).
    axis_length_m: f64,
}

impl DownburstCell {
    /// A steady, untilted cell with its ground image.
    pub fn new(rings: Vec<VortexRing>, centre_ned_m: [f64; 2]) -> Result<Self> {
        if rings.is_empty() {
            return Err(Error::Invalid("a downburst cell needs at least one ring".into()));
        }
        for r in &rings {
            r.validate()?;
        }
        require_within("centre x_m", centre_ned_m[0], -1e8, 1e8, "finite (m)")?;
        require_within("centre y_m", centre_ned_m[1], -1e8, 1e8, "finite (m)")?;
        Ok(Self {
            centre_ned_m,
            velocity_ned_m_s: [0.0, 0.0],
            reference_time_s: 0.0,
            strength: StrengthProfile::default(),
            q: Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0),
            image: true,
            axis_length_m: rings.iter().map(|r| r.radius_m).fold(f64::INFINITY, f64::min),
            rings,
        })
    }

    /// The cell moves with the horizontal velocity `velocity_ned_m_s` (m/s); the centre is
    /// at `centre_ned_m` at `reference_time_s`.
    pub fn moving(mut self, velocity_ned_m_s: [f64; 2], reference_time_s: f64) -> Result<Self> {
        require_within("velocity x_m_s", velocity_ned_m_s[0], -200.0, 200.0, "finite, within ±200 m/s")?;
        require_within("velocity y_m_s", velocity_ned_m_s[1], -200.0, 200.0, "finite, within ±200 m/s")?;
        require_within("reference_time_s", reference_time_s, -1e9, 1e9, "finite (s)")?;
        self.velocity_ned_m_s = velocity_ned_m_s;
        self.reference_time_s = reference_time_s;
        Ok(self)
    }

    /// Strength growing and decaying in time.
    pub fn with_strength(mut self, strength: StrengthProfile) -> Result<Self> {
        strength.validate()?;
        self.strength = strength;
        Ok(self)
    }

    /// Tilt the ring axis.
    pub fn tilted(mut self, tilt: Tilt) -> Result<Self> {
        require_within("tilt angle_rad", tilt.angle_rad, 0.0, 60f64.to_radians(), "within [0, 60°] (in rad)")?;
        require_within("tilt azimuth_rad", tilt.azimuth_rad, -1e3, 1e3, "finite (rad)")?;
        let (sa, ca) = tilt.angle_rad.sin_cos();
        let (sb, cb) = tilt.azimuth_rad.sin_cos();
        let a = Vec3::new(sa * cb, sa * sb, -ca);
        let e1 = Vec3::new(ca * cb, ca * sb, sa);
        let e2 = e1.cross(&a);
        self.q = Mat3::from_rows(&[e1.transpose(), e2.transpose(), a.transpose()]);
        Ok(self)
    }

    /// Without the ground image (a free ring system in the open atmosphere; `W_z` is then
    /// not zero on the ground).
    pub fn without_image(mut self) -> Self {
        self.image = false;
        self
    }

    /// The rings.
    pub fn rings(&self) -> &[VortexRing] {
        &self.rings
    }

    /// Horizontal velocity of the cell as an NED vector, m/s.
    pub fn velocity_ned(&self) -> Vec3 {
        Vec3::new(self.velocity_ned_m_s[0], self.velocity_ned_m_s[1], 0.0)
    }

    /// Ground point under the centre at time `t_s`.
    pub fn centre_at(&self, t_s: f64) -> [f64; 2] {
        let dt = t_s - self.reference_time_s;
        [self.centre_ned_m[0] + self.velocity_ned_m_s[0] * dt, self.centre_ned_m[1] + self.velocity_ned_m_s[1] * dt]
    }

    /// True when the cell is tilted (its field is then not axisymmetric about the vertical).
    pub fn is_tilted(&self) -> bool {
        self.q != Mat3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0)
    }

    /// Strength profile.
    pub fn strength(&self) -> &StrengthProfile {
        &self.strength
    }

    /// `(u_r outward, w up)` of the untilted cell at unit strength, at radius `r` from its
    /// axis and height `z` above ground, rings and images summed (generic for gradients).
    pub(crate) fn cylindrical_unit<T: crate::autodiff::Real>(&self, r: T, z: T) -> (T, T) {
        let mut ur = T::cst(0.0);
        let mut uz = T::cst(0.0);
        for ring in &self.rings {
            let g = -ring.circulation_m2_s;
            let (h, rr, core, rc) = (ring.height_m, ring.radius_m, ring.core, ring.core_radius_m);
            if self.image {
                // the ring and its image seen from the same point, side by side; the image
                // is the mirrored point's velocity with w reversed
                let [(a, b), (ai, bi)] = ring::ring_velocity_pair(r, [z - h, -z - h], rr, g, core, rc);
                ur = ur + a + ai;
                uz = uz + b - bi;
            } else {
                let (a, b) = ring::ring_velocity(r, z - h, rr, g, core, rc);
                ur = ur + a;
                uz = uz + b;
            }
        }
        (ur, uz)
    }

    /// [`DownburstCell::cylindrical_unit`] with its partials, `(u_r, u_z)` and
    /// `[∂u_r/∂r, ∂u_r/∂z, ∂u_z/∂r, ∂u_z/∂z]`, each ring and its image from the two-lane
    /// kernel (the image is the ring seen from the mirrored height `−z`, with `u_z`
    /// reversed; its z-partials pick up the −1 of the mirror).
    fn cylindrical_partials(&self, r: f64, z: f64) -> ([f64; 2], [f64; 4]) {
        let mut u = [0.0; 2];
        let mut d = [0.0; 4];
        for ring in &self.rings {
            let h = ring.height_m;
            let [p, i] = kernel::ring_pair(
                [r; 2],
                [z - h, -z - h],
                ring.radius_m,
                -ring.circulation_m2_s,
                ring.core,
                ring.core_radius_m,
            );
            for k in 0..2 {
                u[k] += p.u[k];
            }
            for k in 0..4 {
                d[k] += p.d[k];
            }
            if self.image {
                u[0] += i.u[0];
                u[1] -= i.u[1];
                d[0] += i.d[0];
                d[1] -= i.d[1];
                d[2] -= i.d[2];
                d[3] += i.d[3];
            }
        }
        (u, d)
    }

    /// Field of the rings (and image) at unit strength, relative to a centre `c`: an
    /// untilted cell is axisymmetric about one vertical axis, so its rings and images are
    /// summed in (r, z) (each ring with its image in the two lanes of `kernel`) and
    /// transformed to Cartesian once; a tilted cell evaluates each ring and its image in the
    /// ring's own frame, where the two have different radii, and assembles them in F_E.
    fn unit_field(&self, p: Vec3, c: [f64; 2]) -> (Vec3, Mat3) {
        if !self.is_tilted() {
            let local = Vec3::new(p.x - c[0], p.y - c[1], -p.z);
            let r = (local.x * local.x + local.y * local.y).sqrt();
            let (u, d) = self.cylindrical_partials(r, local.z);
            let (v, mut g) = ring::cylindrical_to_cartesian(local, r, self.axis_length_m, u, d);
            // z up → NED: M v and M g M with M = diag(1, 1, −1)
            for k in 0..2 {
                g[(2, k)] = -g[(2, k)];
                g[(k, 2)] = -g[(k, 2)];
            }
            return (Vec3::new(v.x, v.y, -v.z), g);
        }
        let mut v = Vec3::zeros();
        let mut g = Mat3::zeros();
        // Mirror images: u_img(p) = M u(M p), ∇u_img = M ∇u M, M = diag(1, 1, −1): flip the
        // sign of the z row and column (the (2, 2) entry flips twice).
        let mirror = |v: Vec3, g: Mat3| {
            let mut g = g;
            for k in 0..2 {
                g[(2, k)] = -g[(2, k)];
                g[(k, 2)] = -g[(k, 2)];
            }
            (Vec3::new(v.x, v.y, -v.z), g)
        };
        // each ring in its own frame (z up its axis), at the point and at the point's mirror
        // image below ground, in the two lanes of the kernel
        let [e1, e2, axis] = [0, 1, 2].map(|i| self.q.row(i).transpose());
        let mirrored = Vec3::new(p.x, p.y, -p.z);
        for ring in &self.rings {
            let centre = Vec3::new(c[0], c[1], -ring.height_m);
            let local = [self.q * (p - centre), self.q * (mirrored - centre)];
            let r = local.map(|l| (l.x * l.x + l.y * l.y).sqrt());
            let pair = kernel::ring_pair_outlined(
                r,
                [local[0].z, local[1].z],
                ring.radius_m,
                -ring.circulation_m2_s,
                ring.core,
                ring.core_radius_m,
            );
            for k in 0..if self.image { 2 } else { 1 } {
                // straight to F_E: with the radial and azimuthal unit vectors ĉ, ŝ and the
                // axis â of the ring frame expressed in F_E (Qᵀ times the frame's own),
                // v = u_r ĉ + u_z â and ∇v = ∂u_r/∂r ĉĉᵀ + (u_r/r) ŝŝᵀ + ∂u_r/∂z ĉâᵀ
                // + ∂u_z/∂r âĉᵀ + ∂u_z/∂z ââᵀ (the Qᵀ G Q of the ring-frame Cartesian
                // gradient, written as outer products)
                let (l, rk, [ur, uz], [ur_r, ur_z, uz_r, uz_z]) = (local[k], r[k], pair[k].u, pair[k].d);
                let on_axis = rk <= 1e-12 * ring.radius_m;
                let (cos, sin) = if on_axis { (1.0, 0.0) } else { (l.x / rk, l.y / rk) };
                // on the axis u_r/r → ∂u_r/∂r and ∂u_r/∂z = ∂u_z/∂r = 0 (u_r is odd in r)
                let (ur_over_r, ur_z, uz_r) = if on_axis { (ur_r, 0.0, 0.0) } else { (ur / rk, ur_z, uz_r) };
                let cw = e1 * cos + e2 * sin;
                let sw = e2 * cos - e1 * sin;
                let vn = cw * ur + axis * uz;
                let gn = cw * (cw.transpose() * ur_r + axis.transpose() * ur_z)
                    + sw * (sw.transpose() * ur_over_r)
                    + axis * (cw.transpose() * uz_r + axis.transpose() * uz_z);
                let (vn, gn) = if k == 1 { mirror(vn, gn) } else { (vn, gn) };
                v += vn;
                g += gn;
            }
        }
        (v, g)
    }
}

impl WindField for DownburstCell {
    fn sample(&self, p: Vec3, t: f64) -> WindSample {
        let (s, ds) = self.strength.at(t);
        if s == 0.0 && ds == 0.0 {
            return WindSample::ZERO;
        }
        let c = self.centre_at(t);
        let (v, g) = self.unit_field(p, c);
        let vel = Vec3::new(self.velocity_ned_m_s[0], self.velocity_ned_m_s[1], 0.0);
        WindSample { wind_ned_m_s: v * s, gradient_ned_per_s: g * s, time_rate_ned_m_s2: v * ds - g * vel * s }
    }
}
