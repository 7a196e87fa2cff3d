//! The FMI 2.0 functions, generic over the model. `export_fmu!` forwards
//! each exported C symbol to the function of the same name here.
//!
//! Every function: catches panics, checks the instance pointer, the call
//! sequence and every argument, and logs why it refused a call.

use crate::calls::{Function, Interface};
use crate::ffi::*;
use crate::fmu_state::{STATE_BOX_MAGIC, Snapshot, StateBox};
use crate::instance::{FmuStatics, Instance, Logger, MAGIC, State, VarSlot};
use crate::model::Model;
use model_description::{Causality, ScalarType, ValueType, Variable};
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use CallError::{Discarded, Failed, NotFinite, Refused};

mod derivatives;
mod fmi3;
mod lifecycle;
mod model_exchange;
mod set_values;
mod state;
mod step;
mod texts;
mod values;

pub use derivatives::*;
pub use fmi3::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use set_values::*;
pub use state::*;
pub use step::*;
pub use texts::*;
pub use values::*;

pub(crate) enum CallError {
    /// The call was refused: fmi2Error, nothing changed.
    Refused(String),
    /// The model failed: fmi2Error and the instance enters the error state.
    Failed(String),
    /// A value the call would return is not a finite number (a function of
    /// the model outside its domain): nothing is handed out and nothing
    /// changed. In Model Exchange's Event and Continuous-Time Mode this is
    /// fmi2Discard, so a solver can retry with a smaller step (FMI 2.0 2.1.3,
    /// FMI 3.0 2.2.3); elsewhere fmi2Error.
    NotFinite(String),
    /// The model discarded the call ([`Model::error_was_discard`]):
    /// fmi2Discard, the instance keeps its state.
    Discarded(String),
}

/// Sends what the model asked to log during the call to the importer's
/// logger (a warning makes an OK call fmi2Warning), and turns a model
/// error the model calls a Discard into one.
fn with_model_report<M: Model>(inst: &mut Instance<M>, result: CallResult) -> CallResult {
    let mut messages = Vec::new();
    inst.model.drain_log(&mut |m| messages.push(m));
    let mut warned = false;
    for m in &messages {
        inst.log(m.category.status(), m.category, &m.text);
        warned |= m.category == crate::instance::Category::Warning;
    }
    match result {
        Ok(FMI2_OK) if warned => Ok(FMI2_WARNING),
        Err(Failed(msg) | Refused(msg)) if inst.model.error_was_discard() => Err(Discarded(msg)),
        other => other,
    }
}

/// Refuses `values` if one is not a finite number, naming it by `name_of`
/// (its position in `values`).
fn all_finite(values: &[f64], name_of: impl Fn(usize) -> String) -> Result<(), CallError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(NotFinite(format!(
            "{} is {}, not a finite number (nothing is returned)",
            name_of(k),
            values[k]
        ))),
    }
}

/// The values the get functions hand out; only reals can be non-finite.
pub(crate) trait Transferred: Copy + std::fmt::Display {
    fn is_finite_value(&self) -> bool {
        true
    }
}

impl Transferred for f64 {
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
}
impl Transferred for f32 {
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
}
impl Transferred for i8 {}
impl Transferred for u8 {}
impl Transferred for i16 {}
impl Transferred for u16 {}
impl Transferred for i32 {}
impl Transferred for u32 {}
impl Transferred for i64 {}
impl Transferred for u64 {}
impl Transferred for bool {}

