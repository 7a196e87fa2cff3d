//! What a model provides to the export layer.

use crate::calls::Interface;
use crate::values::Values;
use model_description::ModelDescription;

pub use crate::instance::Category as LogCategory;

/// What an event update changed (fmi2NewDiscreteStates' fmi2EventInfo,
/// fmi3UpdateDiscreteStates' output arguments). `Default`: nothing, the
/// event iteration is complete and no time event is scheduled.
///
/// ```
/// use fmu_export::model_description::{ModelDescription, Variable};
/// use fmu_export::{Context, Equations, EventUpdate, Model, ModelError, Ode, Values};
///
/// /// A time event on every whole second.
/// #[derive(Default)]
/// struct Ticker;
///
/// impl Equations for Ticker {
///     fn description() -> ModelDescription {
///         ModelDescription { variables: vec![Variable::independent_time(0)], ..Default::default() }
///     }
///     fn event_update(&mut self, _: &mut Values, _: &mut [f64], t: f64, _: &mut Context) -> Result<EventUpdate, ModelError> {
///         Ok(EventUpdate { next_event_time_s: Some(t.floor() + 1.0), ..Default::default() })
///     }
/// }
///
/// let mut values = Values::from_description(&Ticker::description());
/// let update = Ode::<Ticker>::new(&values).event_update(&mut values, 2.5).unwrap();
/// assert_eq!(update.next_event_time_s, Some(3.0));
/// assert!(!update.discrete_states_need_update && !update.states_changed);
/// assert_eq!(update.terminate, None);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventUpdate {
    /// Another iteration is needed (a discrete state changed what it depends on).
    pub discrete_states_need_update: bool,
    /// The simulation must end, for this reason (logged as a warning).
    pub terminate: Option<String>,
    /// The continuous states were reset (valuesOfContinuousStatesChanged):
    /// the importer reads them again.
    pub states_changed: bool,
    /// The nominals changed (nominalsOfContinuousStatesChanged).
    pub nominals_changed: bool,
    /// The next time event (nextEventTime), if one is scheduled.
    pub next_event_time_s: Option<f64>,
}

/// One message a model asks the layer to log ([`Model::drain_log`]).
///
/// ```
/// use fmu_export::{ffi, LogCategory, LogMessage};
///
/// let message = LogMessage { category: LogCategory::Warning, text: "u clipped to 10 A".into() };
/// // A warning makes the call that logged it return fmi2Warning.
/// assert_eq!(message.category.status(), ffi::FMI2_WARNING);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    /// The category it goes under (and so its status).
    pub category: LogCategory,
    /// The message.
    pub text: String,
}

