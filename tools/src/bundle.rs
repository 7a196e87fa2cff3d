//! `mrf-tools bundle`: builds the FMU cdylibs and packs each into
//! `<modelIdentifier>.fmu` with the `cargo-fmu` library (the one bundler of
//! the project; `cargo fmu build` is the same for any user's crate):
//! `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` (FMI 2.0)
//! or `binaries/x86_64-linux/<modelIdentifier>.so` (FMI 3.0),
//! `documentation/index.html`, the crate's `resources/`, and the binaries
//! of the other platforms asked for (`crate::platforms`: `win64` /
//! `x86_64-windows` DLLs, `aarch64-linux`). One binary serves both
//! standards; only the description and the folder differ.
//!
//! What is this project's own: the two FMU crates and the examples' folder,
//! the portable build for glibc 2.17 (cargo-zigbuild), the cross builds
//! with Debian's Rust, and the record of the sources beside each FMU
//! (`crate::fingerprint`).

use crate::platforms::{self, Platform};
use anyhow::{Context, Result};
use cargo_fmu::{Artifacts, Build, Package, Workspace};
use std::ffi::{c_char, CStr};
use std::path::{Path, PathBuf};
use std::process::Command;

pub use cargo_fmu::FmiVersion;

/// The FMU crates of the workspace.
pub const FMU_CRATES: [&str; 2] = ["fmu-plant", "fmu-controller"];

/// The workspace this tool was built from.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tools/ sits in the workspace")
        .to_owned()
}

/// The target directory of `workspace` (`CARGO_TARGET_DIR` or `target/`).
pub fn target_dir(workspace: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target"))
}

/// Default folder of the bundled FMUs: `target/fmu`.
pub fn default_fmu_dir() -> PathBuf {
    target_dir(&workspace_root()).join("fmu")
}

/// Default folder of the FMI 3.0 FMUs: `target/fmu3`.
pub fn default_fmu3_dir() -> PathBuf {
    target_dir(&workspace_root()).join("fmu3")
}

/// The target that links against glibc 2.17, so the FMUs load on Linux
/// systems from 2014 on (cargo-zigbuild's target syntax).
pub const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// How the shared libraries were built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BuildKind {
    /// `cargo zigbuild` for glibc 2.17.
    Portable,
    /// `cargo build` for this machine's glibc.
    Native,
}

/// The cargo profile of the shipped FMUs (Cargo.toml says why it is not
/// `release`).
const FMU_PROFILE: &str = "fmu-release";

/// The cargo profile of the toolkit's examples and the test FMUs: the
/// quicker `release` (their speed does not matter, their portability does).
const EXAMPLES_PROFILE: &str = "release";

/// The workspace's packages (`cargo metadata`).
fn workspace() -> Result<Workspace> {
    Workspace::load(Some(&workspace_root().join("Cargo.toml")))
}

/// The cdylib packages `names` of `workspace`.
fn fmu_packages<'w, S: AsRef<str>>(
    workspace: &'w Workspace,
    names: &[S],
) -> Result<Vec<&'w Package>> {
    names
        .iter()
        .map(|name| workspace.fmu_package(name.as_ref()))
        .collect()
}

/// Packs each of `packages` as every (version, folder) of `targets`: the
/// description and the first binary from `host` (this machine's build),
/// the binaries of `others` beside it; records each FMU's sources.
fn bundle_builds(
    packages: &[&Package],
    host: &Artifacts,
    others: &[Artifacts],
    targets: &[(FmiVersion, &Path)],
) -> Result<Vec<PathBuf>> {
    let workspace = workspace_root();
    let mut fmus = Vec::new();
    for &(version, out_dir) in targets {
        for package in packages {
            let host_library = host.cdylib(package)?;
            let mut binaries = vec![(host.platform, host_library.clone())];
            for artifacts in others {
                binaries.push((artifacts.platform, artifacts.cdylib(package)?));
            }
            let fmu =
                cargo_fmu::bundle_package(package, &host_library, &binaries, version, out_dir)?;
            // What the binary was built from, for the tests' staleness check.
            crate::fingerprint::record(&workspace, &fmu, &package.name)?;
            fmus.push(fmu);
        }
    }
    Ok(fmus)
}

