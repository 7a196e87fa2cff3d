//! The calls of an instance a run needs besides those of `mod.rs`: Integer
//! and Boolean values read, and whether the FMU ended the simulation.

use super::*;
use crate::fmi2_api::status_kind::{LAST_SUCCESSFUL_TIME, TERMINATED};

impl Slave<'_> {
    /// fmi2GetInteger of `vrs` into `values`.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let s = unsafe {
            (self.fmu.functions.get_integer)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetInteger", s)
    }

    /// fmi2GetBoolean of `vrs` into `values`.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let mut v: Vec<c_int> = vec![0; vrs.len()];
        let s = unsafe {
            (self.fmu.functions.get_boolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                v.as_mut_ptr(),
            )
        };
        self.check("fmi2GetBoolean", s)?;
        for (value, raw) in values.iter_mut().zip(v) {
            *value = raw != 0;
        }
        Ok(())
    }

    /// After an fmi2DoStep that returned fmi2Discard: whether the slave
    /// ended the simulation (fmi2GetBooleanStatus of fmi2Terminated, FMI
    /// 2.0 4.2.3); false if it cannot say.
    pub fn terminated(&mut self) -> bool {
        let mut terminated = 0;
        let s = unsafe {
            (self.fmu.functions.get_boolean_status)(self.component, TERMINATED, &mut terminated)
        };
        s == OK && terminated != 0
    }

    /// After an fmi2DoStep that returned fmi2Discard: the time up to which
    /// the step succeeded (fmi2GetRealStatus of fmi2LastSuccessfulTime, FMI
    /// 2.0 4.2.3), if the slave says.
    pub fn last_successful_time(&mut self) -> Option<f64> {
        let mut time = 0.0;
        let s = unsafe {
            (self.fmu.functions.get_real_status)(self.component, LAST_SUCCESSFUL_TIME, &mut time)
        };
        (s == OK).then_some(time)
    }
}
