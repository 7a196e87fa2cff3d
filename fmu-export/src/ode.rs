//! A model written once as equations ([`Equations`]: derivatives, event
//! indicators, event update, outputs), exported by [`Ode`] as Model
//! Exchange *and* Co-Simulation: the importer's solver integrates it under
//! Model Exchange; under Co-Simulation the layer does ([`Ode`]'s
//! `do_step`, documented in `ode/integrator.rs`: fixed-substep classical
//! Runge-Kutta with state events located by bisection and time events hit
//! exactly).
//!
//! [`Equations`] shows a whole model, Dahlquist, in about 30 lines.

use crate::calls::Interface;
use crate::model::{EventUpdate, LogCategory, LogMessage, Model};
use crate::values::Values;
use model_description::ModelDescription;
use std::path::Path;

mod integrator;

mod context;
mod error;

mod equations;

pub use context::Context;
pub use equations::Equations;
pub use error::{ErrorStatus, ModelError};

/// The capabilities [`Ode`] provides for any [`Equations`] model: Model
/// Exchange beside Co-Simulation, variable communication steps, FMU states
/// (get, set, serialize). Set `needs_completed_integrator_step` or
/// `has_event_mode` on top where the model wants them.
///
/// ```
/// use fmu_export::model_description::{Capabilities, ModelDescription};
///
/// let capabilities = Capabilities { needs_completed_integrator_step: true, ..fmu_export::ode_capabilities() };
/// assert!(capabilities.model_exchange && capabilities.can_serialize_fmu_state);
/// let xml = ModelDescription { capabilities, ..Default::default() }.to_xml();
/// assert!(xml.contains(r#"canGetAndSetFMUstate="true""#));
/// assert!(xml.contains(r#"completedIntegratorStepNotNeeded="false""#));
/// ```
pub fn ode_capabilities() -> model_description::Capabilities {
    model_description::Capabilities {
        model_exchange: true,
        can_handle_variable_communication_step_size: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        ..Default::default()
    }
}

/// Whether `E`'s table is one the layer can export as FMI 2.0 and 3.0
/// (`ModelDescription::validate`, the independent variable FMI 3.0 needs):
/// the reason if not. Use it in the model crate's tests: the bundler only
/// sees that the description could not be built.
///
/// ```
/// use fmu_export::model_description::{units, ModelDescription, Variable};
/// use fmu_export::Equations;
///
/// /// A state derivative, but Model Exchange is not declared.
/// #[derive(Default)]
/// struct Forgetful;
///
/// impl Equations for Forgetful {
///     fn description() -> ModelDescription {
///         let x = Variable::continuous_state(1, "x", "1", "the state");
///         let dx = Variable::state_derivative(2, "der(x)", "1", 1, "its rate").depends_on(&[1]);
///         let time = Variable::independent_time(0);
///         ModelDescription { units: vec![units::ONE, units::SECOND], variables: vec![time, x, dx], ..Default::default() }
///     }
/// }
///
/// assert_eq!(
///     fmu_export::check_equations::<Forgetful>(),
///     Err("der(x) is a state derivative, but the FMU does not declare Model Exchange".to_string())
/// );
/// ```
pub fn check_equations<E: Equations>() -> Result<(), String> {
    let d = E::description();
    d.validate()?;
    d.to_xml_fmi3().map(|_| ())
}

/// The elements of the states `state_vrs`, one state after the other.
fn state_elements(state_vrs: &[u32], values: &Values) -> Vec<f64> {
    state_vrs
        .iter()
        .flat_map(|&s| values.slice::<f64>(s).iter().copied())
        .collect()
}

