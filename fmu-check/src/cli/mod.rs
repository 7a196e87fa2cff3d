//! The command line of the checker: `fmu-check [OPTIONS] <FMUS>...`, the
//! same as `mrf-tools check` (its [`Args`] and [`run`]), and the hidden
//! `__check-probe` of the child processes ([`ProbeArgs`], [`run_probe`]).

pub mod program;
pub mod simulate;
pub mod usage;

use crate::check::{CheckOptions, Report};
use crate::importer::{ImportedDescription, ImportedVariable};
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use usage::{check_assignment, parse_assignment, usage};

/// Check that FMUs (ours or anyone's; FMI 2.0 and FMI 3.0, Co-Simulation
/// and Model Exchange) do what their model descriptions declare, by driving
/// the binaries: dependencies, outputs in Initialization Mode, directional
/// and output derivatives, FMU states, instances, the call tables, Model
/// Exchange, a short fuzz; and the model description's static rules (alone
/// with --static-only). One line per finding (or --json); exit status 1 on a
/// violation (warnings too with --strict), 3 if only the checker failed (a
/// probe could not run), 2 on a usage error (docs/check.md).
#[derive(clap::Args)]
pub struct Args {
    /// The FMUs (or modelDescription.xml files: the static rules alone)
    #[arg(required = true)]
    pub fmus: Vec<PathBuf>,
    /// A start value set in Initialization Mode, NAME=VALUE (repeatable), in
    /// each FMU that has the variable; a name that none has is refused
    #[arg(long = "start", value_parser = parse_assignment)]
    pub starts: Vec<(String, String)>,
    /// Run once per item of this enumeration parameter (e.g. model) in each
    /// FMU that has it, once in the others
    #[arg(long)]
    pub each: Option<String>,
    /// Print the reports as JSON instead of lines
    #[arg(long)]
    pub json: bool,
    /// Exit status 1 on warnings too
    #[arg(long)]
    pub strict: bool,
    /// Random call sequences of the fuzz probe (0 skips it)
    #[arg(long, default_value_t = 200)]
    pub fuzz: usize,
    /// Seed of the fuzz probe's random call sequences
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only the static rules of the model description: no binary is loaded,
    /// so it works on an FMU for any platform, and on a bare
    /// modelDescription.xml (implied when every path given ends in .xml)
    #[arg(long)]
    pub static_only: bool,
    /// The time limit of each probe, in seconds: a probe still running then
    /// is killed, a warning naming its last call
    #[arg(long, value_name = "SECONDS", default_value_t = crate::check::DEFAULT_PROBE_TIMEOUT, value_parser = positive_seconds)]
    pub timeout: f64,
    /// The time limit of all probes of one FMU, in seconds: the probes left
    /// then are not run, a warning says which
    #[arg(long, value_name = "SECONDS", default_value_t = crate::check::DEFAULT_FMU_TIMEOUT, value_parser = positive_seconds)]
    pub fmu_timeout: f64,
}

/// A time limit: a positive number of seconds.
fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("{s:?} must be a positive number of seconds")),
    }
}

/// Checks the FMUs of `args`, prints the reports (lines, or JSON with
/// `--json`) on stdout and returns the error of docs/check.md's exit
/// statuses: a [`usage::UsageError`] (2), violations (1) or a
/// [`crate::check::CheckerLimit`] (3); [`program::exit_status`] maps it.
pub fn run(
    Args {
        fmus,
        starts,
        each,
        json,
        strict,
        fuzz,
        seed,
        static_only,
        timeout,
        fmu_timeout,
    }: Args,
) -> Result<()> {
    if let Some(folder) = fmus.iter().find(|p| p.is_dir()) {
        return Err(usage(folder_given(folder)));
    }
    let is_xml = |p: &PathBuf| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml"));
    if static_only || fmus.iter().all(is_xml) {
        if !starts.is_empty() || each.is_some() {
            return Err(usage(
                "--start and --each set values in a running FMU: the static rules read only the model description",
            ));
        }
        let reports: Vec<_> = fmus
            .iter()
            .map(|p| {
                let mut report = crate::check::statics::report(p)?;
                report.findings.extend(crate::check::archive_findings(p)?);
                Ok(report)
            })
            .collect::<Result<_>>()?;
        print_reports(&reports, json)?;
        return exit_on(&reports, strict);
    }
    if let Some(xml) = fmus.iter().find(|p| is_xml(p)) {
        return Err(usage(format!(
            "{}: a model description alone cannot be driven; give --static-only, or the FMU",
            xml.display()
        )));
    }
    let exe = std::env::current_exe()?;
    let declared: Vec<ImportedDescription> =
        fmus.iter().map(|p| declared(p)).collect::<Result<_>>()?;
    let runs = plan_runs(&declared, &starts, each.as_deref())?;
    let mut reports = Vec::new();
    let mut unreadable = Vec::new();
    for (path, run_starts) in fmus
        .iter()
        .zip(runs)
        .flat_map(|(p, r)| r.into_iter().map(move |s| (p, s)))
    {
        // The heading of the run on stderr, before its probes.
        eprintln!(
            "checking {}{}",
            path.display(),
            run_starts
                .iter()
                .map(|(n, v)| format!(" {n}={v}"))
                .collect::<String>()
        );
        let options = CheckOptions {
            starts: run_starts,
            fuzz_sequences: fuzz,
            seed,
            probe_timeout: Some(timeout),
            fmu_timeout: Some(fmu_timeout),
            skip_cells: 0,
        };
        // An FMU that cannot be read at all (a binary that does not load)
        // is said at once; the others still get their reports.
        let report = match crate::check::check(&exe, path, &options) {
            Ok(report) => report,
            Err(e) => {
                eprintln!("error: {e:#}");
                unreadable.push(path.display().to_string());
                continue;
            }
        };
        if !json {
            print!("{}", report.text());
        }
        reports.push(report);
    }
    if json {
        print_reports(&reports, json)?;
    }
    if !unreadable.is_empty() {
        bail!("cannot be read: {}", unreadable.join(", "));
    }
    exit_on(&reports, strict)
}

