use super::*;

/// Cells of the FMI 2.0.4 table of section 4.2.4 that earlier versions of
/// this layer got wrong, and the common ones.
#[test]
fn table_cells_of_the_standard() {
    use Interface::CoSimulation as Cs;
    use State::*;
    assert!(SetRealInputDerivatives.allowed_in(Cs, Instantiated));
    assert!(GetDirectionalDerivative.allowed_in(Cs, Terminated));
    assert!(GetDirectionalDerivative.allowed_in(Cs, Error));
    assert!(!GetDirectionalDerivative.allowed_in(Cs, Instantiated));
    assert!(GetFmuState.allowed_in(Cs, Error));
    assert!(!GetRealOutputDerivatives.allowed_in(Cs, InitializationMode));
    assert!(GetRealOutputDerivatives.allowed_in(Cs, Error));
    assert!(GetReal.allowed_in(Cs, Error) && !GetReal.allowed_in(Cs, Instantiated));
    assert!(SetReal.allowed_in(Cs, Instantiated) && !SetReal.allowed_in(Cs, Terminated));
    assert!(DoStep.allowed_in(Cs, StepComplete) && !DoStep.allowed_in(Cs, InitializationMode));
    assert!(!Terminate.allowed_in(Cs, Instantiated) && Terminate.allowed_in(Cs, StepComplete));
    assert!(!GetStatus.allowed_in(Cs, InitializationMode));
    for s in State::ALL {
        assert!(Reset.allowed_in(Cs, s) && SetDebugLogging.allowed_in(Cs, s));
        assert!(!CancelStep.allowed_in(Cs, s) && !GetDerivatives.allowed_in(Cs, s));
    }
    let why = DoStep.refusal(Cs, false, Terminated).unwrap();
    assert!(
        why.contains("Terminated") && why.contains("StepComplete"),
        "{why}"
    );
    assert_eq!(Function::by_name("fmi2GetFMUstate"), Some(GetFmuState));
    assert_eq!(Function::by_name("fmi3GetFMUState"), Some(GetFmuState));
    assert_eq!(Function::by_name("fmi3GetFloat64"), Some(GetReal));
}

/// FMI 3.0 names in messages to an FMI 3.0 instance; functions only one
/// standard has are named in it.
#[test]
fn fmi3_messages_use_fmi3_names() {
    let why = DoStep
        .refusal(Interface::CoSimulation, false, State::Terminated)
        .unwrap();
    let three = fmi3_wording(&format!("fmi2DoStep: {why}"), Interface::CoSimulation);
    assert!(three.starts_with("fmi3DoStep: "), "{three}");
    assert!(
        three.contains("FMI 3.0 section 4.2") && three.contains("StepMode"),
        "{three}"
    );
    assert_eq!(
        fmi3_wording(
            "fmi2GetRealOutputDerivatives, fmi2GetReal",
            Interface::CoSimulation
        ),
        "fmi3GetOutputDerivatives, fmi3GetFloat64"
    );
    assert!(!SetRealInputDerivatives.in_standard(Standard::Fmi3));
    assert!(!GetInt64.in_standard(Standard::Fmi2) && GetInt64.in_standard(Standard::Fmi3));
    let why = EnterStepMode
        .refusal(Interface::CoSimulation, false, State::StepComplete)
        .unwrap();
    assert!(why.contains("eventModeUsed = true"), "{why}");
    let why = EnterConfigurationMode
        .refusal(Interface::CoSimulation, false, State::Instantiated)
        .unwrap();
    assert!(why.contains("structural parameters"), "{why}");
    assert!(GetNumberOfContinuousStates.allowed_in(Interface::ModelExchange, State::Instantiated));
    assert!(!GetNumberOfContinuousStates.allowed_in(Interface::CoSimulation, State::StepComplete));
}

/// FMI 3.0 section 4.2, Co-Simulation with eventModeUsed = true: Event
/// Mode between Initialization Mode and Step Mode, and between steps.
#[test]
fn co_simulation_event_mode_cells_of_fmi3() {
    use Interface::CoSimulation as Cs;
    use State::*;
    let allowed = |f: Function, s: State| f.refusal(Cs, true, s).is_none();
    assert!(allowed(EnterStepMode, EventMode) && !allowed(EnterStepMode, StepComplete));
    assert!(allowed(EnterEventMode, StepComplete) && !allowed(EnterEventMode, EventMode));
    assert!(allowed(NewDiscreteStates, EventMode) && !allowed(NewDiscreteStates, StepComplete));
    assert!(allowed(Terminate, EventMode) && allowed(Terminate, StepComplete));
    assert!(!allowed(DoStep, EventMode) && allowed(DoStep, StepComplete));
    assert!(allowed(GetReal, EventMode) && allowed(SetReal, EventMode));
    // The Model Exchange functions stay refused.
    assert!(!allowed(EnterContinuousTimeMode, EventMode) && !allowed(SetTime, EventMode));
    // Without Event Mode, as in FMI 2.0.
    for s in State::ALL {
        for f in [EnterStepMode, EnterEventMode, NewDiscreteStates] {
            assert!(f.refusal(Cs, false, s).is_some());
        }
        assert_eq!(Terminate.refusal(Cs, false, s).is_none(), s == StepComplete);
    }
}

/// Cells of the Model Exchange table of FMI 2.0 section 3.2.3.
#[test]
fn model_exchange_cells_of_the_standard() {
    use Interface::ModelExchange as Me;
    use State::*;
    assert!(EnterEventMode.allowed_in(Me, EventMode));
    assert!(EnterEventMode.allowed_in(Me, ContinuousTimeMode));
    assert!(!EnterEventMode.allowed_in(Me, InitializationMode));
    assert!(NewDiscreteStates.allowed_in(Me, EventMode));
    assert!(!NewDiscreteStates.allowed_in(Me, ContinuousTimeMode));
    assert!(EnterContinuousTimeMode.allowed_in(Me, EventMode));
    assert!(CompletedIntegratorStep.allowed_in(Me, ContinuousTimeMode));
    assert!(!CompletedIntegratorStep.allowed_in(Me, EventMode));
    assert!(SetContinuousStates.allowed_in(Me, ContinuousTimeMode));
    assert!(!SetContinuousStates.allowed_in(Me, EventMode));
    assert!(SetTime.allowed_in(Me, EventMode) && !SetTime.allowed_in(Me, Instantiated));
    assert!(GetNominalsOfContinuousStates.allowed_in(Me, Instantiated));
    assert!(GetDerivatives.allowed_in(Me, Error) && !GetDerivatives.allowed_in(Me, Instantiated));
    assert!(Terminate.allowed_in(Me, EventMode) && Terminate.allowed_in(Me, ContinuousTimeMode));
    assert!(SetReal.allowed_in(Me, ContinuousTimeMode));
    for s in State::ALL {
        assert!(!DoStep.allowed_in(Me, s) && !GetRealStatus.allowed_in(Me, s));
        assert!(!GetRealOutputDerivatives.allowed_in(Me, s));
        assert!(Reset.allowed_in(Me, s) && GetFmuState.allowed_in(Me, s));
    }
    for f in Function::ALL {
        assert!(
            !(f.is_model_exchange() && f.is_co_simulation()),
            "{f:?} is in both"
        );
    }
    let why = DoStep.refusal(Me, false, EventMode).unwrap();
    assert!(why.contains("Model Exchange"), "{why}");
    let why = SetContinuousStates.refusal(Me, false, EventMode).unwrap();
    assert!(
        why.contains("3.2.3") && why.contains("ContinuousTimeMode"),
        "{why}"
    );
}
