//! Which sources a bundled FMU was built from, so that a test never runs
//! an FMU older than the working tree without saying so.
//!
//! `bundle` writes `<Model>.fmu.sources` beside each `.fmu`: the cargo
//! package of its binary and a SHA-256 over every file of that package and
//! of the workspace packages it depends on by path (transitively), and
//! `Cargo.lock`. The tests recompute it and refuse a stale FMU with the
//! command that rebuilds it.

use anyhow::{bail, Context, Result};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The record beside `fmu`.
pub fn record_path(fmu: &Path) -> PathBuf {
    let mut name = fmu.file_name().unwrap_or_default().to_os_string();
    name.push(".sources");
    fmu.with_file_name(name)
}

/// The workspace's packages: name -> (folder, names of the workspace
/// packages it depends on by path).
fn workspace_packages(workspace: &Path) -> Result<BTreeMap<String, (PathBuf, Vec<String>)>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = std::process::Command::new(cargo)
        .current_dir(workspace)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .output()
        .context("cannot run cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let metadata: serde_json::Value =
        serde_json::from_slice(&out.stdout).context("cargo metadata printed no JSON")?;
    let mut packages = BTreeMap::new();
    for p in metadata["packages"].as_array().into_iter().flatten() {
        let name = p["name"].as_str().unwrap_or_default().to_owned();
        let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap_or_default());
        let folder = manifest.parent().map(Path::to_path_buf).unwrap_or_default();
        let path_dependencies = p["dependencies"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|d| d["path"].is_string() && d["kind"].is_null())
            .filter_map(|d| d["name"].as_str().map(str::to_owned))
            .collect();
        packages.insert(name, (folder, path_dependencies));
    }
    Ok(packages)
}

/// The files of `folder`, without nested packages' build output or hidden folders.
fn files_under(folder: &Path, into: &mut BTreeSet<PathBuf>) -> Result<()> {
    for entry in
        std::fs::read_dir(folder).with_context(|| format!("cannot read {}", folder.display()))?
    {
        let entry = entry?;
        let path = entry.path();
        let name = entry.file_name();
        if name.to_string_lossy().starts_with('.') || name == "target" {
            continue;
        }
        if entry.file_type()?.is_dir() {
            files_under(&path, into)?;
        } else {
            into.insert(path);
        }
    }
    Ok(())
}

/// The fingerprint of the sources of `package`'s binary in `workspace`.
pub fn of_package(workspace: &Path, package: &str) -> Result<String> {
    let packages = workspace_packages(workspace)?;
    let (mut todo, mut seen) = (vec![package.to_owned()], BTreeSet::new());
    let mut files = BTreeSet::new();
    while let Some(name) = todo.pop() {
        if !seen.insert(name.clone()) {
            continue;
        }
        let Some((folder, dependencies)) = packages.get(&name) else {
            bail!(
                "{name} is not a package of the workspace {}",
                workspace.display()
            );
        };
        // A package's own folder may hold other packages (tests/broken-fmus):
        // only what is not another package's belongs to it.
        let mut own = BTreeSet::new();
        files_under(folder, &mut own)?;
        let nested: Vec<&PathBuf> = packages
            .values()
            .map(|(f, _)| f)
            .filter(|f| *f != folder && f.starts_with(folder))
            .collect();
        files.extend(
            own.into_iter()
                .filter(|f| !nested.iter().any(|n| f.starts_with(n))),
        );
        todo.extend(dependencies.iter().cloned());
    }
    files.insert(workspace.join("Cargo.lock"));
    files.insert(workspace.join("Cargo.toml"));
    let mut hash = Sha256::new();
    for file in &files {
        let relative = file.strip_prefix(workspace).unwrap_or(file);
        hash.update(relative.to_string_lossy().as_bytes());
        hash.update([0]);
        let bytes =
            std::fs::read(file).with_context(|| format!("cannot read {}", file.display()))?;
        hash.update((bytes.len() as u64).to_le_bytes());
        hash.update(&bytes);
    }
    Ok(hash.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Writes the record of `fmu`, built from `package`.
pub fn record(workspace: &Path, fmu: &Path, package: &str) -> Result<()> {
    let text = format!(
        "package {package}\nsha256 {}\n",
        of_package(workspace, package)?
    );
    let path = record_path(fmu);
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Ok if `fmu` was bundled from the sources now in `workspace`; otherwise
/// an error that says what to run.
pub fn ensure_current(workspace: &Path, fmu: &Path) -> Result<()> {
    let rebuild = "run `cargo run -p mrf-tools -- bundle` (./test.sh does)";
    let path = record_path(fmu);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "{} has no record of its sources ({} is missing): {rebuild}",
            fmu.display(),
            path.display()
        )
    })?;
    let field = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key).map(str::trim))
            .with_context(|| format!("{} has no `{key}` line", path.display()))
    };
    let (package, recorded) = (field("package ")?, field("sha256 ")?);
    let now = of_package(workspace, package)?;
    if now != recorded {
        bail!(
            "{} is stale: it was built from other sources of {package} than the working tree's: {rebuild}",
            fmu.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A change to a file of a dependency changes the fingerprint; a file
    /// of an unrelated package does not.
    #[test]
    fn the_fingerprint_follows_the_dependency_closure() {
        let dir = tempfile::tempdir().unwrap();
        let w = dir.path();
        let write = |p: &str, text: &str| {
            let p = w.join(p);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        };
        write(
            "Cargo.toml",
            "[workspace]\nmembers = [\"a\", \"b\", \"c\"]\nresolver = \"2\"\n",
        );
        write("a/Cargo.toml", "[package]\nname = \"a\"\nversion = \"0.1.0\"\nedition = \"2021\"\n[dependencies]\nb = { path = \"../b\" }\n");
        write("a/src/lib.rs", "pub fn a() {}\n");
        write(
            "b/Cargo.toml",
            "[package]\nname = \"b\"\nversion = \"0.1.0\"\nedition = \"2021\"\n",
        );
        write("b/src/lib.rs", "pub fn b() {}\n");
        write(
            "c/Cargo.toml",
            "[package]\nname = \"c\"\nversion = \"0.1.0\"\nedition = \"2021\"\n",
        );
        write("c/src/lib.rs", "pub fn c() {}\n");
        write("Cargo.lock", "version = 3\n");
        let before = of_package(w, "a").unwrap();
        write("c/src/lib.rs", "pub fn c() { let _ = 1; }\n");
        assert_eq!(of_package(w, "a").unwrap(), before);
        write("b/src/lib.rs", "pub fn b() { let _ = 2; }\n");
        assert_ne!(of_package(w, "a").unwrap(), before);

        let fmu = w.join("A.fmu");
        std::fs::write(&fmu, b"zip").unwrap();
        record(w, &fmu, "a").unwrap();
        ensure_current(w, &fmu).unwrap();
        write("a/src/lib.rs", "pub fn a() { let _ = 3; }\n");
        let stale = ensure_current(w, &fmu).unwrap_err().to_string();
        assert!(stale.contains("A.fmu is stale"), "{stale}");
        std::fs::remove_file(record_path(&fmu)).unwrap();
        let missing = format!("{:#}", ensure_current(w, &fmu).unwrap_err());
        assert!(
            missing.contains("has no record of its sources"),
            "{missing}"
        );
    }
}
