//! `fmu-check` (and `mrf-tools check`) against our FMUs (no finding in any plant model) and
//! against FMUs broken on purpose with the export layer (each caught by the
//! rule it breaks). The FMUs come from `target/fmu` and `target/fmu-broken`
//! (./test.sh bundles both).

use fmu_check::check::{check, CheckOptions, Report, Severity};
use std::path::Path;
use std::process::Command;

mod common;
use common::fmu;

fn exe() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_fmu-check"))
}

fn run(path: &Path, starts: &[(&str, &str)], fuzz: usize) -> Report {
    let options = CheckOptions {
        starts: starts
            .iter()
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect(),
        fuzz_sequences: fuzz,
        seed: 3,
        ..Default::default()
    };
    check(exe(), path, &options).unwrap()
}

#[test]
fn our_fmus_have_no_finding_in_any_plant_model() {
    let controller = run(&fmu("fmu", "IgwoPidController.fmu"), &[], 300);
    assert!(controller.findings.is_empty(), "{}", controller.text());
    let plant = fmu("fmu", "MrfBearingPlant.fmu");
    for starts in [
        vec![("model", "transfer_function")],
        vec![("model", "linearized")],
        // A coarse film grid keeps the nonlinear probes short.
        vec![
            ("model", "nonlinear"),
            ("grid.n_theta", "24"),
            ("grid.n_z", "5"),
        ],
        // Away from 0 A, where the film's |B| has its kink.
        vec![
            ("model", "linearized"),
            ("coil_current", "0.5"),
            ("grid.n_theta", "36"),
            ("grid.n_z", "7"),
        ],
    ] {
        let fuzz = if starts[0].1 == "transfer_function" {
            300
        } else {
            30
        };
        let report = run(&plant, &starts, fuzz);
        assert!(report.findings.is_empty(), "{}", report.text());
    }
}

/// The nonlinear plant on the 36 x 7 grid of the checker's acceptance runs: its two
/// Initialization-Mode partials d der(state[5..6]) / d external_load, which
/// the FMU gives as 0 (the exact equilibrium's) against differences of
/// about 6e-6, are notes: about 1e-6 of the same known's Continuous-Time
/// partial (docs/check.md, "resolution"), not violations.
#[test]
fn the_nonlinear_plants_initial_equilibrium_drift_is_a_note() {
    let starts = [
        ("model", "nonlinear"),
        ("grid.n_theta", "36"),
        ("grid.n_z", "7"),
    ];
    let report = run(&fmu("fmu", "MrfBearingPlant.fmu"), &starts, 0);
    assert_eq!(report.violations(), 0, "{}", report.text());
    let notes: Vec<&str> = report
        .findings
        .iter()
        .filter(|f| f.rule == "initial-partial-below-resolution")
        .map(|f| f.message.as_str())
        .collect();
    assert_eq!(notes.len(), 2, "{}", report.text());
    assert!(notes
        .iter()
        .all(|m| m.contains("/d external_load in Initialization Mode")));
}

/// The report of the FMU at `path`, which must show a violation of each of `rules`.
fn caught(path: &Path, rules: &[&str]) -> Report {
    let report = run(path, &[], 0);
    // What the FMU refuses is its violation; every probe runs to its end.
    assert_eq!(report.checker_failures(), 0, "{}", report.text());
    for rule in rules {
        assert!(
            report
                .findings
                .iter()
                .any(|f| f.rule == *rule && f.severity == Severity::Violation),
            "{}: no violation of {rule}:\n{}",
            path.display(),
            report.text()
        );
    }
    report
}

#[test]
fn each_broken_fmu_is_caught_by_the_rule_it_breaks() {
    for (name, rules) in [
        (
            "BrokenHiddenDependency.fmu",
            &[
                "undeclared-initial-dependency",
                "undeclared-output-dependency",
            ][..],
        ),
        (
            "BrokenStaleInitialOutputs.fmu",
            &["outputs-in-initialization-mode"][..],
        ),
        (
            "BrokenWrongDerivative.fmu",
            &["directional-derivative-mismatch"][..],
        ),
        (
            "BrokenRefusedCall.fmu",
            &["get-in-initialization-mode", "refuses-allowed-call"][..],
        ),
        // Model Exchange: der(s) = u declared on nothing, its partial hidden.
        (
            "BrokenHiddenStateDependency.fmu",
            &["undeclared-dependency", "directional-derivative-mismatch"][..],
        ),
    ] {
        let report = caught(&fmu("fmu-broken", name), rules);
        // The undeclared dependency in Initialization Mode is found with a
        // conformant sequence, not only with the lenient one.
        if name == "BrokenHiddenDependency.fmu" {
            assert!(report
                .findings
                .iter()
                .any(|f| f.rule == "undeclared-initial-dependency" && !f.lenient_sequence));
        }
    }
}

