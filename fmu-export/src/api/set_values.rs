//! The set side of fmi2Set* and fmi3Set*: which variables a call touches, the checks of every value
//! reference, type, state and range, and the copy into the instance.

use super::*;

/// What a checked set of values touches.
#[derive(Default, Clone, Copy)]
pub(crate) struct Touched {
    inputs: bool,
    parameters: bool,
}

/// Applies checked new values; a model that refuses a tunable-parameter
/// change gets the old values back.
pub(crate) fn apply<M: Model>(
    inst: &mut Instance<M>,
    touched: Touched,
    write: impl Fn(&mut crate::Values),
) -> CallResult {
    let parameters_changed =
        matches!(inst.state, State::StepComplete | State::EventMode) && touched.parameters;
    let before = parameters_changed.then(|| inst.values.clone());
    write(&mut inst.values);
    if let Some(before) = before
        && let Err(e) = inst.model.parameters_changed(&inst.values)
    {
        inst.values = before;
        return Err(Refused(format!("parameter change refused: {e}")));
    }
    if touched.inputs || parameters_changed || inst.state == State::InitializationMode {
        inst.outputs_stale = true;
    }
    Ok(FMI2_OK)
}

/// The fmi2Set* and fmi3Set* of numbers and Booleans: every value is
/// checked (type, whether it may be set now, the count, `check`) before any
/// is applied, so a refused call changes nothing. A value that `accepts`
/// passes needs no `check`. `write` stores one variable's elements. A call
/// of scalars only takes the short way, as in `get_values`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_values<M: Model, T: Copy + std::fmt::Display>(
    c: Fmi2Component,
    function: Function,
    expected: Expected,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const T,
    n_values: usize,
    accepts: impl Fn(&VarSlot, T) -> bool,
    check: impl Fn(&Variable, T) -> Result<(), String>,
    write: impl Fn(&mut crate::Values, Fmi2ValueReference, &[T]),
) -> Fmi2Status {
    let body = |inst: &mut Instance<M>| -> CallResult {
        // SAFETY: the importer passes arrays as long as the lengths it gives (FMI 2.0);
        // `slice` refuses NULL with a length.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        // SAFETY: as above, nValues long (FMI 3.0; FMI 2.0 passes n).
        let vals = unsafe { slice(value, n_values, "value") }?;
        if n_values == n && scalars_only(inst, expected) {
            set_scalars(inst, function, expected, vrs, vals, accepts, check, write)
        } else {
            set_elements(inst, function, expected, vrs, vals, accepts, check, write)
        }
    };
    // SAFETY: `c` is what fmi2Instantiate returned (the importer guarantees it, FMI 2.0);
    // `call` checks it for NULL and for our magic number before it touches it.
    unsafe { call::<M>(c, function, body) }
}

/// The slot of `vr` if it is a variable of type `expected` that may be set
/// now; notes in `touched` what it is.
#[inline(always)]
fn settable_slot<'a, M: Model>(
    inst: &'a Instance<M>,
    vr: Fmi2ValueReference,
    expected: Expected,
    touched: &mut Touched,
) -> Result<&'a VarSlot, CallError> {
    let slot = variable_slot(&inst.statics, vr, expected)?;
    check_settable(inst, slot)?;
    touched.inputs |= slot.causality == Causality::Input;
    touched.parameters |= slot.causality == Causality::Parameter;
    Ok(slot)
}

/// The set of one value per value reference.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn set_scalars<M: Model, T: Copy + std::fmt::Display>(
    inst: &mut Instance<M>,
    function: Function,
    expected: Expected,
    vrs: &[Fmi2ValueReference],
    vals: &[T],
    accepts: impl Fn(&VarSlot, T) -> bool,
    check: impl Fn(&Variable, T) -> Result<(), String>,
    write: impl Fn(&mut crate::Values, Fmi2ValueReference, &[T]),
) -> CallResult {
    let mut touched = Touched::default();
    for (&r, &x) in vrs.iter().zip(vals) {
        let slot = settable_slot(inst, r, expected, &mut touched)?;
        if !accepts(slot, x) {
            check(&inst.description().variables[slot.index], x).map_err(Refused)?;
        }
    }
    inst.log_call(|| format!("{}({})", function.name(), named_values(inst, vrs, vals)));
    apply(inst, touched, |values| {
        for (&r, x) in vrs.iter().zip(vals) {
            write(values, r, std::slice::from_ref(x));
        }
    })
}

