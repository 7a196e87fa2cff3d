//! The checker (`fmu-check`, `mrf-tools check`): a behavioural conformance
//! checker for any FMI 2.0 or FMI 3.0 FMU, Co-Simulation and Model Exchange
//! (the probes of an interface the FMU does not offer are not run). fmuCheck
//! and fmpy validate read the XML; this drives
//! the binary through its C API, as an importer would, and compares what it
//! does with what its model description promises.
//!
//! Every probe runs in a child process (`<exe> __check-probe`: `fmu-check` and `mrf-tools` both answer it), so an FMU
//! that crashes is a finding, with the last call the child made, never a
//! crash of the checker. The probes use only calling sequences FMI 2.0
//! allows, except those marked "lenient sequence" (a set then a get at one
//! communication point after initialization): FMI 2.0 offers no conformant
//! way to observe feedthrough there, so such a result is evidence, reported
//! as such, and only where the FMU answers the sequence.

mod call_table3;
mod fmi3;
mod implementation;
pub mod oracle;
mod probes;
mod report;
pub mod statics;

pub use fmi3::{is_fmi3, PROBES3};
pub use report::{
    checker_limit, exit_status, is_checker_limit, CheckerLimit, EXIT_CHECKER_FAILURE, EXIT_CLEAN,
    EXIT_USAGE, EXIT_VIOLATIONS,
};

use crate::fmi2_api::{status, status_kind, Component, FmuState};
use crate::importer::{Fmu, ImportedVariable, Slave, TypedValue};
use anyhow::{bail, Context, Result};
use fmu_export::calls::{Function, Standard};
use fmu_export::State;
use probes::Probe;
#[cfg(test)]
use probes::{lists, perturbed};
use serde::{Deserialize, Serialize};
use std::ffi::c_int;
use std::path::Path;
use std::process::Command;

/// How bad a finding is: what decides the exit status (docs/check.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The FMU does not do what the standard or its description says.
    Violation,
    /// Robustness: the FMU accepts what the standard lets it refuse, or
    /// misbehaves under calls the standard does not allow.
    Warning,
    // --- anyfmu: what is neither the FMU's fault nor a pass ---
    /// A fact worth knowing that breaks no rule: a question the standard
    /// leaves open, a probe that does not apply to the FMU.
    Info,
    /// The checker could not run a probe to its end: the checker's failure
    /// (its message says where), never a verdict on the FMU.
    #[serde(rename = "checker-failure")]
    CheckerFailure,
    // --- anyfmu end ---
}

/// One finding: what rule, which clause of FMI 2.0, what was seen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// How bad it is.
    pub severity: Severity,
    /// The probe that found it (`initialization`, `fmi3-fuzz`, `static`, ...).
    pub probe: String,
    /// The rule broken, a short identifier (`undeclared-dependency`, ...).
    pub rule: String,
    /// The clause of the standard (or of the description) the rule comes from.
    pub clause: String,
    /// What was seen, in words.
    pub message: String,
    /// Seen through a set-then-get at one communication point, a sequence
    /// FMI 2.0 does not allow after initialization: evidence, not proof.
    pub lenient_sequence: bool,
}

impl Finding {
    /// A finding of `probe` with the given severity, rule, clause and message.
    pub fn new(
        probe: &str,
        severity: Severity,
        rule: &str,
        clause: &str,
        message: String,
        lenient_sequence: bool,
    ) -> Self {
        Self {
            severity,
            probe: probe.into(),
            rule: rule.into(),
            clause: clause.into(),
            message,
            lenient_sequence,
        }
    }
}

/// What the probes are given.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct CheckOptions {
    /// Start values set in Initialization Mode, NAME=VALUE.
    pub starts: Vec<(String, String)>,
    /// Call sequences of the fuzz probe (0 skips it).
    pub fuzz_sequences: usize,
    /// Seed of the fuzz probe's random call sequences.
    pub seed: u64,
}

/// Every probe, in the order they run.
pub const PROBES: [&str; 10] = [
    "initialization",
    "initial-dependencies",
    "output-dependencies",
    "directional-derivatives",
    "output-derivatives",
    "fmu-state",
    "instances",
    "call-table",
    "model-exchange",
    "fuzz",
];

/// The report of one FMU (one set of start values).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    /// The FMU's path, as given.
    pub fmu: String,
    /// The start values of this run, NAME=VALUE.
    pub starts: Vec<(String, String)>,
    /// What the probes and the static rules found, the static findings first.
    pub findings: Vec<Finding>,
    /// How many probes ran (FMI 2.0 and FMI 3.0 FMUs have different sets).
    #[serde(default)]
    pub probes: usize,
    /// How many static rules of the model description ran (`statics`).
    #[serde(default)]
    pub static_rules: usize,
}

