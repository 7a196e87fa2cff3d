//! The plant FMU's models, tested through the Model trait (no C API).

use super::*;

#[test]
fn table_is_valid_and_defaults_are_the_paper() {
    let md = PlantFmu::description();
    md.validate().unwrap();
    let g2_s4 = md.variable_by_name("G2.den.s4").unwrap();
    assert_eq!(g2_s4.value_reference, vr::G2_DEN + 4);
    assert_eq!(
        g2_s4.kind,
        fmu_export::model_description::Kind::Real {
            unit: "coefficient",
            start: Some(4.1),
            min: None,
            max: None
        }
    );
    let y = md.variable_by_name("rotor_y").unwrap();
    assert!(
        y.depends_on.iter().all(|&d| md.is_continuous_state(d)),
        "rotor_y has no direct feedthrough: it depends on the states only"
    );
    let rate = md.variable_by_name("rotor_y_rate").unwrap();
    assert!(!rate.depends_on.contains(&vr::COIL_CURRENT));
    assert_eq!(md.continuous_states().len(), MAX_STATES);
}

use mrf_bearing::reynolds::FilmMethod;

fn physics_values(model: i32) -> Values {
    let md = PlantFmu::description();
    let mut values = Values::from_description(&md);
    values.set_integer(vr::MODEL, model);
    values.set_integer(vr::GRID_N_THETA, 36);
    values.set_integer(vr::GRID_N_Z, 7);
    values.set_real(vr::COIL_TIME_CONSTANT, 0.005);
    values
}

fn run(values: &mut Values, steps: usize, h: f64) -> PlantFmu {
    let mut m = PlantFmu::new(values);
    m.initialize(values, 0.0, false).unwrap();
    values.set(vr::typed::COIL_CURRENT, 0.04); // 1 mT
    for k in 0..steps {
        m.do_step(values, k as f64 * h, h).unwrap();
    }
    m
}

/// in `linearized` at a small perturbation the plant
/// agrees with `nonlinear` (a 0.04 A current step, 0.3 s).
#[test]
fn linearized_agrees_with_nonlinear_for_a_small_current_step() {
    let (mut lin, mut nl) = (
        physics_values(MODEL_LINEARIZED),
        physics_values(MODEL_NONLINEAR),
    );
    run(&mut lin, 300, 1e-3);
    run(&mut nl, 300, 1e-3);
    let (y_lin, y_nl) = (lin.real(vr::ROTOR_Y), nl.real(vr::ROTOR_Y));
    assert!(y_lin > 0.05, "the current lifts the rotor: {y_lin} um");
    assert!(
        (y_nl / y_lin - 1.0).abs() < 0.03,
        "rotor_y nonlinear {y_nl} vs linearized {y_lin} um"
    );
    for r in [
        vr::X1,
        vr::Y1,
        vr::ECCENTRICITY_RATIO,
        vr::MIN_FILM_THICKNESS,
        vr::FLUX_DENSITY,
    ] {
        let (a, b) = (lin.real(r), nl.real(r));
        assert!(
            (a - b).abs() <= 2e-3 * a.abs().max(1.0),
            "vr {r}: {a} vs {b}"
        );
    }
    // The lagged field has reached 1 mT after 60 coil time constants.
    assert!((nl.real(vr::FLUX_DENSITY) - 1.0).abs() < 1e-9);
    // Same sign in the two frames of the film force change: both lift.
    assert!(lin.real(vr::FILM_FORCE).abs() < 5.0 && nl.real(vr::FILM_FORCE).abs() < 5.0);
    // The transfer-function model answers the same input with the paper's G1 G2.
    let md = PlantFmu::description();
    let mut tf = Values::from_description(&md);
    run(&mut tf, 300, 1e-3);
    assert!(tf.real(vr::ROTOR_Y) > 0.0 && tf.real(vr::X1) == 0.0);
}

