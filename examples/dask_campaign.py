#!/usr/bin/env python3
"""A squall campaign run as Dask futures, one per shard, merged into the results file.

`F` is byte-identical to `squall campaign run CAMPAIGN --out F`: each shard is
`squall.campaign_shard` (the same runs, seeds and serialisation as `--shard I/N`) and the
merge is `squall.campaign_merge` (`squall campaign merge`). The tasks take and return plain
data (the campaign file's path, shard numbers, JSON text), so nothing unpicklable crosses;
on a real cluster the campaign file and its scenarios must be readable by the workers.

    pip install ./crates/squall-py -r tools/requirements-examples.txt
    python examples/dask_campaign.py scenarios/study-downburst.toml --out results.json
"""

import argparse
import pathlib
import sys

from distributed import Client, LocalCluster


def run_shard(campaign, shard, of):
    """One shard's JSON text (runs on a worker)."""
    import squall

    return squall.campaign_shard(campaign, shard, of, threads=1)


def run(campaign, out, shards=4, workers=2):
    """Run `campaign` in `shards` shards on a local cluster of `workers` processes; write
    the merged results to `out`."""
    import squall

    campaign = str(pathlib.Path(campaign).resolve())
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        # On a real cluster: `with Client("tcp://SCHEDULER:8786") as client:` instead.
        with Client(cluster) as client:
            futures = [client.submit(run_shard, campaign, k, shards, pure=False) for k in range(1, shards + 1)]
            texts = client.gather(futures)
    merged = squall.campaign_merge(texts)
    pathlib.Path(out).write_text(merged)
    return merged


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign", help="campaign file (TOML)")
    ap.add_argument("--out", required=True, help="merged results file (JSON)")
    ap.add_argument("--shards", type=int, default=4)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    run(a.campaign, a.out, a.shards, a.workers)
    print(f"{a.shards} shards on {a.workers} Dask workers; wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