/// A model for Co-Simulation and, if its description declares it
/// (`Capabilities::model_exchange`), Model Exchange. The export layer owns
/// the FMI state machines, the argument and range checks and the values of
/// all variables; the model only computes.
///
/// Model Exchange: the continuous states are the variables with a derivative
/// in the description, `n` of them in the order of
/// `ModelDescription::continuous_states`. Between the calls of the importer's
/// solver the model holds its state vector; outputs (`update_outputs`) and
/// derivatives are functions of it, of the time and of the inputs.
///
/// Errors are plain text: the export layer adds the function name, logs the
/// text and returns fmi2Error.
///
/// A model without states, y = 2 u, that writes its own step (a model with
/// equations is shorter as [`Equations`](crate::Equations)):
///
/// ```
/// use fmu_export::model_description::{units, ModelDescription, Variable};
/// use fmu_export::{Model, Values};
///
/// struct Twice;
///
/// impl Model for Twice {
///     fn description() -> ModelDescription {
///         let u = Variable::real_input(0, "u", "1", 0.0, "the input");
///         let y = Variable::real_output(1, "y", "1", "y = 2 u").depends_on(&[0]);
///         ModelDescription { units: vec![units::ONE], variables: vec![u, y], ..Default::default() }
///     }
///     fn new(_: &Values) -> Self { Twice }
///     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) }
///     fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
///     fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
///     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) }
///     fn save_state(&self) -> Vec<f64> { Vec::new() }
///     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) }
///     fn partial_derivative(&self, _: &Values, output: u32, input: u32, _: bool) -> f64 {
///         if (output, input) == (1, 0) { 2.0 } else { 0.0 }
///     }
/// }
///
/// assert_eq!(Twice::description().validate(), Ok(()));
/// let mut values = Values::from_description(&Twice::description());
/// values.set_real(0, 1.5);
/// Twice.do_step(&mut values, 0.0, 0.1).unwrap();
/// assert_eq!(values.real(1), 3.0);
/// // fmu_export::export_fmu!(Twice); in a cdylib makes it an FMU.
/// ```
pub trait Model: Sized + 'static {
    /// The variable table. Called once per process; the result is kept.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(Twice::description().outputs().count(), 1);
    /// ```
    fn description() -> ModelDescription;

    /// A fresh model, as just instantiated. `values` holds the start values.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(values.real(0), 0.0); // the start values it is made from
    /// ```
    fn new(values: &Values) -> Self;

    /// In Initialization Mode, where the equations are active (FMI 2.0,
    /// 4.2.4): the outputs computed from the inputs and parameters as they are
    /// now. Called when an output is read after a known changed. An error
    /// refuses the read (with the text) and changes nothing.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// values.set_real(0, 4.0); // in Initialization Mode
    /// twice.initial_outputs(&mut values).unwrap();
    /// assert_eq!(values.real(1), 8.0);
    /// ```
    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String>;

    /// fmi2ExitInitializationMode: check the parameters together (single
    /// values were range-checked when set), build what they define and write
    /// the outputs. `prepared`: [`Model::initial_outputs`] succeeded on
    /// exactly these values, so what it built can be reused. On error the
    /// instance stays in initialization mode, so the importer can correct the
    /// parameters and try again.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// values.set_real(0, 1.0);
    /// twice.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 2.0);
    /// ```
    fn initialize(
        &mut self,
        values: &mut Values,
        start_time_s: f64,
        prepared: bool,
    ) -> Result<(), String>;

    /// Between steps, after an input or tunable parameter was set: brings
    /// the outputs up to date (those with direct feedthrough change).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// values.set_real(0, -1.0); // an input set between steps
    /// twice.update_outputs(&mut values);
    /// assert_eq!(values.real(1), -2.0);
    /// ```
    fn update_outputs(&mut self, values: &mut Values);

    /// Advances from `time_s` by `step_s` > 0 using the inputs in `values`,
    /// and writes the outputs at `time_s + step_s`. An error puts the
    /// instance into the error state.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// values.set_real(0, 0.5);
    /// twice.do_step(&mut values, 0.0, 1e-3).unwrap();
    /// assert_eq!(values.real(1), 1.0);
    /// ```
    fn do_step(&mut self, values: &mut Values, time_s: f64, step_s: f64) -> Result<(), String>;

    /// The model's own memory (beyond the variable values, which the export
    /// layer saves itself) as numbers, for FMU states.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert!(twice.save_state().is_empty()); // no memory beyond the values
    /// ```
    fn save_state(&self) -> Vec<f64>;

    /// Rebuilds the model from variable values and numbers written by
    /// [`Model::save_state`]. An error refuses the FMU state.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let saved = twice.save_state();
    /// assert!(Twice::restore_state(&values, &saved).is_ok());
    /// ```
    fn restore_state(values: &Values, saved: &[f64]) -> Result<Self, String>;

    /// The partial derivative of the Real output `output` with respect to the
    /// Real input `input` at the current point (fmi2GetDirectionalDerivative):
    /// of the initial value (`initializing`, Initialization Mode, the
    /// InitialUnknowns relation) or of the value between steps (the Outputs
    /// relation). It must be zero exactly where the description declares no
    /// dependency. In Model Exchange `output` may also be a state
    /// derivative and `input` a continuous state (the Derivatives relation
    /// and the outputs' dependence on the states).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.partial_derivative(&values, 1, 0, false), 2.0); // dy/du
    /// ```
    fn partial_derivative(
        &self,
        values: &Values,
        output: u32,
        input: u32,
        initializing: bool,
    ) -> f64;

    /// The `order`-th time derivative (1 ..= maxOutputDerivativeOrder) of the
    /// Real output `output` at the current time (fmi2GetRealOutputDerivatives).
    /// Where the model does not know a derivative it answers 0 (section
    /// 4.2.1 lets an FMU that declares the order answer it).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.output_derivative(&values, 1, 1), 0.0); // the default
    /// ```
    fn output_derivative(&self, values: &Values, output: u32, order: u32) -> f64 {
        let _ = (values, output, order);
        0.0
    }

    /// The `order`-th time derivative of the Real input `input`, to be used
    /// over the next communication step (fmi2SetRealInputDerivatives).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// // The default refuses, with why:
    /// assert_eq!(twice.set_input_derivative(0, 1, 0.1), Err("this model does not interpolate its inputs".into()));
    /// ```
    fn set_input_derivative(&mut self, input: u32, order: u32, value: f64) -> Result<(), String> {
        let _ = (input, order, value);
        Err("this model does not interpolate its inputs".into())
    }

    /// A tunable parameter was changed between steps; `values` holds the new
    /// values. An error undoes the change.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.parameters_changed(&values), Ok(())); // the default accepts
    /// ```
    fn parameters_changed(&mut self, values: &Values) -> Result<(), String> {
        let _ = values;
        Ok(())
    }

    /// The interface the instance was created for; called after `new` and
    /// after `restore_state`, before anything else.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Probe; // y tells what the layer handed over
    /// impl Equations for Probe {
    /// #     fn description() -> ModelDescription {
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "a probe")];
    /// #         ModelDescription { units: vec![units::SECOND, units::ONE], variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, v: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         v.set_real(1, if ctx.interface() == Interface::ModelExchange { 1.0 } else { 2.0 });
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Probe::description());
    /// let mut fmu = Ode::<Probe>::new(&values);
    /// fmu.set_interface(Interface::ModelExchange); // as fmi2Instantiate does for fmi2ModelExchange
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 1.0);
    /// ```
    fn set_interface(&mut self, interface: Interface) {
        let _ = interface;
    }

    /// Model Exchange: the continuous states (`x.len()` of them, as the
    /// description declares). Before initialization: their start values.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let mut x = [7.0];
    /// twice.continuous_states(&mut x);
    /// assert_eq!(x, [0.0]); // the default writes zeros
    /// ```
    fn continuous_states(&self, x: &mut [f64]) {
        x.fill(0.0);
    }

    /// Model Exchange: the solver's new state vector (finite, checked by
    /// the layer). An error refuses it and changes nothing.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.set_continuous_states(&[1.0]), Err("this model has no continuous states".into()));
    /// ```
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        let _ = x;
        Err("this model has no continuous states".into())
    }

    /// Model Exchange: the state derivatives at `time_s` for the present
    /// states and inputs. An error is fmi2Error (the instance enters the
    /// error state); a value that is not finite is refused by the layer.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let mut dx: [f64; 0] = [];
    /// assert_eq!(twice.derivatives(&values, 0.0, &mut dx), Ok(()));
    /// ```
    fn derivatives(&mut self, values: &Values, time_s: f64, dx: &mut [f64]) -> Result<(), String> {
        let _ = (values, time_s);
        dx.fill(0.0);
        Ok(())
    }

    /// Model Exchange: the nominal magnitudes of the states (the solver's
    /// error weights).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let mut nominal = [0.0; 2];
    /// twice.nominals(&mut nominal);
    /// assert_eq!(nominal, [1.0, 1.0]); // the default
    /// ```
    fn nominals(&self, nominal: &mut [f64]) {
        nominal.fill(1.0);
    }

    /// Model Exchange: the event indicators (`numberOfEventIndicators` of
    /// them) at `time_s`; a sign change is a state event.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let mut z = [0.0];
    /// twice.event_indicators(&values, 0.0, &mut z).unwrap();
    /// assert_eq!(z, [1.0]); // the default: positive, never an event
    /// ```
    fn event_indicators(
        &mut self,
        values: &Values,
        time_s: f64,
        z: &mut [f64],
    ) -> Result<(), String> {
        let _ = (values, time_s);
        z.fill(1.0);
        Ok(())
    }

    /// Model Exchange (and FMI 3.0 Co-Simulation's Event Mode),
    /// fmi2NewDiscreteStates / fmi3UpdateDiscreteStates: handles the event
    /// at `time_s` and says what changed ([`EventUpdate`]: another
    /// iteration, new state values or nominals, the next time event, or the
    /// end of the simulation). An error is fmi2Error (the error state).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.event_update(&mut values, 0.0), Ok(EventUpdate::default()));
    /// ```
    fn event_update(&mut self, values: &mut Values, time_s: f64) -> Result<EventUpdate, String> {
        let _ = (values, time_s);
        Ok(EventUpdate::default())
    }

    /// Model Exchange, fmi2CompletedIntegratorStep: the importer's solver
    /// accepted a step ending at `time_s`. `Ok(true)` asks for Event Mode (a
    /// step event). The layer calls it whenever the importer does; a model
    /// that acts here declares `Capabilities::needs_completed_integrator_step`,
    /// so that importers must call it.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.completed_integrator_step(&mut values, 0.1), Ok(false)); // no step event
    /// ```
    fn completed_integrator_step(
        &mut self,
        values: &mut Values,
        time_s: f64,
    ) -> Result<bool, String> {
        let _ = (values, time_s);
        Ok(false)
    }

    /// The FMU's unpacked `resources` folder, if the importer named one
    /// (FMI 2.0 fmuResourceLocation, decoded from its file URI; FMI 3.0
    /// resourcePath). Called after `new` and `restore_state`, with
    /// [`Model::set_interface`].
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable};
    /// # use fmu_export::{calls::Interface, Context, Equations, Model, ModelError, Ode, Values};
    /// #[derive(Default)]
    /// struct Probe; // y tells what the layer handed over
    /// impl Equations for Probe {
    /// #     fn description() -> ModelDescription {
    /// #         let variables = vec![Variable::independent_time(0), Variable::real_output(1, "y", "1", "a probe")];
    /// #         ModelDescription { units: vec![units::SECOND, units::ONE], variables, ..Default::default() }
    /// #     }
    ///     fn outputs(&mut self, v: &mut Values, _: &[f64], _t: f64, ctx: &mut Context) -> Result<(), ModelError> {
    ///         v.set_real(1, ctx.resources()?.components().count() as f64);
    ///         Ok(())
    ///     }
    /// }
    /// let mut values = Values::from_description(&Probe::description());
    /// let mut fmu = Ode::<Probe>::new(&values);
    /// fmu.set_resource_location(Some(std::path::Path::new("/unpacked/resources")));
    /// fmu.initialize(&mut values, 0.0, false).unwrap();
    /// assert_eq!(values.real(1), 3.0); // "/", "unpacked", "resources"
    /// ```
    fn set_resource_location(&mut self, resources: Option<&std::path::Path>) {
        let _ = resources;
    }

    /// Messages the model wants logged since the last call (the layer asks
    /// after every call into the model and sends them to the importer's
    /// logger under their category; a warning makes the call return
    /// fmi2Warning).
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// let mut count = 0;
    /// twice.drain_log(&mut |_| count += 1);
    /// assert_eq!(count, 0); // the default logs nothing
    /// ```
    fn drain_log(&mut self, sink: &mut dyn FnMut(LogMessage)) {
        let _ = sink;
    }

    /// Whether the error the model has just returned is a Discard (the call
    /// returns fmi2Discard and the instance keeps its state: a solver may
    /// retry with a smaller step) rather than an Error. Asked once per error.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert!(!twice.error_was_discard()); // the default: every error is fmi2Error
    /// ```
    fn error_was_discard(&mut self) -> bool {
        false
    }

    /// Co-Simulation: the time at which the model asked, during the last
    /// `do_step`, to end the simulation (its event update said terminate).
    /// The step then ends there: fmi2DoStep returns fmi2Discard with
    /// fmi2Terminated true and fmi2LastSuccessfulTime that time, fmi3DoStep
    /// sets terminateSimulation.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.terminated_at(), None);
    /// ```
    fn terminated_at(&self) -> Option<f64> {
        None
    }

    /// Model Exchange: writes the locals the description declares (the
    /// states and their derivatives) into `values`, for fmi2GetReal.
    ///
    /// ```
    /// # use fmu_export::model_description::{units, ModelDescription, Variable as V};
    /// # use fmu_export::{EventUpdate, Model, Values};
    /// # struct Twice; // y = 2 u, the trait's example
    /// # impl Model for Twice { fn description() -> ModelDescription { ModelDescription { units: vec![units::ONE], variables: vec![V::real_input(0, "u", "1", 0.0, "the input"), V::real_output(1, "y", "1", "y = 2 u").depends_on(&[0])], ..Default::default() } }
    /// #     fn new(_: &Values) -> Self { Twice } fn update_outputs(&mut self, v: &mut Values) { v.set_real(1, 2.0 * v.real(0)) }
    /// #     fn initial_outputs(&mut self, v: &mut Values) -> Result<(), String> { self.update_outputs(v); Ok(()) } fn initialize(&mut self, v: &mut Values, _t: f64, _: bool) -> Result<(), String> { self.initial_outputs(v) }
    /// #     fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64) -> Result<(), String> { self.initial_outputs(v) } fn save_state(&self) -> Vec<f64> { Vec::new() }
    /// #     fn restore_state(_: &Values, _: &[f64]) -> Result<Self, String> { Ok(Twice) } fn partial_derivative(&self, _: &Values, y: u32, u: u32, _: bool) -> f64 { if (y, u) == (1, 0) { 2.0 } else { 0.0 } } }
    /// let mut values = Values::from_description(&Twice::description());
    /// let mut twice = Twice::new(&values);
    /// # let _ = (&mut values, &mut twice);
    /// assert_eq!(twice.update_locals(&mut values, 0.0), Ok(()));
    /// ```
    fn update_locals(&mut self, values: &mut Values, time_s: f64) -> Result<(), String> {
        let _ = (values, time_s);
        Ok(())
    }
}
