//! The per-frame calls allocate nothing (plans and tables are made before the loop, which
//! only executes them): each loop runs under allocation-counter's counting global allocator.

use squall::coupling::{AircraftKinematics, FourPointGeometry, FourPointModel, GustRateMethod};
use squall::field::{SteadyWind, WindFieldExt};
#[path = "../../squall/tests/support/test_field.rs"]
mod test_field;
use squall::frames::EulerAngles;
use squall::profile::{MeanWindProfile, MilF8785c, Severity, SpectrumForm, TurbulenceScales};
use squall::turbulence::{Intensity, M1, MilTurbulence, StatisticalDiscreteGusts, TimeDomainSettings, TurbulenceModel};
use squall::{Vec3, WindField};
use test_field::TestField;

fn settings() -> TimeDomainSettings {
    TimeDomainSettings { kurtosis: 5.0, ..TimeDomainSettings::default() }
}

fn assert_no_alloc(name: &str, f: impl FnOnce()) {
    let info = allocation_counter::measure(f);
    assert_eq!(info.count_total, 0, "{name} allocated {} times ({} bytes)", info.count_total, info.bytes_total);
}

/// The counter sees allocations (so the tests below can fail).
#[test]
fn the_counter_counts() {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(info.count_total >= 1);
}

/// Steady frames, frames whose L/V moves by less than the retune tolerance, and frames
/// that retune (a descent from 300 m to 50 m, where L and σ follow the height, with the
/// airspeed switching between 77 and 80 m/s every 10 s: the filters are re-discretised
/// hundreds of times) allocate nothing.
#[test]
fn turbulence_steps_do_not_allocate() {
    let fixed = Intensity::Fixed(TurbulenceScales::isotropic(1.5, 300.0).unwrap());
    let mil = Intensity::Mil(MilF8785c::new(Severity::Moderate, SpectrumForm::Dryden));
    let mut models: Vec<(&str, Box<dyn TurbulenceModel>)> = vec![
        (
            "dryden",
            Box::new(MilTurbulence::new(SpectrumForm::Dryden, fixed, settings(), 77.0, 300.0, 0.02, 1).unwrap()),
        ),
        (
            "von karman",
            Box::new(MilTurbulence::new(SpectrumForm::VonKarman, mil, settings(), 77.0, 300.0, 0.02, 1).unwrap()),
        ),
        ("m1", Box::new(M1::new(mil, settings(), 77.0, 300.0, 0.02, 1).unwrap())),
        ("sdg", Box::new(StatisticalDiscreteGusts::new(mil, settings(), 300.0, 1).unwrap())),
    ];
    for (name, m) in models.iter_mut() {
        assert_no_alloc(name, || {
            let mut acc = 0.0;
            for k in 0..20_000 {
                let h = 300.0 - 0.0125 * k as f64;
                let v = if (k / 500) % 2 == 0 { 77.0 } else { 80.0 };
                acc += m.step(v, h, 0.02).w_m_s;
            }
            std::hint::black_box(acc);
        });
    }
}

#[test]
fn coupling_evaluation_does_not_allocate() {
    let field = TestField.advected(Vec3::new(5.0, 1.0, 0.0)).plus(SteadyWind::new(Vec3::new(-8.0, 0.0, 0.0)));
    let profile = MeanWindProfile::robinson_reid(0.3);
    let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    assert_no_alloc("four-point coupling", || {
        let mut acc = 0.0;
        for k in 0..20_000 {
            let t = k as f64 * 0.02;
            let kin = AircraftKinematics {
                position_ned_m: Vec3::new(77.0 * t, 0.0, -300.0 + 4.0 * t),
                velocity_ned_m_s: Vec3::new(77.0, 0.0, 4.0),
                dcm_ned_to_body: EulerAngles::new(0.0, 0.05, 0.0).dcm_ned_to_body(),
                body_rates_rad_s: Vec3::zeros(),
            };
            let d = model.evaluate(&field, &kin, t);
            acc += d.gust_rates.q_g_rad_s + profile.sample(kin.position_ned_m, t).wind_ned_m_s.x;
        }
        std::hint::black_box(acc);
    });
}

