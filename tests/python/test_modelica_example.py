"""examples/modelica/MrfBearingClosedLoop.mo against a Modelica parser and the bundled FMUs.

No Modelica tool runs here. What is checked: the file is valid Modelica (the ANTLR grammar of
the PyPI package modelica-builder); the classes it instantiates are named as OpenModelica's
importFMU names its wrappers, `<modelIdentifier>_me_FMU`; every connection joins an output of
one FMU to an input of the other, under the names OpenModelica gives the connectors; and every
input is connected. The naming rules are OpenModelica's (docs/modelica.md cites the sources):
FMI 2.0 Model Exchange only (an FMU with both interfaces is imported as ME), the variable name
with `.`, `[`, `]`, ` `, `,`, `(`, `)` replaced by `_`, and a RealInput/RealOutput connector for
each Real input/output.
"""

import pathlib

import pytest
from antlr4 import CommonTokenStream, InputStream
from antlr4.error.ErrorListener import ErrorListener
from fmpy import read_model_description
from modelica_builder.modelica_parser import modelicaLexer, modelicaParser

import loop

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "modelica" / "MrfBearingClosedLoop.mo"
WRAPPER_SUFFIX = "_me_FMU"


class _Errors(ErrorListener):
    def __init__(self):
        super().__init__()
        self.messages = []

    def syntaxError(self, recognizer, offending_symbol, line, column, msg, e):
        self.messages.append(f"{line}:{column}: {msg}")


def parse(text):
    """The parse tree and the syntax errors (lexer and parser) of a Modelica text."""
    errors = _Errors()
    lexer = modelicaLexer(InputStream(text))
    lexer.removeErrorListeners()
    lexer.addErrorListener(errors)
    parser = modelicaParser(CommonTokenStream(lexer))
    parser.removeErrorListeners()
    parser.addErrorListener(errors)
    return parser.stored_definition(), errors.messages


def _walk(node, context_type):
    if isinstance(node, context_type):
        yield node
    for i in range(node.getChildCount()):
        yield from _walk(node.getChild(i), context_type)


def components(tree):
    """{instance name: (type name, {modified name: modification text})} of the declarations."""
    found = {}
    for clause in _walk(tree, modelicaParser.Component_clauseContext):
        type_name = clause.type_specifier().getText()
        for declaration in _walk(clause, modelicaParser.DeclarationContext):
            modifications = {}
            for argument in _walk(declaration, modelicaParser.Element_modificationContext):
                modifications[argument.name().getText()] = argument.modification().expression().getText()
            found[declaration.IDENT().getText()] = (type_name, modifications)
    return found


def connections(tree):
    return [tuple(ref.getText() for ref in clause.component_reference())
            for clause in _walk(tree, modelicaParser.Connect_clauseContext)]


def openmodelica_name(fmi_name):
    """The identifier OpenModelica's importFMU gives an FMI variable (makeStringFMISafe)."""
    for character in ".[] ,()":
        fmi_name = fmi_name.replace(character, "_")
    return fmi_name


@pytest.fixture(scope="module")
def example_tree():
    tree, errors = parse(EXAMPLE.read_text())
    assert errors == []
    return tree


@pytest.fixture(scope="module")
def wrapped_fmus(plant_fmu, controller_fmu):
    """{wrapper class name: {connector name: causality}} for the two bundled FMUs."""
    wrapped = {}
    for path in (plant_fmu, controller_fmu):
        description = read_model_description(path)
        assert description.modelExchange is not None, f"{path} has no Model Exchange interface"
        connectors = {openmodelica_name(v.name): v.causality for v in description.modelVariables
                      if v.causality in ("input", "output")}
        wrapped[description.modelExchange.modelIdentifier + WRAPPER_SUFFIX] = connectors
    return wrapped


def test_the_parser_finds_syntax_errors():
    """The check can fail: a missing semicolon, and a Modelica keyword used as a name, are errors."""
    text = EXAMPLE.read_text()
    assert parse(text.replace("Kd = 144.66)", "Kd = 144.66", 1))[1]
    assert parse(text.replace("end MrfBearingClosedLoop;", "end MrfBearingClosedLoop", 1))[1]
    assert parse("model M\n  parameter Real model = 1;\nend M;\n")[1]


def test_example_is_valid_modelica(example_tree):
    outermost = next(_walk(example_tree, modelicaParser.Class_definitionContext))
    assert outermost.class_specifier().getText().startswith("MrfBearingClosedLoop")


def test_example_connects_outputs_to_inputs_under_openmodelica_names(example_tree, wrapped_fmus):
    declared = components(example_tree)
    fmu_instances = {name: type_name for name, (type_name, _) in declared.items() if type_name in wrapped_fmus}
    assert sorted(fmu_instances.values()) == sorted(wrapped_fmus), "both FMUs, each once"

    def causality(reference):
        instance, connector = reference.split(".", 1)
        if instance in fmu_instances:
            connectors = wrapped_fmus[fmu_instances[instance]]
            assert connector in connectors, f"{reference}: the FMU has no input or output {connector}"
            return connectors[connector]
        assert declared[instance][0].startswith("Modelica.Blocks.Sources."), reference
        return "output"

    connected_inputs = set()
    for a, b in connections(example_tree):
        assert sorted([causality(a), causality(b)]) == ["input", "output"], f"connect({a}, {b})"
        connected_inputs |= {ref for ref in (a, b) if causality(ref) == "input"}
    every_input = {f"{instance}.{name}" for instance, type_name in fmu_instances.items()
                   for name, kind in wrapped_fmus[type_name].items() if kind == "input"}
    assert connected_inputs == every_input
    # The ME-only connection the issue asks for: the measurement rate of the continuous PID.
    assert ("plant.rotor_y_rate", "controller.measurement_rate") in connections(example_tree)


def test_example_sets_table4_igwo_gains(example_tree):
    (_, modifications) = components(example_tree)["controller"]
    name, kp, ki, kd = loop.TABLE4[3][:4]
    assert name == "IGWO-PID"
    assert {k: float(v) for k, v in modifications.items()} == {"Kp": kp, "Ki": ki, "Kd": kd}


def _wrapper_declaration(variable):
    """The declaration OpenModelica's importFMU template writes for an FMI 2.0 variable
    (CodegenFMU.tpl dumpFMIModelVariable, with input and output connectors), without its
    description and placement."""
    name = openmodelica_name(variable.name)
    if variable.causality == "input":
        return f"Modelica.Blocks.Interfaces.{variable.type}Input {name};"
    if variable.causality == "output":
        return f"Modelica.Blocks.Interfaces.{variable.type}Output {name};"
    if variable.causality == "parameter":
        type_name = variable.declaredType.name if variable.type == "Enumeration" else variable.type
        return f"parameter {type_name} {name};"
    return f"{variable.type} {name};"


@pytest.mark.parametrize("which, unparsable", [("plant_fmu", ["model"]), ("controller_fmu", [])])
def test_openmodelica_wrapper_declarations_that_no_parser_accepts(which, unparsable, request):
    """docs/modelica.md: the one variable that OpenModelica's generated wrapper cannot declare is
    the plant's `model` (a Modelica keyword), which the user deletes or quotes by hand."""
    description = read_model_description(request.getfixturevalue(which))
    refused = [v.name for v in description.modelVariables
               if parse(f"model W\n  {_wrapper_declaration(v)}\nend W;\n")[1]]
    assert refused == unparsable
