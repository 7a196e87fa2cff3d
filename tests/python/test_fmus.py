"""The bundled FMUs as fmpy, an importer we did not write, sees them."""

import pathlib

import numpy as np
import pytest
import scipy.signal as sig
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import loop


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_fmpy_validate_reports_no_problems(which, request):
    path = request.getfixturevalue(which)
    assert validate_fmu(path) == []


def test_model_descriptions_carry_units_and_structure(plant_fmu, controller_fmu):
    plant = read_model_description(plant_fmu)
    assert plant.fmiVersion == "2.0"
    assert plant.coSimulation.canHandleVariableCommunicationStepSize
    by_name = {v.name: v for v in plant.modelVariables}
    assert by_name["coil_current"].causality == "input" and by_name["coil_current"].unit == "A"
    assert by_name["rotor_y"].causality == "output" and by_name["rotor_y"].unit == "um"
    assert by_name["film_force"].unit == "N"
    assert all(v.description for v in plant.modelVariables)
    # rotor_y has no direct feedthrough from the coil current: it depends on
    # the (Model Exchange) states only.
    (y_out,) = [u for u in plant.outputs if u.variable.name == "rotor_y"]
    assert y_out.dependencies and all(d.name.startswith("state[") for d in y_out.dependencies)
    assert plant.defaultExperiment.stopTime == "5" or float(plant.defaultExperiment.stopTime) == 5.0
    assert float(plant.defaultExperiment.stepSize) == 1e-4

    controller = read_model_description(controller_fmu)
    by_name = {v.name: v for v in controller.modelVariables}
    assert float(by_name["Kp"].start) == 800 and float(by_name["Ki"].start) == 0.001 and float(by_name["Kd"].start) == 144.66
    # One ModelStructure for both interfaces: the continuous PID's (Model
    # Exchange) output depends on the inputs and its states; under
    # Co-Simulation the sampled output's partials are 0 between steps (a
    # conservative declaration). In Initialization Mode it follows the
    # inputs, Kp, Kd (through measurement_rate) and the limits.
    (u_out,) = controller.outputs
    assert sorted(d.name for d in u_out.dependencies) == [
        "measurement", "measurement_rate", "pid.derivative_filter", "pid.integral", "setpoint"]
    (u_init,) = [u for u in controller.initialUnknowns if u.variable.name == "coil_current"]
    assert sorted(d.name for d in u_init.dependencies) == [
        "Kd", "Kp", "current_max", "current_min", "derivative_filter_time", "derivative_on_measurement",
        "limit_current", "measurement", "measurement_rate", "setpoint"]
    # The plant's flux density follows the current at once.
    (flux,) = [u for u in plant.outputs if u.variable.name == "flux_density"]
    assert [d.name for d in flux.dependencies if not d.name.startswith("state[")] == ["coil_current"]
    assert controller.guid != plant.guid


def test_plant_alone_follows_g1(plant_fmu):
    """fmpy simulate of the plant alone with a 1 A current step: the film force
    is the step response of G1 (eq. 19), exactly, since the input is held."""
    signal = np.array([(0.0, 1.0), (5.0, 1.0)], dtype=[("time", np.float64), ("coil_current", np.float64)])
    result = simulate_fmu(plant_fmu, input=signal, output_interval=0.01, output=["film_force", "rotor_y"])
    t = result["time"]
    _, f = sig.step((loop.G1_NUM, loop.G1_DEN), T=t)
    np.testing.assert_allclose(result["film_force"], f, rtol=1e-6, atol=1e-6)
    # The rotor follows G2 G1: positive, small, and far from its 25 um DC value after 5 s.
    assert 0 < result["rotor_y"][-1] < 25.0


