"""docs/interface.md lists every variable of both FMUs as the bundled model descriptions declare it."""

import pathlib
import re

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
INTERFACE_DOC = ROOT / "docs" / "interface.md"
COLUMNS = ["name", "vr", "causality", "variability", "type", "unit", "start"]


def _cells(line):
    return [cell.strip() for cell in line.strip().strip("|").split("|")]


def doc_tables(text):
    """{section heading: [row as a dict of the table's columns]} for the tables under `## Name`."""
    tables, heading, header = {}, None, None
    for line in text.splitlines():
        if line.startswith("## "):
            heading, header = line[3:].strip(), None
        elif heading and line.startswith("|"):
            cells = _cells(line)
            if header is None:
                header = cells
            elif not set(line) <= set("|-: "):
                tables.setdefault(heading, []).append(dict(zip(header, cells)))
        else:
            header = None
    return tables


def _numbers(cell):
    values = []
    for part in cell.split(","):
        first, _, last = part.strip().partition("-")
        values.extend(range(int(first), int(last or first) + 1))
    return values


def _sequence(first, last):
    """`state[1]` ... `state[16]` -> the names between, the one differing number counted up."""
    a, b = re.split(r"(\d+)", first), re.split(r"(\d+)", last)
    differing = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
    assert len(a) == len(b) and len(differing) == 1 and differing[0] % 2 == 1, (first, last)
    i = differing[0]
    return ["".join(a[:i] + [str(n)] + a[i + 1:]) for n in range(int(a[i]), int(b[i]) + 1)]


def expand(row):
    """One documented variable per name: (name, vr, causality, variability, type, unit, start)."""
    names = re.findall(r"`([^`]+)`", row["name"])
    if " ... " in row["name"]:
        names = _sequence(*names)
    vrs = _numbers(row["vr"])
    starts = [s.strip() for s in row["start"].split(",")] if row["start"] else [""]
    if len(starts) == 1:
        starts *= len(names)
    assert len(vrs) == len(names) == len(starts), row
    return [(name, vr, row["causality"], row["variability"], row["type"], row["unit"], start)
            for name, vr, start in zip(names, vrs, starts)]


def documented(heading):
    table = doc_tables(INTERFACE_DOC.read_text())[heading]
    assert list(table[0])[: len(COLUMNS)] == COLUMNS
    return [variable for row in table for variable in expand(row)]


def _same_start(doc, declared, type_name):
    if not doc or declared is None:
        return doc == "" and declared is None
    if type_name == "Boolean":
        return doc == declared
    return float(doc) == float(declared)


@pytest.mark.parametrize("heading, which", [("MrfBearingPlant", "plant_fmu"), ("IgwoPidController", "controller_fmu")])
def test_interface_doc_lists_every_variable_as_declared(heading, which, request):
    description = read_model_description(request.getfixturevalue(which))
    assert description.coSimulation.modelIdentifier == heading
    rows = documented(heading)
    by_name = {v.name: v for v in description.modelVariables}
    assert sorted(row[0] for row in rows) == sorted(by_name), "names documented twice, missing or extra"
    for name, vr, causality, variability, type_name, unit, start in rows:
        v = by_name[name]
        declared_type = v.type + (f" {v.declaredType.name}" if v.type == "Enumeration" else "")
        assert (vr, causality, variability, type_name) == (v.valueReference, v.causality, v.variability, declared_type), name
        assert unit == (v.unit or ""), name
        assert _same_start(start, v.start, v.type), f"{name}: start {start!r} documented, {v.start!r} declared"


@pytest.mark.parametrize("heading, which", [("MrfBearingPlant", "plant_fmu3"), ("IgwoPidController", "controller_fmu3")])
def test_fmi3_files_have_the_documented_names_and_value_references(heading, which, request):
    description = read_model_description(request.getfixturevalue(which))
    assert description.fmiVersion == "3.0"
    declared = sorted((v.name, v.valueReference, v.causality) for v in description.modelVariables)
    assert declared == sorted(row[:3] for row in documented(heading))


def test_expand_reads_sequences_and_ranges():
    """The table notation the test relies on, on a row it must reject and rows it must read."""
    row = {"name": "`G1.num.s0` ... `G1.num.s2`", "vr": "10-12", "causality": "parameter", "variability": "fixed",
           "type": "Real", "unit": "coefficient", "start": "43.54, 1265, 0"}
    assert [(n, vr, s) for n, vr, *_, s in expand(row)] == [("G1.num.s0", 10, "43.54"), ("G1.num.s1", 11, "1265"), ("G1.num.s2", 12, "0")]
    assert [n for n, *_ in expand(dict(row, name="`der(state[9])` ... `der(state[11])`", start=""))] == [
        "der(state[9])", "der(state[10])", "der(state[11])"]
    with pytest.raises(AssertionError):
        expand(dict(row, vr="10-11"))
