//! The oracle against the standard's text (cells quoted from it) and
//! against the export layer's own table, cell by cell.

use super::*;
use fmu_export::calls::{Function, Interface as ExportInterface, Standard as ExportStandard};
use fmu_export::State as ExportState;

fn verdict(standard: Standard, interface: Interface, function: &str, state: State) -> Verdict {
    cell(standard, interface, function, state)
        .unwrap_or_else(|| panic!("no cell for {function} in {state:?}"))
        .verdict
}

const CS2: Interface = Interface::CoSimulation {
    event_mode_used: false,
};

/// Cells read off FMI 2.0.4's tables, the conditions of their footnotes
/// included.
#[test]
fn fmi2_cells_are_the_tables_of_3_2_3_and_4_2_4() {
    use State::*;
    let me = Interface::ModelExchange;
    let v = |i, f, s| verdict(Standard::Fmi2, i, f, s);
    assert_eq!(v(CS2, "fmi2GetStatus", Error), Verdict::Forbidden);
    assert_eq!(v(CS2, "fmi2GetStatus", StepInProgress), Verdict::Allowed);
    assert_eq!(v(CS2, "fmi2Terminate", StepFailed), Verdict::Allowed);
    assert_eq!(v(CS2, "fmi2Reset", StepInProgress), Verdict::Forbidden);
    assert_eq!(
        v(CS2, "fmi2GetReal", StepFailed),
        Verdict::If(Condition::DebugValuesOnly)
    );
    assert_eq!(
        v(CS2, "fmi2SetReal", StepComplete),
        Verdict::If(Condition::InputOrTunableParameter)
    );
    assert_eq!(
        v(me, "fmi2SetTime", EventMode),
        Verdict::If(Condition::PureDiscreteTime)
    );
    assert_eq!(
        v(me, "fmi2SetReal", ContinuousTimeMode),
        Verdict::If(Condition::ContinuousInputOrState)
    );
    assert_eq!(
        v(me, "fmi2SetInteger", ContinuousTimeMode),
        Verdict::Forbidden
    );
    assert_eq!(
        v(me, "fmi2GetNominalsOfContinuousStates", Instantiated),
        Verdict::Allowed
    );
    assert_eq!(
        v(me, "fmi2GetDerivatives", Instantiated),
        Verdict::Forbidden
    );
    // A function of the other interface has no cell.
    assert!(cell(Standard::Fmi2, me, "fmi2DoStep", EventMode).is_none());
    assert!(cell(Standard::Fmi2, CS2, "fmi2DoStep", EventMode).is_none());
    let c = cell(Standard::Fmi2, CS2, "fmi2SetReal", Instantiated).unwrap();
    assert_eq!(
        c.clause,
        "FMI 2.0 4.2.4: fmi2SetReal in Instantiated, note 1"
    );
}

