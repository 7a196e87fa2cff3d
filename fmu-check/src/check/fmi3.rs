//! The checker's probes of an FMI 3.0 FMU, through the FMI 3.0 C API
//! (`importer3`): what the binary answers against what its
//! modelDescription.xml promises. Each runs in a child process, as the FMI
//! 2.0 probes do.

use super::{close, rounding_noise, trace, CheckOptions, Finding, Severity};
use crate::importer3::{Fmu3, Instance3, Interface3, Values3, Variable3};
use anyhow::{bail, Context, Result};
use std::collections::HashMap;

mod modes;
mod partials;
mod scheduled;

/// The FMI 3.0 probes, in the order they run.
pub const PROBES3: [&str; 9] = [
    "fmi3-dependencies",
    "fmi3-partial-derivatives",
    "fmi3-adjoint",
    "fmi3-fmu-state",
    "fmi3-event-mode",
    "fmi3-model-exchange",
    "fmi3-scheduled-execution",
    // check/call_table3.rs, dispatched by check::run_probe
    super::call_table3::PROBE,
    "fmi3-fuzz",
];

/// The interface a probe drives (None: any the FMU offers).
pub fn interface_of(probe: &str) -> Option<Interface3> {
    match probe {
        "fmi3-dependencies" => None,
        "fmi3-model-exchange" => Some(Interface3::ModelExchange),
        "fmi3-scheduled-execution" => Some(Interface3::ScheduledExecution),
        _ => Some(Interface3::CoSimulation),
    }
}

/// Whether `path` is an FMI 3.0 FMU (its modelDescription.xml says so).
pub fn is_fmi3(path: &std::path::Path) -> Result<bool> {
    let xml = crate::importer::read_model_description(path)?;
    Ok(xml.contains("fmiVersion=\"3.0\""))
}

struct Probe3<'a> {
    fmu: &'a Fmu3,
    options: &'a CheckOptions,
    name: &'static str,
}