/// Builds other FMU crates of the workspace (made with the export layer,
/// such as the deliberately broken FMUs of the checker's tests) as the
/// examples are built, and bundles them as every (version, folder) of
/// `targets`.
pub fn build_and_bundle_packages(
    packages: &[String],
    targets: &[(FmiVersion, &Path)],
) -> Result<(Vec<PathBuf>, BuildKind)> {
    let workspace = workspace()?;
    let packages = fmu_packages(&workspace, packages)?;
    // The examples' profile and target: one build of the export layer
    // serves both (`./test.sh` bundles the two one after the other).
    let (host, kind) = build_release(&workspace, &packages, true, EXAMPLES_PROFILE)?;
    Ok((bundle_builds(&packages, &host, &[], targets)?, kind))
}

/// The folder of the example FMUs, a cdylib crate each (`examples/fmus/<Model>/`).
pub const EXAMPLES_DIR: &str = "examples/fmus";

/// Default output of `bundle --examples`: `target/fmu-examples`, with `2.0/`
/// and `3.0/` inside.
pub fn default_examples_dir() -> PathBuf {
    target_dir(&workspace_root()).join("fmu-examples")
}

/// The example crates of `workspace`: those in `examples/fmus/<Model>/`, sorted by folder.
pub fn example_packages(workspace: &Workspace) -> Vec<&Package> {
    let dir = workspace.root.join(EXAMPLES_DIR);
    let mut packages: Vec<&Package> = workspace
        .packages
        .iter()
        .filter(|p| p.dir().parent() == Some(dir.as_path()))
        .collect();
    packages.sort_by(|a, b| a.dir().cmp(b.dir()));
    packages
}

/// Builds the example FMU crates (as portable as the main FMUs: for glibc
/// 2.17 where cargo-zigbuild is installed) and packs each, with the crate's
/// `resources/` folder if it has one, as FMI 2.0 into `<out>/2.0/<Model>.fmu`
/// and FMI 3.0 into `<out>/3.0/<Model>.fmu` (those of `versions` its
/// manifest lists: `Package::is_for`).
pub fn build_and_bundle_examples(
    out: &Path,
    versions: &[FmiVersion],
) -> Result<(Vec<PathBuf>, BuildKind)> {
    let workspace = workspace()?;
    let names: Vec<&str> = example_packages(&workspace)
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let packages = fmu_packages(&workspace, &names)?;
    let (host, kind) = build_release(&workspace, &packages, true, EXAMPLES_PROFILE)?;
    let mut fmus = Vec::new();
    for &version in versions {
        let with_version: Vec<&Package> = packages
            .iter()
            .copied()
            .filter(|p| p.is_for(version))
            .collect();
        let out_dir = out.join(version.name());
        fmus.extend(bundle_builds(
            &with_version,
            &host,
            &[],
            &[(version, &out_dir)],
        )?);
    }
    Ok((fmus, kind))
}

