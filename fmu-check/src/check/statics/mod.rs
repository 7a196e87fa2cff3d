//! Static rules: what a model description must satisfy beyond its XML
//! schema, read from the XML alone (no binary is loaded, so they run on any
//! FMU, of any platform). Each rule has an id, a severity and the clause of
//! FMI 2.0.4 and of FMI 3.0.2 it checks ("" where that standard has no such
//! rule); `docs/check.md` lists them against fmuCheck's and
//! fmu-manipulation-toolbox's.

mod declarations;
mod model;
mod structure;
#[cfg(test)]
mod tests;
mod variables;

pub use model::{List, Model, Unknown, Var};

use super::{Finding, Severity};
use crate::check::oracle::Standard;
use anyhow::Result;

/// One static rule.
#[derive(Debug, Clone, Copy)]
pub struct Rule {
    /// Its identifier, the `rule` of its findings.
    pub id: &'static str,
    /// The severity of its findings.
    pub severity: Severity,
    /// The clause of FMI 2.0 it comes from.
    pub fmi2: &'static str,
    /// The clause of FMI 3.0 it comes from.
    pub fmi3: &'static str,
}

const E: Severity = Severity::Violation;
const W: Severity = Severity::Warning;

/// Every static rule, in the order they run.
#[rustfmt::skip]
pub const RULES: &[Rule] = &[
    Rule { id: "unique-names", severity: E,
        fmi2: "FMI 2.0 2.2.7: name, the full, unique name of the variable",
        fmi3: "FMI 3.0 2.4 and 2.4.7.3: names of variables and of their aliases must be unique" },
    Rule { id: "unique-value-references", severity: E,
        fmi2: "",
        fmi3: "FMI 3.0 2.4.7.4: the valueReference must be unique for all variables of an FMU" },
    Rule { id: "causality-variability", severity: E,
        fmi2: "FMI 2.0 2.2.7: the allowed combinations of variability and causality",
        fmi3: "FMI 3.0 2.4.7.4: table-allowed-variability-causality-combinations" },
    Rule { id: "initial-not-allowed", severity: E,
        fmi2: "FMI 2.0 2.2.7: the possible values of initial for causality and variability",
        fmi3: "FMI 3.0 2.4.7.4: table-definition-initial" },
    Rule { id: "continuous-not-real", severity: E,
        fmi2: "FMI 2.0 2.2.7: only a variable of type Real can be continuous",
        fmi3: "FMI 3.0 2.4.7.4: only variables of type Float32 or Float64 may be continuous" },
    Rule { id: "continuous-by-default", severity: W,
        fmi2: "FMI 2.0 2.2.7: variability defaults to continuous, which only a Real can be",
        fmi3: "" },
    Rule { id: "independent-variable", severity: E,
        fmi2: "FMI 2.0 2.2.7: at most one ScalarVariable is independent, a Real",
        fmi3: "FMI 3.0 2.4.7.4: exactly one variable is independent, of a floating point type" },
    Rule { id: "start-required", severity: E,
        fmi2: "FMI 2.0 2.2.7: if initial = exact or approx, or causality = input, a start value must be provided; parameters and constants must have one",
        fmi3: "FMI 3.0 2.4.7.4: if initial = exact or approx a start must be provided; parameters, inputs and constants must have one" },
    Rule { id: "start-not-allowed", severity: E,
        fmi2: "FMI 2.0 2.2.7: if initial = calculated or causality = independent, it is not allowed to provide a start value",
        fmi3: "FMI 3.0 2.4.7.4: if initial = calculated or causality = independent, it is not allowed to provide a start" },
    Rule { id: "start-outside-bounds", severity: W,
        fmi2: "FMI 2.0 2.2.3: min and max bound the variable's value",
        fmi3: "FMI 3.0 2.4.4: min and max bound the variable's value" },
    Rule { id: "unit-not-defined", severity: E,
        fmi2: "FMI 2.0 2.2.2 and 2.2.3: unit names a Unit of UnitDefinitions",
        fmi3: "FMI 3.0 2.4.3: units are referenced by their unique name" },
    Rule { id: "display-unit-not-defined", severity: E,
        fmi2: "FMI 2.0 2.2.3: displayUnit names a DisplayUnit of the variable's Unit",
        fmi3: "FMI 3.0 2.4.3: displayUnit names a DisplayUnit of the variable's Unit" },
    Rule { id: "declared-type-not-defined", severity: E,
        fmi2: "FMI 2.0 2.2.7: declaredType names a SimpleType of TypeDefinitions of the same type",
        fmi3: "FMI 3.0 2.4.4: declaredType names a type of TypeDefinitions of the same type" },
    Rule { id: "derivative-reference", severity: E,
        fmi2: "FMI 2.0 2.2.7: derivative is the ScalarVariable index of a Real variable",
        fmi3: "FMI 3.0 2.4.7.4: derivative is the value reference of a Float32 or Float64 variable" },
    Rule { id: "dimension-reference", severity: E,
        fmi2: "",
        fmi3: "FMI 3.0 2.4.7.2: a Dimension's valueReference refers to a UInt64 constant or structural parameter; start or valueReference, not both" },
    Rule { id: "structure-reference", severity: E,
        fmi2: "FMI 2.0 2.2.8: index and dependencies are ScalarVariable indices, starting with 1",
        fmi3: "FMI 3.0 2.4.8: valueReference and dependencies are value references of variables" },
    Rule { id: "dependencies-kind-length", severity: E,
        fmi2: "FMI 2.0 2.2.8: if dependenciesKind is present, dependencies must be present and must have the same number of list elements",
        fmi3: "FMI 3.0 2.4.8: if dependenciesKind is present, dependencies must be present and must have the same number of list elements" },
    Rule { id: "dependencies-kind-not-real", severity: E,
        fmi2: "FMI 2.0 2.2.8: dependenciesKind constant, fixed, tunable, discrete only for Real unknowns",
        fmi3: "FMI 3.0 2.4.8: dependenciesKind constant, fixed, tunable, discrete only for floating point unknowns" },
    Rule { id: "dependencies-kind-initial", severity: E,
        fmi2: "FMI 2.0 2.2.8: dependenciesKind fixed, tunable and discrete are not for InitialUnknowns",
        fmi3: "FMI 3.0 2.4.8: dependenciesKind fixed, tunable and discrete are not for InitialUnknown" },
    Rule { id: "dependencies-order", severity: W,
        fmi2: "FMI 2.0 2.2.8: the indices of dependencies are ordered according to magnitude",
        fmi3: "" },
    Rule { id: "outputs-listed", severity: E,
        fmi2: "FMI 2.0 2.2.8: Outputs lists every variable with causality = output, and only those",
        fmi3: "FMI 3.0 2.4.8: Output lists every variable with causality = output, and only those" },
    Rule { id: "derivatives-listed", severity: E,
        fmi2: "FMI 2.0 2.2.8: all ScalarVariables listed in Derivatives must have attribute derivative",
        fmi3: "FMI 3.0 2.4.7.4: all variables listed in ContinuousStateDerivative must have attribute derivative" },
    Rule { id: "initial-unknowns-listed", severity: E,
        fmi2: "FMI 2.0 2.2.8: InitialUnknowns consists of all outputs with initial approx or calculated, calculated parameters, and states and derivatives with initial approx or calculated, without duplicates, in index order",
        fmi3: "FMI 3.0 2.4.8: InitialUnknown lists all outputs with initial approx or calculated, calculated parameters, and states and derivatives with initial approx or calculated, without duplicates; no event indicator" },
    Rule { id: "model-identifier", severity: E,
        fmi2: "FMI 2.0 3.3 and 4.3: modelIdentifier, a short class name according to C syntax",
        fmi3: "FMI 3.0 2.4.2: modelIdentifier, a short class name according to C syntax" },
    Rule { id: "enumeration-items", severity: E,
        fmi2: "FMI 2.0 2.2.3: the values of an enumeration's items must be unique (names too: the mapping is bijective)",
        fmi3: "FMI 3.0 2.4.4: name and value must be unique within the same EnumerationType" },
    Rule { id: "reinit-not-state", severity: E,
        fmi2: "FMI 2.0 2.2.7: reinit only for Model Exchange, and only for a continuous-time state",
        fmi3: "FMI 3.0 2.4.7.4: reinit may only be present for a continuous-time state (Model Exchange)" },
    Rule { id: "multiple-set-not-input", severity: E,
        fmi2: "FMI 2.0 2.2.7: canHandleMultipleSetPerTimeInstant only for Model Exchange, only for inputs",
        fmi3: "FMI 3.0 2.4.7.4: canHandleMultipleSetPerTimeInstant only for variables with causality = input" },
    Rule { id: "alias-settable", severity: E,
        fmi2: "FMI 2.0 2.2.7: two variables that can both be set cannot be aliases",
        fmi3: "" },
    Rule { id: "alias-start", severity: E,
        fmi2: "FMI 2.0 2.2.7: at most one variable of an alias set with variability != constant can have a start attribute",
        fmi3: "" },
    Rule { id: "alias-constant", severity: E,
        fmi2: "FMI 2.0 2.2.7: a constant can only be aliased to constants, with identical start values",
        fmi3: "" },
    Rule { id: "alias-unit", severity: E,
        fmi2: "FMI 2.0 2.2.7: the variables of an alias set have no unit or the same unit",
        fmi3: "" },
];

