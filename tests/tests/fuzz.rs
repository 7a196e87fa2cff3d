//! A short seeded fuzzing campaign of both FMUs' C API; the long
//! one is `mrf-tools fuzz --sequences 100000`.

use integration_tests::{controller_fmu, plant_fmu};
use mrf_tools::importer::Fmu;

#[test]
fn random_call_sequences_never_crash_and_always_explain() {
    let (plant, controller) = (
        Fmu::load(&plant_fmu()).unwrap(),
        Fmu::load(&controller_fmu()).unwrap(),
    );
    let report = mrf_tools::fuzz::run(&[&plant, &controller], 3000, 20261213).unwrap();
    assert_eq!(report.panics_caught, 0, "{:?}", report.first_problem);
    assert_eq!(report.unexplained_refusals, 0, "{:?}", report.first_problem);
    // The campaign exercised the refusals it is meant to.
    assert!(report.calls > 30_000, "{report:?}");
    assert!(report.refused > report.calls / 10, "{report:?}");
}

/// The same with the plant's physics models selected on every instance
/// (coarse grid, long internal steps, so that a campaign stays short).
#[test]
fn random_call_sequences_on_the_physics_models() {
    let plant = Fmu::load(&plant_fmu()).unwrap();
    for (model, seed) in [("linearized", 11), ("nonlinear", 12)] {
        let presets: Vec<(String, String)> = [
            ("model", model),
            ("grid.n_theta", "24"),
            ("grid.n_z", "5"),
            ("nonlinear.max_internal_step", "0.01"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
        let report = mrf_tools::fuzz::run_with(&[&plant], 2000, seed, &presets).unwrap();
        assert_eq!(
            report.panics_caught, 0,
            "{model}: {:?}",
            report.first_problem
        );
        assert_eq!(
            report.unexplained_refusals, 0,
            "{model}: {:?}",
            report.first_problem
        );
        assert!(report.calls > 20_000, "{report:?}");
    }
}