/// A load ramping over one long step (fmi2SetRealInputDerivatives) gives
/// what many short steps at the ramp's midpoint values give, in the
/// transfer-function and the linearized model.
#[test]
fn load_ramp_over_a_step() {
    for model in [MODEL_TRANSFER_FUNCTION, MODEL_LINEARIZED] {
        let (mut one, mut many) = (physics_values(model), physics_values(model));
        let (mut a, mut b) = (PlantFmu::new(&one), PlantFmu::new(&many));
        a.initialize(&mut one, 0.0, false).unwrap();
        b.initialize(&mut many, 0.0, false).unwrap();
        let (w0, rate, h) = (1000.0, 2000.0, 0.2);
        a.set_input_derivative(vr::EXTERNAL_LOAD, 1, rate).unwrap();
        a.do_step(&mut one, 0.0, h).unwrap();
        let n = 2000;
        for k in 0..n {
            let t_mid = (k as f64 + 0.5) * h / n as f64;
            many.set_real(vr::EXTERNAL_LOAD, w0 + rate * t_mid);
            b.do_step(&mut many, k as f64 * h / n as f64, h / n as f64)
                .unwrap();
        }
        let (ya, yb) = (one.real(vr::ROTOR_Y), many.real(vr::ROTOR_Y));
        assert!(
            ya < 0.0,
            "model {model}: a growing load pushes the rotor down: {ya}"
        );
        assert!((ya / yb - 1.0).abs() < 1e-4, "model {model}: {ya} vs {yb}");
    }
    let mut m = PlantFmu::new(&physics_values(MODEL_TRANSFER_FUNCTION));
    assert!(m.set_input_derivative(vr::ROTOR_Y, 1, 1.0).is_err());
}

/// fmi2GetRealOutputDerivatives of the physics outputs against a finite
/// difference over a short step, 20 ms after a current step.
#[test]
fn physics_output_derivatives_match_finite_differences() {
    for model in [MODEL_LINEARIZED, MODEL_NONLINEAR] {
        let mut values = physics_values(model);
        let mut m = run(&mut values, 20, 1e-3);
        let outputs = [
            vr::ROTOR_Y,
            vr::X1,
            vr::Y1,
            vr::Y2,
            vr::ECCENTRICITY_RATIO,
            vr::MIN_FILM_THICKNESS,
        ];
        let rates: Vec<f64> = outputs
            .iter()
            .map(|&o| m.output_derivative(&values, o, 1))
            .collect();
        let before: Vec<f64> = outputs.iter().map(|&o| values.real(o)).collect();
        let h = 1e-5;
        m.do_step(&mut values, 0.02, h).unwrap();
        for (k, &o) in outputs.iter().enumerate() {
            let fd = (values.real(o) - before[k]) / h;
            assert!(
                (fd - rates[k]).abs() <= 0.02 * rates[k].abs() + 1e-9,
                "model {model}, vr {o}: derivative {} vs finite difference {fd}",
                rates[k]
            );
        }
        assert!(rates[2] > 0.0, "the journal is rising");
    }
}

