//! What an [`Equations`](super::Equations) model gets beside its values.

use super::ModelError;
use crate::calls::Interface;
use crate::model::{LogCategory, LogMessage};
use std::path::Path;

/// What an [`Equations`](super::Equations) model gets beside its values: a logger by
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
    pub(super) messages: &'a mut Vec<LogMessage>,
    pub(super) resources: Option<&'a Path>,
    pub(super) interface: Interface,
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
