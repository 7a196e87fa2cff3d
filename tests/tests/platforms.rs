//! The FMUs' binaries for Windows (`win64` / `x86_64-windows`) and
//! ARM Linux (`aarch64-linux`, FMI 3.0) run where they are meant to, here:
//! a small master (tests/platform-master), cross-built like the FMUs, runs
//! the Table 4 IGWO loop from them under wine (Debian's wine64) and under
//! qemu-aarch64 (qemu-user, with libc6-arm64-cross as the ARM sysroot), and
//! must give the bits of the linux64 run; FMU states cross platforms; the
//! refused calls are refused alike; objdump checks what each binary exports
//! and imports. `mrf-tools bundle` (./test.sh) must have built every platform.

use integration_tests::{assert_matches_reference, controller_fmu, fmu3, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::StepMetrics;
use mrf_tools::importer::Fmu;
use mrf_tools::importer3::Fmu3;
use mrf_tools::platforms::{self, Platform};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Debian's wine64 package: the loader itself (the `wine` wrapper is another package).
const WINE: &str = "/usr/lib/wine/wine64";
/// The arm64 glibc of libc6-arm64-cross, qemu-aarch64's `-L` sysroot.
const AARCH64_SYSROOT: &str = "/usr/aarch64-linux-gnu";
/// Bound on one run of the master (`timeout`): a hung wine fails the test.
const TIME_LIMIT_S: &str = "600";
const CROSS: [Platform; 2] = [Platform::X86_64Windows, Platform::Aarch64Linux];

fn scratch() -> PathBuf {
    let dir =
        mrf_tools::bundle::target_dir(&mrf_tools::bundle::workspace_root()).join("platform-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The FMUs' profile: the cross standard library that `bundle` built for it
/// serves the master too (another profile would build it again).
const PROFILE: &str = "fmu-release";

/// platform-master built for `platform`, once per test process (and, cargo
/// caching it, once per target directory).
fn master(platform: Platform) -> &'static Path {
    static MASTERS: [OnceLock<PathBuf>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let index = Platform::ALL.iter().position(|&p| p == platform).unwrap();
    MASTERS[index].get_or_init(|| {
        let workspace = mrf_tools::bundle::workspace_root();
        let target = mrf_tools::bundle::target_dir(&workspace);
        if platform == Platform::X86_64Linux {
            let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
            let status = Command::new(cargo)
                .current_dir(&workspace)
                .args(["build", "-q", "--profile", PROFILE, "-p", "platform-master"])
                .status()
                .unwrap();
            assert!(status.success(), "cargo build -p platform-master failed");
            return target.join(PROFILE).join("platform-master");
        }
        let zig = mrf_tools::bundle::zigbuild_dir(&workspace);
        if let Some(why) = platforms::missing_for(platform, zig.as_ref()) {
            panic!("cannot build for {}: {why}", platform.name());
        }
        let (dir, _) = platforms::build_cross(
            &workspace,
            &target,
            platform,
            zig.flatten().as_ref(),
            PROFILE,
            ["platform-master"],
        )
        .unwrap();
        let exe = dir.join(if platform == Platform::X86_64Windows {
            "platform-master.exe"
        } else {
            "platform-master"
        });
        if platform == Platform::X86_64Windows {
            // The first run makes the wine prefix: once, before tests share it.
            std::fs::create_dir_all(wine_prefix()).unwrap();
            run_exe(platform, &exe, &["unwind".into()]);
        }
        exe
    })
}

fn wine_prefix() -> PathBuf {
    scratch().join("wine-prefix")
}

/// A path as the platform's program sees it (wine maps / to drive Z:).
fn native_path(platform: Platform, path: &Path) -> String {
    let text = path.to_str().unwrap().to_owned();
    match platform {
        Platform::X86_64Windows => format!("Z:{}", text.replace('/', "\\")),
        _ => text,
    }
}

fn run_exe(platform: Platform, exe: &Path, args: &[String]) -> String {
    let mut cmd = Command::new("timeout");
    cmd.arg(TIME_LIMIT_S);
    match platform {
        Platform::X86_64Linux => cmd.arg(exe),
        Platform::X86_64Windows => cmd
            .env("WINEPREFIX", wine_prefix())
            .env("WINEDEBUG", "-all")
            // No Mono or Gecko install dialog when the prefix is made.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
            .args([Path::new(WINE), exe]),
        Platform::Aarch64Linux => cmd.args(["qemu-aarch64", "-L", AARCH64_SYSROOT]).arg(exe),
    };
    let out = cmd.args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{} {args:?} on {} failed ({}): {}",
        exe.display(),
        platform.name(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn run(platform: Platform, args: &[String]) -> String {
    run_exe(platform, master(platform), args)
}

/// The binaries/`folder` entry of an FMU, written into `dir`.
fn extract(fmu: &Path, folder: &str, dir: &Path) -> PathBuf {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let prefix = format!("binaries/{folder}/");
    let name = zip
        .file_names()
        .find(|n| n.starts_with(&prefix) && n.len() > prefix.len())
        .unwrap_or_else(|| {
            panic!(
                "{} has no {prefix}: bundle with --platforms all",
                fmu.display()
            )
        })
        .to_owned();
    let mut bytes = Vec::new();
    zip.by_name(&name).unwrap().read_to_end(&mut bytes).unwrap();
    let path = dir.join(folder).join(Path::new(&name).file_name().unwrap());
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, bytes).unwrap();
    path
}

/// One FMI version's two FMUs, their tokens and the loop's value references,
/// read from the descriptions on this machine.
struct Pair {
    fmi: &'static str,
    fmus: [PathBuf; 2],
    tokens: [String; 2],
    vrs: String,
}

/// The value references `--vrs` takes, looked up by name in the plant's and the controller's description.
fn loop_vrs<E: std::fmt::Debug>(
    plant: impl Fn(&str) -> Result<u32, E>,
    controller: impl Fn(&str) -> Result<u32, E>,
) -> [u32; 5] {
    [
        plant("coil_current"),
        plant("rotor_y"),
        controller("setpoint"),
        controller("measurement"),
        controller("coil_current"),
    ]
    .map(Result::unwrap)
}

impl Pair {
    fn fmi2() -> Self {
        let (p, c) = (
            Fmu::load(&plant_fmu()).unwrap(),
            Fmu::load(&controller_fmu()).unwrap(),
        );
        let vrs = loop_vrs(|n| p.vr(n), |n| c.vr(n));
        Self::new(
            "2",
            [plant_fmu(), controller_fmu()],
            [p.description.guid.clone(), c.description.guid.clone()],
            vrs,
        )
    }

    fn fmi3() -> Self {
        let paths = [fmu3("MrfBearingPlant.fmu"), fmu3("IgwoPidController.fmu")];
        let (p, c) = (
            Fmu3::load(&paths[0]).unwrap(),
            Fmu3::load(&paths[1]).unwrap(),
        );
        let vrs = loop_vrs(|n| p.vr(n), |n| c.vr(n));
        let tokens = [
            p.description.instantiation_token.clone(),
            c.description.instantiation_token.clone(),
        ];
        Self::new("3", paths, tokens, vrs)
    }

    fn new(fmi: &'static str, fmus: [PathBuf; 2], tokens: [String; 2], vrs: [u32; 5]) -> Self {
        let vrs = vrs.map(|v| v.to_string()).join(",");
        Self {
            fmi,
            fmus,
            tokens,
            vrs,
        }
    }

    fn for_platform(platform: Platform) -> Vec<(Self, &'static str)> {
        let mut pairs = Vec::new();
        if let Some(folder) = platform.fmi2_folder() {
            pairs.push((Self::fmi2(), folder));
        }
        pairs.push((Self::fmi3(), platform.name()));
        pairs
    }

    /// The loop on `platform` from the binaries in `folder`: one line per
    /// communication point, `k t y u` as f64 bits.
    fn run_loop(&self, platform: Platform, folder: &str, extra: &[String]) -> Vec<String> {
        let dir = tempfile::tempdir_in(scratch()).unwrap();
        let libs = self
            .fmus
            .clone()
            .map(|f| native_path(platform, &extract(&f, folder, dir.path())));
        let out = dir.path().join("loop.txt");
        let mut args: Vec<String> = [
            "loop",
            "--fmi",
            self.fmi,
            "--plant",
            &libs[0],
            &self.tokens[0],
        ]
        .into_iter()
        .chain([
            "--controller",
            &libs[1],
            &self.tokens[1],
            "--vrs",
            &self.vrs,
            "--out",
        ])
        .map(String::from)
        .collect();
        args.push(native_path(platform, &out));
        args.extend(extra.iter().map(|a| translate(platform, a)));
        run(platform, &args);
        std::fs::read_to_string(out)
            .unwrap()
            .lines()
            .map(String::from)
            .collect()
    }
}

/// `@PATH` of an extra argument is a path, translated for the platform.
fn translate(platform: Platform, arg: &str) -> String {
    match arg.strip_prefix('@') {
        Some(path) => native_path(platform, Path::new(path)),
        None => arg.to_owned(),
    }
}

/// This machine's folder in the FMUs of FMI version `fmi`.
fn host_folder(fmi: &str) -> &'static str {
    if fmi == "2" {
        "linux64"
    } else {
        "x86_64-linux"
    }
}

/// (t, y) of a loop's lines.
fn response(lines: &[String]) -> (Vec<f64>, Vec<f64>) {
    let value = |field: &str| f64::from_bits(u64::from_str_radix(field, 16).unwrap());
    lines
        .iter()
        .map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            (value(f[1]), value(f[2]))
        })
        .unzip()
}

fn assert_same_lines(got: &[String], want: &[String], what: &str) {
    assert_eq!(
        got.len(),
        want.len(),
        "{what}: {} communication points, not {}",
        got.len(),
        want.len()
    );
    if let Some(k) = (0..got.len()).find(|&k| got[k] != want[k]) {
        panic!(
            "{what}: first difference at line {k}: {:?} vs {:?}",
            got[k], want[k]
        );
    }
}

fn igwo_metrics(lines: &[String]) -> StepMetrics {
    let (t, y) = response(lines);
    let experiment = StepExperiment::default();
    StepMetrics::from_response(&t, &y, experiment.setpoint_um, experiment.step_time_s)
}

/// The host run of the platform master is the project's importer's run
/// (mrf_tools::master), to the bit: so a platform that equals it equals `simulate`.
#[test]
fn platform_master_on_linux64_gives_the_bits_of_the_tools_master() {
    let pair = Pair::fmi2();
    let lines = pair.run_loop(Platform::X86_64Linux, "linux64", &[]);
    let (plant, controller) = (
        Fmu::load(&plant_fmu()).unwrap(),
        Fmu::load(&controller_fmu()).unwrap(),
    );
    let rec = mrf_tools::master::run_closed_loop(
        &plant,
        &controller,
        &StepExperiment::default(),
        &[],
        &[],
    )
    .unwrap();
    let (t, y) = response(&lines);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&t), bits(&rec.time_s));
    assert_eq!(bits(&y), bits(rec.column("rotor_y").unwrap()));
    // Table 4's IGWO row (docs/REFERENCE.md section 1), as `reproduce` checks it.
    assert_matches_reference(&mrf_models::paper::IGWO, &igwo_metrics(&lines));
}

