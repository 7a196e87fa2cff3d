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
mod runner;
pub mod statics;
mod verdicts;

pub use fmi3::{is_fmi3, PROBES3};
pub use report::{
    checker_limit, exit_status, is_checker_limit, CheckerLimit, EXIT_CHECKER_FAILURE, EXIT_CLEAN,
    EXIT_USAGE, EXIT_VIOLATIONS,
};
pub use runner::end_running_probe;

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
use verdicts::*;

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
    /// The time limit of one probe's child process, in seconds (None:
    /// [`DEFAULT_PROBE_TIMEOUT`]).
    #[serde(default)]
    pub probe_timeout: Option<f64>,
    /// The time limit of all probes of one FMU, in seconds (None:
    /// [`DEFAULT_FMU_TIMEOUT`]).
    #[serde(default)]
    pub fmu_timeout: Option<f64>,
    /// Internal: the call-table cells a resumed child skips (those its
    /// crashed or hung predecessor got through).
    #[serde(default)]
    pub skip_cells: usize,
}

/// The default time limit of one probe (`--timeout`): a probe of a sound
/// FMU takes seconds; a minute is what a user waits before calling it a hang.
pub const DEFAULT_PROBE_TIMEOUT: f64 = 60.0;

/// The default time limit of one FMU's probes (`--fmu-timeout`).
pub const DEFAULT_FMU_TIMEOUT: f64 = 600.0;

impl CheckOptions {
    fn probe_limit(&self) -> std::time::Duration {
        seconds_limit(self.probe_timeout.unwrap_or(DEFAULT_PROBE_TIMEOUT))
    }

    fn fmu_limit(&self) -> std::time::Duration {
        seconds_limit(self.fmu_timeout.unwrap_or(DEFAULT_FMU_TIMEOUT))
    }
}

