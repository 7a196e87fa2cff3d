//! serde mirror of the FMI 3.0 schema (fmi3ModelDescription.xsd), written
//! from the same table as the FMI 2.0 file. The elements the two schemas
//! share (units, log categories, default experiment) are the FMI 2.0
//! writer's; what differs is here: typed variable elements (Float64, Int32,
//! Boolean, Enumeration), ModelStructure by value reference, the
//! instantiation token, the FMI 3.0 capability flags.

use crate::xml::{
    DefaultExperiment, LogCategories, UnitDefinitions, causality, default_experiment, document,
    initial, log_categories, unit_definitions, variability,
};
use crate::{Dimension, IntType, Kind, ModelDescription, Variable};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Root<'a> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'a str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'a str,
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

/// The attributes both interface elements carry (fmi3InterfaceType.xsd).
#[derive(Serialize)]
struct InterfaceCommon<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    provides_directional_derivatives: bool,
    /// The adjoint is the layer's transpose of the directional derivatives.
    #[serde(rename = "@providesAdjointDerivatives")]
    provides_adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies")]
    provides_per_element_dependencies: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    provides_evaluate_discrete_states: bool,
}

#[derive(Serialize)]
struct ModelExchange<'a> {
    #[serde(flatten)]
    common: InterfaceCommon<'a>,
    /// `Capabilities::needs_completed_integrator_step`.
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: bool,
}

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(flatten)]
    common: InterfaceCommon<'a>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    provides_intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    might_return_early_from_do_step: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
}

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "EnumerationType")]
    types: Vec<EnumerationType<'a>>,
}

#[derive(Serialize)]
struct EnumerationType<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "Item")]
    items: Vec<Item<'a>>,
}

#[derive(Serialize)]
struct Item<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@value")]
    value: i64,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "$value")]
    variables: Vec<TypedVariable<'a>>,
}

/// The attributes every variable element has.
#[derive(Serialize)]
struct VariableCommon<'a> {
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
}

