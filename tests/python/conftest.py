"""Shared fixtures for the Python client tests: the `squall` binary under test.

`cargo xtask test` builds the binary and sets SQUALL_BIN to it; run by hand without it,
the tests fall back to `cargo run -p squall-cli`.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _command():
    exe = os.environ.get("SQUALL_BIN")
    if exe:
        return [exe]
    return ["cargo", "run", "--quiet", "--locked", "--package", "squall-cli", "--"]


@pytest.fixture(scope="session")
def squall():
    """Run `squall ARGS…`; returns the CompletedProcess (text), failing the test on a
    non-zero exit unless check=False."""
    cmd = _command()

    def run(*args, check=True):
        p = subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True, cwd=ROOT)
        if check and p.returncode != 0:
            raise AssertionError(f"squall {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
        return p

    return run
