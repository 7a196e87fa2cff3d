//! Instantiation, initialization, termination, reset, logging.

use super::*;

/// # Safety
/// The arguments follow fmi2Instantiate of the FMI 2.0 standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // Copied: the importer may free its struct after this call.
    // SAFETY: `functions` is non-NULL (checked above) and points to the importer's callbacks (FMI 2.0).
    let callbacks = unsafe { *functions };
    let interface = |statics: &FmuStatics| {
        let model_exchange = statics.description.capabilities.model_exchange;
        match fmu_type {
            FMI2_CO_SIMULATION => Ok(Interface::CoSimulation),
            FMI2_MODEL_EXCHANGE if model_exchange => Ok(Interface::ModelExchange),
            _ if model_exchange => Err(format!(
                "fmuType {fmu_type} is not an interface of this FMU: fmi2ModelExchange = 0 or fmi2CoSimulation = 1"
            )),
            _ => Err(format!(
                "fmuType {fmu_type} is not supported: this FMU provides Co-Simulation (fmi2CoSimulation = 1) only"
            )),
        }
    };
    // SAFETY: the importer's arguments (FMI 2.0), checked by `create`.
    unsafe {
        create::<M>(
            Request {
                function: "fmi2Instantiate",
                name,
                token: guid,
                token_name: "fmuGUID",
                environment: callbacks.component_environment,
                logger: callbacks.logger.map(Logger::Fmi2),
                logging_on: logging_on != FMI2_FALSE,
                event_mode_used: false,
                // A non-NULL fmuResourceLocation is a C string (FMI 2.0 2.1.6).
                resources: c_text(resource_location)
                    .and_then(|uri| crate::resources::path_from_file_uri(&uri).ok()),
            },
            interface,
        )
    }
}

/// What an importer asks of fmi2Instantiate or fmi3Instantiate*.
pub(crate) struct Request {
    pub function: &'static str,
    pub name: Fmi2String,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0): the same text.
    pub token: Fmi2String,
    pub token_name: &'static str,
    pub environment: *mut std::ffi::c_void,
    pub logger: Option<Logger>,
    pub logging_on: bool,
    /// FMI 3.0 Co-Simulation's eventModeUsed (false elsewhere).
    pub event_mode_used: bool,
    /// The unpacked resources folder, if the importer named one that is a
    /// local path (an FMI 2.0 URI of another scheme gives none).
    pub resources: Option<std::path::PathBuf>,
}

/// The text of a C string, None for NULL.
///
/// # Safety
/// `text` is NULL or a C string.
pub(crate) unsafe fn c_text(text: *const c_char) -> Option<String> {
    (!text.is_null()).then(|| {
        // SAFETY: non-NULL, so a C string by the caller's contract.
        unsafe { CStr::from_ptr(text) }
            .to_string_lossy()
            .into_owned()
    })
}