fn run_allocations(with_m1: bool, seconds: f64) -> u64 {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut sc = squall_sim::scenario::load(&dir.join("downburst-sr1.toml")).unwrap();
    sc.atmosphere.mean_wind = Some(Default::default());
    sc.atmosphere.turbulence = with_m1.then_some(squall_sim::scenario::TurbulenceConfig {
        model: squall_sim::scenario::TurbulenceKind::M1,
        intensity: Default::default(),
        sigma_m_s: 1.0,
        length_scale_m: 300.0,
        kurtosis: 5.0,
        patch_time_constant_s: 60.0,
        pitch_gust: Default::default(),
        von_karman_filter: Default::default(),
        sdg_rotary: Default::default(),
        box_points: [16, 4, 4],
        box_spacing_m: [10.0; 3],
        box_spectrum: Default::default(),
        box_low_wavenumber_correction: squall::field3d::LowWavenumberCorrection::Off,
        box_interpolation: Default::default(),
        downburst_mixing_length_m: 30.0,
    });
    sc.sim.max_time_s = seconds;
    let sim = sc.build(1, &dir).unwrap();
    let frames = (seconds / sc.sim.dt_s) as u64;
    allocation_counter::measure(|| {
        let r = sim.run().unwrap();
        assert!(r.summary.frames + 1 >= frames);
    })
    .count_total
}

/// The simulation executive: a run's allocations (reserved history, summary) do not grow
/// with its length, so the frame loop allocates nothing — mean wind, a downburst table,
/// four-point sampling at every RK4 stage, pilot, task and metrics included.
#[test]
fn simulation_frames_do_not_allocate() {
    let (short, long) = (run_allocations(false, 10.0), run_allocations(false, 60.0));
    assert_eq!(short, long, "a 60 s run allocated {long} times, a 10 s run {short}: the frame loop allocates");
}

/// The same with M1 turbulence whose intensities follow the height, so its filters retune
/// on the descent (fixed-storage systems and stack matrices: `squall::filters`).
#[test]
fn simulation_frames_with_height_varying_m1_do_not_allocate() {
    let (short, long) = (run_allocations(true, 10.0), run_allocations(true, 60.0));
    assert_eq!(short, long, "a 60 s run allocated {long} times, a 10 s run {short}: the frame loop allocates");
}

/// Every downburst model samples without allocating: exact single and triple rings with
/// their images (untilted, and tilted, moving and growing), the constant-cost tables,
/// Oseguera–Bowles, Vicroy, and the gridded playback (vertical section and 3-D grid).
#[test]
fn downburst_sampling_does_not_allocate() {
    use squall::downburst::grid::{Grid3d, VerticalSection};
    use squall::downburst::{
        CellTable, CoreModel, DownburstCell, OsegueraBowles, StrengthProfile, Tilt, Vicroy, VortexRing, triple_ring,
    };
    let ring = |core| vec![VortexRing::new(1000.0, 500.0, 28_000.0, core, 100.0).unwrap()];
    let single = DownburstCell::new(ring(CoreModel::LambOseen), [0.0, 0.0]).unwrap();
    let triple =
        DownburstCell::new(triple_ring(1000.0, 500.0, 28_000.0, CoreModel::Scully, 100.0).unwrap(), [0.0, 0.0])
            .unwrap();
    let tilted = DownburstCell::new(ring(CoreModel::Rankine), [200.0, 0.0])
        .unwrap()
        .tilted(Tilt { angle_rad: 0.2, azimuth_rad: 0.5 })
        .unwrap()
        .moving([5.0, -3.0], 0.0)
        .unwrap()
        .with_strength(StrengthProfile { onset_s: 0.0, rise_s: 60.0, hold_s: 120.0, decay_s: 60.0 })
        .unwrap();
    let table_single = CellTable::build_default(&single).unwrap();
    let table_triple = CellTable::build_default(&triple).unwrap();
    let ob = OsegueraBowles::new(1000.0, 75.0, 11.0, [0.0, 0.0]).unwrap();
    let vicroy = Vicroy::new(1000.0, 75.0, 11.0, [0.0, 0.0]).unwrap();
    let axis: Vec<f64> = (0..41).map(|i| -4000.0 + 200.0 * i as f64).collect();
    let heights: Vec<f64> = (0..16).map(|i| 50.0 * i as f64).collect();
    let section = VerticalSection::from_field(&single, axis.clone(), heights.clone(), [0.0, 0.0], 0.3).unwrap();
    let grid = Grid3d::from_field(&triple, axis.clone(), axis, heights).unwrap();
    let fields: [(&str, &dyn WindField); 9] = [
        ("exact single ring", &single),
        ("exact triple ring", &triple),
        ("tilted moving growing ring", &tilted),
        ("table, single", &table_single),
        ("table, triple", &table_triple),
        ("Oseguera-Bowles", &ob),
        ("Vicroy", &vicroy),
        ("vertical section", &section),
        ("3-D grid", &grid),
    ];
    for (name, f) in fields {
        assert_no_alloc(name, || {
            let mut acc = 0.0;
            for k in 0..5_000 {
                let t = k as f64 * 0.05;
                let p = Vec3::new(-3000.0 + 1.2 * k as f64, 150.0 - 0.05 * k as f64, -300.0 + 0.05 * k as f64);
                let s = f.sample(p, t);
                acc += s.wind_ned_m_s.z + s.gradient_ned_per_s[(0, 2)] + s.time_rate_ned_m_s2.x;
            }
            std::hint::black_box(acc);
        });
    }
}

