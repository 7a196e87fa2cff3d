//! Reading the model's description out of its built library, and packing
//! the `.fmu` (a zip file).
//!
//! The description and the documentation come out of the very library
//! being packed (or, for a platform this machine cannot load, the same
//! crate built for this machine): fmu-export's `export_fmu!` exports them as
//! `fmu_export_*` functions, generated from the model's variable table, so
//! the description, the dispatch table and the GUID cannot disagree.

use crate::{FmiVersion, Platform};
use anyhow::{bail, Context, Result};
use std::ffi::{c_char, CStr};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What the export layer says about the model, for one FMI version.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelTexts {
    /// The modelIdentifier: the name of the `.fmu` and of its binaries.
    pub model_identifier: String,
    /// `modelDescription.xml`.
    pub description_xml: String,
    /// `documentation/index.html`.
    pub documentation_html: String,
}

/// The symbol that returns the model identifier.
pub const MODEL_IDENTIFIER_SYMBOL: &str = "fmu_export_model_identifier";

unsafe fn read_text(lib: &libloading::Library, library: &Path, symbol: &str) -> Result<String> {
    let f = unsafe { lib.get::<unsafe extern "C" fn() -> *const c_char>(symbol.as_bytes()) }
        .map_err(|_| {
            anyhow::anyhow!(
                "{} does not export {symbol}: is it an FMU made with fmu-export's export_fmu!?",
                library.display()
            )
        })?;
    let p = unsafe { f() };
    if p.is_null() {
        bail!("{symbol} of {} returned NULL", library.display());
    }
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Loads `library` (built for this machine) and reads its description and
/// documentation of FMI `version`.
pub fn read_model_texts(library: &Path, version: FmiVersion) -> Result<ModelTexts> {
    // SAFETY: loading runs the library's initialisers; an FMU library made
    // with fmu-export has none beyond Rust's, and it is the library the
    // user asked to pack.
    let lib = unsafe { libloading::Library::new(library) }
        .with_context(|| format!("cannot load {}", library.display()))?;
    let (model_identifier, description_xml, documentation_html) = unsafe {
        (
            read_text(&lib, library, MODEL_IDENTIFIER_SYMBOL)?,
            read_text(&lib, library, version.description_symbol())?,
            read_text(&lib, library, version.documentation_symbol())?,
        )
    };
    if description_xml.is_empty() {
        bail!(
            "{model_identifier} has no FMI {} description: its variable table declares no independent variable",
            version.name()
        );
    }
    Ok(ModelTexts {
        model_identifier,
        description_xml,
        documentation_html,
    })
}

/// The files under `dir`, as (path inside it with `/`, path on disk), sorted.
pub fn files_under(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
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

/// What goes into one `.fmu`.
#[derive(Debug, Clone)]
pub struct FmuContents<'a> {
    /// The FMI version.
    pub version: FmiVersion,
    /// The description and documentation.
    pub texts: &'a ModelTexts,
    /// The libraries, one per platform, in the order they are packed; a
    /// platform `version` names no folder for is left out.
    pub binaries: &'a [(Platform, PathBuf)],
    /// The folder of the crate: its `resources/` go into the FMU's
    /// `resources/`, its `documentation/` into `documentation/` (an
    /// `index.html` there replaces the generated one).
    pub crate_dir: Option<&'a Path>,
}

/// Writes `<out_dir>/<modelIdentifier>.fmu`: `modelDescription.xml`, the
/// binaries under `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>`,
/// `documentation/` and `resources/`. Returns its path.
///
/// ```
/// use cargo_fmu::{FmiVersion, FmuContents, ModelTexts, Platform};
/// let dir = tempfile::tempdir()?;
/// let library = dir.path().join("libmy_model.so"); // what `cargo build` wrote
/// std::fs::write(&library, b"\x7fELF")?;
/// let texts = ModelTexts {
///     model_identifier: "MyModel".into(),
///     description_xml: "<fmiModelDescription/>".into(),
///     documentation_html: "<html/>".into(),
/// };
/// let linux = Platform::of_target("x86_64-unknown-linux-gnu")?;
/// let fmu = cargo_fmu::write_fmu(
///     &FmuContents {
///         version: FmiVersion::Three,
///         texts: &texts,
///         binaries: &[(linux, library)],
///         crate_dir: None,
///     },
///     dir.path(),
/// )?;
/// let zip = zip::ZipArchive::new(std::fs::File::open(&fmu)?)?;
/// let names: Vec<&str> = zip.file_names().collect();
/// assert_eq!(
///     names,
///     ["modelDescription.xml", "binaries/x86_64-linux/MyModel.so", "documentation/index.html"]
/// );
/// # Ok::<(), anyhow::Error>(())
/// ```
pub fn write_fmu(contents: &FmuContents, out_dir: &Path) -> Result<PathBuf> {
    let FmuContents {
        version,
        texts,
        binaries,
        crate_dir,
    } = contents;
    let id = &texts.model_identifier;
    let packed: Vec<(String, &PathBuf)> = binaries
        .iter()
        .filter_map(|(platform, library)| {
            let folder = version.platform_folder(platform)?;
            let file = format!("{id}.{}", platform.library_extension);
            Some((format!("binaries/{folder}/{file}"), library))
        })
        .collect();
    if packed.is_empty() {
        bail!(
            "{id}: FMI {} names a folder for none of the platforms built",
            version.name()
        );
    }
    let folder_files = |name: &str| -> Result<Vec<(String, PathBuf)>> {
        match crate_dir.map(|d| d.join(name)).filter(|d| d.is_dir()) {
            Some(dir) => files_under(&dir),
            None => Ok(Vec::new()),
        }
    };
    let documentation = folder_files("documentation")?;
    let resources = folder_files("resources")?;
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("cannot create {}", out_dir.display()))?;
    let path = out_dir.join(format!("{id}.fmu"));
    let file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let read = |file: &Path| {
        std::fs::read(file).with_context(|| format!("cannot read {}", file.display()))
    };
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(texts.description_xml.as_bytes())?;
    for (name, library) in packed {
        zip.start_file(name, options.unix_permissions(0o755))?;
        zip.write_all(&read(library)?)?;
    }
    let own_index = documentation.iter().any(|(name, _)| name == "index.html");
    if !own_index && !texts.documentation_html.is_empty() {
        zip.start_file("documentation/index.html", options)?;
        zip.write_all(texts.documentation_html.as_bytes())?;
    }
    for (folder, files) in [("documentation", documentation), ("resources", resources)] {
        for (name, file) in files {
            zip.start_file(format!("{folder}/{name}"), options)?;
            zip.write_all(&read(&file)?)?;
        }
    }
    zip.finish()?;
    Ok(path)
}
