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
//! FMI 3.0 adds Event Mode to a co-simulation instance created with
//! eventModeUsed = true (`co_simulation_event_mode_mask`).
//! Every entry point is checked against this table before it does anything;
//! a call outside it is refused with fmi2Error and a message naming the state
//! and the states where it is allowed.
//!
//! ```
//! use fmu_export::calls::{Function, Interface};
//! use fmu_export::State;
//!
//! let step = Function::by_name("fmi3DoStep").unwrap();
//! assert_eq!(step, Function::DoStep); // one row for fmi2DoStep and fmi3DoStep
//! assert_eq!(step.refusal(Interface::CoSimulation, false, State::StepComplete), None);
//! assert_eq!(
//!     step.refusal(Interface::CoSimulation, false, State::Instantiated).unwrap(),
//!     "not allowed in state Instantiated (FMI 2.0 section 4.2.4 allows it in StepComplete)"
//! );
//! ```

use crate::instance::State;

/// The interface an instance was created for (fmi2Instantiate's fmuType).
///
/// ```
/// use fmu_export::calls::{Function, Interface};
///
/// let refusal = Function::DoStep.refusal(Interface::ModelExchange, false, fmu_export::State::EventMode);
/// assert!(refusal.unwrap().contains("created for Model Exchange"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the importer's solver integrates the states.
    ModelExchange,
    /// Co-Simulation: the FMU steps itself (fmi2DoStep).
    CoSimulation,
}

/// A state as a bit, so that a set of states is a mask.
///
/// ```
/// use fmu_export::calls::{bit, Function, Interface, RUNNING};
/// use fmu_export::State;
///
/// assert_ne!(RUNNING & bit(State::StepComplete), 0);
/// assert_eq!(RUNNING & bit(State::Instantiated), 0);
/// let allowed = Function::Terminate.allowed(Interface::CoSimulation);
/// assert_eq!(allowed & bit(State::StepComplete), bit(State::StepComplete));
/// ```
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

/// Declares the functions once: the enum, the list of all, the C names of
/// FMI 2.0 and FMI 3.0 ("" where a standard has no such function).
macro_rules! functions {
    ($($variant:ident => $fmi2:literal, $fmi3:literal,)*) => {
        /// Every FMI 2.0 and FMI 3.0 function that takes an instance. Where
        /// the two standards have the same function under two names
        /// (fmi2GetReal, fmi3GetFloat64) it is one variant: one row of the
        /// table, one implementation.
        ///
        /// ```
        /// use fmu_export::calls::{Function, Standard};
        ///
        /// // Each has a C name in one standard at least.
        /// assert!(Function::ALL.iter().all(|f| f.in_standard(Standard::Fmi2) || f.in_standard(Standard::Fmi3)));
        /// assert_eq!(Function::EnterEventMode.name(), "fmi2EnterEventMode");
        /// ```
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[allow(missing_docs)] // each variant is its C function, named in `name_in`
        pub enum Function {
            $($variant,)*
        }

        impl Function {
            /// Every function of the table, for tests and for the checker.
            pub const ALL: &'static [Function] = &[$(Function::$variant,)*];

            /// The C name in `standard`, "" if that standard has none.
            ///
            /// ```
            /// use fmu_export::calls::{Function, Standard};
            /// assert_eq!(Function::GetBoolean.name_in(Standard::Fmi3), "fmi3GetBoolean");
            /// assert_eq!(Function::GetRealStatus.name_in(Standard::Fmi3), ""); // FMI 2.0 only
            /// ```
            pub const fn name_in(self, standard: Standard) -> &'static str {
                match (self, standard) {
                    $((Function::$variant, Standard::Fmi2) => $fmi2,
                      (Function::$variant, Standard::Fmi3) => $fmi3,)*
                }
            }
        }
    };
}

/// The standard whose C API an instance was created through.
///
/// ```
/// use fmu_export::calls::{Function, Standard};
///
/// assert_eq!(Function::GetReal.name_in(Standard::Fmi2), "fmi2GetReal");
/// assert_eq!(Function::GetReal.name_in(Standard::Fmi3), "fmi3GetFloat64");
/// assert!(!Function::GetRealStatus.in_standard(Standard::Fmi3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0 (fmi2 functions).
    Fmi2,
    /// FMI 3.0 (fmi3 functions).
    Fmi3,
}

