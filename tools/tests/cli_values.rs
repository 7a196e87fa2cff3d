//! Values refused before any work, each through the built binary: numbers
//! that are not finite or out of the description's range, enumeration items
//! that do not exist, choices not offered; one line on stderr, exit status 2,
//! nothing written. The FMU cases need `target/fmu` (./test.sh bundles it).

#[path = "common/refusal.rs"]
mod refusal;
use refusal::{s, snapshot, usage_error};

/// NaN, infinities and enumeration values that are no item went through to
/// the FMUs, which refused them once the run had begun (exit status 1).
#[test]
fn values_the_model_descriptions_refuse_are_usage_errors_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("simulate.csv");
    let simulate = |args: &[&str], needles: &[&str]| {
        usage_error(
            &[&["simulate"], args, &["--output", s(&csv)]].concat(),
            needles,
        );
    };
    simulate(&["--kp", "nan"], &["--kp", "must be a finite number"]);
    simulate(&["--kd", "-inf"], &["--kd", "must be a finite number"]);
    simulate(
        &["--plant-param", "G1.num.s1=nan"],
        &[
            "--plant-param G1.num.s1=nan: nan is not a finite number",
            "G1.num.s1 takes any finite number",
        ],
    );
    simulate(
        &["--plant-param", "external_load=inf"],
        &[
            "external_load=inf: inf is not a finite number",
            "any finite number N",
        ],
    );
    simulate(
        &["--plant-param", "bearing.length=NaN"],
        &["bearing.length takes a number in [0.0001, 10] m"],
    );
    simulate(
        &["--controller-param", "current_max=inf"],
        &["--controller-param current_max=inf", "any finite number A"],
    );
    simulate(
        &["--plant-param", "model=99"],
        &[
            "--plant-param model=99: 99 is none of the items of model",
            "transfer_function (1), linearized (2), nonlinear (3)",
        ],
    );
    // The same check for the tuner's plant.
    usage_error(
        &[
            "tune",
            "--backend",
            "fmu",
            "--plant-param",
            "external_load=inf",
            "--out",
            s(&dir.path().join("tune")),
        ],
        &["--plant-param external_load=inf: inf is not a finite number"],
    );
    assert!(
        snapshot(dir.path()).is_empty(),
        "{:?}",
        snapshot(dir.path())
    );
}

/// The physics commands computed with NaN (`bearing --current nan`: exit
/// status 0 and "flux_density_mt": NaN) or refused it in the library's words
/// with exit status 1.
#[test]
fn the_physics_commands_refuse_numbers_that_are_not_finite() {
    let dir = tempfile::tempdir().unwrap();
    let out = s(dir.path());
    for (args, option, says) in [
        (
            &["bearing", "--current", "nan"][..],
            "--current",
            "must be a finite number",
        ),
        (
            &["bearing", "--speed-rpm", "inf"],
            "--speed-rpm",
            "must be a positive number",
        ),
        (
            &["rotor", "--load", "-inf"],
            "--load",
            "must be a finite number",
        ),
        (
            &["orbit", "--out", out, "--currents", "0,nan"],
            "--currents",
            "must be a finite number",
        ),
        (
            &["load-curve", "--out", out, "--viscosity", "nan"],
            "--viscosity",
            "must be a positive number",
        ),
    ] {
        usage_error(args, &[&format!("'{option} "), says]);
    }
    assert!(snapshot(dir.path()).is_empty());
}

/// `sweep --kp nan` said "--kp NaN NaN: give one finite number, or two".
#[test]
fn a_sweep_refuses_a_gain_that_is_not_finite_as_given() {
    let dir = tempfile::tempdir().unwrap();
    // --out first: an option of one or two values takes a following
    // `--out` as its second value (fmu-check's allow_negative_numbers).
    for option in ["--kp", "--ki", "--g1-gain"] {
        let line = usage_error(
            &["sweep", "--out", s(dir.path()), option, "nan"],
            &[&format!("'nan' for '{option}"), "must be a finite number"],
        );
        assert!(!line.contains("NaN NaN"), "{line}");
    }
    usage_error(
        &["sweep", "--out", s(dir.path()), "--kd", "100", "inf"],
        &["'inf' for '--kd", "must be a finite number"],
    );
    assert!(snapshot(dir.path()).is_empty());
}

/// `tune --algorithm` was an unexpected argument, with no pointer to
/// `--optimizer`; a wrong choice of any option is one line that lists the
/// choices (clap's own put them on a second line).
#[test]
fn a_wrong_choice_is_one_line_and_tune_takes_algorithm_for_optimizer() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune");
    usage_error(
        &["tune", "--algorithm", "nosuch", "--out", s(&out)],
        &[
            "invalid value 'nosuch' for '--optimizer <OPTIMIZER>'",
            "one of ga, pso, gwo, igwo, igwo-literal",
        ],
    );
    usage_error(
        &["simulate", "--coupling", "nosuch", "--output", s(&out)],
        &["for '--coupling <COUPLING>': one of jacobi, gauss-seidel, gauss-seidel-plant-first"],
    );
    usage_error(
        &["bundle", "--fmi-version", "4", "--out", s(&out)],
        &["invalid value '4' for '--fmi-version <FMI_VERSION>': one of 2, 3, both"],
    );
    assert!(snapshot(dir.path()).is_empty());
}
