//! The model-exchange calls of an instance made with
//! [`Fmu::instantiate_model_exchange`](super::Fmu::instantiate_model_exchange):
//! the importer's side of FMI 2.0 section 3.2.

use super::*;
use crate::fmi2_api::EventInfo;

/// What fmi2NewDiscreteStates answered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteStates {
    /// newDiscreteStatesNeeded: call fmi2NewDiscreteStates again.
    pub new_discrete_states_needed: bool,
    /// terminateSimulation.
    pub terminate_simulation: bool,
    /// valuesOfContinuousStatesChanged.
    pub values_of_continuous_states_changed: bool,
    /// nextEventTime, if nextEventTimeDefined.
    pub next_event_time: Option<f64>,
}

impl Slave<'_> {
    fn me(&self) -> Result<&Fmi2ModelExchangeApi> {
        self.fmu.model_exchange_api()
    }

    /// The number of continuous states (`<Derivatives>`).
    pub fn state_count(&self) -> usize {
        self.fmu.description.derivatives.len()
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.me()?.enter_event_mode)(self.component) };
        self.check("fmi2EnterEventMode", s)
    }

    /// fmi2NewDiscreteStates.
    pub fn new_discrete_states(&mut self) -> Result<DiscreteStates> {
        let mut info = EventInfo {
            new_discrete_states_needed: 0,
            terminate_simulation: 0,
            nominals_of_continuous_states_changed: 0,
            values_of_continuous_states_changed: 0,
            next_event_time_defined: 0,
            next_event_time: 0.0,
        };
        let s = unsafe { (self.me()?.new_discrete_states)(self.component, &mut info) };
        self.check("fmi2NewDiscreteStates", s)?;
        Ok(DiscreteStates {
            new_discrete_states_needed: info.new_discrete_states_needed != 0,
            terminate_simulation: info.terminate_simulation != 0,
            values_of_continuous_states_changed: info.values_of_continuous_states_changed != 0,
            next_event_time: (info.next_event_time_defined != 0).then_some(info.next_event_time),
        })
    }

    /// The event iteration after initialization or an event: until no new
    /// discrete states are needed. Err if the FMU asks to terminate.
    pub fn settle_events(&mut self) -> Result<DiscreteStates> {
        let d = self.iterate_events()?;
        if d.terminate_simulation {
            bail!(
                "{} asked to terminate the simulation: {}",
                self.fmu.description.model_identifier,
                self.log_messages().last().cloned().unwrap_or_default()
            );
        }
        Ok(d)
    }

    /// The event iteration: until no new discrete states are needed, or the
    /// FMU asks to terminate (for a caller that ends the run there).
    pub fn iterate_events(&mut self) -> Result<DiscreteStates> {
        for _ in 0..1000 {
            let d = self.new_discrete_states()?;
            if d.terminate_simulation || !d.new_discrete_states_needed {
                return Ok(d);
            }
        }
        bail!("the event iteration did not end after 1000 fmi2NewDiscreteStates")
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.me()?.enter_continuous_time_mode)(self.component) };
        self.check("fmi2EnterContinuousTimeMode", s)
    }

    /// fmi2CompletedIntegratorStep: (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool)> {
        let (mut enter, mut terminate) = (0, 0);
        let s = unsafe {
            (self.me()?.completed_integrator_step)(self.component, 1, &mut enter, &mut terminate)
        };
        self.check("fmi2CompletedIntegratorStep", s)?;
        Ok((enter != 0, terminate != 0))
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Result<()> {
        let s = unsafe { (self.me()?.set_time)(self.component, t) };
        self.check("fmi2SetTime", s)
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        let s = unsafe { (self.me()?.set_continuous_states)(self.component, x.as_ptr(), x.len()) };
        self.check("fmi2SetContinuousStates", s)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<()> {
        let s =
            unsafe { (self.me()?.get_continuous_states)(self.component, x.as_mut_ptr(), x.len()) };
        self.check("fmi2GetContinuousStates", s)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        let s = unsafe { (self.me()?.get_derivatives)(self.component, dx.as_mut_ptr(), dx.len()) };
        self.check("fmi2GetDerivatives", s)
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        let s =
            unsafe { (self.me()?.get_event_indicators)(self.component, z.as_mut_ptr(), z.len()) };
        self.check("fmi2GetEventIndicators", s)
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, nominal: &mut [f64]) -> Result<()> {
        let s = unsafe {
            (self.me()?.get_nominals_of_continuous_states)(
                self.component,
                nominal.as_mut_ptr(),
                nominal.len(),
            )
        };
        self.check("fmi2GetNominalsOfContinuousStates", s)
    }
}
