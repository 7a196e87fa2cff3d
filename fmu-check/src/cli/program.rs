//! What a command-line program that checks FMUs needs around its commands,
//! shared by `fmu-check` and `mrf-tools`: clap's errors as one line with
//! exit status 2, the exit statuses of docs/check.md, a quiet end on a
//! closed pipe, and no unpacked FMU left behind on Ctrl-C.

use crate::check::{is_checker_limit, EXIT_CHECKER_FAILURE, EXIT_USAGE};
use crate::cli::usage::is_usage_error;
use crate::importer::{gather_extraction_folders, remove_extraction_folders};
use std::process::ExitCode;

/// Every option that takes a value also takes one that starts with a hyphen,
/// so `--step -1e-4` is refused by the option's own check ("must be a positive
/// number") instead of being read as an unknown flag `-1`. (clap's
/// allow_negative_numbers does not know negative exponents.) Options whose value
/// is optional (`--log`) keep reading a following flag as a flag.
pub fn allow_negative_numbers(command: clap::Command) -> clap::Command {
    let command = command.mut_args(|arg| {
        let value_optional = arg.get_num_args().is_some_and(|n| n.min_values() == 0);
        if arg.get_action().takes_values() && !value_optional && !arg.is_positional() {
            arg.allow_hyphen_values(true)
        } else {
            arg
        }
    });
    let names: Vec<String> = command
        .get_subcommands()
        .map(|c| c.get_name().to_owned())
        .collect();
    names.iter().fold(command, |c, name| {
        c.mut_subcommand(name, allow_negative_numbers)
    })
}

/// Parses the command line `args` with `command` (built for `T`), or says
/// why not: `--help` and `--version` print and give exit status 0; a wrong
/// command line prints clap's message and its tip, without the usage block,
/// and gives exit status 2.
pub fn parse<T: clap::FromArgMatches>(
    command: clap::Command,
    args: impl IntoIterator<Item = std::ffi::OsString>,
) -> Result<T, ExitCode> {
    let matches = allow_negative_numbers(command).try_get_matches_from(args);
    match matches.and_then(|m| T::from_arg_matches(&m)) {
        Ok(parsed) => Ok(parsed),
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            Err(ExitCode::SUCCESS)
        }
        Err(e) => {
            // clap's message and its tip, without the usage block.
            let rendered = e.render().to_string();
            let message: Vec<&str> = rendered
                .lines()
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.trim().is_empty())
                .collect();
            eprintln!("{}", message.join("\n"));
            Err(ExitCode::from(EXIT_USAGE))
        }
    }
}

/// Output piped into `head` that closes early ends the program quietly, as
/// other command-line tools do, instead of a panic on the broken pipe (Rust
/// ignores SIGPIPE by default). Call it first thing in `main`.
pub fn end_quietly_on_closed_pipe() {
    // SAFETY: restores the default disposition of one signal at start-up,
    // before any other thread exists.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
}

/// Ctrl-C (SIGINT), SIGTERM and SIGHUP end the process without running
/// `Drop`, which would have removed the FMUs unpacked into temporary
/// folders (2 MB each time): every one goes into one folder of this
/// process, removed on those signals as at the end ([`exit_status`]).
pub fn remove_extracted_fmus_on_signals() {
    if gather_extraction_folders().is_err() {
        return; // No temporary folder at all: the first FMU load will say so.
    }
    let handler = ctrlc::set_handler(|| {
        // A probe's child has a process group of its own: end it too.
        crate::check::end_running_probe();
        remove_extraction_folders();
        eprintln!("interrupted: removed the unpacked FMUs");
        std::process::exit(130);
    });
    if let Err(e) = handler {
        eprintln!("note: no signal handler ({e}): an interrupted run leaves its unpacked FMUs in the temporary folder");
    }
}

/// The end of a run: removes the unpacked FMUs, prints an error as one line
/// on stderr (never a backtrace, whatever RUST_BACKTRACE says) and gives the
/// exit status of docs/check.md: 0 on success, 2 for a usage error, 3 if only
/// the checker failed (a probe could not run), 1 for anything else.
pub fn exit_status(result: anyhow::Result<()>) -> ExitCode {
    remove_extraction_folders();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if is_usage_error(&e) {
                ExitCode::from(EXIT_USAGE)
            } else if is_checker_limit(&e) {
                ExitCode::from(EXIT_CHECKER_FAILURE)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
