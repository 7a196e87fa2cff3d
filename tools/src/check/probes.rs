//! The probes of `mrf-tools check`, each run in a child process.

use super::*;

mod model_exchange;

pub(super) struct Probe<'a> {
    pub(super) fmu: &'a Fmu,
    pub(super) options: &'a CheckOptions,
    pub(super) name: &'a str,
}

/// A perturbed value of a known that stays within its limits, or None.
pub(super) fn perturbed(v: &ImportedVariable, current: TypedValue) -> Option<TypedValue> {
    let parse = |s: &Option<String>| s.as_deref().and_then(|x| x.parse::<f64>().ok());
    let (lo, hi) = (parse(&v.min), parse(&v.max));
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
        let index = |v: &ImportedVariable| {
            self.description()
                .variables
                .iter()
                .position(|w| w.value_reference == v.value_reference && w.name == v.name)
        };
        let (Some(vi), Some(ki)) = (index(variable), index(known)) else {
            return false;
        };
        unknowns
            .iter()
            .find(|u| u.variable == vi)
            .is_none_or(|u| u.dependencies.as_ref().is_none_or(|d| d.contains(&ki)))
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

    /// Each known of Initialization Mode perturbed (where set and get may
    /// interleave): an initial unknown that moves must declare the known.
    pub(super) fn initial_dependencies(&self) -> Result<Vec<Finding>> {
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
        let Some(base) = read_all(self, &mut s) else {
            // The initialization probe reports unreadable outputs.
            return Ok(Vec::new());
        };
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
            if self.set(&mut s, known, value).is_err() {
                continue;
            }
            if let Some(moved) = read_all(self, &mut s) {
                for ((v, a), b) in unknowns.iter().zip(&base).zip(&moved) {
                    let changed = match (a, b) {
                        (TypedValue::Real(a), TypedValue::Real(b)) => !close(*a, *b, 1e-12, 0.0),
                        _ => a != b,
                    };
                    if changed && !self.declared(&md.initial_unknowns, v, known) {
                        findings.push(self.finding(Severity::Violation, "undeclared-initial-dependency", "FMI 2.0 3.2.3: ModelStructure/InitialUnknowns dependencies", format!("the initial value of {} changes with {} ({a:?} -> {b:?}) but does not declare it", v.name, known.name), false));
                    }
                }
            }
            self.set(&mut s, known, original)?;
        }
        Ok(findings)
    }

    /// After initialization: the declared Outputs dependencies against the
    /// FMU's own directional derivatives, and a set-then-get as evidence.
    pub(super) fn output_dependencies(&self) -> Result<Vec<Finding>> {
        let md = self.description();
        let provides = md.capability("providesDirectionalDerivative");
        let mut s = self.initialized("check")?;
        self.run(&mut s, 0.0, 0, 3)?;
        let mut findings = Vec::new();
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
                if !close(before, after, 1e-12, 0.0) {
                    if !declared {
                        findings.push(self.finding(Severity::Violation, "undeclared-output-dependency", "FMI 2.0 3.2.3: ModelStructure/Outputs dependencies", format!("{} changes when {} is set ({before} -> {after}) but declares no dependency on it", output.name, input.name), true));
                    } else if derivative == Some(0.0) {
                        findings.push(self.finding(Severity::Violation, "zero-directional-derivative", "FMI 2.0 2.1.9: fmi2GetDirectionalDerivative", format!("d {}/d {} is reported 0, but setting {} moves {} ({before} -> {after})", output.name, input.name, input.name, output.name), true));
                    }
                }
            }
        }
        Ok(findings)
    }

    /// Directional derivatives against central differences: of the initial
    /// unknowns in Initialization Mode (a conformant sequence), and of the
    /// outputs between steps (lenient).
    pub(super) fn directional_derivatives(&self) -> Result<Vec<Finding>> {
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
                let x = self.get_real(&mut s, input)?;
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
    pub(super) fn output_derivatives(&self) -> Result<Vec<Finding>> {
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
                if order == 1 && accepted && value != 0.0 && md.capability("canGetAndSetFMUstate") {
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

    /// An instance brought into `state` by the standard's calls.
    fn instance_in(&self, state: State) -> Result<Slave<'_>> {
        let mut s = match state {
            State::Instantiated => {
                trace("fmi2Instantiate");
                self.fmu.instantiate("table", false)?
            }
            _ => self.in_initialization("table")?,
        };
        if matches!(state, State::StepComplete | State::Terminated) {
            trace("fmi2ExitInitializationMode");
            s.exit_initialization_mode()?;
        }
        if state == State::Terminated {
            trace("fmi2Terminate");
            s.terminate()?;
        }
        Ok(s)
    }

    /// Whether the description promises the function at all.
    fn promised(&self, f: Function) -> bool {
        let md = self.description();
        match f {
            Function::GetFmuState | Function::SetFmuState | Function::FreeFmuState => {
                md.capability("canGetAndSetFMUstate")
            }
            Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::DeSerializeFmuState => md.capability("canSerializeFMUstate"),
            Function::GetDirectionalDerivative => md.capability("providesDirectionalDerivative"),
            Function::SetRealInputDerivatives => md.capability("canInterpolateInputs"),
            Function::GetRealOutputDerivatives => md.max_output_derivative_order() > 0,
            // Only in stepInProgress, which the probes cannot reach.
            Function::CancelStep => false,
            // The FMI 2.0 co-simulation functions (this probe drives the FMI 2.0 API).
            other => !other.is_model_exchange() && other.in_standard(Standard::Fmi2),
        }
    }

    /// Calls `f` with valid arguments on `c`; the status it returned.
    fn call_in(&self, s: &mut Slave<'_>, f: Function) -> Result<c_int> {
        let api = self.fmu.api();
        let c: Component = s.component();
        let h = self.step_size();
        let (mut real, mut int, mut ptr) = (
            [0.0f64; 1],
            [0 as c_int; 1],
            [std::ptr::null::<std::ffi::c_char>(); 1],
        );
        let vr = [0u32; 1];
        trace(f.name());
        let with_state = |body: &dyn Fn(FmuState) -> c_int| -> c_int {
            let mut state: FmuState = std::ptr::null_mut();
            let got = unsafe { (api.get_fmu_state)(c, &mut state) };
            if got != status::OK {
                return got;
            }
            let st = body(state);
            unsafe { (api.free_fmu_state)(c, &mut state) };
            st
        };
        Ok(unsafe {
            match f {
                Function::SetDebugLogging => (api.set_debug_logging)(c, 0, 0, ptr.as_ptr()),
                Function::SetupExperiment => (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                Function::EnterInitializationMode => (api.enter_initialization_mode)(c),
                Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
                Function::Terminate => (api.terminate)(c),
                Function::Reset => (api.reset)(c),
                Function::GetReal => (api.get_real)(c, vr.as_ptr(), 0, real.as_mut_ptr()),
                Function::GetInteger => (api.get_integer)(c, vr.as_ptr(), 0, int.as_mut_ptr()),
                Function::GetBoolean => (api.get_boolean)(c, vr.as_ptr(), 0, int.as_mut_ptr()),
                Function::GetString => (api.get_string)(c, vr.as_ptr(), 0, ptr.as_mut_ptr()),
                Function::SetReal => (api.set_real)(c, vr.as_ptr(), 0, real.as_ptr()),
                Function::SetInteger => (api.set_integer)(c, vr.as_ptr(), 0, int.as_ptr()),
                Function::SetBoolean => (api.set_boolean)(c, vr.as_ptr(), 0, int.as_ptr()),
                Function::SetString => (api.set_string)(c, vr.as_ptr(), 0, ptr.as_ptr()),
                Function::GetFmuState => with_state(&|_| status::OK),
                Function::SetFmuState => with_state(&|state| (api.set_fmu_state)(c, state)),
                Function::FreeFmuState => {
                    let mut state: FmuState = std::ptr::null_mut();
                    match (api.get_fmu_state)(c, &mut state) {
                        status::OK => (api.free_fmu_state)(c, &mut state),
                        other => other,
                    }
                }
                Function::SerializedFmuStateSize => with_state(&|state| {
                    let mut n = 0usize;
                    (api.serialized_fmu_state_size)(c, state, &mut n)
                }),
                Function::SerializeFmuState => with_state(&|state| {
                    let mut n = 0usize;
                    let st = (api.serialized_fmu_state_size)(c, state, &mut n);
                    if st != status::OK {
                        return st;
                    }
                    let mut bytes = vec![0 as std::ffi::c_char; n];
                    (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), n)
                }),
                Function::DeSerializeFmuState => with_state(&|state| {
                    let mut n = 0usize;
                    if (api.serialized_fmu_state_size)(c, state, &mut n) != status::OK {
                        return status::ERROR;
                    }
                    let mut bytes = vec![0 as std::ffi::c_char; n];
                    if (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), n) != status::OK {
                        return status::ERROR;
                    }
                    let mut copy: FmuState = std::ptr::null_mut();
                    let st = (api.deserialize_fmu_state)(c, bytes.as_ptr(), n, &mut copy);
                    if st == status::OK {
                        (api.free_fmu_state)(c, &mut copy);
                    }
                    st
                }),
                Function::GetDirectionalDerivative => (api.get_directional_derivative)(
                    c,
                    vr.as_ptr(),
                    0,
                    vr.as_ptr(),
                    0,
                    real.as_ptr(),
                    real.as_mut_ptr(),
                ),
                Function::SetRealInputDerivatives => {
                    (api.set_real_input_derivatives)(c, vr.as_ptr(), 0, int.as_ptr(), real.as_ptr())
                }
                Function::GetRealOutputDerivatives => (api.get_real_output_derivatives)(
                    c,
                    vr.as_ptr(),
                    0,
                    int.as_ptr(),
                    real.as_mut_ptr(),
                ),
                Function::DoStep => (api.do_step)(c, 0.0, h, 1),
                Function::GetStatus => {
                    let mut st = 0;
                    (api.get_status)(c, status_kind::DO_STEP_STATUS, &mut st)
                }
                Function::GetRealStatus => {
                    (api.get_real_status)(c, status_kind::LAST_SUCCESSFUL_TIME, real.as_mut_ptr())
                }
                Function::GetIntegerStatus => {
                    (api.get_integer_status)(c, status_kind::DO_STEP_STATUS, int.as_mut_ptr())
                }
                Function::GetBooleanStatus => {
                    (api.get_boolean_status)(c, status_kind::TERMINATED, int.as_mut_ptr())
                }
                Function::GetStringStatus => {
                    (api.get_string_status)(c, status_kind::PENDING_STATUS, ptr.as_mut_ptr())
                }
                _ => bail!("{} is not probed", f.name()),
            }
        })
    }

    /// Every function the description promises, in every state a master can
    /// bring an instance into: refusing a call the table of 4.2.4 allows is
    /// a violation, accepting one it does not allow a robustness warning.
    pub(super) fn call_table(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        let states = [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::Terminated,
        ];
        for f in Function::ALL.iter().copied().filter(|&f| self.promised(f)) {
            for state in states {
                let mut s = self.instance_in(state)?;
                let st = self.call_in(&mut s, f)?;
                let status_query = matches!(
                    f,
                    Function::GetStatus
                        | Function::GetRealStatus
                        | Function::GetIntegerStatus
                        | Function::GetBooleanStatus
                        | Function::GetStringStatus
                );
                // 4.2.3: a status the FMU cannot give is fmi2Discard.
                let accepted = st <= status::WARNING || (status_query && st == status::DISCARD);
                let allowed = f.allowed_in(Interface::CoSimulation, state);
                if allowed && !accepted {
                    findings.push(self.finding(
                        Severity::Violation,
                        if status_query {
                            "status-query-error"
                        } else {
                            "refuses-allowed-call"
                        },
                        if status_query {
                            "FMI 2.0 4.2.3: a status that is not available is fmi2Discard"
                        } else {
                            "FMI 2.0 4.2.4: the table of allowed calls"
                        },
                        format!(
                            "{} in state {state:?} returned {}",
                            f.name(),
                            status::name(st)
                        ),
                        false,
                    ));
                }
                if !allowed && accepted {
                    findings.push(self.finding(Severity::Warning, "accepts-forbidden-call", "FMI 2.0 4.2.4 (robustness: the environment must guarantee the sequence, 2.1)", format!("{} in state {state:?} returned {}, though the table does not allow it there", f.name(), status::name(st)), false));
                }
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
