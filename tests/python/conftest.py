"""Shared fixtures of the Python module's tests: the built tridem CLI and one tiny run file."""
import os
import subprocess

import pytest

import tridem

# A few hundred discs, a few thousand steps: a second or two (the readers tests' tiny model).
TINY = {"particles": 300, "cover-thickness": 10.0, "steps": 4000, "slip-per-step": 1e-3,
        "frames": [1000, 2000, 4000], "windows": ["1000_2000"], "tip-every": 250, "threads": 1}


def tridem_cli(*args, check=True):
    """Runs the built `tridem` (TRIDEM_EXE) and returns the CompletedProcess."""
    return subprocess.run([os.environ["TRIDEM_EXE"], *map(str, args)], capture_output=True,
                          text=True, check=check)


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("run") / "tiny.h5"
    tridem.simulate(TINY, path).close()
    return path
