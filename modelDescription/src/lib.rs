#![doc = include_str!("../README.md")]
//!
//! # Where to look
//!
//! - [`ModelDescription`]: the table; [`ModelDescription::validate`],
//!   [`ModelDescription::to_xml`] (FMI 2.0), [`ModelDescription::to_xml_fmi3`]
//!   (FMI 3.0), [`ModelDescription::guid`], [`ModelDescription::to_html`].
//! - [`Variable`] and its constructors ([`Variable::real_input`],
//!   [`Variable::real_output`], [`Variable::real_parameter`],
//!   [`Variable::continuous_state`], ...), with [`Kind`], [`Causality`],
//!   [`Variability`] and [`Initial`].
//! - [`Unit`] and the ready-made [`units`]; [`Capabilities`];
//!   [`DefaultExperiment`].
//!
//! Section numbers refer to the FMI 2.0.4 and FMI 3.0 specifications.
#![deny(missing_docs)]

mod html;
mod types;
mod types_variable;
mod xml;
mod xml3;

use std::collections::HashMap;
use std::fmt::Write as _;

mod variable;
mod variable_rules;

mod capabilities;
mod unit;

pub use capabilities::Capabilities;
pub use types::{Dimension, Elements, IntType, ValueType};
pub use unit::{DisplayUnit, Unit, units};
pub use variable::{Causality, EnumItem, Initial, Kind, ScalarType, Variability, Variable};

/// `<DefaultExperiment>` (FMI 2.0 section 2.2.5, FMI 3.0 section 2.4.6):
/// the simulation an importer proposes by default.
///
/// ```
/// use model_description::{DefaultExperiment, ModelDescription};
///
/// let run = DefaultExperiment { start_time_s: 0.0, stop_time_s: 5.0, step_size_s: 0.01 };
/// let md = ModelDescription { default_experiment: run, ..Default::default() };
/// assert!(md.to_xml().contains(r#"<DefaultExperiment startTime="0" stopTime="5" stepSize="0.01"/>"#));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`, in seconds.
    pub start_time_s: f64,
    /// `stopTime`, in seconds.
    pub stop_time_s: f64,
    /// `stepSize`, in seconds: the proposed communication step.
    pub step_size_s: f64,
}

/// The `<LogCategories>` every table's XML declares, as (name,
/// description): of the standard category names of FMI 2.0 (section
/// 2.2.4), those for events, for each status and `logAll`. The FMI 3.0
/// writer declares six of them, with the descriptions' status and function
/// names in FMI 3.0 words: not `logStatusPending` (FMI 3.0 has no Pending
/// status); `logAll`, not in FMI 3.0's list (section 2.4.5), is one of the
/// FMU-specific categories it allows.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "Events: instantiation, initialization, mode changes, reset, termination (not every call: see logAll)",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    ("logStatusFatal", "Messages of calls that return fmi2Fatal"),
    (
        "logStatusPending",
        "Messages of calls that return fmi2Pending",
    ),
    (
        "logAll",
        "Every call into the FMU, with its arguments (not switched on by loggingOn at instantiation: name it in fmi2SetDebugLogging)",
    ),
];

