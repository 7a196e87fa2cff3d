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

/// How a model error ends the call. A Discard leaves the instance as it
/// was, and the layer asks [`Model::error_was_discard`] once per error:
///
/// ```
/// use fmu_export::model_description::{Capabilities, ModelDescription, Variable};
/// use fmu_export::{Equations, Model, ModelError, Ode, Values};
///
/// /// der(x) = -sqrt(x), undefined for x < 0.
/// #[derive(Default)]
/// struct Root;
///
/// impl Equations for Root {
///     fn description() -> ModelDescription {
///         let x = Variable::continuous_state(1, "x", "1", "the state");
///         let dx = Variable::state_derivative(2, "der(x)", "1", 1, "-sqrt(x)").depends_on(&[1]);
///         let me = Capabilities { model_exchange: true, ..Default::default() };
///         ModelDescription { variables: vec![x, dx], capabilities: me, ..Default::default() }
///     }
///     fn derivatives(&self, _: &Values, x: &[f64], _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
///         if x[0] < 0.0 {
///             return Err(ModelError::discard("x < 0: sqrt(x) is undefined"));
///         }
///         dx[0] = -x[0].sqrt();
///         Ok(())
///     }
/// }
///
/// let values = Values::from_description(&Root::description());
/// let mut fmu = Ode::<Root>::new(&values);
/// fmu.set_continuous_states(&[-1.0]).unwrap();
/// let refusal = fmu.derivatives(&values, 0.0, &mut [0.0]).unwrap_err();
/// assert_eq!(refusal, "x < 0: sqrt(x) is undefined");
/// assert!(fmu.error_was_discard()); // fmi2Discard, not fmi2Error
/// assert!(!fmu.error_was_discard());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorStatus {
    /// fmi2Discard: the call is refused for now, the instance keeps its
    /// state (a solver retries with a smaller step; a Co-Simulation master
    /// with a shorter one).
    Discard,
    /// fmi2Error.
    Error,
}

/// An error of an [`Equations`] model, with the status it returns. A plain
/// `String` (or `&str`) converts into an Error, so `?` on text keeps working.
///
/// ```
/// use fmu_export::{ErrorStatus, ModelError};
///
/// let retry = ModelError::discard("the Newton iteration did not converge");
/// assert_eq!(retry.status, ErrorStatus::Discard);
/// let wrong: ModelError = "k must be positive".into();
/// assert_eq!(wrong, ModelError::error("k must be positive"));
/// assert_eq!(wrong.to_string(), "k must be positive");
///
/// fn parse(text: &str) -> Result<f64, ModelError> {
///     Ok(text.parse::<f64>().map_err(|e| format!("{text:?}: {e}"))?)
/// }
/// assert_eq!(parse("x").unwrap_err().message, "\"x\": invalid float literal");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// What the call returns.
    pub status: ErrorStatus,
    /// Why: logged with the function's name.
    pub message: String,
}

impl ModelError {
    /// fmi2Error with `message`.
    ///
    /// ```
    /// use fmu_export::{ErrorStatus, ModelError};
    /// let e = ModelError::error(format!("k = {} must be positive", -1.0));
    /// assert_eq!((e.status, e.message.as_str()), (ErrorStatus::Error, "k = -1 must be positive"));
    /// ```
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: ErrorStatus::Error,
            message: message.into(),
        }
    }

    /// fmi2Discard with `message`.
    ///
    /// ```
    /// use fmu_export::{ErrorStatus, ModelError};
    /// assert_eq!(ModelError::discard("step too long").status, ErrorStatus::Discard);
    /// ```
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: ErrorStatus::Discard,
            message: message.into(),
        }
    }
}

impl From<String> for ModelError {
    fn from(message: String) -> Self {
        Self::error(message)
    }
}