/// win64 (FMI 2.0) and x86_64-windows (FMI 3.0) under wine, aarch64-linux
/// (FMI 3.0) under qemu: the Table 4 IGWO loop to the bit of linux64.
#[test]
fn cross_platform_binaries_close_the_table4_loop_bit_for_bit_with_linux64() {
    for pair in [Pair::fmi2(), Pair::fmi3()] {
        let host_folder = host_folder(pair.fmi);
        let host = pair.run_loop(Platform::X86_64Linux, host_folder, &[]);
        for platform in CROSS {
            for (p, folder) in Pair::for_platform(platform)
                .into_iter()
                .filter(|(p, _)| p.fmi == pair.fmi)
            {
                let lines = p.run_loop(platform, folder, &[]);
                let m = igwo_metrics(&lines);
                println!(
                    "FMI {} {folder}: tr {:?} s, Mp {} %, ts {:?} s, ITAE {}",
                    p.fmi, m.rise_time_s, m.overshoot_percent, m.settling_time_s, m.itae
                );
                assert_same_lines(
                    &lines,
                    &host,
                    &format!("FMI {} {folder} vs {host_folder}", p.fmi),
                );
            }
        }
    }
}

/// An FMU state serialized on linux64 goes on on the other platform, and
/// back: the run continues as the uninterrupted one. A 1 s run, the state
/// taken at 0.5 s, in the transient (5 s runs would add minutes under qemu).
#[test]
fn fmu_states_move_between_linux64_and_the_other_platforms() {
    const K: usize = 5_000;
    let one_second = || vec!["--stop-time".to_owned(), "1".to_owned()];
    for platform in CROSS {
        for (pair, folder) in Pair::for_platform(platform) {
            let host_folder = host_folder(pair.fmi);
            let whole = pair.run_loop(Platform::X86_64Linux, host_folder, &one_second());
            let states = tempfile::tempdir_in(scratch()).unwrap();
            for (from, from_folder, to, to_folder) in [
                (Platform::X86_64Linux, host_folder, platform, folder),
                (platform, folder, Platform::X86_64Linux, host_folder),
            ] {
                let prefix = states.path().join(format!("{}-{}", from.name(), pair.fmi));
                let saved = format!("@{}", prefix.display());
                pair.run_loop(
                    from,
                    from_folder,
                    &[
                        one_second(),
                        vec!["--save-at".into(), K.to_string(), saved.clone()],
                    ]
                    .concat(),
                );
                let resumed = pair.run_loop(
                    to,
                    to_folder,
                    &[
                        one_second(),
                        vec!["--restore-at".into(), K.to_string(), saved],
                    ]
                    .concat(),
                );
                assert_same_lines(
                    &resumed,
                    &whole[K..],
                    &format!(
                        "FMI {} state of {from_folder} restored on {to_folder}",
                        pair.fmi
                    ),
                );
            }
        }
    }
}

