//! FMI 2.0 export layer (Co-Simulation and Model Exchange), written once and
//! used by every FMU of the project.
//!
//! A model implements [`Model`]; one line, `fmi2_export::export_fmu!(MyModel);`,
//! stamps out every function of the FMI 2.0 common, co-simulation and
//! model-exchange API for it (the model-exchange ones refuse every call unless
//! the description declares Model Exchange). This layer:
//!
//! * keeps the instance state machines (instantiated, initialization mode,
//!   step complete or event and continuous-time mode, terminated, error) and
//!   refuses calls that are not allowed in the current state;
//! * checks every argument: NULL pointers, unknown value references, the type
//!   of each variable, whether it may be set now, NaN and infinities, the
//!   min/max of the table, step sizes and communication points;
//! * catches every panic at the C boundary, so nothing unwinds into the
//!   importer;
//! * logs through the importer's logger under the standard categories, with
//!   the instance name and component environment handed back.
//!
//! A refused call returns fmi2Error, logs why, and changes nothing: the
//! instance keeps its state and values. A failure inside the model during a
//! step puts the instance into the error state (only fmi2Get*, fmi2Reset and
//! fmi2FreeInstance are then allowed), as FMI 2.0 section 4.2.4 prescribes.
//!
//! There is no mutable global state: every instance owns its data, so several
//! instances may run in one process on several threads. The only statics are
//! the variable table of the live instances ([`FmuStatics`]: the table, its
//! XML and GUID, immutable while shared, built with the first live instance
//! and dropped with the last) and the list of live instance addresses that
//! lets fmi2FreeInstance ignore a pointer it freed already. Nor do instances
//! share cache lines: the FMU library's heap is [`IsolatingAllocator`].

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod api;
pub mod calls;
/// The FMI 2.0 C types and constants (the fmi2-sys crate).
pub use fmi2_sys as ffi;
mod fmu_state;
mod instance;
mod isolating_alloc;
mod model;
pub mod parameters;
mod values;

#[cfg(test)]
mod tests;

pub use instance::{ExportedTexts, FmuStatics, State};
pub use isolating_alloc::{IsolatingAllocator, ISOLATION_BYTES};
pub use model::Model;
pub use model_description;
pub use values::Values;

