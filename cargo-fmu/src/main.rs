//! `cargo fmu build`: as a cargo subcommand (cargo runs `cargo-fmu fmu
//! build ...`), or directly as `cargo-fmu build ...`.

use anyhow::Result;
use cargo_fmu::{FmiVersion, Options};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Build FMI 2.0 / 3.0 FMUs from cdylib crates made with fmu-export.
#[derive(Parser)]
#[command(name = "cargo-fmu", bin_name = "cargo fmu", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build crates and pack each as <out>/<2.0|3.0>/<modelIdentifier>.fmu
    Build(BuildArgs),
}

#[derive(Args)]
struct BuildArgs {
    /// The crate to pack (repeatable) [default: the crate of the current folder]
    #[arg(short = 'p', long = "package")]
    packages: Vec<String>,
    /// The Cargo.toml of the workspace or crate
    #[arg(long)]
    manifest_path: Option<PathBuf>,
    /// The FMI versions to pack
    #[arg(long, default_value = "all", value_parser = ["2.0", "3.0", "all"])]
    fmi: String,
    /// Build with the release profile
    #[arg(long, conflicts_with = "profile")]
    release: bool,
    /// Build with this cargo profile [default: dev]
    #[arg(long)]
    profile: Option<String>,
    /// A Rust target to build for (repeatable); each becomes a binaries/
    /// folder of the FMU [default: this machine]
    #[arg(long = "target")]
    targets: Vec<String>,
    /// Output folder [default: <target dir>/fmu]; FMUs go into its 2.0/ and 3.0/
    #[arg(long)]
    out: Option<PathBuf>,
}

impl BuildArgs {
    fn options(self) -> Options {
        let versions = match self.fmi.as_str() {
            "2.0" => vec![FmiVersion::Two],
            "3.0" => vec![FmiVersion::Three],
            _ => FmiVersion::ALL.to_vec(),
        };
        let profile = match (self.release, self.profile) {
            (true, _) => "release".to_owned(),
            (false, Some(profile)) => profile,
            (false, None) => "dev".to_owned(),
        };
        Options {
            manifest_path: self.manifest_path,
            packages: self.packages,
            versions,
            profile,
            targets: self.targets,
            out_dir: self.out,
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Build(args) => {
            for fmu in cargo_fmu::build_fmus(&args.options())? {
                println!("wrote {}", fmu.display());
            }
        }
    }
    Ok(())
}

fn main() {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    // `cargo fmu ...` runs `cargo-fmu fmu ...`.
    if args.get(1).is_some_and(|a| a == "fmu") {
        args.remove(1);
    }
    if let Err(e) = run(Cli::parse_from(args)) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
