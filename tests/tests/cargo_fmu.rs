//! `cargo fmu build`, run as a cargo subcommand on example crates, writes
//! the FMUs `mrf-tools bundle --examples` writes: the same zip layout and
//! the same modelDescription.xml (./test.sh bundles the examples first).

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn cargo() -> std::ffi::OsString {
    std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
}

/// Builds the `cargo-fmu` binary; returns its folder, to put on the PATH
/// so that `cargo fmu` finds it as cargo finds any subcommand.
fn cargo_fmu_dir(workspace: &Path) -> PathBuf {
    let status = Command::new(cargo())
        .current_dir(workspace)
        .args(["build", "-q", "-p", "cargo-fmu"])
        .status()
        .unwrap();
    assert!(status.success(), "cargo build -p cargo-fmu failed");
    mrf_tools::bundle::target_dir(workspace).join("debug")
}

/// The names of the files in the zip `fmu`, and the text of `entry`.
fn zip_names_and(fmu: &Path, entry: &str) -> (BTreeSet<String>, String) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let names = zip.file_names().map(str::to_owned).collect();
    let mut text = String::new();
    zip.by_name(entry)
        .unwrap_or_else(|_| panic!("{} has no {entry}", fmu.display()))
        .read_to_string(&mut text)
        .unwrap();
    (names, text)
}

#[test]
fn cargo_fmu_packs_the_examples_as_bundle_does() {
    let workspace = mrf_tools::bundle::workspace_root();
    let bin_dir = cargo_fmu_dir(&workspace);
    let out = tempfile::tempdir().unwrap();
    let path = std::env::var_os("PATH").unwrap_or_default();
    let path =
        std::env::join_paths(std::iter::once(bin_dir).chain(std::env::split_paths(&path))).unwrap();
    // --release: the profile of `bundle --examples`, whose build it reuses.
    let status = Command::new(cargo())
        .current_dir(&workspace)
        .env("PATH", path)
        .args([
            "fmu",
            "build",
            "-p",
            "example-dahlquist",
            "-p",
            "example-resource",
        ])
        .args(["--release", "--fmi", "all", "--out"])
        .arg(out.path())
        .status()
        .unwrap();
    assert!(status.success(), "cargo fmu build failed");
    let examples = mrf_tools::bundle::default_examples_dir();
    for (version, platform) in [("2.0", "linux64"), ("3.0", "x86_64-linux")] {
        for model in ["Dahlquist", "Resource"] {
            let fmu = out.path().join(version).join(format!("{model}.fmu"));
            let (names, xml) = zip_names_and(&fmu, "modelDescription.xml");
            let mut expected: BTreeSet<String> = [
                "modelDescription.xml".to_owned(),
                format!("binaries/{platform}/{model}.so"),
                "documentation/index.html".to_owned(),
            ]
            .into();
            if model == "Resource" {
                expected.insert("resources/y.txt".to_owned());
            }
            assert_eq!(names, expected, "{}", fmu.display());
            let bundled =
                integration_tests::current(examples.join(version).join(format!("{model}.fmu")));
            let (bundled_names, bundled_xml) = zip_names_and(&bundled, "modelDescription.xml");
            assert_eq!(names, bundled_names, "{model} {version}: other files");
            assert_eq!(xml, bundled_xml, "{model} {version}: another description");
        }
    }
    // The resource is the crate's file (the model's output is its first byte).
    let fmu = out.path().join("2.0/Resource.fmu");
    let (_, resource) = zip_names_and(&fmu, "resources/y.txt");
    let original =
        std::fs::read_to_string(workspace.join("examples/fmus/Resource/resources/y.txt")).unwrap();
    assert_eq!(resource, original);
}
