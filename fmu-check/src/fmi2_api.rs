//! The FMI 2.0 C API (Co-Simulation and the common functions; Model Exchange
//! in `Fmi2ModelExchangeApi`) of a loaded binary, resolved once: the one
//! table of function pointers the importer, the fuzzer and the checker call
//! through. Every function of the common and co-simulation API must be
//! exported (FMI 2.0 2.1); `load` refuses a binary that lacks one,
//! `load_lenient` stands in a stub for it (the checker reports the missing
//! ones and skips what needs them).

use anyhow::Result;
use libloading::Library;
use std::ffi::{c_char, c_int};

pub use fmu_ffi::Fmi2CallbackFunctions as CallbackFunctions;
/// fmi2Component: an instance.
pub type Component = fmu_ffi::Fmi2Component;
/// fmi2FMUstate: a saved state of an instance.
pub type FmuState = fmu_ffi::Fmi2FmuState;
/// fmi2Status.
pub type Status = fmu_ffi::Fmi2Status;
/// fmi2ValueReference.
pub type ValueReference = fmu_ffi::Fmi2ValueReference;

/// fmi2Status values (fmu-ffi), by short name.
pub mod status {
    use super::Status;
    /// fmi2OK.
    pub const OK: Status = fmu_ffi::FMI2_OK;
    /// fmi2Warning.
    pub const WARNING: Status = fmu_ffi::FMI2_WARNING;
    /// fmi2Discard.
    pub const DISCARD: Status = fmu_ffi::FMI2_DISCARD;
    /// fmi2Error.
    pub const ERROR: Status = fmu_ffi::FMI2_ERROR;
    /// fmi2Fatal.
    pub const FATAL: Status = fmu_ffi::FMI2_FATAL;
    /// fmi2Pending.
    pub const PENDING: Status = fmu_ffi::FMI2_PENDING;
    pub use fmu_ffi::status_name as name;
}

/// fmi2Type: the co-simulation interface.
pub const CO_SIMULATION: c_int = fmu_ffi::FMI2_CO_SIMULATION;
/// fmi2Type: the model-exchange interface.
pub const MODEL_EXCHANGE: c_int = fmu_ffi::FMI2_MODEL_EXCHANGE;

pub use fmu_ffi::Fmi2EventInfo as EventInfo;

/// fmi2StatusKind values (fmu-ffi), by short name.
pub mod status_kind {
    use std::ffi::c_int;
    /// fmi2DoStepStatus.
    pub const DO_STEP_STATUS: c_int = fmu_ffi::FMI2_DO_STEP_STATUS;
    /// fmi2PendingStatus.
    pub const PENDING_STATUS: c_int = fmu_ffi::FMI2_PENDING_STATUS;
    /// fmi2LastSuccessfulTime.
    pub const LAST_SUCCESSFUL_TIME: c_int = fmu_ffi::FMI2_LAST_SUCCESSFUL_TIME;
    /// fmi2Terminated.
    pub const TERMINATED: c_int = fmu_ffi::FMI2_TERMINATED;
}