/// What to say when a folder is given where an FMU is expected: what is
/// expected, and the FMUs that folder holds (it and two levels of
/// subfolders, as `target` holds `target/fmu/X.fmu` and
/// `target/fmu-examples/2.0/X.fmu`), or that it is an unpacked FMU.
fn folder_given(folder: &Path) -> String {
    const SHOWN: usize = 4;
    let expected = "check takes .fmu files (or modelDescription.xml files)";
    if folder.join("modelDescription.xml").is_file() {
        return format!(
            "{} is a folder, an unpacked FMU: {expected}; give the .fmu, or {} with --static-only",
            folder.display(),
            folder.join("modelDescription.xml").display()
        );
    }
    let mut fmus = Vec::new();
    let mut folders = vec![(folder.to_owned(), 0)];
    while let Some((dir, depth)) = folders.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for path in entries.flatten().map(|e| e.path()) {
            if path.is_dir() {
                if depth < 2 {
                    folders.push((path, depth + 1));
                }
            } else if path.extension().is_some_and(|e| e == "fmu") {
                fmus.push(path);
            }
        }
    }
    fmus.sort();
    let shown: Vec<String> = fmus
        .iter()
        .take(SHOWN)
        .map(|p| p.display().to_string())
        .collect();
    let holds = match fmus.len() {
        0 => "it holds none, nor do its subfolders".to_owned(),
        n if n <= SHOWN => format!("it holds {}", shown.join(", ")),
        n => format!("it holds {} and {} more", shown.join(", "), n - SHOWN),
    };
    format!("{} is a folder: {expected}; {holds}", folder.display())
}

/// The reports as text (a line per finding, then a summary) or as the JSON
/// of docs/check-report.schema.json.
fn print_reports(reports: &[Report], json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(reports)?);
    } else {
        reports.iter().for_each(|r| print!("{}", r.text()));
    }
    Ok(())
}

/// The exit status of docs/check.md: an error (exit status 1) on a
/// violation, or a warning with --strict; a checker failure (3) on a probe
/// that could not run; 0 otherwise.
fn exit_on(reports: &[Report], strict: bool) -> Result<()> {
    let violations: usize = reports.iter().map(|r| r.violations()).sum();
    let warnings: usize = reports.iter().map(|r| r.warnings()).sum();
    let failures: usize = reports.iter().map(|r| r.checker_failures()).sum();
    match crate::check::exit_status(reports, strict) {
        crate::check::EXIT_VIOLATIONS => {
            bail!("{violations} violations and {warnings} warnings")
        }
        crate::check::EXIT_CHECKER_FAILURE => Err(crate::check::checker_limit(format!(
            "no violation, but {failures} probes could not run"
        ))),
        _ => Ok(()),
    }
}

/// An FMU's variables as the FMI 2.0 importer describes them (FMI 3.0's
/// types mapped onto its Real, Integer, Boolean, Enumeration), to check
/// `--start` and `--each` against before any probe runs.
fn declared(path: &Path) -> Result<ImportedDescription> {
    let xml = crate::importer::read_model_description(path)?;
    let named = |e: anyhow::Error| e.context(path.display().to_string());
    if !crate::check::is_fmi3(path)? {
        return ImportedDescription::parse(&xml).map_err(named);
    }
    let d = crate::importer3::Description3::parse(&xml).map_err(named)?;
    let variables = d.variables.iter().map(|v| {
        let items = v.declared_type.as_ref().and_then(|t| d.enumerations.get(t));
        ImportedVariable {
            name: v.name.clone(),
            value_reference: v.value_reference,
            causality: v.causality.clone(),
            variability: v.variability.clone(),
            type_name: match v.type_name.as_str() {
                "Float32" | "Float64" => "Real".into(),
                t if t.starts_with("Int") || t.starts_with("UInt") => "Integer".into(),
                t => t.into(),
            },
            start: v.start.clone(),
            items: items.map_or_else(Vec::new, |items| {
                items.iter().map(|(n, x)| (n.clone(), *x as i32)).collect()
            }),
            description: None,
            unit: None,
            min: v.min.map(|x| x.to_string()),
            max: v.max.map(|x| x.to_string()),
            initial: None,
            derivative: None,
        }
    });
    Ok(ImportedDescription {
        fmi_version: d.fmi_version.clone(),
        model_identifier: d.model_identifier.clone(),
        variables: variables.collect(),
        ..Default::default()
    })
}

