//! The FMI 3.0 functions whose arguments differ from FMI 2.0's. Each checks
//! what FMI 3.0 adds (array lengths, the flags of instantiation, the output
//! arguments of fmi3DoStep and fmi3UpdateDiscreteStates) and goes on to the
//! one implementation both standards share: the same `call` (panic guard,
//! instance check, call table), the same value checks, the same model calls.
//! The FMI 3.0 functions with FMI 2.0's arguments (fmi3Terminate,
//! fmi3GetFMUState, fmi3SetTime, ...) are stamped by `export_fmu!` straight
//! onto the shared functions.

use super::*;
use crate::ffi::fmi3::*;
use lifecycle::{Request, c_text, create, enter_initialization, setup};

pub fn version3() -> *const c_char {
    c"3.0".as_ptr()
}

/// Refuses the call on `c` with `why` (after the call table's own check).
unsafe fn refuse<M: Model>(c: Fmi3Instance, function: Function, why: String) -> Fmi3Status {
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, function, |_| Err(Refused(why))) }
}

/// FMI 3.0 passes the length of the value array beside that of the value
/// references: they differ only for arrays, and these FMUs have none.
fn values_per_reference(n_values: usize, n_value_references: usize) -> Option<String> {
    (n_values != n_value_references).then(|| {
        format!(
            "nValues = {n_values} but nValueReferences = {n_value_references}: this FMU has no array variables, so one value per value reference"
        )
    })
}

macro_rules! check_lengths {
    ($m:ty, $c:expr, $function:expr, $n_values:expr, $nvr:expr) => {
        if let Some(why) = values_per_reference($n_values, $nvr) {
            // SAFETY: the importer's instance, checked by `call`.
            return unsafe { refuse::<$m>($c, $function, why) };
        }
    };
}

mod derivatives;
mod values;
pub use derivatives::*;
pub use values::*;

/// # Safety
/// FMI 3.0 fmi3InstantiateCoSimulation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    let interface = |statics: &FmuStatics| {
        if event_mode_used && !statics.description.capabilities.has_event_mode {
            return Err(
                "eventModeUsed = true, but this FMU declares hasEventMode = false".to_string(),
            );
        }
        if n_required_intermediate_variables > 0 {
            return Err(format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables given, but this FMU declares providesIntermediateUpdate = false"
            ));
        }
        // earlyReturnAllowed: fmi3DoStep never returns early, either way.
        Ok(Interface::CoSimulation)
    };
    // SAFETY: the importer's arguments (FMI 3.0), checked by `create`.
    unsafe {
        create::<M>(
            request3(
                "fmi3InstantiateCoSimulation",
                resource_path,
                name,
                token,
                environment,
                log_message,
                logging_on,
                event_mode_used,
            ),
            interface,
        )
    }
}

/// # Safety
/// `name`, `token` and `resource_path` are NULL or C strings.
#[allow(clippy::too_many_arguments)]
unsafe fn request3(
    function: &'static str,
    resource_path: Fmi3String,
    name: Fmi3String,
    token: Fmi3String,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    logging_on: bool,
    event_mode_used: bool,
) -> Request {
    Request {
        function,
        name,
        token,
        token_name: "instantiationToken",
        environment,
        logger: log_message.map(Logger::Fmi3),
        logging_on,
        event_mode_used,
        // SAFETY: a non-NULL resourcePath is a C string (FMI 3.0 2.3.1).
        resources: unsafe { c_text(resource_path) }
            .filter(|p| !p.is_empty())
            .map(std::path::PathBuf::from),
    }
}

/// # Safety
/// FMI 3.0 fmi3InstantiateModelExchange.
pub unsafe fn instantiate_model_exchange<M: Model>(
    name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    let interface = |statics: &FmuStatics| {
        if statics.description.capabilities.model_exchange {
            Ok(Interface::ModelExchange)
        } else {
            Err(
                "this FMU provides Co-Simulation only (no <ModelExchange> in its description)"
                    .to_owned(),
            )
        }
    };
    // SAFETY: the importer's arguments (FMI 3.0), checked by `create`.
    unsafe {
        create::<M>(
            request3(
                "fmi3InstantiateModelExchange",
                resource_path,
                name,
                token,
                environment,
                log_message,
                logging_on,
                false,
            ),
            interface,
        )
    }
}

