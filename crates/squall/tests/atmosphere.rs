//! `squall::atmosphere`: one object from the `[atmosphere]` section to the `Disturbance`.
//! Determinism and seed independence of the preparation, the frame-source conventions
//! (dt = 0 samples without advancing, r1_G/r2_G as each model defines them), errors for bad
//! input, and turbulence inside a downburst stronger than outside it.

use squall::atmosphere::{
    Atmosphere, AtmosphereContext, FiniteStep, PreparedAtmosphere, StepInputError, TrajectoryPoint,
    config::AtmosphereConfig,
};
use std::path::Path;

fn atmosphere(section: &str, seed: u64) -> Atmosphere {
    Atmosphere::from_scenario_toml(&format!("name = \"t\"\n{section}"), "test.toml", Path::new("."), seed).unwrap()
}

fn point(t: f64) -> TrajectoryPoint {
    TrajectoryPoint {
        t_s: t,
        position_ned_m: [-9000.0 + 77.0 * t, 10.0, -470.0 + 4.0 * t],
        velocity_ned_m_s: [77.0, 0.0, 4.0],
        euler_rad: [0.01, 0.03, 0.0],
    }
}

/// The rows of `n` frames at 100 Hz.
fn fly(atm: &mut Atmosphere, n: usize) -> Vec<[f64; 14]> {
    (0..n).map(|k| atm.step_point(&point(k as f64 * 0.01), if k == 0 { 0.0 } else { 0.01 }).unwrap().values()).collect()
}

const M1: &str =
    "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n[atmosphere.turbulence]\nmodel = \"m1\"\n";

#[test]
fn the_same_seed_gives_the_same_bits_and_the_preparation_is_shared() {
    let a = fly(&mut atmosphere(M1, 7), 2000);
    let b = fly(&mut atmosphere(M1, 7), 2000);
    assert_eq!(a, b);
    let c = fly(&mut atmosphere(M1, 8), 2000);
    assert_ne!(a, c);
    // one preparation, several seeds: the same as building each from the text
    let text = format!("name = \"t\"\n{M1}");
    let config = AtmosphereConfig::from_scenario_toml(&text, "t").unwrap();
    let prepared = PreparedAtmosphere::new(&config, AtmosphereContext::default(), Path::new(".")).unwrap();
    assert_eq!(fly(&mut prepared.instance(7).unwrap(), 2000), a);
    assert_eq!(fly(&mut prepared.instance(8).unwrap(), 2000), c);
}

#[test]
fn a_zero_step_samples_without_advancing() {
    let mut atm = atmosphere(M1, 1);
    fly(&mut atm, 100);
    let p = point(1.0);
    let x = atm.step_point(&p, 0.0).unwrap();
    let y = atm.step_point(&p, 0.0).unwrap();
    assert_eq!(x, y);
    let z = atm.step_point(&p, 0.01).unwrap();
    assert_ne!(x, z);
    // the box with σ(t) (kurtosis 5): zero steps interleaved change nothing that follows
    let m4 = "[atmosphere.turbulence]\nmodel = \"m4\"\nbox_points = [256, 32, 32]\n";
    let plain = fly(&mut atmosphere(m4, 2), 400);
    let mut atm = atmosphere(m4, 2);
    let mut interleaved = Vec::new();
    for k in 0..400 {
        let p = point(k as f64 * 0.01);
        if k % 7 == 3 {
            let held = atm.step_point(&p, 0.0).unwrap().values();
            assert!(held.iter().all(|v| v.is_finite()));
        }
        interleaved.push(atm.step_point(&p, if k == 0 { 0.0 } else { 0.01 }).unwrap().values());
    }
    assert_eq!(plain, interleaved);
}

