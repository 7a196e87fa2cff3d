//! What both importers do with an FMU's archive: read its model
//! description with errors that name the file, tell where in the XML a
//! parser error is, and unpack into folders that an interrupted program
//! can still remove.

use anyhow::{anyhow, bail, Result};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The text of `modelDescription.xml` at the top of the FMU at `path`.
pub fn read_model_description(path: &Path) -> Result<String> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| anyhow!("cannot open {shown}: {e}"))?;
    let mut archive = zip::ZipArchive::new(file)
        .map_err(|e| anyhow!("{shown} is not an FMU (not a zip archive: {e})"))?;
    let mut entry = match archive.by_name("modelDescription.xml") {
        Ok(entry) => entry,
        Err(zip::result::ZipError::FileNotFound) => {
            bail!("{shown} has no modelDescription.xml at the top of its archive")
        }
        Err(e) => bail!("{shown}: cannot read modelDescription.xml: {e}"),
    };
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut entry, &mut xml)
        .map_err(|e| anyhow!("{shown}: cannot read modelDescription.xml: {e}"))?;
    Ok(xml)
}

/// The names of the files in the FMU's archive at `path` (its folders
/// left out), in the archive's order.
pub fn archive_files(path: &Path) -> Result<Vec<String>> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| anyhow!("cannot open {shown}: {e}"))?;
    let archive = zip::ZipArchive::new(file)
        .map_err(|e| anyhow!("{shown} is not an FMU (not a zip archive: {e})"))?;
    Ok(archive
        .file_names()
        .filter(|name| !name.ends_with('/'))
        .map(str::to_owned)
        .collect())
}

/// Where in an FMU's archive the binary the importers load is: Linux on
/// x86_64, `binaries/linux64/` (FMI 2.0 2.3) or `binaries/x86_64-linux/`
/// (FMI 3.0 2.5.1), `<modelIdentifier>.so`.
pub fn binary_in_archive(fmi3: bool, model_identifier: &str) -> String {
    let platform = if fmi3 { "x86_64-linux" } else { "linux64" };
    format!("binaries/{platform}/{model_identifier}.so")
}

/// Loads the binary at `binary` (an archive path, [`binary_in_archive`]) of
/// the FMU at `fmu`, unpacked into `dir`. Errors name the archive path,
/// never the temporary folder, which is gone by the time they are read.
pub fn load_binary(fmu: &Path, dir: &Path, binary: &str) -> Result<libloading::Library> {
    let unpacked = dir.join(binary);
    if !unpacked.is_file() {
        bail!(
            "{}: its archive has no {binary}, the binary for Linux on x86_64",
            fmu.display()
        );
    }
    // SAFETY: loading the FMU's binary runs no code of ours but its initialisers.
    unsafe { libloading::Library::new(&unpacked) }.map_err(|e| {
        // dlerror() starts with the unpacked path: said once, as the archive's.
        let reason = e.to_string();
        let reason = reason
            .strip_prefix(&format!("{}: ", unpacked.display()))
            .unwrap_or(&reason)
            .replace(&format!("{}/", dir.display()), "");
        anyhow!("{}: cannot load {binary}: {reason}", fmu.display())
    })
}

/// `error` of reading the description `xml` with `reader`, as
/// "modelDescription.xml line L, column C: error": where the parser failed,
/// or else the end of the element being read. The parser's message is taken
/// as text: quick-xml's errors repeat their cause as their source, so a chain
/// would print it twice.
pub fn xml_error(
    xml: &str,
    reader: &quick_xml::Reader<&[u8]>,
    error: impl std::fmt::Display,
) -> anyhow::Error {
    let position = match reader.error_position() {
        0 => reader.buffer_position(),
        p => p,
    };
    at_position(xml, position, error)
}

fn at_position(xml: &str, position: u64, error: impl std::fmt::Display) -> anyhow::Error {
    let end = usize::try_from(position).map_or(xml.len(), |p| p.min(xml.len()));
    let before = &xml.as_bytes()[..end];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count()
        + 1;
    anyhow!("modelDescription.xml line {line}, column {column}: {error}")
}

/// The folder that holds every extraction folder of this process once
/// [`gather_extraction_folders`] was called.
static EXTRACTION_ROOT: OnceLock<PathBuf> = OnceLock::new();