/// The 3-D box sampler, trilinear and tricubic, allocates nothing.
#[test]
fn box_sampling_does_not_allocate() {
    use squall::field3d::{BoxComponents, BoxField, BoxInterpolation, BoxPlan, BoxSpec, BoxSpectrum};
    let spec = BoxSpec {
        n: [64, 16, 16],
        spacing_m: [10.0; 3],
        sigma_m_s: 1.0,
        length_scale_m: 50.0,
        components: BoxComponents::Correlated,
        spectrum: BoxSpectrum::VonKarman,
        low_wavenumber_correction: squall::field3d::LowWavenumberCorrection::Off,
    };
    let b = std::sync::Arc::new(BoxPlan::new(spec).unwrap().realise(1));
    for interpolation in [BoxInterpolation::Trilinear, BoxInterpolation::Tricubic] {
        let f = BoxField::new(b.clone(), Vec3::zeros()).with_interpolation(interpolation);
        assert_no_alloc(&format!("{interpolation:?} box sampler"), || {
            let mut acc = 0.0;
            for k in 0..20_000 {
                let s = f.sample(Vec3::new(1.54 * k as f64, 13.0, -300.0 + 0.01 * k as f64), 0.0);
                acc += s.wind_ned_m_s.x + s.gradient_ned_per_s[(2, 0)];
            }
            std::hint::black_box(acc);
        });
    }
}

