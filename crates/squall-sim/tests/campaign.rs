//! Campaign reproducibility: the same campaign with 1 and 2 threads and with 1 and 3 shards
//! gives identical results; merge refuses shards of another campaign.

use squall_sim::campaign::{Campaign, Shard, merge};
use std::path::Path;

fn campaign() -> Campaign {
    // the paper's downburst study, two pilots: SR2 needs the recovery, the table path and
    // the dispersion all take part
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/study-downburst.toml");
    let mut c = Campaign::load(&path).unwrap();
    c.seeds.truncate(2);
    c
}

#[test]
fn threads_and_shards_do_not_change_the_results() {
    let c = campaign();
    let one = c.run_shard(Shard::ALL, 1, &|| {}).unwrap();
    let two = c.run_shard(Shard::ALL, 2, &|| {}).unwrap();
    assert_eq!(one, two, "1 and 2 threads differ");
    let shards: Vec<_> = (1..=3).map(|i| c.run_shard(Shard { index: i, count: 3 }, 2, &|| {}).unwrap()).collect();
    let merged = merge(&shards).unwrap();
    assert_eq!(merged.runs, one.runs, "3 shards merged differ from one run");
    assert!(one.runs.iter().all(|r| r.result.is_ok()), "{:?}", one.runs.iter().find(|r| r.result.is_err()));
    // a gap and a foreign shard are refused
    assert!(merge(&shards[..2]).unwrap_err().to_string().contains("missing"));
    let mut other = campaign();
    other.seeds = vec![7, 8];
    let foreign = other.run_shard(Shard { index: 3, count: 3 }, 1, &|| {}).unwrap();
    let e = merge(&[shards[0].clone(), shards[1].clone(), foreign]).unwrap_err().to_string();
    assert!(e.contains("refusing to merge"), "{e}");
}

#[test]
fn shard_syntax_is_checked() {
    assert_eq!(Shard::parse("2/8").unwrap(), Shard { index: 2, count: 8 });
    for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
}
