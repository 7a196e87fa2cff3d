"""The Reference FMUs' models rewritten on the toolkit (examples/fmus/, bundled
by `mrf-tools bundle --examples` into target/fmu-examples/2.0 and 3.0): every
one passes `fmpy validate`, and its results under fmpy, Co-Simulation (the
layer's Runge-Kutta with event handling) and Model Exchange (fmpy's CVode),
match the equations' known solutions or an independent scipy integration
(StateSpace: the matrix exponential)."""

import json
import math
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from scipy.integrate import solve_ivp

from conftest import ROOT, TOOLS, _current

EXAMPLES = ROOT / "target" / "fmu-examples"
MODELS = ["BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "VanDerPol"]
VERSIONS = ["2.0", "3.0"]
# FMI 3.0 only, as the Reference FMUs have it: FMI 2.0 has no arrays.
MODELS3 = ["StateSpace"]
# Every bundled example: (version, model).
ALL_EXAMPLES = [(v, m) for v in VERSIONS for m in MODELS] + [("3.0", m) for m in MODELS3]
INTERFACES = ["CoSimulation", "ModelExchange"]
# Co-Simulation: fourth-order Runge-Kutta with 1 ms substeps (fmu-export's
# ode/integrator.rs); Model Exchange: fmpy's CVode at this relative tolerance.
TOLERANCE = {"CoSimulation": 1e-8, "ModelExchange": 1e-5}


def example(version, model):
    return _current(EXAMPLES / version / f"{model}.fmu")


def simulate(version, model, interface, **options):
    options.setdefault("relative_tolerance", 1e-9)
    return simulate_fmu(example(version, model), fmi_type=interface, **options)


@pytest.mark.parametrize("version, model", ALL_EXAMPLES)
def test_fmpy_validate_finds_no_problem(version, model):
    assert validate_fmu(example(version, model)) == []


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_dahlquist_is_the_exponential_decay(version, interface):
    k = 0.7
    r = simulate(version, "Dahlquist", interface, start_values={"k": k}, output_interval=0.1)
    assert r["time"][-1] == pytest.approx(10.0)
    np.testing.assert_allclose(r["x"], np.exp(-k * r["time"]), rtol=0, atol=TOLERANCE[interface])


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_van_der_pol_follows_an_independent_scipy_integration(version, interface):
    mu = 1.5
    r = simulate(version, "VanDerPol", interface, start_values={"mu": mu}, output_interval=0.05)
    oracle = solve_ivp(lambda t, x: [x[1], mu * (1 - x[0] ** 2) * x[1] - x[0]], (0, 20), [2.0, 0.0],
                       method="DOP853", rtol=1e-12, atol=1e-12, t_eval=r["time"])
    # The oscillation amplifies a relative error about 100 times over 20 s.
    atol = 100 * TOLERANCE[interface]
    np.testing.assert_allclose(r["x0"], oracle.y[0], rtol=0, atol=atol)
    np.testing.assert_allclose(r["x1"], oracle.y[1], rtol=0, atol=atol)


def bouncing_ball(t, h0=1.0, g=9.81, e=0.7, v_min=0.1):
    """The exact trajectory: free fall, each impact v -> -e v, at rest once
    the rebound speed is below v_min (the Reference FMU's equations).
    Returns h, v and the impact times."""
    impact = math.sqrt(2 * h0 / g)
    impacts, speed = [impact], e * g * impact
    flights = []  # (start time, upward speed)
    while speed >= v_min:
        flights.append((impacts[-1], speed))
        impacts.append(impacts[-1] + 2 * speed / g)
        speed *= e
    h, v = np.zeros_like(t), np.zeros_like(t)
    falling = t < impacts[0]
    h[falling], v[falling] = h0 - g / 2 * t[falling] ** 2, -g * t[falling]
    for start, up in flights:
        inside = (t >= start) & (t < start + 2 * up / g)
        s = t[inside] - start
        h[inside], v[inside] = up * s - g / 2 * s**2, up - g * s
    return h, v, np.array(impacts)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_bouncing_ball_bounces_at_the_exact_times_and_heights(version, interface):
    r = simulate(version, "BouncingBall", interface, output_interval=0.01)
    h, v, impacts = bouncing_ball(r["time"])
    assert len(impacts) == 11  # ten rebounds; the 11th leaves 0.7^11 * 4.43 m/s < v_min: at rest
    # Heights everywhere; speeds away from the impacts, where they jump.
    atol = 100 * TOLERANCE[interface]
    np.testing.assert_allclose(r["h"], h, rtol=0, atol=atol)
    clear = np.min(np.abs(r["time"][:, None] - impacts[None, :]), axis=1) > 1e-3
    np.testing.assert_allclose(r["v"][clear], v[clear], rtol=0, atol=100 * atol)
    resting = r["time"] > impacts[-1] + 1e-3
    assert resting.any() and np.all(r["v"][resting] == 0.0)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_stair_counts_the_seconds_by_time_events_and_ends_at_ten(version, interface):
    r = simulate(version, "Stair", interface, output_interval=0.25)
    t, counter = r["time"], r["counter"]
    # Stopped by terminateSimulation at t = 9 s, when counter reached 10.
    assert t[-1] == pytest.approx(9.0)
    # Between the events the count of the seconds passed; at t = k s (where
    # Model Exchange records the values before and after the event) k + 1.
    between = (t < 9) & (np.abs(t - np.round(t)) > 1e-6)
    np.testing.assert_array_equal(counter[between], 1 + np.floor(t[between]))
    for k in range(1, 9):
        assert k + 1 in counter[np.isclose(t, k)], k
    if interface == "CoSimulation":
        assert counter[-1] == 10  # the step that ends at 9 s holds the last event


# The Reference FMU's Feedthrough_in.csv: every integer type at its minimum,
# from t = 1 s at its maximum (FMI 3.0); FMI 2.0 has Int32 only.
INTEGER_RANGES = {"Int8": (-2**7, 2**7 - 1), "UInt8": (0, 2**8 - 1), "Int16": (-2**15, 2**15 - 1),
                  "UInt16": (0, 2**16 - 1), "Int32": (-2**31, 2**31 - 1), "UInt32": (0, 2**32 - 1),
                  "Int64": (-2**63, 2**63 - 1), "UInt64": (0, 2**64 - 1)}
FMI2_TYPES = {"Float64", "Int32", "Boolean", "String", "Enumeration"}


def feedthrough_input(version, interface):
    """The integer steps of Feedthrough_in.csv and, under Model Exchange, a
    ramp 3 t of the continuous Float64 (and FMI 3.0 Float32) input."""
    integers = [t for t in INTEGER_RANGES if version == "3.0" or t in FMI2_TYPES]
    ramps = [] if interface == "CoSimulation" else ["Float64"] + (["Float32"] if version == "3.0" else [])
    dtype = [("time", float)] + [(f"{t}_input", np.int64 if t != "UInt64" else np.uint64) for t in integers]
    dtype += [(f"{t}_continuous_input", np.float64 if t == "Float64" else np.float32) for t in ramps]
    rows = [(0.0, *(INTEGER_RANGES[t][0] for t in integers), *(0.0 for _ in ramps)),
            (1.0, *(INTEGER_RANGES[t][1] for t in integers), *(3.0 for _ in ramps)),
            (2.0, *(INTEGER_RANGES[t][1] for t in integers), *(6.0 for _ in ramps))]
    return np.array(rows, dtype=dtype), integers, ramps


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_feedthrough_passes_every_input_to_its_output(version, interface):
    signals, integers, ramps = feedthrough_input(version, interface)
    starts = {"Float64_continuous_input": 1.25, "Float64_discrete_input": -2.5, "Boolean_input": True,
              "Enumeration_input": 2, "String_input": "passed through"}
    if version == "3.0":
        starts.update({"Float32_continuous_input": 0.75, "Float32_discrete_input": -0.125,
                       "Binary_input": "00ff10"})
    texts = []  # (String_output, Binary_output) after every step, read with fmpy's getters

    def read_texts(time, recorder):
        fmu = recorder.fmu
        text = fmu.getString([30])[0]  # fmpy: bytes from FMI 2.0, str from FMI 3.0
        texts.append((text.decode() if isinstance(text, bytes) else text,
                      fmu.getBinary([32])[0] if version == "3.0" else None))
        return True

    r = simulate(version, "Feedthrough", interface, start_values=starts, output_interval=0.25, input=signals,
                 step_finished=read_texts)
    t = r["time"]
    for name in ramps:
        # fmpy interpolates the continuous input linearly: 3 t.
        np.testing.assert_allclose(r[f"{name}_continuous_output"], 3 * t, rtol=0, atol=1e-6)
    for name in {"Float64", "Float32"} - set(ramps) if version == "3.0" else {"Float64"} - set(ramps):
        assert np.all(r[f"{name}_continuous_output"] == starts[f"{name}_continuous_input"]), name
    assert np.all(r["Float64_discrete_output"] == -2.5)
    if version == "3.0":
        assert np.all(r["Float32_discrete_output"] == -0.125)
    for name in integers:
        low, high = INTEGER_RANGES[name]
        out = r[f"{name}_output"].astype(object)  # exact for the 64-bit extremes
        # Before 1 s the minimum; from 1 s (after the event, where Model
        # Exchange records both sides) the maximum.
        assert all(x == low for x in out[t < 1 - 1e-9]), name
        assert all(x == high for x in out[t > 1 + 1e-9]), name
    assert np.all(r["Boolean_output"])
    assert np.all(r["Enumeration_output"] == 2)
    assert texts and all(s == "passed through" for s, _ in texts), texts[:3]
    if version == "3.0":
        assert all(b == bytes([0x00, 0xFF, 0x10]) for _, b in texts), texts[:3]


def test_feedthrough_declares_the_reference_fmus_variables():
    """The FMI 3.0 description has every type of the Reference FMU's, under
    its names and value references; FMI 2.0 those FMI 2.0 has."""
    from fmpy import read_model_description
    expected3 = {"Float32_continuous_input": (1, "Float32"), "Float32_discrete_output": (4, "Float32"),
                 "Float64_fixed_parameter": (5, "Float64"), "Float64_tunable_parameter": (6, "Float64"),
                 "Float64_continuous_output": (8, "Float64"), "Float64_discrete_input": (9, "Float64"),
                 **{f"{t}_input": (11 + 2 * i, t) for i, t in enumerate(INTEGER_RANGES)},
                 **{f"{t}_output": (12 + 2 * i, t) for i, t in enumerate(INTEGER_RANGES)},
                 "Boolean_input": (27, "Boolean"), "Boolean_output": (28, "Boolean"),
                 "String_input": (29, "String"), "String_output": (30, "String"),
                 "Binary_input": (31, "Binary"), "Binary_output": (32, "Binary"),
                 "Enumeration_input": (33, "Enumeration"), "Enumeration_output": (34, "Enumeration")}
    fmi2_name = {"Float64": "Real", "Int32": "Integer"}
    for version in VERSIONS:
        got = {v.name: (v.valueReference, v.type) for v in read_model_description(example(version, "Feedthrough")).modelVariables}
        for name, (vr, type_) in expected3.items():
            if version == "3.0":
                assert got.get(name) == (vr, type_), name
            elif type_ in FMI2_TYPES:
                assert got.get(name) == (vr, fmi2_name.get(type_, type_)), name
            else:
                assert name not in got, name


# The Reference FMU's StateSpace: A = B = C = D = I (3 x 3), x0 = 0, u = (1, 2, 3).
IDENTITY = np.eye(3)
STATE_SPACE_DEFAULT = dict(A=IDENTITY, B=IDENTITY, C=IDENTITY, D=IDENTITY, x0=np.zeros(3), u=np.array([1.0, 2.0, 3.0]))
# A damped oscillator in x0, x1 coupled to a decay in x2, with B, C, D full.
STATE_SPACE_COUPLED = dict(A=np.array([[-0.2, 2.0, 0.0], [-2.0, -0.2, 0.0], [0.5, 0.0, -1.0]]),
                           B=np.array([[1.0, 0.0, -1.0], [0.0, 0.5, 0.0], [0.0, 0.0, 2.0]]),
                           C=np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0], [1.0, -1.0, 0.5]]),
                           D=np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.3]]),
                           x0=np.array([1.0, -1.0, 0.5]), u=np.array([0.5, -1.0, 0.25]))


