"""libcosim (libcosimpy from PyPI), an industrial co-simulation master, loads
the SSP package of the closed loop (`mrf-tools ssp`) and runs it with what
the package says alone (its step, its parameters): Table 4's IGWO row, and
the trajectory of our master run with the same coupling scheme."""

import numpy as np
import pytest

import loop
from conftest import FMU_DIR, current_ssp, our_master

pytest.importorskip("libcosimpy")
from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402


def libcosim_rotor_y():
    ssp = current_ssp(FMU_DIR)
    log_output_level(CosimLogLevel.ERROR)
    # No step given: libcosim takes the algorithm and its step from the SSD.
    execution = CosimExecution.from_ssp_file(str(ssp))
    assert execution.num_slaves() == 2
    series = CosimObserver.create_time_series(buffer_size=60000)
    execution.add_observer(series)
    plant = execution.slave_index_from_instance_name("plant")
    execution.slave_index_from_instance_name("controller")
    series.start_time_series(plant, 1, CosimVariableType.REAL)  # vr 1 = rotor_y
    assert execution.simulate_until(int(loop.STOP * 1e9))
    times_ns, _steps, y = series.time_series_real_samples(plant, 1, from_step=0, sample_count=60000)
    return np.array(times_ns) * 1e-9, np.array(y)


def test_libcosim_runs_the_ssp_and_agrees_with_our_master(tmp_path):
    t, y = libcosim_rotor_y()
    # The SSD's step, 1e-4 s (libcosim's observer holds 0 ... 4.9999 s; at
    # OMSimulator's fallback of 1e-3 s there would be 5,000 samples).
    assert len(t) == 50000 and np.allclose(np.diff(t), loop.STEP, atol=1e-12)
    ours = our_master(tmp_path, "jacobi")
    n = len(t)
    np.testing.assert_allclose(t, ours["time"][:n], atol=1e-9)
    # libcosim's fixed-step algorithm is Jacobi: all outputs, then all inputs.
    assert np.max(np.abs(y - ours["rotor_y"][:n])) < 1e-6
    # Table 4's IGWO row as `reproduce` prints it (README): tr 0.3188 s,
    # Mp 3.91 %, ts 0.878 s, ITAE 0.5674 um s^2; the setpoint of 10 um and
    # the gains come from the SSD's parameter set.
    tr, mp, ts, itae = loop.metrics(t, y, loop.SETPOINT)
    assert (round(tr, 4), round(mp, 2), round(ts, 3), round(itae, 4)) == (0.3188, 3.91, 0.878, 0.5674)
