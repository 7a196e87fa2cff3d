//! The findings the checker makes of a probe's run: a crash, a hang, a
//! refusal, a missing function, a probe not run.

use super::*;

/// A crash in or after a call the table does not allow: the checker made
/// the call on purpose, and the environment must not (FMI 2.0 2.1): the
/// FMU's robustness, a warning, not a violation.
pub(super) fn made_by_the_checker(mut f: Finding, call: &str) -> Finding {
    f.severity = Severity::Warning;
    f.rule = "crash-after-forbidden-call".into();
    f.clause = format!(
        "{} (robustness: the call is not allowed there, the environment must not make it)",
        if f.clause.starts_with("FMI 3.0") {
            "FMI 3.0 2.2.3"
        } else {
            "FMI 2.0 2.1"
        }
    );
    f.message = format!(
        "after {call}, which the table does not allow: {}; the probe went on with the next cell in a fresh process",
        f.message
    );
    f
}

/// A probe (or a call-table cell) still running at its time limit: killed,
/// a warning naming the last call it made. A hang in a call the table does
/// not allow is the checker's doing; in an allowed one it is the FMU's, but
/// the checker cannot tell a slow FMU from a hung one, hence no violation.
pub(super) fn timed_out(
    probe: &str,
    fmi3: bool,
    limit: std::time::Duration,
    stderr: &str,
    cell: Option<&runner::OpenCell>,
) -> Finding {
    let last = runner::last_call(stderr).map_or_else(
        || "before its first call".into(),
        |c| format!("its last call {c}"),
    );
    let (rule, why) = match cell {
        Some(c) if !c.allowed => (
            "hang-after-forbidden-call",
            format!("; in the cell {}, a call the table does not allow (robustness); the probe went on with the next cell in a fresh process", c.call),
        ),
        Some(c) => ("timeout", format!("; in the cell {}; the probe went on with the next cell in a fresh process", c.call)),
        None => ("timeout", String::new()),
    };
    Finding::new(
        probe,
        Severity::Warning,
        rule,
        if fmi3 {
            "FMI 3.0 2.2.3: functions return a status (a call that does not return gives none)"
        } else {
            "FMI 2.0 2.1: functions return a status (a call that does not return gives none)"
        },
        format!(
            "probe {probe} did not end within its limit of {} and was killed, {last}{why}",
            runner::seconds(limit)
        ),
        false,
    )
}

/// The FMU's time ran out before these probes: not run.
pub(super) fn fmu_out_of_time(options: &CheckOptions, not_run: &[&str]) -> Finding {
    Finding::new(
        "check",
        Severity::Warning,
        "fmu-timeout",
        "the checker's time limit per FMU (--fmu-timeout)",
        format!(
            "the FMU's probes used up its limit of {}: not run, or not to their end: {}",
            runner::seconds(options.fmu_limit()),
            not_run.join(", ")
        ),
        false,
    )
}

