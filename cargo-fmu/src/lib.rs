//! `cargo fmu build`: turns a cdylib crate made with
//! [fmu-export](https://docs.rs/fmu-export) into `<modelIdentifier>.fmu`
//! files, FMI 2.0 and FMI 3.0, for this machine and any `--target`.
//!
//! [`build_fmus`] does what the command does:
//! 1. [`Workspace::load`] finds the crates with `cargo metadata` (any
//!    workspace; the crate must build a `cdylib`);
//! 2. [`Build`] runs `cargo build` with `--message-format=json` and takes
//!    the libraries from its `compiler-artifact` messages (no guessed target
//!    paths);
//! 3. [`read_model_texts`] loads the library built for this machine and
//!    calls its `fmu_export_*` functions for `modelDescription.xml` and
//!    `documentation/index.html` (generated from the model's variable table).
//!    A library built for another platform cannot be loaded here, so when
//!    only other targets are asked for, the crate is built for this machine
//!    too and its description read from there;
//! 4. [`write_fmu`] zips the description, each library under the folder
//!    of its platform ([`Platform`]: `linux64`, `win64`, `darwin64` for FMI
//!    2.0, `x86_64-linux`, `x86_64-windows`, ... for FMI 3.0), the crate's
//!    `documentation/` and `resources/` folders (beside its `Cargo.toml`)
//!    into `<out>/<2.0|3.0>/<modelIdentifier>.fmu`.
//!
//! ```no_run
//! // What `cargo fmu build -p my-model --release --fmi all` does:
//! let options = cargo_fmu::Options {
//!     packages: vec!["my-model".into()],
//!     profile: "release".into(),
//!     ..cargo_fmu::Options::default()
//! };
//! for fmu in cargo_fmu::build_fmus(&options)? {
//!     println!("wrote {}", fmu.display()); // target/fmu/2.0/MyModel.fmu, target/fmu/3.0/MyModel.fmu
//! }
//! # Ok::<(), anyhow::Error>(())
//! ```
#![deny(missing_docs)]

mod cargo;
mod pack;
mod platform;

pub use cargo::{cargo_program, Artifacts, Build, Package, Workspace};
pub use pack::{
    files_under, read_model_texts, write_fmu, FmuContents, ModelTexts, MODEL_IDENTIFIER_SYMBOL,
};
pub use platform::Platform;

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The FMI version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    /// FMI 2.0.
    Two,
    /// FMI 3.0.
    Three,
}

impl FmiVersion {
    /// Both versions.
    pub const ALL: [FmiVersion; 2] = [FmiVersion::Two, FmiVersion::Three];

    /// `2.0` or `3.0`: the `fmiVersion` and the output subfolder.
    pub fn name(self) -> &'static str {
        match self {
            FmiVersion::Two => "2.0",
            FmiVersion::Three => "3.0",
        }
    }

    /// The export layer's function that returns this version's description.
    pub fn description_symbol(self) -> &'static str {
        match self {
            FmiVersion::Two => "fmu_export_model_description_xml",
            FmiVersion::Three => "fmu_export_model_description_xml3",
        }
    }

    /// The export layer's function that returns this version's documentation.
    pub fn documentation_symbol(self) -> &'static str {
        match self {
            FmiVersion::Two => "fmu_export_documentation_html",
            FmiVersion::Three => "fmu_export_documentation_html3",
        }
    }

    /// The folder under `binaries/` of `platform`, if this version names one.
    pub fn platform_folder(self, platform: &Platform) -> Option<&'static str> {
        match self {
            FmiVersion::Two => platform.fmi2_folder,
            FmiVersion::Three => Some(platform.fmi3_folder),
        }
    }
}

/// What [`build_fmus`] builds: the options of `cargo fmu build`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    /// The `Cargo.toml` of the workspace or crate; None: the current folder's.
    pub manifest_path: Option<PathBuf>,
    /// The crates to pack (`-p`); empty: the crate of the current folder.
    pub packages: Vec<String>,
    /// The FMI versions to pack.
    pub versions: Vec<FmiVersion>,
    /// The cargo profile: `dev` (the default), `release` or the workspace's own.
    pub profile: String,
    /// The Rust targets to build for (`--target`); empty: this machine.
    pub targets: Vec<String>,
    /// Where the FMUs go, in `2.0/` and `3.0/`; None: `<target dir>/fmu`.
    pub out_dir: Option<PathBuf>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            manifest_path: None,
            packages: Vec::new(),
            versions: FmiVersion::ALL.to_vec(),
            profile: "dev".into(),
            targets: Vec::new(),
            out_dir: None,
        }
    }
}

