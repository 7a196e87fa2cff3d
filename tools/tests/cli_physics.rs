//! `simulate` on the physics plant models (`linearized`, `nonlinear`): the
//! gains that settle them, and what a run that diverges or does not settle
//! says. Needs `target/fmu` (./test.sh bundles it).

use std::process::{Command, Output};

mod common;

/// The gains docs/tuning.md tuned on `model=linearized` (+/- 2 A, 2 um).
const PHYSICS_GAINS: [&str; 6] = ["--kp", "0.9895", "--ki", "10", "--kd", "0.0125"];

/// `simulate` of a 2 um step over 0.5 s (a few seconds on `nonlinear`) with
/// `args`, into a temporary CSV.
fn simulate(args: &[&str]) -> Output {
    simulate_step("2", args)
}

/// `simulate` of a `setpoint_um` step over 0.5 s with `args`.
fn simulate_step(setpoint_um: &str, args: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    common::fmu("fmu", "MrfBearingPlant.fmu");
    Command::new(env!("CARGO_BIN_EXE_mrf-tools"))
        .args(["simulate", "--setpoint", setpoint_um, "--stop-time", "0.5"])
        .args(args)
        .arg("--output")
        .arg(dir.path().join("simulate.csv"))
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("mrf-tools runs")
}

fn stderr_lines(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .map(str::to_owned)
        .collect()
}

/// The number after "NAME =" in `simulate`'s summary; None for "not reached".
fn printed(out: &Output, name: &str) -> Option<f64> {
    printed_text(out, name).parse().ok()
}

/// What `simulate`'s summary prints after "NAME =", as printed.
fn printed_text(out: &Output, name: &str) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find(|l| l.contains(&format!(" {name} ")))
        .unwrap_or_else(|| panic!("no {name} in {stdout}"));
    let value = line.split("= ").nth(1).and_then(|v| v.split(' ').next());
    value.unwrap_or_default().to_owned()
}

/// Exit status `code` and one line on stderr, beginning with `start`, that
/// holds every needle.
fn assert_one_line(out: &Output, code: i32, start: &str, needles: &[&str]) {
    let lines = stderr_lines(out);
    assert_eq!(out.status.code(), Some(code), "{lines:?}");
    assert_eq!(lines.len(), 1, "not one line: {lines:#?}");
    assert!(lines[0].starts_with(start), "{}", lines[0]);
    for needle in needles {
        assert!(
            lines[0].contains(needle),
            "{needle:?} not in {:?}",
            lines[0]
        );
    }
}

#[test]
fn the_tuned_gains_settle_both_physics_models() {
    for model in ["model=linearized", "model=nonlinear"] {
        let out = simulate(
            &[
                &["--plant-param", model],
                &["--controller-param", "limit_current=true"][..],
                &PHYSICS_GAINS,
            ]
            .concat(),
        );
        assert!(out.status.success(), "{model}: {:?}", stderr_lines(&out));
        assert!(stderr_lines(&out).is_empty(), "{:?}", stderr_lines(&out));
        let ts = printed(&out, "ts").unwrap_or_else(|| panic!("{model}: ts not reached"));
        let mp = printed(&out, "Mp").unwrap();
        assert!(ts < 0.15, "{model}: ts = {ts} s");
        assert!((0.0..5.0).contains(&mp), "{model}: Mp = {mp} %");
        // The README quotes both runs: its figures are what they print today.
        let [tr, mp, ts, itae] = ["tr", "Mp", "ts", "ITAE"].map(|name| printed_text(&out, name));
        let summary = format!("`tr = {tr} s, Mp = {mp} %, ts = {ts} s, ITAE = {itae} um s^2`");
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
            .expect("README.md");
        assert!(
            readme.contains(&summary),
            "README.md does not quote {model}'s {summary}"
        );
    }
}

/// The README's example printed Mp = 746 % and "not reached" without a word;
/// `linearized` ended in "the coil current became -inf" alone.
#[test]
fn the_papers_gains_on_a_physics_model_say_which_gains_to_use() {
    let out = simulate(&[
        "--plant-param",
        "model=nonlinear",
        "--controller-param",
        "limit_current=true",
    ]);
    assert_eq!(printed(&out, "ts"), None);
    assert_one_line(
        &out,
        0,
        "note: rotor_y did not settle; the paper's gains (Table 4) are for model=transfer_function",
        &["for model=nonlinear try --kp 0.9895 --ki 10 --kd 0.0125 (docs/tuning.md)"],
    );
    let out = simulate(&["--plant-param", "model=linearized"]);
    assert_one_line(
        &out,
        1,
        "error: ",
        &[
            "the coil current became -inf",
            "for model=linearized try --kp 0.9895 --ki 10 --kd 0.0125",
        ],
    );
}

/// Linearized about 1 A, the gains tuned about 0 A diverge: rotor_y went
/// to 1e110 um and Mp = 7.9e111 % was printed with exit status 0.
#[test]
fn a_response_past_the_bearing_clearance_is_an_error_saying_so() {
    let out = simulate(
        &[
            &["--plant-param", "model=linearized"][..],
            &["--plant-param", "coil_current=1"],
            &PHYSICS_GAINS,
        ]
        .concat(),
    );
    assert_one_line(
        &out,
        1,
        "error: rotor_y reached ",
        &[
            "past the bearing's radial clearance of 100 um",
            "these gains do not hold model=linearized",
            "tune --backend fmu --plant-param model=linearized",
        ],
    );
    assert!(
        !String::from_utf8_lossy(&out.stdout).contains("Mp"),
        "metrics of a rotor through its bearing"
    );
}

#[test]
fn a_setpoint_below_the_rotor_says_the_nonlinear_film_cannot_pull_it_down() {
    let out = simulate_step(
        "-2",
        &[&["--plant-param", "model=nonlinear"][..], &PHYSICS_GAINS].concat(),
    );
    assert_one_line(
        &out,
        0,
        "note: model=nonlinear cannot pull the rotor down",
        &["|B|", "no bias current"],
    );
}
