"""Shared fixtures of the Python module's tests (run by CTest: tests/CMakeLists.txt sets
PYTHONPATH to the build's python/ folder and FLEMC_BINARY to the flemc program)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEMO_CONFIG = ROOT / "data" / "configs" / "demo.yaml"


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def demo_config_path():
    return DEMO_CONFIG


@pytest.fixture(scope="session")
def flemc_binary():
    binary = os.environ.get("FLEMC_BINARY")
    if not binary:
        pytest.fail("FLEMC_BINARY is not set (run the tests through ctest)")
    return binary


@pytest.fixture(scope="session")
def run_cli(flemc_binary):
    """Runs `flemc ARGS...`, fails the test on a non-zero exit."""

    def run(*args):
        result = subprocess.run([flemc_binary, *map(str, args)], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        return result

    return run


def read_csv_columns(path):
    """The columns of a CSV with a header line as float arrays (numbers parse exactly)."""
    import numpy as np

    with open(path) as f:
        header = f.readline().strip().split(",")
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}
