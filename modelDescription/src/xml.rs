//! serde mirror of the FMI 2.0 schema (fmi2ModelDescription.xsd), written
//! with quick-xml. Attributes are the `@` fields; element order follows the
//! schema's sequence.

use crate::{Causality, Initial, Kind, LOG_CATEGORIES, ModelDescription, Variability};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Root<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'a str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: usize,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    model_exchange: Option<ModelExchange<'a>>,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation<'a>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions<'a>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    type_definitions: Option<TypeDefinitions<'a>>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories<'a>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables<'a>,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    // The FMI 2.0 schema spells it this way.
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct ModelExchange<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    /// `Capabilities::needs_completed_integrator_step`, negated.
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
pub(crate) struct UnitDefinitions<'a> {
    #[serde(rename = "Unit")]
    units: Vec<Unit<'a>>,
}

#[derive(Serialize)]
pub(crate) struct Unit<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnit,
    #[serde(rename = "DisplayUnit")]
    display_units: Vec<DisplayUnit<'a>>,
}

#[derive(Serialize)]
pub(crate) struct DisplayUnit<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Serialize)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    kelvin: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "is_one")]
    factor: f64,
    #[serde(rename = "@offset", skip_serializing_if = "is_zero_f64")]
    offset: f64,
}

fn is_zero_f64(v: &f64) -> bool {
    *v == 0.0
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType<'a>>,
}

#[derive(Serialize)]
struct SimpleType<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationType<'a>,
}

#[derive(Serialize)]
struct EnumerationType<'a> {
    #[serde(rename = "Item")]
    items: Vec<Item<'a>>,
}

#[derive(Serialize)]
struct Item<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
pub(crate) struct LogCategories<'a> {
    #[serde(rename = "Category")]
    categories: Vec<Category<'a>>,
}

#[derive(Serialize)]
pub(crate) struct Category<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@description")]
    description: String,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable<'a>>,
}

#[derive(Serialize)]
struct ScalarVariable<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    kind: TypeElement<'a>,
}

