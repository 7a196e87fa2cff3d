//! Bad input, each through the built binary: refused with one
//! line on stderr and exit status 2 before any work, the line saying what is
//! wrong and whose it is, and nothing written or overwritten. The FMU cases
//! need `target/fmu` and `target/fmu3` (./test.sh bundles both).

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "common/refusal.rs"]
mod refusal;
use refusal::{mrf_tools, refused, s, snapshot, usage_error};

mod common;

/// A bundled FMU's path as an argument.
fn fmu(dir: &str, name: &str) -> String {
    common::fmu(dir, name).display().to_string()
}

#[test]
fn a_setpoint_step_outside_the_run_or_too_few_steps_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("simulate.csv");
    // Was `ITAE = NaN` with exit status 0.
    usage_error(
        &["simulate", "--step-time", "6", "--output", s(&csv)],
        &["--step-time 6", "before --stop-time 5 s"],
    );
    usage_error(
        &["simulate", "--step-time", "-1", "--output", s(&csv)],
        &["--step-time -1", "at 0 s or later"],
    );
    // Was "2 samples" and Mp 13627 %.
    usage_error(
        &["simulate", "--step", "10", "--output", s(&csv)],
        &[
            "--step 10",
            "at least 10 communication steps",
            "--step 0.5 or less",
        ],
    );
    usage_error(
        &[
            "simulate",
            "--step-time",
            "4.99",
            "--step",
            "0.01",
            "--output",
            s(&csv),
        ],
        &["--step 0.01", "use --step 0.001"],
    );
    usage_error(
        &["tune", "--step", "1", "--out", s(&dir.path().join("tune"))],
        &["--step 1", "--step 0.5 or less"],
    );
    assert!(
        snapshot(dir.path()).is_empty(),
        "{:?}",
        snapshot(dir.path())
    );
    // Ten steps is the least that is run.
    let out = mrf_tools(&["simulate", "--stop-time", "0.001", "--output", s(&csv)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("(11 samples)"));
}

#[test]
fn zero_seeds_or_points_are_refused_in_the_commands_own_words_and_overwrite_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("table3.md"), "reproduce's table").unwrap();
    let before = snapshot(dir.path());
    // Each advised `reproduce --tuning-seeds 0`, which has nothing to do with
    // the command given.
    for (args, says) in [
        (
            &["functions", "--seeds", "0"][..],
            "0 would run no optimizer",
        ),
        (&["tune-study", "--seeds", "0"], "0 would tune nothing"),
        (
            &["sweep", "--grid", "0"],
            "1 holds each range at its low end",
        ),
        (
            &["sweep", "--monte-carlo", "0"],
            "for a grid, leave --monte-carlo out",
        ),
    ] {
        let args = [args, &["--out", s(dir.path())]].concat();
        let line = usage_error(&args, &[args[1], "must be at least 1", says]);
        assert!(!line.contains("reproduce"), "{line}");
    }
    assert_eq!(snapshot(dir.path()), before);
}

/// `bundle --platforms bogus` was exit status 1, after making the output
/// folders.
#[test]
fn bundle_refuses_an_unknown_platform_before_making_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fmu");
    usage_error(
        &[
            "bundle",
            "--platforms",
            "x86_64-linux,bogus",
            "--out",
            s(&out),
        ],
        &[
            "--platforms bogus: unknown platform \"bogus\"",
            "x86_64-windows",
        ],
    );
    assert!(
        snapshot(dir.path()).is_empty(),
        "{:?}",
        snapshot(dir.path())
    );
}

#[test]
fn a_sweep_refuses_a_range_upside_down_and_a_grid_too_large() {
    usage_error(
        &["sweep", "--kd", "200", "100"],
        &["--kd 200 100: give one finite number, or two with the low one first"],
    );
    usage_error(
        &[
            "sweep",
            "--grid",
            "100",
            "--ki",
            "0",
            "1",
            "--g2-gain",
            "0.5",
            "2",
        ],
        &["more than 1000000 points"],
    );
}