/// FMI 3.0's lists of allowed calls, with the interface's restrictions.
#[test]
fn fmi3_cells_are_the_state_machines_of_2_3_to_5_2() {
    use State::*;
    let me = Interface::ModelExchange;
    let cs_events = Interface::CoSimulation {
        event_mode_used: true,
    };
    let se = Interface::ScheduledExecution;
    let v = |i, f, s| verdict(Standard::Fmi3, i, f, s);
    assert_eq!(v(me, "fmi3SetTime", EventMode), Verdict::Forbidden);
    assert_eq!(v(me, "fmi3SetTime", ContinuousTimeMode), Verdict::Allowed);
    assert_eq!(v(me, "fmi3EnterEventMode", EventMode), Verdict::Forbidden);
    assert_eq!(
        v(CS2, "fmi3EnterEventMode", StepComplete),
        Verdict::Forbidden
    );
    assert_eq!(
        v(cs_events, "fmi3EnterEventMode", StepComplete),
        Verdict::Allowed
    );
    assert_eq!(
        v(cs_events, "fmi3EnterStepMode", EventMode),
        Verdict::Allowed
    );
    assert_eq!(v(me, "fmi3EnterStepMode", EventMode), Verdict::Forbidden);
    assert_eq!(
        v(cs_events, "fmi3GetContinuousStates", EventMode),
        Verdict::Forbidden
    );
    assert_eq!(
        v(se, "fmi3ActivateModelPartition", ClockActivationMode),
        Verdict::Allowed
    );
    assert_eq!(
        v(se, "fmi3Terminate", ClockActivationMode),
        Verdict::Allowed
    );
    assert_eq!(v(se, "fmi3GetUInt8", Terminated), Verdict::Allowed);
    assert_eq!(v(se, "fmi3GetFMUState", Terminated), Verdict::Allowed);
    // Outside super state FMU State Settable in the figure of 2.3.
    assert_eq!(
        v(se, "fmi3GetFMUState", ConfigurationMode),
        Verdict::Forbidden
    );
    assert!(matches!(
        v(me, "fmi3FreeInstance", ReconfigurationMode),
        Verdict::Open(_)
    ));
    assert_eq!(
        v(me, "fmi3SetInt32", ConfigurationMode),
        Verdict::If(Condition::StructuralParameter)
    );
    assert!(matches!(
        v(me, "fmi3GetFloat64", Instantiated),
        Verdict::Open(_)
    ));
    assert_eq!(
        v(CS2, "fmi3GetOutputDerivatives", Terminated),
        Verdict::Allowed
    );
    assert_eq!(
        v(me, "fmi3GetOutputDerivatives", Terminated),
        Verdict::Forbidden
    );
    // Step Mode is no state of Model Exchange; FMI 3.0 has no Error state.
    assert!(cell(Standard::Fmi3, me, "fmi3DoStep", StepComplete).is_none());
    assert!(cell(Standard::Fmi3, CS2, "fmi3DoStep", Error).is_none());
    let c = cell(Standard::Fmi3, CS2, "fmi3GetEventIndicators", StepComplete).unwrap();
    assert_eq!(c.verdict, Verdict::Forbidden);
}

/// Which variable may be set where: Reference FMUs' Feedthrough has a
/// discrete input, which FMI 2.0 (3.2.3, note 5) and FMI 3.0 (3.2.1) do not
/// let a master set in Continuous-Time Mode.
#[test]
fn variables_are_set_and_got_by_causality_variability_and_initial() {
    let var = |c: &str, v: &str, i: Option<&str>| Variable {
        causality: c.into(),
        variability: v.into(),
        initial: initial::resolve(Standard::Fmi2, c, v, i),
        ..Default::default()
    };
    let me = Interface::ModelExchange;
    let set2 = |s, v: &Variable| may_set(Standard::Fmi2, me, s, v).unwrap().may_call();
    let discrete_input = var("input", "discrete", None);
    let continuous_input = var("input", "continuous", None);
    assert!(!set2(State::ContinuousTimeMode, &discrete_input));
    assert!(set2(State::ContinuousTimeMode, &continuous_input));
    assert!(set2(State::EventMode, &discrete_input));
    // An input has no initial in FMI 2.0: not settable in Instantiated (note 1).
    assert!(!set2(State::Instantiated, &continuous_input));
    assert!(set2(State::InitializationMode, &continuous_input));
    let fixed = var("parameter", "fixed", None);
    let tunable = var("parameter", "tunable", None);
    assert!(set2(State::Instantiated, &fixed) && !set2(State::EventMode, &fixed));
    assert!(set2(State::EventMode, &tunable));
    let calculated_output = var("output", "continuous", None);
    assert_eq!(calculated_output.initial, "calculated");
    assert!(!set2(State::InitializationMode, &calculated_output));
    let state = Variable {
        is_state: true,
        ..var("local", "continuous", None)
    };
    assert!(set2(State::ContinuousTimeMode, &state));
    // Getting in Initialization Mode (note 2): outputs and initial unknowns.
    let get2 = |v: &Variable| {
        may_get(Standard::Fmi2, me, State::InitializationMode, v)
            .unwrap()
            .may_call()
    };
    assert!(get2(&calculated_output) && !get2(&var("local", "continuous", None)));
    // FMI 3.0: structural parameters in Configuration Mode only.
    let structural = Variable {
        causality: "structuralParameter".into(),
        variability: "fixed".into(),
        initial: "exact".into(),
        ..Default::default()
    };
    let set3 = |s| {
        may_set(Standard::Fmi3, me, s, &structural)
            .unwrap()
            .may_call()
    };
    assert!(set3(State::ConfigurationMode) && !set3(State::ReconfigurationMode));
    assert!(!set3(State::EventMode));
}