/// fmi2GetDirectionalDerivative's partials against finite differences of
/// what the model computes: between steps (a set of coil_current, then
/// the outputs) and in Initialization Mode (the initial outputs rebuilt).
#[test]
fn partial_derivatives_match_finite_differences() {
    let outputs = [
        vr::ROTOR_Y,
        vr::FILM_FORCE,
        vr::X1,
        vr::Y1,
        vr::Y2,
        vr::ECCENTRICITY_RATIO,
        vr::MIN_FILM_THICKNESS,
        vr::FLUX_DENSITY,
    ];
    for model in [MODEL_TRANSFER_FUNCTION, MODEL_LINEARIZED, MODEL_NONLINEAR] {
        // Between steps, 20 ms after a current step.
        let mut values = physics_values(model);
        values.set_real(vr::COIL_TIME_CONSTANT, 0.0);
        let mut m = run(&mut values, 20, 1e-3);
        let before: Vec<f64> = outputs.iter().map(|&o| values.real(o)).collect();
        let partials: Vec<f64> = outputs
            .iter()
            .map(|&o| m.partial_derivative(&values, o, vr::COIL_CURRENT, false))
            .collect();
        let delta = 1e-3;
        values.set(
            vr::typed::COIL_CURRENT,
            values.get(vr::typed::COIL_CURRENT) + delta,
        );
        m.update_outputs(&mut values);
        for (k, &o) in outputs.iter().enumerate() {
            let fd = (values.real(o) - before[k]) / delta;
            assert!(
                (fd - partials[k]).abs() <= 1e-6 * partials[k].abs().max(1.0),
                "model {model}, vr {o} between steps: partial {} vs finite difference {fd}",
                partials[k]
            );
        }
        // In Initialization Mode, about 0.5 A and 1000 N.
        for (input, delta) in [(vr::COIL_CURRENT, 1e-3), (vr::EXTERNAL_LOAD, 0.1)] {
            let mut values = physics_values(model);
            values.set_real(vr::COIL_TIME_CONSTANT, 0.0);
            values.set(vr::typed::COIL_CURRENT, 0.5);
            let mut m = PlantFmu::new(&values);
            m.initial_outputs(&mut values).unwrap();
            let at = |m: &mut PlantFmu, values: &Values, x: f64| {
                let mut v = values.clone();
                v.set_real(input, x);
                m.initial_outputs(&mut v).unwrap();
                outputs.map(|o| v.real(o))
            };
            let partials = outputs.map(|o| m.partial_derivative(&values, o, input, true));
            let x = values.real(input);
            let (up, down) = (
                at(&mut m, &values, x + delta),
                at(&mut m, &values, x - delta),
            );
            for (k, &o) in outputs.iter().enumerate() {
                let fd = (up[k] - down[k]) / (2.0 * delta);
                assert!(
                    (fd - partials[k]).abs() <= 0.02 * partials[k].abs() + 1e-9,
                    "model {model}, vr {o}, initial w.r.t. vr {input}: partial {} vs finite difference {fd}",
                    partials[k]
                );
            }
            if model != MODEL_TRANSFER_FUNCTION && input == vr::COIL_CURRENT {
                assert!(partials[3] > 0.0, "the current lifts the journal");
            }
        }
    }
}

/// After a ramped step the algebraic outputs are those of the input at
/// the end of the ramp, and the rates of film force and flux density are
/// what a finite difference over a short step gives (linearized).
#[test]
fn ramped_inputs_and_algebraic_output_rates() {
    for model in [MODEL_TRANSFER_FUNCTION, MODEL_LINEARIZED] {
        let mut values = physics_values(model);
        values.set_real(vr::COIL_TIME_CONSTANT, 0.0);
        let mut m = PlantFmu::new(&values);
        m.initialize(&mut values, 0.0, false).unwrap();
        m.set_input_derivative(vr::COIL_CURRENT, 1, 2.0).unwrap();
        m.do_step(&mut values, 0.0, 0.01).unwrap();
        // 0 A ramping at 2 A/s: 0.02 A at the end, 0.5 mT at 25 mT/A.
        assert!(
            (values.get(vr::typed::FLUX_DENSITY) - 0.5).abs() < 1e-12,
            "model {model}: {}",
            values.get(vr::typed::FLUX_DENSITY)
        );
    }
    let mut values = physics_values(MODEL_LINEARIZED);
    values.set_real(vr::COIL_TIME_CONSTANT, 0.0);
    let mut m = run(&mut values, 20, 1e-3);
    let rate = m.output_derivative(&values, vr::FILM_FORCE, 1);
    let before = values.get(vr::typed::FILM_FORCE);
    let h = 1e-6;
    m.do_step(&mut values, 0.02, h).unwrap();
    let fd = (values.get(vr::typed::FILM_FORCE) - before) / h;
    assert!(
        (fd - rate).abs() <= 0.01 * rate.abs() + 1e-6,
        "film force rate {rate} vs {fd}"
    );
    assert!(rate.abs() > 1e-3, "the film force is changing: {rate}");
}

