//! FMI 2.0.4's tables of allowed calls, transcribed row by row: section
//! 3.2.3 (Model Exchange) and 4.2.4 (Co-Simulation). A cell is "x"
//! (allowed), "" (not allowed) or the number of the table's footnote (the
//! condition under which it is allowed). The columns "start, end" and
//! "fatal" are left out: no instance exists there.

use super::{Cell, Condition, Interface, State, Verdict};

/// The columns of the table of 3.2.3, in its order.
const ME_STATES: [State; 6] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
    State::Error,
];

/// FMI 2.0.4 3.2.3, "FMI 2.0 for Model Exchange".
const ME_TABLE: &[(&str, [&str; 6])] = &[
    ("fmi2SetDebugLogging", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2SetupExperiment", ["x", "", "", "", "", ""]),
    ("fmi2EnterInitializationMode", ["x", "", "", "", "", ""]),
    ("fmi2ExitInitializationMode", ["", "x", "", "", "", ""]),
    ("fmi2Terminate", ["", "", "x", "x", "", ""]),
    ("fmi2Reset", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2GetReal", ["", "2", "x", "x", "x", "7"]),
    ("fmi2GetInteger", ["", "2", "x", "x", "x", "7"]),
    ("fmi2GetBoolean", ["", "2", "x", "x", "x", "7"]),
    ("fmi2GetString", ["", "2", "x", "x", "x", "7"]),
    ("fmi2SetReal", ["1", "3", "4", "5", "", ""]),
    ("fmi2SetInteger", ["1", "3", "4", "", "", ""]),
    ("fmi2SetBoolean", ["1", "3", "4", "", "", ""]),
    ("fmi2SetString", ["1", "3", "4", "", "", ""]),
    ("fmi2GetFMUstate", ["x", "x", "x", "x", "x", "7"]),
    ("fmi2SetFMUstate", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2FreeFMUstate", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2SerializedFMUstateSize", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2SerializeFMUstate", ["x", "x", "x", "x", "x", "x"]),
    ("fmi2DeSerializeFMUstate", ["x", "x", "x", "x", "x", "x"]),
    (
        "fmi2GetDirectionalDerivative",
        ["", "x", "x", "x", "x", "7"],
    ),
    ("fmi2EnterEventMode", ["", "", "x", "x", "", ""]),
    ("fmi2NewDiscreteStates", ["", "", "x", "", "", ""]),
    ("fmi2EnterContinuousTimeMode", ["", "", "x", "", "", ""]),
    ("fmi2CompletedIntegratorStep", ["", "", "", "x", "", ""]),
    ("fmi2SetTime", ["", "", "8", "x", "", ""]),
    ("fmi2SetContinuousStates", ["", "", "", "x", "", ""]),
    ("fmi2GetEventIndicators", ["", "x", "x", "x", "x", "7"]),
    ("fmi2GetContinuousStates", ["", "x", "x", "x", "x", "7"]),
    ("fmi2GetDerivatives", ["", "x", "x", "x", "x", "7"]),
    (
        "fmi2GetNominalsOfContinuousStates",
        ["x", "x", "x", "x", "x", "7"],
    ),
];

/// The columns of the table of 4.2.4, in its order.
const CS_STATES: [State; 8] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
];

/// FMI 2.0.4 4.2.4, "FMI 2.0 for Co-Simulation".
const CS_TABLE: &[(&str, [&str; 8])] = &[
    (
        "fmi2SetDebugLogging",
        ["x", "x", "x", "x", "x", "x", "x", "x"],
    ),
    ("fmi2SetupExperiment", ["x", "", "", "", "", "", "", ""]),
    (
        "fmi2EnterInitializationMode",
        ["x", "", "", "", "", "", "", ""],
    ),
    (
        "fmi2ExitInitializationMode",
        ["", "x", "", "", "", "", "", ""],
    ),
    ("fmi2Terminate", ["", "", "x", "", "x", "", "", ""]),
    ("fmi2Reset", ["x", "x", "x", "", "x", "x", "x", "x"]),
    ("fmi2GetReal", ["", "2", "x", "", "8", "7", "x", "7"]),
    ("fmi2GetInteger", ["", "2", "x", "", "8", "7", "x", "7"]),
    ("fmi2GetBoolean", ["", "2", "x", "", "8", "7", "x", "7"]),
    ("fmi2GetString", ["", "2", "x", "", "8", "7", "x", "7"]),
    ("fmi2SetReal", ["1", "3", "6", "", "", "", "", ""]),
    ("fmi2SetInteger", ["1", "3", "6", "", "", "", "", ""]),
    ("fmi2SetBoolean", ["1", "3", "6", "", "", "", "", ""]),
    ("fmi2SetString", ["1", "3", "6", "", "", "", "", ""]),
    ("fmi2GetFMUstate", ["x", "x", "x", "", "8", "7", "x", "7"]),
    ("fmi2SetFMUstate", ["x", "x", "x", "", "x", "x", "x", "x"]),
    ("fmi2FreeFMUstate", ["x", "x", "x", "", "x", "x", "x", "x"]),
    (
        "fmi2SerializedFMUstateSize",
        ["x", "x", "x", "", "x", "x", "x", "x"],
    ),
    (
        "fmi2SerializeFMUstate",
        ["x", "x", "x", "", "x", "x", "x", "x"],
    ),
    (
        "fmi2DeSerializeFMUstate",
        ["x", "x", "x", "", "x", "x", "x", "x"],
    ),
    (
        "fmi2GetDirectionalDerivative",
        ["", "x", "x", "", "8", "7", "x", "7"],
    ),
    (
        "fmi2SetRealInputDerivatives",
        ["x", "x", "x", "", "", "", "", ""],
    ),
    (
        "fmi2GetRealOutputDerivatives",
        ["", "", "x", "", "8", "x", "x", "7"],
    ),
    ("fmi2DoStep", ["", "", "x", "", "", "", "", ""]),
    ("fmi2CancelStep", ["", "", "", "x", "", "", "", ""]),
    ("fmi2GetStatus", ["", "", "x", "x", "x", "", "x", ""]),
    ("fmi2GetRealStatus", ["", "", "x", "x", "x", "", "x", ""]),
    ("fmi2GetIntegerStatus", ["", "", "x", "x", "x", "", "x", ""]),
    ("fmi2GetBooleanStatus", ["", "", "x", "x", "x", "", "x", ""]),
    ("fmi2GetStringStatus", ["", "", "x", "x", "x", "", "x", ""]),
];

/// Every function of the table of `interface` (FMI 2.0 has no Scheduled
/// Execution: none).
pub fn functions(interface: Interface) -> Vec<&'static str> {
    match interface {
        Interface::ModelExchange => ME_TABLE.iter().map(|(f, _)| *f).collect(),
        Interface::CoSimulation { .. } => CS_TABLE.iter().map(|(f, _)| *f).collect(),
        Interface::ScheduledExecution => vec![],
    }
}

/// The states of the table of `interface`.
pub fn states(interface: Interface) -> &'static [State] {
    match interface {
        Interface::ModelExchange => &ME_STATES,
        Interface::CoSimulation { .. } => &CS_STATES,
        Interface::ScheduledExecution => &[],
    }
}

