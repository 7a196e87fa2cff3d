//! The errors of an [`Equations`](super::Equations) model and the status
//! they end a call with.

/// How a model error ends the call. A Discard leaves the instance as it
/// was, and the layer asks [`Model::error_was_discard`](crate::Model::error_was_discard) once per error:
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

/// An error of an [`Equations`](super::Equations) model, with the status it returns. A plain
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
