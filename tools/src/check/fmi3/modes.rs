//! The FMI 3.0 probes of the modes: Event Mode of a Co-Simulation instance
//! created with eventModeUsed, and Model Exchange.

use super::*;

impl Probe3<'_> {
    /// hasEventMode = true: an instance created with eventModeUsed goes
    /// through Event Mode after initialization and whenever the master
    /// enters it (FMI 3.0 4.2); each call of that path must be answered.
    /// An FMU with no discrete states should then step as one created
    /// without; where it does not (an FMU with discrete states may have
    /// reasons), a warning.
    pub(super) fn event_mode(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        if !self.fmu.description.flag("hasEventMode") {
            return Ok(findings);
        }
        let refused = |what: &str, e: anyhow::Error| {
            self.violation(
                "event-mode-call-refused",
                "FMI 3.0 4.2: hasEventMode: the FMU supports Event Mode in Co-Simulation",
                format!("{what} on an instance created with eventModeUsed = true: {e}"),
            )
        };
        let outputs = self.outputs();
        let inputs: Vec<u32> = self.inputs().iter().map(|v| v.value_reference).collect();
        let h = 1e-3;
        let mut plain = self.initializing()?;
        plain.exit_initialization_mode()?;
        let mut evented = match self.fmu.instantiate_cs_with_event_mode("check3-event-mode") {
            Ok(s) => s,
            Err(e) => return Ok(vec![refused("fmi3InstantiateCoSimulation", e)]),
        };
        evented.enter_initialization_mode(0.0, None)?;
        for (name, value) in &self.options.starts {
            self.set_start(&mut evented, name, value)?;
        }
        evented.exit_initialization_mode()?;
        // The event iteration after initialization, then between steps 5 and
        // 6 with the inputs moved there (and between the steps of the other).
        let mut differ = None;
        for k in 0..10 {
            if k == 0 || k == 5 {
                if k == 5 {
                    trace("fmi3EnterEventMode");
                    if let Err(e) = evented.enter_event_mode() {
                        return Ok(vec![refused("fmi3EnterEventMode", e)]);
                    }
                    let mut u = vec![0.0; inputs.len()];
                    plain.get_float64(&inputs, &mut u)?;
                    let moved: Vec<f64> = u.iter().map(|v| v + 0.01 * v.abs().max(1e-3)).collect();
                    plain.set_float64(&inputs, &moved)?;
                    evented.set_float64(&inputs, &moved)?;
                }
                trace("fmi3UpdateDiscreteStates");
                match evented.update_discrete_states() {
                    Ok([_, true, ..]) => {
                        findings.push(Finding::new(self.name, Severity::Warning, "event-mode-terminates", "FMI 3.0 4.2: Event Mode in Co-Simulation", format!("fmi3UpdateDiscreteStates before step {k} asks to terminate the simulation"), false));
                        return Ok(findings);
                    }
                    Ok(_) => {}
                    Err(e) => return Ok(vec![refused("fmi3UpdateDiscreteStates", e)]),
                }
                trace("fmi3EnterStepMode");
                if let Err(e) = evented.enter_step_mode() {
                    return Ok(vec![refused("fmi3EnterStepMode", e)]);
                }
            }
            let (mut a, mut b) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
            plain.get_float64(&outputs, &mut a)?;
            evented.get_float64(&outputs, &mut b)?;
            if differ.is_none() {
                if let Some(i) = (0..outputs.len()).find(|&i| a[i].to_bits() != b[i].to_bits()) {
                    differ = Some(format!(
                        "{} at t = {} s: {} without Event Mode, {} with",
                        self.name_of(outputs[i]),
                        k as f64 * h,
                        a[i],
                        b[i]
                    ));
                }
            }
            trace("fmi3DoStep");
            plain.do_step(k as f64 * h, h)?;
            if let Err(e) = evented.do_step(k as f64 * h, h) {
                return Ok(vec![refused("fmi3DoStep after fmi3EnterStepMode", e)]);
            }
        }
        if let Some(d) = differ {
            findings.push(Finding::new(
                self.name,
                Severity::Warning,
                "event-mode-changes-results",
                "FMI 3.0 4.2: Event Mode in Co-Simulation",
                format!("the same inputs give other outputs with eventModeUsed = true: {d}"),
                false,
            ));
        }
        Ok(findings)
    }

    /// Model Exchange in Continuous-Time Mode: each state derivative
    /// against central differences in each state and input, the dependencies
    /// of ContinuousStateDerivative and the directional derivatives; the
    /// counts against the description.
    pub(super) fn model_exchange(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        let d = &self.fmu.description;
        if !d.model_exchange {
            return Ok(findings);
        }
        let api = &self.fmu.api;
        let derivatives: Vec<(u32, Option<&[u32]>)> =
            d.unknowns("ContinuousStateDerivative").collect();
        let mut s = self.fmu.instantiate_me("check3-me")?;
        let n = derivatives.len();
        let mut count = 0;
        // SAFETY: our instance and buffers of the lengths passed.
        unsafe {
            s.check(
                "fmi3GetNumberOfContinuousStates",
                (api.get_number_of_continuous_states)(s.c, &mut count),
            )?;
            if count != n {
                findings.push(self.violation("state-count", "FMI 3.0 3.2.1: fmi3GetNumberOfContinuousStates", format!("the binary has {count} states, the description {n} ContinuousStateDerivative elements")));
                return Ok(findings);
            }
            s.enter_initialization_mode(0.0, None)?;
            for (name, value) in &self.options.starts {
                self.set_start(&mut s, name, value)?;
            }
            s.exit_initialization_mode()?;
            let mut flags = [false; 5];
            let mut next = 0.0;
            let [a, b, c, e, f] = &mut flags;
            s.check(
                "fmi3UpdateDiscreteStates",
                (api.update_discrete_states)(s.c, a, b, c, e, f, &mut next),
            )?;
            s.check(
                "fmi3EnterContinuousTimeMode",
                (api.enter_continuous_time_mode)(s.c),
            )?;
            let mut x = vec![0.0; n];
            s.check(
                "fmi3GetContinuousStates",
                (api.get_continuous_states)(s.c, x.as_mut_ptr(), n),
            )?;
            // The state vector's value references, in the order of the derivatives.
            let state_vr: Vec<Option<u32>> = derivatives
                .iter()
                .map(|(dvr, _)| {
                    let text = self
                        .fmu
                        .description
                        .variables
                        .iter()
                        .find(|v| v.value_reference == *dvr)?;
                    self.fmu.derivative_of(&text.name)
                })
                .collect();
            let dx_at = |s: &mut Instance3<'_>, x: &[f64]| -> Result<Vec<f64>> {
                let mut dx = vec![0.0; n];
                trace("fmi3SetContinuousStates");
                s.check(
                    "fmi3SetContinuousStates",
                    (api.set_continuous_states)(s.c, x.as_ptr(), n),
                )?;
                trace("fmi3GetContinuousStateDerivatives");
                s.check(
                    "fmi3GetContinuousStateDerivatives",
                    (api.get_continuous_state_derivatives)(s.c, dx.as_mut_ptr(), n),
                )?;
                Ok(dx)
            };
            let base = dx_at(&mut s, &x)?;
            for k in 0..n {
                let Some(state) = state_vr[k] else { continue };
                let h = 1e-6 * x[k].abs().max(1.0);
                let (mut up, mut down) = (x.clone(), x.clone());
                up[k] += h;
                down[k] -= h;
                let (fu, fd) = (dx_at(&mut s, &up)?, dx_at(&mut s, &down)?);
                let noise = rounding_noise(&base, h);
                for (i, (dvr, declared)) in derivatives.iter().enumerate() {
                    let difference = (fu[i] - fd[i]) / (2.0 * h);
                    let listed = declared.is_none_or(|deps| deps.contains(&state));
                    if difference.abs() > noise && !listed {
                        findings.push(self.violation("undeclared-dependency", "FMI 3.0 2.4.8: ContinuousStateDerivative lists the states and inputs it depends on", format!(
                            "{} changes with the state {} (d = {difference}) but does not list it",
                            self.name_of(*dvr), self.name_of(state)
                        )));
                    }
                }
            }
            for u in self.inputs() {
                let u0: f64 = u.start.as_deref().unwrap_or("0").parse().unwrap_or(0.0);
                let h = 1e-6 * u0.abs().max(1.0);
                let mut at = |value: f64| -> Result<Vec<f64>> {
                    s.set_float64(&[u.value_reference], &[value])?;
                    dx_at(&mut s, &x)
                };
                let (fu, fd) = (at(u0 + h)?, at(u0 - h)?);
                s.set_float64(&[u.value_reference], &[u0])?;
                dx_at(&mut s, &x)?;
                let noise = rounding_noise(&base, h);
                for (i, (dvr, declared)) in derivatives.iter().enumerate() {
                    let difference = (fu[i] - fd[i]) / (2.0 * h);
                    let listed = declared.is_none_or(|deps| deps.contains(&u.value_reference));
                    let dd = self.directional(&s, *dvr, u.value_reference)?;
                    if (dd != 0.0 || difference.abs() > noise) && !listed {
                        findings.push(self.violation("undeclared-dependency", "FMI 3.0 2.4.8: ContinuousStateDerivative lists the states and inputs it depends on", format!(
                            "d {}/d {}: a central difference {difference}, the directional derivative {dd}, but it does not list {}",
                            self.name_of(*dvr), u.name, u.name
                        )));
                    }
                    if !close(dd, difference, 1e-3, 10.0 * noise) {
                        findings.push(self.violation("directional-derivative-mismatch", "FMI 3.0 2.2.11: fmi3GetDirectionalDerivative", format!(
                            "d {}/d {} in Continuous-Time Mode: the FMU says {dd}, a central difference {difference}",
                            self.name_of(*dvr), u.name
                        )));
                    }
                }
            }
        }
        Ok(findings)
    }
}
