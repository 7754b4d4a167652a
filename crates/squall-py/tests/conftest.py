"""Shared fixtures for the `squall` Python package's tests: the `squall` CLI they are held to.

`cargo xtask test` builds the CLI and sets SQUALL_BIN to it; run by hand without it, the
tests fall back to `cargo run -p squall-cli`.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _command():
    exe = os.environ.get("SQUALL_BIN")
    if exe:
        return [exe]
    return ["cargo", "run", "--quiet", "--locked", "--package", "squall-cli", "--"]


@pytest.fixture(scope="session")
def root():
    """The workspace root."""
    return ROOT


@pytest.fixture(scope="session")
def squall_cli():
    """Run `squall ARGS…` in the workspace root; returns the CompletedProcess (text),
    failing the test on a non-zero exit."""
    cmd = _command()

    def run(*args):
        p = subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True, cwd=ROOT)
        if p.returncode != 0:
            raise AssertionError(f"squall {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
        return p

    return run
