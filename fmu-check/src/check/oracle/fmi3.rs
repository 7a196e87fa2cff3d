//! FMI 3.0.2's state machines, transcribed from the "Allowed Function
//! Calls" of each state: 2.3.1 (super state FMU State Settable), 2.3.2
//! Instantiated, 2.3.3 Initialization Mode, 2.3.4 (super state Initialized),
//! 2.3.5 Event Mode, 2.3.6 Configuration Mode, 2.3.7 Reconfiguration Mode,
//! 2.3.8 Terminated, 3.2.1 Continuous-Time Mode (Model Exchange), 4.2.1 Step
//! Mode (Co-Simulation), 5.2.1 Clock Activation Mode (Scheduled Execution).
//! A function a state does not list is not allowed there. Intermediate
//! Update Mode (4.2.2) and Clock Update Mode (5.2.2) are entered only from
//! inside an FMU's callback: no probe reaches them, they are left out.

use super::{Cell, Condition, Interface, State, Verdict};

/// The states of an instance of `interface`.
pub fn states(interface: Interface) -> Vec<State> {
    let mut states = vec![
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
    ];
    states.extend(match interface {
        Interface::ModelExchange => vec![State::EventMode, State::ContinuousTimeMode],
        Interface::CoSimulation {
            event_mode_used: true,
        } => vec![State::EventMode, State::StepComplete],
        Interface::CoSimulation { .. } => vec![State::StepComplete],
        Interface::ScheduledExecution => vec![State::ClockActivationMode],
    });
    states.extend([State::ReconfigurationMode, State::Terminated]);
    states
}

/// The getters and setters of variables, one row each (2.2.7):
/// `fmi3Get{VariableType}` and `fmi3Set{VariableType}` without Clock, whose
/// rules differ.
const VARIABLE_TYPES: [&str; 13] = [
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary",
];

/// The row of a C name: the getters and setters of all types but Clock are
/// one row each.
fn row(function: &str) -> &str {
    for (prefix, generic) in [
        ("fmi3Get", "fmi3Get{VariableType}"),
        ("fmi3Set", "fmi3Set{VariableType}"),
    ] {
        if let Some(t) = function.strip_prefix(prefix) {
            if VARIABLE_TYPES.contains(&t) {
                return generic;
            }
        }
    }
    match function {
        "fmi3GetIntervalDecimal"
        | "fmi3GetIntervalFraction"
        | "fmi3GetShiftDecimal"
        | "fmi3GetShiftFraction" => "fmi3GetInterval",
        "fmi3SetIntervalDecimal"
        | "fmi3SetIntervalFraction"
        | "fmi3SetShiftDecimal"
        | "fmi3SetShiftFraction" => "fmi3SetInterval",
        other => other,
    }
}

/// Whether `function` gets or sets variables (fmi3Get{VariableType},
/// fmi3Set{VariableType}).
pub fn is_variable_access(function: &str) -> bool {
    matches!(
        row(function),
        "fmi3Get{VariableType}" | "fmi3Set{VariableType}"
    )
}

/// Every function of FMI 3.0 that takes an instance (the getters and
/// setters as their rows), for tests and listings.
pub const FUNCTIONS: &[&str] = &[
    "fmi3SetDebugLogging",
    "fmi3Reset",
    "fmi3FreeInstance",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3Get{VariableType}",
    "fmi3Set{VariableType}",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetInterval",
    "fmi3SetInterval",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3GetOutputDerivatives",
    "fmi3EnterEventMode",
    "fmi3UpdateDiscreteStates",
    "fmi3EvaluateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// The functions only one interface has (3.2, 4.2, 5.2; "Not allowed in
/// Co-Simulation and Scheduled Execution" in 2.3.5 and 2.3.8).
fn interface_of(row: &str) -> Option<&'static str> {
    match row {
        "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates"
        | "fmi3GetNumberOfEventIndicators"
        | "fmi3GetNumberOfContinuousStates"
        | "fmi3EnterContinuousTimeMode"
        | "fmi3CompletedIntegratorStep"
        | "fmi3SetTime"
        | "fmi3SetContinuousStates" => Some("ModelExchange"),
        "fmi3GetOutputDerivatives" | "fmi3EnterStepMode" | "fmi3DoStep" => Some("CoSimulation"),
        "fmi3ActivateModelPartition" => Some("ScheduledExecution"),
        _ => None,
    }
}

fn interface_name(interface: Interface) -> &'static str {
    match interface {
        Interface::ModelExchange => "ModelExchange",
        Interface::CoSimulation { .. } => "CoSimulation",
        Interface::ScheduledExecution => "ScheduledExecution",
    }
}

