//! The box as a TurbSim full-field binary file (`.bts`), the format OpenFAST's InflowWind
//! reads as `WindType = 3`.
//!
//! ## Format
//! As TurbSim writes it and OpenFAST reads it (TurbSim User's Guide v1.50, Jonkman 2009,
//! NREL/TP-500-46198, on the binary full-field `.bts` output; the layout below checked
//! against OpenFAST's source: TurbSim's writer `WrBinTURBSIM` in `TS_FileIO.f90` and
//! InflowWind's reader `IfW_TurbSim_Init` in `InflowWind_IO.f90`). Little-endian, no record
//! markers:
//! * `i16` format ID: **8**, periodic (7 is the non-periodic form; InflowWind treats an
//!   ID-8 file as periodic in time, period `NSteps·Δt`);
//! * `i32` NZ, NY, NTower (0: no tower points), NSteps;
//! * `f32` Δz, Δy, Δt, the mean speed at the reference height (uRef), the reference
//!   height (zRef), the height of the grid's bottom row;
//! * `f32` slope and offset for u, then v, then w;
//! * `i32` length of the description, then that many ASCII bytes;
//! * per time step, `i16` values with the component fastest, then y, then z:
//!   `(u, v, w)` at (iy, iz) = (0, 0), (1, 0), … — velocity = `(value − offset)/slope`.
//!
//! Slope and offset are TurbSim's: `slope = 65535/(max − min)` (1 if max = min) and
//! `offset = −32768 − slope·min` over each component, each value stored as
//! `round(slope·v + offset)` clamped to the i16 range; so every value is read back within
//! half a step, `0.5/slope` m/s.
//!
//! ## Axes: squall's box → TurbSim
//! The box ([`TurbulenceBox`]) holds u, v, w along x (north, the flow's direction), y
//! (east), z (**down**) of F_E at `x = i1·Δ1`, `y = i2·Δ2`, `z = i3·Δ3`. TurbSim's axes
//! (the User's Guide's coordinate system) are x downwind, z **up** and y completing the
//! right-handed set (to the left looking downwind); its rows run `y = −(NY − 1)Δy/2 + iy·Δy`
//! and its columns `z = zBottom + iz·Δz`, bottom first. The box is turned 180° about x, a
//! rotation (not a mirror, so M4's u–w cross-correlation and `∇·u = 0` carry over):
//! * `y_TS = −y`, `z_TS = −z`: `iy = N2 − 1 − i2`, `iz = N3 − 1 − i3`;
//! * `u_TS = U + u`, `v_TS = −v`, `w_TS = −w` (an updraft is `w_TS > 0`, `w < 0` in F_E);
//!   the mean speed U is added to u as TurbSim writes the total wind, uniform over the grid
//!   (the box has no shear profile), and uRef = U;
//! * time `t = it·Δt`, `Δt = Δ1/U`, NSteps = N1. InflowWind carries the grid downwind at U
//!   (Taylor's frozen turbulence): the wind at (x, t) is the plane of time `t − x/U`. squall's
//!   box is frozen in the air and carried by the mean wind too (`BoxGusts::carried_by`), so
//!   the plane of step `it` is the box's plane at `x = −it·Δ1`, periodically
//!   `i1 = (N1 − it) mod N1`. Then OpenFAST's wind at (x, y, z, t) is the box's at
//!   `x − U t`: the field squall itself flies through.
//!
//! The grid's centre is at zRef (TurbSim centres its grid on the hub), so its bottom row is
//! at `zRef − (N3 − 1)·Δ3/2`, which must not be below ground.

#[allow(unused_imports)]
use super::*;

/// The TurbSim format ID of a periodic full-field file.
pub const TURBSIM_PERIODIC_ID: i16 = 8;

