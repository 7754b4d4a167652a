//! M1, the modulated model of Robinson & Reid (1990).

#[allow(unused_imports)]
use super::*;

/// M1, Robinson & Reid's modulated turbulence model (module docs): Dryden u, v, w, p and
/// r1 with shared noise (streams `m1/u-r1`, `m1/w-p`, `m1/v`), q by Eq. 17 (or the MIL
/// filter), all outputs multiplied by one σ(t) (streams `m1/sigma/*`).
pub struct M1<P: TurbulenceProfile> {
    pub(super) profile: P,
    pub(super) bank: FilterBank,
    pub(super) delay: DelayLine,
    pub(super) settings: TimeDomainSettings,
    /// The last step's height and σ ([`TurbulenceModel::last_sigmas`]).
    pub(super) last_sigmas: Option<(f64, [f64; 3])>,
}

impl<P: TurbulenceProfile> M1<P> {
    /// Build M1; `settings.kurtosis` defaults to 3 in [`TimeDomainSettings::default`] —
    /// the paper used 5.
    pub fn new(
        profile: P,
        settings: TimeDomainSettings,
        airspeed_m_s: f64,
        height_m: f64,
        dt_s: f64,
        seed: u64,
    ) -> Result<Self> {
        settings.validate()?;
        let scales = profile.at_height(height_m);
        check_step_inputs(&scales, airspeed_m_s, dt_s)?;
        let mut w_group = vec![Out::DrydenW, Out::Roll];
        if settings.pitch_gust == PitchGust::MilFilter {
            w_group.push(Out::PitchFromW(false));
        }
        let layout = [
            ("m1/u-r1", vec![Out::DrydenU, Out::YawFromU], false),
            ("m1/w-p", w_group, false),
            ("m1/v", vec![Out::DrydenV], false),
        ];
        let bank = FilterBank::new(&layout, &scales, airspeed_m_s, dt_s, settings, seed, "m1")?;
        Ok(Self { profile, bank, delay: DelayLine::new(), settings, last_sigmas: None })
    }
}

impl<P: TurbulenceProfile> TurbulenceModel for M1<P> {
    fn step(&mut self, airspeed_m_s: f64, height_m: f64, dt_s: f64) -> GustSample {
        let (v, dt) = sanitise(airspeed_m_s, dt_s);
        let scales = self.profile.at_height(height_m);
        self.last_sigmas = Some((height_m, scales.sigmas_m_s()));
        let mut g = self.bank.step(v, &scales, dt);
        if self.settings.pitch_gust == PitchGust::TailDelay {
            if dt > 0.0 {
                self.delay.push(dt, g.w_m_s);
            }
            g.q_rad_s = tail_delay_q(&mut self.delay, g.w_m_s, v, self.settings.tail_arm_m);
        }
        g
    }

    fn error(&self) -> Option<&Error> {
        self.bank.error.as_ref()
    }

    fn last_sigmas(&self) -> Option<(f64, [f64; 3])> {
        self.last_sigmas
    }
}
