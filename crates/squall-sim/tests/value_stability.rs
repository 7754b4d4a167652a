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
    let pinned: &[u64] = &[
        0x4052dc1ee6b4db71,
        0x40539b1e505328b2,
        0x4013a107f1a807d1,
        0x3ff7cab15eae9c00,
        0x405318ee77d7dbca,
        0x40538bc692d03f4b,
        0x40126779c63d7457,
        0x3ff8f6993d1ac500,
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