/// The export layer's states and the interfaces it serves, as the oracle's.
fn export_interfaces() -> [(ExportInterface, bool, Interface); 3] {
    [
        (
            ExportInterface::ModelExchange,
            false,
            Interface::ModelExchange,
        ),
        (ExportInterface::CoSimulation, false, CS2),
        (
            ExportInterface::CoSimulation,
            true,
            Interface::CoSimulation {
                event_mode_used: true,
            },
        ),
    ]
}

fn oracle_state(s: ExportState) -> State {
    match s {
        ExportState::Instantiated => State::Instantiated,
        ExportState::InitializationMode => State::InitializationMode,
        ExportState::StepComplete => State::StepComplete,
        ExportState::Terminated => State::Terminated,
        ExportState::Error => State::Error,
        ExportState::EventMode => State::EventMode,
        ExportState::ContinuousTimeMode => State::ContinuousTimeMode,
    }
}

/// The C name the oracle knows a function of the export layer by (its
/// grouped FMI 3.0 names by one of the group).
fn oracle_name(f: Function, standard: ExportStandard) -> &'static str {
    match (f, standard) {
        (Function::GetOtherType, _) => "fmi3GetFloat32",
        (Function::SetOtherType, _) => "fmi3SetFloat32",
        (Function::ClockTiming, _) => "fmi3GetIntervalDecimal",
        (f, s) => f.name_in(s),
    }
}

