//! Cells of the calling-sequence table checked against the standard's text.

use super::drain::*;
use crate::State;
use crate::api;
use crate::calls::{Function, Interface, bit};
use crate::ffi::*;

/// FMI 2.0 3.2.3 (the table of Model Exchange's calling sequence) and FMI
/// 3.0 3.2.1: in Continuous-Time Mode only continuous Real inputs can be
/// set; fmi2SetInteger, fmi2SetBoolean and fmi2SetString have no cell
/// there (their variables are discrete and change at events only).
#[test]
fn discrete_setters_have_no_cell_in_continuous_time_mode() {
    let continuous_time = bit(State::ContinuousTimeMode);
    let event = bit(State::EventMode);
    for f in [
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
        Function::SetInt64,
    ] {
        let mask = f.allowed(Interface::ModelExchange);
        assert_eq!(mask & continuous_time, 0, "{f:?} in Continuous-Time Mode");
        assert_ne!(mask & event, 0, "{f:?} in Event Mode");
    }
    assert_ne!(
        Function::SetReal.allowed(Interface::ModelExchange) & continuous_time,
        0
    );
}

/// The same rule per variable: a discrete Real input is set in Event Mode
/// and refused, with a message, in Continuous-Time Mode; a continuous one
/// is set in both.
#[test]
fn a_discrete_real_input_is_refused_in_continuous_time_mode() {
    let log = Log::default();
    let c = instance(true, &log);
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        // Event Mode after initialization (FMI 3.0 Model Exchange).
        assert_eq!(set(c, THRESHOLD, 0.5), FMI2_OK);
        to_continuous_time_mode(c);
        assert_eq!(set(c, U, 2.0), FMI2_OK);
        assert_eq!(set(c, THRESHOLD, 0.7), FMI2_ERROR);
        let (_, message) = last_message(&log);
        assert!(
            message.contains("cannot set threshold (value reference 4)"),
            "{message}"
        );
        assert!(
            message.contains(
                "discrete input, which can be set in Continuous-Time Mode only if continuous"
            ),
            "{message}"
        );
        // An Integer setter is refused by the table itself, even with no value.
        let vr = 0u32;
        let none = 0i32;
        assert_eq!(
            api::set_integer::<SquareRootDrain>(c, &vr, 0, &none),
            FMI2_ERROR
        );
        assert_eq!(api::enter_event_mode::<SquareRootDrain>(c), FMI2_OK);
        assert_eq!(set(c, THRESHOLD, 0.7), FMI2_OK);
        assert_eq!(get(c, THRESHOLD), (FMI2_OK, 0.7));
        api::free_instance::<SquareRootDrain>(c);
    }
}

/// loggingOn at instantiation switches on the events (logEvents) but not
/// the trace of every call (logAll), which a master names in
/// fmi2SetDebugLogging (masters that log by default would print a line per
/// call); nCategories = 0 switches on every category, the trace included.
#[test]
fn logging_on_logs_events_and_the_trace_only_when_asked() {
    let log = Log::default();
    let c = instance(false, &log);
    let traced = |log: &Log| {
        log.lock()
            .unwrap()
            .iter()
            .any(|(_, m)| m.contains("fmi3GetFloat64(y = "))
    };
    assert!(
        log.lock()
            .unwrap()
            .iter()
            .any(|(_, m)| m.contains("EnterInitializationMode")),
        "the events are logged: {:?}",
        log.lock().unwrap()
    );
    assert_eq!(get(c, Y).0, FMI2_OK);
    assert!(!traced(&log), "no call trace without logAll");
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        assert_eq!(
            api::set_debug_logging::<SquareRootDrain>(c, FMI2_TRUE, 0, std::ptr::null()),
            FMI2_OK
        );
    }
    assert_eq!(get(c, Y).0, FMI2_OK);
    assert!(traced(&log), "every category on: the call trace too");
    // SAFETY: the FMU's own entry point.
    unsafe { api::free_instance::<SquareRootDrain>(c) };
}

#[test]
fn event_mode_is_refused_where_the_description_declares_no_event_mode() {
    use crate::Model;
    assert!(!SquareRootDrain::description().capabilities.has_event_mode);
    let statics = crate::FmuStatics::shared::<SquareRootDrain>();
    let token = std::ffi::CString::new(statics.guid.clone()).unwrap();
    let log = Log::default();
    let instantiate = |event_mode_used: bool| {
        // SAFETY: the FMU's own entry point, called as an importer would, with valid pointers.
        unsafe {
            api::instantiate_co_simulation::<SquareRootDrain>(
                c"drain".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                true,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                &log as *const Log as *mut std::ffi::c_void,
                Some(super::drain::record),
                None,
            )
        }
    };
    assert!(
        instantiate(true).is_null(),
        "FMI 3.0 4.1.2: hasEventMode = false"
    );
    let (status, message) = super::drain::last_message(&log);
    assert_eq!(status, FMI2_ERROR);
    assert!(message.contains("hasEventMode = false"), "{message}");
    let c = instantiate(false);
    assert!(!c.is_null());
    // SAFETY: the instance made above, freed once.
    unsafe { api::free_instance::<SquareRootDrain>(c) };
}
