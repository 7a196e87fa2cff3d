//! The trait of a model written as equations.

use super::{Context, ModelError};
use crate::model::EventUpdate;
use crate::values::Values;
use model_description::ModelDescription;

/// A model as equations: the continuous states `x` (the variables with a
/// derivative in the description, in the order of
/// `ModelDescription::continuous_states`; an FMI 3.0 array state gives
/// all its elements, in row-major order), their derivatives, event
/// indicators, what happens at an event, the outputs. Every other value
/// (parameters, inputs, outputs, discrete states) lives in [`Values`]; the
/// layer writes `x` and the derivatives into their variables itself.
/// Export it with `export_fmu!(fmu_export::Ode<MyModel>)`.
///
/// A whole model, the Dahlquist test equation der(x) = -k x (the cdylib
/// crate's `lib.rs`; `examples/fmus/` of the repository has it and five more):
///
/// ```
/// use fmu_export::model_description::{units, Kind, ModelDescription, Variability, Variable};
/// use fmu_export::{Equations, ModelError, Ode, Values};
///
/// /// The Dahlquist test equation der(x) = -k x.
/// #[derive(Default)]
/// struct Dahlquist;
///
/// impl Equations for Dahlquist {
///     fn description() -> ModelDescription {
///         ModelDescription {
///             model_name: "Dahlquist".into(),
///             model_identifier: "Dahlquist".into(),
///             units: vec![units::ONE, units::SECOND],
///             variables: vec![
///                 Variable::independent_time(0),
///                 Variable::output(1, "x", Kind::real("1", None), "the only state")
///                     .exact(Kind::real("1", Some(1.0)))
///                     .depends_on(&[1]),
///                 Variable::state_derivative(2, "der(x)", "1", 1, "der(x) = -k x")
///                     .depends_on(&[1])
///                     .initial_depends_on(&[1, 3]),
///                 Variable::real_parameter(3, "k", "1", 1.0, Variability::Fixed, "the rate k"),
///             ],
///             capabilities: fmu_export::ode_capabilities(), // ME and CS, FMU states
///             ..Default::default()
///         }
///     }
///
///     fn derivatives(&self, v: &Values, x: &[f64], _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
///         dx[0] = -v.real(3) * x[0];
///         Ok(())
///     }
/// }
///
/// // The cdylib's last line: fmu_export::export_fmu!(fmu_export::Ode<Dahlquist>);
///
/// // What Co-Simulation does with it: one step of 1 s from x = 1 gives exp(-1).
/// use fmu_export::Model;
/// assert_eq!(fmu_export::check_equations::<Dahlquist>(), Ok(()));
/// let mut values = Values::from_description(&Dahlquist::description());
/// let mut fmu = Ode::<Dahlquist>::new(&values);
/// fmu.initialize(&mut values, 0.0, false).unwrap();
/// fmu.do_step(&mut values, 0.0, 1.0).unwrap();
/// assert!((values.real(1) - (-1.0f64).exp()).abs() < 1e-12);
/// ```
pub trait Equations: Default + 'static {
    /// The variable table. Declare `Capabilities::model_exchange` for the
    /// Model Exchange interface (Co-Simulation is always there).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// assert_eq!(fmu_export::check_equations::<Ball>(), Ok(()));
    /// assert_eq!(Ball::description().continuous_states(), [1]);
    /// # let _ = (&mut values, &mut fmu);
    /// ```
    fn description() -> ModelDescription;

    /// The longest substep of the Co-Simulation integrator (seconds).
    const MAX_SUBSTEP_S: f64 = 1e-3;

    /// Exit from Initialization Mode (and each read of an output in it):
    /// compute the calculated states and outputs from the parameters and
    /// start values. `x` holds the states' start values.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn initialize(&mut self, _: &mut Values, x: &mut [f64], _: &mut Context) -> Result<(), ModelError> {
    ///         x[0] *= 2.0; // a calculated start: twice the given height
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 2.0); // the layer writes x into h
    /// ```
    fn initialize(
        &mut self,
        values: &mut Values,
        x: &mut [f64],
        ctx: &mut Context,
    ) -> Result<(), ModelError> {
        let _ = (values, x, ctx);
        Ok(())
    }

    /// der(x) at `time_s`.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn derivatives(&self, _: &Values, _: &[f64], _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
    ///         dx[0] = -1.0; // falling at 1 m/s
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// let mut dx = [0.0];
    /// fmu.derivatives(&values, 0.0, &mut dx).unwrap();
    /// assert_eq!(dx, [-1.0]);
    /// # let _ = &mut values;
    /// ```
    fn derivatives(
        &self,
        values: &Values,
        x: &[f64],
        time_s: f64,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let _ = (values, x, time_s);
        dx.fill(0.0);
        Ok(())
    }

    /// The event indicators (the description's `event_indicator`
    /// variables): an event where one changes sign.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn event_indicators(&self, _: &Values, x: &[f64], _t: f64, z: &mut [f64]) -> Result<(), ModelError> {
    ///         z[0] = x[0]; // an event where the height reaches 0
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// fmu.set_continuous_states(&[0.25]).unwrap();
    /// let mut z = [0.0];
    /// fmu.event_indicators(&values, 0.0, &mut z).unwrap();
    /// assert_eq!(z, [0.25]);
    /// # let _ = &mut values;
    /// ```
    fn event_indicators(
        &self,
        values: &Values,
        x: &[f64],
        time_s: f64,
        z: &mut [f64],
    ) -> Result<(), ModelError> {
        let _ = (values, x, time_s);
        z.fill(1.0);
        Ok(())
    }

    /// An event at `time_s` (state, time or step event, and once after
    /// initialization): reset states in `x`, change discrete values,
    /// schedule the next time event, or end the simulation. A change of `x`
    /// is reported to the importer even if `states_changed` is not set.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn event_update(&mut self, _: &mut Values, x: &mut [f64], _t: f64, _: &mut Context) -> Result<EventUpdate, ModelError> {
    ///         if x[0] <= 0.0 {
    ///             x[0] = 1.0; // back to the top
    ///         }
    ///         Ok(EventUpdate::default())
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// fmu.set_continuous_states(&[0.0]).unwrap();
    /// let update = fmu.event_update(&mut values, 1.0).unwrap();
    /// assert!(update.states_changed); // the layer saw x change
    /// assert_eq!(values.real(1), 1.0);
    /// ```
    fn event_update(
        &mut self,
        values: &mut Values,
        x: &mut [f64],
        time_s: f64,
        ctx: &mut Context,
    ) -> Result<EventUpdate, ModelError> {
        let _ = (values, x, time_s, ctx);
        Ok(EventUpdate::default())
    }

    /// The outputs that are not states, from the states and inputs.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn outputs(&mut self, values: &mut Values, x: &[f64], _t: f64, _: &mut Context) -> Result<(), ModelError> {
    ///         values.set_real(4, 2.0 * x[0]);
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(4), 2.0);
    /// ```
    fn outputs(
        &mut self,
        values: &mut Values,
        x: &[f64],
        time_s: f64,
        ctx: &mut Context,
    ) -> Result<(), ModelError> {
        let _ = (values, x, time_s, ctx);
        Ok(())
    }

    /// The states' nominal magnitudes.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn nominals(&self, nominal: &mut [f64]) {
    ///         nominal[0] = 1e-3; // the height is of millimetres
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// let mut nominal = [0.0];
    /// fmu.nominals(&mut nominal);
    /// assert_eq!(nominal, [1e-3]);
    /// # let _ = &mut values;
    /// ```
    fn nominals(&self, nominal: &mut [f64]) {
        nominal.fill(1.0);
    }

    /// After an accepted integrator step (the importer's under Model
    /// Exchange; each substep under Co-Simulation when the description sets
    /// `needs_completed_integrator_step`): `Ok(true)` is a step event.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn completed_integrator_step(&mut self, _: &mut Values, x: &[f64], _t: f64, _: &mut Context) -> Result<bool, ModelError> {
    ///         Ok(x[0] < 0.1) // a step event near the floor
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// fmu.set_continuous_states(&[0.05]).unwrap();
    /// assert_eq!(fmu.completed_integrator_step(&mut values, 0.5), Ok(true));
    /// ```
    fn completed_integrator_step(
        &mut self,
        values: &mut Values,
        x: &[f64],
        time_s: f64,
        ctx: &mut Context,
    ) -> Result<bool, ModelError> {
        let _ = (values, x, time_s, ctx);
        Ok(false)
    }

    /// The model's own memory (beyond `values` and `x`), for FMU states.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn save(&self) -> Vec<f64> {
    ///         vec![3.0] // e.g. a count of bounces
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// let saved = fmu.save_state(); // time, next event, x, then the model's numbers
    /// assert_eq!(saved.last(), Some(&3.0));
    /// # let _ = &mut values;
    /// ```
    fn save(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Rebuilds the memory [`Equations::save`] wrote.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, Capabilities, Kind, ModelDescription, Variable};
    /// # use fmu_export::{Context, Equations, EventUpdate, LogCategory, Model, ModelError, Ode, Values};
    /// # fn ball() -> ModelDescription { let (units, me) = (vec![units::SECOND, units::METRE, units::METRE_PER_SECOND], Capabilities { model_exchange: true, ..Default::default() });
    /// #     let variables = vec![Variable::independent_time(0), Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0))),
    /// #         Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]), Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]),
    /// #         Variable::real_output(4, "e", "m", "an output").depends_on(&[1])];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() } }
    /// #[derive(Default)]
    /// struct Ball;
    /// impl Equations for Ball {
    /// #     fn description() -> ModelDescription { ball() }
    ///     fn restore(&mut self, saved: &[f64]) -> Result<(), ModelError> {
    ///         match saved {
    ///             [] => Ok(()),
    ///             _ => Err(ModelError::error(format!("{} numbers, none expected", saved.len()))),
    ///         }
    ///     }
    /// }
    /// let mut values = Values::from_description(&ball());
    /// let mut fmu = Ode::<Ball>::new(&values);
    /// let mut saved = fmu.save_state();
    /// assert!(Ode::<Ball>::restore_state(&values, &saved).is_ok());
    /// saved.push(7.0);
    /// assert_eq!(Ode::<Ball>::restore_state(&values, &saved).err(), Some("1 numbers, none expected".into()));
    /// # let _ = &mut fmu;
    /// ```
    fn restore(&mut self, saved: &[f64]) -> Result<(), ModelError> {
        let _ = saved;
        Ok(())
    }
}
