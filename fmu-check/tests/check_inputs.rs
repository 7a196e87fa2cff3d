//! What `fmu-check` (and `mrf-tools check`) says of what it is given that it
//! cannot probe: a folder (a mistake on the command line: one line, exit
//! status 2) and an FMU whose archive lacks the binary for this platform (a
//! finding of the report, in every output mode). These need no bundled FMU:
//! the archives are made here from the static rules' clean fixtures.

use fmu_check::check::EXIT_VIOLATIONS;
use fmu_check::check::{Report, Severity, EXIT_CHECKER_FAILURE, EXIT_CLEAN, EXIT_USAGE};
use std::io::Write;
use std::path::Path;
use std::process::Command;

fn exe() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_fmu-check"))
}

/// `fmu-check <args>` run in `dir`: (exit status, stdout, stderr).
fn fmu_check(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(exe())
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (
        out.status.code().unwrap_or(-1),
        text(&out.stdout),
        text(&out.stderr),
    )
}

/// The one line of stderr, which must be an `error:` line.
fn one_error_line(stderr: &str) -> &str {
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "not one line:\n{stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    lines[0]
}

/// Writes the archive `dir/name`: the clean fixture `fixture` as its
/// modelDescription.xml (model identifier `M`), and an empty file at each
/// of `files`.
fn write_fmu(dir: &Path, name: &str, fixture: &str, files: &[&str]) {
    let xml = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/static")
        .join(fixture);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(dir.join(name)).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(&std::fs::read(xml).unwrap()).unwrap();
    for file in files {
        zip.start_file(*file, options).unwrap();
    }
    zip.finish().unwrap();
}

/// `check target` (a folder): one line that says a folder is not what it
/// takes and which FMUs the folder holds, exit status 2, nothing on stdout;
/// not "not a zip archive: i/o error".
#[test]
fn a_folder_is_a_usage_error_that_lists_the_fmus_in_it() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target");
    std::fs::create_dir_all(target.join("fmu")).unwrap();
    std::fs::create_dir_all(target.join("fmu-examples/2.0")).unwrap();
    std::fs::create_dir_all(target.join("empty")).unwrap();
    write_fmu(&target.join("fmu"), "B.fmu", "clean.fmi2.xml", &[]);
    write_fmu(
        &target.join("fmu-examples/2.0"),
        "A.fmu",
        "clean.fmi2.xml",
        &[],
    );

    for args in [
        &["target"][..],
        &["--static-only", "target"],
        &["--json", "target"],
    ] {
        let (code, stdout, stderr) = fmu_check(dir.path(), args);
        assert_eq!(
            (code, stdout.as_str()),
            (i32::from(EXIT_USAGE), ""),
            "{stderr}"
        );
        assert_eq!(
            one_error_line(&stderr),
            "error: target is a folder: check takes .fmu files (or modelDescription.xml files); \
             it holds target/fmu/B.fmu, target/fmu-examples/2.0/A.fmu"
        );
    }
    let (code, _, stderr) = fmu_check(dir.path(), &["target/empty"]);
    assert_eq!(code, i32::from(EXIT_USAGE));
    assert!(
        one_error_line(&stderr).ends_with("it holds none, nor do its subfolders"),
        "{stderr}"
    );
    // An unpacked FMU: its description is what can be checked of it.
    let unpacked = dir.path().join("unpacked");
    std::fs::create_dir_all(&unpacked).unwrap();
    std::fs::write(unpacked.join("modelDescription.xml"), "<x/>").unwrap();
    let (code, _, stderr) = fmu_check(dir.path(), &["unpacked"]);
    assert_eq!(code, i32::from(EXIT_USAGE));
    assert!(
        one_error_line(&stderr)
            .ends_with("give the .fmu, or unpacked/modelDescription.xml with --static-only"),
        "{stderr}"
    );
}

