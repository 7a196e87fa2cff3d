//! The platforms the FMUs ship binaries for, and how the other ones than
//! this machine's are cross-built on it.
//!
//! rustup cannot fetch a standard library for another target here, so the
//! cross builds use Debian's Rust (`rustc-web`, `cargo-web`, and the standard
//! library's source, `rust-web-src`): cargo's `-Zbuild-std` (unstable, hence
//! `RUSTC_BOOTSTRAP=1`) compiles `std` with `panic_unwind` for the target
//! once per target directory, beside the FMU crates. The FMUs catch panics
//! at every entry point, so the cross `std` must unwind as the host's does.
//!
//! - `x86_64-windows` (FMI 2.0 `win64`): target `x86_64-win7-windows-gnu`,
//!   linked by MinGW-w64's gcc (`gcc-mingw-w64-x86-64`). It runs on Windows 7
//!   to 11 and under wine 8, which lacks the `bcryptprimitives.dll` that
//!   `x86_64-pc-windows-gnu` imports;
//! - `aarch64-linux` (FMI 3.0 only: FMI 2.0 names no ARM platform): target
//!   `aarch64-unknown-linux-gnu`, linked by zig for glibc 2.17 (cargo-zigbuild),
//!   like the x86_64 Linux binary.

use anyhow::{Context, Result};
use cargo_fmu::{Artifacts, Build};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// A platform an FMU carries a binary for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    /// This machine's: always built, and the one the description comes from.
    X86_64Linux,
    X86_64Windows,
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 3] = [
        Platform::X86_64Linux,
        Platform::X86_64Windows,
        Platform::Aarch64Linux,
    ];

    /// The FMI 3.0 platform tuple (FMI 3.0 2.5.1.4), also the name `--platforms` takes.
    pub fn name(self) -> &'static str {
        self.folders().fmi3_folder
    }

    /// The FMI 2.0 platform folder (FMI 2.0 2.3), if FMI 2.0 has one.
    pub fn fmi2_folder(self) -> Option<&'static str> {
        self.folders().fmi2_folder
    }

    /// The Rust target the binary is built for.
    pub fn rust_target(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "x86_64-unknown-linux-gnu",
            Platform::X86_64Windows => "x86_64-win7-windows-gnu",
            Platform::Aarch64Linux => "aarch64-unknown-linux-gnu",
        }
    }

    /// The extension of a shared library of the platform.
    pub fn library_extension(self) -> &'static str {
        self.folders().library_extension
    }

    /// The bundler's view of the platform: its folders and library extension.
    pub fn folders(self) -> cargo_fmu::Platform {
        cargo_fmu::Platform::of_target(self.rust_target()).expect("FMI names our three platforms")
    }

    /// Parses one name of `--platforms`: the FMI 3.0 tuple or the FMI 2.0 folder.
    pub fn parse(name: &str) -> Result<Self, String> {
        Platform::ALL
            .into_iter()
            .find(|p| p.name() == name || p.fmi2_folder() == Some(name))
            .ok_or_else(|| {
                let names: Vec<_> = Platform::ALL.iter().map(|p| p.name()).collect();
                format!(
                    "unknown platform {name:?}: one of {} (or linux64, win64), or all",
                    names.join(", ")
                )
            })
    }
}

/// Debian's Rust toolchain (rustc-web, cargo-web), with the standard
/// library's source (rust-web-src), for `-Zbuild-std`.
pub const CROSS_RUSTC: &str = "/usr/bin/rustc";
pub const CROSS_CARGO: &str = "/usr/bin/cargo";

/// The linker of the Windows DLLs.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

fn runs(program: &Path, arg: &str) -> bool {
    Command::new(program)
        .arg(arg)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Why this machine cannot build `platform`, or None if it can.
/// `zig_dir`: where cargo-zigbuild is (see `bundle::zigbuild_dir`).
pub fn missing_for(platform: Platform, zig_dir: Option<&Option<PathBuf>>) -> Option<String> {
    const INSTALL: &str = "scripts/install-build-deps.sh installs it";
    if platform == Platform::X86_64Linux {
        return None;
    }
    let sysroot = Command::new(CROSS_RUSTC)
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let Some(sysroot) = sysroot else {
        return Some(format!(
            "needs Debian's Rust (rustc-web, cargo-web) at {CROSS_RUSTC} to build a standard library for {}: {INSTALL}",
            platform.rust_target()
        ));
    };
    let library = sysroot.join("lib/rustlib/src/rust/library/Cargo.lock");
    if !library.is_file() || !runs(Path::new(CROSS_CARGO), "--version") {
        return Some(format!(
            "needs cargo-web and the standard library's source (rust-web-src, {}): {INSTALL}",
            library.display()
        ));
    }
    match platform {
        Platform::X86_64Windows if !runs(Path::new(MINGW_GCC), "--version") => Some(format!(
            "needs the MinGW-w64 linker {MINGW_GCC} (gcc-mingw-w64-x86-64): {INSTALL}"
        )),
        Platform::Aarch64Linux if zig_dir.is_none() => Some(format!(
            "needs cargo-zigbuild and zig (linking for glibc 2.17): {INSTALL}"
        )),
        _ => None,
    }
}

/// This process's PATH with `dir` in front.
pub fn path_with(dir: &Path) -> Result<std::ffi::OsString> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let dirs = std::iter::once(dir.to_owned()).chain(std::env::split_paths(&path));
    Ok(std::env::join_paths(dirs)?)
}