/// # Safety
/// FMI 3.0 fmi3InstantiateScheduledExecution: refused with a message.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution<M: Model>(
    name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _clock_update: Option<Fmi3ClockUpdateCallback>,
    _lock_preemption: Option<Fmi3PreemptionCallback>,
    _unlock_preemption: Option<Fmi3PreemptionCallback>,
) -> Fmi3Instance {
    let interface = |_: &FmuStatics| {
        Err("this FMU does not provide Scheduled Execution (no <ScheduledExecution> in its description)".to_owned())
    };
    // SAFETY: the importer's arguments (FMI 3.0), checked by `create`.
    unsafe {
        create::<M>(
            request3(
                "fmi3InstantiateScheduledExecution",
                std::ptr::null(),
                name,
                token,
                environment,
                log_message,
                logging_on,
                false,
            ),
            interface,
        )
    }
}

/// # Safety
/// FMI 3.0 fmi3SetDebugLogging.
pub unsafe fn set_debug_logging3<M: Model>(
    c: Fmi3Instance,
    on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    let on = if on { FMI2_TRUE } else { FMI2_FALSE };
    // SAFETY: the importer's pointers go on unchanged.
    unsafe { set_debug_logging::<M>(c, on, n, categories) }
}

/// # Safety
/// FMI 3.0 fmi3EnterInitializationMode: FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode in one call.
pub unsafe fn enter_initialization_mode3<M: Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start: Fmi3Float64,
    stop_defined: Fmi3Boolean,
    stop: Fmi3Float64,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        setup(inst, tolerance, start, stop_defined.then_some(stop))?;
        enter_initialization(inst)
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, Function::EnterInitializationMode, body) }
}

/// # Safety
/// FMI 3.0 fmi3DoStep: the step of FMI 2.0; no event, no early return.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step3<M: Model>(
    c: Fmi3Instance,
    t: Fmi3Float64,
    h: Fmi3Float64,
    _no_set_fmu_state_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        let outputs = [
            (event_handling_needed.is_null(), "eventHandlingNeeded"),
            (terminate_simulation.is_null(), "terminateSimulation"),
            (early_return.is_null(), "earlyReturn"),
            (last_successful_time.is_null(), "lastSuccessfulTime"),
        ];
        if let Some((_, name)) = outputs.iter().find(|(null, _)| *null) {
            return Err(Refused(format!("{name} is NULL")));
        }
        let status = step(inst, t, h)?;
        // SAFETY: the importer's non-NULL variables (checked above).
        unsafe {
            *event_handling_needed = false;
            *terminate_simulation = inst.terminated;
            *early_return = false;
            *last_successful_time = inst.time;
        }
        // FMI 3.0 4.2.1: a model that ends the simulation inside the step
        // says so in terminateSimulation and lastSuccessfulTime, status OK.
        Ok(if inst.terminated { FMI2_OK } else { status })
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, Function::DoStep, body) }
}

/// Refuses NULL among the output arguments of `function`.
unsafe fn outputs_given<M: Model>(
    c: Fmi3Instance,
    function: Function,
    outputs: &[(bool, &str)],
) -> Option<Fmi3Status> {
    let (_, name) = outputs.iter().find(|(null, _)| *null)?;
    // SAFETY: the importer's instance, checked by `call`.
    Some(unsafe { refuse::<M>(c, function, format!("{name} is NULL")) })
}

