//! Unit tests of the equations of motion: the DCM, the stage and sensing identities, the
//! engines' rates and the frame's density line.

use super::*;

#[test]
fn quaternion_dcm_matches_the_euler_dcm() {
    let (psi, th, ph) = (0.7, -0.2, 0.4);
    let q = UnitQuaternion::from_euler_angles(ph, th, psi);
    let s = State::new(Vec3::zeros(), Vec3::zeros(), q, Vec3::zeros(), [0.0; 3], [0.0; 4]);
    let c = squall::frames::dcm_ned_to_body(psi, th, ph);
    assert!((s.dcm_ned_to_body() - c).abs().max() < 1e-12);
}

/// The default 747 and an atmosphere of the test wind field (four-point rates).
fn aircraft_in_the_test_field() -> (Aircraft, Atmosphere) {
    use squall::coupling::{FourPointGeometry, FourPointModel, GustRateMethod};
    let ac = Aircraft::new(crate::aircraft::AircraftData::default()).unwrap();
    let field = std::sync::Arc::new(crate::eom_test_field::TestField);
    let four_point = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    (ac, Atmosphere::new(field, four_point))
}

/// The engine rates, computed once per distinct thrust, are each engine's own rate.
#[test]
fn each_engine_gets_the_rate_of_its_own_thrust() {
    let (ac, atmosphere) = aircraft_in_the_test_field();
    let dynamics = Dynamics { aircraft: &ac, atmosphere: &atmosphere, form: EomForm::Inertial, gear: None };
    let cmd = Commands { throttle: 0.4, ..Default::default() };
    let demand = ac.thrust_demand_n(cmd.throttle);
    for thrust in [[50e3; 4], [50e3, 50e3, 60e3, 60e3], [40e3, 50e3, 50e3, 70e3], [1e3, 2e3, 3e3, 1e3]] {
        let s = State::new(
            Vec3::zeros(),
            Vec3::new(76.0, 0.0, 0.0),
            UnitQuaternion::identity(),
            Vec3::zeros(),
            [0.0; 3],
            thrust,
        );
        let mut dx = [0.0; N_STATE];
        dynamics.command_rates(&s, &cmd, &mut dx);
        for e in 0..4 {
            assert_eq!(
                dx[THRUST + e].to_bits(),
                ac.thrust_rate_n_s(thrust[e], demand).to_bits(),
                "{thrust:?} engine {e}"
            );
        }
    }
}

/// The frame's density line: ISA's ρ bit for bit at its own height, its slope the
/// central difference of the power law (to 1e-7), within 1e-10 of ρ over ±0.1 m (a
/// frame's height change at 10 m/s and 100 Hz; the line's error grows as the square,
/// 3.5e-11 here), and flat where the height is clamped.
#[test]
fn the_density_line_follows_the_isa_law_over_a_frame() {
    for h in [0.0, 35.0, 300.0, 1500.0, 10_000.0] {
        let line = DensityLine::at(h);
        assert_eq!(line.at_height(h).to_bits(), density_kg_m3(h).to_bits(), "h = {h} m");
        let d = 1e-2;
        let slope = (density_kg_m3(h + d) - density_kg_m3(h - d)) / (2.0 * d);
        assert!(
            (line.gradient_kg_m4 - slope).abs() < 1e-7 * slope.abs(),
            "h = {h} m: {} against {slope}",
            line.gradient_kg_m4
        );
        for dh in [-0.1, -0.01, 0.01, 0.1] {
            let rho = density_kg_m3(h + dh);
            assert!((line.at_height(h + dh) - rho).abs() < 1e-10 * rho, "h = {h} m, dh = {dh} m");
        }
    }
    assert_eq!(DensityLine::at(12_000.0).gradient_kg_m4, 0.0);
}

/// An integrator stage's derivative, given the gust rates of `derivative`'s own
/// disturbance, is the first part of `derivative` bit for bit, in every translational
/// form (the inertial one takes the c.g.'s wind alone from the atmosphere).
#[test]
fn the_stage_derivative_is_the_derivative_bit_for_bit() {
    let (ac, atmosphere) = aircraft_in_the_test_field();
    let q = UnitQuaternion::from_euler_angles(0.05, 0.04, 0.3);
    let cmd = Commands { elevator_rad: -0.02, aileron_rad: 0.01, rudder_rad: 0.003, throttle: 0.4, brake: 0.0 };
    for form in [EomForm::Inertial, EomForm::Eq5, EomForm::Eq5MisusedEarthRate] {
        let dynamics = Dynamics { aircraft: &ac, atmosphere: &atmosphere, form, gear: None };
        for k in 0..50 {
            let x = k as f64;
            let s = State::new(
                Vec3::new(-3000.0 + 80.0 * x, 20.0 * x.sin(), -400.0 + 3.0 * x),
                Vec3::new(76.0, 1.0 + x.cos(), 3.0),
                q,
                Vec3::new(0.01 * x.sin(), 0.02, -0.005),
                [-0.05, 0.01, 0.0],
                [50e3; 4],
            );
            let t = 0.37 * x;
            let (full, full_out) = dynamics.derivative(&s, t, &cmd, 0.01, 0.002);
            let hold = FrameHold::new(&atmosphere, s.position_ned_m(), t, &full_out);
            let stage = dynamics.stage_derivative(&s, t, &hold, &cmd, 0.01, 0.002);
            assert_eq!(full.map(f64::to_bits), stage.map(f64::to_bits), "{form:?}, k = {k}");
            // sensing leaves the command entries to `command_rates`, the rest bit for bit
            let kin = dynamics.kinematics(&s, t);
            let dist = atmosphere.at(&kin, t);
            let (with, out_with) = dynamics.derivative_with(&s, &kin, &dist, &cmd, 0.01, 0.002);
            let mut sensed = [f64::NAN; N_STATE];
            let out = dynamics.sense(&s, &kin, &dist, FrameControls::new(&cmd, 0.01, 0.002), &mut sensed);
            assert_eq!(out, out_with);
            assert!(sensed[ACT..].iter().all(|&v| v == 0.0), "{sensed:?}");
            dynamics.command_rates(&s, &cmd, &mut sensed);
            assert_eq!(with.map(f64::to_bits), sensed.map(f64::to_bits), "{form:?}, k = {k}");
        }
    }
}
