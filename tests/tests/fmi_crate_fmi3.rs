//! The FMI 3.0 FMUs imported by the `fmi` crate (feature fmi3), an importer
//! we did not write: Table 4 through fmi3DoStep, bit for bit the loop of the
//! FMI 2.0 FMUs of the same binaries.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;
use integration_tests::{assert_matches_reference, controller_fmu, fmu3, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::paper::TABLE4;
use mrf_models::StepMetrics;

/// The FMI 3.0 FMU `name`, imported by the fmi crate. fmi-schema 0.8 refuses
/// two things of fmi3ModelDescription.xsd that our file (valid for fmpy's
/// schema check) uses: BaseUnit's ampere exponent, which it reads as "a"
/// where fmi3Unit.xsd says "A", and the `unit` attribute of a Float64, which
/// it reads only through a declaredType. The copy it gets spells the first
/// its way and leaves the second out; the binary and every value reference
/// are the same.
fn import3(name: &str) -> Fmi3Import {
    use std::io::{Read, Write};
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu3(name)).unwrap()).unwrap();
    let mut copy = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if entry.name() == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let patched: Vec<String> = xml
                .split("<BaseUnit")
                .enumerate()
                .map(|(k, part)| {
                    if k == 0 {
                        part.to_owned()
                    } else {
                        part.replacen(" A=\"", " a=\"", 1)
                    }
                })
                .collect();
            let without_units: Vec<String> = patched
                .join("<BaseUnit")
                .split(" unit=\"")
                .enumerate()
                .map(|(k, part)| {
                    if k == 0 {
                        part.to_owned()
                    } else {
                        // Drop the unit's name up to its closing quote.
                        part.split_once('"')
                            .map_or(part, |(_, rest)| rest)
                            .to_owned()
                    }
                })
                .collect();
            bytes = without_units.concat().into_bytes();
        }
        copy.start_file(
            entry.name(),
            zip::write::SimpleFileOptions::default().unix_permissions(0o755),
        )
        .unwrap();
        copy.write_all(&bytes).unwrap();
    }
    let mut cursor = copy.finish().unwrap();
    cursor.set_position(0);
    fmi::import::new(cursor).unwrap()
}

fn vr3(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .iter_abstract()
        .find(|v| v.name() == name)
        .unwrap_or_else(|| panic!("{name} is not a variable"))
        .value_reference()
}

/// y(t) of one Table 4 row through FMI 3.0: read all outputs, set all inputs, step.
fn loop3(plant: &Fmi3Import, controller: &Fmi3Import, gains: [f64; 3]) -> Vec<f64> {
    let exp = StepExperiment::default();
    let (u_in, y_out) = (vr3(plant, "coil_current"), vr3(plant, "rotor_y"));
    let (r_in, y_in, u_out) = (
        vr3(controller, "setpoint"),
        vr3(controller, "measurement"),
        vr3(controller, "coil_current"),
    );
    let k = [
        vr3(controller, "Kp"),
        vr3(controller, "Ki"),
        vr3(controller, "Kd"),
    ];
    let mut p = plant
        .instantiate_cs("plant", false, false, false, false, &[])
        .unwrap();
    let mut c = controller
        .instantiate_cs("controller", false, false, false, false, &[])
        .unwrap();
    for inst in [&mut p, &mut c] {
        inst.enter_initialization_mode(None, 0.0, Some(exp.stop_time_s))
            .unwrap();
    }
    c.set_float64(&k, &gains).unwrap();
    let (mut y, mut u) = ([0.0], [0.0]);
    p.get_float64(&[y_out], &mut y).unwrap();
    c.set_float64(&[r_in, y_in], &[exp.setpoint_at(0.0), y[0]])
        .unwrap();
    p.exit_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let n = exp.step_count();
    let mut ys = Vec::with_capacity(n + 1);
    for step in 0..=n {
        let t = exp.time_at(step);
        p.get_float64(&[y_out], &mut y).unwrap();
        c.get_float64(&[u_out], &mut u).unwrap();
        c.set_float64(&[r_in, y_in], &[exp.setpoint_at(t), y[0]])
            .unwrap();
        p.set_float64(&[u_in], &u).unwrap();
        ys.push(y[0]);
        if step < n {
            let h = exp.time_at(step + 1) - t;
            for inst in [&mut p, &mut c] {
                let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
                inst.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                )
                .unwrap();
                // fmi3DoStep's flags: no event, no early return (FMI 3.0 4.2.2).
                assert!(!event && !terminate && !early && last == t + h);
            }
        }
    }
    p.terminate().unwrap();
    c.terminate().unwrap();
    ys
}

