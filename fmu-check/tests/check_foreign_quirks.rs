//! No false verdict on other exporters' FMUs. `tests/fixtures/quirks/`
//! is an honest FMI 2.0 FMU in plain C (built here with the system's `cc`)
//! that behaves where the checker misjudged Dymola's, OpenModelica's, Hopsan's
//! and others' FMUs: no String variable and String calls of none refused, a
//! directional derivative of no unknown refused, an initial unknown solved by
//! an iteration resumed from its last solution, an over-declared
//! feedthrough, an output that is a state and lists itself. Each test names
//! the clause it relies on.

use fmu_check::check::{check, CheckOptions, Finding, Report, Severity};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn exe() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_fmu-check"))
}

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/quirks")
}

/// The fixture's binary, compiled once for all tests.
fn binary() -> &'static Path {
    static BINARY: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, path) = BINARY.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let so = dir.path().join("Quirks.so");
        let out = Command::new("cc")
            .args(["-shared", "-fPIC", "-O1", "-o"])
            .arg(&so)
            .arg(fixture_dir().join("quirks.c"))
            .arg("-lm")
            .output()
            .expect("a C compiler, cc");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (dir, so)
    });
    path
}

/// The FMU with its model description (`edit` applied to it).
fn fmu_with(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let xml = std::fs::read_to_string(fixture_dir().join("modelDescription.xml")).unwrap();
    let path = dir.join("Quirks.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(edit(xml).as_bytes()).unwrap();
    zip.start_file(
        "binaries/linux64/Quirks.so",
        options.unix_permissions(0o755),
    )
    .unwrap();
    zip.write_all(&std::fs::read(binary()).unwrap()).unwrap();
    zip.finish().unwrap();
    path
}

fn checked(edit: impl Fn(String) -> String) -> Report {
    let dir = tempfile::tempdir().unwrap();
    let options = CheckOptions {
        starts: vec![],
        fuzz_sequences: 0,
        seed: 1,
        ..Default::default()
    };
    check(exe(), &fmu_with(dir.path(), edit), &options).unwrap()
}

fn report() -> &'static Report {
    static REPORT: OnceLock<Report> = OnceLock::new();
    REPORT.get_or_init(|| checked(|xml| xml))
}

fn of_rule<'r>(report: &'r Report, rule: &str) -> Vec<&'r Finding> {
    report.findings.iter().filter(|f| f.rule == rule).collect()
}

/// The fixture breaks no rule of the standard: no violation at all (its
/// warnings are its acceptance of calls the table forbids, which it does).
#[test]
fn the_quirks_fmu_gets_no_violation() {
    let report = report();
    assert_eq!(report.violations(), 0, "{}", report.text());
}

/// FMI 2.0 3.2.3 (InitialUnknowns: z lists k only). z is solved to 1e-7 by
/// an iteration resumed from its last solution, so after k is perturbed and
/// restored it is not z's first value to the bit. Each known is compared
/// against a reading just before its own perturbation, so w, on which z
/// does not depend, is not blamed for k's restore.
#[test]
fn a_value_left_by_the_previous_known_is_not_blamed_on_the_next() {
    let report = report();
    let initial = of_rule(report, "undeclared-initial-dependency");
    assert!(initial.is_empty(), "{}", report.text());
}

/// The same probe still finds a dependency that is not declared: with k
/// taken out of z's InitialUnknowns entry, z moving with k is a violation
/// naming k (and only k).
#[test]
fn an_undeclared_initial_dependency_is_still_found() {
    let report = checked(|xml| {
        xml.replace(
            r#"<Unknown index="7" dependencies="3"/>"#,
            r#"<Unknown index="7" dependencies=""/>"#,
        )
    });
    let initial = of_rule(&report, "undeclared-initial-dependency");
    let [f] = initial.as_slice() else {
        panic!("{}", report.text())
    };
    assert_eq!(f.severity, Severity::Violation);
    assert!(
        f.message
            .starts_with("the initial value of z changes with k "),
        "{}",
        f.message
    );
}

/// FMI 2.0 4.2.4 allows fmi2GetString and fmi2SetString in these states for
/// the variables of its notes, and 2.1.9 fmi2GetDirectionalDerivative for
/// the unknowns and knowns of ModelStructure. The fixture has no String
/// variable and refuses a call of none; the directional derivative is
/// called with an unknown and a known and answered. No cell the probe
/// shaped without a variable is judged: the String cells are notes, not
/// probed.
#[test]
fn calls_the_probe_shaped_of_no_variable_are_not_judged() {
    let report = report();
    assert!(
        of_rule(report, "refuses-allowed-call").is_empty(),
        "{}",
        report.text()
    );
    let not_probed = of_rule(report, "not-probed");
    let functions: Vec<&str> = not_probed
        .iter()
        .map(|f| f.message.split(' ').next().unwrap())
        .collect();
    assert_eq!(
        functions,
        ["fmi2GetString", "fmi2SetString"],
        "{}",
        report.text()
    );
    assert!(not_probed
        .iter()
        .all(|f| f.severity == Severity::Info && f.message.contains("nvr = 0")));
}

/// The fixture as a Co-Simulation FMU only.
fn co_simulation_only(xml: String) -> String {
    let me = r#"<ModelExchange modelIdentifier="Quirks" providesDirectionalDerivative="true"/>"#;
    assert!(xml.contains(me));
    xml.replace(me, "")
}

/// FMI 2.0 3.2.3 lets an FMU declare more dependencies than it has; a
/// declared feedthrough y on w that moves nothing at either probed point is
/// a warning with the evidence (masters would see an algebraic loop), never
/// a violation; y's real dependency on u gets none. Co-Simulation only: an
/// FMU with Model Exchange too has one ModelStructure for both, and the
/// Co-Simulation probe's points say nothing of Model Exchange's equations.
#[test]
fn a_declared_dependency_without_effect_is_a_warning_with_the_evidence() {
    assert!(of_rule(report(), "declared-dependency-without-effect").is_empty());
    let report = checked(co_simulation_only);
    let found = of_rule(&report, "declared-dependency-without-effect");
    let [f] = found.as_slice() else {
        panic!("{}", report.text())
    };
    assert_eq!(f.severity, Severity::Warning);
    assert!(f.message.starts_with("y declares a dependency on w, which had no effect at either probed point: after 3 steps w set from "), "{}", f.message);
    assert!(
        f.message.contains("fmi2GetDirectionalDerivative 0"),
        "{}",
        f.message
    );
    // Without the over-declared w, nothing is said.
    let honest = checked(|xml| {
        co_simulation_only(xml).replace(
            r#"<Unknown index="2" dependencies="1 4 5"/>"#,
            r#"<Unknown index="2" dependencies="1 5"/>"#,
        )
    });
    assert!(
        of_rule(&honest, "declared-dependency-without-effect").is_empty(),
        "{}",
        honest.text()
    );
}

/// x is an output and a state whose Outputs entry lists x itself (index 5):
/// the note of FMI 2.0 3.2.3's open question says so, and does not say the
/// entry leaves it out.
#[test]
fn the_note_on_an_output_that_is_a_state_says_whether_it_is_listed() {
    let report = report();
    let notes = of_rule(report, "output-is-state");
    let [f] = notes.as_slice() else {
        panic!("{}", report.text())
    };
    assert!(
        f.message.contains("; its Outputs dependencies list it."),
        "{}",
        f.message
    );
    assert!(!f.message.contains("do not list"), "{}", f.message);
}
