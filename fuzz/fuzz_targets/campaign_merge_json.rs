//! Campaign shard files (JSON): one shard or an array of shards, parsed as `campaign merge`
//! parses them and merged. A merge that succeeds must survive its own JSON round trip bit
//! for bit (the merge is exact).
#![no_main]

use libfuzzer_sys::fuzz_target;
use squall_sim::campaign::{ShardResult, merge};

fuzz_target!(|data: &[u8]| {
    let shards: Vec<ShardResult> = match serde_json::from_slice::<Vec<ShardResult>>(data) {
        Ok(v) => v,
        Err(_) => match serde_json::from_slice::<ShardResult>(data) {
            Ok(s) => vec![s],
            Err(_) => return,
        },
    };
    let Ok(merged) = merge(&shards) else { return };
    let Ok(text) = serde_json::to_string(&merged) else { return };
    let again: ShardResult = serde_json::from_str(&text).expect("a merged shard file reads back");
    assert_eq!(again, merged, "the JSON round trip changed the merged campaign");
});