use Condition as C;
use Verdict::{Allowed, Forbidden, If, Open};

/// The functions each state lists, with the section: (state, section,
/// [(row, verdict)]). Super states are expanded in `listed`.
#[rustfmt::skip]
fn state_list(state: State) -> (&'static str, Vec<(&'static str, Verdict)>) {
    match state {
        State::Instantiated => ("2.3.2", vec![
            ("fmi3Set{VariableType}", If(C::NotConstantExactOrApprox)),
            ("fmi3Get{VariableType}", Open("2.3.2 names fmi3Get{VariableType} among the functions that influence equations (the start values) but not among the allowed calls")),
            ("fmi3EnterConfigurationMode", If(C::HasStructuralParameters)),
            ("fmi3GetNumberOfContinuousStates", Allowed),
            ("fmi3GetNumberOfEventIndicators", Allowed),
            ("fmi3EnterInitializationMode", Allowed),
        ]),
        State::InitializationMode => ("2.3.3", vec![
            ("fmi3Set{VariableType}", If(C::NotConstantExactOrInput)),
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3GetContinuousStateDerivatives", Allowed),
            ("fmi3GetContinuousStates", Allowed),
            ("fmi3GetNominalsOfContinuousStates", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
            ("fmi3GetEventIndicators", Allowed),
            ("fmi3GetInterval", Allowed),
            ("fmi3SetInterval", Allowed),
            ("fmi3ExitInitializationMode", Allowed),
        ]),
        State::EventMode => ("2.3.5", vec![
            ("fmi3Set{VariableType}", If(C::InputTunableOrState)),
            ("fmi3SetClock", Allowed),
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3GetClock", Allowed),
            ("fmi3GetInterval", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
            ("fmi3GetContinuousStates", Allowed),
            ("fmi3GetContinuousStateDerivatives", Allowed),
            ("fmi3GetEventIndicators", Allowed),
            ("fmi3GetNumberOfContinuousStates", Allowed),
            ("fmi3GetNumberOfEventIndicators", Allowed),
            ("fmi3EvaluateDiscreteStates", If(C::ProvidesEvaluateDiscreteStates)),
            ("fmi3UpdateDiscreteStates", Allowed),
            ("fmi3EnterConfigurationMode", If(C::HasStructuralParameters)),
            ("fmi3EnterContinuousTimeMode", Allowed),
            ("fmi3EnterStepMode", Allowed),
        ]),
        State::ContinuousTimeMode => ("3.2.1", vec![
            ("fmi3SetTime", Allowed),
            ("fmi3Set{VariableType}", If(C::ContinuousInputOrState)),
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3SetContinuousStates", Allowed),
            ("fmi3GetContinuousStates", Allowed),
            ("fmi3GetContinuousStateDerivatives", Allowed),
            ("fmi3GetEventIndicators", Allowed),
            ("fmi3CompletedIntegratorStep", Allowed),
            ("fmi3EnterEventMode", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
        ]),
        State::StepComplete => ("4.2.1", vec![
            ("fmi3Set{VariableType}", If(C::InputOrTunableParameter)),
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3GetOutputDerivatives", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
            ("fmi3DoStep", Allowed),
            // "must not be called, if fmi3InstantiateCoSimulation signaled
            // eventModeUsed = fmi3False" (`cell` decides).
            ("fmi3EnterEventMode", Allowed),
            ("fmi3EnterConfigurationMode", If(C::HasStructuralParameters)),
        ]),
        State::ClockActivationMode => ("5.2.1", vec![
            ("fmi3Set{VariableType}", If(C::InputOrTunableParameter)),
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
            ("fmi3ActivateModelPartition", Allowed),
            ("fmi3GetInterval", Allowed),
            ("fmi3EnterConfigurationMode", Open("2.3.7 returns from Reconfiguration Mode to Clock Activation Mode, but 5.2.1 does not list fmi3EnterConfigurationMode")),
        ]),
        State::ConfigurationMode => ("2.3.6", vec![
            ("fmi3Set{VariableType}", If(C::StructuralParameter)),
            ("fmi3ExitConfigurationMode", Allowed),
        ]),
        State::ReconfigurationMode => ("2.3.7", vec![
            ("fmi3ExitConfigurationMode", Allowed),
            ("fmi3Set{VariableType}", If(C::TunableStructuralParameter)),
        ]),
        State::Terminated => ("2.3.8", vec![
            ("fmi3Get{VariableType}", Allowed),
            ("fmi3GetContinuousStateDerivatives", Allowed),
            ("fmi3GetContinuousStates", Allowed),
            ("fmi3GetNominalsOfContinuousStates", Allowed),
            ("fmi3GetEventIndicators", Allowed),
            ("fmi3GetDirectionalDerivative", Allowed),
            ("fmi3GetAdjointDerivative", Allowed),
            ("fmi3GetOutputDerivatives", Allowed),
        ]),
        _ => ("", vec![]),
    }
}

/// The states of super state Initialized (2.3.4): after
/// fmi3ExitInitializationMode, before fmi3Terminate.
fn initialized(state: State) -> bool {
    matches!(
        state,
        State::EventMode
            | State::ContinuousTimeMode
            | State::StepComplete
            | State::ClockActivationMode
    )
}

/// The verdict of `row` in `state`, and the section it comes from, before
/// the interface's own restrictions.
fn listed(row: &str, state: State) -> (String, Verdict) {
    const SETTABLE: [&str; 9] = [
        "fmi3SetDebugLogging",
        "fmi3Reset",
        "fmi3FreeInstance",
        "fmi3GetFMUState",
        "fmi3SetFMUState",
        "fmi3FreeFMUState",
        "fmi3SerializedFMUStateSize",
        "fmi3SerializeFMUState",
        "fmi3DeserializeFMUState",
    ];
    let configuring = matches!(state, State::ConfigurationMode | State::ReconfigurationMode);
    if SETTABLE.contains(&row) && !configuring {
        return ("2.3.1 (super state FMU State Settable)".into(), Allowed);
    }
    // The figure of 2.3 draws Configuration and Reconfiguration Mode
    // outside super state FMU State Settable: its FMU-state functions are
    // not allowed there; freeing, resetting and logging, the only ways out
    // besides fmi3ExitConfigurationMode, the text does not settle.
    if SETTABLE[..3].contains(&row) && configuring {
        let why = "the figure of 2.3 draws Configuration and Reconfiguration Mode outside super state FMU State Settable";
        return (format!("2.3.1 and 2.3.6 ({state:?})"), Open(why));
    }
    if matches!(
        row,
        "fmi3GetNumberOfVariableDependencies" | "fmi3GetVariableDependencies"
    ) {
        return (
            "2.2.9".into(),
            Open("2.2.9 defines the function without a state, and no state of 2.3 lists it"),
        );
    }
    if initialized(state) && matches!(row, "fmi3Terminate" | "fmi3GetNominalsOfContinuousStates") {
        return ("2.3.4 (super state Initialized)".into(), Allowed);
    }
    let (section, list) = state_list(state);
    let verdict = list
        .iter()
        .find(|(r, _)| *r == row)
        .map_or(Forbidden, |(_, v)| *v);
    (format!("{section} ({state:?})"), verdict)
}

/// The cell of the C function `function` (fmi3GetFloat64, or a row's name
/// such as fmi3Get{VariableType}) in `state` of an instance of `interface`;
/// None if FMI 3.0 has no such function or the interface no such state.
pub fn cell(interface: Interface, function: &str, state: State) -> Option<Cell> {
    let row = row(function);
    if !FUNCTIONS.contains(&row) || !states(interface).contains(&state) {
        return None;
    }
    let (section, mut verdict) = listed(row, state);
    let mut why = String::new();
    if let Some(only) = interface_of(row) {
        if only != interface_name(interface) && verdict != Forbidden {
            verdict = Forbidden;
            why = format!(", a function of {only} only");
        }
    }
    if row == "fmi3EnterEventMode"
        && matches!(
            interface,
            Interface::CoSimulation {
                event_mode_used: false
            }
        )
    {
        verdict = Forbidden;
        why = ", not with eventModeUsed = fmi3False (4.2.1)".into();
    }
    if row == "fmi3Set{VariableType}"
        && verdict == If(C::ContinuousInputOrState)
        && !matches!(
            function,
            "fmi3SetFloat32" | "fmi3SetFloat64" | "fmi3Set{VariableType}"
        )
    {
        verdict = Forbidden;
        why =
            ", whose variables are never continuous (2.4.7.4: only Float32 and Float64 are)".into();
    }
    if row == "fmi3SetClock" && interface == Interface::ScheduledExecution {
        verdict = Forbidden;
        why = ", fmi3ActivateModelPartition instead in Scheduled Execution (2.2.8)".into();
    }
    Some(Cell {
        verdict,
        clause: format!("FMI 3.0 {section}: {function}{why}"),
    })
}
