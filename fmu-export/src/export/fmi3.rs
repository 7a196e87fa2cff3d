//! The FMI 3.0 C API for a model: `export_fmi3!` and the groups of
//! instantiation, values and FMU states (the rest in `fmi3_simulation.rs`).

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

            $crate::fmi3_lifecycle!($model);
            $crate::fmi3_values!($model);
            $crate::fmi3_fmu_state!($model);
            $crate::fmi3_derivatives!($model);
            $crate::fmi3_clocks!($model);
            $crate::fmi3_model_exchange!($model);
            $crate::fmi3_co_simulation!($model);
        }
    };
}

/// Version, logging, the three instantiations and the mode changes of
/// FMI 3.0.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_lifecycle {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi3GetVersion() -> *const c_char {
            api::version3()
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            c: Fmi3Instance,
            on: Fmi3Boolean,
            n: usize,
            cats: *const Fmi3String,
        ) -> Fmi3Status {
            api::set_debug_logging3::<$model>(c, on, n, cats)
        }
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
            api::free_instance::<$model>(c)
        }
        #[unsafe(no_mangle)]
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
    };
}

/// fmi3Get* and fmi3Set* of every type, binaries and clocks.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_values {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetFloat64(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut Fmi3Float64,
            nv: usize,
        ) -> Fmi3Status {
            api::get_float64::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetFloat64(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const Fmi3Float64,
            nv: usize,
        ) -> Fmi3Status {
            api::set_float64::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt32(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut Fmi3Int32,
            nv: usize,
        ) -> Fmi3Status {
            api::get_int32::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt32(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const Fmi3Int32,
            nv: usize,
        ) -> Fmi3Status {
            api::set_int32::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt64(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut Fmi3Int64,
            nv: usize,
        ) -> Fmi3Status {
            api::get_int64::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt64(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const Fmi3Int64,
            nv: usize,
        ) -> Fmi3Status {
            api::set_int64::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetBoolean(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut Fmi3Boolean,
            nv: usize,
        ) -> Fmi3Status {
            api::get_boolean3::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetBoolean(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const Fmi3Boolean,
            nv: usize,
        ) -> Fmi3Status {
            api::set_boolean3::<$model>(c, vr, nvr, v, nv)
        }
        $crate::fmi3_typed!(
            $model,
            fmi3GetFloat32,
            fmi3SetFloat32,
            Fmi3Float32,
            get_float32,
            set_float32
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetInt8,
            fmi3SetInt8,
            Fmi3Int8,
            get_int8,
            set_int8
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetUInt8,
            fmi3SetUInt8,
            Fmi3UInt8,
            get_uint8,
            set_uint8
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetInt16,
            fmi3SetInt16,
            Fmi3Int16,
            get_int16,
            set_int16
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetUInt16,
            fmi3SetUInt16,
            Fmi3UInt16,
            get_uint16,
            set_uint16
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetUInt32,
            fmi3SetUInt32,
            Fmi3UInt32,
            get_uint32,
            set_uint32
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetUInt64,
            fmi3SetUInt64,
            Fmi3UInt64,
            get_uint64,
            set_uint64
        );
        $crate::fmi3_typed!(
            $model,
            fmi3GetString,
            fmi3SetString,
            Fmi3String,
            get_string3,
            set_string3
        );
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetBinary(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            sizes: *mut usize,
            v: *mut Fmi3Binary,
            nv: usize,
        ) -> Fmi3Status {
            api::get_binary::<$model>(c, vr, nvr, sizes, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetBinary(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            sizes: *const usize,
            v: *const Fmi3Binary,
            nv: usize,
        ) -> Fmi3Status {
            api::set_binary::<$model>(c, vr, nvr, sizes, v, nv)
        }
        // Clocks have no nValues: one value per value reference.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetClock(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut Fmi3Clock,
        ) -> Fmi3Status {
            api::get_other::<$model>(c, Fmi3Type::Clock, vr, nvr, v.is_null(), nvr)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetClock(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const Fmi3Clock,
        ) -> Fmi3Status {
            api::set_other::<$model>(c, Fmi3Type::Clock, vr, nvr, v.is_null(), nvr)
        }
    };
}

/// FMU states: get, set, free, serialize.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_fmu_state {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetFMUState(
            c: Fmi3Instance,
            s: *mut Fmi3FmuState,
        ) -> Fmi3Status {
            api::get_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetFMUState(c: Fmi3Instance, s: Fmi3FmuState) -> Fmi3Status {
            api::set_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            c: Fmi3Instance,
            s: *mut Fmi3FmuState,
        ) -> Fmi3Status {
            api::free_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            c: Fmi3Instance,
            s: Fmi3FmuState,
            n: *mut usize,
        ) -> Fmi3Status {
            api::serialized_fmu_state_size::<$model>(c, s, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            c: Fmi3Instance,
            s: Fmi3FmuState,
            b: *mut Fmi3Byte,
            n: usize,
        ) -> Fmi3Status {
            api::serialize_fmu_state::<$model>(c, s, b as *mut std::ffi::c_char, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            c: Fmi3Instance,
            b: *const Fmi3Byte,
            n: usize,
            s: *mut Fmi3FmuState,
        ) -> Fmi3Status {
            api::deserialize_fmu_state::<$model>(c, b as *const std::ffi::c_char, n, s)
        }
    };
}

/// fmi3Get/fmi3Set of one type, forwarded to its `api` functions.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_typed {
    ($model:ty, $get:ident, $set:ident, $t:ty, $api_get:ident, $api_set:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *mut $t,
            nv: usize,
        ) -> Fmi3Status {
            api::$api_get::<$model>(c, vr, nvr, v, nv)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            v: *const $t,
            nv: usize,
        ) -> Fmi3Status {
            api::$api_set::<$model>(c, vr, nvr, v, nv)
        }
    };
}
