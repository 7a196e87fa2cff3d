"""`mrf-tools check --json` against its documented schema
(docs/check-report.schema.json, validated with the jsonschema package), and
its exit status as docs/check.md documents it: 0 clean, 1 violations, 2 a
usage error (3, a probe that could not run, is tested in fmu-check/tests);
and `fmu-check`, the same checker as a program of its own, reporting what
`mrf-tools check` does."""

import json
import subprocess

import jsonschema
import pytest

from conftest import ROOT, _current

TOOLS = ROOT / "target" / "debug" / "mrf-tools"
SCHEMA = json.loads((ROOT / "docs" / "check-report.schema.json").read_text())
FIXTURES = ROOT / "fmu-check" / "tests" / "fixtures" / "static"
# The checker as its own program (crate fmu-check; `cargo test --workspace` builds it).
FMU_CHECK = ROOT / "target" / "debug" / "fmu-check"


def check(*args):
    out = subprocess.run([str(TOOLS), "check", "--json", *map(str, args)], capture_output=True, text=True)
    return out.returncode, out.stdout, out.stderr


def validated(stdout):
    reports = json.loads(stdout)
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    jsonschema.validate(reports, SCHEMA, cls=jsonschema.Draft202012Validator)
    return reports


def test_the_schema_rejects_what_it_should():
    finding = {"severity": "fatal", "probe": "p", "rule": "r", "clause": "c", "message": "m", "lenient_sequence": False}
    report = {"fmu": "x.fmu", "starts": [], "findings": [finding], "probes": 1, "static_rules": 0}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate([report], SCHEMA, cls=jsonschema.Draft202012Validator)
    finding["severity"] = "checker-failure"
    jsonschema.validate([report], SCHEMA, cls=jsonschema.Draft202012Validator)


def test_a_broken_fmu_reports_as_the_schema_says():
    broken = _current(ROOT / "target" / "fmu-broken" / "BrokenWrongDerivative.fmu")
    code, stdout, stderr = check("--fuzz", "0", broken)
    assert code == 1, stderr
    (report,) = validated(stdout)
    assert report["probes"] == 10 and report["static_rules"] > 0
    assert {f["severity"] for f in report["findings"]} == {"violation"}
    assert all(f["clause"].startswith("FMI 2.0 ") for f in report["findings"])
    # Its description is consistent: the static rules alone find nothing.
    code, stdout, stderr = check("--static-only", broken)
    assert code == 0, stderr
    (report,) = validated(stdout)
    assert report["findings"] == [] and report["probes"] == 0


def test_static_findings_carry_their_line_and_clause():
    code, stdout, stderr = check(FIXTURES / "dependencies-kind-length.fmi2.xml", FIXTURES / "clean.fmi3.xml")
    assert code == 1, stderr
    broken, clean = validated(stdout)
    assert clean["findings"] == [] and clean["probes"] == 0
    (finding,) = broken["findings"]
    assert finding["probe"] == "static" and finding["rule"] == "dependencies-kind-length"
    assert finding["message"].startswith("line 16: ")
    assert finding["clause"].startswith("FMI 2.0 2.2.8")


def test_a_usage_error_exits_with_2_and_prints_no_report():
    code, stdout, stderr = check("--static-only", "--start", "k=1", FIXTURES / "clean.fmi2.xml")
    assert (code, stdout) == (2, ""), stderr
    assert stderr.count("\n") == 1


@pytest.mark.parametrize("folder", ["fmu-broken", "fmu-broken3"])
def test_fmu_check_reports_what_mrf_tools_check_does(folder):
    """The same FMU, the same options: the same JSON report, the same text and
    the same exit status from `fmu-check` as from `mrf-tools check` (the fuzz
    probe included: its sequences are seeded)."""
    if not FMU_CHECK.exists():
        pytest.fail(f"{FMU_CHECK} is missing: `cargo build -p fmu-check` builds it (./test.sh does)")
    fmu = _current(ROOT / "target" / folder / "BrokenHiddenDependency.fmu")
    options = ["--fuzz", "20", "--seed", "5", fmu]
    ours = subprocess.run([str(FMU_CHECK), "--json", *options], capture_output=True, text=True)
    code, stdout, stderr = check(*options)
    assert (ours.returncode, code) == (1, 1), ours.stderr + stderr
    assert json.loads(ours.stdout) == validated(stdout)
    assert any(f["severity"] == "violation" for f in json.loads(ours.stdout)[0]["findings"])
    text = [subprocess.run(command, capture_output=True, text=True).stdout
            for command in ([str(FMU_CHECK), *options], [str(TOOLS), "check", *options])]
    assert text[0] == text[1] and text[0].endswith("probes)\n"), text
