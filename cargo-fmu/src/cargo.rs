//! What cargo knows: the packages of a workspace (`cargo metadata`) and the
//! files a build wrote (`--message-format=json`, the `compiler-artifact`
//! messages), so that no crate name and no target path is guessed.

use crate::Platform;
use anyhow::{bail, Context, Result};
use std::ffi::{OsStr, OsString};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The cargo that runs this program (`$CARGO`, which cargo sets for its
/// subcommands and build scripts), else `cargo` on the PATH.
pub fn cargo_program() -> OsString {
    std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
}

/// A package of the workspace.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Package {
    /// Its name, as `-p` takes it.
    pub name: String,
    /// Its `Cargo.toml`.
    pub manifest_path: PathBuf,
    /// The name of its cdylib target (the library's file stem without
    /// `lib`), None if it builds no cdylib.
    pub cdylib: Option<String>,
    /// The FMI versions its manifest says it is for
    /// (`[package.metadata.fmu] fmi-versions = ["3.0"]`); None: any.
    pub fmi_versions: Option<Vec<String>>,
    /// The packages it depends on (normal dependencies, by package name,
    /// not by a `package =` rename), as its manifest declares them.
    pub dependencies: Vec<String>,
}

impl Package {
    /// The folder of its `Cargo.toml`, where its `resources/` and
    /// `documentation/` folders are.
    pub fn dir(&self) -> &Path {
        self.manifest_path.parent().unwrap_or(Path::new("."))
    }

    /// Whether it can be packed as an FMU: a cdylib that depends on
    /// fmu-export, whose `export_fmu!` gives the functions an FMU needs.
    pub fn can_be_fmu(&self) -> bool {
        self.cdylib.is_some() && self.dependencies.iter().any(|d| d == EXPORT_LAYER)
    }
}

/// The crate whose `export_fmu!` makes a cdylib an FMU.
const EXPORT_LAYER: &str = "fmu-export";

/// The packages of a workspace and where it builds.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Its root folder.
    pub root: PathBuf,
    /// Its target directory (after `CARGO_TARGET_DIR` and `.cargo/config.toml`).
    pub target_dir: PathBuf,
    /// Its member packages.
    pub packages: Vec<Package>,
}

impl Workspace {
    /// Reads the workspace of `manifest_path` (a `Cargo.toml`), or of the
    /// current folder, with `cargo metadata --no-deps`.
    pub fn load(manifest_path: Option<&Path>) -> Result<Workspace> {
        let mut command = Command::new(cargo_program());
        command.args(["metadata", "--format-version", "1", "--no-deps"]);
        if let Some(manifest) = manifest_path {
            command.arg("--manifest-path").arg(manifest);
        }
        let out = command.output().context("cannot run cargo metadata")?;
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            let first = stderr.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            bail!("cargo metadata failed: {}", first.trim());
        }
        let metadata: serde_json::Value =
            serde_json::from_slice(&out.stdout).context("cargo metadata printed no JSON")?;
        let text = |v: &serde_json::Value| v.as_str().unwrap_or_default().to_owned();
        let packages = metadata["packages"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| Package {
                name: text(&p["name"]),
                manifest_path: PathBuf::from(text(&p["manifest_path"])),
                cdylib: p["targets"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .find(|t| has_kind(t, "cdylib"))
                    .map(|t| text(&t["name"])),
                fmi_versions: p["metadata"]["fmu"]["fmi-versions"]
                    .as_array()
                    .map(|list| list.iter().map(text).collect()),
                // `kind` is null for normal dependencies ("dev", "build" otherwise).
                dependencies: p["dependencies"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter(|d| d["kind"].is_null())
                    .map(|d| text(&d["name"]))
                    .collect(),
            })
            .collect();
        Ok(Workspace {
            root: PathBuf::from(text(&metadata["workspace_root"])),
            target_dir: PathBuf::from(text(&metadata["target_directory"])),
            packages,
        })
    }

    /// The package `name`, which must build a cdylib.
    pub fn fmu_package(&self, name: &str) -> Result<&Package> {
        let Some(package) = self.packages.iter().find(|p| p.name == name) else {
            bail!(
                "no package {name:?} in the workspace {}{}",
                self.root.display(),
                self.fmu_candidates()
            );
        };
        if package.cdylib.is_none() {
            bail!(
                "{name} builds no cdylib, so it cannot be an FMU: give its Cargo.toml `[lib] crate-type = [\"cdylib\"]`"
            );
        }
        Ok(package)
    }

    /// What to offer instead of a package that is not there: the packages
    /// that can be FMUs ([`Package::can_be_fmu`]), never the libraries and
    /// tools beside them.
    fn fmu_candidates(&self) -> String {
        let mut names: Vec<&str> = self
            .packages
            .iter()
            .filter(|p| p.can_be_fmu())
            .map(|p| p.name.as_str())
            .collect();
        names.sort_unstable();
        if names.is_empty() {
            format!(", and none of its packages is a cdylib on {EXPORT_LAYER}, which an FMU is")
        } else {
            format!(
                " (its packages that can be FMUs, cdylibs on {EXPORT_LAYER}: {})",
                names.join(", ")
            )
        }
    }

    /// The package whose folder holds `dir` (the deepest one), as `cargo
    /// build` in a package's folder builds that package.
    pub fn package_around(&self, dir: &Path) -> Option<&Package> {
        self.packages
            .iter()
            .filter(|p| dir.starts_with(p.dir()))
            .max_by_key(|p| p.dir().components().count())
    }
}

fn has_kind(target: &serde_json::Value, kind: &str) -> bool {
    target["kind"]
        .as_array()
        .is_some_and(|kinds| kinds.iter().any(|k| k == kind))
}

/// A cargo build whose artifacts are read from its JSON messages.
#[derive(Debug)]
pub struct Build {
    command: Command,
    target: Option<String>,
}

impl Build {
    /// `cargo build` in `workspace_root` ([`cargo_program`]).
    pub fn new(workspace_root: &Path) -> Build {
        Build::with(cargo_program(), "build", workspace_root)
    }