def state_space_solution(t, A, B, C, D, x0, u):
    """y(t) = C x(t) + D u for a constant u, with the exact
    x(t) = e^{A t} x0 + int_0^t e^{A s} ds B u from one matrix exponential
    of the augmented matrix [[A, B u], [0, 0]] (Van Loan)."""
    from scipy.linalg import expm
    n = len(x0)
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n], augmented[:n, n] = A, B @ u
    x = np.array([(expm(augmented * ti) @ np.append(x0, 1.0))[:n] for ti in t])
    return x @ C.T + D @ u


@pytest.mark.parametrize("interface", INTERFACES)
@pytest.mark.parametrize("case", ["reference", "coupled"])
def test_state_space_is_the_matrix_exponential_solution(interface, case):
    m = STATE_SPACE_DEFAULT if case == "reference" else STATE_SPACE_COUPLED
    starts = {} if case == "reference" else {k: v.flatten().tolist() for k, v in m.items()}
    r = simulate("3.0", "StateSpace", interface, start_values=starts, output_interval=0.1)
    assert r["time"][-1] == pytest.approx(10.0)
    assert r["y"].shape == (len(r["time"]), 3)
    y = state_space_solution(r["time"], **m)
    # The reference case grows as e^t (y = u e^t at 10 s: 22026 u): relative.
    scale = np.maximum(1.0, np.abs(y))
    np.testing.assert_array_less(np.abs(r["y"] - y) / scale, 10 * TOLERANCE[interface])
    if case == "reference":
        np.testing.assert_allclose(r["y"][-1], np.array([1.0, 2.0, 3.0]) * math.exp(10.0), rtol=1e-6)