functions! {
    SetDebugLogging => "fmi2SetDebugLogging", "fmi3SetDebugLogging",
    // FMI 3.0 passes the experiment to fmi3EnterInitializationMode.
    SetupExperiment => "fmi2SetupExperiment", "fmi3EnterInitializationMode",
    EnterInitializationMode => "fmi2EnterInitializationMode", "fmi3EnterInitializationMode",
    ExitInitializationMode => "fmi2ExitInitializationMode", "fmi3ExitInitializationMode",
    Terminate => "fmi2Terminate", "fmi3Terminate",
    Reset => "fmi2Reset", "fmi3Reset",
    GetReal => "fmi2GetReal", "fmi3GetFloat64",
    GetInteger => "fmi2GetInteger", "fmi3GetInt32",
    GetBoolean => "fmi2GetBoolean", "fmi3GetBoolean",
    GetString => "fmi2GetString", "fmi3GetString",
    SetReal => "fmi2SetReal", "fmi3SetFloat64",
    SetInteger => "fmi2SetInteger", "fmi3SetInt32",
    SetBoolean => "fmi2SetBoolean", "fmi3SetBoolean",
    SetString => "fmi2SetString", "fmi3SetString",
    GetFmuState => "fmi2GetFMUstate", "fmi3GetFMUState",
    SetFmuState => "fmi2SetFMUstate", "fmi3SetFMUState",
    FreeFmuState => "fmi2FreeFMUstate", "fmi3FreeFMUState",
    SerializedFmuStateSize => "fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize",
    SerializeFmuState => "fmi2SerializeFMUstate", "fmi3SerializeFMUState",
    DeSerializeFmuState => "fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState",
    GetDirectionalDerivative => "fmi2GetDirectionalDerivative", "fmi3GetDirectionalDerivative",
    SetRealInputDerivatives => "fmi2SetRealInputDerivatives", "",
    GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives", "fmi3GetOutputDerivatives",
    DoStep => "fmi2DoStep", "fmi3DoStep",
    CancelStep => "fmi2CancelStep", "",
    GetStatus => "fmi2GetStatus", "",
    GetRealStatus => "fmi2GetRealStatus", "",
    GetIntegerStatus => "fmi2GetIntegerStatus", "",
    GetBooleanStatus => "fmi2GetBooleanStatus", "",
    GetStringStatus => "fmi2GetStringStatus", "",
    EnterEventMode => "fmi2EnterEventMode", "fmi3EnterEventMode",
    NewDiscreteStates => "fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates",
    EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode", "fmi3EnterContinuousTimeMode",
    CompletedIntegratorStep => "fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep",
    SetTime => "fmi2SetTime", "fmi3SetTime",
    SetContinuousStates => "fmi2SetContinuousStates", "fmi3SetContinuousStates",
    GetDerivatives => "fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives",
    GetEventIndicators => "fmi2GetEventIndicators", "fmi3GetEventIndicators",
    GetContinuousStates => "fmi2GetContinuousStates", "fmi3GetContinuousStates",
    GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates", "fmi3GetNominalsOfContinuousStates",
    // FMI 3.0 only.
    GetInt64 => "", "fmi3GetInt64",
    SetInt64 => "", "fmi3SetInt64",
    GetOtherType => "", "fmi3Get{Float32,Int8,UInt8,Int16,UInt16,UInt32,UInt64,Binary,Clock}",
    SetOtherType => "", "fmi3Set{Float32,Int8,UInt8,Int16,UInt16,UInt32,UInt64,Binary,Clock}",
    GetNumberOfVariableDependencies => "", "fmi3GetNumberOfVariableDependencies",
    GetVariableDependencies => "", "fmi3GetVariableDependencies",
    GetAdjointDerivative => "", "fmi3GetAdjointDerivative",
    EnterConfigurationMode => "", "fmi3EnterConfigurationMode",
    ExitConfigurationMode => "", "fmi3ExitConfigurationMode",
    ClockTiming => "", "fmi3{Get,Set}{Interval,Shift}{Decimal,Fraction}",
    EvaluateDiscreteStates => "", "fmi3EvaluateDiscreteStates",
    EnterStepMode => "", "fmi3EnterStepMode",
    GetNumberOfEventIndicators => "", "fmi3GetNumberOfEventIndicators",
    GetNumberOfContinuousStates => "", "fmi3GetNumberOfContinuousStates",
    ActivateModelPartition => "", "fmi3ActivateModelPartition",
}

