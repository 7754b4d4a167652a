//! Wind-to-aircraft coupling (Robinson & Reid 1990, Eqs. 3–7): docs/verification.md, check 28,
//! the Eq. 5 frame convention (docs/models.md §1.3) and the rate along the trajectory.

use proptest::prelude::*;
use squall::coupling::{
    AircraftKinematics, FourPointGeometry, FourPointModel, GustRateMethod, GustRates, air_velocity_rate_earth_form,
    air_velocity_rate_eq5, validate_kinematics,
};
use squall::field::{SteadyWind, WindFieldExt};
#[path = "support/test_field.rs"]
mod test_field;
use squall::frames::{EulerAngles, dcm_ned_to_body, euler_rates_from_body_rates};
use squall::{Mat3, Vec3, WindField, WindSample};
use test_field::TestField;

/// A rigidly rotating air mass `W = W0 + Ω × (x − x0)` (NED), an exact oracle for Eq. 7.
struct RigidRotation {
    w0: Vec3,
    omega_ned: Vec3,
    x0: Vec3,
}

impl WindField for RigidRotation {
    fn sample(&self, p: Vec3, _t: f64) -> WindSample {
        WindSample {
            wind_ned_m_s: self.w0 + self.omega_ned.cross(&(p - self.x0)),
            gradient_ned_per_s: squall::frames::skew(&self.omega_ned),
            time_rate_ned_m_s2: Vec3::zeros(),
        }
    }
}

fn kin(p: Vec3, v: Vec3, e: EulerAngles, w: Vec3) -> AircraftKinematics {
    AircraftKinematics {
        position_ned_m: p,
        velocity_ned_m_s: v,
        dcm_ned_to_body: e.dcm_ned_to_body(),
        body_rates_rad_s: w,
    }
}

proptest! {
    /// docs/verification.md, check 28: the four-point model (and the gradient form) recover the body rates
    /// (p, q, r) of a rigidly rotating wind field, with r1_G = r2_G = r, to 1e-9.
    #[test]
    fn four_point_recovers_rigid_rotation(
        ox in -0.05..0.05f64, oy in -0.05..0.05f64, oz in -0.05..0.05f64,
        psi in -3.1..3.1f64, th in -1.4..1.4f64, ph in -3.1..3.1f64,
        xw in -5.0..5.0f64, x in -3000.0..3000.0f64, y in -3000.0..3000.0f64, z in -2000.0..0.0f64,
    ) {
        let field = RigidRotation { w0: Vec3::new(3.0, -8.0, 1.0), omega_ned: Vec3::new(ox, oy, oz), x0: Vec3::new(100.0, -50.0, -20.0) };
        let e = EulerAngles::new(psi, th, ph);
        let omega_b = e.dcm_ned_to_body() * field.omega_ned;
        let k = kin(Vec3::new(x, y, z), Vec3::new(70.0, 5.0, 3.0), e, Vec3::new(0.01, -0.02, 0.03));
        let geom = FourPointGeometry::new(xw, 29.82, 32.5).unwrap();
        for method in [GustRateMethod::FourPoint, GustRateMethod::Gradient] {
            let d = FourPointModel::new(geom, method).evaluate(&field, &k, 0.0);
            let g = d.gust_rates;
            prop_assert!((g.p_g_rad_s - omega_b.x).abs() < 1e-9, "p {method:?}");
            prop_assert!((g.q_g_rad_s - omega_b.y).abs() < 1e-9, "q {method:?}");
            prop_assert!((g.r1_g_rad_s - omega_b.z).abs() < 1e-9, "r1 {method:?}");
            prop_assert!((g.r2_g_rad_s - omega_b.z).abs() < 1e-9, "r2 {method:?}");
        }
    }

    /// In any linear field `W = W0 + G x` (general G, not only rotations) the four-point
    /// finite differences are exact, so both methods must agree to round-off.
    #[test]
    fn four_point_matches_gradient_in_linear_fields(
        g in proptest::array::uniform9(-0.05..0.05f64),
        psi in -3.1..3.1f64, th in -1.4..1.4f64, ph in -3.1..3.1f64, xw in -5.0..5.0f64,
    ) {
        struct Linear(Mat3);
        impl WindField for Linear {
            fn sample(&self, p: Vec3, _t: f64) -> WindSample {
                WindSample { wind_ned_m_s: Vec3::new(5.0, -2.0, 1.0) + self.0 * p, gradient_ned_per_s: self.0, time_rate_ned_m_s2: Vec3::zeros() }
            }
        }
        let field = Linear(Mat3::from_row_slice(&g));
        let k = kin(Vec3::new(300.0, -200.0, -400.0), Vec3::new(75.0, 0.0, 4.0), EulerAngles::new(psi, th, ph), Vec3::zeros());
        let geom = FourPointGeometry::new(xw, 29.82, 32.5).unwrap();
        let d = FourPointModel::new(geom, GustRateMethod::FourPoint).evaluate(&field, &k, 0.0);
        let (f, a) = (d.gust_rates, d.gust_rates_from_gradient);
        for (x, y) in [(f.p_g_rad_s, a.p_g_rad_s), (f.q_g_rad_s, a.q_g_rad_s), (f.r1_g_rad_s, a.r1_g_rad_s), (f.r2_g_rad_s, a.r2_g_rad_s)] {
            prop_assert!((x - y).abs() < 1e-11, "{x} vs {y}");
        }
    }
}

