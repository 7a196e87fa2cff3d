"""Shared fixtures: the bundled FMUs (./test.sh bundles them first)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("MRF_FMU_DIR", ROOT / "target" / "fmu"))


def _current(path):
    """`path`, which must exist and be bundled from the working tree's sources
    (the fingerprint `mrf-tools bundle` writes beside it): never a stale FMU."""
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo run -p mrf-tools -- bundle` first (./test.sh does)")
    check = subprocess.run(
        ["cargo", "run", "-q", "-p", "integration-tests", "--bin", "fmu-current", "--", str(path)],
        cwd=ROOT, capture_output=True, text=True)
    if check.returncode != 0:
        pytest.fail(check.stderr.strip() or f"cannot check {path}")
    return str(path)


def _fmu(name):
    return _current(FMU_DIR / name)


@pytest.fixture(scope="session")
def plant_fmu():
    return _fmu("MrfBearingPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu():
    return _fmu("IgwoPidController.fmu")


FMU3_DIR = pathlib.Path(os.environ.get("MRF_FMU3_DIR", ROOT / "target" / "fmu3"))


def _fmu3(name):
    return _current(FMU3_DIR / name)


@pytest.fixture(scope="session")
def plant_fmu3():
    return _fmu3("MrfBearingPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu3():
    return _fmu3("IgwoPidController.fmu")
