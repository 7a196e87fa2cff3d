//! The static rules on our own FMUs' model descriptions (none may fire), and
//! the exit statuses of `fmu-check` (and `mrf-tools check`) that docs/check.md documents for
//! CI pipelines: 0 clean, 1 violations, 2 usage error, 3 checker failure.

use fmu_check::check::{statics, EXIT_CHECKER_FAILURE, EXIT_CLEAN, EXIT_USAGE, EXIT_VIOLATIONS};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::fmu;

fn exe() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_fmu-check"))
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/static")
        .join(name)
}

/// Ours, FMI 2.0 and 3.0, and the broken toys (broken in behaviour, not in
/// their descriptions): every rule runs, none fires.
#[test]
fn our_fmus_descriptions_break_no_static_rule() {
    let mut checked = 0;
    for (dir, names) in [
        ("fmu", &["MrfBearingPlant.fmu", "IgwoPidController.fmu"][..]),
        (
            "fmu3",
            &["MrfBearingPlant.fmu", "IgwoPidController.fmu"][..],
        ),
        (
            "fmu-broken3",
            &["BrokenHiddenDependency.fmu", "BrokenRefusedCall.fmu"][..],
        ),
        (
            "fmu-broken",
            &[
                "BrokenHiddenDependency.fmu",
                "BrokenStaleInitialOutputs.fmu",
                "BrokenWrongDerivative.fmu",
                "BrokenRefusedCall.fmu",
                "BrokenHiddenStateDependency.fmu",
            ][..],
        ),
    ] {
        for name in names {
            let report = statics::report(&fmu(dir, name)).unwrap();
            assert!(report.static_rules >= 21, "{}", report.text());
            assert!(report.findings.is_empty(), "{}", report.text());
            checked += 1;
        }
    }
    assert_eq!(checked, 11);
}

fn status(args: &[&str], paths: &[PathBuf]) -> (i32, String, String) {
    let out = Command::new(exe()).args(args).args(paths).output().unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (
        out.status.code().unwrap_or(-1),
        text(&out.stdout),
        text(&out.stderr),
    )
}

#[test]
fn the_exit_statuses_are_the_documented_ones() {
    let clean = fixture("clean.fmi2.xml");
    let broken = fixture("alias-start.fmi2.xml");
    let (code, stdout, _) = status(&[], std::slice::from_ref(&clean));
    assert_eq!(code, i32::from(EXIT_CLEAN), "{stdout}");
    assert!(
        stdout.ends_with(": 0 violations, 0 warnings (0 probes)\n"),
        "{stdout}"
    );
    let (code, stdout, stderr) = status(&[], &[clean.clone(), broken]);
    assert_eq!(code, i32::from(EXIT_VIOLATIONS), "{stdout}");
    assert!(
        stdout.contains("VIOLATION [static/alias-start] FMI 2.0 2.2.7: "),
        "{stdout}"
    );
    assert_eq!(stderr, "error: 1 violations and 0 warnings\n");
    // A warning fails the run with --strict only.
    let warned = [fixture("dependencies-order.fmi2.xml")];
    assert_eq!(status(&[], &warned).0, i32::from(EXIT_CLEAN));
    assert_eq!(status(&["--strict"], &warned).0, i32::from(EXIT_VIOLATIONS));
    // A model description alone cannot be driven: a usage error, one line.
    let fmu_and_xml = [fmu("fmu-broken", "BrokenWrongDerivative.fmu"), clean];
    let (code, stdout, stderr) = status(&[], &fmu_and_xml);
    assert_eq!((code, stdout.as_str()), (i32::from(EXIT_USAGE), ""));
    assert!(
        stderr.contains("--static-only") && stderr.lines().count() == 1,
        "{stderr}"
    );
}

/// A probe the checker does not have is the checker's failure: the child
/// process exits with 3, which `check` reports as a checker failure.
#[test]
fn a_probe_that_cannot_run_exits_with_3() {
    let path = fmu("fmu-broken", "BrokenWrongDerivative.fmu");
    let out = Command::new(exe())
        .args(["__check-probe", "no-such-probe"])
        .arg(&path)
        .arg("{\"starts\":[],\"fuzz_sequences\":0,\"seed\":1}")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(i32::from(EXIT_CHECKER_FAILURE)),
        "{stderr}"
    );
    assert!(
        stderr.contains("checker failure: unknown probe \"no-such-probe\""),
        "{stderr}"
    );
}