/// From now on, FMUs of this process are unpacked inside one folder (in the
/// temporary folder, named after the process), which
/// [`remove_extraction_folders`] removes at once: what a program calls at its
/// start so that a signal handler can clean up what `Drop` no longer will.
/// Returns that folder (child processes given it as TMPDIR nest theirs in it).
pub fn gather_extraction_folders() -> Result<&'static Path> {
    if let Some(root) = EXTRACTION_ROOT.get() {
        return Ok(root);
    }
    let root = tempfile::Builder::new()
        .prefix(&format!("fmu-check-{}-", std::process::id()))
        .tempdir()
        .map_err(|e| anyhow!("cannot make a temporary folder: {e}"))?
        .keep();
    Ok(EXTRACTION_ROOT.get_or_init(|| root))
}

/// The folder of [`gather_extraction_folders`], if it was called.
pub fn extraction_root() -> Option<&'static Path> {
    EXTRACTION_ROOT.get().map(PathBuf::as_path)
}

/// Removes every extraction folder of this process (and of its children
/// that nest theirs in it), if [`gather_extraction_folders`] was called.
pub fn remove_extraction_folders() {
    if let Some(root) = EXTRACTION_ROOT.get() {
        let _ = std::fs::remove_dir_all(root);
    }
}

/// A new temporary folder to unpack one FMU into.
pub fn extraction_folder() -> Result<tempfile::TempDir> {
    let builder = tempfile::Builder::new().prefix("fmu-").to_owned();
    match EXTRACTION_ROOT.get() {
        Some(root) => builder.tempdir_in(root),
        None => builder.tempdir(),
    }
    .map_err(|e| anyhow!("cannot make a temporary folder to unpack the FMU into: {e}"))
}

/// The `file:` URI of an absolute path (RFC 8089, RFC 3986 2.1: every byte
/// but the unreserved ones and `/` percent-encoded), as FMI 2.0 2.1.6 gives
/// fmuResourceLocation: `file:///tmp/a%20b/resources`.
pub fn file_uri(path: &Path) -> String {
    use std::os::unix::ffi::OsStrExt;
    let mut uri = String::from("file://");
    for &b in path.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(char::from(b));
        } else {
            uri += &format!("%{b:02X}");
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_xml_error_is_placed_by_line_and_column() {
        let xml = "<a>\n  <b x=\"1\">\n</a>";
        let position = xml.find("</a>").unwrap() as u64;
        let message = at_position(xml, position, "ill-formed document").to_string();
        assert_eq!(
            message,
            "modelDescription.xml line 3, column 1: ill-formed document"
        );
        let message = at_position(xml, 6, "x").to_string();
        assert!(message.contains("line 2, column 3"), "{message}");
    }

    /// The unpacked folder is gone when the error is read: it names the
    /// archive's path of the binary, and the FMU.
    #[test]
    fn a_binary_that_cannot_load_is_named_by_its_archive_path() {
        let dir = tempfile::tempdir().unwrap();
        let fmu = Path::new("X.fmu");
        let binary = binary_in_archive(false, "M");
        let missing = load_binary(fmu, dir.path(), &binary)
            .unwrap_err()
            .to_string();
        assert_eq!(
            missing,
            "X.fmu: its archive has no binaries/linux64/M.so, the binary for Linux on x86_64"
        );
        std::fs::create_dir_all(dir.path().join("binaries/linux64")).unwrap();
        std::fs::write(dir.path().join(&binary), "not a library").unwrap();
        let unloadable = load_binary(fmu, dir.path(), &binary)
            .unwrap_err()
            .to_string();
        assert!(
            unloadable.starts_with("X.fmu: cannot load binaries/linux64/M.so: ")
                && !unloadable.contains(&dir.path().display().to_string())
                && unloadable.matches("M.so").count() == 1,
            "{unloadable}"
        );
        assert_eq!(binary_in_archive(true, "M"), "binaries/x86_64-linux/M.so");
    }

    #[test]
    fn resource_locations_are_percent_encoded_file_uris() {
        // FMI 2.0 2.1.6: fmuResourceLocation is a URI (RFC 3986).
        assert_eq!(
            file_uri(std::path::Path::new("/tmp/a b%/résources")),
            "file:///tmp/a%20b%25/r%C3%A9sources"
        );
    }
}
