"""ecos (ecospy from PyPI), another co-simulation engine, loads the SSP
package of the closed loop (`mrf-tools ssp`). ecos applies a parameter set
only when `init` names it (docs/fmi.md, "The SSP package"): named, it runs our
master's Jacobi loop; unnamed, the setpoint stays at the FMU's start 0."""

import numpy as np
import pytest
from ecospy import EcosSimulation

import loop
from conftest import FMU_DIR, current_ssp, our_master


def ecos_run(parameter_set, steps):
    """rotor_y at t_0 ... t_steps and the controller's setpoint, ecos stepping
    at the SSD's 1e-4 s (ecos takes the step from its caller)."""
    ssp = current_ssp(FMU_DIR)
    sim = EcosSimulation(step_size=loop.STEP, ssp_path=str(ssp))
    try:
        sim.init(parameter_set=parameter_set)
        y = [sim.get_real("plant::rotor_y")]
        for _ in range(steps):
            sim.step()
            y.append(sim.get_real("plant::rotor_y"))
        return np.array(y), sim.get_real("controller::setpoint")
    finally:
        sim.terminate()
        sim.free()


def test_ecos_with_the_named_set_runs_our_jacobi_loop(tmp_path):
    t = loop.time_grid()
    y, setpoint = ecos_run("step", len(t) - 1)
    assert setpoint == loop.SETPOINT
    assert np.max(np.abs(y - our_master(tmp_path, "jacobi")["rotor_y"])) < 1e-6
    tr, mp, ts, itae = loop.metrics(t, y, loop.SETPOINT)
    assert (round(tr, 4), round(mp, 2), round(ts, 3), round(itae, 4)) == (0.3188, 3.91, 0.878, 0.5674)


def test_ecos_without_a_name_applies_no_set():
    y, setpoint = ecos_run(None, 100)
    assert setpoint == 0.0
    assert np.all(y == 0.0)
