//! The static rules of ModelStructure (FMI 2.0 2.2.8, FMI 3.0 2.4.8).

use super::model::{List, Model, Unknown, Var};
use super::variables::resolved_initial;
use super::Findings;
use crate::check::oracle::Standard;
use std::collections::BTreeSet;

pub(super) fn check(f: &mut Findings) {
    let model = f.model;
    for u in &model.structure {
        references(f, u);
        kinds(f, u);
    }
    outputs(f);
    derivatives(f);
    initial_unknowns(f);
}

fn references(f: &mut Findings, u: &Unknown) {
    let model = f.model;
    let word = model.reference_word();
    if model.referenced(&u.reference).is_none() {
        let n = model.variables.len();
        let message = match model.standard {
            Standard::Fmi2 => format!(
                "{} index {:?} is not a ScalarVariable index (1 to {n})",
                u.element, u.reference
            ),
            Standard::Fmi3 => format!(
                "{} valueReference {:?} is no variable's",
                u.element, u.reference
            ),
        };
        f.push("structure-reference", u.line, message);
    }
    let Some(dependencies) = &u.dependencies else {
        return;
    };
    let unknown: Vec<&str> = dependencies
        .iter()
        .filter(|d| model.referenced(d).is_none())
        .map(String::as_str)
        .collect();
    if !unknown.is_empty() {
        let message = format!(
            "{} {}: dependencies {} are no variable's {word}",
            u.element,
            u.reference,
            unknown.join(" ")
        );
        f.push("structure-reference", u.line, message);
    }
    if model.standard == Standard::Fmi2 {
        let indices: Vec<usize> = dependencies.iter().filter_map(|d| d.parse().ok()).collect();
        if indices.windows(2).any(|w| w[0] >= w[1]) {
            let message = format!(
                "{} {}: dependencies \"{}\" are not in increasing order",
                u.element,
                u.reference,
                dependencies.join(" ")
            );
            f.push("dependencies-order", u.line, message);
        }
    }
}

fn kinds(f: &mut Findings, u: &Unknown) {
    let model = f.model;
    let Some(kinds) = &u.dependencies_kind else {
        return;
    };
    let n = u.dependencies.as_ref().map(Vec::len);
    if n != Some(kinds.len()) {
        let message = format!(
            "{} {}: {} dependencies and {} dependenciesKind",
            u.element,
            u.reference,
            n.map_or("no".to_owned(), |n| n.to_string()),
            kinds.len()
        );
        f.push("dependencies-kind-length", u.line, message);
    }
    if u.list == List::InitialUnknown {
        let late: Vec<&str> = kinds
            .iter()
            .map(String::as_str)
            .filter(|k| matches!(*k, "fixed" | "tunable" | "discrete"))
            .collect();
        if !late.is_empty() {
            let message = format!(
                "{} {}: dependenciesKind {}",
                u.element,
                u.reference,
                late.join(" ")
            );
            f.push("dependencies-kind-initial", u.line, message);
        }
    }
    let Some(v) = model.referenced(&u.reference) else {
        return;
    };
    let structured: Vec<&str> = kinds
        .iter()
        .map(String::as_str)
        .filter(|k| matches!(*k, "constant" | "fixed" | "tunable" | "discrete"))
        .collect();
    if !Model::is_float(&v.type_name) && !structured.is_empty() {
        let message = format!(
            "{} {} ({}, a {}): dependenciesKind {}",
            u.element,
            u.reference,
            v.name,
            v.type_name,
            structured.join(" ")
        );
        f.push("dependencies-kind-not-real", u.line, message);
    }
}

/// The variables of one list, by position in ModelVariables.
fn listed(model: &Model, list: List) -> BTreeSet<usize> {
    model
        .structure
        .iter()
        .filter(|u| u.list == list)
        .filter_map(|u| model.referenced(&u.reference))
        .map(|v| v.index)
        .collect()
}