def test_controller_alone(controller_fmu):
    """setpoint 10 um, measurement 0: u_k = Kp e + Ki e t_k = 8000 + 0.01 t_k.
    fmpy sets no input between steps, so after the step from t_k to t_k+1 the
    FMU reports the current held over that step, u_k (documented behaviour:
    a master that sets new inputs first gets the new sample)."""
    h = 0.5
    result = simulate_fmu(controller_fmu, start_values={"setpoint": 10.0}, output_interval=h)
    held_since = np.maximum(result["time"] - h, 0.0)
    np.testing.assert_allclose(result["coil_current"], 8000.0 + 0.001 * 10.0 * held_since, rtol=1e-12)


@pytest.mark.parametrize("row", loop.TABLE4, ids=[r[0] for r in loop.TABLE4])
def test_fmpy_closed_loop_reproduces_table4(plant_fmu, controller_fmu, row):
    name, kp, ki, kd, _, _, _, ref_tr, ref_mp, ref_ts = row
    t, y, _ = loop.fmpy_closed_loop(plant_fmu, controller_fmu, kp, ki, kd)
    tr, mp, ts, itae = loop.metrics(t, y, loop.SETPOINT)
    # The acceptance figures of docs/REFERENCE.md section 1.
    assert tr == pytest.approx(ref_tr, rel=0.02)
    assert ts == pytest.approx(ref_ts, rel=0.02)
    assert mp == pytest.approx(ref_mp, abs=0.3)

    # The independent continuous LTI oracle of the same loop.
    y_c = loop.continuous_oracle(t, kp, ki, kd)
    tr_c, mp_c, ts_c, itae_c = loop.metrics(t, y_c, loop.SETPOINT)
    assert np.max(np.abs(y - y_c)) < 0.01 * loop.SETPOINT
    assert tr == pytest.approx(tr_c, rel=0.01)
    assert ts == pytest.approx(ts_c, rel=0.01)
    assert mp == pytest.approx(mp_c, abs=0.1)
    assert itae == pytest.approx(itae_c, rel=0.01)

    # The exact sampled-data oracle: the FMUs integrate exactly.
    y_d = loop.sampled_oracle(t, kp, ki, kd)
    assert np.max(np.abs(y - y_d)) < 1e-8 * loop.SETPOINT

    # PyFMI's Master order (external input set again after every step, then
    # the connections read and set one after the other) gives the same loop
    # to the bit: the controller's output changes only at fmi2DoStep. Before,
    # it recomputed from the stale measurement, and this row's overshoot was 73 %.
    _, y_pyfmi, u_pyfmi = loop.fmpy_closed_loop(plant_fmu, controller_fmu, kp, ki, kd, order="pyfmi")
    np.testing.assert_array_equal(y_pyfmi, y)


