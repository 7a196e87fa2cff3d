//! The one table in which an FMU says what it exposes.
//!
//! An FMU crate builds a [`ModelDescription`] (its variables with value
//! references, causality, variability, type, unit, start, limits, and the
//! inputs each output depends on). The FMI export layer dispatches
//! fmi2Get/fmi2Set through the same table, [`ModelDescription::to_xml`]
//! writes `modelDescription.xml` from it, and [`ModelDescription::guid`] is a
//! hash of it, so the XML, the binary and the GUID cannot drift apart.

mod html;
mod xml;

use std::collections::HashMap;
use std::fmt::Write as _;

/// FMI 2.0 causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    /// Set before initialization only.
    Fixed,
    /// May also be changed between communication steps.
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The type of a variable and its type-specific attributes.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    Real {
        /// Name of a unit from [`ModelDescription::units`].
        unit: &'static str,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Boolean {
        start: Option<bool>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    /// An FMI 2.0 enumeration (read and written with fmi2Get/SetInteger);
    /// its type is written to TypeDefinitions.
    Enumeration {
        type_name: &'static str,
        items: &'static [EnumItem],
        start: Option<i32>,
    },
}

/// One item of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumItem {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

/// The FMI 2.0 scalar types, for messages and type checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl std::fmt::Display for ScalarType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        })
    }
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub kind: Kind,
    /// For outputs: value references of the inputs this output depends on
    /// directly (within a communication point). Empty: none.
    pub depends_on: Vec<u32>,
    /// For outputs with initial = calculated: value references of the inputs
    /// and exact parameters the value at initialization depends on.
    pub initial_depends_on: Vec<u32>,
}

impl Variable {
    fn new(
        vr: u32,
        name: &str,
        description: &str,
        causality: Causality,
        variability: Variability,
        kind: Kind,
    ) -> Self {
        Self {
            name: name.to_owned(),
            value_reference: vr,
            description: description.to_owned(),
            causality,
            variability,
            initial: None,
            kind,
            depends_on: Vec::new(),
            initial_depends_on: Vec::new(),
        }
    }

    /// A continuous Real input.
    pub fn real_input(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f64,
        description: &str,
    ) -> Self {
        let kind = Kind::Real {
            unit,
            start: Some(start),
            min: None,
            max: None,
        };
        Self::new(
            vr,
            name,
            description,
            Causality::Input,
            Variability::Continuous,
            kind,
        )
    }

    /// A continuous Real output, calculated by the model.
    pub fn real_output(vr: u32, name: &str, unit: &'static str, description: &str) -> Self {
        let kind = Kind::Real {
            unit,
            start: None,
            min: None,
            max: None,
        };
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Output,
            Variability::Continuous,
            kind,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A parameter of any kind, set by the importer (initial = exact).
    fn parameter(
        vr: u32,
        name: &str,
        description: &str,
        variability: Variability,
        kind: Kind,
    ) -> Self {
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Parameter,
            variability,
            kind,
        );
        v.initial = Some(Initial::Exact);
        v
    }

