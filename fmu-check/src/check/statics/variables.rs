//! The static rules of ModelVariables (FMI 2.0 2.2.7, FMI 3.0 2.4.7).

use super::model::{Model, Var};
use super::Findings;
use crate::check::oracle::{initial, Standard};
use std::collections::HashMap;

pub(super) fn check(f: &mut Findings) {
    unique(f);
    independent(f);
    for v in &f.model.variables {
        combination(f, v);
        start(f, v);
        bounds(f, v);
        units(f, v);
        references(f, v);
    }
    if f.model.standard == Standard::Fmi2 {
        aliases(f);
    }
}

/// The variability as declared or by default.
pub(super) fn variability(model: &Model, v: &Var) -> String {
    v.variability.clone().unwrap_or_else(|| {
        initial::default_variability(model.standard, &v.causality, &v.type_name).to_owned()
    })
}

/// `initial` as declared or by default ("" where it has none).
pub(super) fn resolved_initial(model: &Model, v: &Var) -> String {
    initial::resolve(
        model.standard,
        &v.causality,
        &variability(model, v),
        v.initial.as_deref(),
    )
}

fn unique(f: &mut Findings) {
    let model = f.model;
    let mut names: HashMap<&str, &Var> = HashMap::new();
    let mut references: HashMap<u64, &Var> = HashMap::new();
    for v in &model.variables {
        // FMI 3.0 2.4.7.3: an alias's name is unique among variables and aliases.
        for name in std::iter::once(&v.name).chain(&v.aliases) {
            if let Some(first) = names.insert(name, v) {
                let message = format!("{name:?} is declared twice (first on line {})", first.line);
                f.push("unique-names", v.line, message);
            }
        }
        if model.standard == Standard::Fmi3 {
            if let Some(vr) = v.value_reference {
                if let Some(first) = references.insert(vr, v) {
                    let message =
                        format!("{} has value reference {vr}, as {} has", v.name, first.name);
                    f.push("unique-value-references", v.line, message);
                }
            }
        }
    }
}

/// FMI 2.0: at most one independent variable, FMI 3.0: exactly one; a
/// floating-point one.
fn independent(f: &mut Findings) {
    let model = f.model;
    let independent: Vec<&Var> = model
        .variables
        .iter()
        .filter(|v| v.causality == "independent")
        .collect();
    for v in independent
        .iter()
        .filter(|v| !Model::is_float(&v.type_name))
    {
        let message = format!("{} is independent but a {}", v.name, v.type_name);
        f.push("independent-variable", v.line, message);
    }
    let (at_least, line) = match model.standard {
        Standard::Fmi2 => (0, independent.get(1).map_or(1, |v| v.line)),
        Standard::Fmi3 => (1, independent.get(1).map_or(1, |v| v.line)),
    };
    if independent.len() > 1 || independent.len() < at_least {
        let names: Vec<&str> = independent.iter().map(|v| v.name.as_str()).collect();
        let message = format!(
            "{} independent variables ({})",
            independent.len(),
            if names.is_empty() {
                "none".to_owned()
            } else {
                names.join(", ")
            }
        );
        f.push("independent-variable", line, message);
    }
}

fn combination(f: &mut Findings, v: &Var) {
    let standard = f.model.standard;
    let variability = variability(f.model, v);
    let declared = if v.variability.is_some() {
        ""
    } else {
        " (by default)"
    };
    if !initial::combination_allowed(standard, &v.causality, &variability) {
        let message = format!(
            "{}: causality {} with variability {variability}{declared} is not an allowed combination",
            v.name, v.causality
        );
        f.push("causality-variability", v.line, message);
    } else if let (Some(given), Some(possible)) = (
        &v.initial,
        initial::possible(standard, &v.causality, &variability),
    ) {
        if !possible.contains(&given.as_str()) {
            let allowed = if possible.is_empty() {
                "none may be given".to_owned()
            } else {
                format!("it may be {}", possible.join(" or "))
            };
            let message = format!(
                "{}: initial {given} for causality {} and variability {variability}: {allowed}",
                v.name, v.causality
            );
            f.push("initial-not-allowed", v.line, message);
        }
    }
    if variability == "continuous" && !Model::is_float(&v.type_name) {
        if v.variability.is_some() {
            let message = format!("{} is a {} declared continuous", v.name, v.type_name);
            f.push("continuous-not-real", v.line, message);
        } else if !v.type_name.is_empty() {
            let message = format!(
                "{} is a {} without a variability: by the text it is continuous, which a {} cannot be; declare it discrete (or fixed, tunable)",
                v.name, v.type_name, v.type_name
            );
            f.push("continuous-by-default", v.line, message);
        }
    }
}

