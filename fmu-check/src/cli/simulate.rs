//! `fmu-check simulate FMU --reference REF.csv [--input IN.csv]`: the
//! cross-check mode. The FMU runs on the input file and each column of the
//! reference file is judged by the FMI cross-check's tolerance band
//! (docs/check.md, "Cross-check mode"). Exit status 0: every output within
//! its band; 1: one outside (or the run failed); 2: a wrong command line;
//! 3: the checker's own failure.

use crate::check::checker_limit;
use crate::cli::usage::{check_assignment, parse_assignment, usage};
use crate::importer::{Fmu, ImportedDescription, ImportedVariable};
use crate::simulate::band::DEFAULT_TOLERANCE;
use crate::simulate::run::{EarlyEnd, Experiment, Interface};
use crate::simulate::signals::Signals;
use crate::simulate::{cross_check, plot, CrossCheck};
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};

/// The command line of `fmu-check simulate` (the module's documentation
/// says what it does).
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The FMU
    pub fmu: PathBuf,
    /// The reference: a column per variable judged (an output, or any
    /// variable of the FMU); its span is the run's unless --stop-time
    #[arg(long)]
    pub reference: PathBuf,
    /// The inputs: a column per input variable, read linearly between rows
    /// for a continuous Real, held otherwise (none: their start values)
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// The interface driven: cs (the FMU's own solver) or me (the
    /// checker's RK4 with event handling); default cs if the FMU offers it
    #[arg(long, value_enum)]
    pub interface: Option<Interface>,
    /// The communication step in seconds, also the RK4 step under me (default:
    /// the DefaultExperiment's stepSize, else 1/500 of the span)
    #[arg(long)]
    pub step: Option<f64>,
    /// The stop time in seconds (default: the reference's last time)
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// The band's half-width relative to the reference's range (fmpy's
    /// validate_signal default)
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Write a PNG of the reference, band and result of each output that
    /// left its band (of every output if none did)
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the result (the reference's columns) as CSV
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// A start value set in Initialization Mode, NAME=VALUE (repeatable)
    #[arg(long = "start", value_parser = parse_assignment)]
    pub starts: Vec<(String, String)>,
}

/// Runs the cross-check of `args`, prints a line per output and a summary,
/// writes `--output` and `--plot`, and returns the error of the exit status
/// ([`crate::cli::program::exit_status`] maps it): a usage error (2) for
/// the command line, a checker limit (3) for an FMI 3.0 FMU or a file it
/// cannot write, any other error (1) for an output outside its band, a run
/// that failed, or an FMU that cannot be read or instantiated.
pub fn run(args: SimulateArgs) -> Result<()> {
    let (fmu, plan) = plan(&args)?;
    let checked = cross_check(
        &fmu,
        (&plan.inputs, plan.input_variables),
        (&plan.reference, plan.reference_variables),
        &plan.experiment,
        args.tolerance,
        &args.starts,
    )?;
    for judged in &checked.judged {
        println!("{}", judged.line());
    }
    match &checked.run.early_end {
        Some(EarlyEnd::Terminated { time }) => println!(
            "NOTE the FMU ended the simulation at t = {time} (terminateSimulation): the outputs are judged up to there"
        ),
        Some(EarlyEnd::Failed { time, message }) => {
            println!("FAIL the run stopped at t = {time}: {message}")
        }
        None => {}
    }
    let outside = checked
        .judged
        .iter()
        .filter(|j| !j.verdict.passed())
        .count();
    let e = &plan.experiment;
    println!(
        "{} of {} outputs within the band (tolerance {}, interface {}, step {}, t = {} .. {})",
        checked.judged.len() - outside,
        checked.judged.len(),
        args.tolerance,
        clap::ValueEnum::to_possible_value(&e.interface)
            .map_or_else(String::new, |v| v.get_name().to_owned()),
        e.step,
        e.start,
        e.stop
    );
    write_files(&args, &checked).map_err(as_checker_failure)?;
    if !checked.passed() {
        bail!(
            "{outside} of {} outputs outside the band{}",
            checked.judged.len(),
            if outside == 0 {
                " (the run failed)"
            } else {
                ""
            }
        );
    }
    Ok(())
}

/// What a run needs, read and checked before it starts.
struct Plan {
    inputs: Signals,
    input_variables: Vec<ImportedVariable>,
    reference: Signals,
    reference_variables: Vec<ImportedVariable>,
    experiment: Experiment,
}

/// A file the checker could not write is its own failure (exit status 3),
/// never a verdict on the FMU.
fn as_checker_failure(e: anyhow::Error) -> anyhow::Error {
    checker_limit(format!("{e:#}"))
}

/// A file of signals, or a usage error that names it.
fn read_signals(option: &str, path: &Path) -> Result<Signals> {
    Signals::read(path).map_err(|e| usage(format!("{option} {e:#}")))
}

