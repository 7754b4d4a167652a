#!/usr/bin/env python3
"""A squall campaign run as Ray tasks, one per shard, merged into the results file.

`F` is byte-identical to `squall campaign run CAMPAIGN --out F`: each shard is
`squall.campaign_shard` (the same runs, seeds and serialisation as `--shard I/N`) and the
merge is `squall.campaign_merge` (`squall campaign merge`). The tasks take and return plain
data (the campaign file's path, shard numbers, JSON text), so nothing unpicklable crosses;
on a real cluster the campaign file and its scenarios must be readable by the workers.

The local cluster is kept small to start quickly: `num_cpus` worker slots, no dashboard,
a 100 MB object store (the tasks return kilobytes of JSON), worker output not forwarded.

    pip install ./crates/squall-py -r tools/requirements-examples.txt
    python examples/ray_campaign.py scenarios/study-downburst.toml --out results.json
"""

import argparse
import pathlib
import sys

import ray


@ray.remote(num_cpus=1)
def run_shard(campaign, shard, of):
    """One shard's JSON text (runs on a worker)."""
    import squall

    return squall.campaign_shard(campaign, shard, of, threads=1)


def run(campaign, out, shards=4, cpus=2):
    """Run `campaign` in `shards` shards as Ray tasks on a local cluster of `cpus` worker
    slots; write the merged results to `out`."""
    import squall

    campaign = str(pathlib.Path(campaign).resolve())
    # On a real cluster: `ray.init(address="ray://HEAD:10001")` (or `address="auto"` on a
    # cluster node) instead.
    ray.init(
        num_cpus=cpus,
        include_dashboard=False,
        log_to_driver=False,
        object_store_memory=100 * 1024 * 1024,
    )
    try:
        texts = ray.get([run_shard.remote(campaign, k, shards) for k in range(1, shards + 1)])
    finally:
        ray.shutdown()
    merged = squall.campaign_merge(texts)
    pathlib.Path(out).write_text(merged)
    return merged


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="campaign file (TOML)")
    ap.add_argument("--out", required=True, help="merged results file (JSON)")
    ap.add_argument("--shards", type=int, default=4)
    ap.add_argument("--cpus", type=int, default=2, help="worker slots of the local cluster")
    a = ap.parse_args(argv)
    run(a.campaign, a.out, a.shards, a.cpus)
    print(f"{a.shards} shards as Ray tasks on {a.cpus} CPUs; wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
