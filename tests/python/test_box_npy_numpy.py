"""`squall box --out F.npy` read by numpy, a real client of the format."""

import numpy as np

N = (32, 8, 6)
BOX = ["box", "--n", *N, "--spacing-m", 4, 3, 2, "--sigma-m-s", 1.5, "--length-scale-m", 20]


def test_npy_loads_with_numpy_as_float32_c_order(squall, tmp_path):
    out = tmp_path / "box.npy"
    squall("--seed", 7, *BOX, "--out", out)
    b = np.load(out)
    assert b.shape == (3, *N)
    assert b.dtype == np.dtype("<f4")
    assert b.flags["C_CONTIGUOUS"]
    assert np.isfinite(b).all()
    # a turbulent field of the requested intensity, not zeros or garbage
    var = b.astype(np.float64).var(axis=(1, 2, 3))
    assert ((0.05 * 1.5**2 < var) & (var < 3 * 1.5**2)).all(), var


def test_npy_is_the_seed_and_only_the_seed(squall, tmp_path):
    a, again, other = tmp_path / "a.npy", tmp_path / "again.npy", tmp_path / "other.npy"
    squall("--seed", 7, *BOX, "--out", a)
    squall("--seed", 7, *BOX, "--out", again)
    squall("--seed", 8, *BOX, "--out", other)
    assert np.array_equal(np.load(a), np.load(again))
    assert not np.array_equal(np.load(a), np.load(other))


def test_hawc2_u_file_is_the_npy_u_component(squall, tmp_path):
    squall("--seed", 7, *BOX, "--out", tmp_path / "box.npy")
    squall("--seed", 7, *BOX, "--out", tmp_path / "h.bin", "--format", "hawc2")
    b = np.load(tmp_path / "box.npy")
    for c, name in enumerate("uvw"):
        h = np.fromfile(tmp_path / f"h_{name}.bin", dtype="<f4").reshape(N)
        assert np.array_equal(h, b[c])
