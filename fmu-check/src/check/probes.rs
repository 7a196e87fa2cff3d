//! The FMI 2.0 probes of the checker, each run in a child process.

use super::*;

mod call_table;
mod dependencies;
mod model_exchange;
mod resolution;

pub(super) struct Probe<'a> {
    pub(super) fmu: &'a Fmu,
    pub(super) options: &'a CheckOptions,
    pub(super) name: &'a str,
}

/// A perturbed value of a known that stays within its limits, or None.
pub(super) fn perturbed(v: &ImportedVariable, current: TypedValue) -> Option<TypedValue> {
    let (lo, hi) = v.limits();
    let inside = |x: f64| lo.is_none_or(|l| x >= l) && hi.is_none_or(|h| x <= h);
    match current {
        TypedValue::Real(x) => {
            let delta = (x.abs() * 1e-3).max(1e-6);
            [x + delta, x - delta]
                .into_iter()
                .find(|&y| inside(y))
                .map(TypedValue::Real)
        }
        TypedValue::Boolean(b) => Some(TypedValue::Boolean(!b)),
        TypedValue::Integer(i) if !v.items.is_empty() => v
            .items
            .iter()
            .map(|item| item.1)
            .find(|&x| x != i)
            .map(TypedValue::Integer),
        TypedValue::Integer(i) => [i + 1, i - 1]
            .into_iter()
            .find(|&y| inside(f64::from(y)))
            .map(TypedValue::Integer),
    }
}

/// Whether `variable`'s entry in `unknowns` lists `known`: by value
/// reference, so that an alias (FMI 2.0 2.2.7: variables of one value
/// reference and type are one variable) counts as the variable it aliases;
/// an unknown not listed, or without dependencies, depends on every known.
pub(super) fn lists(
    variables: &[ImportedVariable],
    unknowns: &[crate::importer::ImportedUnknown],
    variable: &ImportedVariable,
    known: &ImportedVariable,
) -> bool {
    let same = |i: usize, v: &ImportedVariable| {
        variables
            .get(i)
            .is_some_and(|w| w.value_reference == v.value_reference && w.type_name == v.type_name)
    };
    let entries: Vec<_> = unknowns
        .iter()
        .filter(|u| same(u.variable, variable))
        .collect();
    entries.is_empty()
        || entries.iter().any(|u| {
            u.dependencies
                .as_ref()
                .is_none_or(|d| d.iter().any(|&i| same(i, known)))
        })
}

