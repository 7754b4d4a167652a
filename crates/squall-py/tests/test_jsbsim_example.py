"""examples/jsbsim_downburst.py: JSBSim's 747 through squall's SR1 cell — the wind written
into JSBSim is the wind JSBSim reads back, and it is squall's."""

import importlib.util
import math
import xml.etree.ElementTree as ET

import pytest

jsbsim = pytest.importorskip("jsbsim", reason="pip install -r tools/requirements-examples.txt")


def _example(root):
    spec = importlib.util.spec_from_file_location("jsbsim_downburst", root / "examples" / "jsbsim_downburst.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_the_wind_written_is_the_wind_read_back(tmp_path, root):
    ex = _example(root)
    rows = ex.fly(root / "scenarios" / "downburst-sr1.toml", tmp_path, duration_s=60.0)
    header = (tmp_path / "jsbsim_sr1.csv").read_text().splitlines()[0].split(",")
    assert header == ex.COLUMNS
    assert len(rows) > 5000 and rows[-1][0] > 59.0
    for r in rows:
        for k in range(3):
            assert math.isclose(r[1 + k], r[4 + k], rel_tol=1e-12, abs_tol=1e-9), r
    # it reached the cell: the outflow's headwind, several m/s, and a downdraft
    assert min(r[1] for r in rows) < -3.0
    assert min(r[3] for r in rows) < -1.0 or max(r[3] for r in rows) > 1.0
    # and flew it: above 60 m/s true airspeed, near the glide path (about 250 m at 60 s)
    assert all(r[7] > 60.0 for r in rows)
    assert 150.0 < rows[-1][8] < 350.0


def test_the_plot_puts_squall_sims_747_beside_jsbsims(tmp_path, root):
    ex = _example(root)
    ex.fly(root / "scenarios" / "downburst-sr1.toml", tmp_path, duration_s=20.0)
    svg = ET.parse(tmp_path / "jsbsim_sr1.svg").getroot()
    ns = {"s": "http://www.w3.org/2000/svg"}
    lines = svg.findall("s:polyline", ns)
    labels = [p.find("s:title", ns).text for p in lines]
    assert labels.count("JSBSim 747") == 2 and labels.count("squall-sim 747") == 2
    assert "glide path" in labels and "north, squall-sim's path" in labels
    for p in lines:
        # each series drawn with many points, all inside the drawing
        pts = [tuple(map(float, xy.split(","))) for xy in p.get("points").split()]
        assert len(pts) > 50, p.find("s:title", ns).text
        assert all(0 <= x <= float(svg.get("width")) and 0 <= y <= float(svg.get("height")) for x, y in pts)