/// The same sequence through FMI 2.0 and the fmi crate's fmi2 importer.
fn loop2(plant: &Fmi2Import, controller: &Fmi2Import, gains: [f64; 3]) -> Vec<f64> {
    let vr = |import: &Fmi2Import, name: &str| {
        import
            .model_description()
            .model_variable_by_name(name)
            .unwrap()
            .value_reference
    };
    let exp = StepExperiment::default();
    let (u_in, y_out) = (vr(plant, "coil_current"), vr(plant, "rotor_y"));
    let (r_in, y_in, u_out) = (
        vr(controller, "setpoint"),
        vr(controller, "measurement"),
        vr(controller, "coil_current"),
    );
    let k = [
        vr(controller, "Kp"),
        vr(controller, "Ki"),
        vr(controller, "Kd"),
    ];
    let mut p = plant.instantiate_cs("plant", false, false).unwrap();
    let mut c = controller
        .instantiate_cs("controller", false, false)
        .unwrap();
    for inst in [&mut p, &mut c] {
        inst.setup_experiment(None, 0.0, Some(exp.stop_time_s))
            .unwrap();
        inst.enter_initialization_mode().unwrap();
    }
    c.set_real(&k, &gains).unwrap();
    let (mut y, mut u) = ([0.0], [0.0]);
    p.get_real(&[y_out], &mut y).unwrap();
    c.set_real(&[r_in, y_in], &[exp.setpoint_at(0.0), y[0]])
        .unwrap();
    p.exit_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let n = exp.step_count();
    let mut ys = Vec::with_capacity(n + 1);
    for step in 0..=n {
        let t = exp.time_at(step);
        p.get_real(&[y_out], &mut y).unwrap();
        c.get_real(&[u_out], &mut u).unwrap();
        c.set_real(&[r_in, y_in], &[exp.setpoint_at(t), y[0]])
            .unwrap();
        p.set_real(&[u_in], &u).unwrap();
        ys.push(y[0]);
        if step < n {
            let h = exp.time_at(step + 1) - t;
            p.do_step(t, h, true).unwrap();
            c.do_step(t, h, true).unwrap();
        }
    }
    p.terminate().unwrap();
    c.terminate().unwrap();
    ys
}

#[test]
fn fmi3_model_descriptions_parse_with_fmi_schema() {
    let plant = import3("MrfBearingPlant.fmu");
    let md = plant.model_description();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(vr3(&plant, "coil_current"), 0);
    assert_eq!(vr3(&plant, "time"), 99);
    let two: Fmi2Import = fmi::import::from_path(plant_fmu()).unwrap();
    // One interface, one token: the instantiationToken is the FMI 2.0 GUID.
    assert_eq!(md.instantiation_token, two.model_description().guid);
    assert_eq!(md.model_structure.outputs().count(), 10);
    assert_eq!(
        md.model_structure.continuous_state_derivatives().count(),
        16
    );
    assert_eq!(md.model_structure.event_indicators().count(), 1);
}

#[test]
fn fmi3_closed_loop_reproduces_table4_bit_for_bit_with_fmi2() {
    let plant3 = import3("MrfBearingPlant.fmu");
    let controller3 = import3("IgwoPidController.fmu");
    let plant2: Fmi2Import = fmi::import::from_path(plant_fmu()).unwrap();
    let controller2: Fmi2Import = fmi::import::from_path(controller_fmu()).unwrap();
    let exp = StepExperiment::default();
    let time: Vec<f64> = (0..=exp.step_count()).map(|k| exp.time_at(k)).collect();
    for row in TABLE4 {
        let gains = [row.kp, row.ki, row.kd];
        let y3 = loop3(&plant3, &controller3, gains);
        let y2 = loop2(&plant2, &controller2, gains);
        assert!(
            y3.iter().zip(&y2).all(|(a, b)| a.to_bits() == b.to_bits()),
            "{}: FMI 3.0 and FMI 2.0 loops differ",
            row.controller
        );
        let m = StepMetrics::from_response(&time, &y3, exp.setpoint_um, 0.0);
        assert_matches_reference(&row, &m);
    }
}
