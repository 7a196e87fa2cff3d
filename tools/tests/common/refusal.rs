//! What the tests of refused input share: the binary run, one line on
//! stderr checked, and a folder's files to show nothing was written.
//! Included by path (`#[path]`) where used, so other test crates do not
//! carry it unused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn mrf_tools(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mrf-tools"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("mrf-tools runs")
}

/// Exit status `code`, nothing on stdout (no work done), exactly one line on
/// stderr containing every needle; returns that line.
pub fn refused(args: &[&str], code: i32, needles: &[&str]) -> String {
    let out = mrf_tools(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(out.status.code(), Some(code), "{args:?}: {lines:#?}");
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {lines:#?}");
    assert!(
        out.stdout.is_empty(),
        "{args:?} did work before refusing: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let line = lines[0];
    assert!(line.starts_with("error: "), "{line}");
    for needle in needles {
        assert!(
            line.contains(needle),
            "{args:?}: {needle:?} not in {line:?}"
        );
    }
    line.to_owned()
}

pub fn usage_error(args: &[&str], needles: &[&str]) -> String {
    refused(args, 2, needles)
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The files under `dir` with their contents (to show nothing changed).
pub fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let bytes = std::fs::read(&p).unwrap_or_default();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}