    /// A Real parameter (initial = exact).
    pub fn real_parameter(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f64,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Real {
            unit,
            start: Some(start),
            min: None,
            max: None,
        };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// A Boolean parameter (initial = exact).
    pub fn boolean_parameter(
        vr: u32,
        name: &str,
        start: bool,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Boolean { start: Some(start) };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// An Integer parameter (initial = exact) with inclusive limits.
    pub fn integer_parameter(
        vr: u32,
        name: &str,
        start: i32,
        (min, max): (i32, i32),
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Integer {
            start: Some(start),
            min: Some(min),
            max: Some(max),
        };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// An enumeration parameter (initial = exact).
    pub fn enumeration_parameter(
        vr: u32,
        name: &str,
        type_name: &'static str,
        items: &'static [EnumItem],
        start: i32,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Enumeration {
            type_name,
            items,
            start: Some(start),
        };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// Sets the physical limits of a Real: values outside are refused.
    pub fn range(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        if let Kind::Real { min, max, .. } = &mut self.kind {
            *min = lo;
            *max = hi;
        }
        self
    }

    /// Declares the inputs an output depends on directly.
    pub fn depends_on(mut self, vrs: &[u32]) -> Self {
        self.depends_on = vrs.to_vec();
        self
    }

    /// Declares what an output's initial value depends on.
    pub fn initial_depends_on(mut self, vrs: &[u32]) -> Self {
        self.initial_depends_on = vrs.to_vec();
        self
    }

    pub fn scalar_type(&self) -> ScalarType {
        match self.kind {
            Kind::Real { .. } => ScalarType::Real,
            Kind::Boolean { .. } => ScalarType::Boolean,
            Kind::Integer { .. } | Kind::Enumeration { .. } => ScalarType::Integer,
        }
    }

    pub fn unit(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { unit, .. } => Some(unit),
            _ => None,
        }
    }

    pub fn limits(&self) -> (Option<f64>, Option<f64>) {
        match self.kind {
            Kind::Real { min, max, .. } => (min, max),
            _ => (None, None),
        }
    }

    /// Whether `value` lies within the variable's min/max; the error text
    /// names the variable, the value and the limits.
    pub fn check_real(&self, value: f64) -> Result<(), String> {
        let unit = self.unit().unwrap_or("");
        if !value.is_finite() {
            return Err(format!(
                "{} = {value} refused: not a finite number",
                self.name
            ));
        }
        let (lo, hi) = self.limits();
        let below = lo.is_some_and(|lo| value < lo);
        let above = hi.is_some_and(|hi| value > hi);
        if below || above {
            let fmt = |b: Option<f64>| b.map_or_else(|| "unbounded".to_owned(), |b| format!("{b}"));
            return Err(format!(
                "{} = {value} {unit} refused: outside its range [{}, {}] {unit}",
                self.name,
                fmt(lo),
                fmt(hi)
            ));
        }
        Ok(())
    }

    /// Whether `value` is allowed for an Integer (within min/max) or an
    /// enumeration (one of its items); the error names the variable, the
    /// value and what is allowed.
    pub fn check_integer(&self, value: i32) -> Result<(), String> {
        match &self.kind {
            Kind::Integer { min, max, .. } => {
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    let fmt = |b: Option<i32>| {
                        b.map_or_else(|| "unbounded".to_owned(), |b| b.to_string())
                    };
                    return Err(format!(
                        "{} = {value} refused: outside its range [{}, {}]",
                        self.name,
                        fmt(*min),
                        fmt(*max)
                    ));
                }
                Ok(())
            }
            Kind::Enumeration {
                items, type_name, ..
            } => {
                if items.iter().any(|i| i.value == value) {
                    return Ok(());
                }
                let allowed: Vec<String> = items
                    .iter()
                    .map(|i| format!("{} = {}", i.value, i.name))
                    .collect();
                Err(format!(
                    "{} = {value} refused: not an item of {type_name} ({})",
                    self.name,
                    allowed.join(", ")
                ))
            }
            _ => Err(format!("{} is not an Integer", self.name)),
        }
    }

    /// The name of an enumeration's item `value`.
    pub fn item_name(&self, value: i32) -> Option<&'static str> {
        match &self.kind {
            Kind::Enumeration { items, .. } => {
                items.iter().find(|i| i.value == value).map(|i| i.name)
            }
            _ => None,
        }
    }

    /// The FMI 2.0 rules for when fmi2SetXXX may change this variable.
    pub fn settable_before_initialization(&self) -> bool {
        self.variability != Variability::Constant
            && (self.causality == Causality::Input
                || self.initial.is_some_and(|i| i != Initial::Calculated))
    }

    pub fn settable_during_initialization(&self) -> bool {
        self.variability != Variability::Constant
            && (self.causality == Causality::Input || self.initial == Some(Initial::Exact))
    }

    pub fn settable_between_steps(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// A unit and its SI base-unit exponents: value_SI = factor * value.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of kg, m, s, A.
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub factor: f64,
}

impl Unit {
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, a: i32, factor: f64) -> Self {
        Self {
            name,
            kg,
            m,
            s,
            a,
            factor,
        }
    }
}

/// The units the models of this project use.
pub mod units {
    use super::Unit;
    pub const AMPERE: Unit = Unit::new("A", 0, 0, 0, 1, 1.0);
    pub const NEWTON: Unit = Unit::new("N", 1, 1, -2, 0, 1.0);
    pub const MICROMETRE: Unit = Unit::new("um", 0, 1, 0, 0, 1e-6);
    pub const SECOND: Unit = Unit::new("s", 0, 0, 1, 0, 1.0);
    /// Dimensionless; Real variables without a physical unit carry it.
    pub const ONE: Unit = Unit::new("1", 0, 0, 0, 0, 1.0);
    /// Unit of the transfer-function coefficients, which mix powers of s:
    /// declared dimensionless, their meaning is in each description.
    pub const COEFFICIENT: Unit = Unit::new("coefficient", 0, 0, 0, 0, 1.0);
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time_s: f64,
    pub stop_time_s: f64,
    pub step_size_s: f64,
}

/// The co-simulation capability flags, stated honestly.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// The log categories of the FMI 2.0 standard (section 2.1.5), which every
/// FMU of this project declares and honours.
pub const LOG_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "Events: initialization, steps, reset, termination",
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
    ("logAll", "Every call into the FMU, with its arguments"),
];

