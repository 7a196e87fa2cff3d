"""libcosim (libcosimpy from PyPI), an industrial co-simulation master, loads
the SSP package of the closed loop (`mrf-tools ssp`) and runs it; its result
agrees with our master run with the same coupling scheme."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import loop
from conftest import FMU_DIR, ROOT

pytest.importorskip("libcosimpy")
from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402

TOOLS = pathlib.Path(os.environ.get("MRF_TOOLS_BIN", ROOT / "target" / "debug" / "mrf-tools"))


def libcosim_rotor_y():
    ssp = FMU_DIR / "closed_loop.ssp"
    if not ssp.exists():
        pytest.fail(f"{ssp} is missing: run `cargo run -p mrf-tools -- ssp` (./test.sh does)")
    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=int(loop.STEP * 1e9))
    assert execution.num_slaves() == 2
    series = CosimObserver.create_time_series(buffer_size=60000)
    execution.add_observer(series)
    plant = execution.slave_index_from_instance_name("plant")
    execution.slave_index_from_instance_name("controller")
    series.start_time_series(plant, 1, CosimVariableType.REAL)  # vr 1 = rotor_y
    assert execution.simulate_until(int(loop.STOP * 1e9))
    times_ns, _steps, y = series.time_series_real_samples(plant, 1, from_step=0, sample_count=60000)
    return np.array(times_ns) * 1e-9, np.array(y)


def our_master(tmp_path, coupling):
    out = tmp_path / f"{coupling}.csv"
    subprocess.run([str(TOOLS), "simulate", "--fmu-dir", str(FMU_DIR), "--coupling", coupling, "--output", str(out)], check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def test_libcosim_runs_the_ssp_and_agrees_with_our_master(tmp_path):
    t, y = libcosim_rotor_y()
    assert len(t) >= 50000
    ours = our_master(tmp_path, "jacobi")
    n = len(t)
    np.testing.assert_allclose(t, ours["time"][:n], atol=1e-9)
    # libcosim's fixed-step algorithm is Jacobi: all outputs, then all inputs.
    assert np.max(np.abs(y - ours["rotor_y"][:n])) < 1e-6
    # The sampled controller's one-step delay leaves Table 4's IGWO row in
    # place (docs/REFERENCE.md section 1: tr 0.3189 s, Mp 3.91 %, ts 0.879 s).
    tr, mp, ts, _ = loop.metrics(t, y, loop.SETPOINT)
    assert tr == pytest.approx(0.3189, rel=0.02)
    assert mp == pytest.approx(3.91, abs=0.3)
    assert ts == pytest.approx(0.879, rel=0.02)
    # The controller samples at fmi2DoStep, so the order of the calls at a
    # point does not matter: the option kept for old scripts runs the same loop.
    gauss_seidel = our_master(tmp_path, "gauss-seidel")
    np.testing.assert_array_equal(gauss_seidel["rotor_y"], ours["rotor_y"])
