//! What several test files of the tools share.

use std::path::PathBuf;

/// `target/<dir>/<name>`, a bundled FMU that must be there.
pub fn fmu(dir: &str, name: &str) -> PathBuf {
    let p = mrf_tools::bundle::target_dir(&mrf_tools::bundle::workspace_root())
        .join(dir)
        .join(name);
    assert!(
        p.exists(),
        "{} is missing: ./test.sh bundles it",
        p.display()
    );
    p
}
