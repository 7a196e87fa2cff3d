//! What the checker reports and how it exits, for a CI pipeline to
//! gate on (docs/check.md, "Report and exit status"; the JSON output's
//! schema is docs/check-report.schema.json).
//!
//! Exit status: 0 no violation (and no warning with --strict), 1 a
//! violation (or a warning with --strict), or an FMU that cannot be read at
//! all; 2 a usage error (the command line); 3 no violation, but the checker
//! could not run some of its probes (a checker failure: never reported as
//! the FMU's violation).

use super::{Report, Severity};

/// The exit statuses.
pub const EXIT_CLEAN: u8 = 0;
/// Exit status on a violation (or a warning with `--strict`).
pub const EXIT_VIOLATIONS: u8 = 1;
/// Exit status on a wrong command line.
pub const EXIT_USAGE: u8 = 2;
/// Exit status when only the checker failed: a probe could not run.
pub const EXIT_CHECKER_FAILURE: u8 = 3;

/// An error that is the checker's limit, not the FMU's fault: a probe that
/// cannot run on this FMU (a type or interface it does not drive, a child
/// process it cannot start). `fmu-check` (and `mrf-tools check`) exits with status 3 on it, so the
/// probe's parent tells it from a violation.
#[derive(Debug)]
pub struct CheckerLimit(pub String);

impl std::fmt::Display for CheckerLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "checker failure: {}", self.0)
    }
}

impl std::error::Error for CheckerLimit {}

/// A [`CheckerLimit`] as an `anyhow::Error`.
pub fn checker_limit(message: impl Into<String>) -> anyhow::Error {
    CheckerLimit(message.into()).into()
}

/// Whether `error` (or what it wraps) is a [`CheckerLimit`].
pub fn is_checker_limit(error: &anyhow::Error) -> bool {
    error.chain().any(|e| e.is::<CheckerLimit>())
}

/// The exit status of a run that produced `reports`.
pub fn exit_status(reports: &[Report], strict: bool) -> u8 {
    let count = |s: Severity| -> usize {
        reports
            .iter()
            .flat_map(|r| &r.findings)
            .filter(|f| f.severity == s)
            .count()
    };
    if count(Severity::Violation) > 0 || (strict && count(Severity::Warning) > 0) {
        EXIT_VIOLATIONS
    } else if count(Severity::CheckerFailure) > 0 {
        EXIT_CHECKER_FAILURE
    } else {
        EXIT_CLEAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::Finding;

    fn report(severities: &[Severity]) -> Report {
        Report {
            fmu: "x.fmu".into(),
            starts: vec![],
            findings: severities
                .iter()
                .map(|&s| Finding::new("p", s, "r", "c", "m".into(), false))
                .collect(),
            probes: 1,
            static_rules: 0,
        }
    }

    #[test]
    fn the_exit_status_puts_violations_before_checker_failures() {
        use Severity::*;
        let status = |s: &[Severity], strict| exit_status(&[report(s)], strict);
        assert_eq!(status(&[], false), EXIT_CLEAN);
        assert_eq!(status(&[Warning], false), EXIT_CLEAN);
        assert_eq!(status(&[Warning], true), EXIT_VIOLATIONS);
        assert_eq!(status(&[CheckerFailure], false), EXIT_CHECKER_FAILURE);
        assert_eq!(status(&[Info], true), EXIT_CLEAN);
        assert_eq!(status(&[CheckerFailure, Violation], false), EXIT_VIOLATIONS);
        assert_eq!(status(&[CheckerFailure, Warning], true), EXIT_VIOLATIONS);
        let r = report(&[Violation, Warning, CheckerFailure, Warning, Info]);
        assert_eq!(
            (r.violations(), r.warnings(), r.checker_failures()),
            (1, 2, 1)
        );
        assert!(
            r.text()
                .ends_with(": 1 violations, 2 warnings, 1 checker failures, 1 notes (1 probes)\n"),
            "{}",
            r.text()
        );
        assert!(
            r.text().starts_with("VIOLATION [p/r] c: m\n"),
            "{}",
            r.text()
        );
    }

    /// A probe's child that exits with 3 (main's status for a
    /// `CheckerLimit`) or 1 (another error) is the checker's failure, not
    /// the FMU's violation.
    #[test]
    fn a_child_exiting_with_3_is_a_checker_failure() {
        let exit = |code: i32| {
            std::process::Command::new("sh")
                .args(["-c", &format!("echo 'call fmi3GetClock' >&2; exit {code}")])
                .output()
                .unwrap()
        };
        let out = exit(3);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let f = super::super::failed_probe("fmi3-dependencies", true, &out.status, &stderr);
        assert_eq!(
            (f.severity, f.rule.as_str()),
            (Severity::CheckerFailure, "probe-failed")
        );
        let out = exit(1);
        let f = super::super::failed_probe("fmi3-dependencies", true, &out.status, "");
        // Any probe that stops on an error, not a crash, is the checker's
        // failure (a refusal the standard forbids is a violation inside the
        // probe, before it stops).
        assert_eq!(
            (f.severity, f.rule.as_str()),
            (Severity::CheckerFailure, "probe-failed")
        );
    }

    #[test]
    fn a_checker_limit_is_told_from_other_errors_through_context() {
        use anyhow::Context;
        let e = Err::<(), _>(checker_limit("Clock variables are not driven"))
            .context("probe fmi3-dependencies")
            .unwrap_err();
        assert!(is_checker_limit(&e));
        assert!(format!("{e:#}").ends_with("checker failure: Clock variables are not driven"));
        assert!(!is_checker_limit(&anyhow::anyhow!(
            "fmi3DoStep returned fmi3Error"
        )));
    }

    #[test]
    fn severities_are_written_as_the_schema_names_them() {
        let names: Vec<String> = [
            Severity::Violation,
            Severity::Warning,
            Severity::Info,
            Severity::CheckerFailure,
        ]
        .iter()
        .map(|s| serde_json::to_string(s).unwrap())
        .collect();
        assert_eq!(
            names,
            [
                "\"violation\"",
                "\"warning\"",
                "\"info\"",
                "\"checker-failure\""
            ]
        );
        let schema: serde_json::Value =
            serde_json::from_str(include_str!("../../../docs/check-report.schema.json")).unwrap();
        let allowed = &schema["$defs"]["finding"]["properties"]["severity"]["enum"];
        assert_eq!(
            allowed,
            &serde_json::json!(["violation", "warning", "info", "checker-failure"])
        );
    }
}