/// The rule by id (the rules' functions name theirs).
fn rule(id: &str) -> &'static Rule {
    RULES
        .iter()
        .find(|r| r.id == id)
        .unwrap_or_else(|| panic!("no static rule {id}"))
}

/// Collects the findings of the rules.
pub(super) struct Findings<'m> {
    pub model: &'m Model,
    pub found: Vec<Finding>,
}

impl Findings<'_> {
    /// A finding of rule `id`, at `line` of modelDescription.xml.
    pub fn push(&mut self, id: &str, line: u32, message: String) {
        let rule = rule(id);
        let clause = match self.model.standard {
            Standard::Fmi2 => rule.fmi2,
            Standard::Fmi3 => rule.fmi3,
        };
        debug_assert!(
            !clause.is_empty(),
            "{id} has no clause in {:?}",
            self.model.standard
        );
        self.found.push(Finding::new(
            "static",
            rule.severity,
            rule.id,
            clause,
            format!("line {line}: {message}"),
            false,
        ));
    }
}

/// The findings of every static rule on the model description `xml`; an
/// error only for what is not a model description at all.
pub fn check_xml(xml: &str) -> Result<Vec<Finding>> {
    let model = Model::parse(xml)?;
    let mut findings = Findings {
        model: &model,
        found: Vec::new(),
    };
    variables::check(&mut findings);
    declarations::check(&mut findings);
    structure::check(&mut findings);
    Ok(findings.found)
}

/// How many rules apply to `standard`.
pub fn rule_count(standard: Standard) -> usize {
    RULES
        .iter()
        .filter(|r| match standard {
            Standard::Fmi2 => !r.fmi2.is_empty(),
            Standard::Fmi3 => !r.fmi3.is_empty(),
        })
        .count()
}

/// The static findings of an FMU, or of a bare modelDescription.xml (a path
/// ending in `.xml`), and how many rules ran.
pub fn check_file(path: &std::path::Path) -> Result<(Vec<Finding>, usize)> {
    use anyhow::Context;
    let xml = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
    {
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?
    } else {
        crate::importer::read_model_description(path)?
    };
    let model = Model::parse(&xml).with_context(|| path.display().to_string())?;
    Ok((check_xml(&xml)?, rule_count(model.standard)))
}

/// The report of the static rules alone on an FMU or a modelDescription.xml:
/// no binary is loaded, no probe runs. (`check --static-only` adds
/// [`super::archive_findings`] for an FMU.)
pub fn report(path: &std::path::Path) -> Result<super::Report> {
    let (findings, static_rules) = check_file(path)?;
    Ok(super::Report {
        fmu: path.display().to_string(),
        starts: vec![],
        findings,
        probes: 0,
        static_rules,
    })
}
