//! Builds the FMU cdylibs and packs each into `<modelIdentifier>.fmu`:
//! `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` (FMI 2.0)
//! or `binaries/x86_64-linux/<modelIdentifier>.so` (FMI 3.0),
//! `documentation/index.html`, and the binaries of the other platforms
//! asked for (`crate::platforms`: `win64`/`x86_64-windows` DLLs,
//! `aarch64-linux`). One binary serves both standards; only the
//! description and the folder differ.
//!
//! The XML and the HTML come out of the very binary being packed (the
//! `fmu_export_*` symbols of the export layer), so the description, the
//! dispatch table and the GUID cannot disagree. The other platforms'
//! binaries, which this machine cannot load, are built from the same source
//! and ship under that same description.

use crate::platforms::{self, Platform};
use anyhow::{bail, Context, Result};
use std::ffi::{c_char, CStr};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMU crates of the workspace, as cargo names their libraries.
pub const FMU_CRATES: [(&str, &str); 2] = [
    ("fmu-plant", "fmu_plant"),
    ("fmu-controller", "fmu_controller"),
];

/// The workspace this tool was built from.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tools/ sits in the workspace")
        .to_owned()
}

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

/// The FMI version of a bundled FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    Two,
    Three,
}

impl FmiVersion {
    /// The symbol of the export layer that returns this version's description.
    fn description_symbol(self) -> &'static [u8] {
        match self {
            FmiVersion::Two => b"fmu_export_model_description_xml",
            FmiVersion::Three => b"fmu_export_model_description_xml3",
        }
    }

    fn documentation_symbol(self) -> &'static [u8] {
        match self {
            FmiVersion::Two => b"fmu_export_documentation_html",
            FmiVersion::Three => b"fmu_export_documentation_html3",
        }
    }

    /// The binaries folder of the platform (FMI 2.0 3.x "linux64", FMI 3.0 2.5.1 "x86_64-linux").
    pub fn platform_folder(self) -> &'static str {
        match self {
            FmiVersion::Two => "linux64",
            FmiVersion::Three => "x86_64-linux",
        }
    }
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
/// `release`); its libraries land in `target/[triple/]fmu-release`.
const FMU_PROFILE: &str = "fmu-release";

fn cargo_command(workspace: &Path, subcommand: &str) -> Command {
    cargo_command_for(
        workspace,
        subcommand,
        FMU_PROFILE,
        FMU_CRATES.iter().map(|(p, _)| *p),
    )
}

fn cargo_command_for<'a>(
    workspace: &Path,
    subcommand: &str,
    profile: &str,
    packages: impl IntoIterator<Item = &'a str>,
) -> Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    // Not --quiet: on a fresh clone this compiles for a minute or two, and
    // cargo's "Compiling" lines show that something happens.
    cmd.current_dir(workspace)
        .args([subcommand, "--profile", profile]);
    for package in packages {
        cmd.args(["-p", package]);
    }
    cmd
}

/// Builds other FMU crates of the workspace (made with the export layer,
/// such as the deliberately broken FMUs of the checker's tests) for this
/// machine and bundles them as every (version, folder) of `targets`.
pub fn build_and_bundle_packages(
    packages: &[String],
    targets: &[(FmiVersion, &Path)],
) -> Result<Vec<PathBuf>> {
    let workspace = workspace_root();
    // Test FMUs: the quicker release profile (their speed does not matter).
    let status = cargo_command_for(
        &workspace,
        "build",
        "release",
        packages.iter().map(String::as_str),
    )
    .status()
    .context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build of {} failed ({status})", packages.join(", "));
    }
    let dir = target_dir(&workspace).join("release");
    let mut fmus = Vec::new();
    for &(version, out_dir) in targets {
        for p in packages {
            let library = dir.join(format!("lib{}.so", p.replace('-', "_")));
            fmus.push(bundle_library(&library, out_dir, version)?);
        }
    }
    Ok(fmus)
}

/// The folder of the example FMUs, a cdylib crate each (`examples/fmus/<Model>/`).
pub const EXAMPLES_DIR: &str = "examples/fmus";

/// Default output of `bundle --examples`: `target/fmu-examples`, with `2.0/`
/// and `3.0/` inside.
pub fn default_examples_dir() -> PathBuf {
    target_dir(&workspace_root()).join("fmu-examples")
}

/// The example crates: (package name, crate folder), sorted by folder.
pub fn example_packages(workspace: &Path) -> Result<Vec<(String, PathBuf)>> {
    let dir = workspace.join(EXAMPLES_DIR);
    let mut packages = Vec::new();
    for entry in
        std::fs::read_dir(&dir).with_context(|| format!("cannot list {}", dir.display()))?
    {
        let folder = entry?.path();
        let manifest = folder.join("Cargo.toml");
        let Ok(text) = std::fs::read_to_string(&manifest) else {
            continue;
        };
        let name = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("name = \"")?.strip_suffix('"'))
            .with_context(|| format!("{} names no package", manifest.display()))?;
        packages.push((name.to_owned(), folder));
    }
    packages.sort_by(|a, b| a.1.cmp(&b.1));
    Ok(packages)
}

