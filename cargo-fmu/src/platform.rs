//! The FMI platform of a Rust target: the folder under `binaries/` that
//! FMI 2.0 (section 2.3: `win64`, `linux64`, `darwin64`, ...) and FMI 3.0
//! (section 2.5.1.4: `<arch>-<sys>` such as `x86_64-linux`) name for it, and
//! the extension of its shared libraries.

use anyhow::{bail, Result};

/// Where an FMU carries the binary of one platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Platform {
    /// The FMI 3.0 platform tuple, e.g. `x86_64-windows`.
    pub fmi3_folder: &'static str,
    /// The FMI 2.0 platform folder, e.g. `win64`; None where FMI 2.0 names
    /// none (it knows only 32- and 64-bit x86 on Windows, Linux and macOS).
    pub fmi2_folder: Option<&'static str>,
    /// The extension of the platform's shared libraries: `so`, `dll` or `dylib`.
    pub library_extension: &'static str,
}

/// The architectures FMI 3.0 names that Rust targets build for: (FMI
/// name, the first component of the Rust targets, its FMI 2.0 bit suffix).
const ARCHITECTURES: [(&str, &[&str], Option<&str>); 6] = [
    ("x86_64", &["x86_64"], Some("64")),
    ("x86", &["i386", "i586", "i686"], Some("32")),
    ("aarch64", &["aarch64", "arm64"], None),
    ("aarch32", &["arm", "armv7", "thumbv7neon"], None),
    ("riscv64", &["riscv64gc", "riscv64"], None),
    ("ppc64", &["powerpc64", "powerpc64le"], None),
];

/// The operating systems: (FMI 3.0 name, FMI 2.0 prefix, library extension).
const SYSTEMS: [(&str, &str, &str); 3] = [
    ("linux", "linux", "so"),
    ("windows", "win", "dll"),
    ("darwin", "darwin", "dylib"),
];

impl Platform {
    /// The platform of a Rust target triple, e.g. `x86_64-pc-windows-gnu`
    /// (also with cargo-zigbuild's glibc suffix, `x86_64-unknown-linux-gnu.2.17`).
    ///
    /// ```
    /// let windows = cargo_fmu::Platform::of_target("x86_64-pc-windows-gnu").unwrap();
    /// assert_eq!(windows.fmi2_folder, Some("win64"));
    /// assert_eq!(windows.fmi3_folder, "x86_64-windows");
    /// assert_eq!(windows.library_extension, "dll");
    /// ```
    pub fn of_target(triple: &str) -> Result<Platform> {
        let arch = triple.split('-').next().unwrap_or_default();
        let os = if triple.contains("-linux") {
            "linux"
        } else if triple.contains("-windows") {
            "windows"
        } else if triple.contains("-apple-darwin") {
            "darwin"
        } else {
            bail!("target {triple:?} is none of the systems FMI names (Linux, Windows, macOS)");
        };
        Self::of_parts(arch, os).ok_or_else(|| {
            anyhow::anyhow!(
                "target {triple:?}: FMI 3.0 names no platform for its architecture {arch:?}"
            )
        })
    }

    /// The platform of an architecture and a system as Rust names them
    /// (`std::env::consts::ARCH` and `OS`; `macos` is FMI's `darwin`).
    fn of_parts(arch: &str, os: &str) -> Option<Platform> {
        let os = if os == "macos" { "darwin" } else { os };
        let (fmi_arch, _, bits) = ARCHITECTURES
            .iter()
            .find(|(fmi, rust, _)| *fmi == arch || rust.contains(&arch))?;
        let (fmi_os, fmi2_prefix, extension) = SYSTEMS.iter().find(|(fmi, _, _)| *fmi == os)?;
        let fmi3_folder = FMI3_FOLDERS
            .iter()
            .find(|f| **f == format!("{fmi_arch}-{fmi_os}"))?;
        let fmi2_folder = bits.and_then(|bits| {
            FMI2_FOLDERS
                .iter()
                .find(|f| **f == format!("{fmi2_prefix}{bits}"))
                .copied()
        });
        Some(Platform {
            fmi3_folder,
            fmi2_folder,
            library_extension: extension,
        })
    }

    /// The platform this program runs on: the one whose libraries it can
    /// load to read their model description. None on a system FMI does not name.
    pub fn host() -> Option<Platform> {
        Self::of_parts(std::env::consts::ARCH, std::env::consts::OS)
    }
}

/// Every FMI 3.0 platform tuple of [`ARCHITECTURES`] x [`SYSTEMS`], as static strings.
const FMI3_FOLDERS: [&str; 18] = [
    "x86_64-linux",
    "x86_64-windows",
    "x86_64-darwin",
    "x86-linux",
    "x86-windows",
    "x86-darwin",
    "aarch64-linux",
    "aarch64-windows",
    "aarch64-darwin",
    "aarch32-linux",
    "aarch32-windows",
    "aarch32-darwin",
    "riscv64-linux",
    "riscv64-windows",
    "riscv64-darwin",
    "ppc64-linux",
    "ppc64-windows",
    "ppc64-darwin",
];

/// The six FMI 2.0 platform folders (FMI 2.0 section 2.3).
const FMI2_FOLDERS: [&str; 6] = [
    "win32", "win64", "linux32", "linux64", "darwin32", "darwin64",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_map_to_the_folders_of_both_standards() {
        // FMI 2.0 section 2.3 and FMI 3.0 section 2.5.1.4 name the folders.
        let folders = |t: &str| {
            let p = Platform::of_target(t).unwrap();
            (p.fmi2_folder, p.fmi3_folder, p.library_extension)
        };
        assert_eq!(
            folders("x86_64-unknown-linux-gnu"),
            (Some("linux64"), "x86_64-linux", "so")
        );
        assert_eq!(
            folders("x86_64-unknown-linux-gnu.2.17"),
            (Some("linux64"), "x86_64-linux", "so")
        );
        assert_eq!(
            folders("x86_64-win7-windows-gnu"),
            (Some("win64"), "x86_64-windows", "dll")
        );
        assert_eq!(
            folders("i686-pc-windows-msvc"),
            (Some("win32"), "x86-windows", "dll")
        );
        assert_eq!(
            folders("x86_64-apple-darwin"),
            (Some("darwin64"), "x86_64-darwin", "dylib")
        );
        assert_eq!(
            folders("aarch64-apple-darwin"),
            (None, "aarch64-darwin", "dylib")
        );
        assert_eq!(
            folders("aarch64-unknown-linux-gnu"),
            (None, "aarch64-linux", "so")
        );
    }

    #[test]
    fn targets_fmi_names_no_platform_for_are_refused() {
        let err = Platform::of_target("wasm32-unknown-unknown").unwrap_err();
        assert!(err.to_string().contains("none of the systems"), "{err}");
        let err = Platform::of_target("sparc64-unknown-linux-gnu").unwrap_err();
        assert!(err.to_string().contains("\"sparc64\""), "{err}");
    }

    #[test]
    fn every_tuple_of_the_tables_has_its_static_name() {
        for (arch, _, _) in ARCHITECTURES {
            for (os, _, _) in SYSTEMS {
                assert!(
                    Platform::of_parts(arch, os).is_some(),
                    "{arch}-{os} is missing from FMI3_FOLDERS"
                );
            }
        }
        assert_eq!(
            Platform::of_parts("x86_64", "macos").unwrap().fmi3_folder,
            "x86_64-darwin"
        );
    }
}