/// Packs `package` as an FMU of `version` into `out_dir`: the description
/// read from `description_library` (built for this machine), the libraries
/// of `binaries`, the crate's `resources/` and `documentation/`.
pub fn bundle_package(
    package: &Package,
    description_library: &Path,
    binaries: &[(Platform, PathBuf)],
    version: FmiVersion,
    out_dir: &Path,
) -> Result<PathBuf> {
    let texts = read_model_texts(description_library, version)?;
    let contents = FmuContents {
        version,
        texts: &texts,
        binaries,
        crate_dir: Some(package.dir()),
    };
    write_fmu(&contents, out_dir)
}

/// The crates `options` names, each a cdylib package of `workspace`.
fn chosen_packages<'w>(workspace: &'w Workspace, options: &Options) -> Result<Vec<&'w Package>> {
    if !options.packages.is_empty() {
        return options
            .packages
            .iter()
            .map(|name| workspace.fmu_package(name))
            .collect();
    }
    let here = std::env::current_dir()?;
    let package = workspace.package_around(&here).with_context(|| {
        format!(
            "{} is in no package of the workspace: name the crate with -p",
            here.display()
        )
    })?;
    Ok(vec![workspace.fmu_package(&package.name)?])
}

/// The build whose libraries this machine (`host`) can load, to read the
/// description from; None if all are for other platforms.
fn loadable_build(builds: &[Artifacts], host: Option<Platform>) -> Option<&Artifacts> {
    builds.iter().find(|a| Some(a.platform) == host)
}

impl Package {
    /// Whether the package is packed as `version`: its manifest's
    /// `[package.metadata.fmu] fmi-versions` lists it, or has no such list.
    /// (A model with FMI 3.0 arrays has no FMI 2.0 form worth shipping.)
    pub fn is_for(&self, version: FmiVersion) -> bool {
        self.fmi_versions
            .as_ref()
            .is_none_or(|list| list.iter().any(|v| v == version.name()))
    }
}

/// Builds the crates of `options` and packs each as an FMU of every
/// version asked for (those its manifest lists: [`Package::is_for`]), with the binaries of every target; returns the FMUs' paths.
pub fn build_fmus(options: &Options) -> Result<Vec<PathBuf>> {
    let workspace = Workspace::load(options.manifest_path.as_deref())?;
    let packages = chosen_packages(&workspace, options)?;
    let build = |target: Option<&str>| {
        let mut build = Build::new(&workspace.root)
            .profile(&options.profile)
            .packages(packages.iter().copied());
        if let Some(triple) = target {
            build = build.target(triple);
        }
        build.run()
    };
    let mut packed = Vec::new();
    if options.targets.is_empty() {
        packed.push(build(None)?);
    }
    for triple in &options.targets {
        let artifacts = build(Some(triple))?;
        if packed
            .iter()
            .any(|a: &Artifacts| a.platform == artifacts.platform)
        {
            bail!(
                "two targets build for {}: an FMU has one binary per platform",
                artifacts.platform.fmi3_folder
            );
        }
        packed.push(artifacts);
    }
    let host_build;
    let description_build = match loadable_build(&packed, Platform::host()) {
        Some(artifacts) => artifacts,
        None => {
            eprintln!(
                "note: libraries for {} cannot be loaded on this machine: building for it too, to read the model description",
                options.targets.join(", ")
            );
            host_build = build(None)?;
            &host_build
        }
    };
    let out = options
        .out_dir
        .clone()
        .unwrap_or_else(|| workspace.target_dir.join("fmu"));
    let mut fmus = Vec::new();
    for &version in &options.versions {
        for package in packages.iter().filter(|p| p.is_for(version)) {
            let binaries = packed
                .iter()
                .map(|a| Ok((a.platform, a.cdylib(package)?)))
                .collect::<Result<Vec<_>>>()?;
            let library = description_build.cdylib(package)?;
            let out_dir = out.join(version.name());
            fmus.push(bundle_package(
                package, &library, &binaries, version, &out_dir,
            )?);
        }
    }
    Ok(fmus)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_comes_from_the_build_this_machine_can_load() {
        let platform = |t| Platform::of_target(t).unwrap();
        let linux = platform("x86_64-unknown-linux-gnu");
        let windows = platform("x86_64-pc-windows-gnu");
        let builds = [Artifacts::empty(windows), Artifacts::empty(linux)];
        // Asked for Windows and Linux on Linux: the Linux build, not a third one.
        let chosen = loadable_build(&builds, Some(linux)).unwrap();
        assert_eq!(chosen.platform, linux);
        // Only Windows asked for: none, so build_fmus builds for this machine too.
        assert!(loadable_build(&builds[..1], Some(linux)).is_none());
        // A machine FMI names no platform for loads none.
        assert!(loadable_build(&builds, None).is_none());
    }
}
