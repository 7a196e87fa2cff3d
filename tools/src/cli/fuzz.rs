//! `mrf-tools fuzz`.

use super::prelude::*;
use mrf_tools::importer3::Fmu3;

/// Fuzz the C API of both FMUs with random call sequences; exits non-zero
/// on any caught panic or refusal without a log message (a crash ends the process).
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub fmus: FmuArgs,
    /// Random call sequences
    #[arg(long, default_value_t = 100_000)]
    pub sequences: usize,
    /// Seed of the random call sequences
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A parameter set on every new or reset instance that has it,
    /// NAME=VALUE (repeatable), e.g. model=nonlinear
    #[arg(long = "preset", value_parser = parse_assignment)]
    pub presets: Vec<(String, String)>,
    /// The C API to fuzz: 2 (the FMUs of --fmu-dir, default target/fmu) or 3
    /// (the FMI 3.0 FMUs of --fmu-dir, default target/fmu3; no presets)
    #[arg(long, default_value = "2", value_parser = one_of_names(&["2", "3"]))]
    pub fmi_version: String,
}

pub fn run(
    Args {
        fmus,
        sequences,
        seed,
        presets,
        fmi_version,
    }: Args,
) -> Result<()> {
    if fmi_version == "3" && !presets.is_empty() {
        return Err(usage(
            "--preset is for the FMI 2.0 fuzzer: leave it out with --fmi-version 3",
        ));
    }
    let start = std::time::Instant::now();
    let r = if fmi_version == "3" {
        let dir = fmus
            .fmu_dir
            .clone()
            .unwrap_or_else(bundle::default_fmu3_dir);
        let (p, c) = bundle::fmu_paths(&dir);
        let (plant, controller) = (Fmu3::load(&p)?, Fmu3::load(&c)?);
        mrf_tools::fuzz3::run(&[&plant, &controller], sequences, seed)?
    } else {
        let (plant, controller) = fmus.load()?;
        mrf_tools::fuzz::run_with(&[&plant, &controller], sequences, seed, &presets)?
    };
    println!(
        "{} sequences, {} calls, {} refused, {} refusals without a message, {} panics caught, 0 crashes ({:.1} s)",
        r.sequences,
        r.calls,
        r.refused,
        r.unexplained_refusals,
        r.panics_caught,
        start.elapsed().as_secs_f64()
    );
    if let Some(p) = &r.first_problem {
        bail!("first problem: {p}");
    }
    Ok(())
}