/// Builds `packages` with `profile` for `platform` (not this machine's) with
/// Debian's Rust and a standard library built from source; returns the
/// libraries it wrote (cargo's JSON messages) and the seconds it took.
pub fn build_cross_artifacts<'a>(
    workspace: &Path,
    platform: Platform,
    zig_dir: Option<&PathBuf>,
    profile: &str,
    packages: impl IntoIterator<Item = &'a str>,
) -> Result<(Artifacts, f64)> {
    let started = Instant::now();
    let target = platform.rust_target();
    let mut build = Build::with(CROSS_CARGO, "build", workspace);
    if platform == Platform::Aarch64Linux {
        // Debian's cargo runs cargo-zigbuild as its subcommand, which
        // runs that same cargo (and zig, beside it in .venv/bin).
        build = Build::with(CROSS_CARGO, "zigbuild", workspace);
        if let Some(dir) = zig_dir {
            build = build.env("PATH", path_with(dir)?);
        }
        build = build.target(&format!("{target}.2.17"));
    } else {
        let linker = format!(
            "CARGO_TARGET_{}_LINKER",
            target.to_uppercase().replace('-', "_")
        );
        build = build.env(linker, MINGW_GCC).target(target);
    }
    build = build
        .env("RUSTC", CROSS_RUSTC)
        .env("RUSTC_BOOTSTRAP", "1")
        // rustup's variables, inherited from `cargo run`, mean nothing to
        // Debian's cargo, but a rustup-managed rustdoc or rustfmt would read them.
        .env_remove("RUSTUP_TOOLCHAIN")
        .arg("-Zbuild-std=std,panic_unwind")
        .profile(profile);
    for package in packages {
        build = build.package(package);
    }
    let artifacts = build
        .run()
        .with_context(|| format!("cargo build for {} ({target})", platform.name()))?;
    Ok((artifacts, started.elapsed().as_secs_f64()))
}

/// [`build_cross_artifacts`], returning the folder of its output
/// (`<target_dir>/<triple>/<profile>`), where also its executables are.
pub fn build_cross<'a>(
    workspace: &Path,
    target_dir: &Path,
    platform: Platform,
    zig_dir: Option<&PathBuf>,
    profile: &str,
    packages: impl IntoIterator<Item = &'a str>,
) -> Result<(PathBuf, f64)> {
    let (_, seconds) = build_cross_artifacts(workspace, platform, zig_dir, profile, packages)?;
    let dir = target_dir.join(platform.rust_target()).join(profile);
    Ok((dir, seconds))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platform_names_are_fmi3_tuples_and_fmi2_folders() {
        // FMI 3.0 section 2.5.1.4 and FMI 2.0 section 2.3 name the folders.
        assert_eq!(Platform::parse("win64"), Ok(Platform::X86_64Windows));
        assert_eq!(
            Platform::parse("x86_64-windows"),
            Ok(Platform::X86_64Windows)
        );
        assert_eq!(Platform::parse("linux64"), Ok(Platform::X86_64Linux));
        assert_eq!(Platform::parse("aarch64-linux"), Ok(Platform::Aarch64Linux));
        assert_eq!(Platform::Aarch64Linux.fmi2_folder(), None);
        let err = Platform::parse("darwin64").unwrap_err();
        assert!(err.contains("unknown platform \"darwin64\""), "{err}");
    }

    #[test]
    fn this_machines_platform_needs_nothing_more() {
        assert_eq!(missing_for(Platform::X86_64Linux, None), None);
        // Without cargo-zigbuild, aarch64-linux has a reason not to build, whatever else is there.
        assert!(missing_for(Platform::Aarch64Linux, None).is_some());
    }
}
