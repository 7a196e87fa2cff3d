//! The Model Exchange probe: if the description declares `<ModelExchange>`,
//! the FMU is instantiated for it and driven as a solver would (FMI 2.0
//! 3.2.3, only allowed sequences), and its promises are compared with what
//! it does: the `<Derivatives>` dependencies and the outputs' dependencies on
//! the states against central differences of fmi2GetDerivatives and
//! fmi2GetReal, fmi2GetDirectionalDerivative against the same differences,
//! and every model-exchange call of the solver's loop answered.

use super::*;

/// A known of the Jacobian: a continuous state (by position) or a Real input.
#[derive(Clone, Copy)]
enum Known {
    State(usize),
    Input(u32),
}

impl Probe<'_> {
    /// A Model Exchange instance initialized with the start values, in
    /// Event Mode after fmi2ExitInitializationMode.
    pub(super) fn model_exchange_initialized(&self, name: &str) -> Result<Slave<'_>> {
        trace("fmi2Instantiate (fmi2ModelExchange)");
        let mut s = self
            .fmu
            .instantiate_model_exchange(name, crate::importer::LogLevel::Off)?;
        s.setup_experiment(0.0, None)?;
        s.enter_initialization_mode()?;
        for (n, v) in &self.options.starts {
            s.set_by_name(n, v)?;
        }
        trace("fmi2ExitInitializationMode");
        s.exit_initialization_mode()?;
        Ok(s)
    }

    pub(in crate::check) fn model_exchange(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        if md.model_exchange.is_none() {
            return Ok(Vec::new());
        }
        let mut findings = Vec::new();
        let refused = |what: &str, e: anyhow::Error| {
            self.finding(
                Severity::Violation,
                "refuses-allowed-call",
                "FMI 2.0 3.2.3: the calling sequence of Model Exchange",
                format!("{what} was refused: {e:#}"),
                false,
            )
        };
        let mut s = self.model_exchange_initialized("check")?;
        trace("fmi2NewDiscreteStates");
        if let Err(e) = s.settle_events() {
            findings.push(refused("the event iteration after initialization", e));
            return Ok(findings);
        }
        trace("fmi2EnterContinuousTimeMode");
        if let Err(e) = s.enter_continuous_time_mode() {
            findings.push(refused("fmi2EnterContinuousTimeMode", e));
            return Ok(findings);
        }
        let n = s.state_count();
        let (mut x, mut nominal) = (vec![0.0; n], vec![1.0; n]);
        trace("fmi2GetContinuousStates");
        s.get_continuous_states(&mut x)?;
        trace("fmi2GetNominalsOfContinuousStates");
        if let Err(e) = s.get_nominals(&mut nominal) {
            findings.push(refused("fmi2GetNominalsOfContinuousStates", e));
        }
        // Off rest: a small move of every state, in units of its nominal.
        for (k, (xi, nom)) in x.iter_mut().zip(&nominal).enumerate() {
            *xi += 1e-2 * nom.abs().max(1e-12) * ((k + 1) as f64).sin();
        }
        let derivative_vars: Vec<&ImportedVariable> = md
            .derivatives
            .iter()
            .map(|d| self.variable(d.variable))
            .collect();
        // The state each derivative names (its `derivative` attribute).
        let state_vars: Vec<Option<&ImportedVariable>> = derivative_vars
            .iter()
            .map(|d| d.derivative.map(|i| self.variable(i)))
            .collect();
        let outputs = self.real_outputs();
        let output_vrs: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
        // (derivatives, outputs) at states `x`, inputs as set.
        let evaluate = |s: &mut Slave<'_>, x: &[f64]| -> Result<Vec<f64>> {
            trace("fmi2SetTime");
            s.set_time(1e-3)?;
            trace("fmi2SetContinuousStates");
            s.set_continuous_states(x)?;
            let mut dx = vec![0.0; n];
            trace("fmi2GetDerivatives");
            s.get_derivatives(&mut dx)?;
            let mut y = vec![0.0; output_vrs.len()];
            s.get_real(&output_vrs, &mut y)?;
            Ok(dx.into_iter().chain(y).collect())
        };
        let base = match evaluate(&mut s, &x) {
            Ok(v) => v,
            Err(e) => {
                findings.push(refused("the derivatives off rest", e));
                return Ok(findings);
            }
        };
        let mut z = vec![0.0; md.number_of_event_indicators];
        trace("fmi2GetEventIndicators");
        if let Err(e) = s.get_event_indicators(&mut z) {
            findings.push(refused("fmi2GetEventIndicators", e));
        }
        trace("fmi2CompletedIntegratorStep");
        if let Err(e) = s.completed_integrator_step() {
            findings.push(refused("fmi2CompletedIntegratorStep", e));
        }
        let provides = md
            .model_exchange
            .as_ref()
            .and_then(|a| a.get("providesDirectionalDerivative"))
            .is_some_and(|v| v == "true");
        // In Continuous-Time Mode only continuous inputs may be set (FMI 2.0
        // 3.2.3: fmi2SetReal there is for continuous-time inputs).
        let inputs: Vec<&ImportedVariable> = self
            .real_inputs()
            .into_iter()
            .filter(|v| v.variability == "continuous")
            .collect();
        let knowns: Vec<(Known, String)> = (0..n)
            .map(|j| {
                let name = state_vars[j].map_or(format!("state {j}"), |v| v.name.clone());
                (Known::State(j), name)
            })
            .chain(
                inputs
                    .iter()
                    .map(|v| (Known::Input(v.value_reference), v.name.clone())),
            )
            .collect();
        for (known, known_name) in knowns {
            let column = match known {
                Known::State(j) => {
                    let h = 1e-6 * nominal[j].abs().max(x[j].abs()).max(1e-12);
                    let mut up = x.clone();
                    up[j] += h;
                    let mut down = x.clone();
                    down[j] -= h;
                    let column = evaluate(&mut s, &up).and_then(|a| {
                        let b = evaluate(&mut s, &down)?;
                        Ok(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect())
                    });
                    column.map(|c: Vec<f64>| (h, c))
                }
                Known::Input(vr) => {
                    let u = s.get_real1(vr)?;
                    let h = 1e-6 * u.abs().max(1.0);
                    s.set_real(&[vr], &[u + h])?;
                    let column = evaluate(&mut s, &x).and_then(|a| {
                        s.set_real(&[vr], &[u - h])?;
                        let b = evaluate(&mut s, &x)?;
                        Ok(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect())
                    });
                    s.set_real(&[vr], &[u])?;
                    column.map(|c: Vec<f64>| (h, c))
                }
            };
            let (h, column) = match column {
                Ok(c) => c,
                // Refusing a point outside the model's domain (an input
                // that makes a derivative NaN) with fmi2Error is the FMU's
                // answer (FMI 2.0 2.1.3), not wrong: this known's column is
                // not checked, the others are.
                Err(e) if crate::importer::refusal(&e).is_some() => {
                    findings.push(self.finding(
                        Severity::Info,
                        "perturbed-point-refused",
                        "FMI 2.0 2.1.3: fmi2Error, the FMU's answer where it cannot compute",
                        format!(
                            "with {known_name} moved a little (a central difference), the FMU refused: {e:#}; \
                             the derivatives by {known_name} are not checked"
                        ),
                        false,
                    ));
                    // After fmi2Error the instance may only be freed or
                    // reset (2.1.3): the other knowns on a fresh one.
                    drop(s);
                    s = self.model_exchange_initialized("check")?;
                    s.settle_events()?;
                    s.enter_continuous_time_mode()?;
                    s.set_continuous_states(&x)?;
                    continue;
                }
                Err(e) => return Err(e),
            };
            s.set_continuous_states(&x)?;
            // Differences below this are the rounding of the evaluations.
            let noise = rounding_noise(&base, h);
            let known_variable = match known {
                Known::State(j) => state_vars[j],
                Known::Input(vr) => md.variables.iter().find(|v| v.value_reference == vr),
            };
            for (i, &fd) in column.iter().enumerate() {
                let (unknown, list, what) = if i < n {
                    (derivative_vars[i], &md.derivatives, "Derivatives")
                } else {
                    (outputs[i - n], &md.outputs, "Outputs")
                };
                if i >= n
                    && known_variable.is_some_and(|k| k.value_reference == unknown.value_reference)
                {
                    // The output is this state itself (Reference-FMUs #657).
                    let listed = known_variable.is_some_and(|k| lists_explicitly(md, unknown, k));
                    findings.push(output_is_state(self, unknown, fd, listed));
                    continue;
                }
                let declared = known_variable.is_none_or(|k| self.declared(list, unknown, k));
                if fd.abs() > noise && !declared {
                    findings.push(self.finding(
                        Severity::Violation,
                        "undeclared-dependency",
                        &format!("FMI 2.0 3.2.3: ModelStructure/{what} dependencies"),
                        format!(
                            "{} changes with {known_name} (d/d = {fd:e}) but does not declare it",
                            unknown.name
                        ),
                        false,
                    ));
                }
                let Some(kv) = known_variable.filter(|_| provides) else {
                    continue;
                };
                match self.directional(&mut s, unknown.value_reference, kv.value_reference) {
                    None => findings.push(self.finding(
                        Severity::Violation,
                        "directional-derivative-refused",
                        "FMI 2.0 2.1.9: providesDirectionalDerivative",
                        format!(
                            "fmi2GetDirectionalDerivative of {} w.r.t. {known_name} was refused in Continuous-Time Mode",
                            unknown.name
                        ),
                        false,
                    )),
                    Some(d) if !close(d, fd, 1e-3, 10.0 * noise) => findings.push(self.finding(
                        Severity::Violation,
                        "directional-derivative-mismatch",
                        "FMI 2.0 2.1.9: fmi2GetDirectionalDerivative",
                        format!(
                            "d {}/d {known_name} in Continuous-Time Mode: the FMU says {d}, a central difference {fd}",
                            unknown.name
                        ),
                        false,
                    )),
                    Some(_) => {}
                }
            }
        }
        trace("fmi2EnterEventMode");
        if let Err(e) = s.enter_event_mode() {
            findings.push(refused("fmi2EnterEventMode", e));
        }
        trace("fmi2Terminate");
        if let Err(e) = s.terminate() {
            findings.push(refused("fmi2Terminate in Event Mode", e));
        }
        Ok(findings)
    }
}