fn var(model: &Model, index: usize) -> &Var {
    &model.variables[index - 1]
}

fn outputs(f: &mut Findings) {
    let model = f.model;
    let listed = listed(model, List::Output);
    for v in model.variables.iter().filter(|v| v.causality == "output") {
        if !listed.contains(&v.index) {
            let message = format!(
                "output {} is not listed in ModelStructure's outputs",
                v.name
            );
            f.push("outputs-listed", v.line, message);
        }
    }
    for u in model.structure.iter().filter(|u| u.list == List::Output) {
        if let Some(v) = model.referenced(&u.reference) {
            if v.causality != "output" {
                let message = format!(
                    "{} lists {}, whose causality is {}",
                    u.element, v.name, v.causality
                );
                f.push("outputs-listed", u.line, message);
            }
        }
    }
}

fn derivatives(f: &mut Findings) {
    let model = f.model;
    for u in model
        .structure
        .iter()
        .filter(|u| u.list == List::Derivative)
    {
        if let Some(v) = model.referenced(&u.reference) {
            if v.derivative.is_none() {
                let message = format!(
                    "{} lists {}, which has no derivative attribute",
                    u.element, v.name
                );
                f.push("derivatives-listed", u.line, message);
            }
        }
    }
}

/// The variables InitialUnknowns must list: outputs (not clocked) and
/// calculated parameters, states and state derivatives, the first and last
/// with initial approx or calculated.
fn required_initial_unknowns(model: &Model) -> BTreeSet<usize> {
    let computed = |v: &Var| matches!(resolved_initial(model, v).as_str(), "approx" | "calculated");
    let derivatives = listed(model, List::Derivative);
    let states: BTreeSet<usize> = derivatives
        .iter()
        .filter_map(|&i| var(model, i).derivative.as_deref())
        .filter_map(|d| model.referenced(d))
        .map(|v| v.index)
        .collect();
    model
        .variables
        .iter()
        .filter(|v| {
            (v.causality == "output" && !v.clocked && computed(v))
                || v.causality == "calculatedParameter"
                || ((states.contains(&v.index) || derivatives.contains(&v.index)) && computed(v))
        })
        .map(|v| v.index)
        .collect()
}

fn initial_unknowns(f: &mut Findings) {
    let model = f.model;
    let required = required_initial_unknowns(model);
    let entries: Vec<&Unknown> = model
        .structure
        .iter()
        .filter(|u| u.list == List::InitialUnknown)
        .collect();
    let event_indicators = listed(model, List::EventIndicator);
    let mut seen = BTreeSet::new();
    let mut previous = 0;
    for u in &entries {
        let Some(v) = model.referenced(&u.reference) else {
            continue;
        };
        if !seen.insert(v.index) {
            f.push(
                "initial-unknowns-listed",
                u.line,
                format!("{} is listed twice", v.name),
            );
        }
        // FMI 3.0 lets clocked variables be initial unknowns at will.
        let optional = model.standard == Standard::Fmi3 && v.clocked;
        if !(required.contains(&v.index) || optional) {
            let event_indicator = event_indicators.contains(&v.index);
            let what = if event_indicator {
                "an event indicator, which must not be"
            } else {
                "neither an output nor a calculated parameter, state or derivative with initial approx or calculated"
            };
            let message = format!("{} lists {}, {what}", u.element, v.name);
            f.push("initial-unknowns-listed", u.line, message);
        }
        if model.standard == Standard::Fmi2 && v.index < previous {
            let message = format!("{} is listed after a variable of a higher index", v.name);
            f.push("initial-unknowns-listed", u.line, message);
        }
        previous = v.index;
    }
    for &i in required.difference(&seen) {
        let v = var(model, i);
        let message = format!(
            "{} (causality {}, initial {}) is not listed among the initial unknowns",
            v.name,
            v.causality,
            resolved_initial(model, v)
        );
        f.push("initial-unknowns-listed", v.line, message);
    }
}
