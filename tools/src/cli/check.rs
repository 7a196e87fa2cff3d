//! `mrf-tools check`.

use super::prelude::*;

/// Check that FMI 2.0 Co-Simulation FMUs (ours or anyone's) do what their
/// model descriptions declare, by driving the binaries: dependencies,
/// outputs in Initialization Mode, directional and output derivatives,
/// FMU states, instances, the call table of 4.2.4, a short fuzz. One line
/// per finding; exit status 1 on a violation (warnings too with --strict).
#[derive(Args)]
pub struct Args {
    /// The FMUs
    #[arg(required = true)]
    pub fmus: Vec<PathBuf>,
    /// A start value set in Initialization Mode, NAME=VALUE (repeatable)
    #[arg(long = "start", value_parser = parse_assignment)]
    pub starts: Vec<(String, String)>,
    /// Run once per item of this enumeration parameter (e.g. model)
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
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(
    Args {
        fmus,
        starts,
        each,
        json,
        strict,
        fuzz,
        seed,
    }: Args,
) -> Result<()> {
    let exe = std::env::current_exe()?;
    let mut reports = Vec::new();
    for path in &fmus {
        let items_of = |name: &str| -> Result<Vec<String>> {
            Ok(if mrf_tools::check::is_fmi3(path)? {
                let d = mrf_tools::importer3::Fmu3::load(path)?.description;
                d.variable(name)
                    .ok()
                    .and_then(|v| v.declared_type.as_ref())
                    .and_then(|t| d.enumerations.get(t))
                    .map(|items| items.iter().map(|(n, _)| n.clone()).collect())
                    .unwrap_or_default()
            } else {
                Fmu::load(path)?
                    .description
                    .variable(name)
                    .map(|v| v.items.iter().map(|(n, _)| n.clone()).collect())
                    .unwrap_or_default()
            })
        };
        let runs: Vec<Vec<(String, String)>> = match each.as_deref() {
            Some(name) => {
                let items = items_of(name)?;
                if items.is_empty() {
                    vec![starts.clone()]
                } else {
                    items
                        .iter()
                        .map(|item| {
                            let mut s = vec![(name.to_owned(), item.clone())];
                            s.extend(starts.iter().filter(|(n, _)| n != name).cloned());
                            s
                        })
                        .collect()
                }
            }
            None => vec![starts.clone()],
        };
        for run_starts in runs {
            announce(&format!(
                "checking {}{}",
                path.display(),
                run_starts
                    .iter()
                    .map(|(n, v)| format!(" {n}={v}"))
                    .collect::<String>()
            ));
            let options = mrf_tools::check::CheckOptions {
                starts: run_starts,
                fuzz_sequences: fuzz,
                seed,
            };
            let report = mrf_tools::check::check(&exe, path, &options)?;
            if !json {
                print!("{}", report.text());
            }
            reports.push(report);
        }
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&reports)?);
    }
    let violations: usize = reports.iter().map(|r| r.violations()).sum();
    let warnings: usize = reports.iter().map(|r| r.warnings()).sum();
    if violations > 0 || (strict && warnings > 0) {
        bail!("{violations} violations and {warnings} warnings");
    }
    Ok(())
}