/// Sends an error to the importer's logger before there is an instance.
fn log_refusal(request: &Request, instance_name: &CStr, message: &str) {
    let text = CString::new(format!("{}: {message}", request.function).replace('\0', " "))
        .expect("no NUL");
    match request.logger {
        // SAFETY: the importer's logger, called as fmi2CallbackLogger with a "%s" format and one C string.
        Some(Logger::Fmi2(logger)) => unsafe {
            logger(
                request.environment,
                instance_name.as_ptr(),
                FMI2_ERROR,
                c"logStatusError".as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        },
        // SAFETY: the importer's fmi3LogMessageCallback with C strings alive until it returns.
        Some(Logger::Fmi3(log_message)) => unsafe {
            log_message(
                request.environment,
                FMI2_ERROR,
                c"logStatusError".as_ptr(),
                text.as_ptr(),
            )
        },
        None => {}
    }
}

/// An instance for `request` (both standards): the name and token checked,
/// the interface chosen by `interface` from the FMU's table; NULL, with a
/// message, if any of them is refused.
///
/// # Safety
/// `request.name` and `request.token` are NULL or C strings.
pub(crate) unsafe fn create<M: Model>(
    request: Request,
    interface: impl FnOnce(&FmuStatics) -> Result<Interface, String>,
) -> Fmi2Component {
    let build = || -> Fmi2Component {
        let name_c: Option<CString> =
            // SAFETY: a non-NULL instanceName is a C string (FMI 2.0, FMI 3.0).
            (!request.name.is_null()).then(|| unsafe { CStr::from_ptr(request.name) }.to_owned());
        let refuse = |msg: &str| -> Fmi2Component {
            let instance_name = name_c.clone().unwrap_or_else(|| c"?".to_owned());
            log_refusal(&request, &instance_name, msg);
            std::ptr::null_mut()
        };
        let Some(name_c) = name_c.clone().filter(|n| !n.as_bytes().is_empty()) else {
            return refuse("instanceName must be a non-empty string");
        };
        let statics = FmuStatics::shared::<M>();
        let interface = match interface(&statics) {
            Ok(interface) => interface,
            Err(why) => return refuse(&why),
        };
        let token_name = request.token_name;
        if request.token.is_null() {
            return refuse(&format!("{token_name} is NULL; expected {}", statics.guid));
        }
        // SAFETY: a non-NULL token is a C string (FMI 2.0, FMI 3.0).
        let given = unsafe { CStr::from_ptr(request.token) }.to_string_lossy();
        if given != statics.guid {
            return refuse(&format!(
                "{token_name} {given} does not match this binary's {}: the modelDescription.xml belongs to another build of the FMU",
                statics.guid
            ));
        }
        let mut inst = Instance::<M>::new(
            statics.clone(),
            interface,
            name_c,
            request.environment,
            request.logger,
            request.logging_on,
            request.resources.clone(),
        );
        inst.event_mode_used = request.event_mode_used && interface == Interface::CoSimulation;
        inst.log_event(&format!(
            "fmi2Instantiate: instance of {} created for {interface:?}",
            statics.description.model_identifier
        ));
        let c = Box::into_raw(Box::new(inst)) as Fmi2Component;
        crate::instance::register_live(c);
        c
    };
    catch_unwind(AssertUnwindSafe(build)).unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or was returned by fmi2Instantiate and not freed yet.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // A pointer that is not a live instance of this library (freed
        // already, or never returned by it) is ignored without a read.
        if !crate::instance::unregister_live(c) {
            return;
        }
        let instance = c as *mut Instance<M>;
        // SAFETY: `c` is a live instance of this library (listed by fmi2Instantiate, unlisted just now, so no other fmi2FreeInstance reaches it).
        unsafe { (*instance).log_event("fmi2FreeInstance") };
        // SAFETY: as above; clearing the magic makes the other entry points refuse a stale pointer while its memory is not reused.
        unsafe { (*instance).magic = 0 };
        // SAFETY: made by Box::into_raw in fmi2Instantiate and unlisted above, so freed exactly once.
        drop(unsafe { Box::from_raw(instance) });
        FmuStatics::release_unused();
    }));
}

/// # Safety
/// FMI 2.0 fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        // SAFETY: the importer passes arrays as long as the lengths it gives (FMI 2.0);
        // `slice` refuses NULL with a length.
        let ptrs = unsafe { slice(categories, n, "categories") }?;
        let mut names = Vec::with_capacity(n);
        for (i, &p) in ptrs.iter().enumerate() {
            if p.is_null() {
                return Err(Refused(format!("categories[{i}] is NULL")));
            }
            // SAFETY: a non-NULL C string of the importer's categories array (FMI 2.0).
            names.push(unsafe { CStr::from_ptr(p) });
        }
        inst.set_debug_logging(on != FMI2_FALSE, &names)
            .map_err(Refused)?;
        inst.log_call(|| {
            format!(
                "fmi2SetDebugLogging(loggingOn = {}, categories = {names:?})",
                on != FMI2_FALSE
            )
        });
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::SetDebugLogging, body) }
}