#[test]
fn a_parameter_of_the_other_fmu_is_told_where_it_belongs() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("simulate.csv");
    usage_error(
        &["simulate", "--plant-param", "kp=3", "--output", s(&csv)],
        &[
            "--plant-param kp=3",
            "MrfBearingPlant has no variable \"kp\"",
            "did you mean `Kp` of IgwoPidController (--controller-param Kp=3)?",
        ],
    );
    usage_error(
        &[
            "simulate",
            "--controller-param",
            "speed=100",
            "--output",
            s(&csv),
        ],
        &[
            "IgwoPidController has no variable \"speed\"",
            "`speed` of MrfBearingPlant (--plant-param speed=100)",
        ],
    );
    usage_error(
        &[
            "simulate",
            "--plant-param",
            "rotor_y=1",
            "--output",
            s(&csv),
        ],
        &["rotor_y is an output, not a parameter or an input"],
    );
    // The limits of the model description, before the run (Table 1's
    // bearing: bearing.diameter is declared in [1e-4, 10] m).
    usage_error(
        &[
            "simulate",
            "--plant-param",
            "bearing.diameter=20",
            "--output",
            s(&csv),
        ],
        &["--plant-param bearing.diameter=20: 20 is outside the range of bearing.diameter, [0.0001, 10] m"],
    );
    // The tuner has no --controller-param: the gains are what it tunes.
    let line = usage_error(
        &[
            "tune",
            "--backend",
            "fmu",
            "--plant-param",
            "Kd=1",
            "--out",
            s(&dir.path().join("t")),
        ],
        &["`Kd` of IgwoPidController"],
    );
    assert!(!line.contains("--controller-param"), "{line}");
    assert!(
        snapshot(dir.path()).is_empty(),
        "{:?}",
        snapshot(dir.path())
    );
}

#[test]
fn check_refuses_unknown_start_and_each_names_before_probing() {
    let (plant, controller) = (
        fmu("fmu", "MrfBearingPlant.fmu"),
        fmu("fmu", "IgwoPidController.fmu"),
    );
    let plant3 = fmu("fmu3", "MrfBearingPlant.fmu");
    // Was 9 probe-failed VIOLATIONs of the FMU.
    usage_error(
        &["check", &plant, "--start", "gain=3"],
        &["--start gain=3", "MrfBearingPlant has no variable \"gain\""],
    );
    usage_error(
        &["check", &plant3, "--start", "modl=linearized"],
        &["did you mean `model`?"],
    );
    usage_error(
        &["check", &plant, &controller, "--start", "kp=3"],
        &[
            "neither MrfBearingPlant nor IgwoPidController has a variable \"kp\"",
            "`Kp` of IgwoPidController",
        ],
    );
    usage_error(
        &["check", &plant, "--start", "model=foo"],
        &["--start model", "\"foo\"", "transfer_function"],
    );
    // Were ignored with exit status 0.
    usage_error(
        &["check", &plant, "--each", "modell"],
        &["--each modell", "did you mean `model`?"],
    );
    usage_error(
        &["check", &controller, &plant3, "--each", "Kp"],
        &[
            "--each Kp",
            "Real parameter, not an enumeration parameter",
            "here: model",
        ],
    );
}

#[test]
fn an_output_folder_that_cannot_be_written_is_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "keep").unwrap();
    let under_file = file.join("out");
    // `tune` failed with "File exists (os error 17)", without the path, after
    // the whole tuning (the empty stdout shows no tuning ran).
    for (command, option) in [
        ("tune", "--out"),
        ("tune-study", "--out"),
        ("sweep", "--out"),
        ("functions", "--out"),
        ("orbit", "--out"),
        ("load-curve", "--out"),
        ("reproduce", "--out"),
    ] {
        usage_error(
            &[command, option, s(&file)],
            &[&format!(
                "{option} {}: cannot write into this folder",
                file.display()
            )],
        );
    }
    usage_error(
        &["tune", "--out", s(&under_file)],
        &[&under_file.display().to_string(), "Not a directory"],
    );
    usage_error(
        &["simulate", "--output", s(dir.path())],
        &["--output", "is a folder"],
    );
    // bundle, before compiling: the FMI 3.0 folder follows --out (<DIR>3).
    let fmu_dir = dir.path().join("fmu");
    let fmu3_file = dir.path().join("fmu3");
    std::fs::write(&fmu3_file, "keep").unwrap();
    usage_error(
        &["bundle", "--out", s(&fmu_dir)],
        &[&format!("--out3 {}: cannot write", fmu3_file.display())],
    );
    usage_error(
        &["bundle", "--out", s(&fmu_dir), "--out3", s(&file)],
        &[&format!("--out3 {}", file.display())],
    );
    assert_eq!(std::fs::read(&file).unwrap(), b"keep");
    assert_eq!(std::fs::read(&fmu3_file).unwrap(), b"keep");
}

