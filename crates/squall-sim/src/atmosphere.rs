//! The per-frame atmosphere of a run: the gust sources stepped once a frame (time-domain
//! M1/M2/MIL models, an M3/M4 box sampled at the four points, discrete gusts) and the
//! continuous field sampled at every integrator stage (mean wind, downbursts, grids).

use crate::aircraft::AircraftData;
use crate::eom::FrameGusts;
use crate::scenario::{
    AtmosphereConfig, DownburstConfig, GridKind, IntensityKind, RingModel, TurbulenceConfig, TurbulenceKind,
};
use crate::sim::SimSettings;
use crate::task::IlsGeometry;
use squall::coupling::{AircraftKinematics, GustRates};
use squall::downburst::{CellTable, DownburstCell, VortexRing, triple_ring};
use squall::error::{Error, Result, require_positive, require_within};
use squall::field::{FieldSum, Vec3, WindField};
use squall::field3d::{BoxComponents, BoxField, BoxGusts, BoxPlan, BoxSpec, HeightScaledBox};
use squall::profile::{Esdu85020, MeanWindLaw, MeanWindProfile, MilF8785c, Severity, SpectrumForm, TurbulenceScales};
use squall::turbulence::{GustSample, Intensity, TimeDomainKind, TimeDomainSettings, TurbulenceModel};
use std::path::Path;
use std::sync::Arc;

/// A source of per-frame gusts (module docs, step 1).
pub trait GustSource: Send {
    /// Advance by `dt_s` at the aircraft state `kin` (time `t_s`, airspeed, height above
    /// ground) and return the gusts to hold over the frame.
    fn step(&mut self, kin: &AircraftKinematics, airspeed_m_s: f64, height_m: f64, t_s: f64, dt_s: f64) -> FrameGusts;

    /// The first error the source has met (a filter retune that failed), if any: the run
    /// stops with it rather than fly on with a filter it could not retune.
    fn error(&self) -> Option<String> {
        None
    }
}

/// A time-domain model (M1, M2, MIL Dryden / von Kármán) as a gust source: u, v, w are
/// body-axis gusts; p, q are p_G, q_G; the single r is used for both r1_G and r2_G.
pub struct TimeDomainGusts(pub Box<dyn TurbulenceModel>);

/// Map a time-domain sample to frame gusts.
pub fn frame_gusts_from(g: &GustSample) -> FrameGusts {
    FrameGusts {
        wind_body_m_s: Vec3::new(g.u_m_s, g.v_m_s, g.w_m_s),
        rates: GustRates { p_g_rad_s: g.p_rad_s, q_g_rad_s: g.q_rad_s, r1_g_rad_s: g.r_rad_s, r2_g_rad_s: g.r_rad_s },
    }
}

impl GustSource for TimeDomainGusts {
    fn step(&mut self, _: &AircraftKinematics, airspeed_m_s: f64, height_m: f64, _: f64, dt_s: f64) -> FrameGusts {
        frame_gusts_from(&self.0.step(airspeed_m_s, height_m.max(0.0), dt_s))
    }

    fn error(&self) -> Option<String> {
        self.0.error().map(|e| e.to_string())
    }
}

impl<F: WindField> GustSource for squall::field3d::BoxGusts<F> {
    fn step(&mut self, kin: &AircraftKinematics, _: f64, _: f64, t_s: f64, dt_s: f64) -> FrameGusts {
        let s = squall::field3d::BoxGusts::step(self, kin, t_s, dt_s);
        FrameGusts {
            wind_body_m_s: Vec3::from(s.wind_body_m_s),
            rates: GustRates {
                p_g_rad_s: s.p_g_rad_s,
                q_g_rad_s: s.q_g_rad_s,
                r1_g_rad_s: s.r1_g_rad_s,
                r2_g_rad_s: s.r2_g_rad_s,
            },
        }
    }
}

/// The atmosphere of a run.
pub struct Atmosphere {
    /// The continuous field sampled at every integrator stage.
    pub field: Box<dyn WindField>,
    /// Per-frame gusts, if any.
    pub gusts: Option<Box<dyn GustSource>>,
    /// The intensity profile the gusts were built for (σ_u, σ_v, σ_w against height), for
    /// the runs' statistics of the turbulence actually flown against the intended one.
    pub turbulence_profile: Option<squall::turbulence::Intensity>,
    /// Discrete gusts, added to the per-frame gusts.
    pub discrete: Option<squall::gust::DiscreteGusts>,
}

