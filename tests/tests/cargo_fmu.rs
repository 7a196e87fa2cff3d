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
    // The dev profile: the tests' build of the export layer serves it.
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
            "-p",
            "example-state-space",
        ])
        .args(["--fmi", "all", "--out"])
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
    // StateSpace's manifest says fmi-versions = ["3.0"]: no FMI 2.0 FMU of
    // it, though `--fmi all` asked for both.
    assert!(!out.path().join("2.0/StateSpace.fmu").exists());
    let (_, xml) = zip_names_and(
        &out.path().join("3.0/StateSpace.fmu"),
        "modelDescription.xml",
    );
    assert!(xml.contains("fmiVersion=\"3.0\""));
    // The resource is the crate's file (the model's output is its first byte).
    let fmu = out.path().join("2.0/Resource.fmu");
    let (_, resource) = zip_names_and(&fmu, "resources/y.txt");
    let original =
        std::fs::read_to_string(workspace.join("examples/fmus/Resource/resources/y.txt")).unwrap();
    assert_eq!(resource, original);
}

/// A stranger's crate: its own workspace outside this one, depending on
/// fmu-export by path, with a `resources/` folder, packed by running the
/// `cargo-fmu` binary directly in its folder (no -p: the crate of the folder).
#[test]
fn cargo_fmu_packs_a_crate_of_another_workspace() {
    let workspace = mrf_tools::bundle::workspace_root();
    let bin_dir = cargo_fmu_dir(&workspace);
    let scratch = tempfile::tempdir().unwrap();
    let model = scratch.path().join("my-model");
    std::fs::create_dir_all(model.join("src")).unwrap();
    std::fs::create_dir_all(model.join("resources/tables")).unwrap();
    let manifest = format!(
        "[package]\nname = \"my-model\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\n\
         [lib]\ncrate-type = [\"cdylib\"]\n\n[dependencies]\nfmu-export = {{ path = {:?} }}\n\n[workspace]\n",
        workspace.join("fmu-export")
    );
    std::fs::write(model.join("Cargo.toml"), manifest).unwrap();
    // The same model as the example, so that its description must be the example's.
    std::fs::copy(
        workspace.join("examples/fmus/Dahlquist/src/lib.rs"),
        model.join("src/lib.rs"),
    )
    .unwrap();
    std::fs::write(model.join("resources/tables/k.csv"), "k\n1\n").unwrap();
    // This workspace's lock file and target directory: the same dependency
    // versions, already compiled, and no network.
    std::fs::copy(workspace.join("Cargo.lock"), model.join("Cargo.lock")).unwrap();
    let out = scratch.path().join("out");
    let status = Command::new(bin_dir.join("cargo-fmu"))
        .current_dir(&model)
        .env(
            "CARGO_TARGET_DIR",
            mrf_tools::bundle::target_dir(&workspace),
        )
        .env("CARGO_NET_OFFLINE", "true")
        .args(["build", "--fmi", "2.0", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success(), "cargo-fmu build failed");
    let fmu = out.join("2.0/Dahlquist.fmu");
    let (names, xml) = zip_names_and(&fmu, "modelDescription.xml");
    let expected: BTreeSet<String> = [
        "modelDescription.xml",
        "binaries/linux64/Dahlquist.so",
        "documentation/index.html",
        "resources/tables/k.csv",
    ]
    .map(str::to_owned)
    .into();
    assert_eq!(names, expected);
    assert!(!out.join("3.0").exists(), "--fmi 2.0 wrote FMI 3.0 too");
    let bundled = integration_tests::current(
        mrf_tools::bundle::default_examples_dir().join("2.0/Dahlquist.fmu"),
    );
    let (_, bundled_xml) = zip_names_and(&bundled, "modelDescription.xml");
    assert_eq!(xml, bundled_xml);
}
