//! `mrf-tools`: build the FMUs, co-simulate them, check them, reproduce the
//! paper. Each command lives in `cli/<command>.rs`.

mod cli;

use anyhow::Result;
use clap::{Parser, Subcommand};

/// Tools of the active MRF journal bearing with IGWO-PID control: build the
/// FMI 2.0 and FMI 3.0 FMUs, co-simulate them, check them, reproduce the paper.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the plant and controller libraries (optimised, for glibc 2.17
    /// with cargo-zigbuild when installed) and pack each into an FMI 2.0 and
    /// an FMI 3.0 <modelIdentifier>.fmu (target/fmu, target/fmu3).
    Bundle(cli::bundle::Args),
    /// Co-simulate the closed loop of the two FMUs through their C API and
    /// print tr, Mp, ts and ITAE.
    Simulate(cli::simulate::Args),
    /// Bundle the FMUs (FMI 2.0 and 3.0), then reproduce the paper into
    /// --out: Table 4 and Figure 12 by co-simulation, Figure 9 and the
    /// bearing against current (Reynolds equation), Figure 10 (rotor orbits),
    /// Table 3 and Figure 7 (benchmark functions), and Table 4 again by
    /// tuning with GA, PSO, GWO and IGWO.
    Reproduce(cli::reproduce::Args),
    /// Tune the controller's gains by minimising the ITAE of the closed loop.
    Tune(cli::tune::Args),
    /// Tune with every optimizer over several seeds: Table 4 by tuning, with
    /// rank-sum tests of IGWO against the others.
    TuneStudy(cli::tune_study::Args),
    /// The benchmark functions of Table 3 (plain and shifted) with every
    /// optimizer; writes table3.md, table3.csv and the Figure 7 curves.
    Functions(cli::functions::Args),
    /// The best ITAE in the bounds by a grid and golden-section refinement,
    /// to check what the optimizers find.
    Exhaustive(cli::exhaustive::Args),
    /// A grid or Monte Carlo sweep over the PID gains and the plant's G1 and
    /// G2 gains, in-process: tr, Mp, ts and ITAE of every point (sweep.md,
    /// sweep.csv).
    Sweep(cli::sweep::Args),
    /// Static equilibrium and the 8 stiffness and damping coefficients of the
    /// MRF journal bearing, as JSON. Frame: x horizontal, y vertical up,
    /// journal turning counter-clockwise seen from the drive end; K = -dF/dq,
    /// C = -dF/dq_dot of the film force on the journal. Keys: eccentricity_ratio,
    /// attitude_angle_deg, min_film_thickness_um, max_pressure_mpa,
    /// friction_torque_nm, power_loss_w, flux_density_mt, k_n_per_m {xx, xy, yx, yy},
    /// c_n_s_per_m {xx, xy, yx, yy}.
    Bearing(cli::bearing::Args),
    /// The rigid rotor of Table 2 on two Table 1 bearings, linearized about its
    /// static equilibrium (eq. 18), as JSON: masses and inertias, the load per
    /// bearing, the equilibrium, one bearing's K [N/m], C [N s/m] and dF/dB
    /// [N/T], the 8 x 8 matrix A_s (rows) in Z = (x1, y1, x2, y2, and their
    /// rates) [m, m/s], the inputs b_flux [per T] and b_load [per N, downwards],
    /// and the eigenvalues [1/s]. Frame as for `bearing`.
    Rotor(cli::rotor::Args),
    /// Load capacity against eccentricity ratio 0.1-0.9 at no field (the
    /// paper's Figure 9 on its defaults: D = L = 50 mm, C = 0.1 mm, 200 rpm,
    /// MRF-122-2ED at 0.042 Pa s). Prints CSV (eccentricity_ratio, load_n,
    /// attitude_angle_deg) and writes <out>/figure9.csv and figure9.png.
    LoadCurve(cli::load_curve::Args),
    /// Shaft-centre orbits of the rigid rotor (Table 2) on two Table 1
    /// bearings from the nonlinear simulation (films re-solved every step),
    /// for each current (the paper's Figure 10). Writes <out>/<stem>.csv
    /// (current_a, time_s, x1_um, y1_um) and .png, prints a markdown table.
    Orbit(cli::orbit::Args),
    /// Write an SSP package of the closed loop (SystemStructure.ssd and both
    /// FMUs) for SSP importers such as libcosim.
    Ssp(cli::ssp::Args),
    /// Fuzz the C API of both FMUs with random call sequences; exits non-zero
    /// on any caught panic or refusal without a log message (a crash ends the process).
    Fuzz(cli::fuzz::Args),
    /// Check that FMUs (ours or anyone's; FMI 2.0 and FMI 3.0, Co-Simulation
    /// and Model Exchange) do what their model descriptions declare, by
    /// driving the binaries: dependencies, outputs in Initialization Mode,
    /// directional and output derivatives, FMU states, instances, the call
    /// tables, Model Exchange, a short fuzz; and the model description's
    /// static rules (alone with --static-only). One line per finding (or
    /// --json); exit status 1 on a violation (warnings too with --strict), 3
    /// if only the checker failed (a probe could not run), 2 on a usage error.
    Check(cli::check::Args),
    /// One probe of `check`, in a child process (internal).
    #[command(name = "__check-probe", hide = true)]
    CheckProbe(cli::check_probe::Args),
    /// Time the FMUs through their C API: instantiation, get and set, fmi2DoStep
    /// of each, the 5 s closed loop (C API and in-process), steps on two
    /// threads. --bearing times the film physics and --model-exchange the
    /// Model Exchange loop instead; --tuning adds the tuner.
    Bench(cli::bench::Args),
}