def test_state_serialized_in_one_process_continues_in_another(plant_fmu, controller_fmu, tmp_path):
    """A checkpoint written by another process, restored into fresh instances,
    continues bit-identically with an uninterrupted run."""
    import pathlib
    import subprocess
    import sys

    here = pathlib.Path(__file__).parent
    script = (
        "import sys, loop\n"
        "l = loop.CoupledLoop(sys.argv[1], sys.argv[2])\n"
        "l.run(0, 3000)\n"
        "p, c = l.serialize()\n"
        "open(sys.argv[3], 'wb').write(p)\n"
        "open(sys.argv[4], 'wb').write(c)\n"
    )
    p_file, c_file = tmp_path / "plant.state", tmp_path / "controller.state"
    subprocess.run([sys.executable, "-c", script, plant_fmu, controller_fmu, str(p_file), str(c_file)], cwd=here, check=True)

    uninterrupted = loop.CoupledLoop(plant_fmu, controller_fmu)
    expected = uninterrupted.run(0, 6000)[3000:]
    uninterrupted.free()

    fresh = loop.CoupledLoop(plant_fmu, controller_fmu)
    fresh.restore([p_file.read_bytes(), c_file.read_bytes()])
    assert fresh.run(3000, 6000) == expected
    fresh.free()


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_binary_loads_on_glibc_2_17(which, request, tmp_path):
    """The shared library needs no GLIBC symbol version above 2.17 (built by
    cargo-zigbuild; `mrf-tools bundle --native` would need this machine's)."""
    import re
    import subprocess
    import zipfile

    path = request.getfixturevalue(which)
    with zipfile.ZipFile(path) as z:
        (name,) = [n for n in z.namelist() if n.startswith("binaries/linux64/") and n.endswith(".so")]
        so = tmp_path / pathlib.Path(name).name
        so.write_bytes(z.read(name))
    symbols = subprocess.run(["objdump", "-T", str(so)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(map(int, v)) for v in re.findall(r"GLIBC_(\d+)\.(\d+)", symbols)}
    assert versions, "the library links against glibc"
    assert max(versions) <= (2, 17), f"needs GLIBC_{max(versions)}"


def _physics_run(plant_fmu, model):
    """A 0.04 A (1 mT) current step at 0.05 s, 0.3 s on the default 60 x 11 film grid."""
    signal = np.array(
        [(0.0, 0.0), (0.05, 0.0), (0.05, 0.04), (0.3, 0.04)],
        dtype=[("time", np.float64), ("coil_current", np.float64)],
    )
    return simulate_fmu(
        plant_fmu,
        start_values={"model": model},
        input=signal,
        stop_time=0.3,
        output_interval=1e-3,
        output=["rotor_y", "film_force", "x1", "y1", "x2", "y2", "eccentricity_ratio", "min_film_thickness", "flux_density"],
    )


def test_plant_model_enumeration_is_declared(plant_fmu):
    md = read_model_description(plant_fmu)
    (model,) = [v for v in md.modelVariables if v.name == "model"]
    assert model.type == "Enumeration" and model.variability == "fixed" and int(model.start) == 1
    (plant_model,) = [t for t in md.typeDefinitions if t.name == "PlantModel"]
    assert [(i.name, int(i.value)) for i in plant_model.items] == [
        ("transfer_function", 1),
        ("linearized", 2),
        ("nonlinear", 3),
    ]
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["external_load"].causality == "input" and by_name["external_load"].unit == "N"
    for name in ["x1", "y1", "x2", "y2", "min_film_thickness"]:
        assert by_name[name].unit == "um"
    assert by_name["flux_density"].unit == "mT"
    assert float(by_name["bearing.radial_clearance"].min) > 0


def test_physics_models_run_in_fmpy_and_agree_at_a_small_perturbation(plant_fmu):
    """the plant runs in fmpy in each model, and
    `linearized` agrees with `nonlinear` for a small current step."""
    lin = _physics_run(plant_fmu, 2)
    nl = _physics_run(plant_fmu, 3)
    tf = _physics_run(plant_fmu, 1)
    for r in (lin, nl, tf):
        for name in r.dtype.names:
            assert np.all(np.isfinite(r[name])), name
    # At rest in the equilibrium until the step: the journal sits low and to the side.
    assert abs(nl["rotor_y"][10]) < 1e-6 and nl["y1"][0] < -20 and nl["x1"][0] > 20
    assert 0.3 < nl["eccentricity_ratio"][0] < 0.9
    np.testing.assert_allclose(nl["min_film_thickness"][0], 100 * (1 - nl["eccentricity_ratio"][0]), rtol=1e-9)
    assert nl["flux_density"][-1] == pytest.approx(1.0)
    # The field lifts the rotor; the two physics models agree within 3 %.
    assert lin["rotor_y"][-1] > 0.05
    np.testing.assert_allclose(nl["rotor_y"][-1], lin["rotor_y"][-1], rtol=0.03)
    np.testing.assert_allclose(nl["y1"], lin["y1"], atol=0.03 * lin["rotor_y"][-1])
    # The identified model has no film: 0 there, one displacement.
    assert np.all(tf["eccentricity_ratio"] == 0) and np.all(tf["y1"] == tf["rotor_y"])
