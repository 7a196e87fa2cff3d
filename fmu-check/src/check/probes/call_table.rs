//! The call-table probe: every promised function in every state a master
//! can bring an instance into, against the table of FMI 2.0 4.2.4.

use super::*;
use crate::check::oracle;

/// The oracle's name of a state of the export layer's instances.
fn oracle_state(state: State) -> oracle::State {
    match state {
        State::Instantiated => oracle::State::Instantiated,
        State::InitializationMode => oracle::State::InitializationMode,
        State::StepComplete => oracle::State::StepComplete,
        State::Terminated => oracle::State::Terminated,
        State::Error => oracle::State::Error,
        State::EventMode => oracle::State::EventMode,
        State::ContinuousTimeMode => oracle::State::ContinuousTimeMode,
    }
}

impl Probe<'_> {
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
                _ => return Err(checker_limit(format!("{} is not probed", f.name()))),
            }
        })
    }

    /// Every function the description promises, in every state a master can
    /// bring an instance into: refusing a call the table of 4.2.4 allows is
    /// a violation, accepting one it does not allow a robustness warning.
    pub(in crate::check) fn call_table(&self) -> Result<Vec<Finding>> {
        let mut findings = Vec::new();
        let states = [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::Terminated,
        ];
        // The functions and verdicts of the checker's own transcription of
        // the table of 4.2.4 (`check::oracle`), not the export layer's.
        let cs = oracle::Interface::CoSimulation {
            event_mode_used: false,
        };
        let functions = oracle::fmi2::functions(cs).into_iter();
        let functions = functions.filter_map(Function::by_name);
        let cells = functions
            .filter(|&f| self.promised(f))
            .flat_map(|f| states.map(|state| (f, state)));
        // A resumed child (after a crash or hang in a cell) starts after it.
        for (number, (f, state)) in cells.enumerate().skip(self.options.skip_cells) {
            let cell = oracle::fmi2::cell(cs, f.name(), oracle_state(state))
                .with_context(|| format!("no cell of {} in {state:?}", f.name()))?;
            // The parent reads these: a crash or hang in or after a call the
            // table does not allow is the checker's doing (runner.rs).
            if self.fmu.once_per_process() && number > self.options.skip_cells {
                // canBeInstantiatedOnlyOncePerProcess: the next cell in
                // the next child (the parent reads this line).
                println!("RESUME {number}");
                break;
            }
            eprintln!("cell {number} setup {} in {state:?}", f.name());
            let mut s = self.instance_in(state)?;
            eprintln!(
                "cell {number} {} {} in {state:?}",
                if cell.may_call() {
                    "allowed"
                } else {
                    "not-allowed"
                },
                f.name()
            );
            {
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
                let allowed = cell.may_call();
                let open = matches!(cell.verdict, oracle::Verdict::Open(_));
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
                            &cell.clause
                        },
                        format!(
                            "{} in state {state:?} returned {}",
                            f.name(),
                            status::name(st)
                        ),
                        false,
                    ));
                }
                if !allowed && !open && accepted {
                    findings.push(self.finding(Severity::Warning, "accepts-forbidden-call", &format!("{} (robustness: the environment must guarantee the sequence, 2.1)", cell.clause), format!("{} in state {state:?} returned {}, though the table does not allow it there", f.name(), status::name(st)), false));
                }
            }
            trace(&format!(
                "fmi2FreeInstance (after {} in {state:?})",
                f.name()
            ));
            drop(s);
            // Said at once: a crash in a later cell ends this process.
            for f in findings.drain(..) {
                println!("FINDING {}", serde_json::to_string(&f)?);
            }
            eprintln!("cell-end {number}");
        }
        Ok(findings)
    }
}
