//! The checker's own oracle: which function a master may call in which state,
//! and which variable it may set or get there, transcribed from the text of
//! the standards (FMI 2.0.4 sections 3.2.3 and 4.2.4; FMI 3.0.2 sections
//! 2.3, 3.2, 4.2 and 5.2), each cell with the clause it comes from.
//!
//! The checker judges an FMU by these tables, never by the export layer's own
//! table (`fmu_export::calls`): a wrong cell there would otherwise agree with
//! itself. The test in `tests.rs` compares the two cell by cell and lists
//! every difference with its reason.

pub mod fmi2;
pub mod fmi3;
pub mod initial;
#[cfg(test)]
mod tests;

/// A state of an FMU instance, in either standard. FMI 2.0's
/// `stepComplete` and FMI 3.0's Step Mode are one state; FMI 3.0 has no
/// Error state (an fmi3Error leads to Terminated, 2.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// After fmi2Instantiate / fmi3Instantiate*.
    Instantiated,
    /// FMI 3.0 Configuration Mode (structural parameters).
    ConfigurationMode,
    /// Initialization Mode.
    InitializationMode,
    /// Event Mode.
    EventMode,
    /// Model Exchange's Continuous-Time Mode.
    ContinuousTimeMode,
    /// Co-Simulation between steps (FMI 2.0 stepComplete, FMI 3.0 Step Mode).
    StepComplete,
    /// FMI 2.0 Co-Simulation: an asynchronous fmi2DoStep still running.
    StepInProgress,
    /// FMI 2.0 Co-Simulation: fmi2DoStep failed (fmi2Discard).
    StepFailed,
    /// FMI 2.0 Co-Simulation: fmi2CancelStep was called.
    StepCanceled,
    /// FMI 3.0 Scheduled Execution: Clock Activation Mode.
    ClockActivationMode,
    /// FMI 3.0 Reconfiguration Mode.
    ReconfigurationMode,
    /// After fmi2Terminate / fmi3Terminate.
    Terminated,
    /// FMI 2.0 only: after fmi2Error.
    Error,
}

/// The interface an instance was created for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interface {
    /// Model Exchange.
    ModelExchange,
    /// `event_mode_used`: FMI 3.0 fmi3InstantiateCoSimulation's eventModeUsed
    /// (always false in FMI 2.0).
    CoSimulation {
        /// Whether Event Mode is used.
        event_mode_used: bool,
    },
    /// FMI 3.0 only.
    ScheduledExecution,
}

/// What a cell of a table says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The call is allowed in the state.
    Allowed,
    /// Allowed only if the condition holds (for the variable, or the FMU).
    If(Condition),
    /// The call is not allowed: the environment must not make it (FMI 2.0
    /// 2.1, FMI 3.0 2.3: the behaviour of the FMU is then undefined).
    Forbidden,
    /// The standard's text does not settle it: a refusal or an acceptance is
    /// at most a warning.
    Open(&'static str),
}

/// The condition of a numbered cell (FMI 2.0's footnotes 1 to 8) or of an
/// FMI 3.0 state's "Allowed Function Calls" entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// variability != constant and initial = exact or approx (FMI 2.0 note
    /// 1; FMI 3.0 2.3.2).
    NotConstantExactOrApprox,
    /// FMI 2.0 note 2: causality = output or listed in InitialUnknowns.
    OutputOrInitialUnknown,
    /// FMI 2.0 note 3: variability != constant and initial = exact, or
    /// causality = input (FMI 3.0 2.3.3 without the inputs, which have
    /// initial = exact there).
    NotConstantExactOrInput,
    /// FMI 2.0 notes 4 and 6, FMI 3.0 4.2.1 and 5.2.1: causality = input, or
    /// a tunable parameter.
    InputOrTunableParameter,
    /// FMI 3.0 2.3.5: an input, a tunable parameter, or a continuous-time
    /// state.
    InputTunableOrState,
    /// FMI 2.0 note 5, FMI 3.0 3.2.1: a continuous input or a
    /// continuous-time state.
    ContinuousInputOrState,
    /// FMI 3.0 2.3.6: a structural parameter, fixed or tunable.
    StructuralParameter,
    /// FMI 3.0 2.3.7: a tunable structural parameter.
    TunableStructuralParameter,
    /// FMI 2.0 notes 7 and 8: allowed, the values usable for debugging only.
    DebugValuesOnly,
    /// FMI 2.0 note 8 of 3.2.3: fmi2SetTime in Event Mode, only for a pure
    /// discrete-time FMU (no continuous states).
    PureDiscreteTime,
    /// FMI 3.0: the FMU declares structural parameters (tunable ones after
    /// initialization).
    HasStructuralParameters,
    /// FMI 3.0 2.3.5: providesEvaluateDiscreteStates = true.
    ProvidesEvaluateDiscreteStates,
}