/// Whether the example crate in `folder` is packed as FMI `version`: yes,
/// unless its Cargo.toml lists others in `[package.metadata.fmu-examples]
/// fmi-versions = ["3.0"]` (StateSpace: FMI 2.0 has no arrays).
fn example_has_version(folder: &Path, version: FmiVersion) -> Result<bool> {
    let manifest = folder.join("Cargo.toml");
    let text = std::fs::read_to_string(&manifest)
        .with_context(|| format!("cannot read {}", manifest.display()))?;
    let Some(list) = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("fmi-versions = "))
    else {
        return Ok(true);
    };
    let name = match version {
        FmiVersion::Two => "\"2.0\"",
        FmiVersion::Three => "\"3.0\"",
    };
    Ok(list.contains(name))
}

/// Builds the example FMU crates (release, this machine's glibc) and packs
/// each, with the crate's `resources/` folder if it has one, as FMI 2.0
/// into `<out>/2.0/<Model>.fmu` and FMI 3.0 into `<out>/3.0/<Model>.fmu`
/// (those of `versions` the crate has: `example_has_version`).
pub fn build_and_bundle_examples(out: &Path, versions: &[FmiVersion]) -> Result<Vec<PathBuf>> {
    let workspace = workspace_root();
    let packages = example_packages(&workspace)?;
    let names: Vec<&str> = packages.iter().map(|(p, _)| p.as_str()).collect();
    let status = cargo_command_for(&workspace, "build", "release", names.iter().copied())
        .status()
        .context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build of {} failed ({status})", names.join(", "));
    }
    let dir = target_dir(&workspace).join("release");
    let mut fmus = Vec::new();
    for &version in versions {
        let out_dir = out.join(match version {
            FmiVersion::Two => "2.0",
            FmiVersion::Three => "3.0",
        });
        for (package, folder) in &packages {
            if !example_has_version(folder, version)? {
                continue;
            }
            let library = dir.join(format!("lib{}.so", package.replace('-', "_")));
            let resources = folder.join("resources");
            let resources = resources.is_dir().then_some(resources.as_path());
            fmus.push(bundle_library_with_resources(
                &library, resources, &out_dir, version,
            )?);
        }
    }
    Ok(fmus)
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

/// Builds the FMU crates in release; returns where the libraries are.
/// `portable`: with cargo-zigbuild for glibc 2.17 when it is installed,
/// else (or when that fails) natively, saying so.
pub fn build_release(workspace: &Path, portable: bool) -> Result<(PathBuf, BuildKind)> {
    let target = target_dir(workspace);
    if portable {
        if let Some(extra_path) = zigbuild_dir(workspace) {
            let mut cmd = cargo_command(workspace, "zigbuild");
            cmd.args(["--target", PORTABLE_TARGET]);
            if let Some(dir) = extra_path {
                // zig (python -m ziglang) sits beside cargo-zigbuild in the venv.
                let path = std::env::var_os("PATH").unwrap_or_default();
                let mut dirs = vec![dir];
                dirs.extend(std::env::split_paths(&path));
                cmd.env("PATH", std::env::join_paths(dirs)?);
            }
            match cmd.status() {
                Ok(s) if s.success() => {
                    // cargo-zigbuild drops the glibc suffix from the folder name.
                    let dir = target.join("x86_64-unknown-linux-gnu").join(FMU_PROFILE);
                    return Ok((dir, BuildKind::Portable));
                }
                other => eprintln!("note: cargo zigbuild failed ({other:?}); building for this machine's glibc instead"),
            }
        } else {
            eprintln!(
                "note: cargo-zigbuild is not installed (neither on PATH nor in .venv/bin), so the FMUs are built for \
                 this machine's glibc and need it or newer; scripts/install-build-deps.sh installs it to build them for glibc 2.17"
            );
        }
    }
    let status = cargo_command(workspace, "build")
        .status()
        .context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build of the FMU crates failed ({status})");
    }
    Ok((target.join(FMU_PROFILE), BuildKind::Native))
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

unsafe fn read_text(lib: &libloading::Library, symbol: &[u8]) -> Result<String> {
    let f = unsafe { lib.get::<unsafe extern "C" fn() -> *const c_char>(symbol) }
        .with_context(|| format!("{} is not exported", String::from_utf8_lossy(symbol)))?;
    let p = unsafe { f() };
    if p.is_null() {
        bail!("{} returned NULL", String::from_utf8_lossy(symbol));
    }
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Packs one built library into `<out_dir>/<modelIdentifier>.fmu` of FMI `version`.
pub fn bundle_library(library: &Path, out_dir: &Path, version: FmiVersion) -> Result<PathBuf> {
    bundle_platforms(library, &[], out_dir, version)
}

/// Packs one built library, and the files of `resources` (a folder, into
/// the FMU's `resources/`), into `<out_dir>/<modelIdentifier>.fmu`.
pub fn bundle_library_with_resources(
    library: &Path,
    resources: Option<&Path>,
    out_dir: &Path,
    version: FmiVersion,
) -> Result<PathBuf> {
    bundle_with(library, &[], resources, out_dir, version)
}

/// The files under `dir`, as (path inside it with `/`, path on disk), sorted.
fn files_under(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_owned()];
    while let Some(folder) = pending.pop() {
        for entry in std::fs::read_dir(&folder)
            .with_context(|| format!("cannot list {}", folder.display()))?
        {
            let path = entry?.path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let inside = path.strip_prefix(dir).expect("listed under dir");
                let name = inside
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join("/");
                files.push((name, path));
            }
        }
    }
    files.sort();
    Ok(files)
}