impl Probe3<'_> {
    fn violation(&self, rule: &str, clause: &str, message: String) -> Finding {
        Finding::new(self.name, Severity::Violation, rule, clause, message, false)
    }

    fn name_of(&self, vr: u32) -> String {
        self.fmu
            .description
            .variable_by_vr(vr)
            .map_or_else(|| format!("vr {vr}"), |v| v.name.clone())
    }

    /// The number of values of `v` (its elements, FMI 3.0 2.4.7.4).
    fn count(&self, v: &Variable3) -> Result<usize> {
        self.fmu.description.element_count(v, &HashMap::new())
    }

    fn get(&self, s: &mut Instance3<'_>, v: &Variable3) -> Result<Values3> {
        trace(&format!("fmi3Get{} {}", v.type_name, v.name));
        s.get_values(v, self.count(v)?)
    }

    fn set(&self, s: &mut Instance3<'_>, v: &Variable3, values: &Values3) -> Result<()> {
        trace(&format!("fmi3Set{} {}", v.type_name, v.name));
        s.set_values(v, values)
    }

    /// The largest value an integer may take: its max, an enumeration's
    /// largest item.
    fn max_of(&self, v: &Variable3) -> Option<f64> {
        let items = v
            .declared_type
            .as_ref()
            .and_then(|t| self.fmu.description.enumerations.get(t));
        match items {
            Some(items) => items.iter().map(|(_, x)| *x as f64).reduce(f64::max),
            None => v.max,
        }
    }

    /// A Co-Simulation instance in Initialization Mode with the start values set.
    fn initializing(&self) -> Result<Instance3<'_>> {
        let mut s = self.fmu.instantiate_cs("check3")?;
        self.enter_initialization(&mut s)?;
        Ok(s)
    }

    /// An instance of the first interface the FMU offers (Co-Simulation,
    /// Model Exchange, Scheduled Execution), in Initialization Mode.
    fn initializing_any(&self) -> Result<Instance3<'_>> {
        let mut s = if self.fmu.offers(Interface3::CoSimulation) {
            self.fmu.instantiate_cs("check3")?
        } else if self.fmu.offers(Interface3::ModelExchange) {
            self.fmu.instantiate_me("check3")?
        } else {
            self.fmu.instantiate_se("check3")?
        };
        self.enter_initialization(&mut s)?;
        Ok(s)
    }

    fn enter_initialization(&self, s: &mut Instance3<'_>) -> Result<()> {
        trace("fmi3EnterInitializationMode");
        s.enter_initialization_mode(0.0, None)?;
        for (name, value) in &self.options.starts {
            self.set_start(s, name, value)?;
        }
        Ok(())
    }

    fn set_start(&self, s: &mut Instance3<'_>, name: &str, text: &str) -> Result<()> {
        let v = self.fmu.description.variable(name)?;
        let items = v
            .declared_type
            .as_ref()
            .and_then(|t| self.fmu.description.enumerations.get(t));
        let text = match items.and_then(|i| i.iter().find(|(n, _)| n == text)) {
            Some((_, value)) => value.to_string(),
            None => text.to_owned(),
        };
        let values = Values3::parse(&v.type_name, &text, self.count(v)?)
            .with_context(|| format!("--start {name}={text}"))?;
        self.set(s, v, &values)
            .with_context(|| format!("setting {name} = {text}"))
    }

    /// The Output elements' variables.
    fn outputs(&self) -> Vec<&Variable3> {
        self.unknown_variables("Output")
    }

    /// The variables of the ModelStructure elements `element`, clocks left
    /// out (their values are no signals to difference).
    fn unknown_variables(&self, element: &str) -> Vec<&Variable3> {
        let d = &self.fmu.description;
        d.unknowns(element)
            .filter_map(|(vr, _)| d.variable_by_vr(vr))
            .filter(|v| v.type_name != "Clock")
            .collect()
    }

    /// The inputs the probes perturb: all but clocks.
    fn inputs(&self) -> Vec<&Variable3> {
        self.fmu
            .description
            .variables
            .iter()
            .filter(|v| v.causality == "input" && v.type_name != "Clock")
            .collect()
    }

    /// The values of `variables`, each with the function of its type.
    fn read_all(&self, s: &mut Instance3<'_>, variables: &[&Variable3]) -> Result<Vec<Values3>> {
        variables.iter().map(|v| self.get(s, v)).collect()
    }

    /// d unknown / d known by fmi3GetDirectionalDerivative, seeded with
    /// unit vector `k` of the known's elements: the unknown's elements.
    fn directional(
        &self,
        s: &Instance3<'_>,
        unknown: &Variable3,
        known: &Variable3,
        k: usize,
    ) -> Result<Vec<f64>> {
        let mut seed = vec![0.0; self.count(known)?];
        seed[k] = 1.0;
        let mut d = vec![0.0; self.count(unknown)?];
        trace("fmi3GetDirectionalDerivative");
        // SAFETY: our instance, arrays of the lengths passed.
        let status = unsafe {
            (self.fmu.api.get_directional_derivative)(
                s.c,
                &unknown.value_reference,
                1,
                &known.value_reference,
                1,
                seed.as_ptr(),
                seed.len(),
                d.as_mut_ptr(),
                d.len(),
            )
        };
        s.check("fmi3GetDirectionalDerivative", status)?;
        Ok(d)
    }

    /// fmi3GetVariableDependencies of `vr`: the value references, sorted.
    fn answered(&self, s: &Instance3<'_>, vr: u32) -> Result<Option<Vec<u32>>> {
        let api = &self.fmu.api;
        let mut n = 0;
        trace("fmi3GetNumberOfVariableDependencies");
        // SAFETY: our instance and output variables of the lengths passed.
        unsafe {
            if (api.get_number_of_variable_dependencies)(s.c, vr, &mut n) > 1 {
                self.fmu.take_log();
                return Ok(None);
            }
            let (mut de, mut ind, mut ie, mut kinds) =
                (vec![0; n], vec![0; n], vec![0; n], vec![0; n]);
            trace("fmi3GetVariableDependencies");
            let status = (api.get_variable_dependencies)(
                s.c,
                vr,
                de.as_mut_ptr(),
                ind.as_mut_ptr(),
                ie.as_mut_ptr(),
                kinds.as_mut_ptr(),
                n,
            );
            s.check("fmi3GetVariableDependencies", status)?;
            ind.sort_unstable();
            Ok(Some(ind))
        }
    }

    /// fmi3GetVariableDependencies against ModelStructure, in Initialization
    /// Mode (InitialUnknown) and after it (Output), if the FMU declares
    /// providesPerElementDependencies (FMI 3.0 2.2.10).
    fn dependencies(&self) -> Result<Vec<Finding>> {
        let clause =
            "FMI 3.0 2.2.10: fmi3GetVariableDependencies gives ModelStructure's dependencies";
        let promised = self.fmu.description.interfaces.iter().any(|(_, a)| {
            a.get("providesPerElementDependencies")
                .is_some_and(|v| v == "true")
        });
        let mut findings = Vec::new();
        if !promised {
            // The functions are for FMUs that declare the capability (FMI 3.0
            // 2.2.10); pythonfmu3's, for one, throws without it.
            return Ok(findings);
        }
        let mut s = self.initializing_any()?;
        let mut compare = |s: &Instance3<'_>, element: &str| -> Result<()> {
            for (vr, declared) in self.fmu.description.unknowns(element) {
                let Some(declared) = declared else { continue };
                let mut declared = declared.to_vec();
                declared.sort_unstable();
                match self.answered(s, vr)? {
                    None => findings.push(Finding::new(
                        self.name,
                        Severity::Violation,
                        "dependencies-not-answered",
                        "FMI 3.0 2.2.10: providesPerElementDependencies",
                        format!(
                            "{}: fmi3GetNumberOfVariableDependencies refused ({element}) though providesPerElementDependencies is true",
                            self.name_of(vr)
                        ),
                        false,
                    )),
                    Some(answer) if answer != declared => findings.push(self.violation(
                        "dependencies-differ",
                        clause,
                        format!(
                        "{} ({element}): the binary says {:?}, the description {:?}",
                        self.name_of(vr),
                        answer.iter().map(|&d| self.name_of(d)).collect::<Vec<_>>(),
                        declared.iter().map(|&d| self.name_of(d)).collect::<Vec<_>>()
                    ),
                    )),
                    _ => {}
                }
            }
            Ok(())
        };
        compare(&s, "InitialUnknown")?;
        trace("fmi3ExitInitializationMode");
        s.exit_initialization_mode()?;
        compare(&s, "Output")?;
        Ok(findings)
    }

    /// The continuous Float64 variables among `variables`: those with
    /// directional and adjoint derivatives (FMI 3.0 2.2.11).
    fn differentiable<'v>(&self, variables: &[&'v Variable3]) -> Vec<&'v Variable3> {
        variables
            .iter()
            .copied()
            .filter(|v| v.type_name == "Float64" && v.variability == "continuous")
            .collect()
    }

    /// A derivative the FMU promises (providesDirectional/AdjointDerivatives)
    /// refused in a mode where the standard allows it (FMI 3.0 2.2.11).
    fn derivative_refused(&self, function: &str, mode: &str, e: anyhow::Error) -> Finding {
        self.violation(
            "derivative-refused",
            "FMI 3.0 2.2.11: providesDirectionalDerivatives / providesAdjointDerivatives",
            format!("{function} refused ({mode}): {e:#}"),
        )
    }

    /// fmi3GetAdjointDerivative is the transpose of the directional derivatives.
    fn adjoint(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        if !self.fmu.description.flag("providesAdjointDerivatives") {
            return Ok(findings);
        }
        let inputs = self.differentiable(&self.inputs());
        let outputs = self.differentiable(&self.outputs());
        let input_vrs: Vec<u32> = inputs.iter().map(|v| v.value_reference).collect();
        let n_inputs: usize = inputs.iter().map(|v| self.count(v)).sum::<Result<_>>()?;
        let mut s = self.initializing()?;
        for mode in ["Initialization Mode", "Step Mode"] {
            if mode == "Step Mode" {
                s.exit_initialization_mode()?;
            }
            for y in &outputs {
                let ny = self.count(y)?;
                for j in 0..ny {
                    let mut seed = vec![0.0; ny];
                    seed[j] = 1.0;
                    let mut row = vec![0.0; n_inputs];
                    trace("fmi3GetAdjointDerivative");
                    // SAFETY: our instance, arrays of the lengths passed.
                    let status = unsafe {
                        (self.fmu.api.get_adjoint_derivative)(
                            s.c,
                            &y.value_reference,
                            1,
                            input_vrs.as_ptr(),
                            input_vrs.len(),
                            seed.as_ptr(),
                            seed.len(),
                            row.as_mut_ptr(),
                            row.len(),
                        )
                    };
                    if let Err(e) = s.check("fmi3GetAdjointDerivative", status) {
                        findings.push(self.derivative_refused("fmi3GetAdjointDerivative", mode, e));
                        return Ok(findings);
                    }
                    let mut column = 0;
                    for u in &inputs {
                        for k in 0..self.count(u)? {
                            let dd = match self.directional(&s, y, u, k) {
                                Ok(dd) => dd[j],
                                Err(e) => {
                                    findings.push(self.derivative_refused(
                                        "fmi3GetDirectionalDerivative",
                                        mode,
                                        e,
                                    ));
                                    return Ok(findings);
                                }
                            };
                            if !close(row[column], dd, 1e-12, 1e-15) {
                                findings.push(self.violation("adjoint-not-transpose", "FMI 3.0 2.2.11: fmi3GetAdjointDerivative gives J^T seed", format!(
                                    "{mode}: the adjoint of {} gives {} for {}, the directional derivative {dd}",
                                    y.name, row[column], u.name
                                )));
                            }
                            column += 1;
                        }
                    }
                }
            }
        }
        Ok(findings)
    }

    /// A state serialized mid-run and restored into a fresh instance
    /// continues bit-identically.
    fn fmu_state(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        if !self.fmu.description.flag("canSerializeFMUState") {
            return Ok(findings);
        }
        let outputs = self.outputs();
        let h = self.step_size();
        let run = |s: &mut Instance3<'_>, from: usize, to: usize| -> Result<Vec<String>> {
            let mut seen = Vec::new();
            for k in from..to {
                // Debug text tells every bit pattern of a float apart.
                seen.extend(self.read_all(s, &outputs)?.iter().map(|v| format!("{v:?}")));
                trace("fmi3DoStep");
                s.do_step(k as f64 * h, h)?;
            }
            Ok(seen)
        };
        let mut first = self.initializing()?;
        first.exit_initialization_mode()?;
        run(&mut first, 0, 5)?;
        trace("fmi3SerializeFMUState");
        let bytes = first.serialize_state()?;
        let expected = run(&mut first, 5, 10)?;
        let mut fresh = self.initializing()?;
        fresh.exit_initialization_mode()?;
        trace("fmi3DeserializeFMUState");
        fresh.restore_state(&bytes)?;
        if run(&mut fresh, 5, 10)? != expected {
            findings.push(self.violation("state-not-restored", "FMI 3.0 2.2.6: a deserialized FMU state restores the instance", "after fmi3DeserializeFMUState into a fresh instance the outputs differ from the uninterrupted run".into()));
        }
        Ok(findings)
    }

    /// The communication step of the probes: the default experiment's, or
    /// a fixed internal step, or 1 ms.
    fn step_size(&self) -> f64 {
        self.fmu
            .description
            .default_step_size
            .or_else(|| {
                self.fmu
                    .description
                    .co_simulation
                    .get("fixedInternalStepSize")
                    .and_then(|h| h.parse().ok())
            })
            .unwrap_or(1e-3)
    }

    fn fuzz(&self) -> Result<Vec<Finding>> {
        let r = crate::fuzz3::run(&[self.fmu], self.options.fuzz_sequences, self.options.seed)?;
        Ok(r.first_problem
            .map(|p| {
                Finding::new(
                    self.name,
                    Severity::Warning,
                    "fuzz",
                    "FMI 3.0 2.2.3: functions return a status and log why",
                    format!(
                        "{} calls, {} panics caught, {} refusals without a message; first: {p}",
                        r.calls, r.panics_caught, r.unexplained_refusals
                    ),
                    false,
                )
            })
            .into_iter()
            .collect())
    }
}

/// The child side of one FMI 3.0 probe.
pub fn run_probe3(
    probe: &str,
    fmu_path: &std::path::Path,
    options: &CheckOptions,
) -> Result<Vec<Finding>> {
    let fmu = Fmu3::load_allowing_missing(fmu_path)?;
    let Some(&name) = PROBES3.iter().find(|p| **p == probe) else {
        bail!(
            "unknown probe {probe:?}; the FMI 3.0 probes are {}",
            PROBES3.join(", ")
        );
    };
    let p = Probe3 {
        fmu: &fmu,
        options,
        name,
    };
    let findings = match name {
        "fmi3-dependencies" => p.dependencies(),
        "fmi3-partial-derivatives" => p.partial_derivatives(),
        "fmi3-adjoint" => p.adjoint(),
        "fmi3-fmu-state" => p.fmu_state(),
        "fmi3-event-mode" => p.event_mode(),
        "fmi3-model-exchange" => p.model_exchange(),
        "fmi3-scheduled-execution" => p.scheduled_execution(),
        _ => p.fuzz(),
    };
    // The instances are freed; the binary is unloaded after this.
    trace(super::AT_EXIT);
    findings
}
