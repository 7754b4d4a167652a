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

/// A seed range past `u64::MAX` is an error (it gave "0 runs" with exit 0); the largest
/// seed itself is allowed.
#[test]
fn an_overflowing_seed_range_is_refused() {
    let dir = std::env::temp_dir().join(format!("squall-campaign-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/downburst-ns.toml");
    let file = dir.join("c.toml");
    let write = |first: u64, count: u64| {
        std::fs::write(
            &file,
            format!(
                "name = \"x\"\nscenarios = [{:?}]\nseeds = {{ first = {first}, count = {count} }}\n",
                scenario.to_str().unwrap()
            ),
        )
        .unwrap()
    };
    write(u64::MAX, 2);
    let e = Campaign::load(&file).unwrap_err().to_string();
    assert!(e.contains("seeds.first + seeds.count − 1") && e.contains("18446744073709551615"), "{e}");
    write(u64::MAX, 1);
    assert_eq!(Campaign::load(&file).unwrap().seeds, vec![u64::MAX]);
}

/// Thread requests are bounded: an error above the stated maximum, at most 4 per core.
#[test]
fn thread_counts_are_bounded() {
    use squall_sim::campaign::{MAX_THREADS, worker_threads};
    let e = worker_threads(100_000).unwrap_err().to_string();
    assert!(e.contains("--threads must be within [0, 1024]") && e.contains("100000"), "{e}");
    assert_eq!(worker_threads(0).unwrap(), 0);
    let cores = std::thread::available_parallelism().unwrap().get();
    assert_eq!(worker_threads(MAX_THREADS).unwrap(), MAX_THREADS.min(4 * cores));
    assert!(campaign().run_shard(Shard::ALL, 100_000, &|| {}).is_err());
}

/// A shard file claiming an enormous campaign is a gap error, not a huge allocation.
#[test]
fn merge_is_bounded_by_the_shards_runs() {
    let mut c = campaign();
    c.scenarios.truncate(1);
    c.seeds.truncate(1);
    let mut r = c.run_shard(Shard::ALL, 1, &|| {}).unwrap();
    assert_eq!(merge(std::slice::from_ref(&r)).unwrap(), r);
    r.total_runs = usize::MAX / 2;
    let e = merge(&[r]).unwrap_err().to_string();
    assert!(e.contains("runs are missing (the first is run 2 of "), "{e}");
}
