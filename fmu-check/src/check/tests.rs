//! The checker's own functions: perturbations, aliases, failed probes.

use super::*;
use std::process::Command;

#[test]
fn perturbations_stay_inside_the_limits() {
    let v = ImportedVariable {
        name: "x".into(),
        value_reference: 0,
        causality: "parameter".into(),
        variability: "fixed".into(),
        type_name: "Real".into(),
        start: Some("1".into()),
        items: vec![],
        description: None,
        unit: None,
        min: Some("0".into()),
        max: Some("1".into()),
        initial: None,
        derivative: None,
    };
    assert_eq!(
        perturbed(&v, TypedValue::Real(1.0)),
        Some(TypedValue::Real(0.999))
    );
    let e = ImportedVariable {
        type_name: "Enumeration".into(),
        items: vec![("a".into(), 1), ("b".into(), 2)],
        ..v
    };
    assert_eq!(
        perturbed(&e, TypedValue::Integer(1)),
        Some(TypedValue::Integer(2))
    );
    assert!(close(1.0, 1.0 + 1e-13, 1e-12, 0.0) && !close(1.0, 1.001, 1e-6, 0.0));
}

/// anyfmu: an alias (same value reference and type, FMI 2.0 2.2.7) is
/// the variable it aliases, on either side of a dependency.
#[test]
fn a_dependency_on_an_alias_is_a_dependency_on_its_variable() {
    let real = |name: &str, vr: u32| ImportedVariable {
        name: name.into(),
        value_reference: vr,
        causality: "input".into(),
        variability: "continuous".into(),
        type_name: "Real".into(),
        start: None,
        items: vec![],
        description: None,
        unit: None,
        min: None,
        max: None,
        initial: None,
        derivative: None,
    };
    let variables = [real("u", 1), real("u_alias", 1), real("v", 2), real("y", 3)];
    let outputs = [crate::importer::ImportedUnknown {
        variable: 3,
        dependencies: Some(vec![1]),
        dependencies_kind: None,
    }];
    assert!(lists(&variables, &outputs, &variables[3], &variables[0]));
    assert!(lists(&variables, &outputs, &variables[3], &variables[1]));
    assert!(!lists(&variables, &outputs, &variables[3], &variables[2]));
}

/// anyfmu: a probe that stops on an error is the checker's failure, a
/// crash the FMU's violation.
#[test]
fn a_probe_that_stops_on_an_error_is_no_verdict_on_the_fmu() {
    let out = Command::new("sh")
        .args([
            "-c",
            "echo 'call fmi3GetFloat64' >&2; echo 'error: no such value' >&2; exit 1",
        ])
        .output()
        .unwrap();
    let f = failed_probe(
        "fmi3-partial-derivatives",
        true,
        &out.status,
        &String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(
        (f.severity, f.rule.as_str()),
        (Severity::CheckerFailure, "probe-failed")
    );
    assert!(
        f.message.contains("no verdict on the FMU")
            && f.message.contains("last call fmi3GetFloat64")
    );
}

/// A child that aborts (as a panicking FMU built with panic = "abort"
/// does) after tracing a call: the finding names the signal, the call
/// and what the child said last (it read "(signal: 6 (SIGABRT)) in
/// (before the first call)", without the child's stderr).
#[test]
fn a_crash_names_the_signal_the_call_and_the_last_words() {
    let script =
        "echo 'call fmi2DoStep' >&2; echo \"thread 'main' panicked at src/lib.rs:7:5:\" >&2; \
                  echo 'index out of bounds' >&2; kill -ABRT $$";
    let out = Command::new("sh").args(["-c", script]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let f = failed_probe("fmu-state", false, &out.status, &stderr);
    assert_eq!(f.rule, "crash");
    assert_eq!(f.severity, Severity::Violation);
    assert_eq!(
        f.message,
        "the FMU crashed the process (signal 6, SIGABRT) in fmi2DoStep; its last words: \
         thread 'main' panicked at src/lib.rs:7:5: | index out of bounds"
    );
    let out = Command::new("sh")
        .args(["-c", "kill -SEGV $$"])
        .output()
        .unwrap();
    let f = failed_probe("fmi3-fuzz", true, &out.status, "");
    assert_eq!(f.severity, Severity::Warning);
    assert_eq!(
        f.message,
        "the FMU crashed the process (signal 11, SIGSEGV) before the first call; \
         its last words: (nothing on stderr)"
    );
}
