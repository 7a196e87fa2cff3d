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
fn an_unknown_package_is_named_with_the_workspaces_packages() {
    let dir = tempfile::tempdir().unwrap();
    write_crate(dir.path(), "some-crate", "", "\n");
    let out = cargo_fmu(dir.path(), &["-p", "other"]);
    let error = the_error_line(&out);
    assert!(
        error.starts_with("error: no package \"other\" in the workspace ")
            && error.ends_with("(its packages: some-crate)"),
        "{error}"
    );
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
