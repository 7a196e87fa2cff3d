//! The partial-derivatives probe of an FMI 3.0 FMU: each element of each
//! input (of any type but Clock) moved, in Initialization Mode and at a
//! communication point; the outputs that move must declare the input, and
//! fmi3GetDirectionalDerivative must agree with central differences.

use super::*;

/// What moving one element of a known did to one unknown.
struct Effect {
    /// Any element of the unknown changed.
    moved: bool,
    /// The central difference of each element (float known and unknown).
    difference: Option<Vec<f64>>,
}

impl Effect {
    /// " (d = ...)" where a difference was taken.
    fn text(&self) -> String {
        match &self.difference {
            Some(d) if d.len() == 1 => format!(" (d = {})", d[0]),
            Some(d) => format!(" (d = {d:?})"),
            None => String::new(),
        }
    }
}

/// `u` for a scalar, `u[k]` for element k of an array.
pub(super) fn element(v: &Variable3, k: usize) -> String {
    if v.dimensions.is_empty() {
        v.name.clone()
    } else {
        format!("{}[{k}]", v.name)
    }
}

impl Probe3<'_> {
    /// The effect on each of `unknowns` of element `k` of `known`: a
    /// central difference for a float, a perturbation for any other type;
    /// the known is set back after.
    fn effects(
        &self,
        s: &mut Instance3<'_>,
        known: &Variable3,
        k: usize,
        unknowns: &[&Variable3],
    ) -> Result<Vec<Effect>> {
        let original = self.get(s, known)?;
        let base = self.read_all(s, unknowns)?;
        let effects = match original.number(k).filter(|_| original.is_float()) {
            Some(x) => {
                // A Float32 keeps 7 digits: a step it can resolve.
                let relative = if known.type_name == "Float32" {
                    1e-3
                } else {
                    1e-6
                };
                let h = relative * x.abs().max(1.0);
                let moved_to = |value: f64| original.with_float(k, value).context("a float");
                self.set(s, known, &moved_to(x + h)?)?;
                let up = self.read_all(s, unknowns)?;
                self.set(s, known, &moved_to(x - h)?)?;
                let down = self.read_all(s, unknowns)?;
                up.iter()
                    .zip(&down)
                    .zip(&base)
                    .map(|((a, b), base)| {
                        let difference = a.is_float().then(|| {
                            (0..a.len())
                                .map(|i| {
                                    (a.number(i).unwrap_or(0.0) - b.number(i).unwrap_or(0.0))
                                        / (2.0 * h)
                                })
                                .collect::<Vec<_>>()
                        });
                        let moved = match &difference {
                            Some(d) => d.iter().any(|d| !close(*d, 0.0, 0.0, 1e-9)),
                            None => a != base || b != base,
                        };
                        Effect { moved, difference }
                    })
                    .collect()
            }
            None => {
                let Some(moved) = original.perturbed(k, self.max_of(known)) else {
                    return Ok(Vec::new());
                };
                self.set(s, known, &moved)?;
                let after = self.read_all(s, unknowns)?;
                after
                    .iter()
                    .zip(&base)
                    .map(|(a, b)| Effect {
                        moved: a != b,
                        difference: None,
                    })
                    .collect()
            }
        };
        self.set(s, known, &original)?;
        Ok(effects)
    }

    /// Whether ModelStructure element `element` of `unknown` lists `known`
    /// (a missing dependencies attribute lists every known).
    fn listed(&self, element: &str, unknown: &Variable3, known: &Variable3) -> bool {
        self.fmu
            .description
            .unknowns(element)
            .find(|(vr, _)| *vr == unknown.value_reference)
            .is_none_or(|(_, d)| d.is_none_or(|d| d.contains(&known.value_reference)))
    }

    /// In Initialization Mode: the outputs among the initial unknowns must be
    /// readable (fmi3Get is allowed there), move only with what they list,
    /// and their directional derivatives agree with central differences;
    /// after it: every partial the binary reports declared, and (a
    /// set-then-get, lenient) every feedthrough seen declared.
    pub(super) fn partial_derivatives(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        let inputs = self.inputs();
        let provides = self.fmu.description.flag("providesDirectionalDerivatives");
        let mut s = self.initializing()?;
        let initial: Vec<&Variable3> = self
            .unknown_variables("InitialUnknown")
            .into_iter()
            .filter(|v| v.causality == "output")
            .collect();
        let mut readable = true;
        for y in &initial {
            if let Err(e) = self.get(&mut s, y) {
                readable = false;
                findings.push(self.violation(
                    "get-in-initialization-mode",
                    "FMI 3.0 3.2, 4.2: fmi3Get{VariableType} is allowed in Initialization Mode",
                    format!("{}: {e:#}", y.name),
                ));
            }
        }
        for u in inputs.iter().filter(|_| readable) {
            for k in 0..self.count(u)? {
                let effects = match self.effects(&mut s, u, k, &initial) {
                    Ok(effects) => effects,
                    Err(e) => return Ok(self.with_refusal(findings, u, "Initialization Mode", e)),
                };
                for (y, effect) in initial.iter().zip(effects) {
                    if effect.moved && !self.listed("InitialUnknown", y, u) {
                        findings.push(self.violation("undeclared-initial-dependency", "FMI 3.0 2.4.8: InitialUnknown lists what the unknown depends on", format!(
                            "{} changes with {} in Initialization Mode{} but its InitialUnknown does not list it",
                            y.name, element(u, k), effect.text()
                        )));
                    }
                    self.compare_directional(
                        &mut findings,
                        &s,
                        (y, u, k),
                        effect,
                        provides,
                        "in Initialization Mode",
                    )?;
                }
            }
        }
        trace("fmi3ExitInitializationMode");
        s.exit_initialization_mode()?;
        let outputs = self.outputs();
        for u in &inputs {
            for k in 0..self.count(u)? {
                let effects = match self.effects(&mut s, u, k, &outputs) {
                    Ok(effects) => effects,
                    Err(e) => return Ok(self.with_refusal(findings, u, "Step Mode", e)),
                };
                for (y, effect) in outputs.iter().zip(effects) {
                    let listed = self.listed("Output", y, u);
                    if effect.moved && !listed {
                        findings.push(Finding::new(self.name, Severity::Violation, "undeclared-dependency", "FMI 3.0 2.4.8: Output lists the inputs it depends on", format!(
                            "{} changes with {} at a communication point{}, but its Output does not list it",
                            y.name, element(u, k), effect.text()
                        ), true));
                    }
                    if provides && !listed && self.differentiable(&[y, u]).len() == 2 {
                        let dd = self.directional(&s, y, u, k)?;
                        if dd.iter().any(|&d| d != 0.0) {
                            findings.push(self.violation("undeclared-dependency", "FMI 3.0 2.4.8: Output lists the inputs it depends on", format!(
                                "fmi3GetDirectionalDerivative gives d {}/d {} = {dd:?} after initialization, but its Output does not list {}",
                                y.name, element(u, k), u.name
                            )));
                        }
                    }
                }
            }
        }
        Ok(findings)
    }

    /// `findings` and the refusal of a set or get of input `u` (or of the
    /// outputs read after it), calls FMI 3.0 allows in `mode` (3.2, 4.2:
    /// inputs may be set and variables got in Initialization and Step
    /// Mode): the probe ends there, the instance may be unusable.
    fn with_refusal(
        &self,
        mut findings: Vec<Finding>,
        u: &Variable3,
        mode: &str,
        e: anyhow::Error,
    ) -> Vec<Finding> {
        findings.push(self.violation(
            "refuses-allowed-call",
            "FMI 3.0 3.2, 4.2: fmi3Set{VariableType} of an input and fmi3Get{VariableType} are allowed in Initialization Mode and Step Mode",
            format!("moving {} in {mode}: {e:#}", u.name),
        ));
        findings
    }

    /// fmi3GetDirectionalDerivative of `y` by element `k` of `u` against
    /// the central difference of `effect`, where both are differentiable.
    fn compare_directional(
        &self,
        findings: &mut Vec<Finding>,
        s: &Instance3<'_>,
        (y, u, k): (&Variable3, &Variable3, usize),
        effect: Effect,
        provides: bool,
        mode: &str,
    ) -> Result<()> {
        let Some(fd) = effect.difference else {
            return Ok(());
        };
        if !provides || self.differentiable(&[y, u]).len() != 2 {
            return Ok(());
        }
        let dd = match self.directional(s, y, u, k) {
            Ok(dd) => dd,
            Err(e) => {
                findings.push(self.derivative_refused("fmi3GetDirectionalDerivative", mode, e));
                return Ok(());
            }
        };
        for (i, (d, f)) in dd.iter().zip(&fd).enumerate() {
            if !close(*d, *f, 1e-4, 1e-6) {
                findings.push(self.violation(
                    "directional-derivative-mismatch",
                    "FMI 3.0 2.2.11: fmi3GetDirectionalDerivative",
                    format!(
                        "d {}/d {} {mode}: the FMU says {d}, a central difference {f}",
                        element(y, i),
                        element(u, k)
                    ),
                ));
            }
        }
        Ok(())
    }
}
