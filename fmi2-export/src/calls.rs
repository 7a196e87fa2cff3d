//! The FMI 2.0 calling sequences as one table: for each function and
//! interface, the states in which a master may call it (the tables of
//! sections 3.2.3, Model Exchange, and 4.2.4, Co-Simulation, which the
//! Reference-FMUs write as masks).
//!
//! A co-simulation instance knows five of the standard's states:
//! `stepInProgress`, `stepFailed` and `stepCanceled` never occur, because
//! fmi2DoStep never returns fmi2Pending or fmi2Discard (a failed step is an
//! error). A model-exchange instance has Event Mode and Continuous-Time Mode
//! instead of Step Complete.
//! Every entry point is checked against this table before it does anything;
//! a call outside it is refused with fmi2Error and a message naming the state
//! and the states where it is allowed.

use crate::instance::State;

/// The interface an instance was created for (fmi2Instantiate's fmuType).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

/// A state as a bit, so that a set of states is a mask.
pub const fn bit(state: State) -> u8 {
    match state {
        State::Instantiated => 1,
        State::InitializationMode => 2,
        State::StepComplete => 4,
        State::Terminated => 8,
        State::Error => 16,
        State::EventMode => 32,
        State::ContinuousTimeMode => 64,
    }
}

const INSTANTIATED: u8 = bit(State::Instantiated);
const INITIALIZATION_MODE: u8 = bit(State::InitializationMode);
const STEP_COMPLETE: u8 = bit(State::StepComplete);
const TERMINATED: u8 = bit(State::Terminated);
const ERROR: u8 = bit(State::Error);
const EVENT_MODE: u8 = bit(State::EventMode);
const CONTINUOUS_TIME_MODE: u8 = bit(State::ContinuousTimeMode);
/// Every state of an instance (fmi2FreeInstance, fmi2Reset, FMU states).
const ANY: u8 = INSTANTIATED
    | INITIALIZATION_MODE
    | STEP_COMPLETE
    | TERMINATED
    | ERROR
    | EVENT_MODE
    | CONTINUOUS_TIME_MODE;
/// Between the steps of either interface: Step Complete, or Event and
/// Continuous-Time Mode.
pub const RUNNING: u8 = STEP_COMPLETE | EVENT_MODE | CONTINUOUS_TIME_MODE;
/// Where variables can be read: the equations are active or were.
const READABLE: u8 = INITIALIZATION_MODE | RUNNING | TERMINATED | ERROR;
/// Where inputs and parameters can be written.
const WRITABLE: u8 = INSTANTIATED | INITIALIZATION_MODE | RUNNING;

/// Declares the functions once: the enum, the list of all, the C names.
macro_rules! functions {
    ($($variant:ident => $name:literal,)*) => {
        /// Every FMI 2.0 function that takes an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($variant,)*
        }

        impl Function {
            /// Every function of the table, for tests and for the checker.
            pub const ALL: &'static [Function] = &[$(Function::$variant,)*];

            /// The C name.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Function::$variant => $name,)*
                }
            }
        }
    };
}

functions! {
    SetDebugLogging => "fmi2SetDebugLogging",
    SetupExperiment => "fmi2SetupExperiment",
    EnterInitializationMode => "fmi2EnterInitializationMode",
    ExitInitializationMode => "fmi2ExitInitializationMode",
    Terminate => "fmi2Terminate",
    Reset => "fmi2Reset",
    GetReal => "fmi2GetReal",
    GetInteger => "fmi2GetInteger",
    GetBoolean => "fmi2GetBoolean",
    GetString => "fmi2GetString",
    SetReal => "fmi2SetReal",
    SetInteger => "fmi2SetInteger",
    SetBoolean => "fmi2SetBoolean",
    SetString => "fmi2SetString",
    GetFmuState => "fmi2GetFMUstate",
    SetFmuState => "fmi2SetFMUstate",
    FreeFmuState => "fmi2FreeFMUstate",
    SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
    SerializeFmuState => "fmi2SerializeFMUstate",
    DeSerializeFmuState => "fmi2DeSerializeFMUstate",
    GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
    SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
    GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
    DoStep => "fmi2DoStep",
    CancelStep => "fmi2CancelStep",
    GetStatus => "fmi2GetStatus",
    GetRealStatus => "fmi2GetRealStatus",
    GetIntegerStatus => "fmi2GetIntegerStatus",
    GetBooleanStatus => "fmi2GetBooleanStatus",
    GetStringStatus => "fmi2GetStringStatus",
    EnterEventMode => "fmi2EnterEventMode",
    NewDiscreteStates => "fmi2NewDiscreteStates",
    EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
    CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
    SetTime => "fmi2SetTime",
    SetContinuousStates => "fmi2SetContinuousStates",
    GetDerivatives => "fmi2GetDerivatives",
    GetEventIndicators => "fmi2GetEventIndicators",
    GetContinuousStates => "fmi2GetContinuousStates",
    GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
}

use Function::*;

