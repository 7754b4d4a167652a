//! From `[atmosphere]` data to fields and gust sources: the seed-independent preparation
//! (mean wind, downburst cells and their tables, grids, the box plan) and the per-seed
//! instance (the time-domain model's noise, the box's realisation).

use super::config::{
    AtmosphereConfig, DownburstConfig, GridKind, IntensityKind, RingModel, TurbulenceConfig, TurbulenceKind,
};
use super::{Atmosphere, TimeDomainGusts};
use crate::coupling::{FourPointGeometry, FourPointModel, GustRateMethod};
use crate::downburst::{CellTable, DownburstCell, VortexRing, triple_ring};
use crate::error::{Error, Result, require_positive, require_within};
use crate::field::{FieldSum, Vec3, WindField};
use crate::field3d::{BoxComponents, BoxField, BoxGusts, BoxPlan, BoxSpec, HeightScaledBox};
use crate::profile::{MeanWindLaw, MeanWindProfile};
use crate::turbulence::{Intensity, TimeDomainSettings};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

/// Where runway-relative placements (`centre_along_m`, a vertical section's
/// `origin_along_m`) lie in F_E: the threshold and the landing direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunwayFrame {
    /// Runway threshold in F_E (north, east), m.
    pub threshold_ned_m: [f64; 2],
    /// Runway heading (direction of landing), rad clockwise from north.
    pub runway_heading_rad: f64,
}

impl Default for RunwayFrame {
    /// The threshold at the F_E origin, landing north.
    fn default() -> Self {
        Self { threshold_ned_m: [0.0, 0.0], runway_heading_rad: 0.0 }
    }
}

impl RunwayFrame {
    /// The point `along_m` along the landing direction from the threshold, `cross_m` right
    /// of the extended centreline, `height_m` above ground, F_E (m).
    pub fn point(&self, along_m: f64, cross_m: f64, height_m: f64) -> Vec3 {
        let (s, c) = self.runway_heading_rad.sin_cos();
        Vec3::new(
            self.threshold_ned_m[0] + along_m * c - cross_m * s,
            self.threshold_ned_m[1] + along_m * s + cross_m * c,
            -height_m,
        )
    }
}

/// What the atmosphere needs to know of the aircraft and the run besides `[atmosphere]`.
/// The defaults are the paper's: a 747-class aircraft (span 59.64 m, tail arm 32.5 m) at
/// 100 Hz, starting at 77 m/s and 300 m above the runway threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereContext {
    /// Runway placement.
    pub runway: RunwayFrame,
    /// The four points of the aircraft (Robinson & Reid's four-point model).
    pub geometry: FourPointGeometry,
    /// How the field's gust rates are formed.
    pub gust_rate_method: GustRateMethod,
    /// The frame step the time-domain filters are first discretised for, s.
    pub frame_dt_s: f64,
    /// Where the aircraft starts (the box's origin), F_E, m.
    pub start_position_ned_m: Vec3,
    /// The airspeed the time-domain filters start at, m/s.
    pub start_airspeed_m_s: f64,
}

impl Default for AtmosphereContext {
    fn default() -> Self {
        Self {
            runway: RunwayFrame::default(),
            geometry: FourPointGeometry::boeing_747(),
            gust_rate_method: GustRateMethod::FourPoint,
            frame_dt_s: 0.01,
            start_position_ned_m: Vec3::new(0.0, 0.0, -300.0),
            start_airspeed_m_s: 77.0,
        }
    }
}

#[derive(Deserialize, Default)]
struct ContextDoc {
    #[serde(default)]
    ils: ContextIls,
    #[serde(default)]
    aircraft: ContextAircraft,
    #[serde(default)]
    sim: ContextSim,
}
#[derive(Deserialize, Default)]
struct ContextIls {
    threshold_ned_m: Option<[f64; 2]>,
    runway_heading_rad: Option<f64>,
}
#[derive(Deserialize, Default)]
struct ContextAircraft {
    span_m: Option<f64>,
    tail_arm_m: Option<f64>,
}
#[derive(Deserialize, Default)]
struct ContextSim {
    dt_s: Option<f64>,
    gust_rate_method: Option<GustRateMethod>,
}

