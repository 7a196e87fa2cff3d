//! Model Exchange through the C API of the shipped binaries: the
//! state machine of FMI 2.0 section 3.2.3, the refusals and their messages,
//! the Jacobians against central differences, FMU states, the event that
//! ends a run, and the continuous loop of the two FMUs.

use integration_tests::raw_api::{Api, OK};
use integration_tests::{controller_fmu, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::paper::TABLE4;
use mrf_models::StepMetrics;
use mrf_tools::continuous_master::{self, OdeSolver, Tolerances};
use mrf_tools::importer::{Fmu, LogLevel, Slave};
use mrf_tools::master::parameter_list as named;

/// An ME instance through Initialization Mode with `parameters`, then in
/// Continuous-Time Mode.
fn running<'a>(fmu: &'a Fmu, parameters: &[(&str, &str)]) -> Slave<'a> {
    let mut s = fmu.instantiate_model_exchange("me", LogLevel::Off).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    for (name, value) in parameters {
        s.set_by_name(name, value).unwrap();
    }
    s.exit_initialization_mode().unwrap();
    s.settle_events().unwrap();
    s.enter_continuous_time_mode().unwrap();
    s
}

/// The calls of 3.2.3 in their states; calls outside them are refused with
/// a message that names the state and the section.
#[test]
fn state_machine_and_refusals() {
    let api = Api::load(plant_fmu());
    let guid = api.guid();
    let c = unsafe {
        (api.instantiate)(
            c"me".as_ptr(),
            0,
            guid.as_ptr(),
            std::ptr::null(),
            &*api.callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "{:?}", api.sink.take());
    let me = api.fmu.model_exchange_api().unwrap();
    let n = api.fmu.description.derivatives.len();
    assert_eq!(n, 16);
    let mut x = vec![0.0; n];
    unsafe {
        // Instantiated: nominals yes, derivatives no.
        assert_eq!(
            (me.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), n),
            OK
        );
        assert!(x.iter().all(|&v| v == 1.0), "the states are scaled: {x:?}");
        api.assert_refused((me.get_derivatives)(c, x.as_mut_ptr(), n), "Instantiated");
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.enter_initialization_mode)(c), OK);
        // Initialization Mode: the initial unknowns can be read.
        assert_eq!((me.get_continuous_states)(c, x.as_mut_ptr(), n), OK);
        assert!(x.iter().all(|&v| v == 0.0), "at rest: {x:?}");
        api.assert_refused((me.set_continuous_states)(c, x.as_ptr(), n), "3.2.3");
        assert_eq!((api.exit_initialization_mode)(c), OK);
        // Event Mode after initialization.
        api.assert_refused((me.set_continuous_states)(c, x.as_ptr(), n), "EventMode");
        api.assert_refused((api.do_step)(c, 0.0, 1e-3, 1), "Co-Simulation function");
        let mut info = std::mem::zeroed();
        assert_eq!((me.new_discrete_states)(c, &mut info), OK);
        assert_eq!(info.terminate_simulation, 0);
        api.assert_refused(
            (me.new_discrete_states)(c, std::ptr::null_mut()),
            "fmi2EventInfo is NULL",
        );
        assert_eq!((me.enter_continuous_time_mode)(c), OK);
        // Continuous-Time Mode: lengths, NaN and parameters are checked.
        api.assert_refused(
            (me.set_continuous_states)(c, x.as_ptr(), n - 1),
            "nx = 15, but this FMU has 16",
        );
        x[3] = f64::NAN;
        api.assert_refused((me.set_continuous_states)(c, x.as_ptr(), n), "x[3] = NaN");
        x[3] = 0.5;
        assert_eq!((me.set_continuous_states)(c, x.as_ptr(), n), OK);
        let mut z = [0.0; 1];
        assert_eq!((me.get_event_indicators)(c, z.as_mut_ptr(), 1), OK);
        api.assert_refused((me.get_event_indicators)(c, z.as_mut_ptr(), 2), "ni = 2");
        api.assert_refused((me.set_time)(c, f64::INFINITY), "not a finite number");
        let (mut enter, mut stop) = (1, 1);
        assert_eq!(
            (me.completed_integrator_step)(c, 1, &mut enter, &mut stop),
            OK
        );
        assert_eq!((enter, stop), (0, 0));
        api.assert_refused((me.new_discrete_states)(c, &mut info), "ContinuousTimeMode");
        let load = api.vr("external_load");
        assert_eq!(
            (api.set_real)(c, &load, 1, &900.0),
            OK,
            "an input in Continuous-Time Mode"
        );
        let fixed = api.vr("G1.num.s0");
        api.assert_refused((api.set_real)(c, &fixed, 1, &1.0), "G1.num.s0");
        assert_eq!((me.enter_event_mode)(c), OK);
        assert_eq!((api.terminate)(c), OK);
        (api.free_instance)(c);
    }
    // A co-simulation instance refuses every model-exchange function.
    let c = api.initialized();
    unsafe {
        api.assert_refused(
            (me.get_derivatives)(c, x.as_mut_ptr(), n),
            "created for Co-Simulation",
        );
        api.assert_refused((me.enter_event_mode)(c), "created for Co-Simulation");
        (api.free_instance)(c);
    }
}