impl From<&str> for ModelError {
    fn from(message: &str) -> Self {
        Self::error(message)
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// What an [`Equations`] model gets beside its values: a logger by
/// category, the resources folder, the interface it runs under.
///
/// ```
/// use fmu_export::calls::Interface;
/// use fmu_export::model_description::{ModelDescription, Variable};
/// use fmu_export::{Context, Equations, LogCategory, Model, ModelError, Ode, Values};
///
/// /// A model that needs a table from its resources.
/// #[derive(Default)]
/// struct Tabled;
///
/// impl Equations for Tabled {
///     fn description() -> ModelDescription {
///         ModelDescription { variables: vec![Variable::independent_time(0)], ..Default::default() }
///     }
///     fn initialize(&mut self, _: &mut Values, _: &mut [f64], ctx: &mut Context) -> Result<(), ModelError> {
///         ctx.log(LogCategory::Events, format!("initializing for {:?}", ctx.interface()));
///         ctx.warning("no calibration given: using the defaults");
///         let table = ctx.read_resource("table.csv")?;
///         ctx.log(LogCategory::Events, format!("table.csv: {} bytes", table.len()));
///         Ok(())
///     }
/// }
///
/// let mut values = Values::from_description(&Tabled::description());
/// let mut fmu = Ode::<Tabled>::new(&values);
/// fmu.set_interface(Interface::CoSimulation); // as fmi2Instantiate does
/// // Instantiated without a resource location: the read is refused, with why.
/// let refusal = fmu.initialize(&mut values, 0.0, false).unwrap_err();
/// assert!(refusal.starts_with("the importer gave no resource location"));
/// let mut logged = Vec::new();
/// fmu.drain_log(&mut |m| logged.push((m.category, m.text)));
/// assert_eq!(logged[0].1, "initializing for CoSimulation");
/// assert_eq!(logged[1].0, LogCategory::Warning); // the call returns fmi2Warning
/// ```
pub struct Context<'a> {
    messages: &'a mut Vec<LogMessage>,
    resources: Option<&'a Path>,
    interface: Interface,
}

impl Context<'_> {
    /// Logs `text` under `category` (sent when the call returns, if the
    /// importer switched the category on).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, LogCategory, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Logged;
    /// impl Equations for Logged {
    /// #     fn description() -> ModelDescription {
    /// #         let units = vec![units::SECOND, units::ONE];
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "an output")];
    /// #         ModelDescription { units, variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, values: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         ctx.log(LogCategory::Events, "outputs computed");
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Logged::description());
    /// let mut fmu = Ode::<Logged>::new(&values);
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// let mut logged = Vec::new();
    /// fmu.drain_log(&mut |m| logged.push((m.category, m.text)));
    /// assert_eq!(logged[0], (LogCategory::Events, "outputs computed".to_string()));
    /// ```
    pub fn log(&mut self, category: LogCategory, text: impl Into<String>) {
        self.messages.push(LogMessage {
            category,
            text: text.into(),
        });
    }

    /// Logs a warning: the call returns fmi2Warning.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, LogCategory, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Logged;
    /// impl Equations for Logged {
    /// #     fn description() -> ModelDescription {
    /// #         let units = vec![units::SECOND, units::ONE];
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "an output")];
    /// #         ModelDescription { units, variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, values: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         ctx.warning("y is held at 0");
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Logged::description());
    /// let mut fmu = Ode::<Logged>::new(&values);
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// let mut logged = Vec::new();
    /// fmu.drain_log(&mut |m| logged.push((m.category, m.text)));
    /// assert_eq!(logged[0].0, LogCategory::Warning); // the call returns fmi2Warning
    /// ```
    pub fn warning(&mut self, text: impl Into<String>) {
        self.log(LogCategory::Warning, text);
    }

    /// The FMU's unpacked `resources` folder, as the importer named it.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, LogCategory, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Logged;
    /// impl Equations for Logged {
    /// #     fn description() -> ModelDescription {
    /// #         let units = vec![units::SECOND, units::ONE];
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "an output")];
    /// #         ModelDescription { units, variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, values: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         ctx.log(LogCategory::Events, ctx.resources()?.display().to_string());
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Logged::description());
    /// let mut fmu = Ode::<Logged>::new(&values);
    /// fmu.set_resource_location(Some(std::path::Path::new("/tmp/fmu/resources")));
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// let mut logged = Vec::new();
    /// fmu.drain_log(&mut |m| logged.push((m.category, m.text)));
    /// assert_eq!(logged[0].1, "/tmp/fmu/resources");
    /// ```
    pub fn resources(&self) -> Result<&Path, ModelError> {
        self.resources.ok_or_else(|| {
            ModelError::error(
                "the importer gave no resource location (fmuResourceLocation as a file: URI, or resourcePath)",
            )
        })
    }

    /// The bytes of `name` in the resources folder, or an error naming the path.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, LogCategory, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Logged;
    /// impl Equations for Logged {
    /// #     fn description() -> ModelDescription {
    /// #         let units = vec![units::SECOND, units::ONE];
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "an output")];
    /// #         ModelDescription { units, variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, values: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         values.set_real(1, f64::from(ctx.read_resource("y.txt")?[0]));
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Logged::description());
    /// let mut fmu = Ode::<Logged>::new(&values);
    /// let resources = std::env::temp_dir().join(format!("fmu-export-doc-{}", std::process::id()));
    /// std::fs::create_dir_all(&resources).unwrap();
    /// std::fs::write(resources.join("y.txt"), "a").unwrap();
    /// fmu.set_resource_location(Some(&resources));
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 97.0); // b'a'
    /// std::fs::remove_dir_all(&resources).unwrap();
    /// ```
    pub fn read_resource(&self, name: &str) -> Result<Vec<u8>, ModelError> {
        let path = self.resources()?.join(name);
        std::fs::read(&path)
            .map_err(|e| ModelError::error(format!("cannot read {}: {e}", path.display())))
    }

    /// The interface the instance was created for.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, LogCategory, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Logged;
    /// impl Equations for Logged {
    /// #     fn description() -> ModelDescription {
    /// #         let units = vec![units::SECOND, units::ONE];
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "an output")];
    /// #         ModelDescription { units, variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, values: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         let code = if ctx.interface() == Interface::ModelExchange { 1.0 } else { 2.0 };
    ///         values.set_real(1, code);
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Logged::description());
    /// let mut fmu = Ode::<Logged>::new(&values);
    /// fmu.set_interface(Interface::ModelExchange);
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 1.0);
    /// ```
    pub fn interface(&self) -> Interface {
        self.interface
    }
}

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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
    /// # fn ball() -> ModelDescription {
    /// #     let h = Variable::continuous_state(1, "h", "m", "the height").exact(Kind::real("m", Some(1.0)));
    /// #     let v = Variable::state_derivative(2, "der(h)", "m/s", 1, "the speed").depends_on(&[1]);
    /// #     let z = Variable::event_indicator(3, "z", "m", "above the floor").depends_on(&[1]);
    /// #     let e = Variable::real_output(4, "e", "m", "an output").depends_on(&[1]);
    /// #     let me = Capabilities { model_exchange: true, ..Default::default() };
    /// #     let units = vec![units::SECOND, units::METRE, units::METRE_PER_SECOND];
    /// #     let variables = vec![Variable::independent_time(0), h, v, z, e];
    /// #     ModelDescription { units, variables, capabilities: me, ..Default::default() }
    /// # }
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