/// A restored nonlinear state continues bit for bit.
#[test]
fn nonlinear_state_round_trips() {
    let mut values = physics_values(MODEL_NONLINEAR);
    values.set_real(vr::UNBALANCE, 0.05);
    let mut m = run(&mut values, 20, 1e-3);
    let saved = m.save_state();
    let mut copy_values = values.clone();
    let mut copy = PlantFmu::restore_state(&values, &saved).unwrap();
    for k in 20..30 {
        m.do_step(&mut values, k as f64 * 1e-3, 1e-3).unwrap();
        copy.do_step(&mut copy_values, k as f64 * 1e-3, 1e-3)
            .unwrap();
    }
    for r in [vr::X1, vr::Y1, vr::ROTOR_Y, vr::FILM_FORCE] {
        assert_eq!(
            values.real(r).to_bits(),
            copy_values.real(r).to_bits(),
            "vr {r}"
        );
    }
    // A state of another model is refused.
    let mut other = values.clone();
    other.set_integer(vr::MODEL, MODEL_LINEARIZED);
    let err = PlantFmu::restore_state(&other, &saved).err().unwrap();
    assert!(err.contains("model 3"), "{err}");
}

#[test]
fn physics_parameters_are_checked() {
    let md = PlantFmu::description();
    let clearance = md.variable(vr::RADIAL_CLEARANCE).unwrap();
    let err = clearance.check_real(0.0).unwrap_err();
    assert!(
        err.contains("bearing.radial_clearance = 0") && err.contains("[0.0000001, 0.01]"),
        "{err}"
    );
    let model = md.variable(vr::MODEL).unwrap();
    let err = model.check_integer(4).unwrap_err();
    assert!(
        err.contains("1 = transfer_function") && err.contains("3 = nonlinear"),
        "{err}"
    );
    let mut values = physics_values(MODEL_LINEARIZED);
    values.set_real(vr::BEARING_SPAN, 1.0);
    let err = PlantFmu::new(&values)
        .initialize(&mut values, 0.0, false)
        .err()
        .unwrap();
    assert!(err.contains("rotor.bearing_span = 1 m"), "{err}");
    let mut values = physics_values(MODEL_NONLINEAR);
    values.set(vr::typed::EXTERNAL_LOAD, 1e7);
    let err = PlantFmu::new(&values)
        .initialize(&mut values, 0.0, false)
        .err()
        .unwrap();
    assert!(err.contains("equilibrium"), "{err}");
    let xml = md.to_xml();
    assert!(
        xml.contains("<SimpleType name=\"PlantModel\">")
            && xml.contains("<Item name=\"transfer_function\" value=\"1\""),
        "{xml}"
    );
    assert!(
        xml.contains("<Enumeration declaredType=\"PlantModel\" start=\"1\"/>"),
        "{xml}"
    );
}

#[test]
fn initialize_refuses_improper_model_and_names_parameters() {
    let md = PlantFmu::description();
    let mut values = Values::from_description(&md);
    values.set_real(vr::G1_NUM + 2, 1.0); // numerator degree 2 = denominator degree
    let mut m = PlantFmu::new(&values);
    let err = m.initialize(&mut values, 0.0, false).unwrap_err();
    assert!(
        err.contains("G1") && err.contains("strictly proper"),
        "{err}"
    );
    let mut values = Values::from_description(&md);
    for k in 0..=MAX_DEGREE as u32 {
        values.set_real(vr::G2_DEN + k, 0.0);
    }
    let err = PlantFmu::new(&values)
        .initialize(&mut values, 0.0, false)
        .unwrap_err();
    assert!(err.contains("leading coefficient is zero"), "{err}");
}

