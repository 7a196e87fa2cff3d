//! PID tuning through the FMUs and in-process.

use integration_tests::{controller_fmu, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_optim::{Budget, Igwo, Optimizer, Problem};
use mrf_tools::importer::Fmu;
use mrf_tools::tune::{
    exhaustive_minimum, Backend, GainBounds, ItaeObjective, PlantVariant, Scenario, DIVERGED_ITAE,
};

fn fmus() -> (Fmu, Fmu) {
    (
        Fmu::load(&plant_fmu()).unwrap(),
        Fmu::load(&controller_fmu()).unwrap(),
    )
}

/// The fast in-process path runs the same model code as the FMUs: ITAE agrees
/// to 1e-9 relative (in fact to the last bit), plain, current-limited and
/// robust, and a diverging loop gets the same finite penalty both ways.
#[test]
fn in_process_and_fmu_objectives_agree() {
    let (plant, controller) = fmus();
    let short = StepExperiment {
        stop_time_s: 1.5,
        ..Default::default()
    };
    let scenarios = [
        Scenario {
            experiment: short,
            ..Default::default()
        },
        Scenario {
            experiment: short,
            current_limit_a: Some(2.0),
            ..Default::default()
        },
        Scenario {
            experiment: short,
            variants: PlantVariant::robust_set(0.3),
            ..Default::default()
        },
    ];
    for scenario in scenarios {
        let fast = ItaeObjective::new(scenario.clone(), Backend::InProcess, GainBounds::default());
        let through_fmu = ItaeObjective::new(
            scenario.clone(),
            Backend::fmu(&plant, &controller),
            GainBounds::default(),
        );
        for x in [
            [800.0, 0.001, 144.66],
            [300.0, 4.59, 61.48],
            [50.0, 1.0, 10.0],
            [-1e6, 0.0, 0.0],
        ] {
            let (a, b) = (fast.evaluate(&x), through_fmu.evaluate(&x));
            assert!(a.is_finite() && b.is_finite());
            assert!(
                (a - b).abs() <= 1e-9 * a.abs(),
                "{x:?}: in-process {a} vs FMU {b}"
            );
        }
    }
    let fast = ItaeObjective::new(
        Scenario::default(),
        Backend::InProcess,
        GainBounds::default(),
    );
    assert_eq!(
        fast.evaluate(&[-1e6, 0.0, 0.0]),
        DIVERGED_ITAE,
        "strong positive feedback overflows"
    );
}

/// the tuner's best IGWO ITAE at the paper's budget (30 x 100) and
/// bounds Kp in [0.001, 800], Ki in [0.001, 10], Kd in [0.001, 200] is within
/// 0.1 % of the best ITAE found by a grid plus local refinement, which sits
/// where docs/REFERENCE.md section 5 puts it (Kp = 800, Ki = 0.001, Kd = 144.89).
#[test]
fn igwo_reaches_the_exhaustive_optimum() {
    let objective = ItaeObjective::new(
        Scenario::default(),
        Backend::InProcess,
        GainBounds::default(),
    );
    let (x_best, f_best) = exhaustive_minimum(&objective, [9, 6, 21], 2);
    assert_eq!(x_best[0], 800.0);
    assert!((x_best[1] - 0.001).abs() < 1e-9, "{x_best:?}");
    assert!((x_best[2] - 144.89).abs() < 0.5, "{x_best:?}");
    // 10 um step: ten times REFERENCE's unit-step optimum 0.0568117 (continuous
    // loop); the sampled loop is within 0.2 % of it.
    assert!((f_best / 0.568117 - 1.0).abs() < 2e-3, "{f_best}");
    let r = Igwo::default().minimize(&objective, Budget::PID, 1);
    assert!(
        r.best_f <= f_best * 1.001,
        "IGWO {} at {:?} vs exhaustive {f_best}",
        r.best_f,
        r.best_x
    );
}

#[test]
fn tuning_is_reproducible_across_thread_counts() {
    let objective = ItaeObjective::new(
        Scenario {
            experiment: StepExperiment {
                stop_time_s: 1.0,
                ..Default::default()
            },
            ..Default::default()
        },
        Backend::InProcess,
        GainBounds::default(),
    );
    let budget = Budget {
        population: 8,
        iterations: 5,
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| Igwo::default().minimize(&objective, budget, 7))
    };
    assert_eq!(run(1), run(2));
}

/// The tuner co-simulates the physics plant through the FMU: with
/// `model = linearized` the objective is that plant's, and the optimizer
/// improves on its starting gains.
#[test]
fn tuning_the_linearized_physics_plant_through_the_fmus() {
    let (plant, controller) = fmus();
    let scenario = Scenario {
        experiment: StepExperiment {
            stop_time_s: 0.5,
            step_s: 1e-3,
            setpoint_um: 2.0,
            ..Default::default()
        },
        current_limit_a: Some(2.0),
        plant_parameters: vec![
            ("model".into(), "linearized".into()),
            ("grid.n_theta".into(), "36".into()),
            ("grid.n_z".into(), "7".into()),
        ],
        ..Default::default()
    };
    let bounds = GainBounds {
        kp: (0.001, 10.0),
        ki: (0.001, 10.0),
        kd: (0.001, 1.0),
    };
    let physics = ItaeObjective::new(scenario.clone(), Backend::fmu(&plant, &controller), bounds);
    let identified = ItaeObjective::new(
        Scenario {
            plant_parameters: Vec::new(),
            ..scenario
        },
        Backend::fmu(&plant, &controller),
        bounds,
    );
    let x = [1.0, 1.0, 0.01];
    let (f_physics, f_identified) = (physics.evaluate(&x), identified.evaluate(&x));
    assert!(f_physics.is_finite() && f_physics < DIVERGED_ITAE);
    assert!(
        (f_physics / f_identified - 1.0).abs() > 0.1,
        "{f_physics} vs {f_identified}"
    );
    let rec = physics.nominal_response(&x).unwrap();
    assert!(
        rec.column("eccentricity_ratio").unwrap()[0] > 0.3,
        "the physics plant ran"
    );
    let r = Igwo::default().minimize(
        &physics,
        Budget {
            population: 6,
            iterations: 5,
        },
        3,
    );
    assert!(r.best_f < f_physics, "{} vs {f_physics}", r.best_f);
}
