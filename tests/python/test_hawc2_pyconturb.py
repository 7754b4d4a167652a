"""`squall box --format hawc2` read by pyconturb (DTU's constrained-turbulence generator),
whose HAWC2 reader is a third-party client of the format: the box's planes become its time
steps in file order, and each (y, z) point its column, equal to the .npy box."""

import numpy as np
import pytest

pyconturb_io = pytest.importorskip("pyconturb.io", reason="pip install -r tools/requirements-test.txt")
from pyconturb import gen_spat_grid  # noqa: E402

N = (32, 8, 6)
SPACING = (4.0, 3.0, 2.0)
BOX = ["box", "--n", *N, "--spacing-m", *SPACING, "--sigma-m-s", 1.5, "--length-scale-m", 20]
MEAN_SPEED_M_S = 10.0


def test_pyconturb_reads_the_hawc2_box_as_the_npy_box(squall, tmp_path):
    squall("--seed", 7, *BOX, "--out", tmp_path / "box.npy")
    squall("--seed", 7, *BOX, "--out", tmp_path / "h.bin", "--format", "hawc2")
    b = np.load(tmp_path / "box.npy")
    n1, n2, n3 = N
    y = np.arange(n2) * SPACING[1]
    z = np.arange(n3) * SPACING[2]
    spat = gen_spat_grid(y, z)
    # the raw reader: (nx, ny, nz), float32 read as stored
    for c, name in enumerate("uvw"):
        arr = pyconturb_io.h2turb_to_arr(spat, tmp_path / f"h_{name}.bin")
        assert arr.shape == N
        assert np.array_equal(arr, b[c])
    # the frozen-turbulence reader: plane i1 is time step i1 (t = i1 Δx/U), point p the
    # (y, z) of the spatial grid, both in squall's index order
    dt = SPACING[0] / MEAN_SPEED_M_S
    df = pyconturb_io.h2turb_to_df(spat, tmp_path, nt=n1, dt=dt, prefix="h_")
    assert df.shape == (n1, 3 * n2 * n3)
    assert np.allclose(df.index.values, np.arange(n1) * dt, rtol=0, atol=1e-12)
    for p in range(n2 * n3):
        i2, i3 = divmod(p, n3)
        assert spat[f"u_p{p}"]["y"] == y[i2] and spat[f"u_p{p}"]["z"] == z[i3]
        for c, name in enumerate("uvw"):
            assert np.array_equal(df[f"{name}_p{p}"].values, b[c, :, i2, i3].astype(np.float64)), (name, p)
