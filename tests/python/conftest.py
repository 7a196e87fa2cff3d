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