/// docs/verification.md, check 28, second part: in a frozen field flown straight and level at V, the tail sees
/// the c.g.'s wind l_h/V earlier, so q_G = −[w(t) − w(t − l_h/V)]/l_h (the information of
/// Eq. 17's pitch-gust time delay).
#[test]
fn tail_delay_relation_in_a_frozen_field() {
    struct Frozen;
    impl WindField for Frozen {
        fn sample(&self, p: Vec3, _t: f64) -> WindSample {
            let k = [0.013, 0.031, 0.0071];
            let w: f64 = k.iter().enumerate().map(|(i, k)| (k * p.x + i as f64).sin()).sum();
            let dw: f64 = k.iter().enumerate().map(|(i, k)| k * (k * p.x + i as f64).cos()).sum();
            let mut g = Mat3::zeros();
            g[(2, 0)] = dw;
            WindSample {
                wind_ned_m_s: Vec3::new(0.0, 0.0, w),
                gradient_ned_per_s: g,
                time_rate_ned_m_s2: Vec3::zeros(),
            }
        }
    }
    let v = 77.0;
    let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    let lh = model.geometry().tail_arm_m();
    let at = |t: f64| kin(Vec3::new(v * t, 0.0, -300.0), Vec3::new(v, 0.0, 0.0), EulerAngles::default(), Vec3::zeros());
    for i in 0..200 {
        let t = 0.05 * i as f64 + 1.0;
        let q = model.evaluate(&Frozen, &at(t), t).gust_rates.q_g_rad_s;
        let w_now = model.evaluate(&Frozen, &at(t), t).wind_body_m_s.z;
        let w_then = model.evaluate(&Frozen, &at(t - lh / v), t - lh / v).wind_body_m_s.z;
        assert!((q - (-(w_now - w_then) / lh)).abs() < 1e-12, "t = {t}");
    }
}