impl Report {
    /// The findings of severity [`Severity::Violation`].
    pub fn violations(&self) -> usize {
        self.findings
            .iter()
            .filter(|f| f.severity == Severity::Violation)
            .count()
    }

    /// The findings of severity [`Severity::Warning`].
    pub fn warnings(&self) -> usize {
        self.count(Severity::Warning)
    }

    // --- anyfmu: the counts of the other severities ---
    /// The findings of `severity`.
    pub fn count(&self, severity: Severity) -> usize {
        self.findings
            .iter()
            .filter(|f| f.severity == severity)
            .count()
    }

    /// Probes the checker could not run to their end.
    pub fn checker_failures(&self) -> usize {
        self.count(Severity::CheckerFailure)
    }
    // --- anyfmu end ---

    /// One line per finding, then a summary line.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let starts = if self.starts.is_empty() {
            String::new()
        } else {
            let list: Vec<String> = self
                .starts
                .iter()
                .map(|(n, v)| format!("{n}={v}"))
                .collect();
            format!(" with {}", list.join(", "))
        };
        for f in &self.findings {
            let severity = match f.severity {
                Severity::Violation => "VIOLATION",
                Severity::Warning => "WARNING",
                Severity::Info => "INFO",
                Severity::CheckerFailure => "CHECKER FAILURE",
            };
            let lenient = if f.lenient_sequence {
                " (lenient sequence)"
            } else {
                ""
            };
            s += &format!(
                "{severity} [{}/{}] {}: {}{lenient}\n",
                f.probe, f.rule, f.clause, f.message
            );
        }
        // anyfmu: checker failures and notes only where there are some.
        let mut extra = String::new();
        if self.checker_failures() > 0 {
            extra += &format!(", {} checker failures", self.checker_failures());
        }
        if self.count(Severity::Info) > 0 {
            extra += &format!(", {} notes", self.count(Severity::Info));
        }
        s += &format!(
            "{}{starts}: {} violations, {} warnings{extra} ({} probes)\n",
            self.fmu,
            self.violations(),
            self.warnings(),
            self.probes
        );
        s
    }
}

/// Runs every probe on `fmu_path`, each in a child process of `exe` (a
/// program that answers `__check-probe`, as the `fmu-check` binary does, and
/// this program when it hands those arguments to [`crate::cli::run_probe`]),
/// and collects the findings, the static rules' first.
///
/// ```no_run
/// use fmu_check::check::{check, exit_status, CheckOptions};
/// use std::path::Path;
///
/// let options = CheckOptions { fuzz_sequences: 200, seed: 1, ..Default::default() };
/// let report = check(Path::new("fmu-check"), Path::new("X.fmu"), &options)?;
/// print!("{}", report.text());
/// let status = exit_status(&[report], false); // 0, 1 or 3, as docs/check.md says
/// # Ok::<(), anyhow::Error>(())
/// ```
pub fn check(exe: &Path, fmu_path: &Path, options: &CheckOptions) -> Result<Report> {
    // Fail early, in this process, on what is not an FMU at all.
    // (The importers' errors name the file.)
    let fmi3 = is_fmi3(fmu_path)?;
    // Without the binary no probe can run: the report says so, as a finding.
    if let Some(missing) = implementation::missing_binary(fmu_path, implementation::Asked::Probes)?
    {
        let (mut findings, static_rules) = statics::check_file(fmu_path)?;
        findings.push(missing);
        return Ok(Report {
            fmu: fmu_path.display().to_string(),
            starts: options.starts.clone(),
            findings,
            probes: 0,
            static_rules,
        });
    }
    // --- anyfmu: the probes of an interface the FMU does not offer are not
    // run, and one line says so.
    let (probes, without_co_simulation, offered): (&[&str], bool, String) = if fmi3 {
        let fmu = crate::importer3::Fmu3::load(fmu_path)?;
        let cs = crate::importer3::Interface3::CoSimulation;
        let offered: Vec<&str> = fmu
            .description
            .interfaces
            .iter()
            .map(|(i, _)| i.element())
            .collect();
        (&PROBES3, !fmu.offers(cs), offered.join(", "))
    } else {
        let fmu = Fmu::load(fmu_path)?;
        (
            &PROBES,
            !fmu.description.offers_co_simulation(),
            "ModelExchange".into(),
        )
    };
    let drives_co_simulation = |probe: &str| {
        if fmi3 {
            fmi3::interface_of(probe) == Some(crate::importer3::Interface3::CoSimulation)
        } else {
            probe != "model-exchange"
        }
    };
    let mut findings = Vec::new();
    if without_co_simulation {
        findings.push(not_run(fmi3, probes, &offered, &drives_co_simulation));
    }
    // --- anyfmu end ---
    for &probe in probes {
        if probe.ends_with("fuzz") && options.fuzz_sequences == 0 {
            continue;
        }
        if without_co_simulation && drives_co_simulation(probe) {
            continue;
        }
        let mut child = Command::new(exe);
        child
            .arg("__check-probe")
            .arg(probe)
            .arg(fmu_path)
            .arg(serde_json::to_string(options)?);
        if let Some(root) = crate::importer::extraction_root() {
            // What a crashed child leaves is then removed with ours.
            child.env("TMPDIR", root);
        }
        let out = child
            .output()
            .map_err(|e| checker_limit(format!("cannot run {}: {e}", exe.display())))?;
        let stdout = String::from_utf8_lossy(&out.stdout);
        for line in stdout.lines() {
            if let Some(json) = line.strip_prefix("FINDING ") {
                findings.push(serde_json::from_str(json)?);
            }
        }
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            findings.push(failed_probe(probe, fmi3, &out.status, &stderr));
        }
    }
    // The model description's own consistency (no binary loaded), first.
    let (static_findings, static_rules) = statics::check_file(fmu_path)?;
    findings.splice(0..0, static_findings);
    Ok(Report {
        fmu: fmu_path.display().to_string(),
        starts: options.starts.clone(),
        findings,
        probes: probes.len(),
        static_rules,
    })
}

