//! Discrete gusts: the MIL-F-8785C §3.7.4 "1 − cosine" gust and the ramp, as closed-form
//! oracles and as per-frame gust sources.
//!
//! A gust starts at `start_time_s` and is a function of the distance `x` the aircraft has
//! flown **through the air** since then (a gust frozen in the air mass, met at the
//! airspeed): MIL-F-8785C's form
//! `v(x) = (V_m/2)(1 − cos(πx/d_m))` for `0 ≤ x ≤ d_m`, `V_m` beyond (the gust holds its
//! full value; the standard's "discrete gust" is a half period of the cosine ramp-up), and
//! the ramp `v(x) = V_m x/d_m` for `0 ≤ x ≤ d_m`, `V_m` beyond. Before the start, `v = 0`.
//! `d_m` is the gradient distance (m), `V_m` the amplitude (m/s).
//!
//! The gust acts along one axis: north, east or down in F_E, or u, v, w in F_B. Its spatial
//! gradient lies along the flight path (taken as the body x axis, the frozen-field
//! approximation of the time-domain models), `∂W_B/∂x_B = e_B v'(x)`, so the gust rotation
//! rates of Eq. 7 follow analytically: a vertical gust gives `q_G = −v'(x)`, a lateral one
//! `r2_G = v'(x)`.

use crate::coupling::{AircraftKinematics, GustRates};
use crate::error::{Error, Result, require_within};
use crate::field::{Mat3, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The gust's profile along the distance flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GustShape {
    /// `(V_m/2)(1 − cos(πx/d_m))` up to `d_m`, then `V_m` (MIL-F-8785C §3.7.4).
    OneMinusCosine,
    /// `V_m x/d_m` up to `d_m`, then `V_m`.
    Ramp,
}

/// The axis the gust blows along (positive direction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GustAxis {
    /// F_E north.
    North,
    /// F_E east.
    East,
    /// F_E down.
    Down,
    /// F_B x (forward).
    U,
    /// F_B y (right wing).
    V,
    /// F_B z (down through the floor).
    W,
}

/// One discrete gust (`[[atmosphere.gust]]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiscreteGust {
    /// Profile.
    pub shape: GustShape,
    /// Axis.
    pub component: GustAxis,
    /// Amplitude V_m, m/s (either sign).
    pub amplitude_m_s: f64,
    /// Gradient distance d_m, m (> 0).
    pub gradient_distance_m: f64,
    /// Time the gust begins, s.
    pub start_time_s: f64,
}

impl DiscreteGust {
    /// Check the fields, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        require_within("gust.amplitude_m_s", self.amplitude_m_s, -100.0, 100.0, "within ±100 m/s")?;
        require_within("gust.gradient_distance_m", self.gradient_distance_m, 1.0, 1e5, "within [1, 1e5] m")?;
        require_within("gust.start_time_s", self.start_time_s, 0.0, 1e7, "within [0, 1e7] s")?;
        Ok(())
    }

    /// `(v(x), dv/dx)` at distance `x_m` flown through the air since the start (m/s, 1/s);
    /// zero for `x < 0`.
    pub fn profile(&self, x_m: f64) -> (f64, f64) {
        let (vm, d) = (self.amplitude_m_s, self.gradient_distance_m);
        if !(x_m > 0.0) {
            return (0.0, 0.0);
        }
        if x_m >= d {
            return (vm, 0.0);
        }
        match self.shape {
            GustShape::OneMinusCosine => {
                let a = PI * x_m / d;
                (0.5 * vm * (1.0 - a.cos()), 0.5 * vm * PI / d * a.sin())
            }
            GustShape::Ramp => (vm * x_m / d, vm / d),
        }
    }
}

/// Gusts held over one frame from the discrete gusts: body-axis wind and rotation rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiscreteGustSample {
    /// Gust velocity in F_B, m/s.
    pub wind_body_m_s: Vec3,
    /// Gust velocity in F_E, m/s.
    pub wind_ned_m_s: Vec3,
    /// Eq. 7 rates from the gust's gradient along the flight path, rad/s.
    pub rates: GustRates,
}

/// A set of discrete gusts stepped once per frame: each integrates the distance flown
/// through the air since its start. Stepping allocates nothing.
#[derive(Debug, Clone)]
pub struct DiscreteGusts {
    gusts: Vec<(DiscreteGust, f64)>,
    t_s: f64,
}