impl Probe<'_> {
    fn finding(
        &self,
        severity: Severity,
        rule: &str,
        clause: &str,
        message: String,
        lenient: bool,
    ) -> Finding {
        Finding::new(self.name, severity, rule, clause, message, lenient)
    }

    fn description(&self) -> &crate::importer::ImportedDescription {
        &self.fmu.description
    }

    /// Whether a step of another size than [`Self::step_size`] may be made:
    /// only with canHandleVariableCommunicationStepSize="true" (FMI 2.0
    /// 4.3.1; false by default), else the importer keeps one step size.
    fn may_vary_step(&self) -> bool {
        self.description()
            .capability("canHandleVariableCommunicationStepSize")
    }

    fn step_size(&self) -> f64 {
        self.description().default_step_size.unwrap_or(1e-3)
    }

    fn variable(&self, index: usize) -> &ImportedVariable {
        &self.description().variables[index]
    }

    fn real_outputs(&self) -> Vec<&ImportedVariable> {
        self.description()
            .outputs()
            .filter(|v| v.type_name == "Real")
            .collect()
    }

    fn real_inputs(&self) -> Vec<&ImportedVariable> {
        self.description()
            .variables
            .iter()
            .filter(|v| v.causality == "input" && v.type_name == "Real")
            .collect()
    }

    /// A new instance in Initialization Mode with the start values set.
    fn in_initialization(&self, name: &str) -> Result<Slave<'_>> {
        trace("fmi2Instantiate");
        let mut s = self.fmu.instantiate(name, false)?;
        trace("fmi2SetupExperiment");
        s.setup_experiment(0.0, None)?;
        trace("fmi2EnterInitializationMode");
        s.enter_initialization_mode()?;
        for (n, v) in &self.options.starts {
            trace("fmi2Set* (start value)");
            s.set_by_name(n, v)?;
        }
        Ok(s)
    }

    fn initialized(&self, name: &str) -> Result<Slave<'_>> {
        let mut s = self.in_initialization(name)?;
        trace("fmi2ExitInitializationMode");
        s.exit_initialization_mode()?;
        Ok(s)
    }

    fn get(&self, s: &mut Slave<'_>, v: &ImportedVariable) -> Result<TypedValue> {
        let api = self.fmu.api();
        let vr = [v.value_reference];
        trace("fmi2Get*");
        let (status, value) = unsafe {
            match v.type_name.as_str() {
                "Real" => {
                    let mut x = [0.0];
                    (
                        (api.get_real)(s.component(), vr.as_ptr(), 1, x.as_mut_ptr()),
                        TypedValue::Real(x[0]),
                    )
                }
                "Boolean" => {
                    let mut x: [c_int; 1] = [0];
                    (
                        (api.get_boolean)(s.component(), vr.as_ptr(), 1, x.as_mut_ptr()),
                        TypedValue::Boolean(x[0] != 0),
                    )
                }
                _ => {
                    let mut x: [c_int; 1] = [0];
                    (
                        (api.get_integer)(s.component(), vr.as_ptr(), 1, x.as_mut_ptr()),
                        TypedValue::Integer(x[0]),
                    )
                }
            }
        };
        if status > status::WARNING {
            bail!("fmi2Get of {} returned {}", v.name, status::name(status));
        }
        Ok(value)
    }

    fn set(&self, s: &mut Slave<'_>, v: &ImportedVariable, value: TypedValue) -> Result<()> {
        trace("fmi2Set*");
        let vr = [v.value_reference];
        match value {
            TypedValue::Real(x) => s.set_real(&vr, &[x]),
            TypedValue::Boolean(b) => s.set_boolean(&vr, &[b]),
            TypedValue::Integer(i) => s.set_integer(&vr, &[i]),
        }
    }

    fn get_real(&self, s: &mut Slave<'_>, v: &ImportedVariable) -> Result<f64> {
        match self.get(s, v)? {
            TypedValue::Real(x) => Ok(x),
            _ => bail!("{} is not a Real", v.name),
        }
    }

    fn directional(&self, s: &mut Slave<'_>, unknown: u32, known: u32) -> Option<f64> {
        let mut out = [f64::NAN];
        trace("fmi2GetDirectionalDerivative");
        let status = unsafe {
            (self.fmu.api().get_directional_derivative)(
                s.component(),
                &unknown,
                1,
                &known,
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        };
        (status <= status::WARNING).then_some(out[0])
    }

    fn declared(
        &self,
        unknowns: &[crate::importer::ImportedUnknown],
        variable: &ImportedVariable,
        known: &ImportedVariable,
    ) -> bool {
        lists(&self.description().variables, unknowns, variable, known)
    }

    /// The inputs driven during a run: start + a small deterministic wave.
    fn drive_inputs(&self, s: &mut Slave<'_>, k: usize) -> Result<()> {
        for v in self.real_inputs() {
            let start = v
                .start
                .as_deref()
                .and_then(|x| x.parse::<f64>().ok())
                .unwrap_or(0.0);
            let value = start + 0.01 * (1.0 + start.abs()) * (k as f64 * 0.7).sin();
            self.set(s, v, TypedValue::Real(value))?;
        }
        Ok(())
    }

    /// `steps` communication steps from t, the inputs driven, the Real
    /// outputs recorded after each (bits).
    fn run(&self, s: &mut Slave<'_>, t0: f64, k0: usize, steps: usize) -> Result<Vec<Vec<u64>>> {
        let h = self.step_size();
        let outputs = self.real_outputs();
        let mut record = Vec::with_capacity(steps);
        for k in k0..k0 + steps {
            self.drive_inputs(s, k)?;
            trace("fmi2DoStep");
            s.do_step(t0 + (k - k0) as f64 * h, h)?;
            let row = outputs
                .iter()
                .map(|v| self.get_real(s, v).map(f64::to_bits))
                .collect::<Result<Vec<_>>>()?;
            record.push(row);
        }
        Ok(record)
    }

    /// Outputs read in Initialization Mode equal those right after
    /// fmi2ExitInitializationMode (4.2.4: the equations are active there).
    pub(super) fn initialization(&self) -> Result<Vec<Finding>> {
        let mut s = self.in_initialization("check")?;
        let outputs = self.real_outputs();
        let mut in_init = Vec::new();
        let mut findings = Vec::new();
        for v in &outputs {
            match self.get_real(&mut s, v) {
                Ok(x) => in_init.push(Some(x)),
                Err(e) => {
                    findings.push(self.finding(
                        Severity::Violation,
                        "get-in-initialization-mode",
                        "FMI 2.0 4.2.4: fmi2GetReal is allowed in Initialization Mode",
                        format!("{}: {e}", v.name),
                        false,
                    ));
                    in_init.push(None);
                }
            }
        }
        trace("fmi2ExitInitializationMode");
        s.exit_initialization_mode()?;
        for (v, before) in outputs.iter().zip(in_init) {
            let after = self.get_real(&mut s, v)?;
            if let Some(before) = before {
                if !close(before, after, 1e-9, 1e-12) {
                    findings.push(self.finding(Severity::Violation, "outputs-in-initialization-mode", "FMI 2.0 4.2.4: in Initialization Mode the outputs are computed", format!("{} reads {before} in Initialization Mode and {after} after fmi2ExitInitializationMode", v.name), false));
                }
            }
        }
        Ok(findings)
    }

    /// FMU states: get, run, set, run again bit-identically; serialized into
    /// a fresh instance, the same.
    pub(super) fn fmu_state(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        if !md.capability("canGetAndSetFMUstate") {
            return Ok(Vec::new());
        }
        let api = self.fmu.api();
        let mut findings = Vec::new();
        let mut s = self.initialized("check")?;
        let h = self.step_size();
        self.run(&mut s, 0.0, 0, 10)?;
        let t = 10.0 * h;
        let mut state: FmuState = std::ptr::null_mut();
        trace("fmi2GetFMUstate");
        let st = unsafe { (api.get_fmu_state)(s.component(), &mut state) };
        if st != status::OK {
            findings.push(self.finding(
                Severity::Violation,
                "fmu-state-refused",
                "FMI 2.0 2.1.8: canGetAndSetFMUstate",
                format!("fmi2GetFMUstate returned {}", status::name(st)),
                false,
            ));
            return Ok(findings);
        }
        let first = self.run(&mut s, t, 10, 10)?;
        trace("fmi2SetFMUstate");
        unsafe { (api.set_fmu_state)(s.component(), state) };
        let again = self.run(&mut s, t, 10, 10)?;
        if first != again {
            findings.push(self.finding(
                Severity::Violation,
                "fmu-state-round-trip",
                "FMI 2.0 2.1.8: fmi2SetFMUstate restores the state",
                "the run after fmi2SetFMUstate differs from the run after fmi2GetFMUstate".into(),
                false,
            ));
        }
        if md.capability("canSerializeFMUstate") {
            trace("fmi2SetFMUstate");
            unsafe { (api.set_fmu_state)(s.component(), state) };
            let bytes = s.serialize_state()?;
            let mut fresh = self.initialized("fresh")?;
            trace("fmi2DeSerializeFMUstate");
            fresh.restore_serialized_state(&bytes)?;
            let restored = self.run(&mut fresh, t, 10, 10)?;
            if restored != first {
                findings.push(
                    self.finding(
                        Severity::Violation,
                        "serialized-state-round-trip",
                        "FMI 2.0 2.1.8: canSerializeFMUstate",
                        "a fresh instance restored from the serialized state continues differently"
                            .into(),
                        false,
                    ),
                );
            }
        }
        trace("fmi2FreeFMUstate");
        unsafe { (api.free_fmu_state)(s.component(), &mut state) };
        Ok(findings)
    }

    /// Two instances in one process, interleaved and on two threads, give
    /// what one alone gives.
    pub(super) fn instances(&self) -> Result<Vec<Finding>> {
        let steps = 20;
        let alone = self.run(&mut self.initialized("alone")?, 0.0, 0, steps)?;
        let (mut a, mut b) = (self.initialized("a")?, self.initialized("b")?);
        let h = self.step_size();
        let (mut ra, mut rb) = (Vec::new(), Vec::new());
        for k in 0..steps {
            ra.extend(self.run(&mut a, k as f64 * h, k, 1)?);
            rb.extend(self.run(&mut b, k as f64 * h, k, 1)?);
        }
        let mut findings = Vec::new();
        if ra != alone || rb != alone {
            findings.push(
                self.finding(
                    Severity::Violation,
                    "instances-interfere",
                    "FMI 2.0 2.1.5: instances are independent",
                    "two instances stepped in turn in one process differ from one instance alone"
                        .into(),
                    false,
                ),
            );
        }
        let threaded: Vec<Result<Vec<Vec<u64>>>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..2)
                .map(|i| {
                    scope.spawn(move || {
                        self.run(&mut self.initialized(&format!("thread{i}"))?, 0.0, 0, steps)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err(anyhow::anyhow!("a thread panicked")))
                })
                .collect()
        });
        for r in threaded {
            if r? != alone {
                findings.push(self.finding(
                    Severity::Violation,
                    "instances-interfere",
                    "FMI 2.0 2.1.5: instances are independent",
                    "an instance on its own thread differs from one instance alone".into(),
                    false,
                ));
                break;
            }
        }
        Ok(findings)
    }

    /// A short seeded campaign of random call sequences (the calling rules
    /// broken on purpose): a caught panic or a refusal without a message is a
    /// robustness warning; a crash ends the child, and the parent reports it.
    pub(super) fn fuzz(&self) -> Result<Vec<Finding>> {
        let r = crate::fuzz::run_with(
            &[self.fmu],
            self.options.fuzz_sequences,
            self.options.seed,
            &self.options.starts,
        )?;
        let mut findings = Vec::new();
        if r.panics_caught > 0 || r.unexplained_refusals > 0 {
            findings.push(self.finding(Severity::Warning, "fuzz", "FMI 2.0 2.1.5: a refused call tells the logger why", format!("{} sequences, {} calls: {} caught panics, {} refusals without a message; first: {}", r.sequences, r.calls, r.panics_caught, r.unexplained_refusals, r.first_problem.unwrap_or_default()), false));
        }
        Ok(findings)
    }
}