/// An [`Equations`] model as an FMU ([`Model`]): Model Exchange hands its
/// equations to the importer, Co-Simulation integrates them. What an
/// importer's solver sees under Model Exchange ([`Equations`] has the
/// Co-Simulation side):
///
/// ```
/// use fmu_export::model_description::{Capabilities, Kind, ModelDescription, Variable};
/// use fmu_export::{Equations, Model, ModelError, Ode, Values};
///
/// /// der(x) = -2 x from x = 3.
/// #[derive(Default)]
/// struct Decay;
///
/// impl Equations for Decay {
///     fn description() -> ModelDescription {
///         let x = Variable::continuous_state(1, "x", "1", "the state").exact(Kind::real("1", Some(3.0)));
///         let dx = Variable::state_derivative(2, "der(x)", "1", 1, "-2 x").depends_on(&[1]);
///         let me = Capabilities { model_exchange: true, ..Default::default() };
///         ModelDescription { variables: vec![x, dx], capabilities: me, ..Default::default() }
///     }
///     fn derivatives(&self, _: &Values, x: &[f64], _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
///         dx[0] = -2.0 * x[0];
///         Ok(())
///     }
/// }
///
/// let values = Values::from_description(&Decay::description());
/// let mut fmu = Ode::<Decay>::new(&values);
/// let (mut x, mut dx) = ([0.0], [0.0]);
/// fmu.continuous_states(&mut x);
/// fmu.derivatives(&values, 0.0, &mut dx).unwrap();
/// assert_eq!((x, dx), ([3.0], [-6.0]));
/// ```
pub struct Ode<E: Equations> {
    eq: E,
    /// Value references of the states and of their derivatives, in order;
    /// `x` holds their elements one after the other (an FMI 3.0 array
    /// state has several).
    state_vrs: Vec<u32>,
    derivative_vrs: Vec<u32>,
    indicator_count: usize,
    needs_completed_integrator_step: bool,
    x: Vec<f64>,
    time: f64,
    next_event: Option<f64>,
    terminated_at: Option<f64>,
    messages: Vec<LogMessage>,
    discard: bool,
    interface: Interface,
    resources: Option<std::path::PathBuf>,
}

impl<E: Equations> Ode<E> {
    /// The context of a call into the model, borrowing the fields it needs.
    fn context<'a>(
        messages: &'a mut Vec<LogMessage>,
        resources: &'a Option<std::path::PathBuf>,
        interface: Interface,
    ) -> Context<'a> {
        Context {
            messages,
            resources: resources.as_deref(),
            interface,
        }
    }

    /// The text the layer gets for `error`, remembering whether it is a Discard.
    fn fail(&mut self, error: ModelError) -> String {
        self.discard = error.status == ErrorStatus::Discard;
        error.message
    }

    /// Writes the states, their derivatives and the outputs into `values`.
    fn write_back(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let mut dx = vec![0.0; self.x.len()];
        self.eq.derivatives(values, &self.x, self.time, &mut dx)?;
        let mut at = 0;
        for (&s, &d) in self.state_vrs.iter().zip(&self.derivative_vrs) {
            let n = values.element_count(s);
            values
                .slice_mut::<f64>(s)
                .copy_from_slice(&self.x[at..at + n]);
            values.slice_mut::<f64>(d).copy_from_slice(&dx[at..at + n]);
            at += n;
        }
        let mut ctx = Self::context(&mut self.messages, &self.resources, self.interface);
        self.eq.outputs(values, &self.x, self.time, &mut ctx)
    }

    /// The states from their variables, then the model's initialization.
    fn start(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.x = state_elements(&self.state_vrs, values);
        let mut ctx = Self::context(&mut self.messages, &self.resources, self.interface);
        self.eq.initialize(values, &mut self.x, &mut ctx)?;
        self.write_back(values)
    }

    fn update(&mut self, values: &mut Values, time_s: f64) -> Result<EventUpdate, ModelError> {
        self.time = time_s;
        let before = self.x.clone();
        let mut ctx = Self::context(&mut self.messages, &self.resources, self.interface);
        let mut update = self
            .eq
            .event_update(values, &mut self.x, time_s, &mut ctx)?;
        update.states_changed |= self.x != before;
        self.next_event = update.next_event_time_s;
        self.write_back(values)?;
        Ok(update)
    }
}

impl<E: Equations> Model for Ode<E> {
    fn description() -> ModelDescription {
        E::description()
    }

