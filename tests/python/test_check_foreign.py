"""`mrf-tools check` on FMUs nobody here wrote, built in the test from
registry packages: pythonfmu (FMI 2.0 Co-Simulation) and pythonfmu3 (FMI 3.0
Co-Simulation and Model Exchange), with variables of several types and an
array. Each must be driven through every probe the standard allows for it
(no probe that the checker could not run) and get no false violation; a
defect put into a description on purpose must be found.

pythonfmu's binaries embed the Python library: the checker's processes get it
through LD_PRELOAD, and the embedded interpreter finds pythonfmu3 and numpy
(which the slaves import) through PYTHONPATH."""

import json
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig
import zipfile

import pytest

from conftest import ROOT

TOOLS = ROOT / "target" / "debug" / "mrf-tools"

# FMI 2.0: a Real, an Integer, a Boolean and a String passed through.
TYPED2 = '''
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String


class Typed2(Fmi2Slave):
    """y = k u, n = 2 m, b = not a, s = t + '!'"""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u, self.k, self.y = 0.0, 2.0, 0.0
        self.m, self.n = 0, 0
        self.a, self.b = False, True
        self.t, self.s = "x", "x!"
        discrete = Fmi2Variability.discrete
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Integer("m", causality=Fmi2Causality.input, variability=discrete))
        self.register_variable(Integer("n", causality=Fmi2Causality.output, variability=discrete))
        self.register_variable(Boolean("a", causality=Fmi2Causality.input, variability=discrete))
        self.register_variable(Boolean("b", causality=Fmi2Causality.output, variability=discrete))
        self.register_variable(String("t", causality=Fmi2Causality.input, variability=discrete))
        self.register_variable(String("s", causality=Fmi2Causality.output, variability=discrete))

    def do_step(self, current_time, step_size):
        self.y = self.k * self.u
        self.n = 2 * self.m
        self.b = not self.a
        self.s = self.t + "!"
        return True
'''

# FMI 3.0 Co-Simulation: Float64, Int32, Boolean and a Float64 array of
# three, each output a function of the inputs at once (its getter), so with
# direct feedthrough: y = k u, w = u (1, 2, 3), n = 2 m, b = not a. (No
# String: pythonfmu3 0.3.4's finalizer reads freed memory as the process
# exits, which now and then aborts it, most often after the String probes: a
# crash of its own that would make the test flaky; docs/check.md.)
TYPED3 = '''
import numpy as np
from pythonfmu3 import Boolean, Dimension, Fmi3Causality, Fmi3Initial, Fmi3Slave, Fmi3Variability, Float64, Int32


class Typed3(Fmi3Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.u, self.k, self.m, self.a = 0.0, 2.0, 0, False
        continuous, discrete = Fmi3Variability.continuous, Fmi3Variability.discrete
        inp, out, calculated = Fmi3Causality.input, Fmi3Causality.output, Fmi3Initial.calculated
        self.register_variable(Float64("time", causality=Fmi3Causality.independent, variability=continuous))
        self.register_variable(Float64("u", causality=inp, variability=continuous, start=0.0))
        self.register_variable(Float64("k", causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable, start=2.0))
        self.register_variable(Float64("y", causality=out, variability=continuous, initial=calculated,
                                       getter=lambda: self.k * self.u))
        self.register_variable(Float64("w", causality=out, variability=continuous, initial=calculated,
                                       dimensions=[Dimension(start="3")], getter=lambda: self.u * np.array([1.0, 2.0, 3.0])))
        self.register_variable(Int32("m", causality=inp, variability=discrete, start=0))
        self.register_variable(Int32("n", causality=out, variability=discrete, initial=calculated, getter=lambda: 2 * self.m))
        self.register_variable(Boolean("a", causality=inp, variability=discrete, start=False))
        self.register_variable(Boolean("b", causality=out, variability=discrete, initial=calculated, getter=lambda: not self.a))

    def do_step(self, current_time, step_size):
        return True
'''

# FMI 3.0 Model Exchange only: der(x) = -k x.
DAHLQUIST3 = '''
from pythonfmu3 import Fmi3Causality, Fmi3Initial, Fmi3SlaveBase, Fmi3Variability, Float64, ModelExchange


class Dahlquist3(Fmi3SlaveBase, ModelExchange):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time, self.k, self.x, self.derx = 0.0, 1.0, 1.0, 0.0
        continuous = Fmi3Variability.continuous
        self.register_variable(Float64("time", causality=Fmi3Causality.independent, variability=continuous))
        self.register_variable(Float64("x", causality=Fmi3Causality.output, start=1.0, variability=continuous, initial=Fmi3Initial.exact))
        self.register_variable(Float64("derx", causality=Fmi3Causality.local, variability=continuous, derivative=1))
        self.register_variable(Float64("k", causality=Fmi3Causality.parameter, variability=Fmi3Variability.fixed, start=1.0))

    def get_continuous_state_derivatives(self):
        self.derx = -self.k * self.x
        return [self.derx]
'''


def libpython():
    lib = pathlib.Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    if not lib.exists():
        pytest.skip(f"{lib} is missing: this Python is not built as a shared library")
    return lib


def build(tmp_path, package, name, source):
    pytest.importorskip(package)
    (tmp_path / f"{name}.py").write_text(source)
    subprocess.run([sys.executable, "-m", package, "build", "-f", f"{name}.py"], cwd=tmp_path, check=True, capture_output=True)
    fmu = tmp_path / f"{name}.fmu"
    assert fmu.exists()
    return fmu


