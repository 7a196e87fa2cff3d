//! The tools' co-simulation master against the in-process model and the
//! paper, and instances that must not see each other.

use integration_tests::{assert_matches_reference, controller_fmu, plant_fmu};
use mrf_models::closed_loop::{simulate, StepExperiment};
use mrf_models::paper::{IGWO, TABLE4};
use mrf_models::{IdentifiedPlant, PidConfig};
use mrf_tools::importer::Fmu;
use mrf_tools::master::{gains, run_closed_loop, ClosedLoop, Coupling};
use mrf_tools::reproduce;

fn fmus() -> (Fmu, Fmu) {
    (
        Fmu::load(&plant_fmu()).unwrap(),
        Fmu::load(&controller_fmu()).unwrap(),
    )
}

#[test]
fn master_reproduces_table4() {
    let (plant, controller) = fmus();
    let exp = StepExperiment::default();
    let results = reproduce::run_table4(&plant, &controller, &exp).unwrap();
    assert_eq!(results.len(), 4);
    for r in &results {
        assert_matches_reference(&r.row, &r.metrics);
        // ITAE of a 10 um step is ten times the unit-step ITAE of docs/REFERENCE.md section 1.
        let unit = r.metrics.itae / exp.setpoint_um;
        assert!(
            (unit / r.row.reference_itae_unit_step - 1.0).abs() < 0.01,
            "{} ITAE {unit}",
            r.row.controller
        );
    }
    // The paper's claim that IGWO-PID is best holds on every figure.
    let igwo = &results[3].metrics;
    for r in &results[..3] {
        assert!(
            igwo.itae < r.metrics.itae
                && igwo.rise_time_s < r.metrics.rise_time_s
                && igwo.settling_time_s < r.metrics.settling_time_s
        );
    }
    let md = reproduce::markdown(&results, &exp);
    assert!(
        md.contains("| IGWO-PID | 800 | 0.001 | 144.66 | 0.3188 [0.32] |"),
        "{md}"
    );
    // The README shows the table `reproduce` prints: every row as printed.
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md");
    for row in md
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("-PID |"))
    {
        assert!(
            readme.contains(row),
            "README.md lacks the row `reproduce` prints: {row}"
        );
    }
}

/// The FMU path and the in-process path run the same code in the same
/// order: the trajectories agree to the last bit.
#[test]
fn master_equals_in_process_loop() {
    let (plant, controller) = fmus();
    let exp = StepExperiment {
        stop_time_s: 2.0,
        ..Default::default()
    };
    let config = PidConfig {
        kp: 500.0,
        ki: 0.3,
        kd: 100.0,
        ..PidConfig::paper_igwo()
    };
    let rec = run_closed_loop(
        &plant,
        &controller,
        &exp,
        &[],
        &gains(config.kp, config.ki, config.kd),
    )
    .unwrap();
    let reference = simulate(&mut IdentifiedPlant::paper(), &config, &exp);
    assert_eq!(rec.time_s, reference.time_s);
    assert_eq!(
        rec.column("rotor_y").unwrap(),
        reference.rotor_y_um.as_slice()
    );
    assert_eq!(
        rec.column("film_force").unwrap(),
        reference.film_force_n.as_slice()
    );
    assert_eq!(
        rec.column("coil_current").unwrap(),
        reference.coil_current_a.as_slice()
    );
}

/// The orders of `--coupling`, each within FMI 2.0's calling rules (the
/// FMUs refuse a get after a set without a step, and the runs succeed), give
/// two loops of the sampled controller. Jacobi: the plant over [t_k, t_k+1]
/// gets the current the controller computed from y_k-1 (one step of delay).
/// Gauss-Seidel, the controller stepped first: the current computed from
/// y_k (no delay). The ITAE of Table 4's IGWO row is 0.567437 and 0.567783
/// um s^2; an independent master (fmpy, the same order) measured 0.567783.
#[test]
fn gauss_seidel_steps_the_controller_first_without_delay() {
    let (plant, controller) = fmus();
    let exp = StepExperiment::default();
    let mut cl = ClosedLoop::new(&plant, &controller, false).unwrap();
    let jacobi = cl.run(&exp, &[], &[]).unwrap();
    cl.set_coupling(Coupling::GaussSeidel);
    let gauss_seidel = cl.run(&exp, &[], &[]).unwrap();
    let itae = |rec: &mrf_tools::master::Recording| {
        mrf_models::StepMetrics::from_response(
            &rec.time_s,
            rec.column("rotor_y").unwrap(),
            exp.setpoint_um,
            exp.step_time_s,
        )
        .itae
    };
    assert_eq!(format!("{:.6}", itae(&jacobi)), "0.567437");
    assert_eq!(format!("{:.6}", itae(&gauss_seidel)), "0.567783");
    // The ITAE path (only the coupled outputs read) runs the same order.
    assert_eq!(cl.itae(&exp, &[], &[]).unwrap(), itae(&gauss_seidel));
    // Over [t_0, t_1] Jacobi's plant gets u_init = Kp e_0 = 8000 A and
    // Gauss-Seidel's u_0, the sample of y_0, also Kp e_0: both reach the same
    // y_1. Over [t_1, t_2] Jacobi's gets u_0 again, Gauss-Seidel's u_1, the
    // sample of y_1: from y_2 on the loops part.
    let (yj, yg) = (
        jacobi.column("rotor_y").unwrap(),
        gauss_seidel.column("rotor_y").unwrap(),
    );
    assert_eq!(yj[..2], yg[..2]);
    assert_ne!(yj[2], yg[2]);
    // The current recorded at t_k is the controller's output at t_k, its
    // sample of y_k-1 in both orders; Jacobi's plant gets it over [t_k,
    // t_k+1], Gauss-Seidel's had it over [t_k-1, t_k].
    let (uj, ug) = (
        jacobi.column("coil_current").unwrap(),
        gauss_seidel.column("coil_current").unwrap(),
    );
    assert_eq!((uj[0], uj[1]), (8000.0, 8000.0));
    assert_eq!(uj[..3], ug[..3]);
    assert_ne!(uj[3], ug[3]);
    // Plant first: no delay either, the controller's first sample at t_1
    // (its integral and derivative a sample late): the same ITAE to 7
    // digits, a different loop.
    cl.set_coupling(Coupling::GaussSeidelPlantFirst);
    let plant_first = cl.run(&exp, &[], &[]).unwrap();
    let (a, b) = (itae(&plant_first), itae(&gauss_seidel));
    assert!(a != b && ((a - b) / b).abs() < 1e-7, "{a} {b}");
    assert_eq!(cl.itae(&exp, &[], &[]).unwrap(), a);
}