/// Exports the FMI 2.0 C API for the model type `$model`, plus three helper
/// symbols that the bundler reads (`mrf_fmu_model_description_xml`,
/// `mrf_fmu_documentation_html`, `mrf_fmu_model_identifier`), and installs
/// [`IsolatingAllocator`] as the library's heap: use it once, in a cdylib.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::c_char;
            use $crate::api;
            use $crate::ffi::*;

            /// Instances on several threads never share a cache line.
            #[global_allocator]
            static FMU_HEAP: $crate::IsolatingAllocator = $crate::IsolatingAllocator;

            fn texts() -> &'static $crate::ExportedTexts {
                // Only the bundler asks for these; importers never build them.
                static TEXTS: std::sync::OnceLock<$crate::ExportedTexts> =
                    std::sync::OnceLock::new();
                TEXTS.get_or_init($crate::ExportedTexts::new::<$model>)
            }

            #[no_mangle]
            pub extern "C" fn mrf_fmu_model_description_xml() -> *const c_char {
                api::guarded_ptr(|| texts().xml.as_ptr())
            }
            #[no_mangle]
            pub extern "C" fn mrf_fmu_model_description_xml3() -> *const c_char {
                api::guarded_ptr(|| texts().xml3.as_ptr())
            }
            #[no_mangle]
            pub extern "C" fn mrf_fmu_documentation_html() -> *const c_char {
                api::guarded_ptr(|| texts().html.as_ptr())
            }
            #[no_mangle]
            pub extern "C" fn mrf_fmu_documentation_html3() -> *const c_char {
                api::guarded_ptr(|| texts().html3.as_ptr())
            }
            #[no_mangle]
            pub extern "C" fn mrf_fmu_model_identifier() -> *const c_char {
                api::guarded_ptr(|| texts().model_identifier.as_ptr())
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                api::types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> Fmi2Status {
                api::set_debug_logging::<$model>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                fmu_type: Fmi2Type,
                guid: Fmi2String,
                resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                api::instantiate::<$model>(
                    name, fmu_type, guid, resources, functions, visible, logging_on,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                api::free_instance::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: Fmi2Real,
                start: Fmi2Real,
                stop_defined: Fmi2Boolean,
                stop: Fmi2Real,
            ) -> Fmi2Status {
                api::setup_experiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start,
                    stop_defined,
                    stop,
                )
            }
            $crate::instance_entry_points! {
                $model, Fmi2Component, Fmi2Status;
                fmi2EnterInitializationMode => enter_initialization_mode;
                fmi2ExitInitializationMode => exit_initialization_mode;
                fmi2Terminate => terminate;
                fmi2Reset => reset;
                fmi2CancelStep => not_callable($crate::calls::Function::CancelStep);
                fmi2EnterEventMode => enter_event_mode;
                fmi2EnterContinuousTimeMode => enter_continuous_time_mode;
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                api::get_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                api::get_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                api::get_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                api::get_string::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                api::set_real::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                api::set_integer::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                api::set_boolean::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> Fmi2Status {
                api::set_string::<$model>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                api::get_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
            ) -> Fmi2Status {
                api::set_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                api::free_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                n: *mut usize,
            ) -> Fmi2Status {
                api::serialized_fmu_state_size::<$model>(c, s, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                b: *mut Fmi2Byte,
                n: usize,
            ) -> Fmi2Status {
                api::serialize_fmu_state::<$model>(c, s, b, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                b: *const Fmi2Byte,
                n: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                api::deserialize_fmu_state::<$model>(c, b, n, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                u: *const Fmi2ValueReference,
                nu: usize,
                z: *const Fmi2ValueReference,
                nz: usize,
                dv: *const Fmi2Real,
                dz: *mut Fmi2Real,
            ) -> Fmi2Status {
                api::get_directional_derivative::<$model>(c, u, nu, z, nz, dv, dz)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                api::set_real_input_derivatives::<$model>(c, vr, n, order, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                api::get_real_output_derivatives::<$model>(c, vr, n, order, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                no_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                api::do_step::<$model>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                v: *mut Fmi2Status,
            ) -> Fmi2Status {
                api::get_status::<$model>(c, kind, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                api::get_real_status::<$model>(c, kind, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                api::get_integer_status::<$model>(c, kind, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                api::get_boolean_status::<$model>(c, kind, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                api::get_string_status::<$model>(c, kind, v)
            }

            // Model Exchange: answered if the description declares it;
            // otherwise every call is refused (the table has no state for
            // them on a co-simulation instance).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                e: *mut Fmi2EventInfo,
            ) -> Fmi2Status {
                api::new_discrete_states::<$model>(c, e)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                no_prior: Fmi2Boolean,
                enter_event: *mut Fmi2Boolean,
                terminate: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                api::completed_integrator_step::<$model>(c, no_prior, enter_event, terminate)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status {
                api::set_time::<$model>(c, t)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                api::set_continuous_states::<$model>(c, x, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: Fmi2Component,
                dx: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                api::get_derivatives::<$model>(c, dx, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                z: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                api::get_event_indicators::<$model>(c, z, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                api::get_continuous_states::<$model>(c, x, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                api::get_nominals_of_continuous_states::<$model>(c, x, n)
            }
        }
        $crate::export_fmi3!($model);
    };
}

/// The FMI 3.0 C API for `$model` (called by `export_fmu!`): the same
/// binary serves both standards. Functions with FMI 2.0's arguments go
/// straight to the shared implementation; the rest through `api::fmi3`.
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod __fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use std::ffi::c_char;
            use $crate::api;
            use $crate::api::Fmi3Type;
            use $crate::calls::Function;
            use $crate::ffi::fmi3::*;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                api::version3()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Fmi3Instance,
                on: Fmi3Boolean,
                n: usize,
                cats: *const Fmi3String,
            ) -> Fmi3Status {
                api::set_debug_logging3::<$model>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                api::instantiate_model_exchange::<$model>(
                    name, token, resources, visible, logging_on, env, log,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required: *const Fmi3ValueReference,
                n_required: usize,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                intermediate: Option<Fmi3IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                api::instantiate_co_simulation::<$model>(
                    name,
                    token,
                    resources,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required,
                    n_required,
                    env,
                    log,
                    intermediate,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                clock_update: Option<Fmi3ClockUpdateCallback>,
                lock: Option<Fmi3PreemptionCallback>,
                unlock: Option<Fmi3PreemptionCallback>,
            ) -> Fmi3Instance {
                api::instantiate_scheduled_execution::<$model>(
                    name,
                    token,
                    resources,
                    visible,
                    logging_on,
                    env,
                    log,
                    clock_update,
                    lock,
                    unlock,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                api::free_instance::<$model>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                tolerance_defined: Fmi3Boolean,
                tolerance: Fmi3Float64,
                start: Fmi3Float64,
                stop_defined: Fmi3Boolean,
                stop: Fmi3Float64,
            ) -> Fmi3Status {
                api::enter_initialization_mode3::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start,
                    stop_defined,
                    stop,
                )
            }
            $crate::instance_entry_points! {
                $model, Fmi3Instance, Fmi3Status;
                fmi3ExitInitializationMode => exit_initialization_mode;
                fmi3EnterEventMode => enter_event_mode;
                fmi3Terminate => terminate;
                fmi3Reset => reset;
                fmi3EnterConfigurationMode => not_callable(Function::EnterConfigurationMode);
                fmi3ExitConfigurationMode => not_callable(Function::ExitConfigurationMode);
                fmi3EvaluateDiscreteStates => not_callable(Function::EvaluateDiscreteStates);
                fmi3EnterContinuousTimeMode => enter_continuous_time_mode;
                fmi3EnterStepMode => enter_step_mode;
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Float64,
                nv: usize,
            ) -> Fmi3Status {
                api::get_float64::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Float64,
                nv: usize,
            ) -> Fmi3Status {
                api::set_float64::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Int32,
                nv: usize,
            ) -> Fmi3Status {
                api::get_int32::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Int32,
                nv: usize,
            ) -> Fmi3Status {
                api::set_int32::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Int64,
                nv: usize,
            ) -> Fmi3Status {
                api::get_int64::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Int64,
                nv: usize,
            ) -> Fmi3Status {
                api::set_int64::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                api::get_boolean3::<$model>(c, vr, nvr, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                api::set_boolean3::<$model>(c, vr, nvr, v, nv)
            }
            $crate::fmi3_other_type!($model, fmi3GetFloat32, fmi3SetFloat32, Fmi3Float32, Float32);
            $crate::fmi3_other_type!($model, fmi3GetInt8, fmi3SetInt8, Fmi3Int8, Int8);
            $crate::fmi3_other_type!($model, fmi3GetUInt8, fmi3SetUInt8, Fmi3UInt8, UInt8);
            $crate::fmi3_other_type!($model, fmi3GetInt16, fmi3SetInt16, Fmi3Int16, Int16);
            $crate::fmi3_other_type!($model, fmi3GetUInt16, fmi3SetUInt16, Fmi3UInt16, UInt16);
            $crate::fmi3_other_type!($model, fmi3GetUInt32, fmi3SetUInt32, Fmi3UInt32, UInt32);
            $crate::fmi3_other_type!($model, fmi3GetUInt64, fmi3SetUInt64, Fmi3UInt64, UInt64);
            $crate::fmi3_other_type!($model, fmi3GetString, fmi3SetString, Fmi3String, String);
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                sizes: *mut usize,
                v: *mut Fmi3Binary,
                nv: usize,
            ) -> Fmi3Status {
                api::get_other::<$model>(
                    c,
                    Fmi3Type::Binary,
                    vr,
                    nvr,
                    v.is_null() || sizes.is_null(),
                    nv,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                sizes: *const usize,
                v: *const Fmi3Binary,
                nv: usize,
            ) -> Fmi3Status {
                api::set_other::<$model>(
                    c,
                    Fmi3Type::Binary,
                    vr,
                    nvr,
                    v.is_null() || sizes.is_null(),
                    nv,
                )
            }
            // Clocks have no nValues: one value per value reference.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *mut Fmi3Clock,
            ) -> Fmi3Status {
                api::get_other::<$model>(c, Fmi3Type::Clock, vr, nvr, v.is_null(), nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                v: *const Fmi3Clock,
            ) -> Fmi3Status {
                api::set_other::<$model>(c, Fmi3Type::Clock, vr, nvr, v.is_null(), nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Fmi3Instance,
                vr: Fmi3ValueReference,
                n: *mut usize,
            ) -> Fmi3Status {
                api::get_number_of_variable_dependencies::<$model>(c, vr, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: Fmi3Instance,
                dependent: Fmi3ValueReference,
                dependent_elements: *mut usize,
                independents: *mut Fmi3ValueReference,
                independent_elements: *mut usize,
                kinds: *mut Fmi3DependencyKind,
                n: usize,
            ) -> Fmi3Status {
                api::get_variable_dependencies::<$model>(
                    c,
                    dependent,
                    dependent_elements,
                    independents,
                    independent_elements,
                    kinds,
                    n,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: Fmi3Instance,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                api::get_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: Fmi3Instance,
                s: Fmi3FmuState,
            ) -> Fmi3Status {
                api::set_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: Fmi3Instance,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                api::free_fmu_state::<$model>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Fmi3Instance,
                s: Fmi3FmuState,
                n: *mut usize,
            ) -> Fmi3Status {
                api::serialized_fmu_state_size::<$model>(c, s, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Fmi3Instance,
                s: Fmi3FmuState,
                b: *mut Fmi3Byte,
                n: usize,
            ) -> Fmi3Status {
                api::serialize_fmu_state::<$model>(c, s, b as *mut std::ffi::c_char, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Fmi3Instance,
                b: *const Fmi3Byte,
                n: usize,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                api::deserialize_fmu_state::<$model>(c, b as *const std::ffi::c_char, n, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const Fmi3Float64,
                n_seed: usize,
                sensitivity: *mut Fmi3Float64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                api::get_directional_derivative3::<$model>(
                    c,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const Fmi3Float64,
                n_seed: usize,
                sensitivity: *mut Fmi3Float64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                api::get_adjoint_derivative::<$model>(
                    c,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
            }
            $crate::fmi3_clock_timing!(
                $model,
                fmi3GetIntervalDecimal,
                *mut Fmi3Float64,
                *mut Fmi3IntervalQualifier
            );
            $crate::fmi3_clock_timing!(
                $model,
                fmi3GetIntervalFraction,
                *mut Fmi3UInt64,
                *mut Fmi3UInt64,
                *mut Fmi3IntervalQualifier
            );
            $crate::fmi3_clock_timing!($model, fmi3GetShiftDecimal, *mut Fmi3Float64);
            $crate::fmi3_clock_timing!(
                $model,
                fmi3GetShiftFraction,
                *mut Fmi3UInt64,
                *mut Fmi3UInt64
            );
            $crate::fmi3_clock_timing!($model, fmi3SetIntervalDecimal, *const Fmi3Float64);
            $crate::fmi3_clock_timing!(
                $model,
                fmi3SetIntervalFraction,
                *const Fmi3UInt64,
                *const Fmi3UInt64
            );
            $crate::fmi3_clock_timing!($model, fmi3SetShiftDecimal, *const Fmi3Float64);
            $crate::fmi3_clock_timing!(
                $model,
                fmi3SetShiftFraction,
                *const Fmi3UInt64,
                *const Fmi3UInt64
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                need_update: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean,
                values_changed: *mut Fmi3Boolean,
                next_defined: *mut Fmi3Boolean,
                next: *mut Fmi3Float64,
            ) -> Fmi3Status {
                api::update_discrete_states::<$model>(
                    c,
                    need_update,
                    terminate,
                    nominals_changed,
                    values_changed,
                    next_defined,
                    next,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: Fmi3Instance,
                no_prior: Fmi3Boolean,
                enter_event: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                api::completed_integrator_step3::<$model>(c, no_prior, enter_event, terminate)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: Fmi3Float64) -> Fmi3Status {
                api::set_time::<$model>(c, t)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: Fmi3Instance,
                x: *const Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                api::set_continuous_states::<$model>(c, x, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: Fmi3Instance,
                dx: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                api::get_derivatives::<$model>(c, dx, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: Fmi3Instance,
                z: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                api::get_event_indicators::<$model>(c, z, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: Fmi3Instance,
                x: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                api::get_continuous_states::<$model>(c, x, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: Fmi3Instance,
                x: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                api::get_nominals_of_continuous_states::<$model>(c, x, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                api::get_number_of_event_indicators::<$model>(c, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                api::get_number_of_continuous_states::<$model>(c, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                order: *const Fmi3Int32,
                v: *mut Fmi3Float64,
                nv: usize,
            ) -> Fmi3Status {
                api::get_output_derivatives::<$model>(c, vr, nvr, order, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                t: Fmi3Float64,
                h: Fmi3Float64,
                no_prior: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                api::do_step3::<$model>(
                    c,
                    t,
                    h,
                    no_prior,
                    event_handling_needed,
                    terminate,
                    early_return,
                    last_successful_time,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: Fmi3Instance,
                _clock: Fmi3ValueReference,
                _activation_time: Fmi3Float64,
            ) -> Fmi3Status {
                api::not_callable::<$model>(c, Function::ActivateModelPartition)
            }
        }
    };
}

/// The entry points whose only argument is the instance, of either
/// standard: a symbol and the shared function (with its fixed arguments)
/// it calls.
#[doc(hidden)]
#[macro_export]
macro_rules! instance_entry_points {
    ($model:ty, $instance:ty, $status:ty; $($symbol:ident => $function:ident $(($($fixed:expr),*))?;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $symbol(c: $instance) -> $status {
                $crate::api::$function::<$model>(c $($(, $fixed)*)?)
            }
        )*
    };
}

/// fmi3Get/fmi3Set of a type these FMUs have no variables of.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_other_type {
    ($model:ty, $get:ident, $set:ident, $t:ty, $kind:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut $t,
            nv: usize,
        ) -> Fmi3Status {
            api::get_other::<$model>(c, Fmi3Type::$kind, vr, nvr, v.is_null(), nv)
        }
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const $t,
            nv: usize,
        ) -> Fmi3Status {
            api::set_other::<$model>(c, Fmi3Type::$kind, vr, nvr, v.is_null(), nv)
        }
    };
}

/// The clocks' interval and shift functions: no clocks, never callable.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_clock_timing {
    ($model:ty, $name:ident, $($arg:ty),+) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi3Instance,
            _vr: *const Fmi3ValueReference,
            _nvr: usize,
            $(_: $arg),+
        ) -> Fmi3Status {
            api::not_callable::<$model>(c, Function::ClockTiming)
        }
    };
}