/// The cell of `function` in `state`; None for a function or state the
/// table of `interface` does not have.
pub fn cell(interface: Interface, function: &str, state: State) -> Option<Cell> {
    let (section, mark) = match interface {
        Interface::ModelExchange => {
            let column = ME_STATES.iter().position(|&s| s == state)?;
            let row = ME_TABLE.iter().find(|(f, _)| *f == function)?;
            ("3.2.3", row.1[column])
        }
        Interface::CoSimulation { .. } => {
            let column = CS_STATES.iter().position(|&s| s == state)?;
            let row = CS_TABLE.iter().find(|(f, _)| *f == function)?;
            ("4.2.4", row.1[column])
        }
        Interface::ScheduledExecution => return None,
    };
    let verdict = match mark {
        "x" => Verdict::Allowed,
        "" => Verdict::Forbidden,
        note => Verdict::If(footnote(interface, note)),
    };
    let note = if matches!(mark, "x" | "") {
        String::new()
    } else {
        format!(", note {mark}")
    };
    Some(Cell {
        verdict,
        clause: format!("FMI 2.0 {section}: {function} in {state:?}{note}"),
    })
}

/// The footnotes of the two tables (their numbers are shared, except 8).
fn footnote(interface: Interface, note: &str) -> Condition {
    match (note, interface) {
        ("1", _) => Condition::NotConstantExactOrApprox,
        ("2", _) => Condition::OutputOrInitialUnknown,
        ("3", _) => Condition::NotConstantExactOrInput,
        ("4" | "6", _) => Condition::InputOrTunableParameter,
        ("5", _) => Condition::ContinuousInputOrState,
        ("8", Interface::ModelExchange) => Condition::PureDiscreteTime,
        // 7; and 8 of 4.2.4: "always, but if status is other than
        // fmi2Terminated, retrieved values are useable for debugging only".
        _ => Condition::DebugValuesOnly,
    }
}