/// Those of `missing` that an interface `fmu` offers calls: FMI 2.0 2.1
/// and 2.3 ask a binary for the common functions and those of each
/// interface it offers, so a Model Exchange FMU without fmi2DoStep lacks
/// nothing (Dymola's Model Exchange FMUs export no Co-Simulation function).
pub(super) fn required_of_offered(fmu: &Fmu, missing: &[&'static str]) -> Vec<&'static str> {
    let mut offered = Vec::new();
    if fmu.description.offers_co_simulation() {
        offered.push(oracle::Interface::CoSimulation {
            event_mode_used: false,
        });
    }
    if fmu.description.model_exchange.is_some() {
        offered.push(oracle::Interface::ModelExchange);
    }
    let required: std::collections::BTreeSet<&str> = offered
        .into_iter()
        .flat_map(oracle::fmi2::functions)
        .collect();
    missing
        .iter()
        .copied()
        .filter(|f| required.contains(f))
        .collect()
}

/// The functions of the API the binary does not export.
pub(super) fn missing_functions(fmi3: bool, missing: &[&str]) -> Finding {
    Finding::new(
        "binary",
        Severity::Violation,
        "missing-functions",
        if fmi3 {
            "FMI 3.0 2.2: the binary exports every function of the API, also one a capability flag says is not supported"
        } else {
            "FMI 2.0 2.1 and 2.3: the binary exports the common functions and those of each interface it offers, also one a capability flag says is not supported"
        },
        format!(
            "the binary does not export {}; the probes that call one of them stop there (said as skipped)",
            missing.join(", ")
        ),
        false,
    )
}

/// A probe's child that called a function the binary lacks.
pub(super) fn skipped_for_missing(probe: &str, fmi3: bool, stderr: &str) -> Finding {
    let name = runner::missing_called(stderr).unwrap_or("a function");
    Finding::new(
        probe,
        Severity::Info,
        "skipped-missing-function",
        if fmi3 {
            "FMI 3.0 2.2: every function of the API is in the binary"
        } else {
            "FMI 2.0 2.1: every function of the API is in the binary"
        },
        format!(
            "probe {probe} needs {name}, which the binary does not export (binary/missing-functions): \
             not run from there on; what it found before is kept"
        ),
        false,
    )
}

/// anyfmu: the one line on the probes not run because they drive
/// Co-Simulation, which the FMU does not offer (FMI 2.0 2.2.1, FMI 3.0
/// 2.4.1: an FMU offers one interface or more).
pub(super) fn not_run(
    fmi3: bool,
    probes: &[&str],
    offered: &str,
    drives_co_simulation: &dyn Fn(&str) -> bool,
) -> Finding {
    let skipped: Vec<&str> = probes
        .iter()
        .copied()
        .filter(|p| drives_co_simulation(p))
        .collect();
    Finding::new(
        "interfaces",
        Severity::Info,
        "not-probed",
        if fmi3 {
            "FMI 3.0 2.4.1: an FMU offers one or more of the interface types"
        } else {
            "FMI 2.0 2.2.1: an FMU offers Model Exchange, Co-Simulation or both"
        },
        format!(
            "the FMU offers no CoSimulation (only {offered}), so the probes that drive it did not \
             run: {}",
            skipped.join(", ")
        ),
        false,
    )
}

/// The finding of a probe whose child process failed or crashed: where (the
/// last `call` it traced) and why (its error line, or its last words).
pub(super) fn failed_probe(
    probe: &str,
    fmi3: bool,
    status: &std::process::ExitStatus,
    stderr: &str,
) -> Finding {
    let last_call = stderr.lines().rev().find_map(|l| l.strip_prefix("call "));
    let crashed = status.code().is_none();
    let message = if crashed {
        format!(
            "the FMU crashed the process ({}) {}; its last words: {}",
            crash_signal(status),
            last_call.map_or_else(|| "before the first call".into(), |c| format!("in {c}")),
            stderr_tail(stderr)
        )
    } else {
        let error = stderr
            .lines()
            .rev()
            .find(|l| l.starts_with("error"))
            .unwrap_or("");
        format!(
            "the checker could not run this probe ({status}), no verdict on the FMU: {error}; {}",
            last_call.map_or_else(
                || "before the first call".into(),
                |c| format!("last call {c}")
            )
        )
    };
    Finding {
        // The fuzz probe breaks the calling rules on purpose; a probe that
        // stopped on an error is the checker's failure (anyfmu).
        severity: if probe.ends_with("fuzz") {
            Severity::Warning
        } else if crashed {
            Severity::Violation
        } else {
            Severity::CheckerFailure
        },
        probe: probe.into(),
        rule: if crashed { "crash" } else { "probe-failed" }.into(),
        clause: if fmi3 {
            "FMI 3.0 2.2.3: functions return a status"
        } else {
            "FMI 2.0 2.1: functions return a status"
        }
        .into(),
        message,
        lenient_sequence: false,
    }
}

/// "signal 6, SIGABRT" (the status of a child that a signal ended).
pub(super) fn crash_signal(status: &std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    let Some(signal) = status.signal() else {
        return status.to_string();
    };
    let name = match signal {
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        _ => return format!("signal {signal}"),
    };
    format!("signal {signal}, {name}")
}

/// The last lines a crashed child wrote on stderr, besides the probes'
/// `call` trace (a panic message, glibc's complaint), at most 3 of them.
pub(super) fn stderr_tail(stderr: &str) -> String {
    let lines: Vec<&str> = stderr
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("call ") && !l.starts_with("note: run with"))
        .collect();
    let tail = &lines[lines.len().saturating_sub(3)..];
    if tail.is_empty() {
        "(nothing on stderr)".into()
    } else {
        tail.join(" | ")
    }
}

/// A probe stopped by the FMU's refusal of a call its sequence makes, one
/// the standard allows there. A refusal with the FMU's reason may be right
/// (an input outside the model's domain): robustness at most, a warning; one
/// without a message breaks 2.1.5's "should" too, said in the message.
pub(super) fn refused(probe: &str, refusal: &crate::importer::Refusal) -> Finding {
    Finding::new(
        probe,
        Severity::Warning,
        "refused-allowed-call",
        "FMI 2.0 2.1.3: fmi2Error/fmi2Discard, the FMU's answer (2.1.5: the logger says why)",
        format!(
            "the FMU answered {} with {} ({}), in a sequence the standard allows; the probe \
             stopped there",
            refusal.function,
            refusal.status,
            refusal.message.as_deref().map_or_else(
                || "without a message".to_owned(),
                |m| format!("its message: {m}")
            )
        ),
        false,
    )
}

/// A probe stopped at the second instance it needed, which an FMU with
/// canBeInstantiatedOnlyOncePerProcess cannot give in one process.
pub(super) fn once_per_process(probe: &str) -> Finding {
    Finding::new(
        probe,
        Severity::Info,
        "once-per-process",
        "FMI 2.0 4.3.1: canBeInstantiatedOnlyOncePerProcess",
        format!(
            "probe {probe} needs a second instance in one process, which the FMU says it cannot \
             have: it stopped there (its findings up to there are not reported)"
        ),
        false,
    )
}
