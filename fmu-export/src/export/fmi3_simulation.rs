//! The FMI 3.0 functions of the simulation proper: dependencies and
//! derivatives, clocks (none), Model Exchange and the Co-Simulation step,
//! invoked by `export_fmi3!`.

/// Variable dependencies, directional and adjoint derivatives.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_derivatives {
    ($model:ty) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
            c: Fmi3Instance,
            vr: Fmi3ValueReference,
            n: *mut usize,
        ) -> Fmi3Status {
            api::get_number_of_variable_dependencies::<$model>(c, vr, n)
        }
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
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
    };
}

/// The clocks' timing and scheduled execution: these FMUs have no clocks.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_clocks {
    ($model:ty) => {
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
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(
            c: Fmi3Instance,
            _clock: Fmi3ValueReference,
            _activation_time: Fmi3Float64,
        ) -> Fmi3Status {
            api::not_callable::<$model>(c, Function::ActivateModelPartition)
        }
    };
}

/// Model Exchange.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_model_exchange {
    ($model:ty) => {
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            c: Fmi3Instance,
            no_prior: Fmi3Boolean,
            enter_event: *mut Fmi3Boolean,
            terminate: *mut Fmi3Boolean,
        ) -> Fmi3Status {
            api::completed_integrator_step3::<$model>(c, no_prior, enter_event, terminate)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: Fmi3Float64) -> Fmi3Status {
            api::set_time::<$model>(c, t)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            c: Fmi3Instance,
            x: *const Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            api::set_continuous_states::<$model>(c, x, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            c: Fmi3Instance,
            dx: *mut Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            api::get_derivatives::<$model>(c, dx, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            c: Fmi3Instance,
            z: *mut Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            api::get_event_indicators::<$model>(c, z, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            c: Fmi3Instance,
            x: *mut Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            api::get_continuous_states::<$model>(c, x, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            c: Fmi3Instance,
            x: *mut Fmi3Float64,
            n: usize,
        ) -> Fmi3Status {
            api::get_nominals_of_continuous_states::<$model>(c, x, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            api::get_number_of_event_indicators::<$model>(c, n)
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            api::get_number_of_continuous_states::<$model>(c, n)
        }
    };
}

/// Co-Simulation: output derivatives and the step.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_co_simulation {
    ($model:ty) => {
        #[unsafe(no_mangle)]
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
        #[unsafe(no_mangle)]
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
    };
}

/// The clocks' interval and shift functions: no clocks, never callable.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_clock_timing {
    ($model:ty, $name:ident, $($arg:ty),+) => {
        #[unsafe(no_mangle)]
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
