//! Whether an FMU's archive holds the binary the probes load (Linux on
//! x86_64), read from its listing before anything is unpacked: an FMU
//! without it is a finding of the report, not an error of the checker
//! (docs/check.md, "An FMU without a binary for this platform").

use super::{Finding, Severity};
use crate::importer::{archive_files, binary_in_archive, read_model_description};
use anyhow::{Context, Result};
use std::path::Path;

/// The pseudo-probe of these findings: the archive's listing.
pub const PROBE: &str = "archive";

/// Whether the probes were asked for (a whole check) or only the static
/// rules (`--static-only`), which need no binary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Asked {
    Probes,
    StaticOnly,
}

/// The finding on the FMU at `path` if its archive lacks the binary the
/// probes load; None if it has it.
///
/// No implementation at all (no binary for any platform, no `sources/`)
/// breaks a "must" (FMI 2.0 2.3, FMI 3.0 2.5): a violation. A binary for
/// other platforms only, or sources only, is allowed: the FMU is fine, the
/// checker cannot drive it here. For a whole check that is a checker failure
/// (exit status 3: no verdict on the behaviour, which no CI gate should take
/// for a pass); with `--static-only`, which loads no binary, a note.
pub fn missing_binary(path: &Path, asked: Asked) -> Result<Option<Finding>> {
    let fmi3 = super::is_fmi3(path)?;
    let xml = read_model_description(path)?;
    let model_identifier = if fmi3 {
        crate::importer3::Description3::parse(&xml)
            .with_context(|| path.display().to_string())?
            .model_identifier
    } else {
        crate::importer::ImportedDescription::parse(&xml)
            .with_context(|| path.display().to_string())?
            .model_identifier
    };
    let binary = binary_in_archive(fmi3, &model_identifier);
    let files = archive_files(path)?;
    if files.contains(&binary) {
        return Ok(None);
    }
    let mut platforms: Vec<&str> = files
        .iter()
        .filter_map(|f| f.strip_prefix("binaries/")?.split_once('/'))
        .map(|(platform, _)| platform)
        .collect();
    platforms.sort_unstable();
    platforms.dedup();
    let has_sources = files.iter().any(|f| f.starts_with("sources/"));
    let standard = if fmi3 { "FMI 3.0" } else { "FMI 2.0" };
    let shown = path.display();
    if platforms.is_empty() && !has_sources {
        return Ok(Some(Finding::new(
            PROBE,
            Severity::Violation,
            "no-implementation",
            &format!(
                "{standard} {}: the FMU must be distributed with at least one implementation, sources or a binary",
                if fmi3 { "2.5" } else { "2.3" }
            ),
            format!(
                "{shown} has no {binary}, no binary for any other platform and no sources/: nothing in it can run"
            ),
            false,
        )));
    }
    let has = platforms
        .iter()
        .map(|p| format!("binaries/{p}/"))
        .chain(has_sources.then(|| "sources/".to_owned()))
        .collect::<Vec<_>>()
        .join(", ");
    let (severity, consequence) = match asked {
        Asked::Probes => (
            Severity::CheckerFailure,
            "the checker loads Linux x86_64 binaries only and builds no sources, so no probe ran: no verdict on the FMU's behaviour",
        ),
        Asked::StaticOnly => (
            Severity::Info,
            "the checker loads Linux x86_64 binaries only and builds no sources, so a check with probes would not run here",
        ),
    };
    Ok(Some(Finding::new(
        PROBE,
        severity,
        "no-binary-for-this-platform",
        &format!(
            "{standard} {}: binaries for the platforms the FMU supports",
            if fmi3 { "2.5.1" } else { "2.3" }
        ),
        format!("{shown} has no {binary} (it has {has}): {consequence}"),
        false,
    )))
}