/// One disagreement: standard, interface, function, state, and whether the
/// export layer allows the call.
type Difference = (Standard, Interface, &'static str, State, bool);

/// Every cell where the export layer's table and the oracle disagree (an
/// Open cell of the oracle agrees with either answer).
fn differences() -> Vec<Difference> {
    let mut found = Vec::new();
    for (export_standard, standard) in [
        (ExportStandard::Fmi2, Standard::Fmi2),
        (ExportStandard::Fmi3, Standard::Fmi3),
    ] {
        for (export_interface, event_mode_used, interface) in export_interfaces() {
            if standard == Standard::Fmi2 && event_mode_used {
                continue; // FMI 2.0 Co-Simulation has no Event Mode.
            }
            for &f in Function::ALL {
                let name = oracle_name(f, export_standard);
                for s in ExportState::ALL {
                    let Some(c) = cell(standard, interface, name, oracle_state(s)) else {
                        continue;
                    };
                    let exported = f.refusal(export_interface, event_mode_used, s).is_none();
                    let agree = matches!(c.verdict, Verdict::Open(_)) || c.may_call() == exported;
                    if !agree {
                        found.push((standard, interface, name, oracle_state(s), exported));
                    }
                }
            }
        }
    }
    found
}

/// The cells where the export layer's table is meant to differ from the
/// standard's, with the reason of each. (FMI 2.0: none.)
fn expected_differences() -> Vec<(Difference, &'static str)> {
    let me = Interface::ModelExchange;
    let cs_events = Interface::CoSimulation {
        event_mode_used: true,
    };
    let three = Standard::Fmi3;
    let mut expected = vec![];
    // The export layer serves FMI 3.0 with FMI 2.0's table of 3.2.3, which
    // allows a little more than FMI 3.0 lists: accepting a call the
    // standard does not list is a robustness choice (the importer must not
    // make it), never a refusal of an allowed call.
    const FROM_FMI2: &str =
        "FMI 2.0 3.2.3 allows it, FMI 3.0 does not list it: the layer accepts it";
    expected.push((
        (three, me, "fmi3EnterEventMode", State::EventMode, true),
        FROM_FMI2,
    ));
    expected.push((
        (three, me, "fmi3SetTime", State::EventMode, true),
        FROM_FMI2,
    ));
    expected.push((
        (
            three,
            me,
            "fmi3GetNominalsOfContinuousStates",
            State::Instantiated,
            true,
        ),
        FROM_FMI2,
    ));
    for f in [
        "fmi3GetNumberOfEventIndicators",
        "fmi3GetNumberOfContinuousStates",
    ] {
        for s in [
            State::InitializationMode,
            State::ContinuousTimeMode,
            State::Terminated,
        ] {
            expected.push((
                (three, me, f, s, true),
                "FMI 3.0 lists it in Instantiated and Event Mode only; the counts are fixed, the layer answers them in every state",
            ));
        }
    }
    // Conditions on the FMU that the export layer's FMUs never meet.
    for i in [me, CS2, cs_events] {
        let step_mode = (i != me).then_some(State::StepComplete);
        for s in [Some(State::Instantiated), step_mode].into_iter().flatten() {
            expected.push((
                (three, i, "fmi3EnterConfigurationMode", s, false),
                "allowed only with structural parameters, and the layer's FMUs declare none",
            ));
        }
        expected.push((
            (
                three,
                i,
                "fmi3GetIntervalDecimal",
                State::InitializationMode,
                false,
            ),
            "a Clock function, and the layer's FMUs declare no Clock",
        ));
    }
    for i in [me, cs_events] {
        let no_clock = "a Clock function, and the layer's FMUs declare no Clock";
        expected.push((
            (three, i, "fmi3GetIntervalDecimal", State::EventMode, false),
            no_clock,
        ));
        expected.push((
            (
                three,
                i,
                "fmi3EnterConfigurationMode",
                State::EventMode,
                false,
            ),
            "allowed only with structural parameters, and the layer's FMUs declare none",
        ));
        expected.push((
            (three, i, "fmi3EvaluateDiscreteStates", State::EventMode, false),
            "allowed only with providesEvaluateDiscreteStates, which the layer's FMUs do not declare",
        ));
    }
    expected
}

/// The export layer's table (`fmu_export::calls`) against the oracle,
/// cell by cell: every difference is one of `expected_differences`, and
/// every expected one is still there.
#[test]
fn the_export_layers_table_differs_only_where_explained() {
    let found = differences();
    let expected = expected_differences();
    let unexplained: Vec<&Difference> = found
        .iter()
        .filter(|d| !expected.iter().any(|(e, _)| e == *d))
        .collect();
    assert!(
        unexplained.is_empty(),
        "cells where fmu_export::calls and the standard differ, unexplained \
         (standard, interface, function, state, the layer allows):\n{unexplained:#?}"
    );
    let gone: Vec<&(Difference, &str)> = expected
        .iter()
        .filter(|(e, _)| !found.contains(e))
        .collect();
    assert!(
        gone.is_empty(),
        "expected differences no longer found: {gone:#?}"
    );
    assert_eq!(
        found.len(),
        expected.len(),
        "an expected difference listed twice"
    );
}

/// The call-table probe drives every row of the oracle's Co-Simulation
/// table through a function it knows how to call (`Function::by_name`).
#[test]
fn every_row_of_the_fmi2_tables_is_a_function_the_probe_can_call() {
    for interface in [Interface::ModelExchange, CS2] {
        for name in fmi2::functions(interface) {
            assert!(Function::by_name(name).is_some(), "{name}");
        }
        assert_eq!(
            fmi2::states(interface).len(),
            if interface == CS2 { 8 } else { 6 }
        );
    }
}

/// Cells of FMI 2.0 2.2.7's and FMI 3.0 2.4.7.4's tables of initial.
#[test]
fn the_tables_of_initial_are_the_standards() {
    use initial::{combination_allowed, possible};
    let (two, three) = (Standard::Fmi2, Standard::Fmi3);
    assert_eq!(possible(two, "input", "continuous"), Some(vec![]));
    assert_eq!(possible(three, "input", "continuous"), Some(vec!["exact"]));
    assert_eq!(
        possible(two, "local", "fixed"),
        Some(vec!["calculated", "approx"])
    );
    assert_eq!(possible(two, "output", "discrete").unwrap().len(), 3);
    assert_eq!(
        possible(three, "structuralParameter", "tunable"),
        Some(vec!["exact"])
    );
    assert!(!combination_allowed(two, "structuralParameter", "fixed"));
    assert!(!combination_allowed(three, "input", "fixed"));
    assert!(!combination_allowed(two, "parameter", "continuous"));
    assert!(combination_allowed(two, "independent", "continuous"));
    assert!(!combination_allowed(three, "independent", "discrete"));
    assert_eq!(
        initial::resolve(two, "output", "continuous", None),
        "calculated"
    );
    assert_eq!(
        initial::default_variability(three, "parameter", "Float64"),
        "fixed"
    );
    assert_eq!(
        initial::default_variability(three, "output", "Int32"),
        "discrete"
    );
}