/// What a TurbSim file needs beyond the box.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbSimOptions {
    /// Mean wind speed U along TurbSim's x, m/s: the time step is `Δ1/U`, U is added to u
    /// and written as uRef. Within (0, 500] m/s.
    pub mean_speed_m_s: f64,
    /// Reference ("hub") height zRef, m: the height of the grid's centre above ground. At
    /// least [`turbsim_min_hub_height_m`] (grid bottom not below ground), at most 1e5 m.
    pub hub_height_m: f64,
    /// The file's description string: ASCII, at most 200 characters (TurbSim's limit).
    pub description: String,
}

/// The lowest reference height that keeps a grid of `n3` rows `spacing_3_m` apart above
/// ground: half its height, `(n3 − 1)·Δ3/2`, m.
pub fn turbsim_min_hub_height_m(n3: usize, spacing_3_m: f64) -> f64 {
    (n3.saturating_sub(1)) as f64 * spacing_3_m / 2.0
}

/// The reference height `squall box --format turbsim` uses unless told: one z-spacing above
/// [`turbsim_min_hub_height_m`], so the grid's bottom row is one spacing above ground, m.
pub fn turbsim_default_hub_height_m(n3: usize, spacing_3_m: f64) -> f64 {
    turbsim_min_hub_height_m(n3, spacing_3_m) + spacing_3_m
}

impl TurbSimOptions {
    /// Check the options for a box of `n` points spaced `spacing_m` apart.
    pub fn validate(&self, n: [usize; 3], spacing_m: [f64; 3]) -> Result<()> {
        crate::error::require_positive("mean_speed_m_s", self.mean_speed_m_s, "within (0, 500] m/s")?;
        crate::error::require_within("mean_speed_m_s", self.mean_speed_m_s, 0.0, 500.0, "within (0, 500] m/s")?;
        let min = turbsim_min_hub_height_m(n[2], spacing_m[2]);
        if !(self.hub_height_m.is_finite() && self.hub_height_m >= min && self.hub_height_m <= 1e5) {
            return Err(Error::Invalid(format!(
                "hub_height_m must be within [{min}, 1e5] m (at least half the grid's height, (N3 − 1)·Δ3/2, \
                 so its bottom row is not below ground), got {}",
                crate::error::compact(self.hub_height_m)
            )));
        }
        if !self.description.is_ascii() || self.description.len() > 200 {
            return Err(Error::Invalid("a TurbSim description must be ASCII, at most 200 characters".into()));
        }
        if n.iter().any(|&k| k > i32::MAX as usize) {
            return Err(Error::Invalid("a TurbSim grid dimension must fit in 32 bits".into()));
        }
        Ok(())
    }
}

impl TurbulenceBox {
    /// The box's velocity along TurbSim's axes at time step `it`, row `iy`, column `iz`:
    /// `(U + u, −v, −w)` at `(i1, i2, i3) = ((N1 − it) mod N1, N2 − 1 − iy, N3 − 1 − iz)`
    /// (see the module's "Axes"), m/s.
    pub fn turbsim_velocity(&self, mean_speed_m_s: f64, it: usize, iy: usize, iz: usize) -> [f64; 3] {
        let [n1, n2, n3] = self.n;
        let (i1, i2, i3) = ((n1 - it % n1) % n1, n2 - 1 - iy, n3 - 1 - iz);
        [
            mean_speed_m_s + self.get(0, i1, i2, i3) as f64,
            -(self.get(1, i1, i2, i3) as f64),
            -(self.get(2, i1, i2, i3) as f64),
        ]
    }

