"""Model Exchange: both FMUs also integrate under the importer's
own solver. Oracles: fmpy's CVode run against the Co-Simulation run of the
same FMU, and the continuous loop of the paper (scipy.signal) against the
two ME FMUs integrated by scipy's stiff solvers."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from loop import TABLE4, SETPOINT, continuous_oracle, metrics
from model_exchange import MeLoop

PHYSICS_GRID = {"grid.n_theta": 36, "grid.n_z": 7}


def test_both_interfaces_in_one_description(plant_fmu, controller_fmu):
    for path, states in [(plant_fmu, 16), (controller_fmu, 2)]:
        md = read_model_description(path)
        assert md.modelExchange is not None and md.coSimulation is not None
        assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
        assert md.modelExchange.providesDirectionalDerivative
        assert len(md.derivatives) == states
        for d in md.derivatives:
            # Each derivative names its state, and its dependencies are
            # written (a missing attribute would mean "depends on everything").
            assert d.variable.derivative is not None
            assert d.dependencies is not None
    plant = read_model_description(plant_fmu)
    assert plant.numberOfEventIndicators == 1
    names = {v.name: v for v in plant.modelVariables}
    assert names["rotor_y_rate"].causality == "output"
    controller = {v.name: v for v in read_model_description(controller_fmu).modelVariables}
    assert controller["measurement_rate"].causality == "input"


def _without_repeated_times(result):
    """fmpy records an input's event time twice, before and after the jump;
    its co-simulation run samples the outputs there before applying the new
    input, so keep the row before."""
    t = result["time"]
    keep = np.insert(t[1:] != t[:-1], 0, True)
    return result[keep]


@pytest.mark.parametrize(
    "model, start, stop",
    [
        ("transfer_function", {}, 2.0),
        ("linearized", {"model": 2, **PHYSICS_GRID}, 0.3),
    ],
)
def test_cvode_run_agrees_with_cosimulation_for_a_current_step(plant_fmu, model, start, stop):
    """A 1 A step of the coil current at 0.05 s: fmpy's CVode (Model Exchange)
    and the exactly integrated Co-Simulation run agree to 1e-6 of the step
    response."""
    inputs = np.array([(0.0, 0.0), (0.05, 0.0), (0.05, 1.0), (stop, 1.0)],
                      dtype=[("time", float), ("coil_current", float)])
    outputs = ["rotor_y", "film_force", "y1", "rotor_y_rate"]
    common = dict(stop_time=stop, output_interval=stop / 200, input=inputs, start_values=start, output=outputs)
    me = _without_repeated_times(simulate_fmu(plant_fmu, fmi_type="ModelExchange", relative_tolerance=1e-10, **common))
    cs = simulate_fmu(plant_fmu, fmi_type="CoSimulation", **common)
    assert np.array_equal(me["time"], cs["time"])
    for name in outputs:
        scale = np.max(np.abs(cs[name]))
        assert scale > 0, f"{model}: {name} does not respond"
        error = np.max(np.abs(me[name] - cs[name]))
        assert error <= 1e-6 * scale, f"{model}: {name} differs by {error:.3e} (response {scale:.3e})"


def test_nonlinear_model_under_cvode_agrees_with_its_cosimulation(plant_fmu):
    """The nonlinear model under Model Exchange (both films re-solved in
    every derivative evaluation) against its own Co-Simulation run with
    internal steps of 2 us, a 1 A step over 20 ms, both films converged to
    1e-14 of the pressure. Measured agreement (of the step response): rotor_y
    and y1 5e-7, x1 5e-6, the velocity and the eccentricity 7e-5; asserted at
    2e-6, 1e-5 and 2e-4 (the x motion is the cross-coupling's, a hundredth of
    the y motion, so its relative error is the larger)."""
    stop = 0.02
    inputs = np.array([(0.0, 0.0), (0.002, 0.0), (0.002, 1.0), (stop, 1.0)],
                      dtype=[("time", float), ("coil_current", float)])
    start = {"model": 3, **PHYSICS_GRID}
    outputs = ["rotor_y", "y1", "x1", "rotor_y_rate", "eccentricity_ratio"]
    common = dict(stop_time=stop, output_interval=stop / 100, input=inputs, output=outputs)
    me = _without_repeated_times(simulate_fmu(plant_fmu, fmi_type="ModelExchange", relative_tolerance=1e-10,
                                              start_values=start, **common))
    cs = simulate_fmu(plant_fmu, fmi_type="CoSimulation",
                      start_values={**start, "nonlinear.max_internal_step": 2e-6, "grid.tolerance": 1e-14}, **common)
    assert np.array_equal(me["time"], cs["time"])
    for name, bound in [("rotor_y", 2e-6), ("y1", 2e-6), ("x1", 1e-5), ("rotor_y_rate", 2e-4),
                        ("eccentricity_ratio", 2e-4)]:
        response = np.max(np.abs(cs[name] - cs[name][0]))
        error = np.max(np.abs(me[name] - cs[name]))
        assert response > 0 and error <= bound * response, f"{name}: {error:.3e} of {response:.3e}"


@pytest.mark.parametrize("row", TABLE4, ids=[r[0] for r in TABLE4])
def test_me_closed_loop_reproduces_the_continuous_table4(plant_fmu, controller_fmu, row):
    """The two ME FMUs, integrated by a stiff variable-step solver (Radau),
    give tr, Mp and ts of the continuous loop within 0.5 % of the
    continuous oracle (scipy.signal on G1 G2 and the PID), and near the
    python-control figures of docs/REFERENCE.md section 1."""
    name, kp, ki, kd, *_, ref_tr, ref_mp, ref_ts = row
    t = np.linspace(0.0, 5.0, 5001)
    loop = MeLoop(plant_fmu, controller_fmu, kp, ki, kd, SETPOINT)
    try:
        y, sol = loop.simulate(t)
    finally:
        loop.free()
    tr, mp, ts, _ = metrics(t, y, SETPOINT)
    otr, omp, ots, _ = metrics(t, continuous_oracle(t, kp, ki, kd), SETPOINT)
    print(f"{name}: ME loop tr {tr:.4f} s Mp {mp:.3f} % ts {ts:.4f} s; oracle {otr:.4f} {omp:.3f} {ots:.4f}; "
          f"{sol.nfev} evaluations")
    for got, want, what in [(tr, otr, "tr"), (mp, omp, "Mp"), (ts, ots, "ts")]:
        assert abs(got - want) <= 5e-3 * abs(want), f"{name}: {what} {got} against the oracle's {want}"
    for got, want, what in [(tr, ref_tr, "tr"), (mp, ref_mp, "Mp"), (ts, ref_ts, "ts")]:
        assert abs(got - want) <= 1e-2 * abs(want), f"{name}: {what} {got} against docs/REFERENCE.md's {want}"