#[derive(Serialize)]
enum TypedVariable<'a> {
    Float64 {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<Start<f64>>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        /// The value reference (FMI 3.0; FMI 2.0 gives an index) of the state.
        #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
        derivative: Option<u32>,
        #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
        dimensions: Vec<Dim>,
    },
    Int32 {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<Start<i32>>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
        dimensions: Vec<Dim>,
    },
    Boolean {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<Start<bool>>,
        #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
        dimensions: Vec<Dim>,
    },
    Float32 {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(flatten)]
        numbers: Numbers,
    },
    Int8(IntVariable<'a>),
    UInt8(IntVariable<'a>),
    Int16(IntVariable<'a>),
    UInt16(IntVariable<'a>),
    UInt32(IntVariable<'a>),
    Int64(IntVariable<'a>),
    UInt64(IntVariable<'a>),
    String {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
        dimensions: Vec<Dim>,
        #[serde(rename = "Start", skip_serializing_if = "Vec::is_empty")]
        starts: Vec<StartElement>,
    },
    Binary {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@mimeType")]
        mime_type: &'a str,
        #[serde(rename = "@maxSize", skip_serializing_if = "Option::is_none")]
        max_size: Option<usize>,
        #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
        dimensions: Vec<Dim>,
        /// Each element's bytes in hexadecimal.
        #[serde(rename = "Start", skip_serializing_if = "Vec::is_empty")]
        starts: Vec<StartElement>,
    },
    /// Read and written with fmi3GetInt64/fmi3SetInt64 (FMI 3.0 2.4.7.6).
    Enumeration {
        #[serde(flatten)]
        common: VariableCommon<'a>,
        #[serde(rename = "@declaredType")]
        declared_type: &'a str,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<i64>,
    },
}

/// A `start` attribute: a scalar as before arrays, or an array's
/// space-separated elements in row-major order (FMI 3.0 2.4.7.5).
enum Start<T> {
    Scalar(T),
    List(String),
}

impl<T: Serialize> Serialize for Start<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Start::Scalar(x) => x.serialize(s),
            Start::List(text) => s.serialize_str(text),
        }
    }
}

/// `<Dimension start>` or `<Dimension valueReference>`.
#[derive(Serialize)]
struct Dim {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<u64>,
    #[serde(rename = "@valueReference", skip_serializing_if = "Option::is_none")]
    value_reference: Option<u32>,
}

/// A `<Start value>` child of a String or Binary variable.
#[derive(Serialize)]
struct StartElement {
    #[serde(rename = "@value")]
    value: String,
}

/// start, min, max and dimensions of the numeric types new in FMI 3.0,
/// written as text (their values are widened in the table).
#[derive(Serialize)]
struct Numbers {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
    dimensions: Vec<Dim>,
}

#[derive(Serialize)]
struct IntVariable<'a> {
    #[serde(flatten)]
    common: VariableCommon<'a>,
    #[serde(flatten)]
    numbers: Numbers,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Unknown>,
    #[serde(rename = "ContinuousStateDerivative")]
    derivatives: Vec<Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Unknown>,
    #[serde(rename = "EventIndicator")]
    event_indicators: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    /// Always written: `dependencies=""` says "depends on nothing".
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

fn unknown(v: &Variable, dependencies: &[u32]) -> Unknown {
    let mut vrs = dependencies.to_vec();
    vrs.sort_unstable();
    Unknown {
        value_reference: v.value_reference,
        dependencies: vrs
            .iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(" "),
    }
}

fn dimensions(v: &Variable) -> Vec<Dim> {
    v.dimensions
        .iter()
        .map(|d| match *d {
            Dimension::Fixed(n) => Dim {
                start: Some(n),
                value_reference: None,
            },
            Dimension::Parameter(vr) => Dim {
                start: None,
                value_reference: Some(vr),
            },
        })
        .collect()
}

/// The start attribute of a Float64, Int32 or Boolean: the scalar as
/// before, an array's elements as a list.
fn start<T>(v: &Variable, md: &ModelDescription, scalar: Option<T>) -> Option<Start<T>> {
    if v.dimensions.is_empty() {
        return scalar.map(Start::Scalar);
    }
    v.has_start()
        .then(|| Start::List(v.initial_elements(md).texts().join(" ")))
}

/// The start attribute of the numeric types new in FMI 3.0, as text.
fn start_text(v: &Variable, md: &ModelDescription) -> Option<String> {
    v.has_start()
        .then(|| v.initial_elements(md).texts().join(" "))
}

/// The `<Start value>` children of a String or Binary.
fn start_elements(v: &Variable, md: &ModelDescription) -> Vec<StartElement> {
    if !v.has_start() {
        return Vec::new();
    }
    let texts = v.initial_elements(md).texts();
    texts
        .into_iter()
        .map(|value| StartElement { value })
        .collect()
}

fn typed_variable<'a>(v: &'a Variable, md: &ModelDescription) -> TypedVariable<'a> {
    let common = VariableCommon {
        name: &v.name,
        value_reference: v.value_reference,
        description: &v.description,
        causality: causality(v.causality),
        variability: variability(v.variability),
        initial: v.initial.map(initial),
    };
    let text = |x: Option<i128>| x.map(|x| x.to_string());
    match v.kind {
        Kind::Real {
            unit,
            start: s,
            min,
            max,
        } => TypedVariable::Float64 {
            common,
            unit,
            start: start(v, md, s),
            min,
            max,
            derivative: v.derivative_of,
            dimensions: dimensions(v),
        },
        Kind::Boolean { start: s } => TypedVariable::Boolean {
            common,
            start: start(v, md, s),
            dimensions: dimensions(v),
        },
        Kind::Integer { start: s, min, max } => TypedVariable::Int32 {
            common,
            start: start(v, md, s),
            min,
            max,
            dimensions: dimensions(v),
        },
        Kind::Enumeration {
            type_name, start, ..
        } => TypedVariable::Enumeration {
            common,
            declared_type: type_name,
            start: start.map(i64::from),
        },
        Kind::Float32 { unit, min, max, .. } => TypedVariable::Float32 {
            common,
            unit,
            numbers: Numbers {
                start: start_text(v, md),
                min: min.map(|x| x.to_string()),
                max: max.map(|x| x.to_string()),
                dimensions: dimensions(v),
            },
        },
        Kind::Int { ty, min, max, .. } => {
            let int = IntVariable {
                common,
                numbers: Numbers {
                    start: start_text(v, md),
                    min: text(min),
                    max: text(max),
                    dimensions: dimensions(v),
                },
            };
            match ty {
                IntType::Int8 => TypedVariable::Int8(int),
                IntType::UInt8 => TypedVariable::UInt8(int),
                IntType::Int16 => TypedVariable::Int16(int),
                IntType::UInt16 => TypedVariable::UInt16(int),
                IntType::UInt32 => TypedVariable::UInt32(int),
                IntType::Int64 => TypedVariable::Int64(int),
                IntType::UInt64 => TypedVariable::UInt64(int),
            }
        }
        Kind::String { .. } => TypedVariable::String {
            common,
            dimensions: dimensions(v),
            starts: start_elements(v, md),
        },
        Kind::Binary {
            mime_type,
            max_size,
            ..
        } => TypedVariable::Binary {
            common,
            mime_type,
            max_size,
            dimensions: dimensions(v),
            starts: start_elements(v, md),
        },
    }
}

/// One EnumerationType per enumeration type the variables use.
fn type_definitions(md: &ModelDescription) -> Option<TypeDefinitions<'_>> {
    let mut types: Vec<EnumerationType<'_>> = Vec::new();
    for v in &md.variables {
        if let Kind::Enumeration {
            type_name, items, ..
        } = &v.kind
            && types.iter().all(|t| t.name != *type_name)
        {
            types.push(EnumerationType {
                name: type_name,
                items: items
                    .iter()
                    .map(|i| Item {
                        name: i.name,
                        value: i64::from(i.value),
                        description: i.description,
                    })
                    .collect(),
            });
        }
    }
    (!types.is_empty()).then_some(TypeDefinitions { types })
}

