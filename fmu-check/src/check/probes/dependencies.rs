//! The probes of the declared dependencies and derivatives: initial and
//! output dependencies, directional derivatives, output derivatives.

use super::*;

impl Probe<'_> {
    /// Each known of Initialization Mode perturbed (where set and get may
    /// interleave): an initial unknown that moves must declare the known.
    pub(in crate::check) fn initial_dependencies(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        let mut s = self.in_initialization("check")?;
        let unknowns: Vec<&ImportedVariable> = md
            .initial_unknowns
            .iter()
            .map(|u| self.variable(u.variable))
            .collect();
        let read_all = |p: &Self, s: &mut Slave<'_>| -> Option<Vec<TypedValue>> {
            unknowns.iter().map(|v| p.get(s, v).ok()).collect()
        };
        if read_all(self, &mut s).is_none() {
            // The initialization probe reports unreadable outputs.
            return Ok(Vec::new());
        }
        let mut findings = Vec::new();
        for known in md
            .variables
            .iter()
            .filter(|v| v.is_initial_known() && v.type_name != "String")
        {
            let Ok(original) = self.get(&mut s, known) else {
                continue;
            };
            let Some(value) = perturbed(known, original) else {
                continue;
            };
            // Each perturbation against a reading just before it: an FMU
            // whose initial unknowns do not come back exactly when the
            // previous known was restored (an iteration resumed from its last
            // solution) would otherwise be blamed on this known.
            let Some(base) = read_all(self, &mut s) else {
                continue;
            };
            if self.set(&mut s, known, value).is_err() {
                continue;
            }
            let moved = read_all(self, &mut s);
            self.set(&mut s, known, original)?;
            // Read again after the restore: a change is this known's only if
            // it goes away with the known (up to a tenth of it, an iterative
            // solve's tolerance). An FMU whose readings lag a set by one
            // evaluation shows the previous known's restore here, and comes
            // back to it no better after this one.
            let (Some(moved), Some(back)) = (moved, read_all(self, &mut s)) else {
                continue;
            };
            for (((v, a), b), c) in unknowns.iter().zip(&base).zip(&moved).zip(&back) {
                if moves_with_the_known(a, b, c) && !self.declared(&md.initial_unknowns, v, known) {
                    findings.push(self.finding(Severity::Violation, "undeclared-initial-dependency", "FMI 2.0 3.2.3: ModelStructure/InitialUnknowns dependencies", format!("the initial value of {} changes with {} ({a:?} -> {b:?}, and back to {c:?} with it) but does not declare it", v.name, known.name), false));
                }
            }
        }
        Ok(findings)
    }

    /// After initialization: the declared Outputs dependencies against the
    /// FMU's own directional derivatives, and a set-then-get as evidence.
    pub(in crate::check) fn output_dependencies(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        let provides = md.capability("providesDirectionalDerivative");
        let mut s = self.initialized("check")?;
        self.run(&mut s, 0.0, 0, 3)?;
        let mut findings = Vec::new();
        // Declared dependencies (output, input, the evidence) that showed no
        // effect at the first point: probed again at a second one. Not for
        // an FMU that offers Model Exchange too: its one ModelStructure
        // serves both interfaces, and a sampled Co-Simulation output (our
        // controller's) has the feedthrough under Model Exchange.
        let co_simulation_only = md.model_exchange.is_none();
        let mut without_effect: Vec<(&ImportedVariable, &ImportedVariable, String)> = Vec::new();
        for input in self.real_inputs() {
            let original = self.get_real(&mut s, input)?;
            // Setting an input to the value it has must change nothing (a
            // master that sets its inputs again each step, as PyFMI's does,
            // would otherwise get another loop).
            let outputs = self.real_outputs();
            let before: Vec<Option<f64>> = outputs
                .iter()
                .map(|v| self.get_real(&mut s, v).ok())
                .collect();
            if self.set(&mut s, input, TypedValue::Real(original)).is_ok() {
                for (v, b) in outputs.iter().zip(&before) {
                    if let (Some(b), Ok(a)) = (b, self.get_real(&mut s, v)) {
                        if a.to_bits() != b.to_bits() {
                            findings.push(self.finding(Severity::Violation, "same-value-set-changes-output", "FMI 2.0 2.1.7: the outputs are functions of the inputs and the state", format!("setting {} to the value it has ({original}) changes {} from {b} to {a}", input.name, v.name), true));
                        }
                    }
                }
            }
            let TypedValue::Real(moved_value) =
                perturbed(input, TypedValue::Real(original)).unwrap_or(TypedValue::Real(original))
            else {
                continue;
            };
            for output in self.real_outputs() {
                let declared = self.declared(&md.outputs, output, input);
                let derivative = if provides {
                    self.directional(&mut s, output.value_reference, input.value_reference)
                } else {
                    None
                };
                if let Some(d) = derivative {
                    if d != 0.0 && !declared {
                        findings.push(self.finding(
                            Severity::Violation,
                            "undeclared-output-dependency",
                            "FMI 2.0 3.2.3: ModelStructure/Outputs dependencies",
                            format!(
                                "d {}/d {} = {d} but {} declares no dependency on {}",
                                output.name, input.name, output.name, input.name
                            ),
                            false,
                        ));
                    }
                }
                // Evidence: set the input, read the output at the same point.
                let Ok(before) = self.get_real(&mut s, output) else {
                    continue;
                };
                if self
                    .set(&mut s, input, TypedValue::Real(moved_value))
                    .is_err()
                {
                    continue;
                }
                let after = self.get_real(&mut s, output);
                self.set(&mut s, input, TypedValue::Real(original))?;
                let Ok(after) = after else { continue };
                if co_simulation_only
                    && lists_explicitly(md, output, input)
                    && before.to_bits() == after.to_bits()
                    && derivative.is_none_or(|d| d == 0.0)
                {
                    let dd = derivative
                        .map_or(String::new(), |_| ", fmi2GetDirectionalDerivative 0".into());
                    without_effect.push((
                        output,
                        input,
                        format!(
                            "{} set from {original} to {moved_value}: {} stays {before}{dd}",
                            input.name, output.name
                        ),
                    ));
                }
                if !close(before, after, 1e-12, 0.0) {
                    if !declared {
                        findings.push(self.finding(Severity::Violation, "undeclared-output-dependency", "FMI 2.0 3.2.3: ModelStructure/Outputs dependencies", format!("{} changes when {} is set ({before} -> {after}) but declares no dependency on it", output.name, input.name), true));
                    } else if derivative == Some(0.0) {
                        findings.push(self.finding(Severity::Violation, "zero-directional-derivative", "FMI 2.0 2.1.9: fmi2GetDirectionalDerivative", format!("d {}/d {} is reported 0, but setting {} moves {} ({before} -> {after})", output.name, input.name, input.name, output.name), true));
                    }
                }
            }
        }
        if !without_effect.is_empty() {
            // A second point, three steps on (the inputs driven meanwhile).
            self.run(&mut s, 3.0 * self.step_size(), 3, 3)?;
        }
        for (output, input, first) in without_effect {
            let original = self.get_real(&mut s, input)?;
            let Some(TypedValue::Real(moved)) = perturbed(input, TypedValue::Real(original)) else {
                continue;
            };
            let Ok(before) = self.get_real(&mut s, output) else {
                continue;
            };
            if self.set(&mut s, input, TypedValue::Real(moved)).is_err() {
                continue;
            }
            let after = self.get_real(&mut s, output);
            self.set(&mut s, input, TypedValue::Real(original))?;
            if after.is_ok_and(|after| after.to_bits() == before.to_bits()) {
                findings.push(self.finding(
                    Severity::Warning,
                    "declared-dependency-without-effect",
                    "FMI 2.0 3.2.3: ModelStructure/Outputs dependencies (declaring more is allowed; a feedthrough that does not exist makes masters see algebraic loops)",
                    format!(
                        "{} declares a dependency on {}, which had no effect at either probed point: after 3 steps {first}; after 6 steps {} set from {original} to {moved}: {} stays {before}",
                        output.name, input.name, input.name, output.name
                    ),
                    true,
                ));
            }
        }
        Ok(findings)
    }

    /// Directional derivatives against central differences: of the initial
    /// unknowns in Initialization Mode (a conformant sequence), and of the
    /// outputs between steps (lenient).
    pub(in crate::check) fn directional_derivatives(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        if !md.capability("providesDirectionalDerivative") {
            return Ok(Vec::new());
        }
        let mut findings = Vec::new();
        for initializing in [true, false] {
            let mut s = if initializing {
                self.in_initialization("check")?
            } else {
                let mut s = self.initialized("check")?;
                self.run(&mut s, 0.0, 0, 3)?;
                s
            };
            let unknowns: Vec<&ImportedVariable> = if initializing {
                md.initial_unknowns
                    .iter()
                    .map(|u| self.variable(u.variable))
                    .filter(|v| v.type_name == "Real")
                    .collect()
            } else {
                self.real_outputs()
            };
            for input in self.real_inputs() {
                // A refused get is the initialization probe's finding.
                let Ok(x) = self.get_real(&mut s, input) else {
                    continue;
                };
                let delta = (x.abs() * 1e-4).max(1e-5);
                for u in &unknowns {
                    let Some(d) =
                        self.directional(&mut s, u.value_reference, input.value_reference)
                    else {
                        findings.push(self.finding(
                            Severity::Violation,
                            "directional-derivative-refused",
                            "FMI 2.0 2.1.9: providesDirectionalDerivative",
                            format!(
                                "fmi2GetDirectionalDerivative of {} w.r.t. {} was refused",
                                u.name, input.name
                            ),
                            false,
                        ));
                        continue;
                    };
                    let mut at = |value: f64| -> Option<f64> {
                        self.set(&mut s, input, TypedValue::Real(value)).ok()?;
                        self.get_real(&mut s, u).ok()
                    };
                    let (Some(up), Some(down)) = (at(x + delta), at(x - delta)) else {
                        self.set(&mut s, input, TypedValue::Real(x))?;
                        continue;
                    };
                    self.set(&mut s, input, TypedValue::Real(x))?;
                    let fd = (up - down) / (2.0 * delta);
                    let scale = self.get_real(&mut s, u)?.abs().max(1.0);
                    if !close(d, fd, 0.05, 1e-7 * scale / delta) {
                        if let Some(note) = initializing
                            .then(|| self.below_resolution(u, input, d, fd))
                            .transpose()?
                            .flatten()
                        {
                            findings.push(note);
                            continue;
                        }
                        findings.push(self.finding(
                            Severity::Violation,
                            "directional-derivative-mismatch",
                            "FMI 2.0 2.1.9: fmi2GetDirectionalDerivative",
                            format!(
                                "d {}/d {} {}: the FMU says {d}, a central difference {fd}",
                                u.name,
                                input.name,
                                if initializing {
                                    "in Initialization Mode"
                                } else {
                                    "between steps"
                                }
                            ),
                            !initializing,
                        ));
                    }
                }
            }
        }
        Ok(findings)
    }

    /// fmi2GetRealOutputDerivatives for every order up to the declared one
    /// (4.2.1), a non-zero first derivative against a difference over a short
    /// step, and a refusal above the declared order.
    pub(in crate::check) fn output_derivatives(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        let max = md.max_output_derivative_order();
        let api = self.fmu.api();
        let mut s = self.initialized("check")?;
        self.run(&mut s, 0.0, 0, 5)?;
        let t = 5.0 * self.step_size();
        let mut findings = Vec::new();
        for v in self.real_outputs() {
            let vr = v.value_reference;
            for order in 1..=max as c_int + 1 {
                let mut value = f64::NAN;
                trace("fmi2GetRealOutputDerivatives");
                let st = unsafe {
                    (api.get_real_output_derivatives)(s.component(), &vr, 1, &order, &mut value)
                };
                let accepted = st <= status::WARNING;
                if order as u32 <= max && !accepted {
                    findings.push(self.finding(Severity::Violation, "output-derivative-refused", "FMI 2.0 4.2.1: maxOutputDerivativeOrder", format!("order {order} of {} returned {} though maxOutputDerivativeOrder is {max}", v.name, status::name(st)), false));
                }
                if order as u32 > max && accepted {
                    findings.push(self.finding(Severity::Warning, "undeclared-order-accepted", "FMI 2.0 4.2.1: maxOutputDerivativeOrder", format!("order {order} of {} was answered ({value}) though maxOutputDerivativeOrder is {max}", v.name), false));
                }
                // Only a promised order is compared (an answer above the
                // declared order is warned about above; its value is no promise).
                if order == 1
                    && order as u32 <= max
                    && accepted
                    && value != 0.0
                    && md.capability("canGetAndSetFMUstate")
                    && self.may_vary_step()
                {
                    // The first derivative against a short step, undone with an FMU state.
                    let mut state: FmuState = std::ptr::null_mut();
                    trace("fmi2GetFMUstate");
                    if unsafe { (api.get_fmu_state)(s.component(), &mut state) } != status::OK {
                        continue;
                    }
                    let y0 = self.get_real(&mut s, v)?;
                    let h = self.step_size() * 1e-3;
                    trace("fmi2DoStep");
                    s.do_step(t, h)?;
                    let fd = (self.get_real(&mut s, v)? - y0) / h;
                    trace("fmi2SetFMUstate");
                    unsafe {
                        (api.set_fmu_state)(s.component(), state);
                        (api.free_fmu_state)(s.component(), &mut state);
                    }
                    if !close(value, fd, 0.02, 1e-9 * y0.abs().max(1.0) / h) {
                        findings.push(self.finding(
                            Severity::Warning,
                            "output-derivative-mismatch",
                            "FMI 2.0 4.2.1: fmi2GetRealOutputDerivatives",
                            format!(
                                "d {}/dt: the FMU says {value}, a difference over {h} s {fd}",
                                v.name
                            ),
                            false,
                        ));
                    }
                }
            }
        }
        Ok(findings)
    }
}