fn plan(args: &SimulateArgs) -> Result<(Fmu, Plan)> {
    if !args.fmu.is_file() {
        return Err(usage(format!("{}: no such FMU", args.fmu.display())));
    }
    if args.tolerance.is_nan() || args.tolerance < 0.0 {
        return Err(usage(format!(
            "--tolerance {}: must be a number >= 0",
            args.tolerance
        )));
    }
    if crate::check::is_fmi3(&args.fmu)? {
        return Err(checker_limit(
            "simulate runs FMI 2.0 FMUs only for now; this is an FMI 3.0 FMU",
        ));
    }
    let reference = read_signals("--reference", &args.reference)?;
    let inputs = match &args.input {
        Some(path) => read_signals("--input", path)?,
        None => Signals {
            names: Vec::new(),
            time: vec![0.0],
            columns: Vec::new(),
        },
    };
    let fmu = Fmu::load(&args.fmu)?;
    let d = &fmu.description;
    for (name, value) in &args.starts {
        check_assignment(("--start", d), name, value)?;
    }
    let input_variables = variables_of("--input", d, &inputs.names, |v| {
        (v.causality == "input").then_some(()).ok_or("not an input")
    })?;
    let reference_variables = variables_of("--reference", d, &reference.names, |v| {
        match v.type_name.as_str() {
            "Real" | "Integer" | "Boolean" | "Enumeration" => Ok(()),
            _ => Err("a String, which has no band"),
        }
    })?;
    let experiment = experiment(args, d, &reference)?;
    Ok((
        fmu,
        Plan {
            inputs,
            input_variables,
            reference,
            reference_variables,
            experiment,
        },
    ))
}

/// The variables of a file's columns; a name the FMU does not have, or a
/// variable `fits` refuses, is a usage error.
fn variables_of(
    option: &str,
    d: &ImportedDescription,
    names: &[String],
    fits: impl Fn(&ImportedVariable) -> Result<(), &'static str>,
) -> Result<Vec<ImportedVariable>> {
    names
        .iter()
        .map(|name| {
            let Ok(v) = d.variable(name) else {
                let close = d.closest_names(name);
                let hint = if close.is_empty() {
                    String::new()
                } else {
                    let close: Vec<String> = close.iter().map(|n| format!("`{n}`")).collect();
                    format!("; did you mean {}?", close.join(" or "))
                };
                return Err(usage(format!(
                    "{option}: {} has no variable {name:?}{hint}",
                    d.model_identifier
                )));
            };
            fits(v).map_err(|why| usage(format!("{option}: {name} is {why}")))?;
            Ok(v.clone())
        })
        .collect()
}

/// The interface, span and step of the run.
fn experiment(
    args: &SimulateArgs,
    d: &ImportedDescription,
    reference: &Signals,
) -> Result<Experiment> {
    let interface = match args.interface {
        Some(Interface::Cs) if !d.offers_co_simulation() => {
            return Err(usage(format!(
                "--interface cs: {} offers no Co-Simulation; give --interface me",
                d.model_identifier
            )))
        }
        Some(Interface::Me) if d.model_exchange.is_none() => {
            return Err(usage(format!(
                "--interface me: {} offers no Model Exchange",
                d.model_identifier
            )))
        }
        Some(i) => i,
        None if d.offers_co_simulation() => Interface::Cs,
        None => Interface::Me,
    };
    let start = reference.time[0];
    let stop = args
        .stop_time
        .unwrap_or(reference.time[reference.time.len() - 1]);
    if stop.is_nan() || stop <= start {
        return Err(usage(format!(
            "the stop time {stop} is not after the reference's first time {start}{}",
            if args.stop_time.is_none() {
                " (the reference spans no time: give --stop-time)"
            } else {
                ""
            }
        )));
    }
    let step = args
        .step
        .or(d.default_step_size)
        .unwrap_or((stop - start) / 500.0);
    if !(step > 0.0 && step.is_finite()) {
        return Err(usage(format!("--step {step}: must be a positive number")));
    }
    Ok(Experiment {
        start,
        stop,
        step: step.min(stop - start),
        interface,
    })
}

/// `--output` and `--plot`.
fn write_files(args: &SimulateArgs, checked: &CrossCheck) -> Result<()> {
    if let Some(path) = &args.output {
        std::fs::write(path, checked.run.result.to_csv())
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let all = checked.judged.iter().enumerate();
        let differ: Vec<_> = all.clone().filter(|(_, j)| !j.verdict.passed()).collect();
        let shown = if differ.is_empty() {
            all.collect()
        } else {
            differ
        };
        let result = &checked.run.result;
        let panels: Vec<plot::Panel<'_>> = shown
            .into_iter()
            .map(|(k, j)| plot::Panel {
                name: &j.name,
                band: &j.band,
                result: (&result.time, &result.columns[k]),
                verdict: &j.verdict,
            })
            .collect();
        plot::plot(path, &panels)?;
    }
    Ok(())
}