impl DiscreteGusts {
    /// The gusts (each validated), starting at time 0.
    pub fn new(gusts: &[DiscreteGust]) -> Result<Self> {
        for (i, g) in gusts.iter().enumerate() {
            g.validate().map_err(|e| Error::Invalid(format!("gust {}: {e}", i + 1)))?;
        }
        Ok(Self { gusts: gusts.iter().map(|g| (*g, 0.0)).collect(), t_s: 0.0 })
    }

    /// Advance by `dt_s` at airspeed `airspeed_m_s` (the distance through the air grows only
    /// after each gust's start; the part of the step past the start counts) and return the
    /// gusts at the frame's end for the aircraft attitude in `kin`.
    pub fn step(&mut self, kin: &AircraftKinematics, airspeed_m_s: f64, dt_s: f64) -> DiscreteGustSample {
        let v = if airspeed_m_s.is_finite() { airspeed_m_s.max(0.0) } else { 0.0 };
        let dt = if dt_s.is_finite() && dt_s > 0.0 { dt_s } else { 0.0 };
        let t1 = self.t_s + dt;
        let c = &kin.dcm_ned_to_body;
        let mut out = DiscreteGustSample::default();
        let mut grad = Mat3::zeros();
        for (g, x) in &mut self.gusts {
            if t1 > g.start_time_s {
                *x += v * (t1 - self.t_s.max(g.start_time_s));
            }
            let (value, slope) = g.profile(*x);
            let (e_body, e_ned) = match g.component {
                GustAxis::North => (c.column(0).into_owned(), Vec3::x()),
                GustAxis::East => (c.column(1).into_owned(), Vec3::y()),
                GustAxis::Down => (c.column(2).into_owned(), Vec3::z()),
                GustAxis::U => (Vec3::x(), c.row(0).transpose()),
                GustAxis::V => (Vec3::y(), c.row(1).transpose()),
                GustAxis::W => (Vec3::z(), c.row(2).transpose()),
            };
            out.wind_body_m_s += e_body * value;
            out.wind_ned_m_s += e_ned * value;
            for i in 0..3 {
                grad[(i, 0)] += e_body[i] * slope;
            }
        }
        self.t_s = t1;
        out.rates = GustRates::from_body_gradient(&grad);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin() -> AircraftKinematics {
        AircraftKinematics {
            position_ned_m: Vec3::zeros(),
            velocity_ned_m_s: Vec3::new(77.0, 0.0, 0.0),
            dcm_ned_to_body: Mat3::identity(),
            body_rates_rad_s: Vec3::zeros(),
        }
    }

    /// Stepped at 77 m/s and 100 Hz, a 1 − cos vertical gust of 10 m/s over 120 m starting
    /// at 2 s equals MIL-F-8785C's closed form at the distance 77 (t − 2) to rounding, and
    /// its pitch rate is −v'(x); a ramp's slope is V_m/d_m.
    #[test]
    fn one_minus_cosine_and_ramp_equal_their_closed_forms() {
        let g = DiscreteGust {
            shape: GustShape::OneMinusCosine,
            component: GustAxis::Down,
            amplitude_m_s: 10.0,
            gradient_distance_m: 120.0,
            start_time_s: 2.0,
        };
        let mut s = DiscreteGusts::new(&[g]).unwrap();
        let mut worst: f64 = 0.0;
        for i in 1..=600 {
            let t = i as f64 * 0.01;
            let out = s.step(&kin(), 77.0, 0.01);
            let x = 77.0 * (t - 2.0);
            let want = if x <= 0.0 {
                0.0
            } else if x >= 120.0 {
                10.0
            } else {
                5.0 * (1.0 - (PI * x / 120.0).cos())
            };
            worst = worst.max((out.wind_body_m_s.z - want).abs()).max((out.wind_ned_m_s.z - want).abs());
            let slope = if x > 0.0 && x < 120.0 { 5.0 * PI / 120.0 * (PI * x / 120.0).sin() } else { 0.0 };
            assert!((out.rates.q_g_rad_s + slope).abs() < 1e-9, "t {t}: q_G {} vs {}", out.rates.q_g_rad_s, -slope);
        }
        assert!(worst < 1e-9, "worst {worst}");
        let ramp = DiscreteGust { shape: GustShape::Ramp, component: GustAxis::V, ..g };
        assert_eq!(ramp.profile(60.0), (5.0, 10.0 / 120.0));
        assert_eq!(ramp.profile(-1.0), (0.0, 0.0));
        assert_eq!(ramp.profile(500.0), (10.0, 0.0));
        let bad = DiscreteGust { gradient_distance_m: 0.0, ..g };
        assert!(DiscreteGusts::new(&[bad]).unwrap_err().to_string().contains("gradient_distance_m"));
    }
}
