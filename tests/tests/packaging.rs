//! The toolkit crates and the checker (`fmu-check`) can be published:
//! `cargo package` accepts them (the manifest checks, and each crate
//! compiled alone from its `.crate` file, the local crates standing in for
//! crates.io), and what it packs is what a stranger who depends on them
//! needs: the README, the license, and dependencies on each other by version
//! rather than by path.

use std::path::Path;
use std::process::Command;

/// The crates a user of the toolkit depends on, and whether each has a
/// README (its `readme` field and the file in the package).
const TOOLKIT: [(&str, bool); 5] = [
    ("fmu-ffi", true),
    ("model-description", true),
    ("fmu-export", true),
    ("fmu-check", true),
    ("cargo-fmu", true),
];

/// Runs `cargo package` on the toolkit into `target_dir` (verification
/// builds there too, so the workspace's own build is not disturbed).
/// Offline: the dependencies are in the local cache from the workspace's
/// own build, and the result must not depend on the network.
fn package(workspace: &Path, target_dir: &Path) {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(workspace)
        .args(["package", "--offline", "--allow-dirty", "--target-dir"])
        .arg(target_dir);
    for (name, _) in TOOLKIT {
        command.args(["-p", name]);
    }
    let out = command.output().expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo package failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Unpacks `<name>-<version>.crate` (a gzipped tar) into `into`.
fn unpack(crate_file: &Path, into: &Path) {
    let status = Command::new("tar")
        .arg("-xzf")
        .arg(crate_file)
        .arg("-C")
        .arg(into)
        .status()
        .expect("tar is installed");
    assert!(status.success(), "tar could not unpack {crate_file:?}");
}

#[test]
fn toolkit_crates_package_and_build_alone() {
    let workspace = mrf_tools::bundle::workspace_root();
    let scratch = tempfile::tempdir().unwrap();
    package(&workspace, scratch.path());
    let version = env!("CARGO_PKG_VERSION"); // the workspace's version, shared by all
    for (name, has_readme) in TOOLKIT {
        let crate_file = scratch
            .path()
            .join("package")
            .join(format!("{name}-{version}.crate"));
        assert!(crate_file.is_file(), "{crate_file:?} was not written");
        unpack(&crate_file, scratch.path());
        let root = scratch.path().join(format!("{name}-{version}"));
        assert!(root.join("src/lib.rs").is_file(), "{name}: no src/lib.rs");
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
        assert!(
            manifest.contains("license = \"MIT OR Apache-2.0\""),
            "{name}: no license in\n{manifest}"
        );
        assert!(
            manifest.contains("\ndescription = "),
            "{name}: no description"
        );
        if has_readme {
            assert!(
                manifest.contains("readme = \"README.md\""),
                "{name}: no readme field"
            );
            assert!(
                root.join("README.md").is_file(),
                "{name}: README.md not packed"
            );
        }
        // The packed manifest replaces path dependencies by registry ones.
        assert!(
            !manifest.contains("path = \"..") && !manifest.contains("path = \"/"),
            "{name}: a path dependency is left in\n{manifest}"
        );
    }
    // Each depends on the toolkit crates it uses by version; fmu-check on
    // no crate of the MRF project (a checker a stranger can install alone).
    for (name, dependencies) in [
        ("fmu-export", &["fmu-ffi", "model-description"][..]),
        ("fmu-check", &["fmu-ffi", "fmu-export"][..]),
    ] {
        let manifest =
            std::fs::read_to_string(scratch.path().join(format!("{name}-{version}/Cargo.toml")))
                .unwrap();
        for dependency in dependencies {
            assert!(
                manifest.contains(&format!(
                    "[dependencies.{dependency}]\nversion = \"{version}\""
                )),
                "{name} does not depend on {dependency} {version} by version:\n{manifest}"
            );
        }
        assert!(
            !manifest.contains("mrf-"),
            "{name} depends on the MRF project's crates:\n{manifest}"
        );
    }
}