/// The set of every element of every variable (FMI 3.0 2.2.6.2): one pass
/// over each variable's type, whether it may be set now, and its own values
/// (consumed in order, so a wrong count shows at the end).
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn set_elements<M: Model, T: Copy + std::fmt::Display>(
    inst: &mut Instance<M>,
    function: Function,
    expected: Expected,
    vrs: &[Fmi2ValueReference],
    vals: &[T],
    accepts: impl Fn(&VarSlot, T) -> bool,
    check: impl Fn(&Variable, T) -> Result<(), String>,
    write: impl Fn(&mut crate::Values, Fmi2ValueReference, &[T]),
) -> CallResult {
    let mut touched = Touched::default();
    let mut at = 0;
    for &r in vrs {
        let slot = settable_slot(inst, r, expected, &mut touched)?;
        for &x in vals.get(at..at + slot.elements).unwrap_or_default() {
            if !accepts(slot, x) {
                check(&inst.description().variables[slot.index], x).map_err(Refused)?;
            }
        }
        at += slot.elements;
    }
    check_count(vals.len(), vrs.len(), at)?;
    inst.log_call(|| format!("{}({})", function.name(), named_elements(inst, vrs, vals)));
    apply(inst, touched, |values| {
        let mut at = 0;
        for &r in vrs {
            let k = values.element_count(r);
            write(values, r, &vals[at..at + k]);
            at += k;
        }
    })
}

/// Checks the value references of a set call (type, settable now) and
/// counts their elements.
pub(crate) fn check_writes<M: Model>(
    inst: &Instance<M>,
    vrs: &[Fmi2ValueReference],
    expected: Expected,
) -> Result<(Touched, usize), CallError> {
    let mut touched = Touched::default();
    let mut elements = 0;
    for &r in vrs {
        let slot = settable_slot(inst, r, expected, &mut touched)?;
        elements += slot.elements;
    }
    Ok((touched, elements))
}

/// Copies `x` into the elements of `vr`.
pub(crate) fn copy_in<T: crate::Element + Copy>(
    values: &mut crate::Values,
    vr: Fmi2ValueReference,
    x: &[T],
) {
    match (values.slice_mut::<T>(vr), x) {
        // A scalar: one move, no memcpy call.
        ([o], [v]) => *o = *v,
        (own, x) => own.copy_from_slice(x),
    }
}

/// "name = value, name = [a, b], ..." for a call trace: each variable with
/// its elements.
pub(crate) fn named_elements<M: Model, T: std::fmt::Display>(
    inst: &Instance<M>,
    vrs: &[Fmi2ValueReference],
    values: &[T],
) -> String {
    let mut at = 0;
    let mut parts = Vec::with_capacity(vrs.len());
    for &r in vrs {
        let (name, k) = match inst.statics.slots.get(r as usize) {
            Some(Some(slot)) => (
                inst.description().variables[slot.index].name.as_str(),
                slot.elements,
            ),
            _ => ("?", 1),
        };
        let own = &values[at.min(values.len())..(at + k).min(values.len())];
        let text: Vec<String> = own.iter().map(|v| v.to_string()).collect();
        parts.push(match inst.statics.slots.get(r as usize) {
            Some(Some(slot)) if slot.array => format!("{name} = [{}]", text.join(", ")),
            _ => format!("{name} = {}", text.join(", ")),
        });
        at += k;
    }
    parts.join(", ")
}

/// # Safety
/// FMI 2.0 fmi2SetReal.
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // FMI 2.0 has no arrays: each value is one Real, written directly (one
    // move; `copy_in` costs fmi2SetReal 3 ns more, `mrf-tools bench`).
    // SAFETY: the importer's pointers go on unchanged; set_values checks them.
    unsafe {
        set_values::<M, f64>(
            c,
            Function::SetReal,
            ScalarType::Real.into(),
            vr,
            n,
            value,
            n,
            |slot, x| slot.accepts_real(x),
            |v, x| v.check_real(x),
            |values, r, x| values.set_real(r, x[0]),
        )
    }
}

/// fmi2SetReal and fmi3SetFloat64.
pub(crate) unsafe fn set_reals<M: Model>(
    c: Fmi2Component,
    expected: Expected,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const f64,
    n_values: usize,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; set_values checks them.
    unsafe {
        set_values::<M, f64>(
            c,
            Function::SetReal,
            expected,
            vr,
            n,
            value,
            n_values,
            |slot, x| slot.accepts_real(x),
            |v, x| v.check_real(x),
            copy_in,
        )
    }
}

/// # Safety
/// FMI 2.0 fmi2SetBoolean (any non-zero value is true).
pub unsafe fn set_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the importer's pointers go on unchanged; set_values checks them.
    unsafe {
        set_values::<M, Fmi2Boolean>(
            c,
            Function::SetBoolean,
            ScalarType::Boolean.into(),
            vr,
            n,
            value,
            n,
            |_, _| true,
            |_, _| Ok(()),
            |values, r, x| values.set_boolean(r, x[0] != FMI2_FALSE),
        )
    }
}
