"""`squall box --format turbsim` read by OpenFAST's own Python reader (openfast_io).

The box is compared value by value with the `.npy` of the same seed, through the axis
mapping that squall documents (crates/squall/src/field3d/turbsim.rs): time step it is the
box's plane i1 = (N1 - it) mod N1, TurbSim's y and z are squall's turned 180 degrees about
x (iy = N2-1-i2, iz = N3-1-i3), and (u, v, w) -> (U + u, -v, -w).
"""

import struct

import numpy as np
import pytest
from openfast_io.turbsim_file import TurbSimFile

N1, N2, N3 = 32, 8, 6
D1, D2, D3 = 4.0, 3.0, 2.0
U, HUB = 10.0, 40.0
BOX = ["box", "--n", N1, N2, N3, "--spacing-m", D1, D2, D3, "--sigma-m-s", 1.5, "--length-scale-m", 20]


@pytest.fixture()
def files(squall, tmp_path):
    bts, npy = tmp_path / "box.bts", tmp_path / "box.npy"
    squall("--seed", 11, *BOX, "--out", npy)
    squall("--seed", 11, *BOX, "--out", bts, "--format", "turbsim", "--mean-speed-m-s", U, "--hub-height-m", HUB)
    return bts, npy


def expected_turbsim_field(box):
    """The npy box (3, N1, N2, N3) along TurbSim's axes, (3, nt, ny, nz)."""
    it = np.arange(N1)
    e = box.astype(np.float64)[:, (N1 - it) % N1][:, :, ::-1, ::-1]
    return np.stack([U + e[0], -e[1], -e[2]])


def test_openfast_io_reads_shape_grid_and_time(files):
    bts, _ = files
    ts = TurbSimFile(str(bts))
    assert ts["ID"] == 8  # periodic
    assert ts["u"].shape == (3, N1, N2, N3)
    assert ts["uTwr"].shape == (3, N1, 0)  # no tower points
    assert ts["dt"] == pytest.approx(D1 / U, rel=1e-6)
    np.testing.assert_allclose(ts["t"], np.arange(N1) * D1 / U, rtol=1e-6)
    np.testing.assert_allclose(ts["y"], (np.arange(N2) - (N2 - 1) / 2) * D2, atol=1e-5)
    np.testing.assert_allclose(ts["z"], HUB - (N3 - 1) * D3 / 2 + np.arange(N3) * D3, atol=1e-5)
    assert ts["zRef"] == pytest.approx(HUB)
    assert ts["uRef"] == pytest.approx(U)
    assert "squall" in ts["info"]


def test_every_value_matches_the_npy_within_the_int16_quantisation(files):
    bts, npy = files
    got = TurbSimFile(str(bts))["u"]
    want = expected_turbsim_field(np.load(npy))
    # the slopes as the file stores them (openfast_io applies but does not keep them)
    with open(bts, "rb") as f:
        head = f.read(66)
    slopes = struct.unpack("<6f", head[42:66])[0::2]
    for c in range(3):
        step = 1.0 / slopes[c]
        # TurbSim's slope spans each component's range with the 65535 steps of an int16
        assert step == pytest.approx((want[c].max() - want[c].min()) / 65535, rel=1e-5)
        err = np.abs(got[c] - want[c])
        assert err.max() <= 0.5 * step + 1e-6, (c, err.max(), step)
    # and the file is not the npy with another axis convention: a y flip alone is far off
    wrong = want[:, :, ::-1, :]
    assert np.abs(got - wrong).max() > 100 * 0.5 / min(slopes)


def test_mean_speed_is_required_and_the_grid_must_be_above_ground(squall, tmp_path):
    out = tmp_path / "x.bts"
    p = squall(*BOX, "--out", out, "--format", "turbsim", check=False)
    assert p.returncode == 2 and "--mean-speed-m-s" in p.stderr
    p = squall(*BOX, "--out", out, "--format", "turbsim", "--mean-speed-m-s", U, "--hub-height-m", 4, check=False)
    assert p.returncode == 2 and "--hub-height-m must be within [5, 1e5] m" in p.stderr, p.stderr
