//! The FMI 3.0 call-table probe: every Co-Simulation function the
//! description promises, in every state an importer can bring an instance
//! into without Event Mode (Instantiated, Initialization Mode, Step Mode,
//! Terminated), judged by the oracle's transcription of FMI 3.0's state
//! machines (`oracle::fmi3`). Refusing an allowed call is a violation,
//! accepting one the standard does not allow a robustness warning, a cell
//! the standard leaves open neither. Getters and setters are called with no
//! value references, so the rules on which variable may be set do not
//! apply; functions of other interfaces, and those the FMU must declare a
//! feature for (Configuration Mode, Clocks), are not called.

use super::oracle::{self, Interface, State, Verdict};
use super::{checker_limit, trace, Finding, Severity};
use crate::fmi3_api::{FmuState, Status};
use crate::importer3::{Fmu3, Instance3};
use anyhow::Result;
use std::ptr::{null, null_mut};

/// The probe's name.
pub const PROBE: &str = "fmi3-call-table";

const CS: Interface = Interface::CoSimulation {
    event_mode_used: false,
};

const STATES: [State; 4] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
];

/// The functions called, each with the capability flag of `<CoSimulation>`
/// that promises it ("" for none).
const FUNCTIONS: &[(&str, &str)] = &[
    ("fmi3SetDebugLogging", ""),
    ("fmi3EnterInitializationMode", ""),
    ("fmi3ExitInitializationMode", ""),
    ("fmi3Terminate", ""),
    ("fmi3Reset", ""),
    ("fmi3GetFloat64", ""),
    ("fmi3GetFloat32", ""),
    ("fmi3GetInt32", ""),
    ("fmi3GetInt64", ""),
    ("fmi3GetUInt8", ""),
    ("fmi3GetBoolean", ""),
    ("fmi3GetString", ""),
    ("fmi3GetBinary", ""),
    ("fmi3SetFloat64", ""),
    ("fmi3SetFloat32", ""),
    ("fmi3SetInt32", ""),
    ("fmi3SetInt64", ""),
    ("fmi3SetUInt8", ""),
    ("fmi3SetBoolean", ""),
    ("fmi3SetString", ""),
    ("fmi3SetBinary", ""),
    ("fmi3GetFMUState", "canGetAndSetFMUState"),
    ("fmi3SetFMUState", "canGetAndSetFMUState"),
    ("fmi3FreeFMUState", "canGetAndSetFMUState"),
    ("fmi3SerializedFMUStateSize", "canSerializeFMUState"),
    ("fmi3SerializeFMUState", "canSerializeFMUState"),
    ("fmi3DeserializeFMUState", "canSerializeFMUState"),
    (
        "fmi3GetDirectionalDerivative",
        "providesDirectionalDerivatives",
    ),
    ("fmi3GetAdjointDerivative", "providesAdjointDerivatives"),
    ("fmi3GetOutputDerivatives", "maxOutputDerivativeOrder"),
    ("fmi3EnterEventMode", ""),
    ("fmi3DoStep", ""),
];

/// Whether the description promises `flag` (a Boolean true, or an order
/// above 0).
fn promised(fmu: &Fmu3, flag: &str) -> bool {
    flag.is_empty()
        || fmu.description.flag(flag)
        || fmu
            .description
            .co_simulation
            .get(flag)
            .and_then(|v| v.parse::<u32>().ok())
            .is_some_and(|order| order > 0)
}

/// A Co-Simulation instance brought into `state` by allowed calls.
fn instance_in(fmu: &Fmu3, state: State) -> Result<Instance3<'_>> {
    trace("fmi3InstantiateCoSimulation");
    let mut s = fmu.instantiate_cs("table3")?;
    if state != State::Instantiated {
        trace("fmi3EnterInitializationMode");
        s.enter_initialization_mode(0.0, None)?;
    }
    if matches!(state, State::StepComplete | State::Terminated) {
        trace("fmi3ExitInitializationMode");
        s.exit_initialization_mode()?;
    }
    if state == State::Terminated {
        trace("fmi3Terminate");
        // SAFETY: our instance.
        let status = unsafe { (fmu.api.terminate)(s.c) };
        s.check("fmi3Terminate", status)?;
    }
    Ok(s)
}