impl Condition {
    /// Whether the condition is about the variable set or got (and not
    /// about the FMU as a whole).
    pub fn is_about_the_variable(self) -> bool {
        !matches!(
            self,
            Condition::DebugValuesOnly
                | Condition::PureDiscreteTime
                | Condition::HasStructuralParameters
                | Condition::ProvidesEvaluateDiscreteStates
        )
    }
}

/// One cell: the verdict and the clause of the standard it comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// Whether the call is allowed.
    pub verdict: Verdict,
    /// The clause of the standard the verdict comes from.
    pub clause: String,
}

impl Cell {
    /// Whether a master may make the call at all (under a condition, or with
    /// values for debugging only).
    pub fn may_call(&self) -> bool {
        matches!(self.verdict, Verdict::Allowed | Verdict::If(_))
    }
}

/// What the rules of setting and getting need to know of a variable, as its
/// model description declares it (`initial` resolved to its default when
/// absent, `initial::resolve`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Variable {
    /// As declared: parameter, input, output, local, ...
    pub causality: String,
    /// As declared: constant, fixed, tunable, discrete or continuous.
    pub variability: String,
    /// "exact", "approx", "calculated" or "" (none: inputs in FMI 2.0,
    /// independent variables).
    pub initial: String,
    /// A continuous-time state (referenced by a `derivative` attribute).
    pub is_state: bool,
    /// Listed in ModelStructure/InitialUnknowns.
    pub is_initial_unknown: bool,
}

impl Variable {
    /// Whether `condition` holds for this variable (a condition about the FMU
    /// as a whole holds here: the caller judges it).
    pub fn satisfies(&self, condition: Condition) -> bool {
        let (c, v, i) = (
            self.causality.as_str(),
            self.variability.as_str(),
            self.initial.as_str(),
        );
        let tunable_parameter = c == "parameter" && v == "tunable";
        match condition {
            Condition::NotConstantExactOrApprox => {
                v != "constant" && matches!(i, "exact" | "approx")
            }
            Condition::OutputOrInitialUnknown => c == "output" || self.is_initial_unknown,
            Condition::NotConstantExactOrInput => (v != "constant" && i == "exact") || c == "input",
            Condition::InputOrTunableParameter => c == "input" || tunable_parameter,
            Condition::InputTunableOrState => c == "input" || tunable_parameter || self.is_state,
            Condition::ContinuousInputOrState => {
                (c == "input" && v == "continuous") || self.is_state
            }
            Condition::StructuralParameter => {
                c == "structuralParameter" && matches!(v, "fixed" | "tunable")
            }
            Condition::TunableStructuralParameter => c == "structuralParameter" && v == "tunable",
            Condition::DebugValuesOnly
            | Condition::PureDiscreteTime
            | Condition::HasStructuralParameters
            | Condition::ProvidesEvaluateDiscreteStates => true,
        }
    }
}

/// The verdict on setting (or getting) `variable` where the function's cell
/// is `cell`: a condition about the variable is decided here.
pub fn for_variable(cell: Cell, variable: &Variable) -> Cell {
    match cell.verdict {
        Verdict::If(c) if c.is_about_the_variable() && !variable.satisfies(c) => Cell {
            verdict: Verdict::Forbidden,
            clause: cell.clause,
        },
        _ => cell,
    }
}

/// Which standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Standard {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// The cell of the C function `function` (its FMI 2.0 or FMI 3.0 name) in
/// `state` of an instance of `interface`; None if `standard` has no such
/// function or interface, or the state is not one of the interface's.
pub fn cell(
    standard: Standard,
    interface: Interface,
    function: &str,
    state: State,
) -> Option<Cell> {
    match standard {
        Standard::Fmi2 => fmi2::cell(interface, function, state),
        Standard::Fmi3 => fmi3::cell(interface, function, state),
    }
}

/// The verdict on setting `variable` with fmiXSet{Type} in `state`.
pub fn may_set(
    standard: Standard,
    interface: Interface,
    state: State,
    variable: &Variable,
) -> Option<Cell> {
    let function = match standard {
        Standard::Fmi2 => "fmi2SetReal",
        Standard::Fmi3 => "fmi3SetFloat64",
    };
    cell(standard, interface, function, state).map(|c| for_variable(c, variable))
}

/// The verdict on getting `variable` with fmiXGet{Type} in `state`.
pub fn may_get(
    standard: Standard,
    interface: Interface,
    state: State,
    variable: &Variable,
) -> Option<Cell> {
    let function = match standard {
        Standard::Fmi2 => "fmi2GetReal",
        Standard::Fmi3 => "fmi3GetFloat64",
    };
    cell(standard, interface, function, state).map(|c| for_variable(c, variable))
}