fn start(f: &mut Findings, v: &Var) {
    let initial = resolved_initial(f.model, v);
    let variability = variability(f.model, v);
    let needs = matches!(initial.as_str(), "exact" | "approx")
        || matches!(v.causality.as_str(), "input" | "parameter")
        || variability == "constant";
    if needs && v.start.is_none() && v.type_name != "Clock" {
        let why = if matches!(initial.as_str(), "exact" | "approx") {
            format!("initial = {initial}")
        } else if variability == "constant" {
            "a constant".to_owned()
        } else {
            format!("causality = {}", v.causality)
        };
        f.push(
            "start-required",
            v.line,
            format!("{} has no start ({why})", v.name),
        );
    }
    let forbids = initial == "calculated" || v.causality == "independent";
    if forbids && v.start.is_some() {
        let why = if v.causality == "independent" {
            "causality = independent".to_owned()
        } else {
            "initial = calculated".to_owned()
        };
        f.push(
            "start-not-allowed",
            v.line,
            format!("{} has a start ({why})", v.name),
        );
    }
}

fn bounds(f: &mut Findings, v: &Var) {
    let number = |s: &Option<String>| s.as_deref().and_then(|x| x.trim().parse::<f64>().ok());
    let (min, max) = (number(&v.min), number(&v.max));
    let Some(start) = &v.start else { return };
    for value in start
        .split_whitespace()
        .filter_map(|x| x.parse::<f64>().ok())
    {
        let below = min.is_some_and(|m| value < m);
        let above = max.is_some_and(|m| value > m);
        if below || above {
            let message = format!(
                "{}: start {value} outside [{}, {}]",
                v.name,
                v.min.as_deref().unwrap_or("-inf"),
                v.max.as_deref().unwrap_or("inf")
            );
            f.push("start-outside-bounds", v.line, message);
            return;
        }
    }
}

fn units(f: &mut Findings, v: &Var) {
    let model = f.model;
    if let Some(name) = &v.declared_type {
        let defined = model.types.iter().find(|t| &t.name == name);
        match defined {
            None => {
                let message = format!(
                    "{}: declaredType {name:?} is not in TypeDefinitions",
                    v.name
                );
                f.push("declared-type-not-defined", v.line, message);
            }
            Some(t) if t.type_name != v.type_name => {
                let message = format!(
                    "{}: declaredType {name:?} is a {} type, the variable a {}",
                    v.name, t.type_name, v.type_name
                );
                f.push("declared-type-not-defined", v.line, message);
            }
            Some(_) => {}
        }
    }
    let Some(unit) = unit_of(model, v) else {
        return;
    };
    let Some(defined) = model.units.iter().find(|u| u.name == unit) else {
        let message = format!(
            "{}: unit {unit:?} is not defined in UnitDefinitions",
            v.name
        );
        f.push("unit-not-defined", v.line, message);
        return;
    };
    if let Some(display) = &v.display_unit {
        if !defined.display_units.contains(display) {
            let message = format!(
                "{}: displayUnit {display:?} is not a DisplayUnit of {unit:?}",
                v.name
            );
            f.push("display-unit-not-defined", v.line, message);
        }
    }
}

/// The unit of `v`: its own `unit`, else its declaredType's (FMI 2.0 2.2.3,
/// FMI 3.0 2.4.4: a type definition's attributes are the defaults of the
/// variables that declare it).
fn unit_of(model: &Model, v: &Var) -> Option<String> {
    v.unit.clone().or_else(|| {
        let name = v.declared_type.as_ref()?;
        model.types.iter().find(|t| &t.name == name)?.unit.clone()
    })
}