impl AtmosphereContext {
    /// The defaults, with the keys of a scenario file that place and size the atmosphere
    /// taken from `text` where given: `ils.threshold_ned_m`, `ils.runway_heading_rad`,
    /// `aircraft.span_m`, `aircraft.tail_arm_m`, `sim.dt_s`, `sim.gust_rate_method` (so a
    /// cell placed along the runway lies where `squall run` puts it).
    pub fn from_scenario_toml(text: &str, origin: &str) -> Result<Self> {
        let doc: ContextDoc = toml::from_str(text).map_err(|e| super::config::toml_error(text, origin, &e))?;
        let mut c = Self::default();
        if let Some(t) = doc.ils.threshold_ned_m {
            require_within("ils.threshold_ned_m[0]", t[0], -1e6, 1e6, "within ±1000 km")?;
            require_within("ils.threshold_ned_m[1]", t[1], -1e6, 1e6, "within ±1000 km")?;
            c.runway.threshold_ned_m = t;
        }
        if let Some(h) = doc.ils.runway_heading_rad {
            require_within("ils.runway_heading_rad", h, -7.0, 7.0, "within ±2π rad")?;
            c.runway.runway_heading_rad = h;
        }
        let span = doc.aircraft.span_m.unwrap_or(2.0 * c.geometry.wing_point_offset_m());
        let tail = doc.aircraft.tail_arm_m.unwrap_or(c.geometry.tail_arm_m());
        require_within("aircraft.span_m", span, 1.0, 200.0, "within [1, 200] m")?;
        require_within("aircraft.tail_arm_m", tail, 0.5, 100.0, "within [0.5, 100] m")?;
        c.geometry = FourPointGeometry::new(0.0, span / 2.0, tail)?;
        if let Some(dt) = doc.sim.dt_s {
            require_within("sim.dt_s", dt, 1e-4, 1.0, "within [1e-4, 1] s")?;
            c.frame_dt_s = dt;
        }
        if let Some(m) = doc.sim.gust_rate_method {
            c.gust_rate_method = m;
        }
        Ok(c)
    }
}

/// The seed-independent part of an atmosphere: the continuous field (tables built), the
/// box plan and the checked configuration. Cheap to share: [`PreparedAtmosphere::instance`]
/// makes each seed's [`Atmosphere`] from it, the field shared through `Arc`.
pub struct PreparedAtmosphere {
    turbulence: Option<TurbulenceConfig>,
    gusts: Vec<crate::gust::DiscreteGust>,
    context: AtmosphereContext,
    field: Arc<dyn WindField>,
    mean_wind: Option<MeanWindProfile>,
    intensity: Option<Intensity>,
    box_plan: Option<Arc<BoxPlan>>,
    /// The downburst cells, for `intensity = "downburst"`.
    cells: Option<Arc<dyn WindField>>,
}