    /// TurbSim's slope and offset per component (u, v, w along TurbSim's axes, U added):
    /// `slope = 65535/(max − min)`, `offset = −32768 − slope·min`, as the f32 the file holds.
    pub fn turbsim_scaling(&self, mean_speed_m_s: f64) -> [(f32, f32); 3] {
        std::array::from_fn(|c| {
            let (lo, hi) = self.component(c).iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                let v = *v as f64;
                (lo.min(v), hi.max(v))
            });
            // TurbSim's components: u + U, −v, −w.
            let (min, max) = match c {
                0 => (mean_speed_m_s + lo, mean_speed_m_s + hi),
                _ => (-hi, -lo),
            };
            let slope = if max > min { (65535.0 / (max - min)) as f32 } else { 1.0 };
            (slope, (-32768.0 - slope as f64 * min) as f32)
        })
    }

    /// Write the box as a periodic TurbSim full-field binary file (format ID 8; layout,
    /// axes and quantisation in the module documentation). Wrap `w` in a `BufWriter`.
    /// An `InvalidInput` error if `options` do not pass [`TurbSimOptions::validate`].
    pub fn write_turbsim(&self, options: &TurbSimOptions, w: &mut impl std::io::Write) -> std::io::Result<()> {
        options
            .validate(self.n, self.spacing_m)
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e.to_string()))?;
        let [n1, n2, n3] = self.n;
        let u = options.mean_speed_m_s;
        let scaling = self.turbsim_scaling(u);
        let bottom_m = options.hub_height_m - turbsim_min_hub_height_m(n3, self.spacing_m[2]);
        let mut h = Vec::with_capacity(70 + options.description.len());
        h.extend_from_slice(&TURBSIM_PERIODIC_ID.to_le_bytes());
        for k in [n3, n2, 0, n1] {
            h.extend_from_slice(&(k as i32).to_le_bytes());
        }
        for x in [self.spacing_m[2], self.spacing_m[1], self.spacing_m[0] / u, u, options.hub_height_m, bottom_m] {
            h.extend_from_slice(&(x as f32).to_le_bytes());
        }
        for (slope, offset) in scaling {
            h.extend_from_slice(&slope.to_le_bytes());
            h.extend_from_slice(&offset.to_le_bytes());
        }
        h.extend_from_slice(&(options.description.len() as i32).to_le_bytes());
        h.extend_from_slice(options.description.as_bytes());
        w.write_all(&h)?;
        let quantise = |c: usize, v: f64| {
            let (slope, offset) = scaling[c];
            (slope as f64 * v + offset as f64).round().clamp(-32768.0, 32767.0) as i16
        };
        let mut step = Vec::with_capacity(6 * n2 * n3);
        for it in 0..n1 {
            step.clear();
            for iz in 0..n3 {
                for iy in 0..n2 {
                    for (c, v) in self.turbsim_velocity(u, it, iy, iz).into_iter().enumerate() {
                        step.extend_from_slice(&quantise(c, v).to_le_bytes());
                    }
                }
            }
            w.write_all(&step)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A TurbSim file read back as InflowWind's `IfW_TurbSim_Init` reads it.
    struct Bts {
        id: i16,
        nz: usize,
        ny: usize,
        ntwr: usize,
        nt: usize,
        head: [f32; 6],
        scaling: [(f32, f32); 3],
        description: String,
        /// `vel[((it·nz + iz)·ny + iy)·3 + c]`, m/s.
        vel: Vec<f64>,
    }

    fn read_bts(b: &[u8]) -> Bts {
        let i32_at = |o: usize| i32::from_le_bytes(b[o..o + 4].try_into().unwrap());
        let f32_at = |o: usize| f32::from_le_bytes(b[o..o + 4].try_into().unwrap());
        let id = i16::from_le_bytes([b[0], b[1]]);
        let [nz, ny, ntwr, nt] = std::array::from_fn(|k| i32_at(2 + 4 * k) as usize);
        let head = std::array::from_fn(|k| f32_at(18 + 4 * k));
        let scaling = std::array::from_fn(|c| (f32_at(42 + 8 * c), f32_at(46 + 8 * c)));
        let nchar = i32_at(66) as usize;
        let description = String::from_utf8(b[70..70 + nchar].to_vec()).unwrap();
        let body = &b[70 + nchar..];
        assert_eq!(body.len(), 2 * 3 * (ny * nz + ntwr) * nt, "data length");
        let vel = body
            .chunks_exact(2)
            .enumerate()
            .map(|(k, q)| {
                let (slope, offset) = scaling[k % 3];
                (i16::from_le_bytes([q[0], q[1]]) as f32 - offset) as f64 / slope as f64
            })
            .collect();
        Bts { id, nz, ny, ntwr, nt, head, scaling, description, vel }
    }

    fn small_box() -> TurbulenceBox {
        let spec = BoxSpec {
            n: [16, 6, 5],
            spacing_m: [4.0, 3.0, 2.0],
            sigma_m_s: 1.5,
            length_scale_m: 20.0,
            components: BoxComponents::Correlated,
            spectrum: BoxSpectrum::VonKarman,
            low_wavenumber_correction: LowWavenumberCorrection::Off,
        };
        BoxPlan::new(spec).unwrap().realise(3)
    }

    #[test]
    fn round_trip_within_half_a_quantisation_step() {
        let b = small_box();
        let o = TurbSimOptions { mean_speed_m_s: 8.0, hub_height_m: 30.0, description: "squall test".into() };
        let mut bytes = Vec::new();
        b.write_turbsim(&o, &mut bytes).unwrap();
        let f = read_bts(&bytes);
        assert_eq!((f.id, f.nz, f.ny, f.ntwr, f.nt), (8, 5, 6, 0, 16));
        assert_eq!(f.head, [2.0, 3.0, 0.5, 8.0, 30.0, 26.0]);
        assert_eq!(f.description, "squall test");
        let mut worst = 0.0f64;
        for it in 0..16 {
            for iz in 0..5 {
                for iy in 0..6 {
                    // the mapping written out independently of `turbsim_velocity`
                    let (i1, i2, i3) = ((16 - it) % 16, 5 - iy, 4 - iz);
                    let want =
                        [8.0 + b.get(0, i1, i2, i3) as f64, -b.get(1, i1, i2, i3) as f64, -b.get(2, i1, i2, i3) as f64];
                    for c in 0..3 {
                        let got = f.vel[((it * 5 + iz) * 6 + iy) * 3 + c];
                        let step = 1.0 / f.scaling[c].0 as f64;
                        let err = (got - want[c]).abs();
                        assert!(
                            err <= 0.5 * step + 1e-6,
                            "it {it} iy {iy} iz {iz} c {c}: {got} vs {} (step {step})",
                            want[c]
                        );
                        worst = worst.max(err / step);
                    }
                }
            }
        }
        // quantisation is real: some value is off by a good part of half a step
        assert!(worst > 0.2, "worst error {worst} steps");
        // the extremes of each component sit at the ends of the i16 range
        for c in 0..3 {
            let raw: Vec<i16> =
                bytes[70 + 11..].chunks_exact(2).skip(c).step_by(3).map(|q| i16::from_le_bytes([q[0], q[1]])).collect();
            assert_eq!(raw.iter().min(), Some(&-32768));
            assert!(*raw.iter().max().unwrap() >= 32766);
        }
    }

    #[test]
    fn rejects_a_grid_below_ground_and_bad_speeds() {
        let b = small_box();
        let mut o = TurbSimOptions { mean_speed_m_s: 8.0, hub_height_m: 3.9, description: String::new() };
        let e = b.write_turbsim(&o, &mut Vec::new()).unwrap_err();
        assert!(e.to_string().contains("hub_height_m must be within [4, 1e5] m"), "{e}");
        o.hub_height_m = 4.0;
        assert!(b.write_turbsim(&o, &mut Vec::new()).is_ok());
        for bad in [0.0, -1.0, f64::NAN, 501.0] {
            o.mean_speed_m_s = bad;
            let e = o.validate(b.n, b.spacing_m).unwrap_err();
            assert!(e.to_string().contains("mean_speed_m_s must be within (0, 500] m/s"), "{e}");
        }
        assert_eq!(turbsim_default_hub_height_m(5, 2.0), 6.0);
    }
}