/// Where cargo-zigbuild is: on PATH, or in the workspace's `.venv/bin`, where
/// `scripts/install-build-deps.sh` (and the test setup) puts it with zig. The
/// second matters because `cargo run -- reproduce` does not see that folder
/// on PATH, and would otherwise build FMUs other than the tests'.
pub fn zigbuild_dir(workspace: &Path) -> Option<Option<PathBuf>> {
    let works = |program: &Path| {
        Command::new(program)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if works(Path::new("cargo-zigbuild")) {
        return Some(None);
    }
    let venv_bin = workspace.join(".venv/bin");
    works(&venv_bin.join("cargo-zigbuild")).then_some(Some(venv_bin))
}

/// Builds `packages` with cargo `profile` for this machine; returns the
/// libraries. `portable`: with cargo-zigbuild for glibc 2.17 when it is
/// installed, else (or when that fails) natively, saying so.
fn build_release(
    workspace: &Workspace,
    packages: &[&Package],
    portable: bool,
    profile: &str,
) -> Result<(Artifacts, BuildKind)> {
    if portable {
        if let Some(extra_path) = zigbuild_dir(&workspace.root) {
            let mut build = Build::with(cargo_fmu::cargo_program(), "zigbuild", &workspace.root)
                .target(PORTABLE_TARGET);
            if let Some(dir) = extra_path {
                // zig (python -m ziglang) sits beside cargo-zigbuild in the venv.
                build = build.env("PATH", platforms::path_with(&dir)?);
            }
            // Not --quiet: on a fresh clone this compiles for a minute or
            // two, and cargo's "Compiling" lines show that something happens.
            match build
                .profile(profile)
                .packages(packages.iter().copied())
                .run()
            {
                Ok(artifacts) => return Ok((artifacts, BuildKind::Portable)),
                Err(e) => eprintln!("note: {e:#}; building for this machine's glibc instead"),
            }
        } else {
            eprintln!(
                "note: cargo-zigbuild is not installed (neither on PATH nor in .venv/bin), so the FMUs are built for \
                 this machine's glibc and need it or newer; scripts/install-build-deps.sh installs it to build them for glibc 2.17"
            );
        }
    }
    let artifacts = Build::new(&workspace.root)
        .profile(profile)
        .packages(packages.iter().copied())
        .run()
        .context("cargo build of the FMU crates")?;
    Ok((artifacts, BuildKind::Native))
}

/// The glibc this process runs on, e.g. "2.36".
pub fn running_glibc_version() -> String {
    unsafe extern "C" {
        fn gnu_get_libc_version() -> *const c_char;
    }
    // SAFETY: glibc returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(gnu_get_libc_version()) }
        .to_string_lossy()
        .into_owned()
}

/// Builds both FMU crates in release (portable unless `native`) and bundles
/// them into `out_dir` as FMI 2.0 FMUs.
pub fn build_and_bundle(out_dir: &Path, native: bool) -> Result<(Vec<PathBuf>, BuildKind)> {
    build_and_bundle_versions(&[(FmiVersion::Two, out_dir)], native)
}

/// Builds both FMU crates once and bundles each as every (version, folder) of `targets`.
pub fn build_and_bundle_versions(
    targets: &[(FmiVersion, &Path)],
    native: bool,
) -> Result<(Vec<PathBuf>, BuildKind)> {
    build_and_bundle_platforms(targets, native, &[])
}

/// Builds both FMU crates for this machine and for each of `others` (see
/// [`crate::platforms`]), and bundles each FMU, all platforms in one file, as
/// every (version, folder) of `targets`.
pub fn build_and_bundle_platforms(
    targets: &[(FmiVersion, &Path)],
    native: bool,
    others: &[Platform],
) -> Result<(Vec<PathBuf>, BuildKind)> {
    let workspace = workspace()?;
    let packages = fmu_packages(&workspace, &FMU_CRATES)?;
    let (host, kind) = build_release(&workspace, &packages, !native, FMU_PROFILE)?;
    let zig_dir = zigbuild_dir(&workspace.root).flatten();
    let mut cross = Vec::new();
    for &platform in others.iter().filter(|&&p| p != Platform::X86_64Linux) {
        let (artifacts, seconds) = platforms::build_cross_artifacts(
            &workspace.root,
            platform,
            zig_dir.as_ref(),
            FMU_PROFILE,
            FMU_CRATES,
        )?;
        println!(
            "built {} ({}) in {seconds:.0} s",
            platform.name(),
            platform.rust_target()
        );
        cross.push(artifacts);
    }
    Ok((bundle_builds(&packages, &host, &cross, targets)?, kind))
}

/// Paths of the two bundled FMUs in `dir`.
pub fn fmu_paths(dir: &Path) -> (PathBuf, PathBuf) {
    (
        dir.join("MrfBearingPlant.fmu"),
        dir.join("IgwoPidController.fmu"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_example_is_packed_as_the_versions_its_manifest_lists() {
        let workspace = workspace().unwrap();
        let packages = example_packages(&workspace);
        let versions = |name: &str| {
            let package = packages.iter().find(|p| p.name == name).unwrap();
            FmiVersion::ALL.map(|v| package.is_for(v))
        };
        // StateSpace: [package.metadata.fmu] fmi-versions = ["3.0"] (FMI
        // 2.0 has no arrays).
        assert_eq!(versions("example-state-space"), [false, true]);
        // No list: both.
        assert_eq!(versions("example-dahlquist"), [true, true]);
    }
}