impl Function {
    /// The states in which FMI 2.0 lets a master call the function on an
    /// instance of `interface` (3.2.3 for Model Exchange, 4.2.4 for
    /// Co-Simulation). The masks of the states the other interface never
    /// enters do no harm: a co-simulation instance is never in Event Mode.
    pub const fn allowed(self, interface: Interface) -> u8 {
        let me = matches!(interface, Interface::ModelExchange);
        match self {
            SetDebugLogging | Reset => ANY,
            GetFmuState | SetFmuState | FreeFmuState => ANY,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => ANY,
            SetupExperiment | EnterInitializationMode => INSTANTIATED,
            ExitInitializationMode => INITIALIZATION_MODE,
            // Co-Simulation: and stepFailed
            Terminate if me => EVENT_MODE | CONTINUOUS_TIME_MODE,
            Terminate => STEP_COMPLETE,
            GetReal | GetInteger | GetBoolean | GetString => READABLE,
            // Which variable may be set in which state is the variable's
            // (VarSlot::settable_in).
            SetReal | SetInteger | SetBoolean | SetString => WRITABLE,
            GetDirectionalDerivative => READABLE,
            _ if me => self.model_exchange_mask(),
            SetRealInputDerivatives => WRITABLE,
            // and stepFailed, stepCanceled
            GetRealOutputDerivatives => STEP_COMPLETE | TERMINATED | ERROR,
            DoStep => STEP_COMPLETE,
            // only in stepInProgress, which never occurs
            CancelStep => 0,
            // and stepInProgress, stepFailed
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                STEP_COMPLETE | TERMINATED
            }
            // Model Exchange only
            _ => 0,
        }
    }

    /// The Model Exchange functions' column of 3.2.3 (0 for the
    /// co-simulation-only ones). The getters of states, derivatives and
    /// event indicators are also answered in Initialization Mode, where
    /// they are initial unknowns (fmi2GetReal reads them there too).
    const fn model_exchange_mask(self) -> u8 {
        match self {
            EnterEventMode => EVENT_MODE | CONTINUOUS_TIME_MODE,
            NewDiscreteStates | EnterContinuousTimeMode => EVENT_MODE,
            CompletedIntegratorStep | SetContinuousStates => CONTINUOUS_TIME_MODE,
            SetTime => EVENT_MODE | CONTINUOUS_TIME_MODE,
            GetDerivatives | GetEventIndicators | GetContinuousStates => {
                INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR
            }
            GetNominalsOfContinuousStates => {
                INSTANTIATED
                    | INITIALIZATION_MODE
                    | EVENT_MODE
                    | CONTINUOUS_TIME_MODE
                    | TERMINATED
                    | ERROR
            }
            _ => 0,
        }
    }

    /// A Model Exchange function (not callable on a co-simulation instance).
    pub const fn is_model_exchange(self) -> bool {
        self.model_exchange_mask() != 0
    }

    /// A function of the Co-Simulation interface only.
    pub const fn is_co_simulation(self) -> bool {
        matches!(
            self,
            SetRealInputDerivatives
                | GetRealOutputDerivatives
                | DoStep
                | CancelStep
                | GetStatus
                | GetRealStatus
                | GetIntegerStatus
                | GetBooleanStatus
                | GetStringStatus
        )
    }

    #[inline]
    pub const fn allowed_in(self, interface: Interface, state: State) -> bool {
        self.allowed(interface) & bit(state) != 0
    }

    /// The states of `allowed`, for messages.
    pub fn allowed_states(self, interface: Interface) -> Vec<State> {
        State::ALL
            .into_iter()
            .filter(|&s| self.allowed_in(interface, s))
            .collect()
    }

    /// Why the call is refused in `state`, or None if it is allowed there.
    #[inline]
    pub fn refusal(self, interface: Interface, state: State) -> Option<String> {
        if self.allowed_in(interface, state) {
            None
        } else {
            Some(self.refusal_message(interface, state))
        }
    }

    #[cold]
    fn refusal_message(self, interface: Interface, state: State) -> String {
        let allowed = self.allowed_states(interface);
        if allowed.is_empty() {
            match (self, interface) {
                (CancelStep, Interface::CoSimulation) => "not allowed: fmi2CancelStep is for a step that returned fmi2Pending, and this FMU never returns it".to_owned(),
                (_, Interface::CoSimulation) => "not allowed: this instance was created for Co-Simulation (fmuType fmi2CoSimulation), and this is a Model Exchange function".to_owned(),
                (_, Interface::ModelExchange) => "not allowed: this instance was created for Model Exchange (fmuType fmi2ModelExchange), and this is a Co-Simulation function".to_owned(),
            }
        } else {
            format!(
                "not allowed in state {state:?} (FMI 2.0 section {} allows it in {})",
                match interface {
                    Interface::ModelExchange => "3.2.3",
                    Interface::CoSimulation => "4.2.4",
                },
                allowed
                    .iter()
                    .map(|s| format!("{s:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    }

    /// The function by C name.
    pub fn by_name(name: &str) -> Option<Function> {
        Self::ALL.iter().copied().find(|f| f.name() == name)
    }
}

#[cfg(test)]
mod tests {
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
        let why = DoStep.refusal(Cs, Terminated).unwrap();
        assert!(
            why.contains("Terminated") && why.contains("StepComplete"),
            "{why}"
        );
        assert_eq!(Function::by_name("fmi2GetFMUstate"), Some(GetFmuState));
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
        assert!(
            GetDerivatives.allowed_in(Me, Error) && !GetDerivatives.allowed_in(Me, Instantiated)
        );
        assert!(
            Terminate.allowed_in(Me, EventMode) && Terminate.allowed_in(Me, ContinuousTimeMode)
        );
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
        let why = DoStep.refusal(Me, EventMode).unwrap();
        assert!(why.contains("Model Exchange"), "{why}");
        let why = SetContinuousStates.refusal(Me, EventMode).unwrap();
        assert!(
            why.contains("3.2.3") && why.contains("ContinuousTimeMode"),
            "{why}"
        );
    }
}
