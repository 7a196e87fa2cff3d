//! The states of an instance's state machine and its log categories.

use crate::calls::Interface;
use crate::ffi::*;
use model_description::LOG_CATEGORIES;

/// The FMI 2.0 states an instance can be in: those of Co-Simulation
/// (section 4.2.4) and Model Exchange (3.2.3); Step Complete is the former's
/// only, Event and Continuous-Time Mode the latter's.
///
/// ```
/// use fmu_export::calls::Interface;
/// use fmu_export::State;
///
/// assert!(State::StepComplete.belongs_to(Interface::CoSimulation, false));
/// assert!(!State::EventMode.belongs_to(Interface::CoSimulation, false));
/// // An FMI 3.0 Co-Simulation instance created with eventModeUsed = true:
/// assert!(State::EventMode.belongs_to(Interface::CoSimulation, true));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// After fmi2Instantiate, before fmi2EnterInitializationMode.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Co-Simulation between steps (FMI 2.0 4.2.4 stepComplete).
    StepComplete,
    /// After fmi2Terminate.
    Terminated,
    /// After a failure: only getters, fmi2Reset and fmi2FreeInstance remain.
    Error,
    /// Model Exchange's (and FMI 3.0 Co-Simulation's) Event Mode.
    EventMode,
    /// Model Exchange's Continuous-Time Mode.
    ContinuousTimeMode,
}

impl State {
    /// Every state, in the order of the standard's tables.
    pub const ALL: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
        State::EventMode,
        State::ContinuousTimeMode,
    ];

    /// Whether an instance of `interface` (created with `event_mode_used`)
    /// can be in this state.
    ///
    /// ```
    /// use fmu_export::{calls::Interface, State};
    /// assert!(State::ContinuousTimeMode.belongs_to(Interface::ModelExchange, false));
    /// assert!(!State::ContinuousTimeMode.belongs_to(Interface::CoSimulation, true));
    /// ```
    pub const fn belongs_to(self, interface: Interface, event_mode_used: bool) -> bool {
        match self {
            State::StepComplete => matches!(interface, Interface::CoSimulation),
            State::EventMode => matches!(interface, Interface::ModelExchange) || event_mode_used,
            State::ContinuousTimeMode => matches!(interface, Interface::ModelExchange),
            _ => true,
        }
    }
}

/// The log categories of the standard ([`LOG_CATEGORIES`]) a message can
/// go under; each has the status it is sent with (exported as
/// `fmu_export::LogCategory`).
///
/// ```
/// use fmu_export::{ffi, LogCategory};
///
/// assert_eq!(LogCategory::Events.status(), ffi::FMI2_OK);
/// assert_eq!(LogCategory::Discard.status(), ffi::FMI2_DISCARD);
/// // Its number is its row of the XML's <LogCategories>.
/// let (name, _) = fmu_export::model_description::LOG_CATEGORIES[LogCategory::Warning as usize];
/// assert_eq!(name, "logStatusWarning");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// logEvents: what happens (events, mode changes), status OK.
    Events = 0,
    /// logStatusWarning: the call returns fmi2Warning.
    Warning = 1,
    /// logStatusDiscard.
    Discard = 2,
    /// logStatusError.
    Error = 3,
    /// logAll: the call trace, status OK.
    All = 6,
}

impl Category {
    /// The status a message of this category is sent with.
    ///
    /// ```
    /// use fmu_export::{ffi, LogCategory};
    /// assert_eq!(LogCategory::Error.status(), ffi::FMI2_ERROR);
    /// ```
    pub fn status(self) -> Fmi2Status {
        match self {
            Category::Events | Category::All => FMI2_OK,
            Category::Warning => FMI2_WARNING,
            Category::Discard => FMI2_DISCARD,
            Category::Error => FMI2_ERROR,
        }
    }
}

/// The categories on after fmi2Instantiate: the status messages (warning,
/// discard, error, fatal: why a call did not simply succeed) always, and
/// logEvents when loggingOn is true. The call trace (logAll) only when a
/// master names it (or all categories) in fmi2SetDebugLogging: masters that
/// instantiate with loggingOn by default (libcosim) would otherwise print a
/// line per call, 300,000 for a 5 s run. As in the Reference-FMUs,
/// fmi2SetDebugLogging can switch every category off.
pub(crate) fn categories_at_instantiation(logging_on: bool) -> [bool; LOG_CATEGORIES.len()] {
    let mut on = [logging_on; LOG_CATEGORIES.len()];
    for (i, (name, _)) in LOG_CATEGORIES.iter().enumerate() {
        if name.starts_with("logStatus") {
            on[i] = true;
        }
        if *name == "logAll" {
            on[i] = false;
        }
    }
    on
}