pub(crate) type CallResult = Result<Fmi2Status, CallError>;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c`, turning refusals, failures and panics
/// into fmi2Error with a log message that names the function.
unsafe fn call<M: Model>(
    c: Fmi2Component,
    function: Function,
    f: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi2Status {
    if c.is_null() {
        // No instance, hence no logger to tell.
        return FMI2_ERROR;
    }
    let instance = c as *mut Instance<M>;
    // SAFETY: c is non-NULL and, per the standard, was returned by
    // fmi2Instantiate; the magic number catches most pointers that were not.
    if unsafe { (*instance).magic } != MAGIC {
        return FMI2_ERROR;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the magic number was checked above; FMI 2.0 forbids concurrent calls on one instance, so this is the only reference.
        let inst = unsafe { &mut *instance };
        // The calling sequence first, from the one table (calls.rs).
        let result = match function.refusal(inst.interface, inst.event_mode_used, inst.state) {
            Some(why) => Err(Refused(why)),
            None => f(inst),
        };
        with_model_report(inst, result)
    }));
    // The usual case returns at once; only the way out of a refusal, a failure
    // or a panic needs the logger (and its own panic guard).
    let result = match result {
        Ok(Ok(status)) => return status,
        other => other,
    };
    // SAFETY: as above; the closure that borrowed it has returned.
    let inst = unsafe { &mut *instance };
    let function = function.name();
    let outcome = catch_unwind(AssertUnwindSafe(|| match result {
        Ok(Ok(status)) => status,
        Ok(Err(Refused(msg))) => {
            inst.log_error(&format!("{function}: {msg}"));
            FMI2_ERROR
        }
        Ok(Err(NotFinite(msg)))
            if inst.interface == Interface::ModelExchange
                && matches!(inst.state, State::EventMode | State::ContinuousTimeMode) =>
        {
            inst.log_discard(&format!("{function}: {msg}"));
            FMI2_DISCARD
        }
        Ok(Err(NotFinite(msg))) => {
            inst.log_error(&format!("{function}: {msg}"));
            FMI2_ERROR
        }
        Ok(Err(Discarded(msg))) => {
            inst.log_discard(&format!("{function}: {msg}"));
            FMI2_DISCARD
        }
        Ok(Err(Failed(msg))) => {
            inst.state = State::Error;
            inst.log_error(&format!("{function}: {msg}; the instance is now in the error state (fmi2Reset or fmi2FreeInstance)"));
            FMI2_ERROR
        }
        Err(p) => {
            inst.state = State::Error;
            inst.log_error(&format!(
                "{function}: internal error ({}); the instance is now in the error state (fmi2Reset or fmi2FreeInstance)",
                panic_text(p.as_ref())
            ));
            FMI2_ERROR
        }
    }));
    outcome.unwrap_or(FMI2_ERROR)
}

/// A pointer-returning helper symbol that must not unwind either.
pub fn guarded_ptr(f: impl FnOnce() -> *const c_char) -> *const c_char {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(std::ptr::null())
}

/// A C array as a slice. NULL is accepted only with length 0, and a length
/// of 0 never touches the pointer (from_raw_parts(NULL, 0) would be UB).
unsafe fn slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], CallError> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Refused(format!("{what} is NULL but the length is {len}")));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Refused(format!("length {len} of {what} is impossible")));
    }
    // SAFETY: non-NULL, length in range (checked above), and the importer passes arrays as long as the lengths it gives (FMI 2.0).
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize, what: &str) -> Result<&'a mut [T], CallError> {
    // SAFETY: the same contract as `slice`.
    let s = unsafe { slice(ptr as *const T, len, what)? };
    // SAFETY: the importer's output array, checked by `slice`; nothing else borrows it during the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(s.as_ptr() as *mut T, s.len()) })
}

/// The FMI 3.0 variable types (FMI 3.0 2.4.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

/// The type a get or set function transfers, in its standard's terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Expected {
    Fmi2(ScalarType),
    Fmi3(Fmi3Type),
}

impl From<ScalarType> for Expected {
    fn from(t: ScalarType) -> Self {
        Expected::Fmi2(t)
    }
}

/// The FMI 3.0 type that transfers values of type `t` (an enumeration: Int64).
fn fmi3_type(t: ValueType) -> Fmi3Type {
    match t {
        ValueType::Float64 => Fmi3Type::Float64,
        ValueType::Float32 => Fmi3Type::Float32,
        ValueType::Int8 => Fmi3Type::Int8,
        ValueType::UInt8 => Fmi3Type::UInt8,
        ValueType::Int16 => Fmi3Type::Int16,
        ValueType::UInt16 => Fmi3Type::UInt16,
        ValueType::Int32 => Fmi3Type::Int32,
        ValueType::UInt32 => Fmi3Type::UInt32,
        ValueType::Int64 | ValueType::Enumeration => Fmi3Type::Int64,
        ValueType::UInt64 => Fmi3Type::UInt64,
        ValueType::Boolean => Fmi3Type::Boolean,
        ValueType::String => Fmi3Type::String,
        ValueType::Binary => Fmi3Type::Binary,
    }
}

impl Expected {
    /// Whether the variable of `slot` is transferred by this type. FMI 2.0
    /// reads an enumeration as an Integer, FMI 3.0 as an Int64; FMI 2.0 has
    /// no FMI 3.0 type, array or structural parameter.
    #[inline]
    fn accepts(self, slot: &VarSlot) -> bool {
        match self {
            Expected::Fmi2(t) => slot.in_fmi2 && slot.scalar_type == t,
            Expected::Fmi3(t) => fmi3_type(slot.value_type) == t,
        }
    }

    /// The type of the variable of `slot` in the same standard, for messages.
    fn type_of(self, slot: &VarSlot) -> String {
        match self {
            Expected::Fmi2(_) if slot.array => {
                format!("{} array (FMI 3.0 only)", slot.value_type)
            }
            Expected::Fmi2(_) if !slot.in_fmi2 => format!("{} (FMI 3.0 only)", slot.value_type),
            Expected::Fmi2(_) => slot.scalar_type.to_string(),
            Expected::Fmi3(_) => match slot.value_type {
                ValueType::Enumeration => "Int64 (an enumeration)".into(),
                other => other.to_string(),
            },
        }
    }

    fn name(self) -> String {
        match self {
            Expected::Fmi2(t) => t.to_string(),
            Expected::Fmi3(t) => format!("{t:?}"),
        }
    }
}

fn variable<M: Model>(
    inst: &Instance<M>,
    vr: Fmi2ValueReference,
    expected: impl Into<Expected>,
) -> Result<&Variable, CallError> {
    let slot = variable_slot(&inst.statics, vr, expected)?;
    Ok(&inst.description().variables[slot.index])
}

/// The slot of value reference `vr` in `statics`, if it is a variable of type `expected`.
#[inline]
fn variable_slot(
    statics: &FmuStatics,
    vr: Fmi2ValueReference,
    expected: impl Into<Expected>,
) -> Result<&VarSlot, CallError> {
    let expected = expected.into();
    match statics.slots.get(vr as usize) {
        Some(Some(slot)) if expected.accepts(slot) => Ok(slot),
        _ => Err(not_a_variable_of_type(statics, vr, expected)),
    }
}

/// Why `vr` is no variable of type `expected`.
#[cold]
fn not_a_variable_of_type(
    statics: &FmuStatics,
    vr: Fmi2ValueReference,
    expected: Expected,
) -> CallError {
    let Some(Some(slot)) = statics.slots.get(vr as usize) else {
        return Refused(format!("unknown value reference {vr}"));
    };
    let v = &statics.description.variables[slot.index];
    let actual = expected.type_of(slot);
    let expected = expected.name();
    let article = |t: &str| {
        if t.starts_with(['I', 'U']) { "an" } else { "a" }
    };
    Refused(format!(
        "variable {} (value reference {vr}) is {} {actual}, not {} {expected}",
        v.name,
        article(&actual),
        article(&expected)
    ))
}

/// Whether the variable of `slot` may be set in the instance's current state.
#[inline]
fn check_settable<M: Model>(inst: &Instance<M>, slot: &VarSlot) -> Result<(), CallError> {
    if slot.settable_in & crate::calls::bit(inst.state) != 0 {
        Ok(())
    } else {
        Err(not_settable(
            inst,
            &inst.description().variables[slot.index],
        ))
    }
}

/// Why `v` cannot be set in the instance's current state.
#[cold]
fn not_settable<M: Model>(inst: &Instance<M>, v: &Variable) -> CallError {
    let why = match (v.causality, inst.state) {
        (Causality::Output, _) => "it is an output, computed by the FMU".to_owned(),
        (Causality::Parameter, State::StepComplete) => format!(
            "it is a {} parameter, which can only be set before fmi2ExitInitializationMode",
            format!("{:?}", v.variability).to_lowercase()
        ),
        (Causality::Input, State::ContinuousTimeMode) => format!(
            "it is a {} input, which can be set in Continuous-Time Mode only if continuous (enter Event Mode first)",
            format!("{:?}", v.variability).to_lowercase()
        ),
        _ => format!("it cannot be set in state {:?}", inst.state),
    };
    Refused(format!(
        "cannot set {} (value reference {}): {why}",
        v.name, v.value_reference
    ))
}

/// "name = value, ..." for a call trace.
fn named_values<M: Model, T: std::fmt::Display>(
    inst: &Instance<M>,
    vrs: &[Fmi2ValueReference],
    values: &[T],
) -> String {
    vrs.iter()
        .zip(values)
        .map(|(&r, v)| {
            let name = match inst.statics.slots.get(r as usize) {
                Some(Some(slot)) => inst.description().variables[slot.index].name.as_str(),
                _ => "?",
            };
            format!("{name} = {v}")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Brings outputs up to date before they are read: in Initialization Mode
/// from the knowns as they are (an error refuses the read), between steps
/// after an input changed.
fn refresh_outputs<M: Model>(inst: &mut Instance<M>) -> Result<(), CallError> {
    if !inst.outputs_stale {
        return Ok(());
    }
    match inst.state {
        State::InitializationMode => {
            inst.model.initial_outputs(&mut inst.values).map_err(|e| {
                Refused(format!(
                    "the outputs cannot be computed in initialization mode: {e}"
                ))
            })?;
        }
        State::StepComplete | State::EventMode | State::ContinuousTimeMode => {
            inst.model.update_outputs(&mut inst.values)
        }
        _ => return Ok(()),
    }
    inst.outputs_stale = false;
    Ok(())
}

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}