    fn new(values: &Values) -> Self {
        let d = E::description();
        let state_vrs = d.continuous_states();
        let derivative_vrs = d.state_derivatives().map(|v| v.value_reference).collect();
        let x = state_elements(&state_vrs, values);
        Self {
            eq: E::default(),
            state_vrs,
            derivative_vrs,
            indicator_count: d.number_of_event_indicators(),
            needs_completed_integrator_step: d.capabilities.needs_completed_integrator_step,
            x,
            time: d.default_experiment.start_time_s,
            next_event: None,
            terminated_at: None,
            messages: Vec::new(),
            discard: false,
            interface: Interface::CoSimulation,
            resources: None,
        }
    }

    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String> {
        self.start(values).map_err(|e| self.fail(e))
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        start_s: f64,
        prepared: bool,
    ) -> Result<(), String> {
        self.time = start_s;
        if !prepared {
            self.start(values).map_err(|e| self.fail(e))?;
        }
        if self.interface == Interface::CoSimulation {
            // Under Model Exchange the importer runs the first event
            // iteration; under Co-Simulation the layer does.
            self.event_iteration(values).map_err(|e| self.fail(e))?;
        }
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) {
        if let Err(e) = self.write_back(values) {
            self.messages.push(LogMessage {
                category: LogCategory::Error,
                text: format!("the outputs at t = {} s: {e}", self.time),
            });
        }
    }

    fn do_step(&mut self, values: &mut Values, time_s: f64, step_s: f64) -> Result<(), String> {
        let before = (self.x.clone(), self.next_event);
        self.co_simulation_step(values, time_s, step_s)
            .map_err(|e| {
                // A refused step leaves the states where they were.
                (self.x, self.next_event) = before;
                self.time = time_s;
                self.fail(e)
            })
    }

    fn save_state(&self) -> Vec<f64> {
        let mut saved = vec![self.time, self.next_event.unwrap_or(f64::NAN)];
        saved.extend(&self.x);
        saved.extend(self.eq.save());
        saved
    }

    fn restore_state(values: &Values, saved: &[f64]) -> Result<Self, String> {
        let mut ode = Self::new(values);
        let n = ode.x.len();
        if saved.len() < 2 + n {
            return Err(format!(
                "the saved state has {} numbers, fewer than the {} of time, next event and states",
                saved.len(),
                2 + n
            ));
        }
        ode.time = saved[0];
        ode.next_event = Some(saved[1]).filter(|t| !t.is_nan());
        ode.x.copy_from_slice(&saved[2..2 + n]);
        ode.eq.restore(&saved[2 + n..]).map_err(|e| e.message)?;
        Ok(ode)
    }

    /// The directional derivatives are not derived: an [`Equations`]
    /// model declares no `provides_directional_derivative`.
    fn partial_derivative(&self, _: &Values, _: u32, _: u32, _: bool) -> f64 {
        0.0
    }

    fn set_interface(&mut self, interface: Interface) {
        self.interface = interface;
    }

    fn set_resource_location(&mut self, resources: Option<&Path>) {
        self.resources = resources.map(Path::to_owned);
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x);
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.x.copy_from_slice(x);
        Ok(())
    }

    fn derivatives(&mut self, values: &Values, time_s: f64, dx: &mut [f64]) -> Result<(), String> {
        self.time = time_s;
        let result = self.eq.derivatives(values, &self.x, time_s, dx);
        result.map_err(|e| self.fail(e))
    }

    fn nominals(&self, nominal: &mut [f64]) {
        self.eq.nominals(nominal);
    }

    fn event_indicators(
        &mut self,
        values: &Values,
        time_s: f64,
        z: &mut [f64],
    ) -> Result<(), String> {
        self.time = time_s;
        let result = self.eq.event_indicators(values, &self.x, time_s, z);
        result.map_err(|e| self.fail(e))
    }

    fn event_update(&mut self, values: &mut Values, time_s: f64) -> Result<EventUpdate, String> {
        self.update(values, time_s).map_err(|e| self.fail(e))
    }

    fn completed_integrator_step(
        &mut self,
        values: &mut Values,
        time_s: f64,
    ) -> Result<bool, String> {
        self.time = time_s;
        let mut ctx = Self::context(&mut self.messages, &self.resources, self.interface);
        let result = self
            .eq
            .completed_integrator_step(values, &self.x, time_s, &mut ctx);
        result.map_err(|e| self.fail(e))
    }

    fn update_locals(&mut self, values: &mut Values, time_s: f64) -> Result<(), String> {
        self.time = time_s;
        self.write_back(values).map_err(|e| self.fail(e))
    }

    fn drain_log(&mut self, sink: &mut dyn FnMut(LogMessage)) {
        self.messages.drain(..).for_each(sink);
    }

    fn error_was_discard(&mut self) -> bool {
        std::mem::take(&mut self.discard)
    }

    fn terminated_at(&self) -> Option<f64> {
        self.terminated_at
    }
}
