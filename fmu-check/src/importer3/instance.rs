//! One FMI 3.0 instance of an [`Fmu3`]: the calls of the importer's
//! sequences (initialization, steps, events, FMU states), each checked.

use super::Fmu3;
use crate::fmi3_api::{Instance, Status};
use anyhow::{bail, Result};

/// One instance; freed when dropped.
pub struct Instance3<'a> {
    /// The FMU it is an instance of.
    pub fmu: &'a Fmu3,
    /// The fmi3Instance.
    pub c: Instance,
}

impl Instance3<'_> {
    /// `status` as a result, with the FMU's messages on failure.
    pub fn check(&self, what: &str, status: Status) -> Result<()> {
        if status > fmu_ffi::fmi3::FMI3_WARNING {
            bail!(
                "{what} returned {status}: {}",
                self.fmu.take_log().join("; ")
            );
        }
        Ok(())
    }

    /// fmi3EnterInitializationMode: no tolerance, start time `start`, stop time `stop` if given.
    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        // SAFETY: our instance.
        let s = unsafe {
            (self.fmu.api.enter_initialization_mode)(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: our instance.
        let s = unsafe { (self.fmu.api.exit_initialization_mode)(self.c) };
        self.check("fmi3ExitInitializationMode", s)
    }

    /// fmi3GetFloat64 of `vrs` into `values`.
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: our instance and arrays of the given lengths.
        let s = unsafe {
            (self.fmu.api.get_float64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetFloat64", s)
    }

    /// fmi3SetFloat64.
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: our instance and arrays of the given lengths.
        let s = unsafe {
            (self.fmu.api.set_float64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetFloat64", s)
    }

    /// fmi3DoStep; an error if it asks for event handling or returns early.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let (event, terminate, early) = self.do_step_flags(t, h)?;
        if event || terminate || early {
            bail!("fmi3DoStep at t = {t} s: eventHandlingNeeded {event}, terminateSimulation {terminate}, earlyReturn {early}");
        }
        Ok(())
    }

    /// fmi3DoStep: (eventHandlingNeeded, terminateSimulation, earlyReturn).
    pub fn do_step_flags(&mut self, t: f64, h: f64) -> Result<(bool, bool, bool)> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        // SAFETY: our instance and output variables.
        let s = unsafe {
            (self.fmu.api.do_step)(
                self.c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        self.check("fmi3DoStep", s)?;
        Ok((event, terminate, early))
    }

    /// fmi3UpdateDiscreteStates: its flags (discreteStatesNeedUpdate,
    /// terminateSimulation, nominalsOfContinuousStatesChanged,
    /// valuesOfContinuousStatesChanged, nextEventTimeDefined).
    pub fn update_discrete_states(&mut self) -> Result<[bool; 5]> {
        let mut flags = [false; 5];
        let mut next = 0.0;
        let [a, b, c, d, e] = &mut flags;
        // SAFETY: our instance and output variables.
        let s = unsafe { (self.fmu.api.update_discrete_states)(self.c, a, b, c, d, e, &mut next) };
        self.check("fmi3UpdateDiscreteStates", s)?;
        Ok(flags)
    }

    /// fmi3EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Result<()> {
        // SAFETY: our instance.
        let s = unsafe { (self.fmu.api.enter_event_mode)(self.c) };
        self.check("fmi3EnterEventMode", s)
    }

    /// fmi3EnterStepMode.
    pub fn enter_step_mode(&mut self) -> Result<()> {
        // SAFETY: our instance.
        let s = unsafe { (self.fmu.api.enter_step_mode)(self.c) };
        self.check("fmi3EnterStepMode", s)
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        // SAFETY: our instance.
        let s = unsafe { (self.fmu.api.terminate)(self.c) };
        self.check("fmi3Terminate", s)
    }

    /// Serializes the instance's FMU state (get, size, serialize, free).
    pub fn serialize_state(&mut self) -> Result<Vec<u8>> {
        let api = &self.fmu.api;
        let mut state = std::ptr::null_mut();
        // SAFETY: our instance; the state is freed below.
        unsafe {
            self.check("fmi3GetFMUState", (api.get_fmu_state)(self.c, &mut state))?;
            let mut n = 0;
            self.check(
                "fmi3SerializedFMUStateSize",
                (api.serialized_fmu_state_size)(self.c, state, &mut n),
            )?;
            let mut bytes = vec![0u8; n];
            self.check(
                "fmi3SerializeFMUState",
                (api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr(), n),
            )?;
            self.check("fmi3FreeFMUState", (api.free_fmu_state)(self.c, &mut state))?;
            Ok(bytes)
        }
    }

    /// Restores a serialized FMU state into this instance.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<()> {
        let api = &self.fmu.api;
        let mut state = std::ptr::null_mut();
        // SAFETY: our instance; the state is freed below.
        unsafe {
            self.check(
                "fmi3DeserializeFMUState",
                (api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut state),
            )?;
            self.check("fmi3SetFMUState", (api.set_fmu_state)(self.c, state))?;
            self.check("fmi3FreeFMUState", (api.free_fmu_state)(self.c, &mut state))
        }
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: our instance, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}
