//! A crate that cannot be an FMU gets one clear error line and a failing
//! exit code, and no `.fmu` is written.

use std::path::Path;
use std::process::{Command, Output};

/// Writes a one-file crate `name` (its own workspace) into `dir`.
fn write_crate(dir: &Path, name: &str, lib_section: &str, source: &str) {
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n{lib_section}\n[workspace]\n"
        ),
    )
    .unwrap();
    std::fs::write(dir.join("src/lib.rs"), source).unwrap();
}

/// `cargo-fmu fmu build <args>` on the crate in `dir`, its output into `dir/out`.
fn cargo_fmu(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cargo-fmu"))
        .current_dir(dir)
        .args(["fmu", "build", "--out"])
        .arg(dir.join("out"))
        .args(args)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .output()
        .unwrap()
}

/// The lines of stderr that are errors: exactly one, which is returned.
fn the_error_line(out: &Output) -> String {
    assert!(!out.status.success(), "exit code 0: {out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(errors.len(), 1, "not one error line:\n{stderr}");
    errors[0].to_owned()
}

#[test]
fn a_crate_that_is_no_cdylib_is_refused_before_building() {
    let dir = tempfile::tempdir().unwrap();
    write_crate(dir.path(), "plain-lib", "", "pub fn f() {}\n");
    let out = cargo_fmu(dir.path(), &[]);
    let error = the_error_line(&out);
    assert_eq!(
        error,
        "error: plain-lib builds no cdylib, so it cannot be an FMU: give its Cargo.toml `[lib] crate-type = [\"cdylib\"]`"
    );
    assert!(!dir.path().join("target").exists(), "it built anyway");
    assert!(!dir.path().join("out").exists());
}

#[test]
fn a_cdylib_without_the_export_layers_symbols_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    write_crate(
        dir.path(),
        "not-an-fmu",
        "[lib]\ncrate-type = [\"cdylib\"]\n",
        "#[no_mangle]\npub extern \"C\" fn answer() -> i32 { 42 }\n",
    );
    let out = cargo_fmu(dir.path(), &["-p", "not-an-fmu"]);
    let error = the_error_line(&out);
    assert!(
        error.starts_with("error: ")
            && error.contains("libnot_an_fmu.so does not export fmu_export_model_identifier")
            && error.ends_with("is it an FMU made with fmu-export's export_fmu!?"),
        "{error}"
    );
    assert!(!dir.path().join("out/2.0/not-an-fmu.fmu").exists());
}

#[test]
fn an_unknown_package_in_a_workspace_without_fmu_crates_says_so() {
    let dir = tempfile::tempdir().unwrap();
    write_crate(dir.path(), "some-crate", "", "\n");
    let out = cargo_fmu(dir.path(), &["-p", "other"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let error = the_error_line(&out);
    assert!(
        error.starts_with("error: no package \"other\" in the workspace ")
            && error
                .ends_with(", and none of its packages is a cdylib on fmu-export, which an FMU is"),
        "{error}"
    );
}

/// Writes a member crate `name` of a workspace at `dir/name`, a cdylib or a
/// plain library, depending on fmu-export (this repository's, by path) or not.
fn write_member(dir: &Path, name: &str, cdylib: bool, on_export_layer: bool) {
    let export_layer = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fmu-export");
    let lib = if cdylib {
        "[lib]\ncrate-type = [\"cdylib\"]\n"
    } else {
        ""
    };
    let dependency = if on_export_layer {
        format!(
            "fmu-export = {{ path = {:?} }}\n",
            export_layer.display().to_string()
        )
    } else {
        String::new()
    };
    let member = dir.join(name);
    std::fs::create_dir_all(member.join("src")).unwrap();
    std::fs::write(
        member.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n{lib}\n[dependencies]\n{dependency}"
        ),
    )
    .unwrap();
    std::fs::write(member.join("src/lib.rs"), "\n").unwrap();
}

/// Of a workspace's packages, only those that can be FMUs (cdylibs on
/// fmu-export) are offered for a `-p` that names none of them: not the
/// libraries on fmu-export, nor the cdylibs without it (a Python extension).
#[test]
fn an_unknown_package_is_named_with_the_packages_that_can_be_fmus() {
    let dir = tempfile::tempdir().unwrap();
    write_member(dir.path(), "model-b", true, true);
    write_member(dir.path(), "model-a", true, true);
    write_member(dir.path(), "helper-lib", false, true);
    write_member(dir.path(), "python-extension", true, false);
    std::fs::write(
        dir.path().join("Cargo.toml"),
        "[workspace]\nresolver = \"2\"\nmembers = [\"model-b\", \"model-a\", \"helper-lib\", \"python-extension\"]\n",
    )
    .unwrap();
    let out = cargo_fmu(dir.path(), &["-p", "nosuch"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let error = the_error_line(&out);
    assert!(
        error.starts_with("error: no package \"nosuch\" in the workspace ")
            && error.ends_with(
                " (its packages that can be FMUs, cdylibs on fmu-export: model-a, model-b)"
            ),
        "{error}"
    );
    assert!(!dir.path().join("target").exists(), "it built anyway");
}

#[test]
fn a_target_fmi_names_no_platform_for_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    write_crate(
        dir.path(),
        "web-model",
        "[lib]\ncrate-type = [\"cdylib\"]\n",
        "\n",
    );
    let out = cargo_fmu(dir.path(), &["--target", "wasm32-unknown-unknown"]);
    let error = the_error_line(&out);
    assert_eq!(
        error,
        "error: target \"wasm32-unknown-unknown\" is none of the systems FMI names (Linux, Windows, macOS)"
    );
}