#[test]
fn reset_gives_a_fresh_run_and_csv_has_fmpy_layout() {
    let (plant, controller) = fmus();
    let exp = StepExperiment {
        stop_time_s: 0.5,
        ..Default::default()
    };
    let mut cl = ClosedLoop::new(&plant, &controller, false).unwrap();
    let first = cl.run(&exp, &[], &[]).unwrap();
    let _other = cl.run(&exp, &[], &gains(1.0, 2.0, 3.0)).unwrap();
    let again = cl.run(&exp, &[], &[]).unwrap();
    assert_eq!(first, again);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    first.write_csv(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    // fmpy's layout: time, the plant's outputs in model-description order, the controller's.
    assert_eq!(
        lines.next().unwrap(),
        "\"time\",\"rotor_y\",\"film_force\",\"x1\",\"y1\",\"x2\",\"y2\",\"eccentricity_ratio\",\"min_film_thickness\",\"flux_density\",\"rotor_y_rate\",\"coil_current\""
    );
    // transfer_function: no film (0), flux density 25 mT/A x 0 A before the first step.
    assert_eq!(lines.next().unwrap(), "0,0,0,0,0,0,0,0,0,0,0,8000");
    assert_eq!(text.lines().count(), exp.step_count() + 2);
}

/// Plant parameters reach the model: a plant with twice the G1 gain gives a
/// different loop, identical to the in-process one built the same way.
#[test]
fn plant_parameters_load_another_model() {
    let (plant, controller) = fmus();
    let exp = StepExperiment {
        stop_time_s: 1.0,
        ..Default::default()
    };
    let params = vec![
        ("G1.num.s0".to_string(), "87.08".to_string()),
        ("G1.num.s1".to_string(), "2530".to_string()),
    ];
    let rec = run_closed_loop(&plant, &controller, &exp, &params, &[]).unwrap();
    let mut model = IdentifiedPlant::from_coefficients(
        &[87.08, 2530.0],
        &mrf_models::paper::G1_DEN,
        &mrf_models::paper::G2_NUM,
        &mrf_models::paper::G2_DEN,
    )
    .unwrap();
    let reference = simulate(&mut model, &PidConfig::paper_igwo(), &exp);
    assert_eq!(
        rec.column("rotor_y").unwrap(),
        reference.rotor_y_um.as_slice()
    );
    let default = run_closed_loop(&plant, &controller, &exp, &[], &[]).unwrap();
    assert_ne!(default.column("rotor_y"), rec.column("rotor_y"));
}

/// Several instances of the same FMUs in one process, on several threads,
/// give exactly what they give one after the other.
#[test]
fn instances_on_threads_are_independent() {
    let (plant, controller) = fmus();
    let exp = StepExperiment {
        stop_time_s: 1.0,
        ..Default::default()
    };
    // Eight instances of each FMU on eight threads.
    let gain_sets: Vec<_> = (0..8)
        .map(|i| gains(IGWO.kp - 50.0 * i as f64, IGWO.ki, IGWO.kd))
        .collect();
    let sequential: Vec<_> = gain_sets
        .iter()
        .map(|g| run_closed_loop(&plant, &controller, &exp, &[], g).unwrap())
        .collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = gain_sets
            .iter()
            .map(|g| s.spawn(|| run_closed_loop(&plant, &controller, &exp, &[], g).unwrap()))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, parallel);
    assert_ne!(sequential[0], sequential[1]);
}

#[test]
fn table4_rows_are_the_papers() {
    // Paper Table 4 as printed.
    let printed = [
        (300.0, 0.001, 76.8, 0.517, 4.4, 1.48),
        (299.2, 4.59, 61.48, 0.446, 10.0, 1.5),
        (500.0, 0.001, 106.56, 0.399, 4.3, 1.12),
        (800.0, 0.001, 144.66, 0.320, 3.8, 0.87),
    ];
    for (row, p) in TABLE4.iter().zip(printed) {
        assert_eq!(
            (
                row.kp,
                row.ki,
                row.kd,
                row.paper_rise_time_s,
                row.paper_overshoot_percent,
                row.paper_settling_time_s
            ),
            p
        );
    }
}