macro_rules! api {
    ($(#[$doc:meta])* $api:ident { $($field:ident : $symbol:literal => fn($($arg:ty),*) $(-> $ret:ty)?;)* }) => {
        $(#[$doc])*
        #[allow(clippy::type_complexity)]
        pub struct $api { $(#[doc = concat!("`", $symbol, "`.")] pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }
        impl $api {
            /// # Safety
            /// `lib` must be an FMI 2.0 binary: its symbols have the standard's types.
            pub unsafe fn load(lib: &Library) -> Result<Self> {
                let (api, missing) = unsafe { Self::load_lenient(lib) };
                match missing.first() {
                    Some(first) => Err(anyhow::anyhow!("symbol {first} missing")),
                    None => Ok(api),
                }
            }

            /// The functions, and the names of those the binary does not
            /// export: each of these is a stub that ends the process
            /// ([`crate::fmi2_api::missing_function`]), so what does not need them still runs.
            ///
            /// # Safety
            /// As [`Self::load`].
            pub unsafe fn load_lenient(lib: &Library) -> (Self, Vec<&'static str>) {
                let mut missing = Vec::new();
                let api = Self { $($field: {
                    unsafe extern "C" fn stub($(_: $arg),*) $(-> $ret)? {
                        $crate::fmi2_api::missing_function($symbol)
                    }
                    match unsafe { lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($symbol.as_bytes()) } {
                        Ok(f) => *f,
                        Err(_) => {
                            missing.push($symbol);
                            stub
                        }
                    }
                },)* };
                (api, missing)
            }
        }
    };
}

/// The exit status of a probe's child that called a function the binary
/// does not export: the probe needs it, and is skipped.
pub const EXIT_MISSING_FUNCTION: i32 = 4;

/// What the stub of a function the binary lacks does: says which on
/// stderr (`missing NAME`) and ends the process, since there is no answer
/// to give in the FMU's place.
pub fn missing_function(name: &str) -> ! {
    eprintln!("missing {name}");
    std::process::exit(EXIT_MISSING_FUNCTION)
}

api! {
    /// Every FMI 2.0 common and co-simulation function of one binary.
    Fmi2Api {
    get_types_platform: "fmi2GetTypesPlatform" => fn() -> *const c_char;
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    instantiate: "fmi2Instantiate" => fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
    free_instance: "fmi2FreeInstance" => fn(Component);
    set_debug_logging: "fmi2SetDebugLogging" => fn(Component, c_int, usize, *const *const c_char) -> Status;
    setup_experiment: "fmi2SetupExperiment" => fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(Component) -> Status;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(Component) -> Status;
    terminate: "fmi2Terminate" => fn(Component) -> Status;
    reset: "fmi2Reset" => fn(Component) -> Status;
    get_real: "fmi2GetReal" => fn(Component, *const ValueReference, usize, *mut f64) -> Status;
    get_integer: "fmi2GetInteger" => fn(Component, *const ValueReference, usize, *mut c_int) -> Status;
    get_boolean: "fmi2GetBoolean" => fn(Component, *const ValueReference, usize, *mut c_int) -> Status;
    get_string: "fmi2GetString" => fn(Component, *const ValueReference, usize, *mut *const c_char) -> Status;
    set_real: "fmi2SetReal" => fn(Component, *const ValueReference, usize, *const f64) -> Status;
    set_integer: "fmi2SetInteger" => fn(Component, *const ValueReference, usize, *const c_int) -> Status;
    set_boolean: "fmi2SetBoolean" => fn(Component, *const ValueReference, usize, *const c_int) -> Status;
    set_string: "fmi2SetString" => fn(Component, *const ValueReference, usize, *const *const c_char) -> Status;
    get_fmu_state: "fmi2GetFMUstate" => fn(Component, *mut FmuState) -> Status;
    set_fmu_state: "fmi2SetFMUstate" => fn(Component, FmuState) -> Status;
    free_fmu_state: "fmi2FreeFMUstate" => fn(Component, *mut FmuState) -> Status;
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fn(Component, FmuState, *mut usize) -> Status;
    serialize_fmu_state: "fmi2SerializeFMUstate" => fn(Component, FmuState, *mut c_char, usize) -> Status;
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fn(Component, *const c_char, usize, *mut FmuState) -> Status;
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fn(Component, *const ValueReference, usize, *const ValueReference, usize, *const f64, *mut f64) -> Status;
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fn(Component, *const ValueReference, usize, *const c_int, *const f64) -> Status;
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fn(Component, *const ValueReference, usize, *const c_int, *mut f64) -> Status;
    do_step: "fmi2DoStep" => fn(Component, f64, f64, c_int) -> Status;
    cancel_step: "fmi2CancelStep" => fn(Component) -> Status;
    get_status: "fmi2GetStatus" => fn(Component, c_int, *mut Status) -> Status;
    get_real_status: "fmi2GetRealStatus" => fn(Component, c_int, *mut f64) -> Status;
    get_integer_status: "fmi2GetIntegerStatus" => fn(Component, c_int, *mut c_int) -> Status;
    get_boolean_status: "fmi2GetBooleanStatus" => fn(Component, c_int, *mut c_int) -> Status;
    get_string_status: "fmi2GetStringStatus" => fn(Component, c_int, *mut *const c_char) -> Status;
}
}

api! {
    /// The FMI 2.0 model-exchange functions of a binary that declares
    /// `<ModelExchange>` (FMI 2.0 3.2: required only then).
    Fmi2ModelExchangeApi {
    enter_event_mode: "fmi2EnterEventMode" => fn(Component) -> Status;
    new_discrete_states: "fmi2NewDiscreteStates" => fn(Component, *mut EventInfo) -> Status;
    enter_continuous_time_mode: "fmi2EnterContinuousTimeMode" => fn(Component) -> Status;
    completed_integrator_step: "fmi2CompletedIntegratorStep" => fn(Component, c_int, *mut c_int, *mut c_int) -> Status;
    set_time: "fmi2SetTime" => fn(Component, f64) -> Status;
    set_continuous_states: "fmi2SetContinuousStates" => fn(Component, *const f64, usize) -> Status;
    get_derivatives: "fmi2GetDerivatives" => fn(Component, *mut f64, usize) -> Status;
    get_event_indicators: "fmi2GetEventIndicators" => fn(Component, *mut f64, usize) -> Status;
    get_continuous_states: "fmi2GetContinuousStates" => fn(Component, *mut f64, usize) -> Status;
    get_nominals_of_continuous_states: "fmi2GetNominalsOfContinuousStates" => fn(Component, *mut f64, usize) -> Status;
    }
}
