//! A small Model Exchange and Co-Simulation model for the layer's tests,
//! driven through the FMI 3.0 entry points (whose logger is not variadic,
//! so a test can record what the FMU says).

use crate::api;
use crate::ffi::*;
use crate::{Model, Values};
use model_description::{
    Capabilities, DefaultExperiment, ModelDescription, Variability, Variable, units,
};
use std::ffi::{CStr, CString, c_void};
use std::ptr::null;
use std::sync::Mutex;

/// x' = -sqrt(x) (NaN below 0), output y = x / u (inf at u = 0), and a
/// partial dy/du that the model cannot compute at u = 0 (NaN, as the
/// plant's physics models signal it).
pub(super) struct SquareRootDrain {
    x: f64,
}

pub(super) const U: u32 = 0;
pub(super) const Y: u32 = 1;
pub(super) const X: u32 = 2;
pub(super) const DER_X: u32 = 3;
pub(super) const THRESHOLD: u32 = 4;

fn discrete_input(vr: u32, name: &str, description: &str) -> Variable {
    let mut v = Variable::real_input(vr, name, "1", 0.0, description);
    v.variability = Variability::Discrete;
    v
}

impl Model for SquareRootDrain {
    fn description() -> ModelDescription {
        ModelDescription {
            model_name: "square_root_drain".into(),
            model_identifier: "SquareRootDrain".into(),
            description: "x' = -sqrt(x), y = x / u".into(),
            version: "1".into(),
            units: vec![units::ONE],
            variables: vec![
                Variable::real_input(U, "u", "1", 1.0, "divisor"),
                Variable::real_output(Y, "y", "1", "x / u")
                    .depends_on(&[U, X])
                    .initial_depends_on(&[U]),
                Variable::continuous_state(X, "x", "1", "the level"),
                Variable::state_derivative(DER_X, "der(x)", "1", X, "-sqrt(x)").depends_on(&[X]),
                discrete_input(
                    THRESHOLD,
                    "threshold",
                    "a level that changes at events only",
                ),
            ],
            default_experiment: DefaultExperiment {
                start_time_s: 0.0,
                stop_time_s: 1.0,
                step_size_s: 0.1,
            },
            capabilities: Capabilities {
                model_exchange: true,
                provides_directional_derivative: true,
                // The refusal of eventModeUsed is tested on this model.
                has_event_mode: false,
                ..Default::default()
            },
            documentation_html: String::new(),
            ..Default::default()
        }
    }

    fn new(_values: &Values) -> Self {
        SquareRootDrain { x: 1.0 }
    }

    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }

    fn initialize(&mut self, values: &mut Values, _t: f64, _prepared: bool) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) {
        values.set_real(Y, self.x / values.real(U));
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), String> {
        self.x -= self.x.sqrt() * h;
        self.update_outputs(values);
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        vec![self.x]
    }

    fn restore_state(_values: &Values, saved: &[f64]) -> Result<Self, String> {
        Ok(SquareRootDrain { x: saved[0] })
    }

    fn partial_derivative(&self, values: &Values, output: u32, input: u32, _init: bool) -> f64 {
        let u = values.real(U);
        match (output, input) {
            (Y, U) if u == 0.0 => f64::NAN,
            (Y, U) => -self.x / (u * u),
            (Y, X) => 1.0 / u,
            (DER_X, X) => -0.5 / self.x.sqrt(),
            _ => 0.0,
        }
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x[0] = self.x;
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.x = x[0];
        Ok(())
    }

    fn derivatives(&mut self, _values: &Values, _t: f64, dx: &mut [f64]) -> Result<(), String> {
        dx[0] = -self.x.sqrt();
        Ok(())
    }
}

/// The messages an instance logged, with their status: the logger's
/// environment, one per test (tests run in parallel).
pub(super) type Log = Mutex<Vec<(Fmi2Status, String)>>;

// The FMI 3.0 logger is not variadic, so a test can be one in Rust.
pub(super) unsafe extern "C" fn record(
    env: *mut c_void,
    status: i32,
    _category: Fmi2String,
    message: Fmi2String,
) {
    // SAFETY: `env` is the test's `Log` (instance() below), `message` the FMU's C string.
    let (log, text) = unsafe { (&*(env as *const Log), CStr::from_ptr(message)) };
    log.lock()
        .unwrap()
        .push((status, text.to_string_lossy().into_owned()));
}

pub(super) fn last_message(log: &Log) -> (Fmi2Status, String) {
    log.lock().unwrap().last().cloned().expect("a message")
}

/// An FMI 3.0 instance of `SquareRootDrain` past initialization, logging into `log`.
pub(super) fn instance(model_exchange: bool, log: &Log) -> Fmi2Component {
    let statics = crate::FmuStatics::shared::<SquareRootDrain>();
    let token = CString::new(statics.guid.clone()).unwrap();
    let env = log as *const Log as *mut c_void;
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let c = if model_exchange {
            api::instantiate_model_exchange::<SquareRootDrain>(
                c"drain".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                true,
                env,
                Some(record),
            )
        } else {
            api::instantiate_co_simulation::<SquareRootDrain>(
                c"drain".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                true,
                false,
                false,
                null(),
                0,
                env,
                Some(record),
                None,
            )
        };
        assert!(!c.is_null());
        let status =
            api::enter_initialization_mode3::<SquareRootDrain>(c, false, 0.0, 0.0, false, 0.0);
        assert_eq!(status, FMI2_OK);
        assert_eq!(api::exit_initialization_mode::<SquareRootDrain>(c), FMI2_OK);
        c
    }
}

pub(super) fn get(c: Fmi2Component, vr: u32) -> (Fmi2Status, f64) {
    let mut v = 0.0;
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    (
        unsafe { api::get_float64::<SquareRootDrain>(c, &vr, 1, &mut v, 1) },
        v,
    )
}

pub(super) fn set(c: Fmi2Component, vr: u32, v: f64) -> Fmi2Status {
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe { api::set_float64::<SquareRootDrain>(c, &vr, 1, &v, 1) }
}

pub(super) fn directional(c: Fmi2Component, unknown: u32, known: u32) -> (Fmi2Status, f64) {
    let mut d = 0.0;
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    let status = unsafe {
        api::get_directional_derivative::<SquareRootDrain>(c, &unknown, 1, &known, 1, &1.0, &mut d)
    };
    (status, d)
}

/// From Event Mode (after initialization) to Continuous-Time Mode: the event
/// iteration (one call: no discrete states), then the mode change.
pub(super) fn to_continuous_time_mode(c: Fmi2Component) {
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let mut info = std::mem::zeroed();
        assert_eq!(
            api::new_discrete_states::<SquareRootDrain>(c, &mut info),
            FMI2_OK
        );
        assert_eq!(
            api::enter_continuous_time_mode::<SquareRootDrain>(c),
            FMI2_OK
        );
    }
}
