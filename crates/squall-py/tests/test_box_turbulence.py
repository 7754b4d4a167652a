"""`squall.box` and `squall.turbulence` against `squall box --out x.npy` and `squall
turbulence --out f.csv`."""

import csv

import numpy as np
import pytest

import squall


@pytest.mark.parametrize(
    "options",
    [
        dict(n=(16, 8, 8), spacing_m=(4.0, 4.0, 4.0), sigma_m_s=1.5, length_scale_m=30.0, seed=7),
        dict(
            n=(8, 6, 4),
            spacing_m=(2.0, 3.0, 5.0),
            sigma_m_s=2.0,
            length_scale_m=12.0,
            components="uncorrelated",
            spectrum="dryden",
            low_wavenumber_correction="on",
            seed=3,
        ),
    ],
)
def test_box_is_bit_identical_to_the_cli_npy(tmp_path, squall_cli, options):
    o = dict(options)
    args = ["--seed", o["seed"], "box", "--n", *o["n"], "--spacing-m", *o["spacing_m"]]
    args += ["--sigma-m-s", o["sigma_m_s"], "--length-scale-m", o["length_scale_m"]]
    for key in ("components", "spectrum", "low_wavenumber_correction"):
        if key in o:
            args += ["--" + key.replace("_", "-"), o[key]]
    squall_cli(*args, "--out", tmp_path / "x.npy")
    want = np.load(tmp_path / "x.npy")
    got = squall.box(**o)
    assert got.dtype == np.float32 and got.shape == (3, *o["n"])
    assert got.tobytes() == want.tobytes()
    assert np.std(got) > 0.1 * o["sigma_m_s"]


def test_box_errors_are_value_errors():
    with pytest.raises(ValueError, match="sigma_m_s"):
        squall.box((8, 8, 8), (1.0, 1.0, 1.0), -1.0, 10.0)
    with pytest.raises(ValueError, match="components"):
        squall.box((8, 8, 8), (1.0, 1.0, 1.0), 1.0, 10.0, components="both")


def _cli_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    body = np.array([[float(x) for x in r] for r in rows[1:]])
    return {name: body[:, j] for j, name in enumerate(rows[0])}


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--model", "m1", "--duration-s", 20, "--dt-s", 0.02, "--height-m", 100],
         dict(model="m1", duration_s=20.0, dt_s=0.02, height_m=100.0)),
        (["--model", "von-karman", "--duration-s", 10, "--dt-s", 0.05, "--sigma-m-s", 2, "--length-scale-m", 300,
          "--airspeed-m-s", 60],
         dict(model="von_karman", duration_s=10.0, dt_s=0.05, sigma_m_s=2.0, length_scale_m=300.0, airspeed_m_s=60.0)),
        (["--model", "sdg", "--duration-s", 30, "--dt-s", 0.02, "--height-m", 50, "--intermittency", 0.4],
         dict(model="sdg", duration_s=30.0, dt_s=0.02, height_m=50.0, intermittency=0.4)),
    ],
)
def test_turbulence_equals_the_cli_csv(tmp_path, squall_cli, cli_args, kwargs):
    squall_cli("--seed", 11, "turbulence", *cli_args, "--out", tmp_path / "t.csv")
    want = _cli_csv(tmp_path / "t.csv")
    got = squall.turbulence(seed=11, **kwargs)
    assert list(got) == list(want)
    for name in want:
        np.testing.assert_array_equal(got[name], want[name], err_msg=name)
    assert np.std(got["w_m_s"]) > 0.1


def test_turbulence_errors_are_value_errors():
    with pytest.raises(ValueError, match="dt_s"):
        squall.turbulence("m1", duration_s=1.0, dt_s=2.0, height_m=100.0)
    with pytest.raises(ValueError, match="height_m"):
        squall.turbulence("m1", 1.0, 0.01)