/// d der(x) / d x, d der(x) / d u and d y / d x from
/// fmi2GetDirectionalDerivative against central differences of
/// fmi2GetDerivatives and fmi2GetReal, at a state off rest.
fn jacobian_matches_differences(
    fmu: &Fmu,
    (relative_tolerance, floor): (f64, f64),
    parameters: &[(&str, &str)],
    inputs: &[&str],
    outputs: &[&str],
) {
    let mut s = running(fmu, parameters);
    let n = s.state_count();
    let md = &fmu.description;
    let state_vr: Vec<u32> = md
        .derivatives
        .iter()
        .map(|d| {
            // The state the derivative names (its `derivative` attribute).
            let state = md.variables[d.variable].derivative.expect("a derivative");
            md.variables[state].value_reference
        })
        .collect();
    let derivative_vr: Vec<u32> = md
        .derivatives
        .iter()
        .map(|d| md.variables[d.variable].value_reference)
        .collect();
    let x: Vec<f64> = (0..n).map(|k| 0.1 * (k as f64 + 1.0).sin()).collect();
    s.set_continuous_states(&x).unwrap();
    let input_vr: Vec<u32> = inputs.iter().map(|n| fmu.vr(n).unwrap()).collect();
    let output_vr: Vec<u32> = outputs.iter().map(|n| fmu.vr(n).unwrap()).collect();
    let unknowns: Vec<u32> = derivative_vr.iter().chain(&output_vr).copied().collect();
    let evaluate = |s: &mut Slave<'_>| -> Vec<f64> {
        let mut dx = vec![0.0; n];
        s.get_derivatives(&mut dx).unwrap();
        let mut y = vec![0.0; output_vr.len()];
        s.get_real(&output_vr, &mut y).unwrap();
        dx.into_iter().chain(y).collect()
    };
    let knowns: Vec<(u32, bool)> = state_vr
        .iter()
        .map(|&v| (v, true))
        .chain(input_vr.iter().map(|&v| (v, false)))
        .collect();
    let mut checked = 0;
    for (k, &(known, is_state)) in knowns.iter().enumerate() {
        let api = fmu.api();
        let mut column = vec![0.0; unknowns.len()];
        let status = unsafe {
            (api.get_directional_derivative)(
                s.component(),
                unknowns.as_ptr(),
                unknowns.len(),
                &known,
                1,
                &1.0,
                column.as_mut_ptr(),
            )
        };
        assert_eq!(status, OK, "{:?}", s.log_messages());
        let h = 1e-5;
        let mut at = |delta: f64| -> Vec<f64> {
            if is_state {
                let mut moved = x.clone();
                moved[k] += delta;
                s.set_continuous_states(&moved).unwrap();
            } else {
                let base = s.get_real1(known).unwrap();
                s.set_real(&[known], &[base + delta]).unwrap();
            }
            let v = evaluate(&mut s);
            if is_state {
                s.set_continuous_states(&x).unwrap();
            } else {
                let base = s.get_real1(known).unwrap();
                s.set_real(&[known], &[base - delta]).unwrap();
            }
            v
        };
        let (plus, minus) = (at(h), at(-h));
        for (i, &j) in column.iter().enumerate() {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            let scale = fd.abs().max(j.abs()).max(floor);
            assert!(
                (fd - j).abs() <= relative_tolerance * scale,
                "d unknown {} / d known {known}: directional {j}, differences {fd}",
                unknowns[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 0);
}

#[test]
fn plant_jacobians_match_differences() {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let outputs = ["rotor_y", "rotor_y_rate", "film_force", "flux_density"];
    let inputs = ["coil_current", "external_load"];
    jacobian_matches_differences(&fmu, (1e-5, 1e-6), &[], &inputs, &outputs);
    let mut physics = vec![
        ("model", "2"),
        ("grid.n_theta", "36"),
        ("grid.n_z", "7"),
        ("coil.time_constant", "0.005"),
    ];
    jacobian_matches_differences(&fmu, (1e-5, 1e-6), &physics, &inputs, &outputs);
    // The nonlinear model's partials are differences of film solves
    // themselves (converged to 1e-14, warm-started): agreement to 1e-3, and
    // what is below 1e-3 (scaled states per second) is the solves' scatter.
    physics[0] = ("model", "3");
    jacobian_matches_differences(
        &fmu,
        (1e-3, 1.0),
        &physics,
        &inputs,
        &["rotor_y", "rotor_y_rate"],
    );
}

#[test]
fn controller_jacobians_match_differences() {
    let fmu = Fmu::load(&controller_fmu()).unwrap();
    let inputs = ["setpoint", "measurement", "measurement_rate"];
    jacobian_matches_differences(&fmu, (1e-5, 1e-6), &[], &inputs, &["coil_current"]);
    let filtered = [
        ("derivative_filter_time", "0.01"),
        ("derivative_on_measurement", "false"),
    ];
    jacobian_matches_differences(&fmu, (1e-5, 1e-6), &filtered, &inputs, &["coil_current"]);
}

/// An FMU state taken in Continuous-Time Mode brings back the states and
/// outputs, in the same instance and serialized into a fresh one; a
/// co-simulation instance refuses it.
#[test]
fn fmu_states_under_model_exchange() {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let mut s = running(&fmu, &[]);
    let n = s.state_count();
    // The transfer function's six states (the rest are not its states).
    let x: Vec<f64> = (0..n)
        .map(|k| if k < 6 { (k + 1) as f64 * 0.01 } else { 0.0 })
        .collect();
    s.set_continuous_states(&x).unwrap();
    s.set_real(&[fmu.vr("coil_current").unwrap()], &[0.3])
        .unwrap();
    let y = fmu.vr("rotor_y").unwrap();
    let saved_y = s.get_real1(y).unwrap();
    let bytes = s.serialize_state().unwrap();
    s.set_continuous_states(&vec![0.0; n]).unwrap();
    assert_ne!(s.get_real1(y).unwrap(), saved_y);
    s.restore_serialized_state(&bytes).unwrap();
    assert_eq!(s.get_real1(y).unwrap(), saved_y);
    let mut back = vec![0.0; n];
    s.get_continuous_states(&mut back).unwrap();
    for (a, b) in back.iter().zip(&x) {
        assert!(
            (a - b).abs() <= 1e-15 * b.abs().max(1.0),
            "{back:?} vs {x:?}"
        );
    }
    let mut fresh = running(&fmu, &[]);
    fresh.restore_serialized_state(&bytes).unwrap();
    assert_eq!(fresh.get_real1(y).unwrap(), saved_y);
    let mut cs = fmu.instantiate("cs", false).unwrap();
    cs.setup_experiment(0.0, None).unwrap();
    cs.enter_initialization_mode().unwrap();
    cs.exit_initialization_mode().unwrap();
    let e = cs.restore_serialized_state(&bytes).unwrap_err();
    let log = cs.log_messages().join("\n");
    assert!(
        log.contains("ContinuousTimeMode") || format!("{e:#}").contains("ContinuousTimeMode"),
        "{log}"
    );
}

/// The linearized rotor pushed down by a load far beyond what its film can
/// carry: the event indicator (0.99 - eccentricity ratio) changes sign, and
/// the event ends the run with a message instead of running on into NaN.
#[test]
fn journal_contact_ends_the_run_with_a_message() {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let mut s = running(
        &fmu,
        &[("model", "2"), ("grid.n_theta", "36"), ("grid.n_z", "7")],
    );
    let n = s.state_count();
    let mut z = [0.0];
    s.get_event_indicators(&mut z).unwrap();
    assert!(z[0] > 0.0, "{z:?}");
    s.set_real(&[fmu.vr("external_load").unwrap()], &[2e6])
        .unwrap();
    // Explicit Euler on the scaled states, until the indicator crosses.
    let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
    s.get_continuous_states(&mut x).unwrap();
    let h = 1e-6;
    let mut t = 0.0;
    while z[0] > 0.0 {
        assert!(t < 0.05, "no contact by {t} s");
        s.get_derivatives(&mut dx).unwrap();
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += h * di;
        }
        t += h;
        s.set_time(t).unwrap();
        s.set_continuous_states(&x).unwrap();
        s.get_event_indicators(&mut z).unwrap();
    }
    s.enter_event_mode().unwrap();
    let d = s.new_discrete_states().unwrap();
    assert!(d.terminate_simulation);
    let log = s.log_messages().join("\n");
    assert!(
        log.contains("touches the bearing") && log.contains("eccentricity ratio"),
        "{log}"
    );
    let e = s.settle_events().unwrap_err();
    assert!(format!("{e:#}").contains("terminate"), "{e:#}");
}

/// Both FMUs and docs/REFERENCE.md section 1's step experiment (10 um at t = 0,
/// 5 s, sampled every 1 ms).
fn table4_setting() -> (Fmu, Fmu, StepExperiment) {
    let experiment = StepExperiment {
        setpoint_um: 10.0,
        step_time_s: 0.0,
        stop_time_s: 5.0,
        step_s: 1e-3,
    };
    let (plant, controller) = both_fmus();
    (plant, controller, experiment)
}

fn both_fmus() -> (Fmu, Fmu) {
    (
        Fmu::load(&plant_fmu()).unwrap(),
        Fmu::load(&controller_fmu()).unwrap(),
    )
}

/// A Table 4 row's gains as controller parameters.
fn gains_of(row: &mrf_models::paper::Table4Row) -> Vec<(String, String)> {
    let [kp, ki, kd] = [row.kp, row.ki, row.kd].map(|g| g.to_string());
    named(&[("Kp", &kp), ("Ki", &ki), ("Kd", &kd)])
}

/// The two ME FMUs under `mrf-tools simulate --interface model-exchange`'s
/// master give the continuous loop of docs/REFERENCE.md section 1 (python-control)
/// for every row of Table 4: tr and ts within 0.5 %, Mp within 0.05 points.
#[test]
fn continuous_loop_reproduces_the_reference_table4() {
    let (plant, controller, experiment) = table4_setting();
    for row in &TABLE4 {
        let gains = gains_of(row);
        let (rec, stats) = continuous_master::run(
            &plant,
            &controller,
            &experiment,
            &[],
            &gains,
            Tolerances::default(),
        )
        .unwrap();
        let y = rec.column("rotor_y").unwrap();
        let m = StepMetrics::from_response(&rec.time_s, y, 10.0, 0.0);
        let (tr, ts) = (m.rise_time_s.unwrap(), m.settling_time_s.unwrap());
        assert!(
            (tr / row.reference_rise_time_s - 1.0).abs() < 5e-3,
            "{}: tr {tr}",
            row.controller
        );
        assert!(
            (ts / row.reference_settling_time_s - 1.0).abs() < 5e-3,
            "{}: ts {ts}",
            row.controller
        );
        assert!(
            (m.overshoot_percent - row.reference_overshoot_percent).abs() < 0.05,
            "{}: Mp {}",
            row.controller,
            m.overshoot_percent
        );
        assert!(stats.accepted_steps > 10 && stats.derivative_evaluations > stats.accepted_steps);
        assert_eq!(stats.solver, OdeSolver::Dopri5, "not stiff: no fallback");
    }
}

/// The ROS2 integrator of the master gives the same continuous loop as
/// Dormand-Prince where both apply: docs/REFERENCE.md section 1's IGWO row, tr
/// and ts within 0.5 %, Mp within 0.05 points, as above.
#[test]
fn ros2_reproduces_the_reference_igwo_row() {
    let (plant, controller, experiment) = table4_setting();
    let row = &TABLE4[3];
    let gains = gains_of(row);
    let ros2 = Tolerances {
        solver: OdeSolver::Ros2,
        ..Tolerances::default()
    };
    let (rec, stats) =
        continuous_master::run(&plant, &controller, &experiment, &[], &gains, ros2).unwrap();
    let m = StepMetrics::from_response(&rec.time_s, rec.column("rotor_y").unwrap(), 10.0, 0.0);
    let (tr, ts) = (m.rise_time_s.unwrap(), m.settling_time_s.unwrap());
    assert!(
        (tr / row.reference_rise_time_s - 1.0).abs() < 5e-3,
        "tr {tr}"
    );
    assert!(
        (ts / row.reference_settling_time_s - 1.0).abs() < 5e-3,
        "ts {ts}"
    );
    assert!(
        (m.overshoot_percent - row.reference_overshoot_percent).abs() < 0.05,
        "Mp {}",
        m.overshoot_percent
    );
    assert_eq!(rec.time_s.len(), 5001);
    assert!(stats.accepted_steps > 10);
}

/// The linearized physics plant is stiff (the squeeze film's damping):
/// Dormand-Prince gives up with a message that names the way out, and the
/// default solver choice (auto) then runs ROS2, to the bit as asked for
/// directly, with a response that moves.
#[test]
fn a_stiff_plant_falls_back_to_ros2() {
    let (plant, controller) = both_fmus();
    let experiment = StepExperiment {
        setpoint_um: 10.0,
        step_time_s: 0.05,
        stop_time_s: 0.2,
        step_s: 1e-3,
    };
    let linearized = named(&[("model", "linearized")]);
    let run = |solver| {
        continuous_master::run(
            &plant,
            &controller,
            &experiment,
            &linearized,
            &[],
            Tolerances {
                relative: 1e-7,
                absolute: 1e-9,
                solver,
            },
        )
    };
    let err = run(OdeSolver::Dopri5).unwrap_err().to_string();
    assert!(err.contains("stiff") && err.contains("ROS2"), "{err}");
    let (auto, stats) = run(OdeSolver::Auto).unwrap();
    assert_eq!(stats.solver, OdeSolver::Ros2);
    let (ros2, _) = run(OdeSolver::Ros2).unwrap();
    assert_eq!(auto.columns, ros2.columns);
    let y = auto.column("rotor_y").unwrap();
    assert_eq!(y.len(), 201);
    assert_eq!(y[49], 0.0, "at rest before the step");
    assert!(y[200] > 1.0, "the rotor follows the setpoint: {}", y[200]);
}

/// The nonlinear physics plant (both films re-solved in every derivative
/// evaluation) under the master's ROS2 agrees with its own Co-Simulation
/// step (the plant's ROS2 with the sampled PID at 1e-4 s) to 1 % of the
/// response, 30 ms after a setpoint step, with gains it can follow.
#[test]
fn the_nonlinear_plant_under_model_exchange_agrees_with_co_simulation() {
    let (plant, controller) = both_fmus();
    let experiment = StepExperiment {
        setpoint_um: 10.0,
        step_time_s: 0.02,
        stop_time_s: 0.05,
        step_s: 1e-4,
    };
    let nonlinear = named(&[
        ("model", "nonlinear"),
        ("grid.n_theta", "36"),
        ("grid.n_z", "7"),
    ]);
    let gains = named(&[("Kp", "0.05"), ("Ki", "0.001"), ("Kd", "0")]);
    let tolerances = Tolerances {
        relative: 1e-6,
        absolute: 1e-8,
        solver: OdeSolver::Auto,
    };
    let (me, _) = continuous_master::run(
        &plant,
        &controller,
        &experiment,
        &nonlinear,
        &gains,
        tolerances,
    )
    .unwrap();
    let cs = mrf_tools::master::ClosedLoop::new(&plant, &controller, false)
        .unwrap()
        .run(&experiment, &nonlinear, &gains)
        .unwrap();
    let (y_me, y_cs) = (me.column("rotor_y").unwrap(), cs.column("rotor_y").unwrap());
    assert_eq!(y_me.len(), y_cs.len());
    let peak = y_cs.iter().fold(0.0f64, |m, y| m.max(y.abs()));
    assert!(peak > 0.5, "the rotor moves: {peak} um");
    for (k, (a, b)) in y_me.iter().zip(y_cs).enumerate() {
        assert!(
            (a - b).abs() < 0.01 * peak,
            "t = {} s: {a} vs {b}",
            me.time_s[k]
        );
    }
}
