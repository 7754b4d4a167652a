//! Value stability of a campaign: summary fields of a short two-seed campaign in M1
//! turbulence, pinned to the last bit (`f64::to_bits`), and the same bits on one thread
//! and on two.
//!
//! These are what a user's campaign file gives. A change that moves them changes every
//! user's results for the same scenario and seeds: it must be called out in the changelog
//! and the release notes before the pins are updated. The promise is the crate docs' (one
//! binary on one platform, any thread count or sharding); another platform's libm may move
//! the last bits.

use squall_sim::campaign::{Campaign, Shard};
use squall_sim::scenario::parse;
use std::path::PathBuf;

const SCENARIO: &str = r#"
name = "pin-m1"
[sim]
max_time_s = 3.0
[atmosphere.mean_wind]
speed_m_s = 8.0
reference_height_m = 10.0
[atmosphere.turbulence]
model = "m1"
intensity = "esdu"
kurtosis = 5.0
"#;

#[test]
fn campaign_summary_is_pinned_and_thread_count_free() {
    let campaign = Campaign {
        name: "pin".into(),
        scenarios: vec![(parse(SCENARIO, "pin.toml").unwrap(), PathBuf::from("."))],
        seeds: vec![1, 2],
    };
    let fields = |threads| {
        let r = campaign.run_shard(Shard::ALL, threads, &|| {}).unwrap();
        r.runs
            .iter()
            .flat_map(|run| {
                let s = run.result.as_ref().unwrap();
                [s.min_airspeed_m_s, s.max_airspeed_m_s, s.max_alpha_deg, s.max_below_glide_slope_m]
            })
            .map(f64::to_bits)
            .collect::<Vec<u64>>()
    };
    let one = fields(1);
    assert_eq!(one, fields(2), "a campaign's results depend on its thread count");
    // Re-pinned with the 747 model's C¹ tables, stability-axis side force, Roskam's CLu/Cmu
    // and the smooth engine time constant (docs/aircraft-747.md §1.6: max α 4.907/4.601° →
    // 5.211/4.883°, seed 1/seed 2), together with the frame sources' airspeed relative to the
    // field's air alone (Taylor's hypothesis, docs/models.md): min and max airspeed move by
    // under 0.004 m/s, max α by under 0.004°, the height below the glide slope by under
    // 0.006 m from the first re-pin. Re-pinned again for five changes that CHANGELOG.md
    // names: the RK4 stages hold Eq. 7's gust rates and take the field's wind and the density
    // from their tangents at the frame start (docs/models.md §1.4); the exact filters draw one
    // normal per state every step; ESDU's L_u is formed with two powers fewer (within 4 ulp);
    // α is atan(w/u) with its sine and cosine from the components (within 2 ulp). Max α moved
    // by 1.5e-7°, the height below the glide slope by 8e-8 m, the airspeeds by under 8e-9 m/s.
    let pinned: &[u64] = &[
        0x4052dc2b4cbe45f6,
        0x40539af619c9cb02,
        0x4014db904ca1149a,
        0x3ff80134f8c20000,
        0x405318e1c510d999,
        0x40538bdbe135fcc9,
        0x401386eda5edbd66,
        0x3ff8d42c84cf0500,
    ];
    assert_eq!(
        one,
        pinned,
        "a campaign summary changed for the same scenario and seeds: this changes users' results and must be \
         called out (changelog, release notes) before the pins are updated\nnow: {:?}\n     {:?}",
        one.iter().map(|b| format!("{b:#018x}")).collect::<Vec<_>>(),
        one.iter().map(|b| f64::from_bits(*b)).collect::<Vec<_>>()
    );
}