use Function::*;

/// `allowed_with` of every function: Model Exchange, Co-Simulation, and
/// Co-Simulation with Event Mode.
const MASKS: [[u8; 3]; Function::ALL.len()] = {
    let mut masks = [[0; 3]; Function::ALL.len()];
    let mut i = 0;
    while i < Function::ALL.len() {
        let f = Function::ALL[i];
        masks[f as usize] = [
            f.allowed(Interface::ModelExchange),
            f.allowed(Interface::CoSimulation),
            f.allowed_with(Interface::CoSimulation, true),
        ];
        i += 1;
    }
    masks
};

impl Function {
    /// The states in which FMI 2.0 lets a master call the function on an
    /// instance of `interface` (3.2.3 for Model Exchange, 4.2.4 for
    /// Co-Simulation). The masks of the states the other interface never
    /// enters do no harm: a co-simulation instance is never in Event Mode.
    ///
    /// ```
    /// use fmu_export::calls::{bit, Function, Interface};
    /// use fmu_export::State;
    /// let mask = Function::DoStep.allowed(Interface::CoSimulation);
    /// assert_eq!(mask, bit(State::StepComplete));
    /// ```
    pub const fn allowed(self, interface: Interface) -> u8 {
        let me = matches!(interface, Interface::ModelExchange);
        match self {
            SetDebugLogging | Reset => ANY,
            GetNumberOfVariableDependencies | GetVariableDependencies => ANY,
            GetInt64 | GetOtherType => READABLE,
            GetAdjointDerivative => READABLE,
            // No structural parameters, no clocks, no event mode in
            // Co-Simulation, no Scheduled Execution: never callable (each
            // refusal says why, `never_callable`).
            EnterConfigurationMode | ExitConfigurationMode | ClockTiming => 0,
            EvaluateDiscreteStates | ActivateModelPartition => 0,
            GetFmuState | SetFmuState | FreeFmuState => ANY,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => ANY,
            SetupExperiment | EnterInitializationMode => INSTANTIATED,
            ExitInitializationMode => INITIALIZATION_MODE,
            // Co-Simulation: and stepFailed
            Terminate if me => EVENT_MODE | CONTINUOUS_TIME_MODE,
            Terminate => STEP_COMPLETE,
            GetReal | GetInteger | GetBoolean | GetString => READABLE,
            // Which variable may be set in which state is the variable's
            // (VarSlot::settable_in). In Continuous-Time Mode only
            // continuous Real inputs can be set (FMI 2.0 3.2.3; FMI 3.0
            // 3.2.1): fmi2SetInteger, fmi2SetBoolean and fmi2SetString
            // have no cell there, since their variables are all discrete.
            SetReal | SetOtherType => WRITABLE,
            SetInteger | SetBoolean | SetString | SetInt64 => WRITABLE & !CONTINUOUS_TIME_MODE,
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

    /// `allowed`, for an instance whose importer chose (eventModeUsed,
    /// FMI 3.0 Co-Simulation only) whether it uses Event Mode.
    ///
    /// ```
    /// use fmu_export::calls::{bit, Function, Interface};
    /// use fmu_export::State;
    /// let in_event_mode = |used| Function::NewDiscreteStates.allowed_with(Interface::CoSimulation, used) & bit(State::EventMode) != 0;
    /// assert!(in_event_mode(true) && !in_event_mode(false));
    /// ```
    pub const fn allowed_with(self, interface: Interface, event_mode_used: bool) -> u8 {
        match interface {
            Interface::CoSimulation if event_mode_used => {
                self.allowed(interface) | self.co_simulation_event_mode_mask()
            }
            _ => self.allowed(interface),
        }
    }

    /// FMI 3.0 section 4.2 with eventModeUsed = true: Step Mode leaves for
    /// Event Mode (fmi3EnterEventMode) and comes back (fmi3EnterStepMode);
    /// the discrete states are updated, and the simulation can end, there.
    /// The getters and setters already allow Event Mode (`RUNNING`).
    const fn co_simulation_event_mode_mask(self) -> u8 {
        match self {
            EnterEventMode => STEP_COMPLETE,
            NewDiscreteStates | EnterStepMode | Terminate => EVENT_MODE,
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
            GetNominalsOfContinuousStates
            | GetNumberOfEventIndicators
            | GetNumberOfContinuousStates => {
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
    ///
    /// ```
    /// use fmu_export::calls::Function;
    /// assert!(Function::SetContinuousStates.is_model_exchange());
    /// assert!(!Function::DoStep.is_model_exchange());
    /// ```
    pub const fn is_model_exchange(self) -> bool {
        self.model_exchange_mask() != 0
    }

    /// A function of the Co-Simulation interface only.
    ///
    /// ```
    /// use fmu_export::calls::Function;
    /// assert!(Function::DoStep.is_co_simulation());
    /// assert!(!Function::GetReal.is_co_simulation()); // common to both interfaces
    /// ```
    pub const fn is_co_simulation(self) -> bool {
        matches!(
            self,
            SetRealInputDerivatives
                | GetRealOutputDerivatives
                | DoStep
                | EnterStepMode
                | CancelStep
                | GetStatus
                | GetRealStatus
                | GetIntegerStatus
                | GetBooleanStatus
                | GetStringStatus
        )
    }

    /// `allowed_with` from the table built at compile time: the check every
    /// call makes is one load and one bit test.
    #[inline]
    const fn mask(self, interface: Interface, event_mode_used: bool) -> u8 {
        let column = match interface {
            Interface::ModelExchange => 0,
            Interface::CoSimulation if event_mode_used => 2,
            Interface::CoSimulation => 1,
        };
        MASKS[self as usize][column]
    }

    /// Whether the function may be called in `state` (without Event Mode in
    /// Co-Simulation, as in FMI 2.0).
    #[inline]
    ///
    /// ```
    /// use fmu_export::calls::{Function, Interface};
    /// use fmu_export::State;
    /// assert!(Function::SetReal.allowed_in(Interface::CoSimulation, State::Instantiated));
    /// assert!(!Function::SetReal.allowed_in(Interface::CoSimulation, State::Terminated));
    /// ```
    pub const fn allowed_in(self, interface: Interface, state: State) -> bool {
        self.allowed(interface) & bit(state) != 0
    }

    /// The states the table allows, for messages.
    ///
    /// ```
    /// use fmu_export::calls::{Function, Interface};
    /// use fmu_export::State;
    /// let states = Function::ExitInitializationMode.allowed_states(Interface::ModelExchange, false);
    /// assert_eq!(states, [State::InitializationMode]);
    /// ```
    pub fn allowed_states(self, interface: Interface, event_mode_used: bool) -> Vec<State> {
        State::ALL
            .into_iter()
            .filter(|&s| self.mask(interface, event_mode_used) & bit(s) != 0)
            .collect()
    }

    /// Why the call is refused in `state`, or None if it is allowed there.
    #[inline]
    ///
    /// ```
    /// use fmu_export::calls::{Function, Interface};
    /// use fmu_export::State;
    /// let why = Function::SetContinuousStates.refusal(Interface::CoSimulation, false, State::StepComplete);
    /// assert!(why.unwrap().ends_with("and this is a Model Exchange function"));
    /// ```
    pub fn refusal(
        self,
        interface: Interface,
        event_mode_used: bool,
        state: State,
    ) -> Option<String> {
        if self.mask(interface, event_mode_used) & bit(state) != 0 {
            None
        } else {
            Some(self.refusal_message(interface, event_mode_used, state))
        }
    }

    #[cold]
    fn refusal_message(self, interface: Interface, event_mode_used: bool, state: State) -> String {
        let allowed = self.allowed_states(interface, event_mode_used);
        if allowed.is_empty() {
            match (self, interface) {
                (f, _) if f.never_callable().is_some() => {
                    format!("not allowed: {}", f.never_callable().unwrap_or_default())
                }
                (f, Interface::CoSimulation) if f.co_simulation_event_mode_mask() != 0 => "not allowed: this instance was created for Co-Simulation (fmuType fmi2CoSimulation) without Event Mode: in FMI 2.0 this is a Model Exchange function, in FMI 3.0 Co-Simulation it needs an instance created with eventModeUsed = true".to_owned(),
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

    /// The function by C name, of either standard.
    ///
    /// ```
    /// use fmu_export::calls::Function;
    /// assert_eq!(Function::by_name("fmi2GetReal"), Some(Function::GetReal));
    /// assert_eq!(Function::by_name("fmi3GetFloat64"), Some(Function::GetReal));
    /// assert_eq!(Function::by_name("fmi2Nothing"), None);
    /// ```
    pub fn by_name(name: &str) -> Option<Function> {
        Self::ALL
            .iter()
            .copied()
            .find(|f| f.name_in(Standard::Fmi2) == name || f.name_in(Standard::Fmi3) == name)
    }

    /// The C name: FMI 2.0's, or FMI 3.0's for a function only FMI 3.0 has.
    /// Messages to an FMI 3.0 instance's logger say FMI 3.0's names
    /// (`fmi3_wording`).
    ///
    /// ```
    /// use fmu_export::calls::Function;
    /// assert_eq!(Function::GetReal.name(), "fmi2GetReal");
    /// assert_eq!(Function::EnterStepMode.name(), "fmi3EnterStepMode"); // FMI 3.0 only
    /// ```
    pub const fn name(self) -> &'static str {
        let name = self.name_in(Standard::Fmi2);
        if name.is_empty() {
            self.name_in(Standard::Fmi3)
        } else {
            name
        }
    }

    /// Whether `standard` has this function.
    ///
    /// ```
    /// use fmu_export::calls::{Function, Standard};
    /// assert!(Function::EnterStepMode.in_standard(Standard::Fmi3));
    /// assert!(!Function::EnterStepMode.in_standard(Standard::Fmi2));
    /// ```
    pub const fn in_standard(self, standard: Standard) -> bool {
        !self.name_in(standard).is_empty()
    }

    /// Why a function that no state allows is never callable here.
    const fn never_callable(self) -> Option<&'static str> {
        Some(match self {
            EnterConfigurationMode | ExitConfigurationMode => {
                "this FMU has no structural parameters, hence no Configuration Mode"
            }
            ClockTiming => "this FMU has no clocks",
            EvaluateDiscreteStates => "the FMU declares providesEvaluateDiscreteStates = false",
            ActivateModelPartition => "this FMU does not provide Scheduled Execution",
            CancelStep => {
                "fmi2CancelStep is for a step that returned fmi2Pending, and this FMU never returns it"
            }
            _ => return None,
        })
    }
}

/// A message of the layer, written with FMI 2.0's names, in FMI 3.0's
/// words: the function and status names, the sections of the state
/// machines, Step Mode for Step Complete. Messages are the cold path (a
/// refusal, or logging switched on).
///
/// ```
/// use fmu_export::calls::{fmi3_wording, Interface};
///
/// let fmi2 = "fmi2GetReal: not allowed after fmi2Instantiate";
/// let fmi3 = fmi3_wording(fmi2, Interface::ModelExchange);
/// assert_eq!(fmi3, "fmi3GetFloat64: not allowed after fmi3InstantiateModelExchange");
/// ```
pub fn fmi3_wording(message: &str, interface: Interface) -> String {
    let mut names: Vec<(&str, &str)> = Function::ALL
        .iter()
        .map(|f| (f.name_in(Standard::Fmi2), f.name_in(Standard::Fmi3)))
        .filter(|(two, three)| !two.is_empty() && !three.is_empty())
        .collect();
    let instantiate = match interface {
        Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        Interface::ModelExchange => "fmi3InstantiateModelExchange",
    };
    names.extend([
        ("fmi2Instantiate", instantiate),
        ("fmi2FreeInstance", "fmi3FreeInstance"),
        ("fmuType fmi2CoSimulation", "fmi3InstantiateCoSimulation"),
        ("fmuType fmi2ModelExchange", "fmi3InstantiateModelExchange"),
        ("fmi2OK", "fmi3OK"),
        ("fmi2Warning", "fmi3Warning"),
        ("fmi2Discard", "fmi3Discard"),
        ("fmi2Error", "fmi3Error"),
        ("fmi2Fatal", "fmi3Fatal"),
        (
            "FMI 2.0 section 3.2.3",
            "FMI 3.0 section 3.2 (Model Exchange)",
        ),
        (
            "FMI 2.0 section 4.2.4",
            "FMI 3.0 section 4.2 (Co-Simulation)",
        ),
        ("StepComplete", "StepMode"),
    ]);
    // Longest first: fmi2GetRealOutputDerivatives before fmi2GetReal.
    names.sort_by_key(|(two, _)| std::cmp::Reverse(two.len()));
    let mut text = message.to_owned();
    for (two, three) in names {
        if text.contains(two) {
            text = text.replace(two, three);
        }
    }
    text
}

#[cfg(test)]
mod tests;
