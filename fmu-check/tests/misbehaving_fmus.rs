//! The checker on small C FMUs that misbehave as FMUs of other exporters did:
//! each compiled here with `cc` from
//! tests/fixtures/misbehaving/misbehaving.c with one macro, packed with a
//! model description, and checked by the `fmu-check` binary. Each run must
//! end with a report (`--json`), and each finding must blame who broke the
//! rule: the FMU in a call the standard allows, robustness where the checker
//! made a call the standard does not allow.

use fmu_check::check::{Report, Severity};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SOURCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/misbehaving/misbehaving.c"
);

/// What the description offers besides the defaults.
struct Declared {
    co_simulation: bool,
    capabilities: &'static str,
}

const SOUND: Declared = Declared {
    co_simulation: true,
    capabilities: r#"canGetAndSetFMUstate="true" canSerializeFMUstate="true""#,
};

/// dx/dt = k (u - x), y = x (the C source's model), FMI 2.0.
fn model_description(declared: &Declared) -> String {
    let caps = declared.capabilities;
    let cs = if declared.co_simulation {
        format!(r#"<CoSimulation modelIdentifier="M" {caps}/>"#)
    } else {
        String::new()
    };
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{misbehaving}}" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="M" {caps}/>
  {cs}
  <DefaultExperiment stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="1" causality="local" variability="continuous"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed"><Real start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/></Outputs>
    <Derivatives><Unknown index="2" dependencies="1 3"/></Derivatives>
    <InitialUnknowns><Unknown index="2" dependencies="1 3 4"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

/// The FMU of the C source built with `-D<macro>` (none: the sound one).
fn build(dir: &Path, macro_: Option<&str>, declared: &Declared) -> PathBuf {
    let so = dir.join("M.so");
    let mut cc = Command::new("cc");
    cc.args(["-shared", "-fPIC", "-O0", "-o"])
        .arg(&so)
        .arg(SOURCE)
        .args(["-lm", "-lpthread"]);
    if let Some(m) = macro_ {
        cc.arg(format!("-D{m}"));
    }
    let status = cc.status().expect("cc runs");
    assert!(status.success(), "cc failed on {SOURCE}");
    let fmu = dir.join(format!("{}.fmu", macro_.unwrap_or("SOUND")));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(model_description(declared).as_bytes())
        .unwrap();
    zip.start_file("binaries/linux64/M.so", options).unwrap();
    zip.write_all(&std::fs::read(&so).unwrap()).unwrap();
    zip.finish().unwrap();
    fmu
}

/// `fmu-check --json EXTRA... FMU` (`--fuzz 0` unless EXTRA says otherwise), killed after `bound` (a run
/// that has not ended by then fails the test): its report and exit status.
fn check(fmu: &Path, extra: &[&str], bound: Duration) -> (Report, i32) {
    let fuzz: &[&str] = if extra.contains(&"--fuzz") {
        &[]
    } else {
        &["--fuzz", "0"]
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_fmu-check"))
        .arg("--json")
        .args(fuzz)
        .args(extra)
        .arg(fmu)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > bound {
            child.kill().unwrap();
            panic!(
                "fmu-check did not end within {bound:?} on {}",
                fmu.display()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let reports: Vec<Report> = serde_json::from_str(&stdout).unwrap_or_else(|e| {
        panic!(
            "no JSON report ({e}): stdout {stdout:?}, stderr {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    assert_eq!(reports.len(), 1);
    (
        reports.into_iter().next().unwrap(),
        out.status.code().unwrap_or(-1),
    )
}

fn with_rule<'a>(
    report: &'a Report,
    probe: &str,
    rule: &str,
) -> Vec<&'a fmu_check::check::Finding> {
    report
        .findings
        .iter()
        .filter(|f| f.probe == probe && f.rule == rule)
        .collect()
}

fn no_checker_failure(report: &Report) {
    let failures: Vec<_> = report
        .findings
        .iter()
        .filter(|f| f.severity == Severity::CheckerFailure)
        .collect();
    assert!(failures.is_empty(), "{}", report.text());
}

const BOUND: Duration = Duration::from_secs(300);

/// The fixture as written breaks no rule: what the other tests see is
/// what their macro changed.
#[test]
fn the_sound_fixture_has_no_violation() {
    let dir = tempfile::tempdir().unwrap();
    let (report, status) = check(&build(dir.path(), None, &SOUND), &[], BOUND);
    no_checker_failure(&report);
    assert_eq!(report.violations(), 0, "{}", report.text());
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 4.2.4: fmi2DoStep is allowed in stepComplete only; the checker
/// calls it in Instantiated, Initialization Mode and Terminated on purpose.
/// An FMU that never returns from it gets a warning naming the call, and the
/// report is still written, in bounded time (`--timeout 2`).
#[test]
fn a_do_step_that_never_returns_is_a_warning_and_the_report_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build(dir.path(), Some("HANG_IN_FORBIDDEN_DO_STEP"), &SOUND);
    let (report, status) = check(&fmu, &["--timeout", "2"], BOUND);
    let hangs = with_rule(&report, "call-table", "hang-after-forbidden-call");
    assert_eq!(hangs.len(), 3, "{}", report.text());
    for h in &hangs {
        assert_eq!(h.severity, Severity::Warning);
        assert!(h.message.contains("fmi2DoStep"), "{}", h.message);
    }
    // The cells after the hangs were judged: fmi2GetRealStatus comes later.
    assert!(
        report
            .findings
            .iter()
            .any(|f| f.message.contains("fmi2GetRealStatus")),
        "{}",
        report.text()
    );
    no_checker_failure(&report);
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 2.1.5: the FMU logs through the logger from any call; here from
/// every call, and in fmi2DoStep from a thread of its own. The check ends and
/// finds nothing the sound fixture does not.
#[test]
fn an_fmu_logging_from_calls_and_threads_is_checked_to_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build(dir.path(), Some("LOG_FROM_CALLS"), &SOUND);
    let (report, status) = check(&fmu, &["--fuzz", "50"], BOUND);
    // The fuzz probe ran: its sequences log from every call too.
    assert_eq!(report.probes, 10);
    no_checker_failure(&report);
    assert_eq!(report.violations(), 0, "{}", report.text());
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 2.1.5: the logger is called with the instance's own
/// componentEnvironment. One that keeps its first instance's, after that
/// instance is freed, must not hang the checker (today's importer locked a
/// mutex in the freed sink and never returned): the check ends, and what is
/// found is what the sound fixture gets.
#[test]
fn an_fmu_logging_with_a_stale_environment_is_checked_to_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build(dir.path(), Some("LOG_THROUGH_FIRST_INSTANCE"), &SOUND);
    let (report, status) = check(&fmu, &["--fuzz", "50"], BOUND);
    no_checker_failure(&report);
    assert_eq!(report.violations(), 0, "{}", report.text());
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 4.2.4: fmi2ExitInitializationMode is not allowed in Instantiated,
/// nor fmi2EnterInitializationMode in Terminated; the environment must not
/// call them (2.1). A crash in or after them is robustness (a warning), and
/// the call table goes on after the crash.
#[test]
fn a_crash_after_a_forbidden_call_is_a_warning_and_the_table_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = build(dir.path(), Some("SEGV_AFTER_FORBIDDEN_CALL"), &SOUND);
    let (report, status) = check(&fmu, &[], BOUND);
    let crashes = with_rule(&report, "call-table", "crash-after-forbidden-call");
    let calls: Vec<&str> = crashes
        .iter()
        .map(|f| {
            assert_eq!(f.severity, Severity::Warning);
            assert!(f.message.contains("SIGSEGV"), "{}", f.message);
            f.message.split(", which").next().unwrap()
        })
        .collect();
    assert_eq!(
        calls,
        [
            "after fmi2EnterInitializationMode in Terminated",
            "after fmi2ExitInitializationMode in Instantiated"
        ],
        "{}",
        report.text()
    );
    assert!(with_rule(&report, "call-table", "crash").is_empty());
    // What the cells before the first crash found is kept.
    assert!(
        report
            .findings
            .iter()
            .any(|f| f.rule == "accepts-forbidden-call"
                && f.message
                    .starts_with("fmi2SetupExperiment in state StepComplete")),
        "{}",
        report.text()
    );
    assert!(
        report
            .findings
            .iter()
            .any(|f| f.message.contains("fmi2GetRealStatus")),
        "the cells after the crashes were not judged: {}",
        report.text()
    );
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 4.3.1: canBeInstantiatedOnlyOncePerProcess binds the importer: the
/// FMU refuses a second instance in a process, and the checker never asks
/// for one (a child process per call-table cell; probes that need two
/// instances at once stop there, said in a note).
#[test]
fn an_fmu_instantiable_once_per_process_is_never_instantiated_twice_in_one() {
    let dir = tempfile::tempdir().unwrap();
    let declared = Declared {
        co_simulation: true,
        capabilities: r#"canBeInstantiatedOnlyOncePerProcess="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true""#,
    };
    let fmu = build(dir.path(), Some("ONCE_PER_PROCESS"), &declared);
    let (report, status) = check(&fmu, &[], BOUND);
    no_checker_failure(&report);
    assert_eq!(report.violations(), 0, "{}", report.text());
    assert!(
        !report
            .findings
            .iter()
            .any(|f| f.message.contains("once per process") && f.severity != Severity::Info),
        "{}",
        report.text()
    );
    assert_eq!(
        with_rule(&report, "instances", "once-per-process").len(),
        1,
        "{}",
        report.text()
    );
    // The call table was judged cell by cell.
    assert!(
        report.findings.iter().any(|f| f.probe == "call-table"),
        "{}",
        report.text()
    );
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 4.3.1: canHandleVariableCommunicationStepSize="false" binds the
/// importer to one step size. The output-derivatives probe compares order 1
/// with a difference over a short step only where the FMU allows another
/// step size; this FMU refuses one, and no probe may make it.
#[test]
fn a_fixed_step_fmu_is_stepped_with_one_step_size_only() {
    let dir = tempfile::tempdir().unwrap();
    let declared = Declared {
        co_simulation: true,
        capabilities: r#"canHandleVariableCommunicationStepSize="false" maxOutputDerivativeOrder="1" canGetAndSetFMUstate="true" canSerializeFMUstate="true""#,
    };
    let fmu = build(dir.path(), Some("FIXED_STEP_ONLY"), &declared);
    let (report, status) = check(&fmu, &[], BOUND);
    assert!(
        !report
            .findings
            .iter()
            .any(|f| f.message.contains("the step is fixed")),
        "{}",
        report.text()
    );
    no_checker_failure(&report);
    assert_eq!(report.violations(), 0, "{}", report.text());
    assert_eq!(status, 0, "{}", report.text());
}

/// FMI 2.0 2.1: every function is exported, also those a capability flag
/// says are not supported. Without the six FMU-state functions: a violation
/// listing them, and the other probes still run.
#[test]
fn missing_functions_are_a_violation_and_the_other_probes_run() {
    let dir = tempfile::tempdir().unwrap();
    let declared = Declared {
        co_simulation: true,
        capabilities: "",
    };
    let fmu = build(dir.path(), Some("WITHOUT_FMU_STATE"), &declared);
    let (report, status) = check(&fmu, &[], BOUND);
    let missing = with_rule(&report, "binary", "missing-functions");
    assert_eq!(missing.len(), 1, "{}", report.text());
    assert_eq!(missing[0].severity, Severity::Violation);
    for f in [
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
    ] {
        assert!(missing[0].message.contains(f), "{}", missing[0].message);
    }
    // The call table ran (its cells of the other functions judged).
    assert!(
        report.findings.iter().any(|f| f.probe == "call-table"),
        "{}",
        report.text()
    );
    assert_eq!(report.violations(), 1, "{}", report.text());
    no_checker_failure(&report);
    assert_eq!(status, 1);
}

/// FMI 2.0 2.1 and 2.3: a binary exports the common functions and those of
/// the interfaces its FMU offers. A Model Exchange FMU without the
/// Co-Simulation functions (as Dymola exports them) lacks nothing: the
/// checker called the nine missing, a false violation.
#[test]
fn a_model_exchange_fmu_needs_no_co_simulation_function() {
    let dir = tempfile::tempdir().unwrap();
    let declared = Declared {
        co_simulation: false,
        capabilities: "",
    };
    let fmu = build(
        dir.path(),
        Some("WITHOUT_CO_SIMULATION_FUNCTIONS"),
        &declared,
    );
    let (report, status) = check(&fmu, &[], BOUND);
    assert!(
        with_rule(&report, "binary", "missing-functions").is_empty(),
        "{}",
        report.text()
    );
    assert_eq!(report.violations(), 0, "{}", report.text());
    no_checker_failure(&report);
    assert_eq!(status, 0);
    // The same binary declared as Co-Simulation too lacks them.
    let declared = Declared {
        co_simulation: true,
        capabilities: "",
    };
    let fmu = build(
        dir.path(),
        Some("WITHOUT_CO_SIMULATION_FUNCTIONS"),
        &declared,
    );
    let (report, _) = check(&fmu, &[], BOUND);
    let missing = with_rule(&report, "binary", "missing-functions");
    assert_eq!(missing.len(), 1, "{}", report.text());
    assert!(
        missing[0].message.contains("fmi2DoStep"),
        "{}",
        missing[0].message
    );
}

/// FMI 2.0 2.1.3: fmi2Error is the FMU's answer where it cannot compute;
/// dx/dt = sqrt(u) - x refuses u < 0, which a central difference at u = 0
/// reaches. A note, never a checker failure; the FMU's message kept.
#[test]
fn a_correct_refusal_at_a_perturbed_point_is_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let declared = Declared {
        co_simulation: false,
        capabilities: "",
    };
    let fmu = build(dir.path(), Some("NAN_DERIVATIVE"), &declared);
    let (report, status) = check(&fmu, &[], BOUND);
    no_checker_failure(&report);
    let refused = with_rule(&report, "model-exchange", "perturbed-point-refused");
    assert_eq!(refused.len(), 1, "{}", report.text());
    assert_eq!(refused[0].severity, Severity::Info);
    assert!(
        refused[0].message.contains("sqrt(u)"),
        "{}",
        refused[0].message
    );
    assert_eq!(status, 0, "{}", report.text());
}

/// An FMU whose binary does not load is one error line (exit status 1);
/// the FMUs given after it still get their reports.
#[test]
fn an_fmu_that_cannot_be_read_leaves_the_others_their_reports() {
    let dir = tempfile::tempdir().unwrap();
    let sound = build(dir.path(), None, &SOUND);
    let junk = dir.path().join("junk.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&junk).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(model_description(&SOUND).as_bytes()).unwrap();
    zip.start_file("binaries/linux64/M.so", options).unwrap();
    zip.write_all(b"not an ELF file").unwrap();
    zip.finish().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_fmu-check"))
        .args(["--json", "--fuzz", "0"])
        .arg(&junk)
        .arg(&sound)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot load binaries/linux64/M.so"),
        "{stderr}"
    );
    let reports: Vec<Report> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(reports.len(), 1);
    assert_eq!(Path::new(&reports[0].fmu), sound);
}
