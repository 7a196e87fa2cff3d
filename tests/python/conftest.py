"""Shared fixtures: the bundled FMUs (./test.sh bundles them first)."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("MRF_FMU_DIR", ROOT / "target" / "fmu"))


def _fmu(name):
    path = FMU_DIR / name
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo run -p mrf-tools -- bundle` first (./test.sh does)")
    return str(path)


@pytest.fixture(scope="session")
def plant_fmu():
    return _fmu("MrfBearingPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu():
    return _fmu("IgwoPidController.fmu")


FMU3_DIR = pathlib.Path(os.environ.get("MRF_FMU3_DIR", ROOT / "target" / "fmu3"))


def _fmu3(name):
    path = FMU3_DIR / name
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo run -p mrf-tools -- bundle` first (./test.sh does)")
    return str(path)


@pytest.fixture(scope="session")
def plant_fmu3():
    return _fmu3("MrfBearingPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu3():
    return _fmu3("IgwoPidController.fmu")