/// FMI 3.0: the same promises checked through the fmi3 entry points. Our
/// FMUs pass every model; each broken toy (the same binary as its FMI 2.0
/// twin) is caught by the FMI 3.0 probe of the rule it breaks.
#[test]
fn fmi3_probes_pass_our_fmus_and_catch_the_broken_ones() {
    for name in ["MrfBearingPlant.fmu", "IgwoPidController.fmu"] {
        let report = run(&fmu("fmu3", name), &[], 200);
        assert_eq!(report.probes, fmu_check::check::PROBES3.len());
        assert!(report.findings.is_empty(), "{}", report.text());
    }
    for model in ["linearized", "nonlinear"] {
        let starts = [("model", model), ("grid.n_theta", "24"), ("grid.n_z", "5")];
        let report = run(&fmu("fmu3", "MrfBearingPlant.fmu"), &starts, 20);
        assert!(report.findings.is_empty(), "{}", report.text());
    }
    for (name, rules) in [
        (
            "BrokenHiddenDependency.fmu",
            &["undeclared-initial-dependency", "undeclared-dependency"][..],
        ),
        (
            "BrokenWrongDerivative.fmu",
            &["directional-derivative-mismatch"][..],
        ),
        // fmi3Get and fmi3GetAdjointDerivative refused in Initialization Mode
        // (FMI 3.0 2.3.3), by the probes and by the call table.
        (
            "BrokenRefusedCall.fmu",
            &[
                "get-in-initialization-mode",
                "derivative-refused",
                "refuses-allowed-call",
            ][..],
        ),
        // The stale output does not follow u in Initialization Mode: its central
        // difference (0) disagrees with the directional derivative (2).
        (
            "BrokenStaleInitialOutputs.fmu",
            &["directional-derivative-mismatch"][..],
        ),
        (
            "BrokenHiddenStateDependency.fmu",
            &["undeclared-dependency", "directional-derivative-mismatch"][..],
        ),
    ] {
        caught(&fmu("fmu-broken3", name), rules);
    }
}

#[test]
fn the_command_prints_a_line_per_finding_and_fails_on_violations() {
    let out = Command::new(exe())
        .args(["--fuzz", "0"])
        .arg(fmu("fmu-broken", "BrokenWrongDerivative.fmu"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let findings: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("VIOLATION "))
        .collect();
    assert_eq!(findings.len(), 2, "{stdout}");
    assert!(
        findings[0]
            .contains("[directional-derivatives/directional-derivative-mismatch] FMI 2.0 2.1.9"),
        "{stdout}"
    );
    assert!(stdout.contains(": 2 violations, 0 warnings"), "{stdout}");
    // --json: the same findings, machine-readable; and our controller passes.
    let out = Command::new(exe())
        .args(["--json", "--fuzz", "0"])
        .arg(fmu("fmu", "IgwoPidController.fmu"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reports: Vec<Report> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(reports.len(), 1);
    assert!(reports[0].findings.is_empty());
}

/// `fmu` with the one-line interface element `element` taken out of its
/// model description, at `out`.
fn without_interface(fmu: &Path, element: &str, out: &Path) {
    use std::io::{Read, Write};
    let mut src = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut dst = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..src.len() {
        let mut entry = src.by_index(i).unwrap();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if entry.name() == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let start = xml.find(&format!("<{element} ")).unwrap();
            let end = start + xml[start..].find("/>").unwrap() + 2;
            bytes = format!("{}{}", &xml[..start], &xml[end..]).into_bytes();
        }
        if entry.is_dir() {
            continue;
        }
        dst.start_file(entry.name(), zip::write::SimpleFileOptions::default())
            .unwrap();
        dst.write_all(&bytes).unwrap();
    }
    dst.finish().unwrap();
}

/// FMI 2.0 2.2.1, FMI 3.0 2.4.1: an FMU may offer Model Exchange only. Our
/// controller without its `<CoSimulation>`: loaded by the ModelExchange
/// element's modelIdentifier, one line for the probes that drive
/// Co-Simulation, and its Model Exchange probe run, with nothing found.
#[test]
fn an_fmu_with_model_exchange_only_is_probed_where_it_can_be() {
    let dir = tempfile::tempdir().unwrap();
    for (folder, probe) in [("fmu", "model-exchange"), ("fmu3", "fmi3-model-exchange")] {
        let out = dir.path().join(format!("{folder}-me-only.fmu"));
        without_interface(&fmu(folder, "IgwoPidController.fmu"), "CoSimulation", &out);
        let report = run(&out, &[], 0);
        let rules: Vec<&str> = report.findings.iter().map(|f| f.rule.as_str()).collect();
        assert_eq!(rules, ["not-probed"], "{}", report.text());
        assert_eq!(report.findings[0].severity, Severity::Info);
        let message = &report.findings[0].message;
        assert!(!message.contains(probe), "{message}");
        assert!(message.contains("call-table") || message.contains("fmi3-partial-derivatives"));
    }
}
