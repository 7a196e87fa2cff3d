//! An [`Equations`](crate::Equations) model through the C entry points: the
//! Co-Simulation step the layer derives (state events located and reset,
//! a warning raising the status, terminate), and a Discard of Model Exchange.

use crate::api;
use crate::ffi::*;
use crate::{Context, Equations, EventUpdate, ModelError, Ode, Values};
use model_description::{Capabilities, Kind, ModelDescription, Variability, Variable, units};
use std::ffi::CString;
use std::ptr::null;

/// x rises at `rate`; when it reaches `level` it falls back to 0 (a
/// warning each time), and after `max_events` resets the simulation ends.
#[derive(Default)]
struct Sawtooth {
    resets: i32,
}

const X: u32 = 1;
const DER_X: u32 = 2;
const Z: u32 = 3;
const RATE: u32 = 4;
const LEVEL: u32 = 5;
const MAX_EVENTS: u32 = 6;
/// Beyond this the derivative is discarded (outside the model's domain).
const X_LIMIT: f64 = 100.0;

type Fmu = Ode<Sawtooth>;

impl Equations for Sawtooth {
    fn description() -> ModelDescription {
        let mut z = Variable::event_indicator(Z, "z", "1", "x - level").depends_on(&[X]);
        z.initial = None;
        ModelDescription {
            model_name: "Sawtooth".into(),
            model_identifier: "Sawtooth".into(),
            units: vec![units::ONE, units::SECOND],
            variables: vec![
                Variable::independent_time(0),
                Variable::output(X, "x", Kind::real("1", None), "the state")
                    .exact(Kind::real("1", Some(0.0)))
                    .depends_on(&[X]),
                Variable::state_derivative(DER_X, "der(x)", "1", X, "der(x) = rate"),
                z,
                Variable::real_parameter(RATE, "rate", "1", 1.0, Variability::Fixed, "slope"),
                Variable::real_parameter(
                    LEVEL,
                    "level",
                    "1",
                    0.3,
                    Variability::Fixed,
                    "reset level",
                ),
                Variable::integer_parameter(
                    MAX_EVENTS,
                    "max_events",
                    99,
                    (1, 99),
                    Variability::Fixed,
                    "resets before the end",
                ),
            ],
            capabilities: Capabilities {
                model_exchange: true,
                can_handle_variable_communication_step_size: true,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    fn derivatives(
        &self,
        v: &Values,
        x: &[f64],
        _t: f64,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        if x[0] > X_LIMIT {
            return Err(ModelError::discard(format!(
                "x = {} is beyond {X_LIMIT}",
                x[0]
            )));
        }
        dx[0] = v.real(RATE);
        Ok(())
    }

    fn event_indicators(
        &self,
        v: &Values,
        x: &[f64],
        _t: f64,
        z: &mut [f64],
    ) -> Result<(), ModelError> {
        z[0] = x[0] - v.real(LEVEL);
        Ok(())
    }

    fn event_update(
        &mut self,
        v: &mut Values,
        x: &mut [f64],
        time_s: f64,
        ctx: &mut Context,
    ) -> Result<EventUpdate, ModelError> {
        if x[0] >= v.real(LEVEL) {
            x[0] = 0.0;
            self.resets += 1;
            ctx.warning(format!("reset {} at t = {time_s} s", self.resets));
        }
        Ok(EventUpdate {
            terminate: (self.resets >= v.integer(MAX_EVENTS)).then(|| "enough resets".to_owned()),
            ..Default::default()
        })
    }
}

fn instance(interface: Fmi2Type, max_events: i32) -> Fmi2Component {
    let guid = CString::new(crate::FmuStatics::shared::<Fmu>().guid.clone()).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    // SAFETY: the model's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let c = api::instantiate::<Fmu>(
            c"saw".as_ptr(),
            interface,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(
            api::set_integer::<Fmu>(c, &MAX_EVENTS, 1, &max_events),
            FMI2_OK
        );
        assert_eq!(
            api::setup_experiment::<Fmu>(c, 0, 0.0, 0.0, 0, 0.0),
            FMI2_OK
        );
        assert_eq!(api::enter_initialization_mode::<Fmu>(c), FMI2_OK);
        assert_eq!(api::exit_initialization_mode::<Fmu>(c), FMI2_OK);
        c
    }
}

fn x_of(c: Fmi2Component) -> f64 {
    let mut x = f64::NAN;
    // SAFETY: as above.
    assert_eq!(unsafe { api::get_real::<Fmu>(c, &X, 1, &mut x) }, FMI2_OK);
    x
}

#[test]
fn co_simulation_locates_and_resets_state_events_inside_a_step_with_a_warning() {
    let c = instance(FMI2_CO_SIMULATION, 99);
    // Resets at 0.3, 0.6 and 0.9 s; each warns, so the step returns fmi2Warning.
    // SAFETY: as above.
    assert_eq!(unsafe { api::do_step::<Fmu>(c, 0.0, 1.0, 1) }, FMI2_WARNING);
    assert!((x_of(c) - 0.1).abs() < 1e-9, "x(1 s) = {}", x_of(c));
    // SAFETY: as above.
    assert_eq!(unsafe { api::do_step::<Fmu>(c, 1.0, 0.1, 1) }, FMI2_OK);
    // SAFETY: the model's own entry point.
    unsafe { api::free_instance::<Fmu>(c) };
}

#[test]
fn co_simulation_ends_the_step_where_the_model_terminates() {
    let c = instance(FMI2_CO_SIMULATION, 2);
    let (mut terminated, mut last) = (FMI2_FALSE, f64::NAN);
    // SAFETY: as above.
    unsafe {
        assert_eq!(api::do_step::<Fmu>(c, 0.0, 1.0, 1), FMI2_DISCARD);
        assert_eq!(
            api::get_boolean_status::<Fmu>(c, FMI2_TERMINATED, &mut terminated),
            FMI2_OK
        );
        assert_eq!(
            api::get_real_status::<Fmu>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut last),
            FMI2_OK
        );
    }
    assert_eq!(terminated, FMI2_TRUE);
    assert!(
        (last - 0.6).abs() < 1e-9,
        "the second reset is at 0.6 s, not {last}"
    );
    assert_eq!(x_of(c), 0.0);
    // SAFETY: the model's own entry point.
    unsafe { api::free_instance::<Fmu>(c) };
}

#[test]
fn model_exchange_discards_derivatives_outside_the_domain_and_goes_on() {
    let c = instance(FMI2_MODEL_EXCHANGE, 99);
    let mut info = Fmi2EventInfo {
        new_discrete_states_needed: FMI2_TRUE,
        terminate_simulation: FMI2_TRUE,
        nominals_of_continuous_states_changed: FMI2_TRUE,
        values_of_continuous_states_changed: FMI2_TRUE,
        next_event_time_defined: FMI2_TRUE,
        next_event_time: 0.0,
    };
    let mut dx = [f64::NAN];
    // SAFETY: as above.
    unsafe {
        assert_eq!(api::new_discrete_states::<Fmu>(c, &mut info), FMI2_OK);
        assert_eq!(info.values_of_continuous_states_changed, FMI2_FALSE);
        assert_eq!(info.next_event_time_defined, FMI2_FALSE);
        assert_eq!(api::enter_continuous_time_mode::<Fmu>(c), FMI2_OK);
        assert_eq!(
            api::set_continuous_states::<Fmu>(c, &(2.0 * X_LIMIT), 1),
            FMI2_OK
        );
        assert_eq!(
            api::get_derivatives::<Fmu>(c, dx.as_mut_ptr(), 1),
            FMI2_DISCARD
        );
        assert!(
            dx[0].is_nan() || dx[0] == 0.0,
            "nothing handed out but the buffer as it was"
        );
        assert_eq!(api::set_continuous_states::<Fmu>(c, &0.5, 1), FMI2_OK);
        assert_eq!(api::get_derivatives::<Fmu>(c, dx.as_mut_ptr(), 1), FMI2_OK);
        assert_eq!(dx, [1.0]);
        // An event with x past the level resets it and says so.
        assert_eq!(api::enter_event_mode::<Fmu>(c), FMI2_OK);
        assert_eq!(api::new_discrete_states::<Fmu>(c, &mut info), FMI2_WARNING);
        assert_eq!(info.values_of_continuous_states_changed, FMI2_TRUE);
        api::free_instance::<Fmu>(c);
    }
}
