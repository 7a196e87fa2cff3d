//! The calls of an instance a run needs besides those of `mod.rs`: Integer
//! and Boolean values read, and whether the FMU ended the simulation.

use super::*;
use crate::fmi2_api::status_kind::TERMINATED;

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
}
