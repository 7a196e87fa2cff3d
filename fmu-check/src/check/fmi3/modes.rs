//! The FMI 3.0 probes of the modes: Event Mode of a Co-Simulation instance
//! created with eventModeUsed, and Model Exchange.

use super::*;

/// Event Mode after fmi3DoStep's eventHandlingNeeded: fmi3EnterEventMode,
/// fmi3UpdateDiscreteStates until no update is needed, fmi3EnterStepMode.
fn handle_event(s: &mut Instance3<'_>) -> Result<()> {
    trace("fmi3EnterEventMode");
    s.enter_event_mode()?;
    for _ in 0..100 {
        trace("fmi3UpdateDiscreteStates");
        if !s.update_discrete_states()?[0] {
            trace("fmi3EnterStepMode");
            return s.enter_step_mode();
        }
    }
    bail!("fmi3UpdateDiscreteStates still asks for an update after 100 calls")
}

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
        let inputs = self.differentiable(&self.inputs());
        let h = self.step_size();
        let mut plain = self.initializing()?;
        plain.exit_initialization_mode()?;
        let mut evented = match self.fmu.instantiate_cs_with_event_mode("check3-event-mode") {
            Ok(s) => s,
            Err(e) => return Ok(vec![refused("fmi3InstantiateCoSimulation", e)]),
        };
        self.enter_initialization(&mut evented)?;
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
                    for u in &inputs {
                        let Values3::Float64(x) = self.get(&mut plain, u)? else {
                            continue;
                        };
                        let moved = Values3::Float64(
                            x.iter().map(|v| v + 0.01 * v.abs().max(1e-3)).collect(),
                        );
                        self.set(&mut plain, u, &moved)?;
                        self.set(&mut evented, u, &moved)?;
                    }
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
            let (a, b) = (
                self.read_all(&mut plain, &outputs)?,
                self.read_all(&mut evented, &outputs)?,
            );
            if differ.is_none() {
                // Debug text tells every bit pattern of a float apart.
                if let Some(i) =
                    (0..outputs.len()).find(|&i| format!("{:?}", a[i]) != format!("{:?}", b[i]))
                {
                    differ = Some(format!(
                        "{} at t = {} s: {:?} without Event Mode, {:?} with",
                        outputs[i].name,
                        k as f64 * h,
                        a[i],
                        b[i]
                    ));
                }
            }
            trace("fmi3DoStep");
            plain.do_step(k as f64 * h, h)?;
            match evented.do_step_flags(k as f64 * h, h) {
                Err(e) => return Ok(vec![refused("fmi3DoStep after fmi3EnterStepMode", e)]),
                // FMI 3.0 4.2.2: the importer then goes through Event Mode.
                Ok((true, false, _)) => {
                    if let Err(e) = handle_event(&mut evented) {
                        return Ok(vec![refused("the event iteration fmi3DoStep asked for", e)]);
                    }
                }
                Ok(_) => {}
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
    /// against central differences in each state and continuous input
    /// (FMI 3.0 3.2: only those may be set there), the dependencies of
    /// ContinuousStateDerivative and the directional derivatives; the
    /// number of states (the elements of the derivatives, arrays counted
    /// by their dimensions) against the description.
    pub(super) fn model_exchange(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        let d = &self.fmu.description;
        if !d.model_exchange {
            return Ok(findings);
        }
        let api = &self.fmu.api;
        // One entry per state: its derivative's variable, the element, and
        // the state's value reference (the derivative attribute).
        let mut derivatives: Vec<(&Variable3, usize, Option<u32>)> = Vec::new();
        for v in self.unknown_variables("ContinuousStateDerivative") {
            for k in 0..self.count(v)? {
                derivatives.push((v, k, v.derivative));
            }
        }
        let mut s = self.fmu.instantiate_me("check3-me")?;
        let n = derivatives.len();
        let mut count = 0;
        // SAFETY: our instance and an output variable.
        let status = unsafe { (api.get_number_of_continuous_states)(s.c, &mut count) };
        s.check("fmi3GetNumberOfContinuousStates", status)?;
        if count != n {
            findings.push(self.violation("state-count", "FMI 3.0 3.2.1: fmi3GetNumberOfContinuousStates", format!("the binary has {count} states, the description's ContinuousStateDerivative elements {n}")));
            return Ok(findings);
        }
        self.enter_initialization(&mut s)?;
        s.exit_initialization_mode()?;
        trace("fmi3UpdateDiscreteStates");
        s.update_discrete_states()?;
        trace("fmi3EnterContinuousTimeMode");
        // SAFETY: our instance.
        let status = unsafe { (api.enter_continuous_time_mode)(s.c) };
        s.check("fmi3EnterContinuousTimeMode", status)?;
        if n == 0 {
            // No state: nothing a solver would ask of it here.
            return Ok(findings);
        }
        let mut x = vec![0.0; n];
        // SAFETY: our instance and a buffer of n states.
        let status = unsafe { (api.get_continuous_states)(s.c, x.as_mut_ptr(), n) };
        s.check("fmi3GetContinuousStates", status)?;
        let dx_at = |s: &mut Instance3<'_>, x: &[f64]| -> Result<Vec<f64>> {
            let mut dx = vec![0.0; n];
            trace("fmi3SetContinuousStates");
            // SAFETY: our instance and buffers of n states.
            unsafe {
                s.check(
                    "fmi3SetContinuousStates",
                    (api.set_continuous_states)(s.c, x.as_ptr(), n),
                )?;
                trace("fmi3GetContinuousStateDerivatives");
                s.check(
                    "fmi3GetContinuousStateDerivatives",
                    (api.get_continuous_state_derivatives)(s.c, dx.as_mut_ptr(), n),
                )?;
            }
            Ok(dx)
        };
        let base = dx_at(&mut s, &x)?;
        let listed = |dvr: &Variable3, known: u32| {
            d.unknowns("ContinuousStateDerivative")
                .find(|(vr, _)| *vr == dvr.value_reference)
                .is_none_or(|(_, deps)| deps.is_none_or(|deps| deps.contains(&known)))
        };
        for k in 0..n {
            let Some(state) = derivatives[k].2 else {
                continue;
            };
            let h = 1e-6 * x[k].abs().max(1.0);
            let (mut up, mut down) = (x.clone(), x.clone());
            up[k] += h;
            down[k] -= h;
            let (fu, fd) = (dx_at(&mut s, &up)?, dx_at(&mut s, &down)?);
            let noise = rounding_noise(&base, h);
            for (i, (dv, element, _)) in derivatives.iter().enumerate() {
                let difference = (fu[i] - fd[i]) / (2.0 * h);
                if difference.abs() > noise && !listed(dv, state) {
                    findings.push(self.violation("undeclared-dependency", "FMI 3.0 2.4.8: ContinuousStateDerivative lists the states and inputs it depends on", format!(
                        "{} changes with the state {} (d = {difference}) but does not list it",
                        partials::element(dv, *element), self.name_of(state)
                    )));
                }
            }
        }
        dx_at(&mut s, &x)?;
        let provides = d.flag_of(Interface3::ModelExchange, "providesDirectionalDerivatives");
        for u in self.differentiable(&self.inputs()) {
            let Values3::Float64(u0) = self.get(&mut s, u)? else {
                continue;
            };
            for j in 0..u0.len() {
                let h = 1e-6 * u0[j].abs().max(1.0);
                let mut at = |value: f64| -> Result<Vec<f64>> {
                    let mut moved = u0.clone();
                    moved[j] = value;
                    self.set(&mut s, u, &Values3::Float64(moved))?;
                    dx_at(&mut s, &x)
                };
                let (fu, fd) = (at(u0[j] + h)?, at(u0[j] - h)?);
                self.set(&mut s, u, &Values3::Float64(u0.clone()))?;
                dx_at(&mut s, &x)?;
                let noise = rounding_noise(&base, h);
                for (i, (dv, element, _)) in derivatives.iter().enumerate() {
                    let difference = (fu[i] - fd[i]) / (2.0 * h);
                    let declared = listed(dv, u.value_reference);
                    let dd = if provides {
                        Some(self.directional(&s, dv, u, j)?[*element])
                    } else {
                        None
                    };
                    if (dd.is_some_and(|dd| dd != 0.0) || difference.abs() > noise) && !declared {
                        findings.push(self.violation("undeclared-dependency", "FMI 3.0 2.4.8: ContinuousStateDerivative lists the states and inputs it depends on", format!(
                            "d {}/d {}: a central difference {difference}{}, but it does not list {}",
                            partials::element(dv, *element), partials::element(u, j), directional_text(dd), u.name
                        )));
                    }
                    if let Some(dd) = dd.filter(|dd| !close(*dd, difference, 1e-3, 10.0 * noise)) {
                        findings.push(self.violation("directional-derivative-mismatch", "FMI 3.0 2.2.11: fmi3GetDirectionalDerivative", format!(
                            "d {}/d {} in Continuous-Time Mode: the FMU says {dd}, a central difference {difference}",
                            partials::element(dv, *element), partials::element(u, j)
                        )));
                    }
                }
            }
        }
        Ok(findings)
    }
}

/// The FMU's directional derivative in a message: its value, or that the
/// FMU does not provide one (providesDirectionalDerivatives is not declared).
fn directional_text(dd: Option<f64>) -> String {
    match dd {
        Some(dd) => format!(", the directional derivative {dd}"),
        None => " (the FMU provides no directional derivatives)".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::directional_text;

    /// A message names the FMU's directional derivative as a number, or
    /// says there is none, never as Rust's `None`.
    #[test]
    fn a_missing_directional_derivative_is_said_in_words() {
        assert_eq!(
            directional_text(Some(0.5)),
            ", the directional derivative 0.5"
        );
        let none = directional_text(None);
        assert!(
            !none.contains("None") && none.contains("provides no directional"),
            "{none}"
        );
    }
}
