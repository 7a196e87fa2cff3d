//! objdump-level checks of every binary the bundled FMUs carry.
//! Each exports the FMI functions the linux64 one does; a Windows DLL
//! imports only DLLs every Windows has (no libgcc_s_seh, libstdc++ or
//! libwinpthread DLL a user would lack); a Linux binary needs glibc 2.17 at
//! most (the FMUs load on any Linux since 2014) and no libgcc_s or libstdc++.
//! objdump is binutils' (reads ELF of any architecture); the PE files are
//! read by x86_64-w64-mingw32-objdump (binutils-mingw-w64-x86-64).

use integration_tests::{controller_fmu, fmu3, plant_fmu};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMUs, each with the platform folders it must carry.
fn fmus() -> Vec<(PathBuf, &'static [&'static str])> {
    const FMI2: &[&str] = &["linux64", "win64"];
    const FMI3: &[&str] = &["aarch64-linux", "x86_64-linux", "x86_64-windows"];
    vec![
        (plant_fmu(), FMI2),
        (controller_fmu(), FMI2),
        (fmu3("MrfBearingPlant.fmu"), FMI3),
        (fmu3("IgwoPidController.fmu"), FMI3),
    ]
}

/// (folder, binary written into `dir`) of every binaries/ entry of `fmu`.
fn binaries(fmu: &Path, dir: &Path) -> Vec<(String, PathBuf)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let names: Vec<String> = zip
        .file_names()
        .filter(|n| n.starts_with("binaries/") && !n.ends_with('/'))
        .map(String::from)
        .collect();
    let mut out = Vec::new();
    for name in names {
        let parts: Vec<&str> = name.split('/').collect();
        assert_eq!(parts.len(), 3, "{name}: binaries/<platform>/<file>");
        let path = dir.join(parts[1]).join(parts[2]);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let mut bytes = Vec::new();
        zip.by_name(&name).unwrap().read_to_end(&mut bytes).unwrap();
        std::fs::write(&path, bytes).unwrap();
        out.push((parts[1].to_owned(), path));
    }
    out.sort();
    out
}