/// Whether an unknown read `base` before a known was perturbed, `moved`
/// with it perturbed and `back` after it was restored moves with the known:
/// it changed, and the restore undid the change (up to a tenth of it, an
/// iterative solve's tolerance).
fn moves_with_the_known(base: &TypedValue, moved: &TypedValue, back: &TypedValue) -> bool {
    match (base, moved, back) {
        (TypedValue::Real(a), TypedValue::Real(b), TypedValue::Real(c)) => {
            !close(*a, *b, 1e-12, 0.0) && (c - a).abs() <= 0.1 * (b - a).abs()
        }
        _ => base != moved && base == back,
    }
}

/// Whether `output`'s Outputs entry has a `dependencies` attribute that names
/// `known` (an alias counts as its variable): a dependency declared, not one
/// assumed for want of the attribute.
pub(super) fn lists_explicitly(
    md: &crate::importer::ImportedDescription,
    output: &ImportedVariable,
    known: &ImportedVariable,
) -> bool {
    let same = |i: usize, v: &ImportedVariable| {
        md.variables
            .get(i)
            .is_some_and(|w| w.value_reference == v.value_reference && w.type_name == v.type_name)
    };
    md.outputs.iter().any(|u| {
        same(u.variable, output)
            && u.dependencies
                .as_ref()
                .is_some_and(|d| d.iter().any(|&i| same(i, known)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FMI 2.0 3.2.3: an initial unknown that moves with a known must list
    /// it. OMSimulator's embrace Consumer.fmu (OpenModelica) read
    /// der(fd.Alt_filt.y) = -9.999999 after Alt was restored (Alt's
    /// perturbation, one evaluation late), -10.0 with Mach perturbed, and
    /// -10.0 after Mach's restore: the restore did not undo it, so it is not
    /// Mach's. A change that the restore undoes is the known's, also if an
    /// iterative solve leaves it 1e-9 off; a Boolean's that stays is not.
    #[test]
    fn a_change_is_the_knowns_only_if_its_restore_undoes_it() {
        let real = TypedValue::Real;
        assert!(!moves_with_the_known(
            &real(-9.999999),
            &real(-10.0),
            &real(-10.0)
        ));
        assert!(moves_with_the_known(&real(5.0), &real(5.015), &real(5.0)));
        assert!(moves_with_the_known(
            &real(1.0),
            &real(1.0005),
            &real(1.0 + 1e-9)
        ));
        assert!(!moves_with_the_known(&real(1.0), &real(1.0), &real(1.0)));
        let boolean = TypedValue::Boolean;
        assert!(moves_with_the_known(
            &boolean(false),
            &boolean(true),
            &boolean(false)
        ));
        assert!(!moves_with_the_known(
            &boolean(false),
            &boolean(true),
            &boolean(true)
        ));
    }
}
