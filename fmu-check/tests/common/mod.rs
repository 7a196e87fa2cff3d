//! What the checker's test files share: the FMUs of the workspace they
//! check, bundled by ./test.sh before the tests run.

use std::path::{Path, PathBuf};

/// `target/<dir>/<name>` of the workspace, a bundled FMU that must be there.
/// (`mrf-tools`' own tests also check that it is bundled from this source,
/// by its fingerprint; this crate knows no bundler.)
pub fn fmu(dir: &str, name: &str) -> PathBuf {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-check/ sits in the workspace");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target"));
    let p = target.join(dir).join(name);
    assert!(
        p.exists(),
        "{} is missing: ./test.sh bundles it",
        p.display()
    );
    p
}