impl PreparedAtmosphere {
    /// Check `config` and build what does not depend on the seed. Grid paths resolve
    /// against `base_dir`. Errors name the key (`atmosphere.downburst[1]: radius_m …`).
    pub fn new(config: &AtmosphereConfig, context: AtmosphereContext, base_dir: &Path) -> Result<Self> {
        let mut terms: Vec<Arc<dyn WindField>> = Vec::new();
        let mut surface_wind = 8.0;
        let mut mean_wind = None;
        if let Some(m) = &config.mean_wind {
            require_within("atmosphere.mean_wind.speed_m_s", m.speed_m_s, 0.0, 50.0, "within [0, 50] m/s")?;
            require_within(
                "atmosphere.mean_wind.reference_height_m",
                m.reference_height_m,
                1.0,
                300.0,
                "within [1, 300] m",
            )?;
            let exponent = m.exponent.unwrap_or(crate::profile::counihan_exponent(0.03));
            require_within("atmosphere.mean_wind.exponent", exponent, 0.0, 1.0, "within [0, 1]")?;
            let from = m.from_direction_rad.unwrap_or(context.runway.runway_heading_rad);
            require_within("atmosphere.mean_wind.from_direction_rad", from, -7.0, 7.0, "within ±2π rad")?;
            let profile =
                MeanWindProfile::new(m.speed_m_s, m.reference_height_m, MeanWindLaw::PowerLaw { exponent }, from)?;
            terms.push(Arc::new(profile));
            mean_wind = Some(profile);
            surface_wind = m.speed_m_s.max(0.5);
        }
        let mut cells = FieldSum::new();
        for field in downburst_fields(&config.downburst, &context.runway)? {
            let cell: Arc<dyn WindField> = Arc::from(field);
            cells.push_shared(cell.clone());
            terms.push(cell);
        }
        let cells: Option<Arc<dyn WindField>> = if cells.is_empty() { None } else { Some(Arc::new(cells)) };
        if let Some(g) = &config.grid {
            let path = if g.path.is_absolute() { g.path.clone() } else { base_dir.join(&g.path) };
            let nc = path.extension().is_some_and(|e| e == "nc");
            let f: Box<dyn WindField> = match g.kind {
                GridKind::VerticalSection => {
                    let o = context.runway.point(g.origin_along_m, 0.0, 0.0);
                    let (o, tr) = ([o.x, o.y], context.runway.runway_heading_rad);
                    Box::new(if nc {
                        crate::downburst::grid::VerticalSection::read_netcdf(&path, o, tr)?
                    } else {
                        crate::downburst::grid::VerticalSection::read_csv(&path, o, tr)?
                    })
                }
                GridKind::Grid3d => Box::new(if nc {
                    crate::downburst::grid::Grid3d::read_netcdf(&path)?
                } else {
                    crate::downburst::grid::Grid3d::read_csv(&path)?
                }),
            };
            terms.push(Arc::from(f));
        }
        // one term is sampled directly, several through one flat sum
        let field: Arc<dyn WindField> = match terms.len() {
            0 => Arc::new(crate::field::Calm),
            1 => terms.remove(0),
            _ => Arc::new(terms.into_iter().fold(FieldSum::new(), |mut s, t| {
                s.push_shared(t);
                s
            })),
        };
        let (mut intensity, mut box_plan) = (None, None);
        if let Some(t) = &config.turbulence {
            if t.intensity == IntensityKind::Downburst && cells.is_none() {
                return Err(Error::Invalid(
                    "atmosphere.turbulence.intensity = \"downburst\" needs at least one [[atmosphere.downburst]]"
                        .into(),
                ));
            }
            intensity = Some(t.intensity(surface_wind)?);
            if matches!(t.model, TurbulenceKind::M3 | TurbulenceKind::M4) {
                let spec = BoxSpec {
                    n: t.box_points,
                    spacing_m: t.box_spacing_m,
                    sigma_m_s: 1.0,
                    length_scale_m: t.length_scale_m,
                    components: if t.model == TurbulenceKind::M3 {
                        BoxComponents::Uncorrelated
                    } else {
                        BoxComponents::Correlated
                    },
                    spectrum: t.box_spectrum,
                    low_wavenumber_correction: t.box_low_wavenumber_correction,
                };
                let plan = BoxPlan::new(spec).map_err(|e| Error::Invalid(format!("atmosphere.turbulence box: {e}")))?;
                box_plan = Some(Arc::new(plan));
            }
            t.settings(&context.geometry)?;
        }
        if !config.gust.is_empty() {
            crate::gust::DiscreteGusts::new(&config.gust).map_err(|e| Error::Invalid(format!("atmosphere.{e}")))?;
        }
        require_positive("frame_dt_s", context.frame_dt_s, "finite and > 0 s")?;
        Ok(Self {
            turbulence: config.turbulence,
            gusts: config.gust.clone(),
            context,
            field,
            mean_wind,
            intensity,
            box_plan,
            cells,
        })
    }

    /// The context the atmosphere was prepared for.
    pub fn context(&self) -> &AtmosphereContext {
        &self.context
    }