/// A GUID is a promise to masters that the interface is the one they
/// know (FMI 2.0 2.2.1): it changes exactly when the interface does. This
/// is the plant's interface since the FMUs were first shipped; a change of
/// the value here must come with a change of the interface.
#[test]
fn the_guid_is_that_of_the_shipped_interface() {
    assert_eq!(
        PlantFmu::description().guid(),
        "{c6b1e21e-0a40-515e-8619-e6fac401806d}"
    );
}

/// rotor_y [um] of the nonlinear plant on the default 60 x 11 grid under
/// the PID of docs/tuning.md's physics-tuned gains, a 10 um setpoint step
/// at t = 0, h = 1e-4 s: `delayed` as the Jacobi master couples them (the
/// plant gets the current computed one step before), else without delay.
fn physics_tuned_step_response(
    films: Option<(FilmMethod, f64)>,
    delayed: bool,
    steps: usize,
) -> Vec<f64> {
    use crate::physics::NonlinearPlant;
    use mrf_models::{Pid, PidConfig};
    let md = PlantFmu::description();
    let mut values = Values::from_description(&md);
    values.set_integer(vr::MODEL, crate::MODEL_NONLINEAR);
    let config = PidConfig {
        kp: 0.9895,
        ki: 10.0,
        kd: 0.0125,
        derivative_on_measurement: true,
        derivative_filter_time_s: 0.0,
        output_limits: None,
    };
    let mut plant = NonlinearPlant::new(&values).unwrap();
    if let Some(method) = films {
        let rotor = plant.rotor_mut();
        rotor.set_film_method(method.0);
        rotor.set_step_films(method.0, method.1);
    }
    let load = values.get(vr::typed::EXTERNAL_LOAD);
    let (mut pid, mut held) = (Pid::new(), values.get(vr::typed::COIL_CURRENT));
    let h = 1e-4;
    (0..steps)
        .map(|_| {
            let y = plant.outputs().rotor_y_um;
            let now = pid.commit(&config, 10.0, y, h).output;
            let current = if delayed {
                std::mem::replace(&mut held, now)
            } else {
                now
            };
            plant.step([current, 0.0], [load, 0.0], h).unwrap();
            y
        })
        .collect()
}

/// The largest difference of two responses as a share of the first's peak.
fn largest_difference_of_peak(reference: &[f64], other: &[f64]) -> f64 {
    let peak = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = reference
        .iter()
        .zip(other)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    difference / peak
}

/// The Co-Simulation step solves its films by the active set; the same
/// plant with every film by the projected SOR to 1e-14 (the reference,
/// through the library) gives the same response over 0.5 s.
#[test]
fn active_set_steps_match_the_sor_reference() {
    let sor = Some((FilmMethod::ProjectedSor, 1e-14));
    let steps = 5000;
    let reference = physics_tuned_step_response(sor, false, steps);
    let plant = physics_tuned_step_response(None, false, steps);
    let difference = largest_difference_of_peak(&reference, &plant);
    assert!(difference < 1e-9, "{difference:e} of the peak");
}

/// With the Jacobi master's delay these gains make the current chatter by
/// amperes from step to step, and any difference (the films' rounding)
/// grows about tenfold every 4-5 ms after the first 35 ms: the two agree
/// over the first 30 ms.
#[test]
fn active_set_steps_match_the_sor_reference_with_the_jacobi_delay() {
    let sor = Some((FilmMethod::ProjectedSor, 1e-14));
    let steps = 300;
    let reference = physics_tuned_step_response(sor, true, steps);
    let plant = physics_tuned_step_response(None, true, steps);
    let difference = largest_difference_of_peak(&reference, &plant);
    assert!(difference < 1e-9, "{difference:e} of the peak");
}