pub(crate) fn write(md: &ModelDescription) -> String {
    let c = &md.capabilities;
    let common = || InterfaceCommon {
        model_identifier: &md.model_identifier,
        needs_execution_tool: false,
        can_be_instantiated_only_once_per_process: false,
        can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
        can_serialize_fmu_state: c.can_serialize_fmu_state,
        provides_directional_derivatives: c.provides_directional_derivative,
        provides_adjoint_derivatives: c.provides_directional_derivative,
        provides_per_element_dependencies: false,
        provides_evaluate_discrete_states: false,
    };
    let root = Root {
        fmi_version: "3.0",
        model_name: &md.model_name,
        instantiation_token: md.guid(),
        description: &md.description,
        version: &md.version,
        generation_tool: md.generation_tool.clone(),
        variable_naming_convention: "structured",
        model_exchange: c.model_exchange.then(|| ModelExchange {
            common: common(),
            needs_completed_integrator_step: md.capabilities.needs_completed_integrator_step,
        }),
        co_simulation: CoSimulation {
            common: common(),
            can_handle_variable_communication_step_size: c
                .can_handle_variable_communication_step_size,
            max_output_derivative_order: c.max_output_derivative_order,
            provides_intermediate_update: false,
            might_return_early_from_do_step: false,
            can_return_early_after_intermediate_update: false,
            // Event Mode has nothing to do here (no discrete states, no
            // clocks) but is offered for masters that always use it.
            has_event_mode: md.capabilities.has_event_mode,
        },
        unit_definitions: unit_definitions(md),
        type_definitions: type_definitions(md),
        log_categories: log_categories(3),
        default_experiment: default_experiment(md),
        model_variables: ModelVariables {
            variables: md.variables.iter().map(|v| typed_variable(v, md)).collect(),
        },
        model_structure: ModelStructure {
            outputs: md.outputs().map(|v| unknown(v, &v.depends_on)).collect(),
            derivatives: md
                .state_derivatives()
                .map(|v| unknown(v, &v.depends_on))
                .collect(),
            initial_unknowns: md
                .initial_unknowns()
                .map(|v| unknown(v, &v.initial_depends_on))
                .collect(),
            event_indicators: md
                .event_indicators()
                .map(|v| unknown(v, &v.depends_on))
                .collect(),
        },
    };
    document(root)
}