    /// The atmosphere of one run: every noise source drawn from its named stream of `seed`.
    pub fn instance(&self, seed: u64) -> Result<Atmosphere> {
        let ctx = &self.context;
        let four_point = FourPointModel::new(ctx.geometry, ctx.gust_rate_method);
        let mut atm = Atmosphere::new(self.field.clone(), four_point);
        if let (Some(t), Some(intensity)) = (&self.turbulence, self.intensity) {
            let h = (-ctx.start_position_ned_m.z).max(1.0);
            let dt = ctx.frame_dt_s;
            let kind = t.model;
            let source: Box<dyn super::FrameGustSource> = match (kind.yaw_gust(t.sdg_rotary), &self.box_plan) {
                (Some(yaw), _) => {
                    let settings = t.settings(&ctx.geometry)?;
                    let model = kind.build(intensity, settings, ctx.start_airspeed_m_s, h, dt, seed)?;
                    Box::new(TimeDomainGusts::new(model, yaw))
                }
                (None, Some(plan)) => {
                    let realised = Arc::new(plan.realise(crate::rng::child_seed(seed, "box/field")));
                    let field = HeightScaledBox {
                        field: BoxField::new(realised, ctx.start_position_ned_m)
                            .with_interpolation(t.box_interpolation),
                        profile: intensity,
                    };
                    // the box is frozen in the air: carried by the mean wind (Taylor's hypothesis)
                    let gusts = BoxGusts::new(field, ctx.geometry, t.kurtosis, t.patch_time_constant_s, dt, seed)?;
                    Box::new(match self.mean_wind {
                        Some(w) => gusts.carried_by(Box::new(w)),
                        None => gusts,
                    })
                }
                (None, None) => return Err(Error::Invalid("atmosphere.turbulence: a box model without a plan".into())),
            };
            let source = match (t.intensity, &self.cells) {
                (IntensityKind::Downburst, Some(cells)) => Box::new(super::ShearProducedGusts::new(
                    source,
                    cells.clone(),
                    intensity,
                    t.downburst_mixing_length_m,
                )?),
                (IntensityKind::Downburst, None) => {
                    return Err(Error::Invalid(
                        "atmosphere.turbulence.intensity = \"downburst\" needs at least one [[atmosphere.downburst]]"
                            .into(),
                    ));
                }
                _ => source,
            };
            atm = atm.with_source(source).with_source_profile(intensity);
        }
        if !self.gusts.is_empty() {
            let g =
                crate::gust::DiscreteGusts::new(&self.gusts).map_err(|e| Error::Invalid(format!("atmosphere.{e}")))?;
            atm = atm.with_source(Box::new(g));
        }
        Ok(atm)
    }
}

impl TurbulenceConfig {
    /// The time-domain settings of this turbulence for an aircraft of `geometry` (span
    /// twice the wing-point offset), checked.
    pub fn settings(&self, geometry: &FourPointGeometry) -> Result<TimeDomainSettings> {
        let s = TimeDomainSettings {
            span_m: 2.0 * geometry.wing_point_offset_m(),
            tail_arm_m: geometry.tail_arm_m(),
            kurtosis: self.kurtosis,
            patch_time_constant_s: self.patch_time_constant_s,
            pitch_gust: self.pitch_gust,
            von_karman_filter: self.von_karman_filter,
            sdg_rotary: self.sdg_rotary,
            ..Default::default()
        };
        s.validate().map_err(|e| Error::Invalid(format!("atmosphere.turbulence: {e}")))?;
        Ok(s)
    }
}

/// One `[[atmosphere.downburst]]` as a field (through its table unless `lookup_table =
/// false`), placed along `runway` or in F_E.
pub fn downburst_field(d: &DownburstConfig, runway: &RunwayFrame) -> Result<Box<dyn WindField>> {
    let cell = downburst_cell(d, runway)?;
    Ok(if d.lookup_table { Box::new(CellTable::build_default(&cell)?) } else { Box::new(cell) })
}

/// The downbursts of a scenario as fields, their tables' memory checked together first: the
/// sum of every table's bytes against the memory available (cgroup limits included), so
/// that many tabulated cells are refused before any is built. Errors name the downburst
/// (`atmosphere.downburst[1]: …`) or the tables' total.
pub fn downburst_fields(ds: &[DownburstConfig], runway: &RunwayFrame) -> Result<Vec<Box<dyn WindField>>> {
    let named = |i: usize| move |e: Error| Error::Invalid(format!("atmosphere.downburst[{i}]: {e}"));
    let cells = ds
        .iter()
        .enumerate()
        .map(|(i, d)| downburst_cell(d, runway).map_err(named(i)))
        .collect::<Result<Vec<DownburstCell>>>()?;
    let tables: Vec<usize> = (0..ds.len()).filter(|&i| ds[i].lookup_table).collect();
    let mut need = 0u64;
    for &i in &tables {
        need = need.saturating_add(CellTable::default_bytes(&cells[i]).map_err(named(i))?);
    }
    crate::limits::check_memory(&format!("the scenario's {} downburst lookup tables", tables.len()), need)?;
    cells
        .into_iter()
        .zip(ds)
        .enumerate()
        .map(|(i, (cell, d))| -> Result<Box<dyn WindField>> {
            Ok(if d.lookup_table {
                Box::new(CellTable::build_default(&cell).map_err(named(i))?)
            } else {
                Box::new(cell)
            })
        })
        .collect()
}

