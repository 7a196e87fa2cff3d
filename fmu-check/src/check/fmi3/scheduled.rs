//! The Scheduled Execution probe of an FMI 3.0 FMU (FMI 3.0 chapter 5):
//! instantiated for it, initialized, and each input clock the importer
//! schedules (not a countdown clock, whose ticks the FMU announces)
//! activated at three instants; every call of that sequence must be
//! answered, and the outputs of the activated partition readable.

use super::*;

impl Probe3<'_> {
    pub(super) fn scheduled_execution(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        if !self.fmu.offers(Interface3::ScheduledExecution) {
            return Ok(findings);
        }
        let refused = |what: &str, e: anyhow::Error| {
            self.violation(
                "scheduled-execution-call-refused",
                "FMI 3.0 5.2: the calling sequence of Scheduled Execution",
                format!("{what}: {e:#}"),
            )
        };
        trace("fmi3InstantiateScheduledExecution");
        let mut s = match self.fmu.instantiate_se("check3-se") {
            Ok(s) => s,
            Err(e) => return Ok(vec![refused("fmi3InstantiateScheduledExecution", e)]),
        };
        if let Err(e) = self.enter_initialization(&mut s) {
            return Ok(vec![refused("fmi3EnterInitializationMode", e)]);
        }
        trace("fmi3ExitInitializationMode");
        if let Err(e) = s.exit_initialization_mode() {
            return Ok(vec![refused("fmi3ExitInitializationMode", e)]);
        }
        let d = &self.fmu.description;
        let clocks: Vec<&Variable3> = d
            .variables
            .iter()
            .filter(|v| v.type_name == "Clock" && v.causality == "input")
            .filter(|v| v.interval_variability.as_deref() != Some("countdown"))
            .collect();
        let interval = self.step_size().max(1e-3);
        for k in 0..3 {
            let t = k as f64 * interval;
            for clock in &clocks {
                trace("fmi3ActivateModelPartition");
                // SAFETY: our instance; an input clock of the description.
                let status = unsafe {
                    (self.fmu.api.activate_model_partition)(s.c, clock.value_reference, t)
                };
                if let Err(e) = s.check("fmi3ActivateModelPartition", status) {
                    findings.push(refused(
                        &format!("fmi3ActivateModelPartition({}, t = {t} s)", clock.name),
                        e,
                    ));
                    return Ok(findings);
                }
                let computed = d.variables.iter().filter(|v| {
                    v.causality == "output"
                        && v.type_name != "Clock"
                        && v.clocks.contains(&clock.value_reference)
                });
                for v in computed {
                    if let Err(e) = self.get(&mut s, v) {
                        findings.push(refused(
                            &format!("reading {} after its partition ran", v.name),
                            e,
                        ));
                    }
                }
            }
        }
        trace("fmi3Terminate");
        if let Err(e) = s.terminate() {
            findings.push(refused("fmi3Terminate", e));
        }
        Ok(findings)
    }
}
