"""examples/dask_campaign.py: a campaign's shards as Dask futures merge into the same bytes
as `squall campaign run`."""

import importlib.util

import pytest

pytest.importorskip("distributed", reason="pip install -r tools/requirements-examples.txt")


def test_dask_campaign_equals_the_cli(tmp_path, root, squall_cli):
    spec = importlib.util.spec_from_file_location("dask_campaign", root / "examples" / "dask_campaign.py")
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)
    camp = tmp_path / "c.toml"
    camp.write_text(
        f'name = "small"\nscenarios = ["{root}/scenarios/downburst-ns.toml", "{root}/scenarios/downburst-sr1.toml"]\n'
        "seeds = { first = 1, count = 2 }\n"
    )
    ex.run(camp, tmp_path / "dask.json", shards=3, workers=2)
    squall_cli("campaign", "run", camp, "--threads", 1, "--out", tmp_path / "cli.json")
    assert (tmp_path / "dask.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
