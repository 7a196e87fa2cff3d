//! What several test files of the tools share.

use std::path::PathBuf;

/// `target/<dir>/<name>`, a bundled FMU that must be there, bundled from
/// this source (its fingerprint).
pub fn fmu(dir: &str, name: &str) -> PathBuf {
    let p = mrf_tools::bundle::target_dir(&mrf_tools::bundle::workspace_root())
        .join(dir)
        .join(name);
    assert!(
        p.exists(),
        "{} is missing: ./test.sh bundles it",
        p.display()
    );
    let workspace = mrf_tools::bundle::workspace_root();
    if let Err(e) = mrf_tools::fingerprint::ensure_current(&workspace, &p) {
        panic!("{e:#} (./test.sh bundles the FMUs of the tests)");
    }
    p
}