/// M1's yaw gust is r1_G (filtered from the u source), the MIL Dryden model's is MIL's
/// r_g = ∂v/∂x = r2_G: the other stays zero. The box gives both.
#[test]
fn time_domain_yaw_gusts_go_to_r1_or_r2_as_the_model_defines_them() {
    let rms = |rows: &[[f64; 14]], c: usize| (rows.iter().map(|r| r[c] * r[c]).sum::<f64>() / rows.len() as f64).sqrt();
    // without a mean wind, whose gradient in body axes would add a trace of r2 from the field
    let m1 = fly(&mut atmosphere("[atmosphere.turbulence]\nmodel = \"m1\"\n", 1), 5000);
    assert!(rms(&m1, 8) > 1e-4 && rms(&m1, 9) == 0.0, "M1 r1 {} r2 {}", rms(&m1, 8), rms(&m1, 9));
    let dryden =
        fly(&mut atmosphere("[atmosphere.turbulence]\nmodel = \"dryden\"\nintensity = \"mil-moderate\"\n", 1), 5000);
    assert!(rms(&dryden, 8) == 0.0 && rms(&dryden, 9) > 1e-4);
    let m4 = fly(
        &mut atmosphere(
            "[atmosphere.turbulence]\nmodel = \"m4\"\nbox_points = [256, 32, 32]\nbox_low_wavenumber_correction = \"off\"\n",
            1,
        ),
        3000,
    );
    assert!(rms(&m4, 8) > 1e-4 && rms(&m4, 9) > 1e-4);
}

#[test]
fn a_checked_step_is_step_point_bit_for_bit_and_the_checks_classify_bad_input() {
    let (mut a, mut b) = (atmosphere(M1, 3), atmosphere(M1, 3));
    for k in 0..300 {
        let (p, dt) = (point(k as f64 * 0.01), if k == 0 { 0.0 } else { 0.01 });
        let x = a.step_point(&p, dt).unwrap().values();
        let y = b.step_finite(&FiniteStep::new(p, dt).unwrap()).unwrap().values();
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "frame {k}");
    }
    let mut p = point(0.0);
    p.euler_rad[2] = f64::INFINITY;
    assert_eq!(FiniteStep::new(p, 0.01), Err(StepInputError::NonFinite));
    assert_eq!(FiniteStep::new(point(0.0), f64::NAN), Err(StepInputError::NonFinite));
    // A non-finite field is reported before a negative step.
    assert_eq!(FiniteStep::new(p, -0.01), Err(StepInputError::NonFinite));
    assert_eq!(FiniteStep::new(point(0.0), -0.01), Err(StepInputError::NegativeStep));
    let ok = FiniteStep::new(point(1.0), 0.01).unwrap();
    assert_eq!((ok.point(), ok.dt_s()), (&point(1.0), 0.01));
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let mut atm = atmosphere(M1, 1);
    let mut p = point(0.0);
    p.velocity_ned_m_s[0] = f64::NAN;
    assert!(atm.step_point(&p, 0.0).unwrap_err().to_string().contains("not finite"));
    assert!(atm.step_point(&point(0.0), -0.01).unwrap_err().to_string().contains("dt_s"));
    let e = Atmosphere::from_scenario_toml(
        "[atmosphere.turbulence]\nmodel = \"m1\"\nkurtosis_x = 5\n",
        "s.toml",
        Path::new("."),
        1,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("s.toml") && e.contains("kurtosis_x") && e.contains("line 3"), "{e}");
    let e = Atmosphere::from_scenario_toml(
        "[atmosphere.turbulence]\nmodel = \"m1\"\nintensity = \"downburst\"\n",
        "s.toml",
        Path::new("."),
        1,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("needs at least one [[atmosphere.downburst]]"), "{e}");
}

/// With `intensity = "downburst"` an aircraft crossing the SR1 cell at 300 m, 2 km either
/// side of its axis, meets turbulence measurably stronger than on the same flight (same
/// seed, same airspeed through the air) 20 km away, where the cell's shear is negligible.
#[test]
fn turbulence_inside_a_downburst_is_stronger_than_outside() {
    let cell = "[[atmosphere.downburst]]\nmodel = \"single-ring\"\ncirculation_m2_s = 26586.3\nradius_m = 1181.76\n\
                height_m = 843.45\ncore = \"lamb-oseen\"\nlookup_table = false\n";
    let turbulence = "[atmosphere.turbulence]\nmodel = \"m1\"\nintensity = \"downburst\"\nkurtosis = 3.0\n";
    let n = 5200; // 52 s at 77 m/s: x from −2000 m to +2000 m
    let run = |north: f64| {
        let mean_only = atmosphere(&format!("{cell}centre_north_m = {north}\ncentre_east_m = 0.0\n"), 3);
        let mut atm = atmosphere(&format!("{turbulence}{cell}centre_north_m = {north}\ncentre_east_m = 0.0\n"), 3);
        let mut s = 0.0;
        for k in 0..n {
            let t = k as f64 * 0.01;
            let p = [-2000.0 + 77.0 * t, 0.0, -300.0];
            // fly at 77 m/s through the air whatever the cell's wind, so the filters see the same airspeed
            let w = mean_only.field().sample(squall::field::Vec3::from(p), t).wind_ned_m_s;
            let pt = TrajectoryPoint {
                t_s: t,
                position_ned_m: p,
                velocity_ned_m_s: [77.0 + w.x, w.y, w.z],
                euler_rad: [0.0; 3],
            };
            let r = atm.step_point(&pt, if k == 0 { 0.0 } else { 0.01 }).unwrap();
            s += (r.wind_ned_m_s[2] - w.z).powi(2);
        }
        s / n as f64
    };
    let (inside, outside) = (run(0.0), run(-20_000.0));
    eprintln!("σ_w² of the turbulence inside {inside:.3}, 20 km away {outside:.3} (m/s)²");
    assert!(inside > 1.5 * outside, "σ_w² inside {inside:.3}, outside {outside:.3} (m/s)²");
}

