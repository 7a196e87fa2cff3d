//! Check that an FMU does what its model description declares.
//!
//! `fmu-check` drives an FMU's binary through its C API, as an importer
//! would (FMI 2.0 and FMI 3.0, Co-Simulation and Model Exchange), and
//! compares what it does with what its `modelDescription.xml` promises:
//! dependencies, outputs in Initialization Mode, directional and output
//! derivatives, FMU states, several instances, the calling sequences, Model
//! Exchange and a short fuzz of random call sequences. Its static rules read
//! the model description alone ([`check::statics`]). Every probe runs in a
//! child process, so an FMU that crashes is a finding, never a crash of the
//! checker.
//!
//! The same code is the command-line tool `fmu-check` (and `mrf-tools
//! check`); the exit statuses and the JSON report are documented in
//! `docs/check.md` and `docs/check-report.schema.json` of the repository.
//!
//! The importers the checker drives FMUs with are public too: [`importer`]
//! (FMI 2.0) and [`importer3`] (FMI 3.0), over the C tables of
//! [`fmi2_api`] and [`fmi3_api`].
//!
//! # Example
//!
//! The static rules on an FMU (a `.fmu`, or a bare `modelDescription.xml`),
//! and the report they give:
//!
//! ```
//! use fmu_check::check::{statics, Severity};
//! # use std::io::Write;
//! # let fixtures = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/static");
//! # let folder = tempfile::tempdir()?;
//! # let pack = |fixture: &str, fmu: &str| -> anyhow::Result<std::path::PathBuf> {
//! #     let path = folder.path().join(fmu);
//! #     let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
//! #     zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default())?;
//! #     zip.write_all(&std::fs::read(fixtures.join(fixture))?)?;
//! #     zip.finish()?;
//! #     Ok(path)
//! # };
//! # let clean = pack("clean.fmi2.xml", "Clean.fmu")?;
//! # let broken = pack("unique-names.fmi2.xml", "Broken.fmu")?;
//! // `clean` and `broken` are paths of two FMUs.
//! let report = statics::report(&clean)?;
//! assert_eq!(report.violations(), 0);
//! assert!(report.static_rules > 0);
//!
//! let report = statics::report(&broken)?;
//! let violation = report.findings.iter().find(|f| f.severity == Severity::Violation).unwrap();
//! assert_eq!(violation.rule, "unique-names");
//! print!("{}", report.text()); // one line per finding, then a summary line
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! To drive the binary as well, [`check::check`] runs every probe in a child
//! process of a program that answers `__check-probe` (the `fmu-check`
//! binary does; [`cli::run_probe`] is what it calls).

#![deny(missing_docs)]

pub mod check;
pub mod cli;
#[macro_use]
pub mod fmi2_api;
pub mod fmi3_api;
pub mod fuzz;
pub mod fuzz3;
pub mod importer;
pub mod importer3;
pub mod simulate;