impl AtmosphereConfig {
    /// Build the fields and gust source.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &self,
        ils: &IlsGeometry,
        aircraft: &AircraftData,
        sim: &SimSettings,
        seed: u64,
        start_ned_m: Vec3,
        start_airspeed_m_s: f64,
        base_dir: &Path,
    ) -> Result<Atmosphere> {
        let mut field = FieldSum::new();
        let mut surface_wind = 8.0;
        let mut mean_profile = None;
        if let Some(m) = &self.mean_wind {
            require_within("atmosphere.mean_wind.speed_m_s", m.speed_m_s, 0.0, 50.0, "within [0, 50] m/s")?;
            require_within(
                "atmosphere.mean_wind.reference_height_m",
                m.reference_height_m,
                1.0,
                300.0,
                "within [1, 300] m",
            )?;
            let exponent = m.exponent.unwrap_or(squall::profile::counihan_exponent(0.03));
            require_within("atmosphere.mean_wind.exponent", exponent, 0.0, 1.0, "within [0, 1]")?;
            let from = m.from_direction_rad.unwrap_or(ils.runway_heading_rad);
            require_within("atmosphere.mean_wind.from_direction_rad", from, -7.0, 7.0, "within ±2π rad")?;
            let profile =
                MeanWindProfile::new(m.speed_m_s, m.reference_height_m, MeanWindLaw::PowerLaw { exponent }, from)?;
            field.push(Box::new(profile));
            mean_profile = Some(profile);
            surface_wind = m.speed_m_s.max(0.5);
        }
        for (i, d) in self.downburst.iter().enumerate() {
            field.push(downburst_field(d, ils).map_err(|e| Error::Invalid(format!("atmosphere.downburst[{i}]: {e}")))?);
        }
        if let Some(g) = &self.grid {
            let path = if g.path.is_absolute() { g.path.clone() } else { base_dir.join(&g.path) };
            let nc = path.extension().is_some_and(|e| e == "nc");
            let f: Box<dyn WindField> = match g.kind {
                GridKind::VerticalSection => {
                    let o = ils.point(g.origin_along_m, 0.0, 0.0);
                    let (o, tr) = ([o.x, o.y], ils.runway_heading_rad);
                    Box::new(if nc {
                        squall::downburst::grid::VerticalSection::read_netcdf(&path, o, tr)?
                    } else {
                        squall::downburst::grid::VerticalSection::read_csv(&path, o, tr)?
                    })
                }
                GridKind::Grid3d => Box::new(if nc {
                    squall::downburst::grid::Grid3d::read_netcdf(&path)?
                } else {
                    squall::downburst::grid::Grid3d::read_csv(&path)?
                }),
            };
            field.push(f);
        }
        let gusts = match &self.turbulence {
            None => None,
            Some(t) => Some(turbulence_source(
                t,
                aircraft,
                sim,
                seed,
                (start_ned_m, start_airspeed_m_s),
                MeanWind { profile: mean_profile, surface_speed_m_s: surface_wind },
            )?),
        };
        let field: Box<dyn WindField> = if field.is_empty() { Box::new(squall::field::Calm) } else { Box::new(field) };
        let turbulence_profile = match &self.turbulence {
            Some(t) => Some(t.intensity(surface_wind)?),
            None => None,
        };
        let discrete = if self.gust.is_empty() {
            None
        } else {
            Some(squall::gust::DiscreteGusts::new(&self.gust).map_err(|e| Error::Invalid(format!("atmosphere.{e}")))?)
        };
        Ok(Atmosphere { field, gusts, turbulence_profile, discrete })
    }
}

pub(crate) fn downburst_field(d: &DownburstConfig, ils: &IlsGeometry) -> Result<Box<dyn WindField>> {
    require_positive("radius_m", d.radius_m, "finite and > 0 m")?;
    let core_radius = d.core_radius_m.unwrap_or(squall::downburst::fit::FIT_CORE_FRACTION * d.radius_m.min(d.height_m));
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
            let c = ils.point(along, cross, 0.0);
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
    let cell = DownburstCell::new(rings, centre)?;
    Ok(if d.lookup_table { Box::new(CellTable::build_default(&cell)?) } else { Box::new(cell) })
}