/// An output that is itself a continuous state, changing with itself
/// (d = `fd`, 1 up to rounding): what FMI 2.0 says and leaves open, as a
/// note; `listed`: whether its Outputs entry lists it (the text says which).
fn output_is_state(probe: &Probe<'_>, output: &ImportedVariable, fd: f64, listed: bool) -> Finding {
    let entry = if listed {
        "its Outputs dependencies list it"
    } else {
        "its Outputs dependencies do not list it"
    };
    probe.finding(
        Severity::Info,
        "output-is-state",
        "FMI 2.0 3.2.3 (ModelStructure/Outputs; open question, github.com/modelica/Reference-FMUs/issues/657, github.com/modelica/fmi-standard/issues/2055)",
        format!(
            "{} is an output and a continuous state (d {}/d {} = {fd:e}); {entry}. FMI 2.0 lists the \
             continuous states among the knowns an output may depend on and says nothing of an output \
             that is a state: listing itself, or its directional derivative by itself (1 or 0), is \
             neither required nor forbidden. Not a violation; an importer that builds C = dy/dx from \
             the dependencies or from fmi2GetDirectionalDerivative must add the identity for such \
             outputs itself.",
            output.name, output.name, output.name
        ),
        false,
    )
}

/// Whether `output`'s Outputs entry has a `dependencies` attribute that
/// names `known` (an alias counts as its variable).
fn lists_explicitly(
    md: &crate::importer::ImportedDescription,
    output: &ImportedVariable,
    known: &ImportedVariable,
) -> bool {
    super::dependencies::lists_explicitly(md, output, known)
}