fn seconds_limit(s: f64) -> std::time::Duration {
    std::time::Duration::try_from_secs_f64(s).unwrap_or(std::time::Duration::MAX)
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
    let missing: Vec<&str>;
    // --- anyfmu: the probes of an interface the FMU does not offer are not
    // run, and one line says so.
    let (probes, without_co_simulation, offered): (&[&str], bool, String) = if fmi3 {
        let fmu = crate::importer3::Fmu3::load_allowing_missing(fmu_path)?;
        missing = fmu.missing_functions().to_vec();
        let cs = crate::importer3::Interface3::CoSimulation;
        let offered: Vec<&str> = fmu
            .description
            .interfaces
            .iter()
            .map(|(i, _)| i.element())
            .collect();
        (&PROBES3, !fmu.offers(cs), offered.join(", "))
    } else {
        let fmu = Fmu::load_allowing_missing(fmu_path)?;
        missing = required_of_offered(&fmu, fmu.missing_functions());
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
    if !missing.is_empty() {
        findings.push(missing_functions(fmi3, &missing));
    }
    let started = std::time::Instant::now();
    let runnable: Vec<&str> = probes
        .iter()
        .copied()
        .filter(|p| !(p.ends_with("fuzz") && options.fuzz_sequences == 0))
        .filter(|p| !(without_co_simulation && drives_co_simulation(p)))
        .collect();
    for (n, &probe) in runnable.iter().enumerate() {
        let left = options.fmu_limit().saturating_sub(started.elapsed());
        if left.is_zero() {
            findings.push(fmu_out_of_time(options, &runnable[n..]));
            break;
        }
        runner::progress(&format!(
            "  probe {}/{} {probe} ({} elapsed)",
            n + 1,
            runnable.len(),
            runner::seconds(std::time::Duration::from_secs(started.elapsed().as_secs()))
        ));
        findings.extend(run_one_probe(exe, fmu_path, probe, fmi3, options, started)?);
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

/// Runs `probe` in a child process (again after a crash or hang in a
/// call-table cell, from the next cell), within its time limit and what is
/// left of the FMU's: its findings and those of how it ended.
fn run_one_probe(
    exe: &Path,
    fmu_path: &Path,
    probe: &str,
    fmi3: bool,
    options: &CheckOptions,
    fmu_started: std::time::Instant,
) -> Result<Vec<Finding>> {
    let mut findings = Vec::new();
    let mut options = options.clone();
    loop {
        let left = options.fmu_limit().saturating_sub(fmu_started.elapsed());
        let limit = options.probe_limit().min(left);
        let command =
            runner::probe_command(exe, probe, fmu_path, &serde_json::to_string(&options)?);
        let run = runner::run_limited(command, limit)
            .map_err(|e| checker_limit(format!("cannot run {}: {e}", exe.display())))?;
        for line in run.stdout.lines() {
            if let Some(json) = line.strip_prefix("FINDING ") {
                // The FMU writes on the same stdout: a line it broke loses
                // one finding, said as the checker's, not the whole report.
                findings.push(serde_json::from_str(json).unwrap_or_else(|e| {
                    Finding::new(
                        probe,
                        Severity::CheckerFailure,
                        "probe-failed",
                        "the checker's own",
                        format!("a finding of the probe could not be read ({e}): {line}"),
                        false,
                    )
                }));
            }
        }
        let cell = runner::open_cell(&run.stderr);
        match run.end {
            runner::End::Exited(status) if status.success() => {
                // The call table of an FMU instantiable once per process:
                // one cell per child.
                match run.stdout.lines().find_map(|l| l.strip_prefix("RESUME ")) {
                    Some(next) => {
                        options.skip_cells = next.parse()?;
                        continue;
                    }
                    None => return Ok(findings),
                }
            }
            runner::End::Exited(status)
                if status.code() == Some(crate::fmi2_api::EXIT_MISSING_FUNCTION) =>
            {
                findings.push(skipped_for_missing(probe, fmi3, &run.stderr));
            }
            runner::End::Exited(status) => {
                let mut f = failed_probe(probe, fmi3, &status, &run.stderr);
                if let Some(c) = cell.as_ref().filter(|c| !c.allowed && f.rule == "crash") {
                    f = made_by_the_checker(f, &c.call);
                }
                findings.push(f);
            }
            runner::End::TimedOut(limit) => {
                findings.push(timed_out(probe, fmi3, limit, &run.stderr, cell.as_ref()));
            }
        }
        // A call-table cell ended the child: the rest of the table in a
        // fresh one. Any other probe ends here.
        match cell {
            Some(c) => options.skip_cells = c.number + 1,
            None => return Ok(findings),
        }
        if fmu_started.elapsed() >= options.fmu_limit() {
            findings.push(fmu_out_of_time(&options, &[probe]));
            return Ok(findings);
        }
    }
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

/// The child side: runs one probe and prints its findings as `FINDING {json}`
/// lines (and `call NAME` lines on stderr before the calls, so that a crash
/// can be told where it happened).
pub fn run_probe(probe: &str, fmu_path: &Path, options: &CheckOptions) -> Result<()> {
    if probe == call_table3::PROBE {
        let fmu = crate::importer3::Fmu3::load_allowing_missing(fmu_path)?;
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
    let fmu = Fmu::load_allowing_missing(fmu_path)?;
    let probe_context = Probe {
        fmu: &fmu,
        options,
        name: probe,
    };
    let findings = match run_probe2(&probe_context, probe) {
        Ok(findings) => findings,
        // The capability, honoured: the probe stops at the second instance.
        Err(e) if crate::importer::is_once_per_process(&e) => {
            println!(
                "FINDING {}",
                serde_json::to_string(&once_per_process(probe))?
            );
            return Ok(());
        }
        // The FMU refused a call of the probe's (allowed) sequence: its
        // answer, a finding on the FMU, not the checker's failure.
        Err(e) if crate::importer::refusal(&e).is_some() => {
            let refusal = crate::importer::refusal(&e).expect("just found");
            println!(
                "FINDING {}",
                serde_json::to_string(&refused(probe, refusal))?
            );
            return Ok(());
        }
        Err(e) => return Err(e),
    };
    for f in findings {
        println!("FINDING {}", serde_json::to_string(&f)?);
    }
    trace(AT_EXIT);
    Ok(())
}

/// The FMI 2.0 probe `probe`, its findings.
fn run_probe2(probe_context: &Probe<'_>, probe: &str) -> Result<Vec<Finding>> {
    Ok(match probe {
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
    })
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
