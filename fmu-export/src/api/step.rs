//! fmi2DoStep and the status queries.

use super::*;

/// # Safety
/// FMI 2.0 fmi2DoStep.
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    t: Fmi2Real,
    h: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult { step(inst, t, h) };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, Function::DoStep, body) }
}

/// One communication step from `t` by `h` (fmi2DoStep, fmi3DoStep).
pub(crate) fn step<M: Model>(inst: &mut Instance<M>, t: f64, h: f64) -> CallResult {
    {
        if !(h.is_finite() && h > 0.0) {
            return Err(Refused(format!(
                "communicationStepSize = {h} s refused: it must be a positive finite number"
            )));
        }
        // Masters compute t as n*h or by summing h: allow rounding, no more.
        let tolerance = 1e-9 * inst.time.abs().max(1.0);
        if !t.is_finite() || (t - inst.time).abs() > tolerance {
            return Err(Refused(format!(
                "currentCommunicationPoint = {t} s is not the current time {} s of this instance",
                inst.time
            )));
        }
        if let Some(stop) = inst.stop_time
            && t + h > stop + 1e-9 * stop.abs().max(1.0)
        {
            return Err(Refused(format!(
                "a step to {} s would pass the stopTime {stop} s given to fmi2SetupExperiment",
                t + h
            )));
        }
        inst.log_call(|| format!("fmi2DoStep(t = {t} s, h = {h} s)"));
        inst.model
            .do_step(&mut inst.values, t, h)
            .map_err(|e| Failed(format!("step from {t} s by {h} s failed: {e}")))?;
        inst.outputs_stale = false;
        if let Some(end) = inst.model.terminated_at() {
            // The model ended the simulation inside the step (FMI 2.0 4.2.3:
            // fmi2Discard, then fmi2Terminated and fmi2LastSuccessfulTime).
            inst.time = end;
            inst.terminated = true;
            inst.log_discard(&format!(
                "fmi2DoStep from {t} s by {h} s: the model ended the simulation at t = {end} s (terminateSimulation)"
            ));
            return Ok(FMI2_DISCARD);
        }
        inst.time = t + h;
        Ok(FMI2_OK)
    }
}

fn status_kind_name(kind: Fmi2StatusKind) -> String {
    match kind {
        FMI2_DO_STEP_STATUS => "fmi2DoStepStatus".into(),
        FMI2_PENDING_STATUS => "fmi2PendingStatus".into(),
        FMI2_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime".into(),
        FMI2_TERMINATED => "fmi2Terminated".into(),
        other => format!("unknown status kind {other}"),
    }
}

enum StatusValue {
    Real(f64),
    Boolean(bool),
    /// Not available: fmi2Discard, as the standard prescribes.
    Unavailable(&'static str),
}

fn status_value<M: Model>(
    inst: &Instance<M>,
    kind: Fmi2StatusKind,
) -> Result<StatusValue, CallError> {
    Ok(match kind {
        FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS => StatusValue::Unavailable(
            "no asynchronous fmi2DoStep is pending: this FMU never returns fmi2Pending",
        ),
        FMI2_LAST_SUCCESSFUL_TIME => StatusValue::Real(inst.time),
        FMI2_TERMINATED => StatusValue::Boolean(inst.terminated),
        other => return Err(Refused(status_kind_name(other))),
    })
}

/// The fmi2Get*Status functions. A status kind the FMU cannot answer through
/// this function (no asynchronous step is ever pending; a kind of another
/// type) is fmi2Discard with a message, as section 4.2.3 says; only a value
/// that is no status kind at all is an error.
unsafe fn get_status_as<M: Model, T>(
    c: Fmi2Component,
    function: Function,
    kind: Fmi2StatusKind,
    value: *mut T,
    pick: impl Fn(StatusValue) -> Option<T>,
) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        let name = function.name();
        if value.is_null() {
            return Err(Refused("value is NULL".into()));
        }
        let answer = match status_value(inst, kind)? {
            StatusValue::Unavailable(why) => Err(why.to_owned()),
            v => pick(v).ok_or_else(|| {
                format!(
                    "{} is not of the type {name} returns",
                    status_kind_name(kind)
                )
            }),
        };
        match answer {
            Ok(x) => {
                // SAFETY: the importer's non-NULL variable (checked above).
                unsafe { *value = x };
                inst.log_call(|| format!("{name}({})", status_kind_name(kind)));
                Ok(FMI2_OK)
            }
            Err(why) => {
                inst.log_discard(&format!("{name}({}): {why}", status_kind_name(kind)));
                Ok(FMI2_DISCARD)
            }
        }
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, function, body) }
}

/// # Safety
/// FMI 2.0 fmi2GetStatus.
pub unsafe fn get_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; get_status_as checks them.
    unsafe {
        // No status kind answers with a status: fmi2DoStepStatus is unavailable.
        get_status_as::<M, Fmi2Status>(c, Function::GetStatus, kind, value, |_| None)
    }
}

/// # Safety
/// FMI 2.0 fmi2GetRealStatus.
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; get_status_as checks them.
    unsafe {
        get_status_as::<M, Fmi2Real>(c, Function::GetRealStatus, kind, value, |v| match v {
            StatusValue::Real(x) => Some(x),
            _ => None,
        })
    }
}

/// # Safety
/// FMI 2.0 fmi2GetIntegerStatus.
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; get_status_as checks them.
    unsafe { get_status_as::<M, Fmi2Integer>(c, Function::GetIntegerStatus, kind, value, |_| None) }
}

/// # Safety
/// FMI 2.0 fmi2GetBooleanStatus.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; get_status_as checks them.
    unsafe {
        get_status_as::<M, Fmi2Boolean>(c, Function::GetBooleanStatus, kind, value, |v| match v {
            StatusValue::Boolean(b) => Some(if b { FMI2_TRUE } else { FMI2_FALSE }),
            _ => None,
        })
    }
}

/// # Safety
/// FMI 2.0 fmi2GetStringStatus.
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; get_status_as checks them.
    unsafe { get_status_as::<M, Fmi2String>(c, Function::GetStringStatus, kind, value, |_| None) }
}
