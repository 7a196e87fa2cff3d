//! `mrf-tools bundle`.

use super::prelude::*;
use mrf_tools::platforms::{self, Platform};

/// Build the plant and controller cdylibs (release) and pack them into
/// <modelIdentifier>.fmu files: FMI 2.0 into target/fmu, FMI 3.0 into
/// target/fmu3 (one binary serves both).
#[derive(Args)]
pub struct Args {
    /// Output folder of the FMI 2.0 FMUs [default: target/fmu]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output folder of the FMI 3.0 FMUs [default: <out>3 beside --out, so
    /// target/fmu3, or DIR3 for --out DIR]
    #[arg(long)]
    pub out3: Option<PathBuf>,
    /// Which FMI versions to bundle: 2, 3 or both
    #[arg(long, default_value = "both", value_parser = one_of_names(&["2", "3", "both"]))]
    pub fmi_version: String,
    /// Build for this machine's glibc instead of glibc 2.17 (cargo-zigbuild)
    #[arg(long)]
    pub native: bool,
    /// Bundle these other FMU crates of the workspace instead (for this
    /// machine's glibc), e.g. the broken FMUs of the checker's tests
    #[arg(long = "package", conflicts_with = "examples")]
    pub packages: Vec<String>,
    /// Bundle the example FMUs of examples/fmus/ (the Reference FMUs'
    /// models on the toolkit) instead, for this machine's glibc, into
    /// target/fmu-examples/2.0/ and 3.0/ (or --out/2.0, --out/3.0)
    #[arg(long)]
    pub examples: bool,
    /// Platforms the FMUs carry binaries for, comma-separated: x86_64-linux
    /// (linux64; always, the description comes from it), x86_64-windows
    /// (win64), aarch64-linux (FMI 3.0 only); `all`: every one this machine
    /// can build, saying why not the others
    #[arg(long, default_value = "all", value_delimiter = ',')]
    pub platforms: Vec<String>,
}

pub fn run(
    Args {
        out,
        out3,
        fmi_version,
        native,
        packages,
        examples,
        platforms,
    }: Args,
) -> Result<()> {
    // Before any folder is made: a name that is no platform is a usage error.
    let platforms = named_platforms(&platforms)?;
    if examples {
        let out = out.unwrap_or_else(bundle::default_examples_dir);
        let versions = match fmi_version.as_str() {
            "2" => vec![bundle::FmiVersion::Two],
            "3" => vec![bundle::FmiVersion::Three],
            _ => vec![bundle::FmiVersion::Two, bundle::FmiVersion::Three],
        };
        writable_folder("--out", &out)?;
        print_bundle(bundle::build_and_bundle_examples(&out, &versions)?);
        return Ok(());
    }
    let out = out.unwrap_or_else(bundle::default_fmu_dir);
    let out3 = out3.map_or_else(|| fmi3_folder_beside("--out", &out), Ok)?;
    let two = (bundle::FmiVersion::Two, out.as_path());
    let three = (bundle::FmiVersion::Three, out3.as_path());
    let targets = match fmi_version.as_str() {
        "2" => vec![two],
        "3" => vec![three],
        _ => vec![two, three],
    };
    for (version, dir) in &targets {
        let option = if *version == bundle::FmiVersion::Two {
            "--out"
        } else {
            "--out3"
        };
        writable_folder(option, dir)?;
    }
    if packages.is_empty() {
        let platforms = buildable(platforms)?;
        print_bundle(bundle::build_and_bundle_platforms(
            &targets, native, &platforms,
        )?);
    } else {
        print_bundle(bundle::build_and_bundle_packages(&packages, &targets)?);
    }
    Ok(())
}

/// What `--platforms` names: every platform for `all`, else each name's.
struct NamedPlatforms {
    all: bool,
    asked: Vec<Platform>,
}

/// The platforms of `--platforms`; a name that is none is a usage error.
fn named_platforms(names: &[String]) -> Result<NamedPlatforms> {
    if names.iter().any(|n| n == "all") {
        return Ok(NamedPlatforms {
            all: true,
            asked: Platform::ALL.to_vec(),
        });
    }
    let asked = names
        .iter()
        .map(|n| Platform::parse(n).map_err(|e| usage(format!("--platforms {n}: {e}"))))
        .collect::<Result<_>>()?;
    Ok(NamedPlatforms { all: false, asked })
}

/// Of the platforms named, those this machine can build: for `all`, printing
/// why not the others; a platform named that cannot be built is an error
/// saying why.
fn buildable(NamedPlatforms { all, asked }: NamedPlatforms) -> Result<Vec<Platform>> {
    let zig_dir = bundle::zigbuild_dir(&bundle::workspace_root());
    let mut chosen = vec![Platform::X86_64Linux];
    for platform in asked {
        match platforms::missing_for(platform, zig_dir.as_ref()) {
            None if !chosen.contains(&platform) => chosen.push(platform),
            None => {}
            Some(why) if all => println!("not building {}: {why}", platform.name()),
            Some(why) => bail!("cannot build {}: {why}", platform.name()),
        }
    }
    let names: Vec<_> = chosen.iter().map(|p| p.name()).collect();
    println!("platforms: {}", names.join(", "));
    Ok(chosen)
}