#[derive(Serialize)]
enum TypeElement<'a> {
    Real {
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        /// 1-based index of the state this variable is the derivative of.
        #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
        derivative: Option<usize>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    Integer {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
    },
    Enumeration {
        #[serde(rename = "@declaredType")]
        declared_type: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    },
    String {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<&'a str>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    // The schema wants at least one Unknown in each list it has: an empty
    // list is left out (FMI 2.0 2.2.8, fmi2ModelDescription.xsd).
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", skip_serializing_if = "Option::is_none")]
    derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<Unknowns>,
}

/// A list of unknowns, None if empty.
fn non_empty(unknowns: Vec<Unknown>) -> Option<Unknowns> {
    (!unknowns.is_empty()).then_some(Unknowns { unknowns })
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    /// Always written: `dependencies=""` says "depends on nothing", whereas a
    /// missing attribute would mean "may depend on everything".
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
        Causality::StructuralParameter => "structuralParameter",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// 1-based position of `vr` among the variables FMI 2.0 has.
fn fmi2_index(md: &ModelDescription, vr: u32) -> Option<usize> {
    md.variables
        .iter()
        .filter(|v| v.fmi2_type().is_some())
        .position(|v| v.value_reference == vr)
        .map(|i| i + 1)
}

fn indices(md: &ModelDescription, vrs: &[u32]) -> String {
    let mut idx: Vec<usize> = vrs.iter().filter_map(|&vr| fmi2_index(md, vr)).collect();
    idx.sort_unstable();
    idx.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// `<UnitDefinitions>`, the same element in FMI 2.0 and 3.0.
pub(crate) fn unit_definitions(md: &ModelDescription) -> UnitDefinitions<'_> {
    UnitDefinitions {
        units: md
            .units
            .iter()
            .map(|u| Unit {
                name: u.name,
                base_unit: BaseUnit {
                    kg: u.kg,
                    m: u.m,
                    s: u.s,
                    a: u.a,
                    kelvin: u.kelvin,
                    mol: u.mol,
                    cd: u.cd,
                    rad: u.rad,
                    factor: u.factor,
                    offset: u.offset,
                },
                display_units: u
                    .display_units
                    .iter()
                    .map(|d| DisplayUnit {
                        name: d.name,
                        factor: d.factor,
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// `<LogCategories>`, the same in FMI 2.0 and 3.0.
/// `<LogCategories>` in the words of FMI `major` (2 or 3): the statuses
/// and functions the descriptions name are that standard's.
pub(crate) fn log_categories(major: u8) -> LogCategories<'static> {
    LogCategories {
        categories: LOG_CATEGORIES
            .iter()
            // FMI 3.0 has no Pending status (fmi3Status, 2.2.4).
            .filter(|(name, _)| major == 2 || *name != "logStatusPending")
            .map(|&(name, description)| Category {
                name,
                description: description.replace("fmi2", &format!("fmi{major}")),
            })
            .collect(),
    }
}

/// `<DefaultExperiment>`, the same in FMI 2.0 and 3.0.
pub(crate) fn default_experiment(md: &ModelDescription) -> DefaultExperiment {
    DefaultExperiment {
        start_time: md.default_experiment.start_time_s,
        stop_time: md.default_experiment.stop_time_s,
        step_size: md.default_experiment.step_size_s,
    }
}

/// The document: the XML declaration and `root` indented by two.
pub(crate) fn document(root: impl Serialize) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    root.serialize(ser)
        .expect("the model description serialises");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// One SimpleType per enumeration type the variables use, in first-use order.
fn type_definitions(md: &ModelDescription) -> Option<TypeDefinitions<'_>> {
    let mut types: Vec<SimpleType<'_>> = Vec::new();
    for v in &md.variables {
        if let Kind::Enumeration {
            type_name, items, ..
        } = &v.kind
            && types.iter().all(|t| t.name != *type_name)
        {
            types.push(SimpleType {
                name: type_name,
                enumeration: EnumerationType {
                    items: items
                        .iter()
                        .map(|i| Item {
                            name: i.name,
                            value: i.value,
                            description: i.description,
                        })
                        .collect(),
                },
            });
        }
    }
    (!types.is_empty()).then_some(TypeDefinitions { types })
}

pub(crate) fn write(md: &ModelDescription) -> String {
    let fmi2 = |v: &&crate::Variable| v.fmi2_type().is_some();
    let variables = md
        .variables
        .iter()
        .filter(fmi2)
        .map(|v| ScalarVariable {
            name: &v.name,
            value_reference: v.value_reference,
            description: &v.description,
            causality: causality(v.causality),
            variability: variability(v.variability),
            initial: v.initial.map(initial),
            kind: match v.kind {
                Kind::Real {
                    unit,
                    start,
                    min,
                    max,
                } => TypeElement::Real {
                    unit,
                    start,
                    min,
                    max,
                    derivative: v.derivative_of.and_then(|x| fmi2_index(md, x)),
                },
                Kind::Boolean { start } => TypeElement::Boolean { start },
                Kind::Integer { start, min, max } => TypeElement::Integer { start, min, max },
                Kind::Enumeration {
                    type_name, start, ..
                } => TypeElement::Enumeration {
                    declared_type: type_name,
                    start,
                },
                Kind::String { ref start } => TypeElement::String {
                    start: start.as_deref(),
                },
                // fmi2_type() is None for these: filtered out above.
                Kind::Float32 { .. } | Kind::Int { .. } | Kind::Binary { .. } => {
                    unreachable!("FMI 3.0-only variables are not written to FMI 2.0")
                }
            },
        })
        .collect();
    let unknown = |v: &crate::Variable, dependencies: &[u32]| Unknown {
        index: fmi2_index(md, v.value_reference).expect("a variable of the FMI 2.0 table"),
        dependencies: indices(md, dependencies),
    };
    let initial_unknowns: Vec<_> = md
        .initial_unknowns()
        .filter(fmi2)
        .map(|v| unknown(v, &v.initial_depends_on))
        .collect();
    let derivatives: Vec<_> = md
        .state_derivatives()
        .filter(fmi2)
        .map(|v| unknown(v, &v.depends_on))
        .collect();
    let capabilities = &md.capabilities;
    let root = Root {
        fmi_version: "2.0",
        model_name: &md.model_name,
        guid: md.guid(),
        description: &md.description,
        version: &md.version,
        generation_tool: md.generation_tool.clone(),
        variable_naming_convention: "structured",
        number_of_event_indicators: md.number_of_event_indicators(),
        model_exchange: capabilities.model_exchange.then_some(ModelExchange {
            model_identifier: &md.model_identifier,
            needs_execution_tool: false,
            completed_integrator_step_not_needed: !md.capabilities.needs_completed_integrator_step,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: capabilities.can_get_and_set_fmu_state,
            can_serialize_fmu_state: capabilities.can_serialize_fmu_state,
            provides_directional_derivative: capabilities.provides_directional_derivative,
        }),
        co_simulation: CoSimulation {
            model_identifier: &md.model_identifier,
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: md
                .capabilities
                .can_handle_variable_communication_step_size,
            can_interpolate_inputs: md.capabilities.can_interpolate_inputs,
            max_output_derivative_order: md.capabilities.max_output_derivative_order,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: md.capabilities.can_get_and_set_fmu_state,
            can_serialize_fmu_state: md.capabilities.can_serialize_fmu_state,
            provides_directional_derivative: md.capabilities.provides_directional_derivative,
        },
        unit_definitions: unit_definitions(md),
        type_definitions: type_definitions(md),
        log_categories: log_categories(2),
        default_experiment: default_experiment(md),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: non_empty(
                md.outputs()
                    .filter(fmi2)
                    .map(|v| unknown(v, &v.depends_on))
                    .collect(),
            ),
            derivatives: non_empty(derivatives),
            initial_unknowns: non_empty(initial_unknowns),
        },
    };
    document(root)
}
