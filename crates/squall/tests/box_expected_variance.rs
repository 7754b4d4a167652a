//! The box's expected variance by the symmetric sum over an eighth of the modes equals the
//! plain sum over every mode: even and odd grids, M3 and M4, both spectra, corrected or not.

use squall::field3d::{BoxComponents, BoxPlan, BoxSpec, BoxSpectrum, LowWavenumberCorrection};

#[test]
fn symmetric_sum_equals_the_sum_over_every_mode() {
    let grids = [[16, 8, 8], [15, 7, 9], [32, 6, 5], [2, 2, 2], [3, 4, 3]];
    let mut checked = 0;
    for n in grids {
        for components in [BoxComponents::Correlated, BoxComponents::Uncorrelated] {
            for spectrum in [BoxSpectrum::VonKarman, BoxSpectrum::Dryden] {
                for low_wavenumber_correction in [LowWavenumberCorrection::Off, LowWavenumberCorrection::On] {
                    let spec = BoxSpec {
                        n,
                        spacing_m: [10.0, 7.0, 5.0],
                        sigma_m_s: 1.5,
                        length_scale_m: 40.0,
                        components,
                        spectrum,
                        low_wavenumber_correction,
                    };
                    let plan = BoxPlan::new(spec).unwrap();
                    let (fast, every) = (plan.expected_variances(), plan.expected_variances_every_mode());
                    for c in 0..3 {
                        assert!(every[c] > 0.0, "{spec:?}");
                        assert!(
                            (fast[c] / every[c] - 1.0).abs() < 1e-12,
                            "{spec:?} component {c}: {fast:?} vs {every:?}"
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 40);
}
