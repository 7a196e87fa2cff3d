//! The bundled FMUs imported by the `fmi` crate, an importer we did not write.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use integration_tests::{assert_matches_reference, controller_fmu, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::paper::TABLE4;
use mrf_models::StepMetrics;

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap()
        .value_reference
}

#[test]
fn model_descriptions_parse_with_fmi_schema() {
    let plant: Fmi2Import = fmi::import::from_path(plant_fmu()).unwrap();
    let md = plant.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(
        md.model_variable_by_name("coil_current")
            .unwrap()
            .value_reference,
        0
    );
    assert!(md.model_variable_by_name("G2.den.s4").is_ok());
    // rotor_y, film_force, x1, y1, x2, y2, eccentricity_ratio,
    // min_film_thickness, flux_density, rotor_y_rate
    //.
    assert_eq!(md.model_structure.outputs.unknowns.len(), 10);
    // The outputs, and for Model Exchange the 16 states and their derivatives.
    assert_eq!(md.model_structure.derivatives.unknowns.len(), 16);
    assert_eq!(
        md.model_structure.initial_unknowns.unknowns.len(),
        10 + 16 + 16
    );
    // The enumeration parameter and its type parse with fmi-schema too.
    assert!(md.model_variable_by_name("model").is_ok());
    assert!(md.model_variable_by_name("grid.n_theta").is_ok());
    let controller: Fmi2Import = fmi::import::from_path(controller_fmu()).unwrap();
    assert!(controller
        .model_description()
        .model_variable_by_name("Kp")
        .is_ok());
}

/// Table 4 through the fmi crate, same Gauss-Seidel ordering as our master.
#[test]
fn closed_loop_reproduces_table4() {
    let plant_import: Fmi2Import = fmi::import::from_path(plant_fmu()).unwrap();
    let controller_import: Fmi2Import = fmi::import::from_path(controller_fmu()).unwrap();
    let (u_in, y_out) = (
        vr(&plant_import, "coil_current"),
        vr(&plant_import, "rotor_y"),
    );
    let (r_in, y_in, u_out) = (
        vr(&controller_import, "setpoint"),
        vr(&controller_import, "measurement"),
        vr(&controller_import, "coil_current"),
    );
    let gains = [
        vr(&controller_import, "Kp"),
        vr(&controller_import, "Ki"),
        vr(&controller_import, "Kd"),
    ];
    let exp = StepExperiment::default();
    for row in TABLE4 {
        let mut plant = plant_import.instantiate_cs("plant", false, false).unwrap();
        let mut controller = controller_import
            .instantiate_cs("controller", false, false)
            .unwrap();
        for inst in [&mut plant, &mut controller] {
            inst.setup_experiment(None, 0.0, Some(exp.stop_time_s))
                .unwrap();
            inst.enter_initialization_mode().unwrap();
        }
        controller
            .set_real(&gains, &[row.kp, row.ki, row.kd])
            .unwrap();
        plant.exit_initialization_mode().unwrap();
        controller.exit_initialization_mode().unwrap();
        let n = exp.step_count();
        let (mut time, mut ys) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
        let (mut y, mut u) = ([0.0], [0.0]);
        for k in 0..=n {
            let t = exp.time_at(k);
            plant.get_real(&[y_out], &mut y).unwrap();
            controller
                .set_real(&[r_in, y_in], &[exp.setpoint_at(t), y[0]])
                .unwrap();
            controller.get_real(&[u_out], &mut u).unwrap();
            plant.set_real(&[u_in], &u).unwrap();
            time.push(t);
            ys.push(y[0]);
            if k < n {
                let h = exp.time_at(k + 1) - t;
                plant.do_step(t, h, true).unwrap();
                controller.do_step(t, h, true).unwrap();
            }
        }
        plant.terminate().unwrap();
        controller.terminate().unwrap();
        let m = StepMetrics::from_response(&time, &ys, exp.setpoint_um, 0.0);
        assert_matches_reference(&row, &m);
    }
}
