//! The repository stands on its own: code, tests and scripts cite only
//! what a clone has (`docs/REFERENCE.md`, the standard's clauses), never a
//! file outside it nor the issue tracker; and its code comes in files a
//! reader can hold.

use std::path::Path;

/// The tracked files of `kinds` (extensions), relative to the workspace.
fn tracked(workspace: &Path, kinds: &[&str]) -> Vec<String> {
    let out = std::process::Command::new("git")
        .current_dir(workspace)
        .args(["ls-files"])
        .output()
        .expect("git is installed");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|f| kinds.iter().any(|k| f.ends_with(k)))
        .map(str::to_owned)
        .collect()
}

/// A reference to what a clone does not have, in `line`.
fn outside_reference(line: &str) -> Option<&'static str> {
    let lower = line.to_lowercase();
    if line.contains("shared/") || line.contains("../shared") {
        return Some("a file outside the repository (shared/)");
    }
    if let Some(at) = line.find("REFERENCE.md") {
        if !line[..at].ends_with("docs/") {
            return Some("REFERENCE.md outside docs/");
        }
    }
    let mut rest = lower.as_str();
    while let Some(at) = rest.find("issue ") {
        if rest[at + 6..].starts_with(|c: char| c.is_ascii_digit()) {
            return Some("the issue tracker (\"issue N\")");
        }
        rest = &rest[at + 6..];
    }
    None
}

#[test]
fn sources_cite_nothing_outside_the_repository() {
    let workspace = mrf_tools::bundle::workspace_root();
    let mut found = Vec::new();
    for file in tracked(&workspace, &[".rs", ".py", ".sh", ".toml"]) {
        if file == "tests/tests/repository.rs" {
            continue;
        }
        let text = std::fs::read_to_string(workspace.join(&file)).unwrap_or_default();
        for (n, line) in text.lines().enumerate() {
            if let Some(what) = outside_reference(line) {
                found.push(format!("{file}:{}: {what}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "references outside the repository:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_rule_catches_what_it_should() {
    assert!(outside_reference("see REFERENCE.md section 1").is_some());
    assert!(outside_reference("see docs/REFERENCE.md section 1").is_none());
    assert!(outside_reference("// Issue 4 acceptance").is_some());
    assert!(outside_reference("an issue that is open").is_none());
    assert!(outside_reference("`shared/paper/x.md`").is_some());
}

/// Library and program sources stay under 600 lines of code a file
/// (integration tests under `tests/tests`, one scenario per function, are
/// exempt). Doc comments do not count: rustdoc and its runnable examples
/// must sit on the items they document (the `Model` trait's file is 715
/// lines, 136 of them code).
#[test]
fn source_files_stay_under_600_lines() {
    let workspace = mrf_tools::bundle::workspace_root();
    let is_doc = |line: &&str| {
        let line = line.trim_start();
        line.starts_with("///") || line.starts_with("//!")
    };
    let long: Vec<String> = tracked(&workspace, &[".rs"])
        .into_iter()
        .filter(|f| !f.starts_with("tests/tests/"))
        .filter_map(|f| {
            let text = std::fs::read_to_string(workspace.join(&f)).ok()?;
            let lines = text.lines().filter(|l| !is_doc(l)).count();
            (lines > 600).then(|| format!("{f}: {lines} lines of code"))
        })
        .collect();
    assert!(
        long.is_empty(),
        "files over 600 lines:\n{}",
        long.join("\n")
    );
}
