"""Shared fixtures: the bundled FMUs (./test.sh bundles them first)."""

import os
import pathlib
import subprocess
import zipfile

import numpy as np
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


TOOLS = pathlib.Path(os.environ.get("MRF_TOOLS_BIN", ROOT / "target" / "debug" / "mrf-tools"))


def our_master(tmp_path, coupling):
    """`mrf-tools simulate --coupling COUPLING` of the default experiment (the
    IGWO row), its CSV read back with a column per name."""
    out = tmp_path / f"{coupling}.csv"
    subprocess.run(
        [str(TOOLS), "simulate", "--fmu-dir", str(FMU_DIR), "--coupling", coupling, "--output", str(out)],
        check=True,
        capture_output=True,
    )
    return np.genfromtxt(out, delimiter=",", names=True)


def current_ssp(fmu_dir):
    """`<fmu_dir>/closed_loop.ssp`, which must exist and carry the FMUs of
    `fmu_dir` byte for byte, themselves bundled from the working tree's
    sources: never a stale package."""
    ssp = fmu_dir / "closed_loop.ssp"
    if not ssp.exists():
        pytest.fail(f"{ssp} is missing: run `cargo run -p mrf-tools -- ssp` (./test.sh does)")
    with zipfile.ZipFile(ssp) as archive:
        for name in ("MrfBearingPlant.fmu", "IgwoPidController.fmu"):
            bundled = pathlib.Path(_current(fmu_dir / name)).read_bytes()
            if archive.read(f"resources/{name}") != bundled:
                pytest.fail(f"{ssp} holds another {name} than {fmu_dir}: run `cargo run -p mrf-tools -- ssp` again")
    return ssp


@pytest.fixture(scope="session")
def binding():
    """The Dask driver of the working tree's mrf-py (test_dask.py,
    test_dask_cli.py), its wheel built again if a source changed
    (install-test-deps.sh's step: nothing to do when current)."""
    subprocess.run(["bash", "-c", "source scripts/lib.sh && venv_wheel mrf-py"], cwd=ROOT, check=True)
    import mrf_bearing_py.dask_study as driver
    return driver
