//! The FMI 2.0 functions, by group, invoked by `export_fmu!` inside its
//! module of FMI 2.0 symbols (whose `use` lines name `api` and the FMI 2.0 types).

/// Types platform, version, logging, instantiation, setup and the
/// mode changes of FMI 2.0.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_lifecycle {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
            api::types_platform()
        }
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const c_char {
            api::version()
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: Fmi2Component,
            on: Fmi2Boolean,
            n: usize,
            cats: *const Fmi2String,
        ) -> Fmi2Status {
            api::set_debug_logging::<$model>(c, on, n, cats)
        }
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
            api::free_instance::<$model>(c)
        }
        #[unsafe(no_mangle)]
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
    };
}

/// fmi2Get* and fmi2Set* of the four types.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_values {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *mut Fmi2Real,
        ) -> Fmi2Status {
            api::get_real::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *mut Fmi2Integer,
        ) -> Fmi2Status {
            api::get_integer::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *mut Fmi2Boolean,
        ) -> Fmi2Status {
            api::get_boolean::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetString(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *mut Fmi2String,
        ) -> Fmi2Status {
            api::get_string::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *const Fmi2Real,
        ) -> Fmi2Status {
            api::set_real::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *const Fmi2Integer,
        ) -> Fmi2Status {
            api::set_integer::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *const Fmi2Boolean,
        ) -> Fmi2Status {
            api::set_boolean::<$model>(c, vr, n, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetString(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            v: *const Fmi2String,
        ) -> Fmi2Status {
            api::set_string::<$model>(c, vr, n, v)
        }
    };
}

/// FMU states: get, set, free, serialize.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_fmu_state {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: Fmi2Component,
            s: *mut Fmi2FmuState,
        ) -> Fmi2Status {
            api::get_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
            api::set_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: Fmi2Component,
            s: *mut Fmi2FmuState,
        ) -> Fmi2Status {
            api::free_fmu_state::<$model>(c, s)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: Fmi2Component,
            s: Fmi2FmuState,
            n: *mut usize,
        ) -> Fmi2Status {
            api::serialized_fmu_state_size::<$model>(c, s, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: Fmi2Component,
            s: Fmi2FmuState,
            b: *mut Fmi2Byte,
            n: usize,
        ) -> Fmi2Status {
            api::serialize_fmu_state::<$model>(c, s, b, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: Fmi2Component,
            b: *const Fmi2Byte,
            n: usize,
            s: *mut Fmi2FmuState,
        ) -> Fmi2Status {
            api::deserialize_fmu_state::<$model>(c, b, n, s)
        }
    };
}

/// The directional derivative and the input and output derivatives.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_derivatives {
    ($model:ty) => {
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            order: *const Fmi2Integer,
            v: *const Fmi2Real,
        ) -> Fmi2Status {
            api::set_real_input_derivatives::<$model>(c, vr, n, order, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            order: *const Fmi2Integer,
            v: *mut Fmi2Real,
        ) -> Fmi2Status {
            api::get_real_output_derivatives::<$model>(c, vr, n, order, v)
        }
    };
}

/// Co-Simulation: the step and the status functions.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_co_simulation {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: Fmi2Component,
            t: Fmi2Real,
            h: Fmi2Real,
            no_prior: Fmi2Boolean,
        ) -> Fmi2Status {
            api::do_step::<$model>(c, t, h, no_prior)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            v: *mut Fmi2Status,
        ) -> Fmi2Status {
            api::get_status::<$model>(c, kind, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            v: *mut Fmi2Real,
        ) -> Fmi2Status {
            api::get_real_status::<$model>(c, kind, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            v: *mut Fmi2Integer,
        ) -> Fmi2Status {
            api::get_integer_status::<$model>(c, kind, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            v: *mut Fmi2Boolean,
        ) -> Fmi2Status {
            api::get_boolean_status::<$model>(c, kind, v)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            v: *mut Fmi2String,
        ) -> Fmi2Status {
            api::get_string_status::<$model>(c, kind, v)
        }
    };
}

/// Model Exchange.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_model_exchange {
    ($model:ty) => {
        // Model Exchange: answered if the description declares it;
        // otherwise every call is refused (the table has no state for
        // them on a co-simulation instance).
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: Fmi2Component,
            e: *mut Fmi2EventInfo,
        ) -> Fmi2Status {
            api::new_discrete_states::<$model>(c, e)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: Fmi2Component,
            no_prior: Fmi2Boolean,
            enter_event: *mut Fmi2Boolean,
            terminate: *mut Fmi2Boolean,
        ) -> Fmi2Status {
            api::completed_integrator_step::<$model>(c, no_prior, enter_event, terminate)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status {
            api::set_time::<$model>(c, t)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: Fmi2Component,
            x: *const Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            api::set_continuous_states::<$model>(c, x, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: Fmi2Component,
            dx: *mut Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            api::get_derivatives::<$model>(c, dx, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: Fmi2Component,
            z: *mut Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            api::get_event_indicators::<$model>(c, z, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: Fmi2Component,
            x: *mut Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            api::get_continuous_states::<$model>(c, x, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: Fmi2Component,
            x: *mut Fmi2Real,
            n: usize,
        ) -> Fmi2Status {
            api::get_nominals_of_continuous_states::<$model>(c, x, n)
        }
    };
}