/// Everything `modelDescription.xml` says about one FMU (FMI 2.0 section
/// 2.2.1, FMI 3.0 section 2.4.1). Start from [`ModelDescription::default`]
/// and set what the model has:
///
/// ```
/// use model_description::{units, Capabilities, ModelDescription, Variable};
///
/// let oscillator = ModelDescription {
///     model_name: "Oscillator".into(),
///     model_identifier: "Oscillator".into(),
///     units: vec![units::SECOND, units::ONE],
///     variables: vec![
///         Variable::independent_time(0),
///         Variable::continuous_state(1, "x", "1", "Position"),
///         Variable::state_derivative(2, "der(x)", "1", 1, "Velocity").depends_on(&[1]),
///     ],
///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
///     ..Default::default()
/// };
/// assert_eq!(oscillator.validate(), Ok(()));
/// assert_eq!(oscillator.continuous_states(), [1]);
/// assert!(oscillator.to_xml().contains("<ModelExchange "));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `modelName` (FMI 2.0 section 2.2.1, FMI 3.0 section 2.4.1): the
    /// model's name as an importer shows it.
    pub model_name: String,
    /// `modelIdentifier` of `<CoSimulation>` and `<ModelExchange>`: a C
    /// identifier, the name of the shared library (`binaries/<platform>/<id>.so`)
    /// and the prefix of its functions in source-code FMUs.
    pub model_identifier: String,
    /// `description`: one line about the model.
    pub description: String,
    /// `version`: the model's version (not FMI's).
    pub version: String,
    /// `<UnitDefinitions>`: every unit a Real variable names.
    pub units: Vec<Unit>,
    /// `<ModelVariables>`, in this order: it fixes the 1-based indices of
    /// the FMI 2.0 `<ModelStructure>` and the order of the continuous-state
    /// vector and of the event indicators.
    pub variables: Vec<Variable>,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
    /// The capability flags, and whether Model Exchange is offered too.
    pub capabilities: Capabilities,
    /// HTML paragraphs for `documentation/index.html`, inserted as they are
    /// (not escaped).
    pub documentation_html: String,
    /// The name under which [`ModelDescription::guid`] derives the GUID
    /// (a URI of the vendor or project: two FMUs of one vendor with the same
    /// interface share a GUID only if they share this too).
    pub guid_namespace: String,
    /// The `generationTool` attribute: the tool that wrote the file.
    pub generation_tool: String,
}

/// The GUID namespace of [`ModelDescription::default`].
pub const DEFAULT_GUID_NAMESPACE: &str = "urn:fmu-export:model-description";

impl Default for ModelDescription {
    /// An empty Co-Simulation model named `Model` (version 0.1.0, no units,
    /// no variables, 0 s to 1 s in steps of 1 ms, [`Capabilities::default`],
    /// GUID namespace [`DEFAULT_GUID_NAMESPACE`], generationTool
    /// `model-description <version> (Rust)`), to be filled in with
    /// struct-update syntax.
    fn default() -> Self {
        Self {
            model_name: "Model".into(),
            model_identifier: "Model".into(),
            description: String::new(),
            version: "0.1.0".into(),
            units: Vec::new(),
            variables: Vec::new(),
            default_experiment: DefaultExperiment {
                start_time_s: 0.0,
                stop_time_s: 1.0,
                step_size_s: 1e-3,
            },
            capabilities: Capabilities::default(),
            documentation_html: String::new(),
            guid_namespace: DEFAULT_GUID_NAMESPACE.into(),
            generation_tool: format!("model-description {} (Rust)", env!("CARGO_PKG_VERSION")),
        }
    }
}