def check(fmu):
    """The JSON report of `check --fuzz 0` and the exit status."""
    env = dict(os.environ, LD_PRELOAD=str(libpython()), PYTHONPATH=sysconfig.get_paths()["purelib"])
    out = subprocess.run([str(TOOLS), "check", "--json", "--fuzz", "0", str(fmu)], env=env, capture_output=True, text=True)
    (report,) = json.loads(out.stdout)
    return report, out.returncode


# The call-table probes call functions outside the standard's sequences on
# purpose; pythonfmu and pythonfmu3 accept some and crash under others
# (robustness of those FMUs, not what these tests judge), so their findings
# are left out here.
RULE_BREAKING_PROBES = {"fmi3-call-table"}


def judged(report):
    """The findings these tests judge: not those of the rule-breaking probes,
    nor crashes (pythonfmu3 0.3.4 lets C++ exceptions out through its C API
    and reads freed memory at exit, so a probe's process aborts now and then:
    the checker rightly reports it, but it is that FMU's defect, not what
    these tests are about)."""
    return [f for f in report["findings"]
            if f.get("probe") not in RULE_BREAKING_PROBES and f.get("rule") != "crash"]


def by_severity(report, severity):
    return [f for f in judged(report) if f["severity"] == severity]


def test_a_pythonfmu_fmi2_fmu_of_four_types_is_judged_right(tmp_path):
    report, status = check(build(tmp_path, "pythonfmu", "Typed2", TYPED2))
    assert not by_severity(report, "checker-failure"), report
    # The one true violation: pythonfmu's fmi2GetStatus answers fmi2Error
    # where FMI 2.0 4.2.3 says fmi2Discard (a status it cannot give).
    violations = {(f["probe"], f["rule"]) for f in by_severity(report, "violation")}
    # Both true: fmi2GetStatus answers fmi2Error (FMI 2.0 4.2.3), and the
    # output is missing from InitialUnknowns (FMI 2.0 2.2.8, a static rule).
    assert violations == {("call-table", "status-query-error"), ("static", "initial-unknowns-listed")}, report
    assert status == 1
    # No ModelStructure dependencies declared (all on all): nothing to accuse there.
    assert not [f for f in judged(report) if "dependency" in f["rule"]]


def test_a_pythonfmu3_co_simulation_fmu_with_an_array_passes(tmp_path):
    report, status = check(build(tmp_path, "pythonfmu3", "Typed3", TYPED3))
    # Float64, Int32 and Boolean read and set with their own
    # fmi3Get/Set, the array of three with nValues = 3 (FMI 3.0 2.2.6.1).
    assert judged(report) == [], report
    # The one true violation, found by the call-table probe: pythonfmu3 0.3.4
    # throws std::logic_error "function fmi3GetFloat32 not implemented" out
    # of fmi3GetFloat32 (an FMU without Float32 variables, called for none),
    # in Initialization and Step Mode too, where FMI 3.0 2.3.3 and 2.3.5
    # allow the call: a function must return a status (2.2.3), and the
    # exception aborts the importer.
    crashes = [f for f in report["findings"] if f.get("probe") == "fmi3-call-table"]
    assert [(f["severity"], f["rule"]) for f in crashes] == [("violation", "crash")], report
    assert "in fmi3GetFloat32" in crashes[0]["message"], report
    assert status == 1


def with_dependencies(fmu, dependencies, out):
    """A copy of `fmu` whose Output and InitialUnknown elements of the given
    value references declare `dependencies` (a defect put in on purpose)."""
    shutil.copy(fmu, out)
    with zipfile.ZipFile(fmu) as z:
        xml = z.read("modelDescription.xml").decode()
    for vr, deps in dependencies.items():
        for element in ("Output", "InitialUnknown"):
            xml = xml.replace(f'<{element} valueReference="{vr}"/>', f'<{element} valueReference="{vr}" dependencies="{deps}"/>')
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            dst.writestr(item, xml if item.filename == "modelDescription.xml" else src.read(item.filename))
    return out


def test_a_hidden_dependency_of_an_array_and_an_integer_is_found(tmp_path):
    fmu = build(tmp_path, "pythonfmu3", "Typed3", TYPED3)
    # w (vr 4, an array moved by u) and n (vr 6, an Int32 moved by m) declare
    # no dependency; y (vr 3) declares its own, u (vr 1), rightly.
    broken = with_dependencies(fmu, {4: "", 6: "", 3: "1"}, tmp_path / "Hidden3.fmu")
    report, status = check(broken)
    assert not by_severity(report, "checker-failure"), report
    accused = {(f["rule"], f["message"].split(" ")[0]) for f in by_severity(report, "violation")}
    assert ("undeclared-initial-dependency", "w") in accused, report
    assert ("undeclared-initial-dependency", "n") in accused, report
    assert ("undeclared-dependency", "w") in accused, report
    assert not [a for a in accused if a[1] not in ("w", "n")], report
    assert status == 1


def test_a_model_exchange_only_fmu_gets_one_line_for_what_cannot_be_probed(tmp_path):
    report, status = check(build(tmp_path, "pythonfmu3", "Dahlquist3", DAHLQUIST3))
    notes = by_severity(report, "info")
    assert [f["rule"] for f in notes] == ["not-probed"], report
    assert "fmi3-partial-derivatives" in notes[0]["message"] and "fmi3-model-exchange" not in notes[0]["message"]
    assert [f for f in judged(report) if f["severity"] != "info"] == [], report
    assert status == 0