/// Calls `function` on `s` with valid arguments (no value references).
fn call(s: &Instance3<'_>, function: &str) -> Result<Status> {
    let (api, c) = (&s.fmu.api, s.c);
    let vr: *const u32 = null();
    trace(function);
    let with_state = |body: &dyn Fn(FmuState) -> Status| -> Status {
        let mut state: FmuState = null_mut();
        // SAFETY: our instance; the state is freed here.
        unsafe {
            let got = (api.get_fmu_state)(c, &mut state);
            if got > fmu_ffi::fmi3::FMI3_WARNING {
                return got;
            }
            let status = body(state);
            (api.free_fmu_state)(c, &mut state);
            status
        }
    };
    let (mut f64s, mut sizes) = ([0.0f64; 1], [0usize; 1]);
    // SAFETY: our instance; every array has the length passed (0 values).
    Ok(unsafe {
        match function {
            "fmi3SetDebugLogging" => (api.set_debug_logging)(c, false, 0, null()),
            "fmi3EnterInitializationMode" => {
                (api.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => (api.exit_initialization_mode)(c),
            "fmi3Terminate" => (api.terminate)(c),
            "fmi3Reset" => (api.reset)(c),
            "fmi3GetFloat64" => (api.get_float64)(c, vr, 0, f64s.as_mut_ptr(), 0),
            "fmi3GetFloat32" => (api.get_float32)(c, vr, 0, null_mut(), 0),
            "fmi3GetInt32" => (api.get_int32)(c, vr, 0, null_mut(), 0),
            "fmi3GetInt64" => (api.get_int64)(c, vr, 0, null_mut(), 0),
            "fmi3GetUInt8" => (api.get_uint8)(c, vr, 0, null_mut(), 0),
            "fmi3GetBoolean" => (api.get_boolean)(c, vr, 0, null_mut(), 0),
            "fmi3GetString" => (api.get_string)(c, vr, 0, null_mut(), 0),
            "fmi3GetBinary" => (api.get_binary)(c, vr, 0, sizes.as_mut_ptr(), null_mut(), 0),
            "fmi3SetFloat64" => (api.set_float64)(c, vr, 0, f64s.as_ptr(), 0),
            "fmi3SetFloat32" => (api.set_float32)(c, vr, 0, null(), 0),
            "fmi3SetInt32" => (api.set_int32)(c, vr, 0, null(), 0),
            "fmi3SetInt64" => (api.set_int64)(c, vr, 0, null(), 0),
            "fmi3SetUInt8" => (api.set_uint8)(c, vr, 0, null(), 0),
            "fmi3SetBoolean" => (api.set_boolean)(c, vr, 0, null(), 0),
            "fmi3SetString" => (api.set_string)(c, vr, 0, null(), 0),
            "fmi3SetBinary" => (api.set_binary)(c, vr, 0, sizes.as_ptr(), null(), 0),
            "fmi3GetFMUState" => with_state(&|_| fmu_ffi::fmi3::FMI3_OK),
            "fmi3SetFMUState" => with_state(&|state| (api.set_fmu_state)(c, state)),
            "fmi3FreeFMUState" => {
                let mut state: FmuState = null_mut();
                match (api.get_fmu_state)(c, &mut state) {
                    fmu_ffi::fmi3::FMI3_OK => (api.free_fmu_state)(c, &mut state),
                    other => other,
                }
            }
            "fmi3SerializedFMUStateSize" => {
                with_state(&|state| (api.serialized_fmu_state_size)(c, state, &mut 0))
            }
            "fmi3SerializeFMUState" | "fmi3DeserializeFMUState" => with_state(&|state| {
                let mut n = 0usize;
                let size = (api.serialized_fmu_state_size)(c, state, &mut n);
                if size > fmu_ffi::fmi3::FMI3_WARNING {
                    return size;
                }
                let mut bytes = vec![0u8; n];
                let serialized = (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), n);
                if function == "fmi3SerializeFMUState" || serialized > fmu_ffi::fmi3::FMI3_WARNING {
                    return serialized;
                }
                let mut copy: FmuState = null_mut();
                let st = (api.deserialize_fmu_state)(c, bytes.as_ptr(), n, &mut copy);
                if !copy.is_null() {
                    (api.free_fmu_state)(c, &mut copy);
                }
                st
            }),
            "fmi3GetDirectionalDerivative" => (api.get_directional_derivative)(
                c,
                vr,
                0,
                vr,
                0,
                f64s.as_ptr(),
                0,
                f64s.as_mut_ptr(),
                0,
            ),
            "fmi3GetAdjointDerivative" => (api.get_adjoint_derivative)(
                c,
                vr,
                0,
                vr,
                0,
                f64s.as_ptr(),
                0,
                f64s.as_mut_ptr(),
                0,
            ),
            "fmi3GetOutputDerivatives" => {
                (api.get_output_derivatives)(c, vr, 0, null(), f64s.as_mut_ptr(), 0)
            }
            "fmi3EnterEventMode" => (api.enter_event_mode)(c),
            "fmi3DoStep" => {
                let (mut event, mut terminate, mut early) = (false, false, false);
                let (e, t, r) = (&mut event, &mut terminate, &mut early);
                (api.do_step)(c, 0.0, 1e-3, true, e, t, r, f64s.as_mut_ptr())
            }
            other => return Err(checker_limit(format!("{other} is not probed"))),
        }
    })
}

/// The probe: the findings of every promised function in every state.
pub fn call_table3(fmu: &Fmu3) -> Result<Vec<Finding>> {
    let mut findings = Vec::new();
    for &(function, flag) in FUNCTIONS {
        if !promised(fmu, flag) {
            continue;
        }
        for state in STATES {
            let cell = oracle::fmi3::cell(CS, function, state)
                .ok_or_else(|| checker_limit(format!("no cell of {function} in {state:?}")))?;
            let s = instance_in(fmu, state)?;
            let status = call(&s, function)?;
            let accepted = status <= fmu_ffi::fmi3::FMI3_WARNING;
            let allowed = matches!(cell.verdict, Verdict::Allowed | Verdict::If(_));
            let open = matches!(cell.verdict, Verdict::Open(_));
            // A get or set of no variable reads or writes nothing: that an
            // FMU accepts it where variables may not be set is no evidence.
            let empty = oracle::fmi3::is_variable_access(function);
            let (severity, rule) = match (allowed, accepted, open || empty) {
                (true, false, _) => (Severity::Violation, "refuses-allowed-call"),
                (false, true, false) => (Severity::Warning, "accepts-forbidden-call"),
                _ => continue,
            };
            let message = format!(
                "{function} in state {state:?} returned {}{}",
                status_name(status),
                if accepted {
                    ", though the state machine does not allow it there"
                } else {
                    ""
                }
            );
            findings.push(Finding::new(
                PROBE,
                severity,
                rule,
                &cell.clause,
                message,
                false,
            ));
        }
    }
    Ok(findings)
}

/// fmi3OK, fmi3Warning, ... for messages.
fn status_name(status: Status) -> String {
    match status {
        0 => "fmi3OK".into(),
        1 => "fmi3Warning".into(),
        2 => "fmi3Discard".into(),
        3 => "fmi3Error".into(),
        4 => "fmi3Fatal".into(),
        other => format!("status {other}"),
    }
}