impl TurbulenceConfig {
    /// The time-domain model of `model`, `None` for the boxes (M3, M4).
    pub fn time_domain_kind(&self) -> Option<TimeDomainKind> {
        match self.model {
            TurbulenceKind::M1 => Some(TimeDomainKind::M1),
            TurbulenceKind::M2 => Some(TimeDomainKind::Sdg),
            TurbulenceKind::Dryden => Some(TimeDomainKind::Dryden),
            TurbulenceKind::VonKarman => Some(TimeDomainKind::VonKarman),
            TurbulenceKind::M3 | TurbulenceKind::M4 => None,
        }
    }

    /// The MIL-F-8785C spectral form whose length scales this model uses — the form
    /// follows the model: [`TimeDomainKind::spectrum_form`] for the time-domain models
    /// (the rule `squall turbulence` uses too), the box spectrum for M3/M4 (von Kármán
    /// unless `box_spectrum = "dryden"`).
    pub fn spectrum_form(&self) -> SpectrumForm {
        match self.time_domain_kind() {
            Some(k) => k.spectrum_form(),
            None => self.box_spectrum.spectrum_form(),
        }
    }

    /// The intensity and scale source, with `surface_wind_m_s` at 10 m for ESDU 85020.
    pub fn intensity(&self, surface_wind_m_s: f64) -> Result<Intensity> {
        let form = self.spectrum_form();
        Ok(match self.intensity {
            IntensityKind::Esdu => Intensity::Esdu(Esdu85020::new(0.03, surface_wind_m_s, 10.0, 43.7f64.to_radians())?),
            IntensityKind::MilLight => Intensity::Mil(MilF8785c::new(Severity::Light, form)),
            IntensityKind::MilModerate => Intensity::Mil(MilF8785c::new(Severity::Moderate, form)),
            IntensityKind::MilSevere => Intensity::Mil(MilF8785c::new(Severity::Severe, form)),
            IntensityKind::Fixed => Intensity::Fixed(TurbulenceScales::isotropic(self.sigma_m_s, self.length_scale_m)?),
        })
    }
}

/// The mean wind as the turbulence needs it: the profile that carries a box, and the
/// surface speed that sets the ESDU intensities.
struct MeanWind {
    profile: Option<MeanWindProfile>,
    surface_speed_m_s: f64,
}

fn turbulence_source(
    t: &TurbulenceConfig,
    aircraft: &AircraftData,
    sim: &SimSettings,
    seed: u64,
    (start, v0): (Vec3, f64),
    mean_wind: MeanWind,
) -> Result<Box<dyn GustSource>> {
    let intensity = t.intensity(mean_wind.surface_speed_m_s)?;
    let settings = TimeDomainSettings {
        span_m: aircraft.span_m,
        tail_arm_m: aircraft.tail_arm_m,
        kurtosis: t.kurtosis,
        patch_time_constant_s: t.patch_time_constant_s,
        pitch_gust: t.pitch_gust,
        von_karman_filter: t.von_karman_filter,
        sdg_rotary: t.sdg_rotary,
        ..Default::default()
    };
    settings.validate().map_err(|e| Error::Invalid(format!("atmosphere.turbulence: {e}")))?;
    let h = (-start.z).max(1.0);
    let dt = sim.dt_s;
    Ok(match t.model {
        TurbulenceKind::M1 | TurbulenceKind::M2 | TurbulenceKind::Dryden | TurbulenceKind::VonKarman => {
            let kind = t.time_domain_kind().ok_or_else(|| Error::Invalid("not a time-domain model".into()))?;
            Box::new(TimeDomainGusts(kind.build(intensity, settings, v0, h, dt, seed)?))
        }
        TurbulenceKind::M3 | TurbulenceKind::M4 => {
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
            let b = BoxPlan::new(spec).map_err(|e| Error::Invalid(format!("atmosphere.turbulence box: {e}")))?;
            let realised = Arc::new(b.realise(squall::rng::child_seed(seed, "box/field")));
            let field = HeightScaledBox {
                field: BoxField::new(realised, start).with_interpolation(t.box_interpolation),
                profile: intensity,
            };
            let geometry = squall::coupling::FourPointGeometry::new(0.0, aircraft.span_m / 2.0, aircraft.tail_arm_m)?;
            // the box is frozen in the air: carried by the mean wind (Taylor's hypothesis)
            let gusts = BoxGusts::new(field, geometry, t.kurtosis, t.patch_time_constant_s, dt, seed)?;
            Box::new(match mean_wind.profile {
                Some(w) => gusts.carried_by(Box::new(w)),
                None => gusts,
            })
        }
    })
}