/// The start values of one run, NAME=VALUE.
type Starts = Vec<(String, String)>;

/// The start values of each run of each FMU: a `--start` goes to the FMUs
/// that have its variable, `--each NAME` makes one run per item in those
/// that have NAME. A name no FMU has, a value a variable cannot take, and an
/// `--each` that is no enumeration are refused.
fn plan_runs(
    declared: &[ImportedDescription],
    starts: &[(String, String)],
    each: Option<&str>,
) -> Result<Vec<Vec<Starts>>> {
    let has = |d: &ImportedDescription, name: &str| d.variables.iter().any(|v| v.name == name);
    for (name, value) in starts {
        if !declared.iter().any(|d| has(d, name)) {
            return Err(no_fmu_has(
                "--start",
                &format!("{name}={value}"),
                name,
                declared,
            ));
        }
        for d in declared.iter().filter(|d| has(d, name)) {
            check_assignment(("--start", d), name, value)?;
        }
    }
    if let Some(name) = each {
        if !declared.iter().any(|d| has(d, name)) {
            return Err(no_fmu_has("--each", name, name, declared));
        }
        for d in declared.iter().filter(|d| has(d, name)) {
            let v = d.variable(name)?;
            if v.items.is_empty()
                || !matches!(v.causality.as_str(), "parameter" | "structuralParameter")
            {
                let enumerations: Vec<&str> = declared
                    .iter()
                    .flat_map(|d| &d.variables)
                    .filter(|v| !v.items.is_empty() && v.causality != "output")
                    .map(|v| v.name.as_str())
                    .collect();
                return Err(usage(format!(
                    "--each {name}: {name} of {} is a {} {}, not an enumeration parameter; --each runs once per \
                     item of one ({})",
                    d.model_identifier,
                    v.type_name,
                    v.causality,
                    if enumerations.is_empty() { "the FMUs given have none".to_owned() } else { format!("here: {}", enumerations.join(", ")) }
                )));
            }
        }
    }
    Ok(declared
        .iter()
        .map(|d| {
            let own: Vec<(String, String)> = starts
                .iter()
                .filter(|(n, _)| has(d, n) && Some(n.as_str()) != each)
                .cloned()
                .collect();
            match each.and_then(|name| d.variable(name).ok()) {
                Some(v) => v
                    .items
                    .iter()
                    .map(|(item, _)| {
                        let mut s = vec![(v.name.clone(), item.clone())];
                        s.extend(own.iter().cloned());
                        s
                    })
                    .collect(),
                None => vec![own],
            }
        })
        .collect())
}

/// "{option} {given}: no FMU given has a variable NAME; did you mean ...?"
fn no_fmu_has(
    option: &str,
    given: &str,
    name: &str,
    declared: &[ImportedDescription],
) -> anyhow::Error {
    let close: Vec<String> = declared
        .iter()
        .flat_map(|d| {
            d.closest_names(name).into_iter().map(move |n| {
                if declared.len() > 1 {
                    format!("`{n}` of {}", d.model_identifier)
                } else {
                    format!("`{n}`")
                }
            })
        })
        .collect();
    let owners: Vec<&str> = declared
        .iter()
        .map(|d| d.model_identifier.as_str())
        .collect();
    let hint = if close.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", close.join(" or "))
    };
    let who = match owners.as_slice() {
        [one] => format!("{one} has no"),
        [a, b] => format!("neither {a} nor {b} has a"),
        many => format!("none of {} has a", many.join(", ")),
    };
    usage(format!("{option} {given}: {who} variable {name:?}{hint}"))
}

/// One probe of the checker, in a child process (internal: what
/// [`crate::check::check`] runs as `<exe> __check-probe PROBE FMU OPTIONS`).
#[derive(clap::Args)]
pub struct ProbeArgs {
    /// The probe's name (one of [`crate::check::PROBES`] or [`crate::check::PROBES3`])
    pub probe: String,
    /// The FMU it drives
    pub fmu: PathBuf,
    /// The [`CheckOptions`] as JSON
    pub options: String,
}

/// Runs the probe of `args` in this process: its findings go to stdout, one
/// `FINDING <json>` line each, for the parent to collect.
pub fn run_probe(
    ProbeArgs {
        probe,
        fmu,
        options,
    }: ProbeArgs,
) -> Result<()> {
    let options: CheckOptions = serde_json::from_str(&options)?;
    crate::check::run_probe(&probe, &fmu, &options)?;
    Ok(())
}
