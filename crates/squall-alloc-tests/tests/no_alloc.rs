//! The per-frame calls allocate nothing (DESIGN.md, "plan once, execute without
//! allocating"): each loop runs under allocation-counter's counting global allocator.

use squall::coupling::{AircraftKinematics, FourPointGeometry, FourPointModel, GustRateMethod};
use squall::field::{SteadyWind, TestField, WindFieldExt};
use squall::frames::EulerAngles;
use squall::profile::{MeanWindProfile, MilF8785c, Severity, SpectrumForm, TurbulenceScales};
use squall::turbulence::{Intensity, M1, MilTurbulence, StatisticalDiscreteGusts, TimeDomainSettings, TurbulenceModel};
use squall::{Vec3, WindField};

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
        ("dryden", Box::new(MilTurbulence::new(false, fixed, settings(), 77.0, 300.0, 0.02, 1).unwrap())),
        ("von karman", Box::new(MilTurbulence::new(true, mil, settings(), 77.0, 300.0, 0.02, 1).unwrap())),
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
        box_points: [16, 4, 4],
        box_spacing_m: [10.0; 3],
        box_spectrum: Default::default(),
        box_low_wavenumber_correction: false,
        box_interpolation: Default::default(),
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