/// A user's mistake is one line on stderr and exit status 1 (2 for a wrong
/// command line, as clap's; 3 when `check` could not run a probe), never a
/// backtrace, whatever RUST_BACKTRACE says (fmu-check's `program`, which
/// `fmu-check` shares).
fn main() -> std::process::ExitCode {
    use clap::CommandFactory;
    use fmu_check::cli::program;
    program::end_quietly_on_closed_pipe();
    let cli = match program::parse::<Cli>(Cli::command(), std::env::args_os()) {
        Ok(cli) => cli,
        Err(status) => return status,
    };
    program::remove_extracted_fmus_on_signals();
    program::exit_status(run(cli))
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Bundle(args) => cli::bundle::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Reproduce(args) => cli::reproduce::run(args),
        Command::Tune(args) => cli::tune::run(args),
        Command::TuneStudy(args) => cli::tune_study::run(args),
        Command::Functions(args) => cli::functions::run(args),
        Command::Exhaustive(args) => cli::exhaustive::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::Bearing(args) => cli::bearing::run(args),
        Command::Rotor(args) => cli::rotor::run(args),
        Command::LoadCurve(args) => cli::load_curve::run(args),
        Command::Orbit(args) => cli::orbit::run(args),
        Command::Ssp(args) => cli::ssp::run(args),
        Command::Fuzz(args) => cli::fuzz::run(args),
        Command::Check(args) => cli::check::run(args),
        Command::CheckProbe(args) => cli::check_probe::run(args),
        Command::Bench(args) => cli::bench::run(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Every option and argument of every command says what it is for in
    /// `--help` (`--population`, `--seed`, `tune-study --out` and others had
    /// only their default).
    #[test]
    fn every_argument_of_every_command_has_a_description() {
        fn undocumented(command: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for arg in command.get_arguments() {
                let builtin = matches!(arg.get_id().as_str(), "help" | "version");
                if !builtin && arg.get_help().is_none() && arg.get_long_help().is_none() {
                    missing.push(format!("{path} {}", arg.get_id()));
                }
            }
            for sub in command.get_subcommands().filter(|c| !c.is_hide_set()) {
                if sub.get_about().is_none() {
                    missing.push(format!("{path} {} (no about)", sub.get_name()));
                }
                undocumented(sub, &format!("{path} {}", sub.get_name()), missing);
            }
        }
        let mut missing = Vec::new();
        undocumented(&Cli::command(), "mrf-tools", &mut missing);
        assert!(missing.is_empty(), "without a description: {missing:#?}");
    }
}