/// The rings of one `[[atmosphere.downburst]]` and their centre.
fn downburst_cell(d: &DownburstConfig, runway: &RunwayFrame) -> Result<DownburstCell> {
    require_positive("radius_m", d.radius_m, "finite and > 0 m")?;
    let core_radius = d.core_radius_m.unwrap_or(crate::downburst::FIT_CORE_FRACTION * d.radius_m.min(d.height_m));
    let rings = match d.model {
        RingModel::SingleRing => {
            vec![VortexRing::new(d.radius_m, d.height_m, d.circulation_m2_s, d.core, core_radius)?]
        }
        RingModel::TripleRing => triple_ring(d.radius_m, d.height_m, d.circulation_m2_s, d.core, core_radius)?,
    };
    let centre = match (d.centre_along_m, d.centre_cross_m, d.centre_north_m, d.centre_east_m) {
        (Some(along), cross, None, None) => {
            require_within("centre_along_m", along, -1e5, 1e5, "within ±100 km")?;
            let cross = cross.unwrap_or(0.0);
            require_within("centre_cross_m", cross, -1e5, 1e5, "within ±100 km")?;
            let c = runway.point(along, cross, 0.0);
            [c.x, c.y]
        }
        (None, None, Some(north), Some(east)) => {
            require_within("centre_north_m", north, -1e5, 1e5, "within ±100 km")?;
            require_within("centre_east_m", east, -1e5, 1e5, "within ±100 km")?;
            [north, east]
        }
        _ => {
            return Err(Error::Invalid(
                "a downburst is placed by centre_along_m (and centre_cross_m) along the runway, or by centre_north_m \
                 and centre_east_m in F_E: give one pair"
                    .into(),
            ));
        }
    };
    DownburstCell::new(rings, centre)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::config::DownburstConfig;

    /// A downburst placed in F_E by `centre_north_m`/`centre_east_m` is the same field as
    /// one placed along the runway at the point those coordinates name; mixing the two
    /// placements is an error naming both.
    #[test]
    fn downbursts_are_placed_along_the_runway_or_in_f_e() {
        let runway = RunwayFrame { threshold_ned_m: [150.0, -40.0], runway_heading_rad: 0.6 };
        let base = "model = \"single-ring\"\nradius_m = 1000.0\nheight_m = 500.0\ncirculation_m2_s = 25000.0\n\
                    lookup_table = false\n";
        let along: DownburstConfig =
            toml::from_str(&format!("{base}centre_along_m = -3500.0\ncentre_cross_m = 200.0\n")).unwrap();
        let c = runway.point(-3500.0, 200.0, 0.0);
        let fe: DownburstConfig =
            toml::from_str(&format!("{base}centre_north_m = {}\ncentre_east_m = {}\n", c.x, c.y)).unwrap();
        let (a, b) = (downburst_field(&along, &runway).unwrap(), downburst_field(&fe, &runway).unwrap());
        for p in [Vec3::new(-3000.0, 100.0, -200.0), Vec3::new(-5000.0, -400.0, -50.0)] {
            assert_eq!(a.sample(p, 0.0).wind_ned_m_s, b.sample(p, 0.0).wind_ned_m_s);
        }
        let mixed: DownburstConfig =
            toml::from_str(&format!("{base}centre_along_m = -3500.0\ncentre_north_m = 0.0\ncentre_east_m = 0.0\n"))
                .unwrap();
        let e = downburst_field(&mixed, &runway).err().unwrap().to_string();
        assert!(e.contains("centre_along_m") && e.contains("centre_north_m"), "{e}");
    }
}