/// Was exit status 1.
#[test]
fn fuzz_refuses_presets_for_fmi3_as_a_usage_error() {
    usage_error(
        &["fuzz", "--fmi-version", "3", "--preset", "model=nonlinear"],
        &["--preset is for the FMI 2.0 fuzzer"],
    );
}

/// A copy of the plant FMU with modelDescription.xml changed by `edit`
/// (`None`: left out).
fn plant_with_description(dir: &Path, edit: impl Fn(&str) -> Option<String>) -> PathBuf {
    use std::io::{Read, Write};
    let source = fmu("fmu", "MrfBearingPlant.fmu");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(source).unwrap()).unwrap();
    let path = dir.join("MrfBearingPlant.fmu");
    let mut out = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().to_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        let bytes = if name == "modelDescription.xml" {
            match edit(&String::from_utf8(bytes).unwrap()) {
                Some(xml) => xml.into_bytes(),
                None => continue,
            }
        } else {
            bytes
        };
        out.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
    std::fs::copy(
        fmu("fmu", "IgwoPidController.fmu"),
        dir.join("IgwoPidController.fmu"),
    )
    .unwrap();
    path
}

#[test]
fn a_broken_model_description_is_one_message_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let line_of_end = std::cell::Cell::new(0);
    let corrupt = plant_with_description(dir.path(), |xml| {
        let at = xml.find("</ModelVariables>").unwrap();
        line_of_end.set(xml[..at].lines().count());
        Some(xml.replacen("</ModelVariables>", "</ModelVariable>", 1))
    });
    let place = format!(
        "{}: modelDescription.xml line {}, column 3: ill-formed document",
        corrupt.display(),
        line_of_end.get()
    );
    // It printed the parser's message twice, without a line number.
    for args in [
        vec!["check", s(&corrupt)],
        vec!["simulate", "--fmu-dir", s(dir.path())],
    ] {
        let line = refused(&args, 1, &[&place, "</ModelVariable>"]);
        assert_eq!(line.matches("expected").count(), 1, "{line}");
    }
    let missing = plant_with_description(dir.path(), |_| None);
    // It said "specified file not found in archive", without the name.
    refused(
        &["check", s(&missing)],
        1,
        &[&format!(
            "{} has no modelDescription.xml",
            missing.display()
        )],
    );
}

/// Ctrl-C (and SIGTERM) used to leave each unpacked FMU (2 MB) in the
/// temporary folder.
#[test]
fn an_interrupted_run_removes_the_unpacked_fmus() {
    for signal in ["-INT", "-TERM"] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let mut child = Command::new(env!("CARGO_BIN_EXE_mrf-tools"))
            .args([
                "tune",
                "--backend",
                "fmu",
                "--iterations",
                "100000",
                "--out",
            ])
            .arg(&out)
            .env("TMPDIR", tmp.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until both FMUs are unpacked (the tuning then runs for minutes).
        let unpacked = || {
            std::fs::read_dir(tmp.path())
                .unwrap()
                .filter_map(|e| e.ok())
                .filter(|e| e.file_name().to_string_lossy().starts_with("fmu-check-"))
                .flat_map(|root| std::fs::read_dir(root.path()).into_iter().flatten())
                .count()
        };
        let start = std::time::Instant::now();
        while unpacked() < 2 {
            assert!(
                start.elapsed().as_secs() < 60,
                "the FMUs were never unpacked"
            );
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {status}");
        let left: Vec<_> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|name| name != "out")
            .collect();
        assert!(left.is_empty(), "{signal} left {left:?}");
        // At most the output folder, made before the work, and empty.
        assert!(!out.exists() || snapshot(&out).is_empty(), "{signal}");
    }
}