fn objdump(program: &str, args: &[&str], file: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?} {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn is_windows(folder: &str) -> bool {
    folder == "win64" || folder.ends_with("-windows")
}

/// The exported fmi2*/fmi3* functions of a binary.
fn fmi_exports(folder: &str, file: &Path) -> BTreeSet<String> {
    let words: Vec<String> = if is_windows(folder) {
        // The export name table: lines "[   3] fmi2DoStep".
        let text = objdump("x86_64-w64-mingw32-objdump", &["-p"], file);
        text.lines()
            .filter_map(|l| {
                l.trim()
                    .strip_prefix('[')
                    .and_then(|r| r.split_once(']'))
                    .map(|(_, n)| n.trim().to_owned())
            })
            .collect()
    } else {
        // Defined dynamic symbols of .text: "... g DF .text ... fmi2DoStep".
        let text = objdump("objdump", &["-T"], file);
        text.lines()
            .filter(|l| l.contains(" .text"))
            .filter_map(|l| l.split_whitespace().last().map(String::from))
            .collect()
    };
    words
        .into_iter()
        .filter(|w| w.starts_with("fmi2") || w.starts_with("fmi3"))
        .collect()
}

#[test]
fn bundled_fmus_carry_every_platform() {
    for (fmu, folders) in fmus() {
        let dir = tempfile::tempdir().unwrap();
        let found: Vec<String> = binaries(&fmu, dir.path())
            .into_iter()
            .map(|(f, path)| {
                println!(
                    "{} {f}: {} bytes",
                    fmu.display(),
                    std::fs::metadata(&path).unwrap().len()
                );
                f
            })
            .collect();
        assert_eq!(
            found,
            *folders,
            "{}: bundle with --platforms all",
            fmu.display()
        );
    }
}

#[test]
fn every_binary_exports_the_fmi_functions_of_the_linux64_one() {
    for (fmu, _) in fmus() {
        let dir = tempfile::tempdir().unwrap();
        let all = binaries(&fmu, dir.path());
        let host = all
            .iter()
            .find(|(f, _)| f == "linux64" || f == "x86_64-linux")
            .unwrap();
        let want = fmi_exports(&host.0, &host.1);
        assert!(
            want.contains("fmi2DoStep") && want.contains("fmi3DoStep"),
            "{want:?}"
        );
        for (folder, file) in &all {
            assert_eq!(
                fmi_exports(folder, file),
                want,
                "{} {folder}",
                fmu.display()
            );
        }
    }
}

/// DLLs every Windows 7 to 11 has (api-ms-win-* are its API sets).
fn is_system_dll(name: &str) -> bool {
    const SYSTEM: [&str; 7] = [
        "kernel32.dll",
        "ntdll.dll",
        "msvcrt.dll",
        "advapi32.dll",
        "ws2_32.dll",
        "userenv.dll",
        "bcrypt.dll",
    ];
    let lower = name.to_ascii_lowercase();
    SYSTEM.contains(&lower.as_str()) || lower.starts_with("api-ms-win-")
}

#[test]
fn windows_dlls_import_only_system_dlls() {
    for (fmu, _) in fmus() {
        let dir = tempfile::tempdir().unwrap();
        for (folder, file) in binaries(&fmu, dir.path())
            .into_iter()
            .filter(|(f, _)| is_windows(f))
        {
            let text = objdump("x86_64-w64-mingw32-objdump", &["-p"], &file);
            let imports: Vec<&str> = text
                .lines()
                .filter_map(|l| l.trim().strip_prefix("DLL Name: "))
                .collect();
            assert!(
                imports
                    .iter()
                    .any(|d| d.eq_ignore_ascii_case("kernel32.dll")),
                "{folder}: {imports:?}"
            );
            let foreign: Vec<_> = imports.iter().filter(|d| !is_system_dll(d)).collect();
            assert!(
                foreign.is_empty(),
                "{} {folder} imports {foreign:?}",
                fmu.display()
            );
        }
    }
}

#[test]
fn linux_binaries_need_glibc_2_17_at_most_and_no_gcc_runtime() {
    for (fmu, _) in fmus() {
        assert_portable_linux_binaries(&fmu);
    }
}

/// The toolkit's examples are built as portable as our FMUs (a user saw
/// they were built for this machine's glibc though zig was there).
#[test]
fn example_fmus_need_glibc_2_17_at_most() {
    let examples = mrf_tools::bundle::default_examples_dir();
    let mut checked = 0;
    for version in ["2.0", "3.0"] {
        let dir = examples.join(version);
        let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run `cargo run -p mrf-tools -- bundle --examples` first (./test.sh does)",
                dir.display()
            )
        });
        for fmu in entries.map(|e| e.unwrap().path()) {
            if fmu.extension().is_some_and(|x| x == "fmu") {
                assert_portable_linux_binaries(&integration_tests::current(fmu));
                checked += 1;
            }
        }
    }
    // Seven examples as FMI 3.0, six as FMI 2.0 (StateSpace is FMI 3.0 only).
    assert_eq!(checked, 13);
}

/// Every Linux binary of `fmu` needs glibc 2.17 at most and no gcc runtime.
fn assert_portable_linux_binaries(fmu: &Path) {
    let dir = tempfile::tempdir().unwrap();
    for (folder, file) in binaries(fmu, dir.path())
        .into_iter()
        .filter(|(f, _)| !is_windows(f))
    {
        let symbols = objdump("objdump", &["-T"], &file);
        let versions: BTreeSet<(u32, u32)> = symbols
            .split("GLIBC_")
            .skip(1)
            .filter_map(|rest| {
                let v: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_digit() || *c == '.')
                    .collect();
                let mut parts = v.split('.').map(|p| p.parse::<u32>());
                match (parts.next(), parts.next()) {
                    (Some(Ok(major)), Some(Ok(minor))) => Some((major, minor)),
                    _ => None,
                }
            })
            .collect();
        let newest = versions.iter().max().copied();
        assert!(
            newest.is_some_and(|v| v <= (2, 17)),
            "{} {folder} needs GLIBC {newest:?}",
            fmu.display()
        );
        let headers = objdump("objdump", &["-p"], &file);
        let needed: Vec<&str> = headers
            .lines()
            .filter_map(|l| l.trim().strip_prefix("NEEDED"))
            .map(str::trim)
            .collect();
        assert!(needed.contains(&"libc.so.6"), "{folder}: {needed:?}");
        assert!(
            !needed
                .iter()
                .any(|n| n.starts_with("libgcc_s") || n.starts_with("libstdc++")),
            "{} {folder}: {needed:?}",
            fmu.display()
        );
    }
}