impl ModelDescription {
    /// The variable with value reference `vr`.
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(5, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(7, "y", "1", "the output").depends_on(&[5]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.variable(7).map(|v| v.name.as_str()), Some("y"));
    /// assert!(md.variable(6).is_none());
    /// ```
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable named `name`.
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(5, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(7, "y", "1", "the output").depends_on(&[5]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.variable_by_name("u").map(|v| v.value_reference), Some(5));
    /// ```
    pub fn variable_by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// 1-based position in ModelVariables, as ModelStructure counts.
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(5, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(7, "y", "1", "the output").depends_on(&[5]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert_eq!((md.index_of(5), md.index_of(7)), (Some(1), Some(2))); // not the value references
    /// ```
    pub fn index_of(&self, vr: u32) -> Option<usize> {
        self.variables
            .iter()
            .position(|v| v.value_reference == vr)
            .map(|i| i + 1)
    }

    /// The state derivatives, in the order of the continuous-state vector
    /// (fmi2GetDerivatives, fmi2GetContinuousStates): the order of
    /// ModelVariables, as the standard's `<Derivatives>` list gives it.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// let names: Vec<_> = md.state_derivatives().map(|v| v.name.as_str()).collect();
    /// assert_eq!(names, ["der(h)"]);
    /// ```
    pub fn state_derivatives(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(|v| v.derivative_of.is_some())
    }

    /// The value references of the continuous states, in the order of the
    /// state vector.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.continuous_states(), [1]);
    /// ```
    pub fn continuous_states(&self) -> Vec<u32> {
        self.state_derivatives()
            .filter_map(|d| d.derivative_of)
            .collect()
    }

    /// The event indicators, in the order of fmi2GetEventIndicators.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.event_indicators().map(|v| v.value_reference).collect::<Vec<_>>(), [3]);
    /// ```
    pub fn event_indicators(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(|v| v.event_indicator)
    }

    /// `numberOfEventIndicators` of FMI 2.0 (FMI 3.0 counts the
    /// `<EventIndicator>` elements).
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.number_of_event_indicators(), 1);
    /// ```
    pub fn number_of_event_indicators(&self) -> usize {
        self.event_indicators().count()
    }

    /// The outputs, in the order of ModelVariables (ModelStructure's Outputs).
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(5, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(7, "y", "1", "the output").depends_on(&[5]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.outputs().count(), 1);
    /// ```
    pub fn outputs(&self) -> impl Iterator<Item = &Variable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// The initial unknowns (FMI 2.0 2.2.8, FMI 3.0 2.4.8): the calculated
    /// outputs and, for Model Exchange, the calculated continuous states and
    /// every state derivative, in the order of ModelVariables. Their
    /// dependencies are `initial_depends_on`.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// // The state h (calculated) and its derivative.
    /// let unknowns: Vec<_> = md.initial_unknowns().map(|v| v.value_reference).collect();
    /// assert_eq!(unknowns, [1, 2]);
    /// ```
    pub fn initial_unknowns(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(|v| {
            let calculated = v.initial == Some(Initial::Calculated);
            let output = v.causality == Causality::Output;
            let state_or_derivative =
                v.derivative_of.is_some() || self.is_continuous_state(v.value_reference);
            (output || state_or_derivative) && calculated
        })
    }

    /// What unknown `vr` depends on as the standards' ModelStructure says it
    /// (and fmi3GetVariableDependencies answers): in Initialization Mode its
    /// InitialUnknown entry, afterwards its Output, ContinuousStateDerivative
    /// or EventIndicator entry. None: `vr` is no unknown there.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.dependencies(2, false), Some(&[1][..])); // der(h) depends on h
    /// assert_eq!(md.dependencies(0, false), None); // time is no unknown
    /// ```
    pub fn dependencies(&self, vr: u32, initialization: bool) -> Option<&[u32]> {
        let v = self.variable(vr)?;
        if initialization {
            self.initial_unknowns()
                .any(|u| u.value_reference == vr)
                .then_some(v.initial_depends_on.as_slice())
        } else {
            let unknown =
                v.causality == Causality::Output || v.derivative_of.is_some() || v.event_indicator;
            unknown.then_some(v.depends_on.as_slice())
        }
    }

    /// The independent variable (time), if the table declares one.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.independent().map(|v| v.name.as_str()), Some("time"));
    /// ```
    pub fn independent(&self) -> Option<&Variable> {
        self.variables
            .iter()
            .find(|v| v.causality == Causality::Independent)
    }

    /// Whether `vr` is a continuous state.
    ///
    /// ```
    /// use model_description::{Capabilities, ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::independent_time(0),
    ///         Variable::continuous_state(1, "h", "m", "the height"),
    ///         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]),
    ///         Variable::event_indicator(3, "z", "m", "zero at the floor").depends_on(&[1]),
    ///     ],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert!(md.is_continuous_state(1) && !md.is_continuous_state(2));
    /// ```
    pub fn is_continuous_state(&self, vr: u32) -> bool {
        self.state_derivatives()
            .any(|d| d.derivative_of == Some(vr))
    }

    /// Checks the table for mistakes a generator must not write to XML:
    /// the model identifier is a C identifier; names and value references
    /// are unique; every variable has a description and a declared unit;
    /// start values exactly where the causality and `initial` require
    /// them (FMI 2.0 section 2.2.7), within the limits; time, event
    /// indicators and derivatives of the right type and causality;
    /// dependencies only on inputs and states (initial ones only on inputs
    /// and exact parameters). The error is one line naming the variable.
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variable};
    ///
    /// let md = ModelDescription {
    ///     units: vec![units::NEWTON],
    ///     variables: vec![Variable::real_input(1, "f", "N", 0.0, "")],
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.validate(), Err("variable f has no description".to_string()));
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        let is_c_identifier = !self.model_identifier.is_empty()
            && !self
                .model_identifier
                .starts_with(|c: char| c.is_ascii_digit())
            && self
                .model_identifier
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !is_c_identifier {
            return Err(format!(
                "modelIdentifier {:?} is not a C identifier",
                self.model_identifier
            ));
        }
        let mut names = HashMap::new();
        let mut vrs = HashMap::new();
        for v in &self.variables {
            if names.insert(v.name.as_str(), ()).is_some() {
                return Err(format!("variable name {} is used twice", v.name));
            }
            if vrs.insert(v.value_reference, ()).is_some() {
                return Err(format!(
                    "value reference {} is used twice",
                    v.value_reference
                ));
            }
            if v.description.is_empty() {
                return Err(format!("variable {} has no description", v.name));
            }
            if let Some(unit) = v.unit()
                && !self.units.iter().any(|u| u.name == unit)
            {
                return Err(format!("variable {} uses undeclared unit {unit}", v.name));
            }
            let has_start = v.has_start();
            if v.causality == Causality::Independent
                && (v.value_type() != ValueType::Float64
                    || v.variability != Variability::Continuous
                    || v.initial.is_some())
            {
                return Err(format!(
                    "the independent variable {} must be a continuous Real without initial",
                    v.name
                ));
            }
            if v.event_indicator
                && (v.value_type() != ValueType::Float64
                    || v.variability != Variability::Continuous
                    || !matches!(v.causality, Causality::Local | Causality::Output))
            {
                return Err(format!(
                    "the event indicator {} must be a continuous Real local or output",
                    v.name
                ));
            }
            let needs_start = v.causality == Causality::Input || v.initial == Some(Initial::Exact);
            if needs_start != has_start {
                return Err(format!(
                    "variable {}: a start value is {} for its causality and initial",
                    v.name,
                    if needs_start {
                        "required"
                    } else {
                        "not allowed"
                    }
                ));
            }
            v.validate_fmi3(self)?;
            if let (Kind::Real { start: Some(s), .. }, true) = (&v.kind, has_start) {
                v.check_real(*s).map_err(|e| format!("start value: {e}"))?;
            }
            if let Kind::Integer { start: Some(s), .. } | Kind::Enumeration { start: Some(s), .. } =
                &v.kind
            {
                v.check_integer(*s)
                    .map_err(|e| format!("start value: {e}"))?;
            }
            if let Kind::Enumeration {
                type_name, items, ..
            } = &v.kind
            {
                let clash = self.variables.iter().any(|w| {
                    matches!(&w.kind, Kind::Enumeration { type_name: t, items: i, .. } if t == type_name && i != items)
                });
                if clash || items.is_empty() {
                    return Err(format!(
                        "enumeration type {type_name} of {} is empty or defined twice differently",
                        v.name
                    ));
                }
            }
            if let Some(state) = v.derivative_of {
                match self.variable(state) {
                    // A state may be an output too (FMI 2.0 2.2.8: the
                    // Reference FMUs' Dahlquist.x, BouncingBall.h).
                    Some(x)
                        if matches!(x.causality, Causality::Local | Causality::Output)
                            && x.variability == Variability::Continuous
                            && x.value_type() == ValueType::Float64 => {}
                    _ => {
                        return Err(format!(
                            "{} is the derivative of vr {state}, which is not a continuous local or output Real",
                            v.name
                        ));
                    }
                }
                if !self.capabilities.model_exchange {
                    return Err(format!(
                        "{} is a state derivative, but the FMU does not declare Model Exchange",
                        v.name
                    ));
                }
            }
            for &d in v.depends_on.iter() {
                match self.variable(d) {
                    Some(dep) if dep.causality == Causality::Input => {}
                    Some(_) if self.is_continuous_state(d) => {}
                    _ => {
                        return Err(format!(
                            "{} depends on vr {d}, which is neither an input nor a continuous state",
                            v.name
                        ));
                    }
                }
            }
            for &d in v.initial_depends_on.iter() {
                match self.variable(d) {
                    Some(dep)
                        if dep.causality == Causality::Input
                            || dep.initial == Some(Initial::Exact) => {}
                    _ => {
                        return Err(format!(
                            "output {} depends initially on vr {d}, which is neither an input nor an exact parameter",
                            v.name
                        ));
                    }
                }
            }
        }
        if self.independent().is_some()
            && self
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Independent)
                .count()
                > 1
        {
            return Err("more than one independent variable".into());
        }
        Ok(())
    }