/// Ẇ along a straight path equals a central finite difference of the wind seen by the
/// aircraft, for a time-varying non-uniform field; with the aircraft yawing at a constant
/// rate the body-component rate (Eq. 5's Ẇ_B) equals the difference of W_B(t).
#[test]
fn wind_rate_along_path_matches_finite_difference() {
    let field = TestField.advected(Vec3::new(4.0, -2.0, 0.0)).plus(SteadyWind::new(Vec3::new(4.0, -2.0, 0.0)));
    let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::Gradient);
    let v_e = Vec3::new(60.0, 35.0, 4.0);
    let p0 = Vec3::new(-500.0, 200.0, -400.0);
    for (yaw_rate, theta, phi) in [(0.0, 0.05, 0.1), (0.04, 0.0, 0.0), (-0.03, 0.0, 0.0)] {
        let e_at = |t: f64| EulerAngles::new(0.4 + yaw_rate * t, theta, phi);
        // Body rates for a constant yaw-angle rate with θ = φ = 0 are (0, 0, ψ̇).
        let state = |t: f64| kin(p0 + v_e * t, v_e, e_at(t), Vec3::new(0.0, 0.0, yaw_rate));
        if yaw_rate != 0.0 {
            let er = euler_rates_from_body_rates(&e_at(0.0), &Vec3::new(0.0, 0.0, yaw_rate));
            assert!((er.x - yaw_rate).abs() < 1e-15);
        }
        for t in [0.0, 3.7, 12.0] {
            let h = 1e-3;
            let d = model.evaluate(&field, &state(t), t);
            let wb = |t: f64| model.evaluate(&field, &state(t), t).wind_body_m_s;
            let wn = |t: f64| model.evaluate(&field, &state(t), t).wind_ned_m_s;
            let fd_body = (wb(t + h) - wb(t - h)) / (2.0 * h);
            let fd_ned = (wn(t + h) - wn(t - h)) / (2.0 * h);
            assert!((d.wind_rate_ned_m_s2 - fd_ned).norm() < 1e-6, "earth rate, t = {t}");
            assert!(
                (d.wind_component_rate_body_m_s2 - fd_body).norm() < 1e-6,
                "component rate, t = {t}, yaw {yaw_rate}"
            );
            assert!(
                (d.wind_rate_in_body_m_s2 - dcm_ned_to_body(0.4 + yaw_rate * t, theta, phi) * fd_ned).norm() < 1e-6
            );
            if yaw_rate != 0.0 {
                // The two rates differ by ω × W_B: the Eq. 5 trap is real here.
                assert!((d.wind_component_rate_body_m_s2 - d.wind_rate_in_body_m_s2).norm() > 1e-2);
            }
        }
    }
}

/// A body moving with a steadily moving air mass sees no air-relative velocity and no wind
/// rate in the earth frame, at any attitude and rate; both forms of Eq. 5 then give zero
/// wind contribution (no spurious acceleration from ω × W).
#[test]
fn body_moving_with_the_air_mass_sees_nothing() {
    let w = Vec3::new(-12.0, 7.0, 0.5);
    let field = SteadyWind::new(w);
    let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    for (psi, th, ph) in [(0.0, 0.0, 0.0), (1.2, -0.3, 0.7), (-2.5, 1.1, -2.0)] {
        for rates in [Vec3::zeros(), Vec3::new(0.3, -0.2, 0.5)] {
            let k = kin(Vec3::new(10.0, 20.0, -100.0), w, EulerAngles::new(psi, th, ph), rates);
            validate_kinematics(&k).unwrap();
            let d = model.evaluate(&field, &k, 5.0);
            let v_air = d.air_velocity_body_m_s(&k);
            assert!(v_air.norm() < 1e-12);
            assert!(d.wind_rate_ned_m_s2.norm() < 1e-15);
            assert_eq!(d.gust_rates, GustRates::default());
            let zero = Vec3::zeros();
            let a5 = air_velocity_rate_eq5(&zero, &zero, &rates, &v_air, &d);
            let ae = air_velocity_rate_earth_form(&zero, &zero, &rates, &v_air, &d);
            assert!(a5.norm() < 1e-12, "Eq. 5 gives {a5:?}");
            assert!(ae.norm() < 1e-12);
        }
    }
}

