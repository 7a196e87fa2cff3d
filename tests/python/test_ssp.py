"""The SSP package of the closed loop (`mrf-tools ssp`) as every SSP importer
reads it: valid against the SSP 1.0 schemas (the XSDs fmpy ships), each
component's type written out, the communication step where libcosim and
OMSimulator look for it, the parameters bound inline in the component, the
units declared. libcosim runs it in test_libcosim.py."""

import pathlib
import zipfile

import fmpy.ssp.ssd
import pytest
from lxml import etree

import loop
from conftest import FMU3_DIR, FMU_DIR, current_ssp

SCHEMA_DIR = pathlib.Path(fmpy.ssp.__file__).parent / "schema"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}
# SSP 1.0, ssd:Component@type: the default, which OMSimulator needs written out.
FMU_TYPE = "application/x-fmu-sharedlibrary"


@pytest.fixture(scope="module", params=[FMU_DIR, FMU3_DIR], ids=["fmi2", "fmi3"])
def ssp(request):
    """closed_loop.ssp of the FMI 2.0 and of the FMI 3.0 FMUs."""
    return current_ssp(request.param)


@pytest.fixture(scope="module")
def ssd(ssp):
    """The SystemStructure.ssd inside the package, parsed."""
    with zipfile.ZipFile(ssp) as archive:
        names = set(archive.namelist())
        assert {"resources/MrfBearingPlant.fmu", "resources/IgwoPidController.fmu"} <= names
        return etree.fromstring(archive.read("SystemStructure.ssd"))


def schema(name):
    return etree.XMLSchema(file=str(SCHEMA_DIR / name))


def test_ssd_is_valid_against_the_ssp_1_0_schemas(ssd):
    description = schema("SystemStructureDescription.xsd")
    assert description.validate(ssd), description.error_log
    # SSP 1.0's XSD cannot name ssv:ParameterSet inside ssd:ParameterValues
    # (XML Schema 1.0, see the note in the XSD): each inline set on its own.
    values = schema("SystemStructureParameterValues.xsd")
    inline = ssd.findall(".//ssd:ParameterValues/ssv:ParameterSet", NS)
    assert inline
    for parameter_set in inline:
        assert values.validate(etree.ElementTree(parameter_set)), values.error_log


def test_every_component_writes_out_its_type(ssd):
    components = ssd.findall(".//ssd:Component", NS)
    assert [c.get("name") for c in components] == ["plant", "controller"]
    for c in components:
        assert c.get("type") == FMU_TYPE, c.get("name")


def test_every_unit_named_is_declared(ssd):
    declared = {u.get("name") for u in ssd.findall("ssd:Units/ssc:Unit", NS)}
    used = {e.get("unit") for e in ssd.iter() if e.get("unit") is not None}
    assert used == {"um", "A", "N"}
    assert used <= declared
    base = {u.get("name"): dict(u.find("ssc:BaseUnit", NS).attrib) for u in ssd.findall("ssd:Units/ssc:Unit", NS)}
    assert base["um"] == {"m": "1", "factor": "1e-6"}
    assert base["A"] == {"A": "1"}
    assert base["N"] == {"kg": "1", "m": "1", "s": "-2"}


def test_each_importer_finds_the_communication_step(ssd):
    experiment = ssd.find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (0.0, loop.STOP)
    # libcosim: its annotation of the DefaultExperiment.
    osp = experiment.findall("ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    assert [float(a.get("baseStepSize")) for a in osp] == [loop.STEP]
    # OMSimulator: the first ssc:Annotation of the System's annotations, its
    # own type, oms:SimulationInformation with a fixed-step master ("oms-ma").
    system_annotations = ssd.find("ssd:System/ssd:Annotations", NS)
    first = system_annotations[0]
    assert first.tag == f"{{{NS['ssc']}}}Annotation" and first.get("type") == "org.openmodelica"
    master = first.find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
    assert master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == loop.STEP


def test_parameters_are_bound_inline_in_the_component(ssd):
    """libcosim applies a component's first parameter set, OMSimulator every
    inline one, without being told a name; the values are the experiment's."""
    controller = ssd.find(".//ssd:Component[@name='controller']", NS)
    bindings = controller.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)
    assert len(bindings) == 1 and bindings[0].get("source") is None
    parameters = {
        p.get("name"): float(p.find("ssv:Real", NS).get("value"))
        for p in bindings[0].findall("ssd:ParameterValues/ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS)
    }
    _, kp, ki, kd = loop.TABLE4[3][:4]
    assert parameters == {"setpoint": loop.SETPOINT, "Kp": kp, "Ki": ki, "Kd": kd}


def test_fmpy_reads_the_ssd(ssp):
    """fmpy's own SSD reader (which validates too) sees the two components and
    the two connections."""
    system = fmpy.ssp.ssd.read_ssd(str(ssp), validate=True).system
    assert sorted(e.name for e in system.elements) == ["controller", "plant"]
    pairs = sorted((c.startElement, c.startConnector, c.endElement, c.endConnector) for c in system.connections)
    assert pairs == [("controller", "coil_current", "plant", "coil_current"), ("plant", "rotor_y", "controller", "measurement")]