    /// A canonical text of everything an importer relies on; the GUID is its
    /// hash, so any change of the interface changes the GUID.
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(5, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(7, "y", "1", "the output").depends_on(&[5]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// let mut renamed = md.clone();
    /// renamed.variables[1].name = "z".into();
    /// assert_ne!(renamed.interface_fingerprint(), md.interface_fingerprint());
    /// // The documentation is not part of the interface.
    /// let mut documented = md.clone();
    /// documented.documentation_html = "<p>Changed.</p>".into();
    /// assert_eq!(documented.interface_fingerprint(), md.interface_fingerprint());
    /// ```
    pub fn interface_fingerprint(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "fmi 2.0 cs {} {} {}",
            self.model_identifier, self.model_name, self.version
        );
        let _ = writeln!(s, "{}", self.capabilities.fingerprint());
        for u in &self.units {
            let _ = writeln!(s, "{}", u.fingerprint());
        }
        for v in &self.variables {
            // Arrays append their dimensions and start list; a scalar's line
            // is what it was before arrays existed, so its GUID is too.
            let _ = write!(
                s,
                "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{}",
                v.name,
                v.value_reference,
                v.causality,
                v.variability,
                v.initial,
                v.kind,
                v.depends_on,
                v.initial_depends_on,
                v.derivative_of,
                v.event_indicator
            );
            if !v.dimensions.is_empty() {
                let _ = write!(s, "|{:?}", v.dimensions);
            }
            if let Some(e) = &v.start_elements {
                let _ = write!(s, "|{e:?}");
            }
            s.push('\n');
        }
        s
    }

    /// `{xxxxxxxx-xxxx-5xxx-xxxx-xxxxxxxxxxxx}`: a name-based (v5) UUID of
    /// the [interface fingerprint](Self::interface_fingerprint) in the
    /// namespace [`guid_namespace`](Self::guid_namespace): the FMI 2.0
    /// `guid` and the FMI 3.0 `instantiationToken`, which an FMU compares
    /// with what the importer passes to `fmi2Instantiate`/`fmi3InstantiateXXX`.
    /// The same interface gives the same GUID on every build; a change an
    /// importer could notice gives another.
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variable};
    ///
    /// let md = ModelDescription {
    ///     units: vec![units::AMPERE],
    ///     variables: vec![Variable::real_input(1, "i", "A", 0.0, "Coil current")],
    ///     ..Default::default()
    /// };
    /// let guid = md.guid();
    /// assert_eq!((guid.len(), &guid[15..16]), (38, "5")); // braces, version 5
    /// assert_eq!(md.clone().guid(), guid);
    ///
    /// let mut renamed = md.clone();
    /// renamed.variables[0].name = "current".into();
    /// assert_ne!(renamed.guid(), guid);
    /// ```
    pub fn guid(&self) -> String {
        // The same interface under the same namespace gives the same GUID.
        let namespace =
            uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_URL, self.guid_namespace.as_bytes());
        let id = uuid::Uuid::new_v5(&namespace, self.interface_fingerprint().as_bytes());
        format!("{{{id}}}")
    }

    /// The FMI 2.0 `modelDescription.xml` (UTF-8, with the XML
    /// declaration). Write it only from a table that
    /// [`validate`](Self::validate) accepts.
    ///
    /// One table serves both standards, so the variables FMI 2.0 cannot
    /// express ([`Variable::fmi2_type`] `None`: Float32, the FMI 3.0
    /// integers, Binary, arrays, structural parameters) are left out of this
    /// file, and out of its ModelStructure's dependency lists: to an FMI 2.0
    /// importer they do not exist (FMI 2.0 section 2.2.7 knows only Real,
    /// Integer, Boolean, String and Enumeration), and the FMU's fmi2 getters
    /// and setters refuse their value references. The indices are those of
    /// the variables written.
    ///
    /// ```
    /// use model_description::{IntType, Kind, ModelDescription, Variable};
    ///
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::integer_input(1, "count", 0, "an Int32: FMI 2.0 Integer"),
    ///         Variable::input_of(2, "small", Kind::int(IntType::Int8, Some(0)), "an Int8: FMI 3.0 only"),
    ///     ],
    ///     ..Default::default()
    /// };
    /// let xml = md.to_xml();
    /// assert!(xml.starts_with(r#"<?xml version="1.0" encoding="UTF-8"?>"#));
    /// assert!(xml.contains(r#"<ScalarVariable name="count" valueReference="1""#));
    /// assert!(!xml.contains("small"));
    /// ```
    pub fn to_xml(&self) -> String {
        xml::write(self)
    }

    /// The FMI 3.0 `modelDescription.xml` of the same table: its
    /// instantiationToken is the GUID. Refused (with the reason) when the
    /// table has no independent variable, which FMI 3.0 requires.
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variable};
    ///
    /// let mut md = ModelDescription { units: vec![units::SECOND], ..Default::default() };
    /// assert!(md.to_xml_fmi3().is_err());
    /// md.variables.push(Variable::independent_time(0));
    /// let xml = md.to_xml_fmi3().unwrap();
    /// assert!(xml.contains(r#"<Float64 name="time" valueReference="0""#));
    /// ```
    pub fn to_xml_fmi3(&self) -> Result<String, String> {
        if self.independent().is_none() {
            return Err(format!(
                "{}: FMI 3.0 needs the independent variable (Variable::independent_time)",
                self.model_identifier
            ));
        }
        Ok(xml3::write(self))
    }

    /// `documentation/index.html`: the model's paragraphs and a table of
    /// its variables.
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variable};
    ///
    /// let md = ModelDescription {
    ///     units: vec![units::AMPERE],
    ///     variables: vec![Variable::real_input(1, "i", "A", 0.0, "the coil current")],
    ///     documentation_html: "<p>A coil.</p>".into(),
    ///     ..Default::default()
    /// };
    /// let html = md.to_html();
    /// assert!(html.contains("<p>A coil.</p>") && html.contains("the coil current"));
    /// ```
    pub fn to_html(&self) -> String {
        html::write(self, 2)
    }

    /// `documentation/index.html` of the FMI 3.0 FMU.
    ///
    /// ```
    /// use model_description::ModelDescription;
    /// let md = ModelDescription { model_name: "Ball".into(), ..Default::default() };
    /// assert!(md.to_html_fmi3().contains("Ball"));
    /// ```
    pub fn to_html_fmi3(&self) -> String {
        html::write(self, 3)
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod types_tests;
