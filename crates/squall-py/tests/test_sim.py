"""`squall.run` and `squall.campaign_shard` against `squall run` and `squall campaign`."""

import json

import pytest

import squall


def test_run_returns_the_cli_summary(tmp_path, root, squall_cli):
    scenario = root / "scenarios" / "downburst-sr1.toml"
    got = squall.run(str(scenario), seed=2)
    assert "gs_plus" in got and "outcome" in got
    squall_cli("--seed", 2, "run", scenario, "--out", tmp_path / "run")
    want = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert got == want


def test_run_history_is_the_cli_history_csv(tmp_path, root, squall_cli):
    scenario = root / "scenarios" / "downburst-sr1.toml"
    got = squall.run_history(str(scenario), seed=2)
    squall_cli("--seed", 2, "run", scenario, "--out", tmp_path / "run")
    lines = (tmp_path / "run" / "history.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert list(got) == header
    assert "along_m" in header and "airspeed_m_s" in header and "wind_north_m_s" in header
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    assert len(rows) > 100
    for k, name in enumerate(header):
        assert got[name].dtype.name == "float64" and got[name].shape == (len(rows),), name
        assert got[name].tolist() == [r[k] for r in rows], name


def test_run_bad_scenario_is_a_value_error(root):
    text = (root / "scenarios" / "downburst-sr1.toml").read_text().replace("radius_m", "radius_metres")
    with pytest.raises(ValueError, match="radius_metres"):
        squall.run(text)
    with pytest.raises(ValueError, match="radius_metres"):
        squall.run_history(text)


def test_campaign_shards_merge_to_the_cli_campaign(tmp_path, root, squall_cli):
    camp = tmp_path / "c.toml"
    camp.write_text(
        f'name = "small"\nscenarios = ["{root}/scenarios/downburst-sr1.toml"]\nseeds = {{ first = 1, count = 3 }}\n'
    )
    for k in (1, 2):
        (tmp_path / f"s{k}.json").write_text(squall.campaign_shard(str(camp), k, 2, threads=1))
    squall_cli("campaign", "merge", tmp_path / "s1.json", tmp_path / "s2.json", "--out", tmp_path / "merged.json")
    squall_cli("campaign", "run", camp, "--threads", 1, "--out", tmp_path / "whole.json")
    assert (tmp_path / "merged.json").read_bytes() == (tmp_path / "whole.json").read_bytes()
    texts = [(tmp_path / f"s{k}.json").read_text() for k in (2, 1)]
    assert squall.campaign_merge(texts).encode() == (tmp_path / "whole.json").read_bytes()
    with pytest.raises(ValueError, match="runs are missing"):
        squall.campaign_merge(texts[:1])
    shard = json.loads((tmp_path / "s2.json").read_text())
    assert shard["shard"] == {"index": 2, "count": 2} and len(shard["runs"]) == 1


def test_campaign_shard_errors_are_value_errors(tmp_path, root):
    camp = tmp_path / "c.toml"
    camp.write_text(f'name = "x"\nscenarios = ["{root}/scenarios/downburst-sr1.toml"]\nseeds = {{ first = 1, count = 1 }}\n')
    with pytest.raises(ValueError, match="1 ≤ shard ≤ of"):
        squall.campaign_shard(str(camp), 3, 2)
    with pytest.raises(ValueError, match="cannot read .*none.toml"):
        squall.campaign_shard(str(tmp_path / "none.toml"), 1, 1)