/// # Safety
/// FMI 3.0 fmi3UpdateDiscreteStates: fmi2NewDiscreteStates's event info
/// as six output arguments.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let outputs = [
        (
            discrete_states_need_update.is_null(),
            "discreteStatesNeedUpdate",
        ),
        (terminate_simulation.is_null(), "terminateSimulation"),
        (
            nominals_changed.is_null(),
            "nominalsOfContinuousStatesChanged",
        ),
        (values_changed.is_null(), "valuesOfContinuousStatesChanged"),
        (next_event_time_defined.is_null(), "nextEventTimeDefined"),
        (next_event_time.is_null(), "nextEventTime"),
    ];
    // SAFETY: the importer's instance.
    if let Some(status) = unsafe { outputs_given::<M>(c, Function::NewDiscreteStates, &outputs) } {
        return status;
    }
    let mut info = Fmi2EventInfo {
        new_discrete_states_needed: FMI2_FALSE,
        terminate_simulation: FMI2_FALSE,
        nominals_of_continuous_states_changed: FMI2_FALSE,
        values_of_continuous_states_changed: FMI2_FALSE,
        next_event_time_defined: FMI2_FALSE,
        next_event_time: 0.0,
    };
    // SAFETY: the importer's instance; `info` is ours.
    let status = unsafe { new_discrete_states::<M>(c, &mut info) };
    if status <= FMI3_WARNING {
        // SAFETY: the importer's non-NULL variables (checked above).
        unsafe {
            *discrete_states_need_update = info.new_discrete_states_needed != FMI2_FALSE;
            *terminate_simulation = info.terminate_simulation != FMI2_FALSE;
            *nominals_changed = info.nominals_of_continuous_states_changed != FMI2_FALSE;
            *values_changed = info.values_of_continuous_states_changed != FMI2_FALSE;
            *next_event_time_defined = info.next_event_time_defined != FMI2_FALSE;
            *next_event_time = info.next_event_time;
        }
    }
    status
}

/// # Safety
/// FMI 3.0 fmi3EnterStepMode: from Event Mode back to Step Mode (a
/// co-simulation instance created with eventModeUsed; the table refuses it
/// elsewhere).
pub unsafe fn enter_step_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        inst.state = State::StepComplete;
        inst.log_event(&format!("fmi3EnterStepMode at t = {} s", inst.time));
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi3InstantiateCoSimulation returned; `call` checks it.
    unsafe { call::<M>(c, Function::EnterStepMode, body) }
}

/// # Safety
/// FMI 3.0 fmi3CompletedIntegratorStep.
pub unsafe fn completed_integrator_step3<M: Model>(
    c: Fmi3Instance,
    no_set_fmu_state_prior: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    let outputs = [
        (enter_event_mode.is_null(), "enterEventMode"),
        (terminate_simulation.is_null(), "terminateSimulation"),
    ];
    let function = Function::CompletedIntegratorStep;
    // SAFETY: the importer's instance.
    if let Some(status) = unsafe { outputs_given::<M>(c, function, &outputs) } {
        return status;
    }
    let (mut enter, mut terminate) = (FMI2_FALSE, FMI2_FALSE);
    let no_prior = if no_set_fmu_state_prior {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    };
    // SAFETY: the importer's instance; the flags are ours.
    let status = unsafe { completed_integrator_step::<M>(c, no_prior, &mut enter, &mut terminate) };
    if status <= FMI3_WARNING {
        // SAFETY: the importer's non-NULL variables (checked above).
        unsafe {
            *enter_event_mode = enter != FMI2_FALSE;
            *terminate_simulation = terminate != FMI2_FALSE;
        }
    }
    status
}

/// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
unsafe fn get_count<M: Model>(
    c: Fmi3Instance,
    function: Function,
    n: *mut usize,
    count: impl FnOnce(&FmuStatics) -> usize,
) -> Fmi3Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        if n.is_null() {
            return Err(Refused("the count's pointer is NULL".into()));
        }
        // SAFETY: the importer's non-NULL variable (checked above).
        unsafe { *n = count(&inst.statics) };
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi3Instantiate* returned; `call` checks it.
    unsafe { call::<M>(c, function, body) }
}

/// # Safety
/// FMI 3.0 fmi3GetNumberOfContinuousStates.
pub unsafe fn get_number_of_continuous_states<M: Model>(
    c: Fmi3Instance,
    n: *mut usize,
) -> Fmi3Status {
    // SAFETY: the importer's pointers go on unchanged.
    unsafe {
        get_count::<M>(c, Function::GetNumberOfContinuousStates, n, |s| {
            s.state_count
        })
    }
}

/// # Safety
/// FMI 3.0 fmi3GetNumberOfEventIndicators.
pub unsafe fn get_number_of_event_indicators<M: Model>(
    c: Fmi3Instance,
    n: *mut usize,
) -> Fmi3Status {
    // SAFETY: the importer's pointers go on unchanged.
    unsafe {
        get_count::<M>(c, Function::GetNumberOfEventIndicators, n, |s| {
            s.event_indicator_count
        })
    }
}
