//! `fmu-check`: the checker of the `fmu-check` library as a program, with the
//! options, output and exit statuses of `mrf-tools check` (docs/check.md).

use clap::{CommandFactory, Parser};
use fmu_check::cli::{self, program};

/// Check that FMUs (FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange)
/// do what their model descriptions declare, by driving the binaries:
/// dependencies, outputs in Initialization Mode, directional and output
/// derivatives, FMU states, instances, the call tables, Model Exchange, a
/// short fuzz; and the model description's static rules (alone with
/// --static-only). One line per finding (or --json); exit status 1 on a
/// violation (warnings too with --strict), 3 if only the checker failed (a
/// probe could not run), 2 on a usage error. `fmu-check simulate --help`:
/// the cross-check mode, an FMU run on an input file against a reference.
#[derive(Parser)]
#[command(name = "fmu-check", version)]
struct Check {
    #[command(flatten)]
    args: cli::Args,
}

/// `fmu-check __check-probe PROBE FMU OPTIONS`: one probe, in the child
/// process the checker starts for it (internal).
#[derive(Parser)]
#[command(name = "fmu-check __check-probe")]
struct Probe {
    #[command(flatten)]
    args: cli::ProbeArgs,
}

/// Run an FMU (FMI 2.0) on an input file and judge each output against a
/// reference file with the FMI cross-check's tolerance band (the
/// cross-check mode, docs/check.md). Files in the cross-check's CSV: a
/// header "time","name",..., one row per time. One line per output (PASS,
/// or FAIL with where it first left the band and by how much); exit status
/// 0 all within, 1 one outside or the run failed, 2 a wrong command line,
/// 3 the checker's own failure.
#[derive(Parser)]
#[command(name = "fmu-check simulate", bin_name = "fmu-check simulate", version)]
struct Simulate {
    #[command(flatten)]
    args: cli::simulate::SimulateArgs,
}

/// The hidden first argument of a probe's child process.
const PROBE_COMMAND: &str = "__check-probe";
/// The first argument of the cross-check mode (a subcommand beside the
/// default form `fmu-check FMU...`, which takes no subcommand).
const SIMULATE_COMMAND: &str = "simulate";

fn main() -> std::process::ExitCode {
    program::end_quietly_on_closed_pipe();
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let run: Box<dyn FnOnce() -> anyhow::Result<()>> =
        if args.get(1).is_some_and(|a| a == PROBE_COMMAND) {
            args.remove(1);
            match program::parse::<Probe>(Probe::command(), args) {
                Ok(probe) => Box::new(|| cli::run_probe(probe.args)),
                Err(status) => return status,
            }
        } else if args.get(1).is_some_and(|a| a == SIMULATE_COMMAND) {
            args.remove(1);
            match program::parse::<Simulate>(Simulate::command(), args) {
                Ok(simulate) => Box::new(|| cli::simulate::run(simulate.args)),
                Err(status) => return status,
            }
        } else {
            match program::parse::<Check>(Check::command(), args) {
                Ok(check) => Box::new(|| cli::run(check.args)),
                Err(status) => return status,
            }
        };
    program::remove_extracted_fmus_on_signals();
    program::exit_status(run())
}
