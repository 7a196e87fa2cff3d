//! The static rules of the declarations around the variables: the
//! interfaces' model identifiers, the enumeration types, and the attributes
//! only some variables may have (reinit, canHandleMultipleSetPerTimeInstant).

use super::Findings;
use crate::check::oracle::Standard;
use std::collections::HashMap;

pub(super) fn check(f: &mut Findings) {
    let model = f.model;
    for (identifier, line) in &model.model_identifiers {
        let mut chars = identifier.chars();
        let c_syntax = chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !c_syntax {
            let message = format!("modelIdentifier {identifier:?} is no C identifier");
            f.push("model-identifier", *line, message);
        }
    }
    for e in &model.enumerations {
        let (mut names, mut values) = (HashMap::new(), HashMap::new());
        for (name, value, line) in &e.items {
            let twice = if names.insert(name, value).is_some() {
                Some(format!("item name {name:?}"))
            } else if values.insert(value, name).is_some() {
                Some(format!("item value {value}"))
            } else {
                None
            };
            if let Some(what) = twice {
                let message = format!("enumeration {:?} has the {what} twice", e.name);
                f.push("enumeration-items", *line, message);
            }
        }
    }
    let model_exchange = model.interfaces.iter().any(|i| i == "ModelExchange");
    for v in &model.variables {
        // FMI 2.0: not at all without Model Exchange; FMI 3.0: ignored there.
        let reinit_allowed =
            model.is_state(v) && (model_exchange || model.standard == Standard::Fmi3);
        if v.reinit.is_some() && !reinit_allowed {
            let why = if model.standard == Standard::Fmi2 && !model_exchange {
                "the FMU offers no Model Exchange"
            } else {
                "it is no continuous-time state"
            };
            f.push(
                "reinit-not-state",
                v.line,
                format!("{} has reinit, but {why}", v.name),
            );
        }
        let fmi2_without_me = model.standard == Standard::Fmi2 && !model_exchange;
        if v.multiple_set.is_some() && (v.causality != "input" || fmi2_without_me) {
            let why = if v.causality != "input" {
                format!("a {}", v.causality)
            } else {
                "an input of an FMU that offers no Model Exchange".to_owned()
            };
            let message = format!(
                "{} has canHandleMultipleSetPerTimeInstant, but is {why}",
                v.name
            );
            f.push("multiple-set-not-input", v.line, message);
        }
    }
}