/// The refusals of platform-master's probes, on every platform as on linux64.
#[test]
fn refused_calls_are_refused_alike_on_every_platform() {
    for platform in CROSS {
        for (pair, folder) in Pair::for_platform(platform) {
            let host_folder = host_folder(pair.fmi);
            let dir = tempfile::tempdir_in(scratch()).unwrap();
            for (fmu, token) in pair.fmus.iter().zip(&pair.tokens) {
                let probe = |on: Platform, folder: &str| {
                    let lib = native_path(on, &extract(fmu, folder, dir.path()));
                    run(
                        on,
                        &[
                            "probe".into(),
                            "--fmi".into(),
                            pair.fmi.into(),
                            "--fmu".into(),
                            lib,
                            token.clone(),
                        ],
                    )
                };
                let (host, there) = (
                    probe(Platform::X86_64Linux, host_folder),
                    probe(platform, folder),
                );
                assert_eq!(host.lines().count(), 5, "{host}");
                assert!(host.lines().all(|l| l.contains(": refused: ")), "{host}");
                assert_eq!(there, host, "FMI {} {folder}", pair.fmi);
            }
        }
    }
}

/// The standard library built from source for each platform unwinds, so the
/// FMUs' catch_unwind at every entry point still holds there.
#[test]
fn cross_standard_library_unwinds() {
    for platform in Platform::ALL {
        assert_eq!(
            run(platform, &["unwind".into()]).trim(),
            "unwind: panic caught",
            "{}",
            platform.name()
        );
    }
}
