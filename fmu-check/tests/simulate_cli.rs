//! `fmu-check simulate`'s command line: mistakes, its help, the FMUs it
//! does not run. Needs target/fmu-examples (./test.sh bundles them).

#[path = "common/simulate_run.rs"]
mod simulate_run;
use simulate_run::{file, simulate};

mod common;
use common::fmu;

use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    fmu("fmu-examples/2.0", &format!("{name}.fmu"))
}

#[test]
fn command_line_mistakes_are_one_line_and_exit_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let dahlquist = example("Dahlquist");
    let unknown = file(&dir, "unknown.csv", "time,xx\n0,1\n1,2\n");
    let run = simulate(&dahlquist, &["--reference", &unknown]);
    assert_eq!(run.status, 2, "{run:?}");
    assert_eq!(run.stderr.lines().count(), 1, "{run:?}");
    assert!(
        run.stderr
            .contains("Dahlquist has no variable \"xx\"; did you mean `x`?"),
        "{run:?}"
    );

    let reference = file(&dir, "ref.csv", "time,x\n0,1\n1,0.37\n");
    let not_an_input = file(&dir, "in.csv", "time,x\n0,1\n");
    let run = simulate(
        &dahlquist,
        &["--reference", &reference, "--input", &not_an_input],
    );
    assert_eq!(run.status, 2, "{run:?}");
    assert!(run.stderr.contains("--input: x is not an input"), "{run:?}");

    let run = simulate(
        &dahlquist,
        &[
            "--reference",
            &dir.path().join("none.csv").display().to_string(),
        ],
    );
    assert_eq!(run.status, 2, "{run:?}");
    assert!(run.stderr.contains("cannot read"), "{run:?}");

    let run = simulate(&dahlquist, &["--reference", &reference, "--step", "-1"]);
    assert_eq!(run.status, 2, "{run:?}");
    assert!(
        run.stderr.contains("--step -1: must be a positive number"),
        "{run:?}"
    );

    let run = simulate(&dahlquist, &[]);
    assert_eq!(run.status, 2, "{run:?}");
    assert!(run.stderr.contains("--reference"), "{run:?}");
}

#[test]
fn simulate_is_a_subcommand_with_its_own_help() {
    let run = simulate(Path::new("--help"), &[]);
    assert_eq!(run.status, 0, "{run:?}");
    assert!(
        run.stdout
            .contains("Usage: fmu-check simulate [OPTIONS] --reference <REFERENCE> <FMU>"),
        "{run:?}"
    );
}

#[test]
fn an_fmi3_fmu_is_the_checkers_limit_exit_status_3() {
    let dir = tempfile::tempdir().unwrap();
    let reference = file(&dir, "ref.csv", "time,x\n0,1\n1,0.37\n");
    let run = simulate(
        &fmu("fmu-examples/3.0", "Dahlquist.fmu"),
        &["--reference", &reference],
    );
    assert_eq!(run.status, 3, "{run:?}");
    assert!(run.stderr.contains("FMI 2.0 FMUs only"), "{run:?}");
}