def test_state_space_is_fmi3_only_with_arrays_sized_by_its_structural_parameters():
    from fmpy import read_model_description
    assert not (EXAMPLES / "2.0" / "StateSpace.fmu").exists()
    md = read_model_description(example("3.0", "StateSpace"))
    v = {x.name: x for x in md.modelVariables}
    assert [v[n].causality for n in "mnr"] == ["structuralParameter"] * 3
    assert [v[n].valueReference for n in ["A", "B", "C", "D", "x0", "u", "y", "x", "der(x)"]] == list(range(4, 13))
    assert v["der(x)"].derivative is v["x"]
    assert [d.variable.name for d in v["B"].dimensions] == ["n", "m"]
    assert [d.variable.name for d in v["y"].dimensions] == ["r"]


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", INTERFACES)
def test_resource_reads_the_first_byte_of_its_resource_file(version, interface):
    r = simulate(version, "Resource", interface)
    first = (ROOT / "examples" / "fmus" / "Resource" / "resources" / "y.txt").read_bytes()[0]
    assert first == ord("a")
    assert np.all(r["y"] == first)


def test_the_checker_finds_no_violation_and_no_warning():
    fmus = [example(v, m) for v, m in ALL_EXAMPLES]
    out = subprocess.run([str(TOOLS), "check", "--json", "--fuzz", "50", *fmus], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    reports = json.loads(out.stdout)
    assert len(reports) == len(fmus), out.stderr
    findings = [(r["fmu"], f["probe"], f["message"]) for r in reports for f in r["findings"]
                if f["severity"] in ("violation", "warning")]
    assert findings == []