/// `squall::atmosphere::Atmosphere::step` (and `at`, the integrator stages) allocate
/// nothing for every source: each time-domain model (M1, M2, Dryden, von Kármán), the M3
/// and M4 boxes carried by the mean wind, discrete gusts, downburst tables and the gridded
/// playback of a vertical section.
#[test]
fn atmosphere_steps_do_not_allocate_for_any_source() {
    use squall::atmosphere::{Atmosphere, TrajectoryPoint};
    let dir = std::env::temp_dir().join(format!("squall-alloc-atm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ring = squall::downburst::DownburstCell::new(
        vec![
            squall::downburst::VortexRing::new(1000.0, 500.0, 25_000.0, squall::downburst::CoreModel::LambOseen, 100.0)
                .unwrap(),
        ],
        [-3500.0, 0.0],
    )
    .unwrap();
    let s: Vec<f64> = (0..=200).map(|i| 50.0 * i as f64).collect();
    let h: Vec<f64> = (0..=40).map(|j| 20.0 * j as f64).collect();
    squall::downburst::grid::VerticalSection::from_field(&ring, s, h, [-10_000.0, 0.0], 0.0)
        .unwrap()
        .write_csv(&dir.join("section.csv"))
        .unwrap();
    let mean = "[atmosphere.mean_wind]\nspeed_m_s = 8.0\nreference_height_m = 10.0\n";
    let box_keys = "box_points = [64, 16, 16]\nbox_low_wavenumber_correction = \"off\"\n";
    let cases: Vec<(&str, String)> = vec![
        ("m1", format!("{mean}[atmosphere.turbulence]\nmodel = \"m1\"\n")),
        ("m2", format!("{mean}[atmosphere.turbulence]\nmodel = \"m2\"\n")),
        ("dryden", format!("{mean}[atmosphere.turbulence]\nmodel = \"dryden\"\nintensity = \"mil-moderate\"\n")),
        ("von karman", format!("{mean}[atmosphere.turbulence]\nmodel = \"von-karman\"\n")),
        ("m3 box", format!("{mean}[atmosphere.turbulence]\nmodel = \"m3\"\n{box_keys}")),
        (
            "m4 box",
            format!("{mean}[atmosphere.turbulence]\nmodel = \"m4\"\n{box_keys}box_interpolation = \"tricubic\"\n"),
        ),
        (
            "discrete gusts",
            "[[atmosphere.gust]]\nshape = \"one-minus-cosine\"\ncomponent = \"w\"\namplitude_m_s = 5.0\n\
             gradient_distance_m = 100.0\nstart_time_s = 5.0\n[[atmosphere.gust]]\nshape = \"ramp\"\n\
             component = \"east\"\namplitude_m_s = -3.0\ngradient_distance_m = 300.0\nstart_time_s = 20.0\n"
                .to_string(),
        ),
        // a 150 m core keeps the table small (its spacing is a tenth of a Rankine core): what is
        // checked is the lookup, not its resolution
        (
            "triple-ring table",
            format!(
                "{mean}[[atmosphere.downburst]]\nmodel = \"triple-ring\"\nradius_m = 1000.0\nheight_m = 500.0\n\
                 circulation_m2_s = 25000.0\ncentre_along_m = -3500.0\ncore_radius_m = 150.0\n"
            ),
        ),
        (
            "grid playback",
            "[atmosphere.grid]\nkind = \"vertical-section\"\npath = \"section.csv\"\norigin_along_m = -10000.0\n"
                .to_string(),
        ),
    ];
    for (name, section) in cases {
        let text = format!("name = \"x\"\n{section}");
        let mut atm = Atmosphere::from_scenario_toml(&text, name, &dir, 1).unwrap();
        let first = TrajectoryPoint {
            t_s: 0.0,
            position_ned_m: [-9000.0, 0.0, -470.0],
            velocity_ned_m_s: [77.0, 0.0, 4.0],
            euler_rad: [0.0, 0.02, 0.0],
        };
        atm.step_point(&first, 0.0).unwrap();
        assert_no_alloc(name, || {
            let mut acc = 0.0;
            for k in 1..20_000 {
                let t = k as f64 * 0.01;
                let p =
                    TrajectoryPoint { t_s: t, position_ned_m: [-9000.0 + 77.0 * t, 0.0, -470.0 + 4.0 * t], ..first };
                let d = atm.step_point(&p, 0.01).unwrap();
                let kin = p.kinematics();
                acc += d.wind_body_m_s[2] + atm.at(&kin, t + 0.005).gust_rates.p_g_rad_s;
            }
            std::hint::black_box(acc);
        });
    }
}

fn full_task_allocations(model: squall_sim::scenario::TurbulenceKind, seconds: f64) -> u64 {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let name = match model {
        squall_sim::scenario::TurbulenceKind::M2 => "turbulence-m2.toml",
        _ => "turbulence-m4.toml",
    };
    let mut sc = squall_sim::scenario::load(&dir.join(name)).unwrap();
    if let Some(t) = sc.atmosphere.turbulence.as_mut() {
        t.box_points = [256, 16, 16];
        t.box_low_wavenumber_correction = squall::field3d::LowWavenumberCorrection::Off;
    }
    sc.sim.max_time_s = seconds;
    let sim = sc.build(1, &dir).unwrap();
    allocation_counter::measure(|| {
        std::hint::black_box(sim.run().unwrap());
    })
    .count_total
}

/// The full turbulence task with M2 and with the M4 box: the run's allocations do not grow
/// with its length (10 s against 30 s, both in zone 1: the summary allocates per zone
/// visited, so runs that reach different zones differ by that, not by their frames).
#[test]
fn full_task_frames_with_m2_and_the_box_do_not_allocate() {
    for model in [squall_sim::scenario::TurbulenceKind::M2, squall_sim::scenario::TurbulenceKind::M4] {
        let (short, long) = (full_task_allocations(model, 10.0), full_task_allocations(model, 30.0));
        assert_eq!(short, long, "{model:?}: a 30 s run allocated {long} times, a 10 s run {short}");
    }
}