/// The two forms of the translational equation agree for any state in any field; mixing
/// them (the trap) differs by ω × W_B.
#[test]
fn eq5_and_earth_form_agree() {
    let field = TestField.plus(SteadyWind::new(Vec3::new(-15.0, 3.0, 0.0)));
    let model = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint);
    let rates = Vec3::new(0.02, 0.035, -0.01);
    let k = kin(Vec3::new(50.0, 0.0, -300.0), Vec3::new(72.0, -3.0, 4.0), EulerAngles::new(0.2, 0.05, -0.1), rates);
    let d = model.evaluate(&field, &k, 2.0);
    let v_air = d.air_velocity_body_m_s(&k);
    let f = Vec3::new(1.5, 0.1, -9.0);
    let g = k.dcm_ned_to_body * Vec3::new(0.0, 0.0, 9.80665);
    let a5 = air_velocity_rate_eq5(&f, &g, &rates, &v_air, &d);
    let ae = air_velocity_rate_earth_form(&f, &g, &rates, &v_air, &d);
    assert!((a5 - ae).norm() < 1e-12);
    let trap = f + g - d.wind_rate_in_body_m_s2 - rates.cross(&(v_air + d.wind_body_m_s));
    assert!(((trap - a5) + rates.cross(&d.wind_body_m_s)).norm() < 1e-12);
    assert!((trap - a5).norm() > 0.3, "the double-counted ω × W is ~0.5 m/s² here");
}

#[test]
fn relative_rates_eq6() {
    let field = RigidRotation { w0: Vec3::zeros(), omega_ned: Vec3::new(0.01, 0.02, 0.03), x0: Vec3::zeros() };
    let k = kin(Vec3::zeros(), Vec3::new(77.0, 0.0, 0.0), EulerAngles::default(), Vec3::new(0.01, 0.02, 0.03));
    let d = FourPointModel::new(FourPointGeometry::boeing_747(), GustRateMethod::FourPoint).evaluate(&field, &k, 0.0);
    let rel = d.relative_rates(&k.body_rates_rad_s);
    // A body rotating with the air mass has no rotation relative to it.
    for x in [rel.p_rad_s, rel.q_rad_s, rel.r_roll_rad_s, rel.r_yaw_rad_s] {
        assert!(x.abs() < 1e-12);
    }
}

#[test]
fn geometry_validation() {
    assert!(FourPointGeometry::new(0.0, 0.0, 32.5).is_err());
    assert!(FourPointGeometry::new(0.0, 29.8, -1.0).is_err());
    assert!(FourPointGeometry::new(f64::NAN, 29.8, 32.5).is_err());
    let e = FourPointGeometry::with_effective_span(59.64, 32.5).unwrap();
    assert!((e.wing_point_offset_m() - std::f64::consts::PI * 59.64 / 8.0).abs() < 1e-12);
    let mut k = kin(Vec3::zeros(), Vec3::zeros(), EulerAngles::default(), Vec3::zeros());
    k.dcm_ned_to_body[(0, 0)] = 2.0;
    assert!(validate_kinematics(&k).is_err());
}

/// A degenerate geometry (zero or non-finite wing offset or tail arm) cannot be built,
/// neither by `FourPointGeometry::new` nor by deserializing a file.
#[test]
fn a_degenerate_four_point_geometry_cannot_be_made() {
    // zero spacing or arm would divide by zero in Eq. 7's differences: refused when built
    // and when read from a file, so no FourPointModel ever holds one
    for (offset, arm) in [(0.0, 32.5), (f64::NAN, 32.5), (29.82, 0.0), (29.82, f64::INFINITY), (-1.0, 32.5)] {
        let e = FourPointGeometry::new(0.0, offset, arm).unwrap_err().to_string();
        assert!(e.contains("must be finite and > 0 m"), "{offset} {arm}: {e}");
    }
    let text = |offset: &str| format!("wing_station_x_m = 0.0\nwing_point_offset_m = {offset}\ntail_arm_m = 32.5\n");
    let g: FourPointGeometry = toml::from_str(&text("29.82")).unwrap();
    assert_eq!(g, FourPointGeometry::new(0.0, 29.82, 32.5).unwrap());
    let e = toml::from_str::<FourPointGeometry>(&text("0.0")).unwrap_err().to_string();
    assert!(e.contains("wing_point_offset_m must be finite and > 0 m"), "{e}");
}
