//! Builds the FMU cdylibs and packs each into `<modelIdentifier>.fmu`:
//! `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so`,
//! `documentation/index.html`.
//!
//! The XML and the HTML come out of the very binary being packed (the
//! `mrf_fmu_*` symbols of the export layer), so the description, the
//! dispatch table and the GUID cannot disagree.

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

/// `cargo build --release` of the FMU crates.
pub fn build_release(workspace: &Path) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(workspace)
        .args(["build", "--release", "--quiet"]);
    for (package, _) in FMU_CRATES {
        cmd.args(["-p", package]);
    }
    let status = cmd.status().context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build of the FMU crates failed ({status})");
    }
    Ok(())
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

/// Packs one built library into `<out_dir>/<modelIdentifier>.fmu`.
pub fn bundle_library(library: &Path, out_dir: &Path) -> Result<PathBuf> {
    let lib = unsafe { libloading::Library::new(library) }
        .with_context(|| format!("cannot load {}", library.display()))?;
    let (xml, html, id) = unsafe {
        (
            read_text(&lib, b"mrf_fmu_model_description_xml")?,
            read_text(&lib, b"mrf_fmu_documentation_html")?,
            read_text(&lib, b"mrf_fmu_model_identifier")?,
        )
    };
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(format!("{id}.fmu"));
    let file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    zip.start_file(
        format!("binaries/linux64/{id}.so"),
        options.unix_permissions(0o755),
    )?;
    zip.write_all(&std::fs::read(library)?)?;
    zip.start_file("documentation/index.html", options)?;
    zip.write_all(html.as_bytes())?;
    zip.finish()?;
    Ok(path)
}

/// Builds both FMU crates in release and bundles them into `out_dir`.
pub fn build_and_bundle(out_dir: &Path) -> Result<Vec<PathBuf>> {
    let workspace = workspace_root();
    build_release(&workspace)?;
    let release = target_dir(&workspace).join("release");
    FMU_CRATES
        .iter()
        .map(|(_, lib)| bundle_library(&release.join(format!("lib{lib}.so")), out_dir))
        .collect()
}

/// Paths of the two bundled FMUs in `dir`.
pub fn fmu_paths(dir: &Path) -> (PathBuf, PathBuf) {
    (
        dir.join("MrfBearingPlant.fmu"),
        dir.join("IgwoPidController.fmu"),
    )
}