/// What `check --static-only` says of the FMU at `path` beyond its model
/// description: the binary a whole check would load, if the archive lacks it
/// (`archive/no-implementation`, a violation; `no-binary-for-this-platform`,
/// a note). None for a bare modelDescription.xml.
pub fn archive_findings(path: &Path) -> Result<Option<Finding>> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
    {
        return Ok(None);
    }
    implementation::missing_binary(path, implementation::Asked::StaticOnly)
}

/// anyfmu: the one line on the probes not run because they drive
/// Co-Simulation, which the FMU does not offer (FMI 2.0 2.2.1, FMI 3.0
/// 2.4.1: an FMU offers one interface or more).
fn not_run(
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
fn failed_probe(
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
fn crash_signal(status: &std::process::ExitStatus) -> String {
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
fn stderr_tail(stderr: &str) -> String {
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

/// The child side: runs one probe and prints its findings as `FINDING {json}`
/// lines (and `call NAME` lines on stderr before the calls, so that a crash
/// can be told where it happened).
pub fn run_probe(probe: &str, fmu_path: &Path, options: &CheckOptions) -> Result<()> {
    if probe == call_table3::PROBE {
        let fmu = crate::importer3::Fmu3::load(fmu_path)?;
        for f in call_table3::call_table3(&fmu)? {
            println!("FINDING {}", serde_json::to_string(&f)?);
        }
        return Ok(());
    }
    if probe.starts_with("fmi3-") {
        for f in fmi3::run_probe3(probe, fmu_path, options)? {
            println!("FINDING {}", serde_json::to_string(&f)?);
        }
        return Ok(());
    }
    let fmu = Fmu::load(fmu_path)?;
    let probe_context = Probe {
        fmu: &fmu,
        options,
        name: probe,
    };
    let findings = match probe {
        "initialization" => probe_context.initialization()?,
        "initial-dependencies" => probe_context.initial_dependencies()?,
        "output-dependencies" => probe_context.output_dependencies()?,
        "directional-derivatives" => probe_context.directional_derivatives()?,
        "output-derivatives" => probe_context.output_derivatives()?,
        "fmu-state" => probe_context.fmu_state()?,
        "instances" => probe_context.instances()?,
        "call-table" => probe_context.call_table()?,
        "model-exchange" => probe_context.model_exchange()?,
        "fuzz" => probe_context.fuzz()?,
        other => {
            return Err(checker_limit(format!(
                "unknown probe {other:?}; the probes are {}",
                PROBES.join(", ")
            )))
        }
    };
    for f in findings {
        println!("FINDING {}", serde_json::to_string(&f)?);
    }
    trace(AT_EXIT);
    Ok(())
}

/// anyfmu: the last "call" of a child whose probe ended: a crash after it
/// is the binary's, at unloading or at the process's exit (its finalizers).
const AT_EXIT: &str = "(none: the probe had ended; the instances freed, the binary unloading and the process exiting)";

fn trace(call: &str) {
    eprintln!("call {call}");
}

/// The size below which a central difference with step `h` of values of
/// the size of `values` is the rounding of the evaluations (their solvers'
/// tolerance, amplified by 1/h).
fn rounding_noise(values: &[f64], h: f64) -> f64 {
    1e-9 * values.iter().fold(1.0f64, |m, v| m.max(v.abs())) / h
}

/// Relative closeness with an absolute floor.
fn close(a: f64, b: f64, relative: f64, absolute: f64) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs()) + absolute
}

#[cfg(test)]
mod tests;
