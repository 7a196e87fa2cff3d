//! The FMI 3.0 C API of a loaded binary, resolved once: every function of
//! fmi3Functions.h (FMI 3.0 2.3: an FMU exports all of them, also those it
//! only refuses), as one table the FMI 3.0 importer, fuzzer and memcheck
//! cycles call through. A missing symbol is an error at load time.

use anyhow::Result;
use libloading::Library;
use std::ffi::{c_char, c_void};

pub use fmu_ffi::fmi3::{Fmi3LogMessageCallback as LogMessage, FMI3_ERROR, FMI3_OK};

/// fmi3Instance.
pub type Instance = *mut c_void;
/// fmi3FMUState: a saved state of an instance.
pub type FmuState = *mut c_void;
/// fmi3Status.
pub type Status = i32;
/// fmi3ValueReference.
pub type ValueReference = u32;
type Env = *mut c_void;
type Vrs = *const ValueReference;
type Opaque = *const c_void;

api! {
    /// Every FMI 3.0 function of one binary: the 75 of fmi3Functions.h.
    Fmi3Api {
    get_version: "fmi3GetVersion" => fn() -> *const c_char;
    set_debug_logging: "fmi3SetDebugLogging" => fn(Instance, bool, usize, *const *const c_char) -> Status;
    instantiate_model_exchange: "fmi3InstantiateModelExchange" => fn(*const c_char, *const c_char, *const c_char, bool, bool, Env, Option<LogMessage>) -> Instance;
    instantiate_co_simulation: "fmi3InstantiateCoSimulation" => fn(*const c_char, *const c_char, *const c_char, bool, bool, bool, bool, Vrs, usize, Env, Option<LogMessage>, Opaque) -> Instance;
    instantiate_scheduled_execution: "fmi3InstantiateScheduledExecution" => fn(*const c_char, *const c_char, *const c_char, bool, bool, Env, Option<LogMessage>, Opaque, Opaque, Opaque) -> Instance;
    free_instance: "fmi3FreeInstance" => fn(Instance);
    enter_initialization_mode: "fmi3EnterInitializationMode" => fn(Instance, bool, f64, f64, bool, f64) -> Status;
    exit_initialization_mode: "fmi3ExitInitializationMode" => fn(Instance) -> Status;
    enter_event_mode: "fmi3EnterEventMode" => fn(Instance) -> Status;
    terminate: "fmi3Terminate" => fn(Instance) -> Status;
    reset: "fmi3Reset" => fn(Instance) -> Status;
    get_float32: "fmi3GetFloat32" => fn(Instance, Vrs, usize, *mut f32, usize) -> Status;
    get_float64: "fmi3GetFloat64" => fn(Instance, Vrs, usize, *mut f64, usize) -> Status;
    get_int8: "fmi3GetInt8" => fn(Instance, Vrs, usize, *mut i8, usize) -> Status;
    get_uint8: "fmi3GetUInt8" => fn(Instance, Vrs, usize, *mut u8, usize) -> Status;
    get_int16: "fmi3GetInt16" => fn(Instance, Vrs, usize, *mut i16, usize) -> Status;
    get_uint16: "fmi3GetUInt16" => fn(Instance, Vrs, usize, *mut u16, usize) -> Status;
    get_int32: "fmi3GetInt32" => fn(Instance, Vrs, usize, *mut i32, usize) -> Status;
    get_uint32: "fmi3GetUInt32" => fn(Instance, Vrs, usize, *mut u32, usize) -> Status;
    get_int64: "fmi3GetInt64" => fn(Instance, Vrs, usize, *mut i64, usize) -> Status;
    get_uint64: "fmi3GetUInt64" => fn(Instance, Vrs, usize, *mut u64, usize) -> Status;
    get_boolean: "fmi3GetBoolean" => fn(Instance, Vrs, usize, *mut bool, usize) -> Status;
    get_string: "fmi3GetString" => fn(Instance, Vrs, usize, *mut *const c_char, usize) -> Status;
    get_binary: "fmi3GetBinary" => fn(Instance, Vrs, usize, *mut usize, *mut *const u8, usize) -> Status;
    get_clock: "fmi3GetClock" => fn(Instance, Vrs, usize, *mut bool) -> Status;
    set_float32: "fmi3SetFloat32" => fn(Instance, Vrs, usize, *const f32, usize) -> Status;
    set_float64: "fmi3SetFloat64" => fn(Instance, Vrs, usize, *const f64, usize) -> Status;
    set_int8: "fmi3SetInt8" => fn(Instance, Vrs, usize, *const i8, usize) -> Status;
    set_uint8: "fmi3SetUInt8" => fn(Instance, Vrs, usize, *const u8, usize) -> Status;
    set_int16: "fmi3SetInt16" => fn(Instance, Vrs, usize, *const i16, usize) -> Status;
    set_uint16: "fmi3SetUInt16" => fn(Instance, Vrs, usize, *const u16, usize) -> Status;
    set_int32: "fmi3SetInt32" => fn(Instance, Vrs, usize, *const i32, usize) -> Status;
    set_uint32: "fmi3SetUInt32" => fn(Instance, Vrs, usize, *const u32, usize) -> Status;
    set_int64: "fmi3SetInt64" => fn(Instance, Vrs, usize, *const i64, usize) -> Status;
    set_uint64: "fmi3SetUInt64" => fn(Instance, Vrs, usize, *const u64, usize) -> Status;
    set_boolean: "fmi3SetBoolean" => fn(Instance, Vrs, usize, *const bool, usize) -> Status;
    set_string: "fmi3SetString" => fn(Instance, Vrs, usize, *const *const c_char, usize) -> Status;
    set_binary: "fmi3SetBinary" => fn(Instance, Vrs, usize, *const usize, *const *const u8, usize) -> Status;
    set_clock: "fmi3SetClock" => fn(Instance, Vrs, usize, *const bool) -> Status;
    get_number_of_variable_dependencies: "fmi3GetNumberOfVariableDependencies" => fn(Instance, ValueReference, *mut usize) -> Status;
    get_variable_dependencies: "fmi3GetVariableDependencies" => fn(Instance, ValueReference, *mut usize, *mut ValueReference, *mut usize, *mut i32, usize) -> Status;
    get_fmu_state: "fmi3GetFMUState" => fn(Instance, *mut FmuState) -> Status;
    set_fmu_state: "fmi3SetFMUState" => fn(Instance, FmuState) -> Status;
    free_fmu_state: "fmi3FreeFMUState" => fn(Instance, *mut FmuState) -> Status;
    serialized_fmu_state_size: "fmi3SerializedFMUStateSize" => fn(Instance, FmuState, *mut usize) -> Status;
    serialize_fmu_state: "fmi3SerializeFMUState" => fn(Instance, FmuState, *mut u8, usize) -> Status;
    deserialize_fmu_state: "fmi3DeserializeFMUState" => fn(Instance, *const u8, usize, *mut FmuState) -> Status;
    get_directional_derivative: "fmi3GetDirectionalDerivative" => fn(Instance, Vrs, usize, Vrs, usize, *const f64, usize, *mut f64, usize) -> Status;
    get_adjoint_derivative: "fmi3GetAdjointDerivative" => fn(Instance, Vrs, usize, Vrs, usize, *const f64, usize, *mut f64, usize) -> Status;
    enter_configuration_mode: "fmi3EnterConfigurationMode" => fn(Instance) -> Status;
    exit_configuration_mode: "fmi3ExitConfigurationMode" => fn(Instance) -> Status;
    get_interval_decimal: "fmi3GetIntervalDecimal" => fn(Instance, Vrs, usize, *mut f64, *mut i32) -> Status;
    get_interval_fraction: "fmi3GetIntervalFraction" => fn(Instance, Vrs, usize, *mut u64, *mut u64, *mut i32) -> Status;
    get_shift_decimal: "fmi3GetShiftDecimal" => fn(Instance, Vrs, usize, *mut f64) -> Status;
    get_shift_fraction: "fmi3GetShiftFraction" => fn(Instance, Vrs, usize, *mut u64, *mut u64) -> Status;
    set_interval_decimal: "fmi3SetIntervalDecimal" => fn(Instance, Vrs, usize, *const f64) -> Status;
    set_interval_fraction: "fmi3SetIntervalFraction" => fn(Instance, Vrs, usize, *const u64, *const u64) -> Status;
    set_shift_decimal: "fmi3SetShiftDecimal" => fn(Instance, Vrs, usize, *const f64) -> Status;
    set_shift_fraction: "fmi3SetShiftFraction" => fn(Instance, Vrs, usize, *const u64, *const u64) -> Status;
    evaluate_discrete_states: "fmi3EvaluateDiscreteStates" => fn(Instance) -> Status;
    update_discrete_states: "fmi3UpdateDiscreteStates" => fn(Instance, *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    enter_continuous_time_mode: "fmi3EnterContinuousTimeMode" => fn(Instance) -> Status;
    completed_integrator_step: "fmi3CompletedIntegratorStep" => fn(Instance, bool, *mut bool, *mut bool) -> Status;
    set_time: "fmi3SetTime" => fn(Instance, f64) -> Status;
    set_continuous_states: "fmi3SetContinuousStates" => fn(Instance, *const f64, usize) -> Status;
    get_continuous_state_derivatives: "fmi3GetContinuousStateDerivatives" => fn(Instance, *mut f64, usize) -> Status;
    get_event_indicators: "fmi3GetEventIndicators" => fn(Instance, *mut f64, usize) -> Status;
    get_continuous_states: "fmi3GetContinuousStates" => fn(Instance, *mut f64, usize) -> Status;
    get_nominals_of_continuous_states: "fmi3GetNominalsOfContinuousStates" => fn(Instance, *mut f64, usize) -> Status;
    get_number_of_event_indicators: "fmi3GetNumberOfEventIndicators" => fn(Instance, *mut usize) -> Status;
    get_number_of_continuous_states: "fmi3GetNumberOfContinuousStates" => fn(Instance, *mut usize) -> Status;
    enter_step_mode: "fmi3EnterStepMode" => fn(Instance) -> Status;
    get_output_derivatives: "fmi3GetOutputDerivatives" => fn(Instance, Vrs, usize, *const i32, *mut f64, usize) -> Status;
    do_step: "fmi3DoStep" => fn(Instance, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    activate_model_partition: "fmi3ActivateModelPartition" => fn(Instance, ValueReference, f64) -> Status;
    }
}