fn references(f: &mut Findings, v: &Var) {
    let model = f.model;
    if let Some(d) = &v.derivative {
        let word = model.reference_word();
        match model.referenced(d) {
            None => {
                let message = format!("{}: derivative = {d} is no variable's {word}", v.name);
                f.push("derivative-reference", v.line, message);
            }
            Some(state) if !Model::is_float(&state.type_name) => {
                let message = format!(
                    "{}: derivative = {d} refers to {}, a {} (not a floating-point variable)",
                    v.name, state.name, state.type_name
                );
                f.push("derivative-reference", v.line, message);
            }
            Some(_) => {}
        }
    }
    for (start, vr) in &v.dimensions {
        let Some(vr) = vr else { continue };
        let message = if start.is_some() {
            format!("{}: a Dimension with both start and valueReference", v.name)
        } else {
            match model.referenced(vr) {
                None => format!("{}: Dimension valueReference {vr} is no variable's", v.name),
                Some(size) if size.type_name != "UInt64" => {
                    format!(
                        "{}: Dimension refers to {}, a {}, not a UInt64",
                        v.name, size.name, size.type_name
                    )
                }
                Some(size)
                    if size.causality != "structuralParameter"
                        && variability(model, size) != "constant" =>
                {
                    format!(
                        "{}: Dimension refers to {}, neither a constant nor a structural parameter",
                        v.name, size.name
                    )
                }
                Some(_) => continue,
            }
        };
        f.push("dimension-reference", v.line, message);
    }
}

/// FMI 2.0: variables of one base type with one value reference are an
/// alias set (Enumeration is read and written as Integer).
fn aliases(f: &mut Findings) {
    let model = f.model;
    let mut sets: HashMap<(&str, u64), Vec<&Var>> = HashMap::new();
    for v in &model.variables {
        let base = match v.type_name.as_str() {
            "Enumeration" => "Integer",
            t => t,
        };
        if let Some(vr) = v.value_reference {
            sets.entry((base, vr)).or_default().push(v);
        }
    }
    let mut sets: Vec<Vec<&Var>> = sets.into_values().filter(|s| s.len() > 1).collect();
    sets.sort_by_key(|s| s[0].index);
    for set in sets {
        alias_set(f, &set);
    }
}

fn alias_set(f: &mut Findings, set: &[&Var]) {
    let model = f.model;
    let names = || {
        set.iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let line = set[0].line;
    // "can be set with fmi2SetXXX": inputs and parameters (the standard's
    // example); an independent variable with any of them.
    let settable: Vec<&&Var> = set
        .iter()
        .filter(|v| matches!(v.causality.as_str(), "input" | "parameter"))
        .collect();
    let independent = set.iter().any(|v| v.causality == "independent");
    if settable.len() > 1 || (independent && !settable.is_empty()) {
        let message = format!(
            "alias set {{{}}} has more than one variable that can be set",
            names()
        );
        f.push("alias-settable", line, message);
    }
    let constant = |v: &Var| variability(model, v) == "constant";
    let with_start = set
        .iter()
        .filter(|v| !constant(v) && v.start.is_some())
        .count();
    if with_start > 1 {
        let message = format!(
            "alias set {{{}}}: {with_start} non-constant variables have a start",
            names()
        );
        f.push("alias-start", line, message);
    }
    let constants: Vec<&&Var> = set.iter().filter(|v| constant(v)).collect();
    if !constants.is_empty() {
        let starts_differ = constants.iter().any(|v| v.start != constants[0].start);
        if constants.len() < set.len() || starts_differ {
            let message = format!(
                "alias set {{{}}}: a constant aliased to a non-constant, or constants with different starts",
                names()
            );
            f.push("alias-constant", line, message);
        }
    }
    // The unit each variable has, its own or its declaredType's.
    let units: Vec<Option<String>> = set.iter().map(|v| unit_of(model, v)).collect();
    if units.iter().any(|u| u != &units[0]) {
        let each: Vec<String> = set
            .iter()
            .zip(&units)
            .map(|(v, u)| format!("{}: {}", v.name, u.as_deref().unwrap_or("none")))
            .collect();
        f.push(
            "alias-unit",
            line,
            format!(
                "alias set {{{}}} has different units ({})",
                names(),
                each.join(", ")
            ),
        );
    }
}
