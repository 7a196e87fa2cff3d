//! The capability flags of `<CoSimulation>` and `<ModelExchange>`.

/// The capability flags of `<CoSimulation>` and `<ModelExchange>` (FMI 2.0
/// sections 3.3.1 and 4.3.1, FMI 3.0 sections 2.4.2, 3.4 and 4.4), stated
/// honestly: the Co-Simulation ones, and whether the same binary also
/// provides Model Exchange (with the FMU-state and directional-derivative
/// flags of both interfaces the same). The flags not here are fixed:
/// `canNotUseMemoryManagementFunctions` (FMI 2.0) is `true`, the others
/// (`needsExecutionTool`, `canBeInstantiatedOnlyOncePerProcess`,
/// `canRunAsynchronuously`, `providesIntermediateUpdate`, ...) are `false`.
///
/// `Default` is a Co-Simulation FMU with fixed communication steps, Event
/// Mode (FMI 3.0) offered and nothing else; set what the model supports.
///
/// ```
/// use model_description::{units, Capabilities, ModelDescription, Variable};
///
/// let capabilities = Capabilities { can_handle_variable_communication_step_size: true, ..Default::default() };
/// let md = ModelDescription {
///     units: vec![units::SECOND],
///     variables: vec![Variable::independent_time(0)],
///     capabilities,
///     ..Default::default()
/// };
/// assert!(md.to_xml().contains(r#"canHandleVariableCommunicationStepSize="true""#));
/// assert!(!md.to_xml().contains("<ModelExchange")); // Co-Simulation only
/// assert!(md.to_xml_fmi3().unwrap().contains(r#"hasEventMode="true""#));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capabilities {
    /// `<ModelExchange>` is declared too: the continuous states are the
    /// variables with a derivative among them (`Variable::state_derivative`).
    pub model_exchange: bool,
    /// `canHandleVariableCommunicationStepSize`: `fmi2DoStep`/`fmi3DoStep`
    /// accepts a step size other than the previous one.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs` (FMI 2.0 only): the slave interpolates inputs
    /// set with `fmi2SetRealInputDerivatives`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`: the highest order
    /// `fmi2GetRealOutputDerivatives`/`fmi3GetOutputDerivatives` answers (0:
    /// none).
    pub max_output_derivative_order: u32,
    /// `canGetAndSetFMUstate` (FMI 3.0 `canGetAndSetFMUState`): `fmi2GetFMUstate`,
    /// `fmi2SetFMUstate` and `fmi2FreeFMUstate` work.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate` (FMI 3.0 `canSerializeFMUState`): an FMU state
    /// can be serialized to bytes and back.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative` (FMI 3.0: `providesDirectionalDerivatives`
    /// and `providesAdjointDerivatives`): `fmi2GetDirectionalDerivative`
    /// (`fmi3GetDirectionalDerivative`, `fmi3GetAdjointDerivative`) works.
    pub provides_directional_derivative: bool,
    /// FMI 3.0 Co-Simulation `hasEventMode`: an importer may instantiate
    /// with eventModeUsed = true (the export layer refuses it otherwise).
    pub has_event_mode: bool,
    /// Model Exchange: the importer must call fmi2CompletedIntegratorStep
    /// (FMI 2.0 `completedIntegratorStepNotNeeded` = false, FMI 3.0
    /// `needsCompletedIntegratorStep` = true), because the model acts in
    /// it (step events, state selection).
    pub needs_completed_integrator_step: bool,
}

impl Default for Capabilities {
    fn default() -> Self {
        Self {
            model_exchange: false,
            can_handle_variable_communication_step_size: false,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_get_and_set_fmu_state: false,
            can_serialize_fmu_state: false,
            provides_directional_derivative: false,
            has_event_mode: true,
            needs_completed_integrator_step: false,
        }
    }
}

impl Capabilities {
    /// The flags as the GUID hashes them: the seven of the first version
    /// in their original notation, then a flag added later only where it
    /// differs from the value every FMU had before it existed, so an FMU
    /// that does not use a new flag keeps its GUID.
    pub(crate) fn fingerprint(&self) -> String {
        let mut s = format!(
            "Capabilities {{ model_exchange: {}, can_handle_variable_communication_step_size: {}, can_interpolate_inputs: {}, max_output_derivative_order: {}, can_get_and_set_fmu_state: {}, can_serialize_fmu_state: {}, provides_directional_derivative: {} }}",
            self.model_exchange,
            self.can_handle_variable_communication_step_size,
            self.can_interpolate_inputs,
            self.max_output_derivative_order,
            self.can_get_and_set_fmu_state,
            self.can_serialize_fmu_state,
            self.provides_directional_derivative
        );
        if !self.has_event_mode {
            s.push_str(" no event mode");
        }
        if self.needs_completed_integrator_step {
            s.push_str(" needs completed integrator step");
        }
        s
    }
}