    /// `<program> <subcommand>` in `workspace_root`, e.g. another cargo, or
    /// `zigbuild` (cargo-zigbuild), which take `cargo build`'s options.
    pub fn with(program: impl AsRef<OsStr>, subcommand: &str, workspace_root: &Path) -> Build {
        let mut command = Command::new(program);
        command.current_dir(workspace_root).arg(subcommand);
        Build {
            command,
            target: None,
        }
    }

    /// Builds package `name` (`-p`).
    pub fn package(mut self, name: &str) -> Build {
        self.command.args(["-p", name]);
        self
    }

    /// Builds each of `packages` (`-p`).
    pub fn packages<'p>(self, packages: impl IntoIterator<Item = &'p Package>) -> Build {
        packages.into_iter().fold(self, |b, p| b.package(&p.name))
    }

    /// Builds with cargo profile `name` (`dev`, `release`, or the workspace's own).
    pub fn profile(mut self, name: &str) -> Build {
        self.command.args(["--profile", name]);
        self
    }

    /// Builds for target `triple` instead of this machine.
    pub fn target(mut self, triple: &str) -> Build {
        self.command.args(["--target", triple]);
        self.target = Some(triple.to_owned());
        self
    }

    /// Passes `arg` to the build.
    pub fn arg(mut self, arg: impl AsRef<OsStr>) -> Build {
        self.command.arg(arg);
        self
    }

    /// Sets `key` in the build's environment.
    pub fn env(mut self, key: impl AsRef<OsStr>, value: impl AsRef<OsStr>) -> Build {
        self.command.env(key, value);
        self
    }

    /// Removes `key` from the build's environment.
    pub fn env_remove(mut self, key: impl AsRef<OsStr>) -> Build {
        self.command.env_remove(key);
        self
    }

    /// The platform the libraries are built for: the target's, or this machine's.
    pub fn platform(&self) -> Result<Platform> {
        match &self.target {
            Some(triple) => Platform::of_target(triple),
            None => Platform::host().context("this machine is none of the platforms FMI names"),
        }
    }

    /// Runs the build (cargo's progress and diagnostics on stderr) and
    /// returns the files it wrote.
    pub fn run(mut self) -> Result<Artifacts> {
        let platform = self.platform()?;
        let program = self.command.get_program().to_owned();
        let mut child = self
            .command
            .arg("--message-format=json-render-diagnostics")
            .stdout(Stdio::piped())
            .spawn()
            .with_context(|| format!("cannot run {}", program.to_string_lossy()))?;
        let mut artifacts = Vec::new();
        let stdout = child.stdout.take().expect("stdout is piped");
        for line in std::io::BufReader::new(stdout).lines() {
            // Lines that are no JSON message (a build script's) are not ours to read.
            let Ok(message) = serde_json::from_str::<serde_json::Value>(&line?) else {
                continue;
            };
            if message["reason"] == "compiler-artifact" && has_kind(&message["target"], "cdylib") {
                artifacts.push(Artifact {
                    manifest_path: PathBuf::from(message["manifest_path"].as_str().unwrap_or("")),
                    filenames: message["filenames"]
                        .as_array()
                        .into_iter()
                        .flatten()
                        .filter_map(|f| f.as_str().map(PathBuf::from))
                        .collect(),
                });
            }
        }
        let status = child.wait()?;
        if !status.success() {
            bail!(
                "{} {} failed ({status})",
                program.to_string_lossy(),
                self.command
                    .get_args()
                    .next()
                    .unwrap_or_default()
                    .to_string_lossy()
            );
        }
        Ok(Artifacts {
            platform,
            artifacts,
        })
    }
}

/// A cdylib a build wrote.
#[derive(Debug, Clone)]
struct Artifact {
    manifest_path: PathBuf,
    filenames: Vec<PathBuf>,
}

/// The cdylibs one build wrote, all for one platform.
#[derive(Debug, Clone)]
pub struct Artifacts {
    /// The platform they are built for.
    pub platform: Platform,
    artifacts: Vec<Artifact>,
}

impl Artifacts {
    /// No library, for `platform` (the tests' builds).
    #[cfg(test)]
    pub(crate) fn empty(platform: Platform) -> Artifacts {
        Artifacts {
            platform,
            artifacts: Vec::new(),
        }
    }

    /// The shared library of `package` (`.so`, `.dll` or `.dylib`: not the
    /// import library beside a DLL).
    pub fn cdylib(&self, package: &Package) -> Result<PathBuf> {
        let extension = self.platform.library_extension;
        self.artifacts
            .iter()
            .filter(|a| same_file(&a.manifest_path, &package.manifest_path))
            .flat_map(|a| &a.filenames)
            .find(|f| f.extension().is_some_and(|e| e == extension))
            .cloned()
            .with_context(|| {
                format!(
                    "the build wrote no .{extension} of {} for {}",
                    package.name, self.platform.fmi3_folder
                )
            })
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(a), Ok(b)) if a == b)
}