/// An FMU whose binaries/ was taken out (no sources either): one violation
/// line naming the archive path looked for (FMI 2.0 2.3, FMI 3.0 2.5: at
/// least one implementation), in the text, in --json and with
/// --static-only; exit status 1 in all three.
#[test]
fn an_fmu_without_any_implementation_is_a_violation_in_every_mode() {
    let dir = tempfile::tempdir().unwrap();
    for (fixture, binary) in [
        ("clean.fmi2.xml", "binaries/linux64/M.so"),
        ("clean.fmi3.xml", "binaries/x86_64-linux/M.so"),
    ] {
        write_fmu(dir.path(), "M.fmu", fixture, &["documentation/index.html"]);
        let line =
            format!(
            "[archive/no-implementation] FMI {}: the FMU must be distributed with at least one \
             implementation, sources or a binary: M.fmu has no {binary}, no binary for any other \
             platform and no sources/: nothing in it can run",
            if fixture.contains("fmi3") { "3.0 2.5" } else { "2.0 2.3" }
        );
        for args in [&["M.fmu"][..], &["--static-only", "M.fmu"]] {
            let (code, stdout, stderr) = fmu_check(dir.path(), args);
            assert_eq!(code, i32::from(EXIT_VIOLATIONS), "{stdout}{stderr}");
            assert!(
                stdout.starts_with(&format!("VIOLATION {line}\n")),
                "{stdout}"
            );
            assert!(
                stdout.ends_with("M.fmu: 1 violations, 0 warnings (0 probes)\n"),
                "{stdout}"
            );
            assert!(
                !stderr.contains("/tmp") && !stderr.contains("fmu-check-"),
                "{stderr}"
            );
        }
        let (code, stdout, _) = fmu_check(dir.path(), &["--json", "M.fmu"]);
        assert_eq!(code, i32::from(EXIT_VIOLATIONS));
        let reports: Vec<Report> = serde_json::from_str(&stdout).unwrap();
        let finding = &reports[0].findings[..];
        assert_eq!(finding.len(), 1, "{stdout}");
        assert_eq!(
            (
                finding[0].severity,
                finding[0].probe.as_str(),
                reports[0].probes
            ),
            (Severity::Violation, "archive", 0)
        );
        assert!(finding[0].message.contains(binary), "{stdout}");
    }
}

/// A binary for another platform only, or sources only, is allowed: the
/// probes cannot run here, which a whole check reports as a checker failure
/// (exit status 3: no verdict) and --static-only, which needs no binary, as
/// a note (exit status 0).
#[test]
fn an_fmu_with_binaries_for_other_platforms_only_cannot_be_probed_here() {
    let dir = tempfile::tempdir().unwrap();
    write_fmu(
        dir.path(),
        "Win.fmu",
        "clean.fmi2.xml",
        &["binaries/win64/M.dll", "binaries/darwin64/M.dylib"],
    );
    let said =
        "Win.fmu has no binaries/linux64/M.so (it has binaries/darwin64/, binaries/win64/): \
                the checker loads Linux x86_64 binaries only and builds no sources";
    let (code, stdout, _) = fmu_check(dir.path(), &["Win.fmu"]);
    assert_eq!(code, i32::from(EXIT_CHECKER_FAILURE), "{stdout}");
    assert!(
        stdout.starts_with(&format!(
            "CHECKER FAILURE [archive/no-binary-for-this-platform] FMI 2.0 2.3: binaries for the \
             platforms the FMU supports: {said}, so no probe ran"
        )),
        "{stdout}"
    );
    let (code, stdout, _) = fmu_check(dir.path(), &["--json", "Win.fmu"]);
    assert_eq!(code, i32::from(EXIT_CHECKER_FAILURE));
    let reports: Vec<Report> = serde_json::from_str(&stdout).unwrap();
    assert_eq!(reports[0].checker_failures(), 1, "{stdout}");
    let (code, stdout, _) = fmu_check(dir.path(), &["--static-only", "Win.fmu"]);
    assert_eq!(code, i32::from(EXIT_CLEAN), "{stdout}");
    assert!(
        stdout.starts_with("INFO [archive/no-binary-for-this-platform]") && stdout.contains(said),
        "{stdout}"
    );

    write_fmu(
        dir.path(),
        "Src.fmu",
        "clean.fmi3.xml",
        &["sources/buildDescription.xml", "sources/m.c"],
    );
    let (code, stdout, _) = fmu_check(dir.path(), &["Src.fmu"]);
    assert_eq!(code, i32::from(EXIT_CHECKER_FAILURE), "{stdout}");
    assert!(
        stdout.contains("Src.fmu has no binaries/x86_64-linux/M.so (it has sources/)"),
        "{stdout}"
    );
}