/// The experiment of fmi2SetupExperiment (fmi3EnterInitializationMode's
/// arguments): the start time and, if defined, the stop time.
pub(crate) fn setup<M: Model>(
    inst: &mut Instance<M>,
    tolerance: f64,
    start: f64,
    stop: Option<f64>,
) -> CallResult {
    if !start.is_finite() {
        return Err(Refused(format!(
            "startTime = {start} is not a finite number"
        )));
    }
    if let Some(stop) = stop
        && (!stop.is_finite() || stop < start)
    {
        return Err(Refused(format!(
            "stopTime = {stop} must be a finite number not below startTime = {start}"
        )));
    }
    inst.log_call(|| {
        format!("fmi2SetupExperiment(tolerance = {tolerance}, start = {start}, stop = {stop:?})")
    });
    inst.start_time = start;
    inst.time = start;
    inst.stop_time = stop;
    Ok(FMI2_OK)
}

/// Into Initialization Mode (fmi2EnterInitializationMode, and the second
/// half of fmi3EnterInitializationMode).
pub(crate) fn enter_initialization<M: Model>(inst: &mut Instance<M>) -> CallResult {
    inst.state = State::InitializationMode;
    inst.outputs_stale = true;
    inst.log_event("fmi2EnterInitializationMode");
    Ok(FMI2_OK)
}

/// # Safety
/// FMI 2.0 fmi2SetupExperiment.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start: Fmi2Real,
    stop_defined: Fmi2Boolean,
    stop: Fmi2Real,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        setup(
            inst,
            tolerance,
            start,
            (stop_defined != FMI2_FALSE).then_some(stop),
        )
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::SetupExperiment, body) }
}

/// # Safety
/// FMI 2.0 fmi2EnterInitializationMode.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult { enter_initialization(inst) };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::EnterInitializationMode, body) }
}

/// # Safety
/// FMI 2.0 fmi2ExitInitializationMode.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        let start = inst.start_time;
        // The outputs were computed from the present knowns in
        // Initialization Mode: what the model built for them can be reused.
        let prepared = !inst.outputs_stale;
        inst.model
            .initialize(&mut inst.values, start, prepared)
            .map_err(|e| {
                Refused(format!(
                    "parameters refused: {e}; the instance stays in initialization mode"
                ))
            })?;
        // Model Exchange continues in Event Mode (FMI 2.0 3.2.3), where the
        // importer calls fmi2NewDiscreteStates before integrating; so does
        // FMI 3.0 Co-Simulation with eventModeUsed (4.2), before
        // fmi3EnterStepMode.
        inst.state = match inst.interface {
            Interface::CoSimulation if !inst.event_mode_used => State::StepComplete,
            _ => State::EventMode,
        };
        inst.time = start;
        inst.outputs_stale = false;
        inst.log_event(&format!(
            "fmi2ExitInitializationMode: initialized at t = {start} s"
        ));
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::ExitInitializationMode, body) }
}

/// # Safety
/// FMI 2.0 fmi2Terminate.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        inst.state = State::Terminated;
        inst.log_event(&format!("fmi2Terminate at t = {} s", inst.time));
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::Terminate, body) }
}

/// # Safety
/// FMI 2.0 fmi2Reset.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        inst.reset();
        inst.log_event("fmi2Reset: back to the instantiated state");
        Ok(FMI2_OK)
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::Reset, body) }
}

/// Functions no state of an instance allows (fmi2CancelStep): the table
/// refuses them with a message.
///
/// # Safety
/// `c` is NULL or an instance.
pub unsafe fn not_callable<M: Model>(c: Fmi2Component, function: Function) -> Fmi2Status {
    let body = |_inst: &mut Instance<M>| -> CallResult {
        Err(Refused(format!(
            "{} is never callable here",
            function.name()
        )))
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, function, body) }
}