/// The scaling follows its law, checked with the strain rate from central differences of
/// the cell's velocity (not its analytic gradient): σ_c' / σ_c = √(1 + (c_σ ℓ S)²/σ_c²),
/// ℓ = 1/(1/(κh) + 1/λ).
#[test]
fn the_shear_scaling_follows_the_k_epsilon_law() {
    use squall::atmosphere::{FrameGustSource, FrameGusts, FrameInput, ShearProducedGusts};
    use squall::coupling::{AircraftKinematics, GustRates};
    use squall::field::{Mat3, Vec3, WindField};
    use squall::profile::TurbulenceProfile;
    struct Unit;
    impl FrameGustSource for Unit {
        fn step(&mut self, _: &FrameInput<'_>) -> FrameGusts {
            FrameGusts {
                wind_body_m_s: Vec3::new(1.0, 1.0, 1.0),
                rates: GustRates { p_g_rad_s: 1.0, q_g_rad_s: 1.0, r1_g_rad_s: 1.0, r2_g_rad_s: 1.0 },
            }
        }
    }
    let ring =
        squall::downburst::VortexRing::new(1181.76, 843.45, 26586.3, squall::downburst::CoreModel::LambOseen, 118.0)
            .unwrap();
    let cell: std::sync::Arc<dyn WindField> =
        std::sync::Arc::new(squall::downburst::DownburstCell::new(vec![ring], [0.0, 0.0]).unwrap());
    let ambient = squall::turbulence::Intensity::Esdu(
        squall::profile::Esdu85020::new(0.03, 8.0, 10.0, 43.7f64.to_radians()).unwrap(),
    );
    let lambda = 30.0;
    let mut src = ShearProducedGusts::new(Box::new(Unit), cell.clone(), ambient, lambda).unwrap();
    let mut largest = 0.0f64;
    for (x, y, h) in [(-1000.0, 0.0, 300.0), (-500.0, 200.0, 60.0), (0.0, 0.0, 800.0), (-1100.0, 0.0, 700.0)] {
        let p = Vec3::new(x, y, -h);
        let d = 0.5;
        let mut g = Mat3::zeros();
        for j in 0..3 {
            let mut e = Vec3::zeros();
            e[j] = d;
            let diff = (cell.sample(p + e, 0.0).wind_ned_m_s - cell.sample(p - e, 0.0).wind_ned_m_s) / (2.0 * d);
            g.set_column(j, &diff);
        }
        let sym = 0.5 * (g + g.transpose());
        let strain = (2.0 * sym.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let ell = 1.0 / (1.0 / (0.4 * h) + 1.0 / lambda);
        let sigma_s = 1.4907119849998598 * ell * strain;
        let amb = ambient.at_height(h).sigmas_m_s();
        let kin = AircraftKinematics {
            position_ned_m: p,
            velocity_ned_m_s: Vec3::new(77.0, 0.0, 0.0),
            dcm_ned_to_body: Mat3::identity(),
            body_rates_rad_s: Vec3::zeros(),
        };
        let out = src.step(&FrameInput { kinematics: &kin, airspeed_m_s: 77.0, height_m: h, t_s: 0.0, dt_s: 0.01 });
        for (c, got) in [out.wind_body_m_s.x, out.wind_body_m_s.y, out.wind_body_m_s.z].into_iter().enumerate() {
            let want = (1.0 + (sigma_s / amb[c]).powi(2)).sqrt();
            // central differences over ±0.5 m: truncation ~1e-5 relative 140 m from the core
            assert!((got - want).abs() < 1e-4 * want, "({x}, {y}, {h}) component {c}: {got} vs {want}");
        }
        assert_eq!(out.rates.p_g_rad_s, out.wind_body_m_s.z);
        assert_eq!(out.rates.r1_g_rad_s, out.wind_body_m_s.x);
        assert_eq!(out.rates.r2_g_rad_s, out.wind_body_m_s.y);
        largest = largest.max(out.wind_body_m_s.z);
    }
    assert!(largest > 1.3, "the cell should matter somewhere on these points: largest factor {largest}");
}

/// `wind_body_m_s` (an integrator stage's wind) is `at`'s `W_B` bit for bit, with the
/// four-point model and with the gradient method, for a tabulated triple ring, a mean wind
/// and held M1 gusts, at states with body rates (a 300 m core keeps the table small: the
/// identity does not depend on the table's resolution).
#[test]
fn the_stage_wind_is_the_disturbances_wind_bit_for_bit() {
    use squall::coupling::GustRateMethod;
    let section = "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n\
                   [atmosphere.turbulence]\nmodel = \"m1\"\nkurtosis = 5.0\n\
                   [[atmosphere.downburst]]\nmodel = \"triple-ring\"\ncirculation_m2_s = 45907.0\n\
                   radius_m = 2525.48\nheight_m = 986.30\ncentre_north_m = -5000.0\ncentre_east_m = 300.0\n\
                   core_radius_m = 300.0\n";
    let config = AtmosphereConfig::from_scenario_toml(&format!("name = \"t\"\n{section}"), "t").unwrap();
    for method in [GustRateMethod::FourPoint, GustRateMethod::Gradient] {
        let context = AtmosphereContext { gust_rate_method: method, ..AtmosphereContext::default() };
        let mut atm = PreparedAtmosphere::new(&config, context, Path::new(".")).unwrap().instance(4).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut held = 0.0_f64;
        for k in 0..300 {
            let t = k as f64 * 0.05;
            atm.step_point(&point(t), if k == 0 { 0.0 } else { 0.05 }).unwrap();
            let mut kin = point(t + 0.005).kinematics();
            kin.body_rates_rad_s = squall::field::Vec3::new(0.02, -0.01, 0.005 * (k as f64).sin());
            let d = atm.at(&kin, t + 0.005);
            let w = atm.wind_body_m_s(&kin, t + 0.005);
            assert_eq!(bits(w.as_slice()), bits(d.wind_body_m_s.as_slice()), "{method:?}, t = {t}");
            held = held.max(atm.frame_gusts().wind_body_m_s.norm());
        }
        assert!(held > 0.1, "the held M1 gusts should be part of the wind: largest {held} m/s");
    }
}

/// The frame-start tangent (the field's c.g. sample at the last step) gives `W_B` bit for
/// bit at its own point and time, and within 1e-5 m/s of a new sample over the metre and
/// the 10 ms of one RK4 frame (the TR1 ring with a 300 m core and a mean wind; before the
/// first step there is no tangent).
#[test]
fn the_frame_tangent_is_the_fields_wind_near_the_frame_start() {
    let section = "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n\
                   [atmosphere.turbulence]\nmodel = \"m1\"\n\
                   [[atmosphere.downburst]]\nmodel = \"triple-ring\"\ncirculation_m2_s = 45907.0\n\
                   radius_m = 2525.48\nheight_m = 986.30\ncentre_north_m = -5000.0\ncentre_east_m = 300.0\n\
                   core_radius_m = 300.0\n";
    let config = AtmosphereConfig::from_scenario_toml(&format!("name = \"t\"\n{section}"), "t").unwrap();
    let mut atm =
        PreparedAtmosphere::new(&config, AtmosphereContext::default(), Path::new(".")).unwrap().instance(4).unwrap();
    assert!(atm.frame_tangent().is_none());
    let bits = |v: &squall::field::Vec3| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut largest = 0.0_f64;
    for k in 0..300 {
        let t = k as f64 * 0.05;
        let p = point(t);
        atm.step_point(&p, if k == 0 { 0.0 } else { 0.05 }).unwrap();
        let tangent = atm.frame_tangent().unwrap();
        let kin = p.kinematics();
        assert_eq!(bits(&atm.wind_body_m_s_from(&tangent, &kin, t)), bits(&atm.wind_body_m_s(&kin, t)), "t = {t}");
        for (dt, dp) in [(0.005, [0.4, 0.02, -0.02]), (0.01, [0.8, -0.05, 0.04])] {
            let mut near = kin;
            near.position_ned_m += squall::field::Vec3::from(dp);
            let err = (atm.wind_body_m_s_from(&tangent, &near, t + dt) - atm.wind_body_m_s(&near, t + dt)).norm();
            largest = largest.max(err);
        }
    }
    assert!(largest < 1e-5, "the tangent is {largest} m/s from the field over one frame");
    assert!(largest > 0.0, "the field should vary along the path");
}

/// Many tabulated downbursts are refused together before any table is built: cells whose
/// default tables take 864 MB each (R 1000 m, h 500 m, a 4 m Lamb–Oseen core: spacing 4/3 m
/// over 4000 × 1500 m), more of them than the memory holds (40 here, 34 GB); the error names
/// the tables and both sizes at once, where each table used to be built in turn until the
/// memory ran out. Without lookup tables the same cells are fine.
#[test]
fn downburst_tables_are_checked_against_memory_before_they_are_built() {
    let ring = |table: bool| {
        format!(
            "[[atmosphere.downburst]]\nmodel = \"single-ring\"\ncirculation_m2_s = 20000.0\nradius_m = 1000.0\n\
             height_m = 500.0\ncentre_along_m = -3500.0\ncore = \"lamb-oseen\"\ncore_radius_m = 4.0\nlookup_table = {table}\n"
        )
    };
    let cell = squall::downburst::DownburstCell::new(
        vec![
            squall::downburst::VortexRing::new(1000.0, 500.0, 20_000.0, squall::downburst::CoreModel::LambOseen, 4.0)
                .unwrap(),
        ],
        [0.0, 0.0],
    )
    .unwrap();
    let each = squall::downburst::table::CellTable::default_bytes(&cell).unwrap();
    assert_eq!(each, 3000 * 1125 * 256, "3000 × 1125 cells of 256 bytes");
    // more tables than the memory holds (40 on this machine's 24 GiB), whatever the machine
    let n = squall::limits::available_memory_bytes().map_or(40, |a| (a / each + 2).max(40)) as usize;
    let text = |table: bool| format!("name = \"t\"\n{}", ring(table).repeat(n));
    if squall::limits::available_memory_bytes().is_some() {
        let e = Atmosphere::from_scenario_toml(&text(true), "many.toml", Path::new("."), 1).err().unwrap().to_string();
        assert!(
            e.contains(&format!("{n} downburst lookup tables"))
                && e.contains("GiB of memory")
                && e.contains("available"),
            "{e}"
        );
    }
    assert!(Atmosphere::from_scenario_toml(&text(false), "many.toml", Path::new("."), 1).is_ok());
}

/// The intended σ, handed on from the model's last step where that step was at the height
/// asked for, are the profile's own σ there bit for bit (and formed from the profile
/// elsewhere, or for a source that keeps none).
#[test]
fn the_intended_sigmas_are_the_profiles_bit_for_bit() {
    use squall::profile::TurbulenceProfile;
    let m2 =
        "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n[atmosphere.turbulence]\nmodel = \"m2\"\n";
    for section in [M1, m2] {
        let mut atm = atmosphere(section, 3);
        let profile = *atm.turbulence_profile().unwrap();
        for k in 0..300 {
            let p = point(k as f64 * 0.01);
            atm.step_point(&p, if k == 0 { 0.0 } else { 0.01 }).unwrap();
            let h = -p.position_ned_m[2];
            for h in [h, h + 1.0, 0.0] {
                let bits = |s: [f64; 3]| s.map(f64::to_bits);
                assert_eq!(bits(atm.intended_sigmas(h).unwrap()), bits(profile.sigmas_at_height(h)), "h = {h} m");
            }
        }
    }
    assert_eq!(atmosphere("", 1).intended_sigmas(100.0), None);
}