/// Everything `modelDescription.xml` says about one FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub model_name: String,
    /// A C identifier: the name of the shared library and the FMU file.
    pub model_identifier: String,
    pub description: String,
    pub version: String,
    pub units: Vec<Unit>,
    pub variables: Vec<Variable>,
    pub default_experiment: DefaultExperiment,
    pub capabilities: Capabilities,
    /// HTML paragraphs for `documentation/index.html`.
    pub documentation_html: String,
}

impl ModelDescription {
    /// The variable with value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    pub fn variable_by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// 1-based position in ModelVariables, as ModelStructure counts.
    pub fn index_of(&self, vr: u32) -> Option<usize> {
        self.variables
            .iter()
            .position(|v| v.value_reference == vr)
            .map(|i| i + 1)
    }

    /// Checks the table for mistakes a generator must not write to XML.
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
            if let Some(unit) = v.unit() {
                if !self.units.iter().any(|u| u.name == unit) {
                    return Err(format!("variable {} uses undeclared unit {unit}", v.name));
                }
            }
            let has_start = match v.kind {
                Kind::Real { start, .. } => start.is_some(),
                Kind::Boolean { start } => start.is_some(),
                Kind::Integer { start, .. } | Kind::Enumeration { start, .. } => start.is_some(),
            };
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
            for &d in v.depends_on.iter() {
                match self.variable(d) {
                    Some(dep) if dep.causality == Causality::Input => {}
                    _ => {
                        return Err(format!(
                            "output {} depends on vr {d}, which is not an input",
                            v.name
                        ))
                    }
                }
            }
            for &d in v.initial_depends_on.iter() {
                match self.variable(d) {
                    Some(dep) if dep.causality == Causality::Input || dep.initial == Some(Initial::Exact) => {}
                    _ => {
                        return Err(format!(
                            "output {} depends initially on vr {d}, which is neither an input nor an exact parameter",
                            v.name
                        ))
                    }
                }
            }
        }
        Ok(())
    }

    /// A canonical text of everything an importer relies on; the GUID is its
    /// hash, so any change of the interface changes the GUID.
    pub fn interface_fingerprint(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "fmi 2.0 cs {} {} {}",
            self.model_identifier, self.model_name, self.version
        );
        let _ = writeln!(s, "{:?}", self.capabilities);
        for u in &self.units {
            let _ = writeln!(s, "{u:?}");
        }
        for v in &self.variables {
            let _ = writeln!(
                s,
                "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
                v.name,
                v.value_reference,
                v.causality,
                v.variability,
                v.initial,
                v.kind,
                v.depends_on,
                v.initial_depends_on
            );
        }
        s
    }

    /// `{xxxxxxxx-xxxx-5xxx-xxxx-xxxxxxxxxxxx}`: a name-based (v5) UUID of the
    /// interface fingerprint.
    pub fn guid(&self) -> String {
        // The namespace is fixed for this project: the same interface gives the same GUID.
        let namespace =
            uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_URL, b"urn:mrf-bearing-igwo-pid:fmi2");
        let id = uuid::Uuid::new_v5(&namespace, self.interface_fingerprint().as_bytes());
        format!("{{{id}}}")
    }

    /// The FMI 2.0 `modelDescription.xml`.
    pub fn to_xml(&self) -> String {
        xml::write(self)
    }

    /// `documentation/index.html`.
    pub fn to_html(&self) -> String {
        html::write(self)
    }
}

#[cfg(test)]
mod tests;
