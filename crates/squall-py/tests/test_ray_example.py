"""examples/ray_campaign.py: a campaign's shards as Ray tasks merge into the same bytes as
`squall campaign run`."""

import importlib.util

import pytest

pytest.importorskip("ray", reason="pip install -r tools/requirements-examples.txt")


def test_ray_campaign_equals_the_cli(tmp_path, root, squall_cli, monkeypatch):
    # no usage-statistics prompt or upload from the test's local cluster
    monkeypatch.setenv("RAY_USAGE_STATS_ENABLED", "0")
    spec = importlib.util.spec_from_file_location("ray_campaign", root / "examples" / "ray_campaign.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    camp = tmp_path / "c.toml"
    camp.write_text(
        f'name = "small"\nscenarios = ["{root}/scenarios/downburst-ns.toml", "{root}/scenarios/downburst-sr1.toml"]\n'
        "seeds = { first = 1, count = 2 }\n"
    )
    ex.run(camp, tmp_path / "ray.json", shards=3, cpus=2)
    squall_cli("campaign", "run", camp, "--threads", 1, "--out", tmp_path / "cli.json")
    assert (tmp_path / "ray.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