/// Packs `host_library` (this machine's build, whose description and
/// documentation the FMU gets) and the same FMU built for other platforms,
/// `(platform, library)`, into `<out_dir>/<modelIdentifier>.fmu` of FMI
/// `version`; a platform FMI 2.0 names no folder for is left out of FMI 2.0.
pub fn bundle_platforms(
    host_library: &Path,
    others: &[(Platform, PathBuf)],
    out_dir: &Path,
    version: FmiVersion,
) -> Result<PathBuf> {
    bundle_with(host_library, others, None, out_dir, version)
}

fn bundle_with(
    host_library: &Path,
    others: &[(Platform, PathBuf)],
    resources: Option<&Path>,
    out_dir: &Path,
    version: FmiVersion,
) -> Result<PathBuf> {
    let lib = unsafe { libloading::Library::new(host_library) }
        .with_context(|| format!("cannot load {}", host_library.display()))?;
    let (xml, html, id) = unsafe {
        (
            read_text(&lib, version.description_symbol())?,
            read_text(&lib, version.documentation_symbol())?,
            read_text(&lib, b"fmu_export_model_identifier")?,
        )
    };
    if xml.is_empty() {
        bail!(
            "{id} has no FMI 3.0 description: its variable table declares no independent variable"
        );
    }
    let mut binaries = vec![(
        format!("binaries/{}/{id}.so", version.platform_folder()),
        host_library.to_owned(),
    )];
    for (platform, library) in others {
        let folder = match version {
            FmiVersion::Two => platform.fmi2_folder(),
            FmiVersion::Three => Some(platform.name()),
        };
        if let Some(folder) = folder {
            let file = format!("{id}.{}", platform.library_extension());
            binaries.push((format!("binaries/{folder}/{file}"), library.clone()));
        }
    }
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{id}.fmu"));
    let file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    for (name, library) in binaries {
        zip.start_file(name, options.unix_permissions(0o755))?;
        zip.write_all(
            &std::fs::read(&library)
                .with_context(|| format!("cannot read {}", library.display()))?,
        )?;
    }
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(html.as_bytes())?;
    if let Some(dir) = resources {
        for (name, file) in files_under(dir)? {
            zip.start_file(format!("resources/{name}"), options)?;
            zip.write_all(
                &std::fs::read(&file).with_context(|| format!("cannot read {}", file.display()))?,
            )?;
        }
    }
    zip.finish()?;
    // What the binary was built from, for the tests' staleness check.
    let workspace = workspace_root();
    let package = crate::fingerprint::package_of_library(&workspace, host_library)?;
    crate::fingerprint::record(&workspace, &path, &package)?;
    Ok(path)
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
    let workspace = workspace_root();
    let (dir, kind) = build_release(&workspace, !native)?;
    let zig_dir = zigbuild_dir(&workspace).flatten();
    let mut cross_dirs = Vec::new();
    for &platform in others.iter().filter(|&&p| p != Platform::X86_64Linux) {
        let (cross_dir, seconds) = platforms::build_cross(
            &workspace,
            &target_dir(&workspace),
            platform,
            zig_dir.as_ref(),
            FMU_PROFILE,
            FMU_CRATES.iter().map(|(p, _)| *p),
        )?;
        println!(
            "built {} ({}) in {seconds:.0} s",
            platform.name(),
            platform.rust_target()
        );
        cross_dirs.push((platform, cross_dir));
    }
    let mut fmus = Vec::new();
    for &(version, out_dir) in targets {
        for (_, lib) in FMU_CRATES {
            let others: Vec<_> = cross_dirs
                .iter()
                .map(|(p, d)| (*p, d.join(p.cargo_library_file(lib))))
                .collect();
            fmus.push(bundle_platforms(
                &dir.join(format!("lib{lib}.so")),
                &others,
                out_dir,
                version,
            )?);
        }
    }
    Ok((fmus, kind))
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
        let examples = workspace_root().join(EXAMPLES_DIR);
        let versions = |model: &str| {
            [FmiVersion::Two, FmiVersion::Three]
                .map(|v| example_has_version(&examples.join(model), v).unwrap())
        };
        // StateSpace: fmi-versions = ["3.0"] (FMI 2.0 has no arrays).
        assert_eq!(versions("StateSpace"), [false, true]);
        // No list: both.
        assert_eq!(versions("Dahlquist"), [true, true]);
        let missing = example_has_version(&examples.join("NoSuchModel"), FmiVersion::Two);
        assert!(missing.unwrap_err().to_string().contains("cannot read"));
    }
}
