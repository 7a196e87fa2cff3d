//! Drives both bundled FMUs through N full life cycles (instantiate,
//! initialize, step, get/set and serialize the FMU state, terminate, free),
//! through the FMI 2.0 and the FMI 3.0 entry points (and one fmi2FreeInstance
//! too many per cycle), for memory checkers:
//! `valgrind --leak-check=full fmu-cycles 1000`.

use integration_tests::{controller_fmu, fmu3, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_tools::continuous_master;
use mrf_tools::importer::{Fmu, LogLevel};
use mrf_tools::importer3::Fmu3;
use mrf_tools::master::{gains, ClosedLoop};

/// One instance: initialize with `parameters`, step, serialize and restore
/// its state, step again, terminate, free (on drop).
fn life_cycle(fmu: &Fmu, parameters: &[(&str, &str)]) -> anyhow::Result<()> {
    let mut slave = fmu.instantiate("cycle", false)?;
    slave.setup_experiment(0.0, None)?;
    slave.enter_initialization_mode()?;
    for (name, value) in parameters {
        slave.set_by_name(name, value)?;
    }
    slave.exit_initialization_mode()?;
    slave.do_step(0.0, 1e-4)?;
    let bytes = slave.serialize_state()?;
    slave.restore_serialized_state(&bytes)?;
    slave.do_step(1e-4, 1e-4)?;
    slave.terminate()
}

/// fmi2FreeInstance twice on one instance, a master's error: the second
/// call must read no freed memory (valgrind would report it).
fn freed_twice(fmu: &Fmu) -> anyhow::Result<()> {
    let api = fmu.api();
    let sink = mrf_tools::importer::LogSink::new(false);
    let callbacks = mrf_tools::importer::callbacks(&sink);
    let guid = std::ffi::CString::new(fmu.description.guid.clone())?;
    // SAFETY: the FMU's entry points with valid arguments; the double free is the test.
    unsafe {
        let c = (api.instantiate)(
            c"twice".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        anyhow::ensure!(!c.is_null(), "fmi2Instantiate refused");
        (api.free_instance)(c);
        (api.free_instance)(c);
    }
    Ok(())
}

/// One Model Exchange instance: initialize, the event iteration,
/// Continuous-Time Mode, states and derivatives, a Jacobian column, the FMU
/// state, an event, terminate, free.
fn model_exchange_cycle(fmu: &Fmu, parameters: &[(&str, &str)]) -> anyhow::Result<f64> {
    let mut s = fmu.instantiate_model_exchange("me-cycle", LogLevel::Off)?;
    s.setup_experiment(0.0, None)?;
    s.enter_initialization_mode()?;
    for (name, value) in parameters {
        s.set_by_name(name, value)?;
    }
    s.exit_initialization_mode()?;
    s.settle_events()?;
    s.enter_continuous_time_mode()?;
    let n = s.state_count();
    let (mut x, mut dx, mut nominal) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    s.get_continuous_states(&mut x)?;
    s.get_nominals(&mut nominal)?;
    x.iter_mut().for_each(|v| *v += 0.01);
    s.set_time(1e-3)?;
    s.set_continuous_states(&x)?;
    s.get_derivatives(&mut dx)?;
    let mut z = vec![0.0; fmu.description.number_of_event_indicators];
    s.get_event_indicators(&mut z)?;
    s.completed_integrator_step()?;
    let bytes = s.serialize_state()?;
    s.restore_serialized_state(&bytes)?;
    s.enter_event_mode()?;
    s.settle_events()?;
    s.terminate()?;
    Ok(dx.iter().sum())
}

/// The run's last rotor_y (a checksum that keeps the work observable).
fn last_rotor_y(rec: &mrf_tools::master::Recording) -> f64 {
    rec.column("rotor_y")
        .and_then(|c| c.last().copied())
        .unwrap_or(0.0)
}

/// One FMI 3.0 Co-Simulation and one Model Exchange instance through the
/// fmi3 entry points: initialize, step, the FMU state, dependencies and the
/// adjoint; the counts and derivatives of Model Exchange; terminate, free.
fn fmi3_cycle(fmu: &Fmu3) -> anyhow::Result<f64> {
    let api = &fmu.api;
    let mut s = fmu.instantiate_cs("fmi3-cycle")?;
    s.enter_initialization_mode(0.0, None)?;
    s.exit_initialization_mode()?;
    let output = fmu
        .description
        .unknowns("Output")
        .next()
        .map(|(vr, _)| vr)
        .unwrap_or(0);
    s.do_step(0.0, 1e-4)?;
    let bytes = s.serialize_state()?;
    s.restore_state(&bytes)?;
    s.do_step(1e-4, 1e-4)?;
    let mut y = [0.0];
    s.get_float64(&[output], &mut y)?;
    let mut n = 0;
    // SAFETY: our instance and output variables.
    unsafe {
        s.check(
            "fmi3GetNumberOfVariableDependencies",
            (api.get_number_of_variable_dependencies)(s.c, output, &mut n),
        )?;
        let (mut de, mut ind, mut ie, mut kinds) = (vec![0; n], vec![0; n], vec![0; n], vec![0; n]);
        s.check(
            "fmi3GetVariableDependencies",
            (api.get_variable_dependencies)(
                s.c,
                output,
                de.as_mut_ptr(),
                ind.as_mut_ptr(),
                ie.as_mut_ptr(),
                kinds.as_mut_ptr(),
                n,
            ),
        )?;
    }
    s.terminate()?;
    drop(s);
    let me = fmu.instantiate_me("fmi3-me-cycle")?;
    let mut nx = 0;
    // SAFETY: our instance and buffers of the lengths passed.
    unsafe {
        me.check(
            "fmi3GetNumberOfContinuousStates",
            (api.get_number_of_continuous_states)(me.c, &mut nx),
        )?;
        me.check(
            "fmi3EnterInitializationMode",
            (api.enter_initialization_mode)(me.c, false, 0.0, 0.0, false, 0.0),
        )?;
        me.check(
            "fmi3ExitInitializationMode",
            (api.exit_initialization_mode)(me.c),
        )?;
        let mut flags = [false; 5];
        let mut next = 0.0;
        let [a, b, c, d, e] = &mut flags;
        me.check(
            "fmi3UpdateDiscreteStates",
            (api.update_discrete_states)(me.c, a, b, c, d, e, &mut next),
        )?;
        me.check(
            "fmi3EnterContinuousTimeMode",
            (api.enter_continuous_time_mode)(me.c),
        )?;
        let mut dx = vec![0.0; nx];
        me.check(
            "fmi3GetContinuousStateDerivatives",
            (api.get_continuous_state_derivatives)(me.c, dx.as_mut_ptr(), nx),
        )?;
        me.check("fmi3Terminate", (api.terminate)(me.c))?;
    }
    Ok(y[0])
}

fn main() -> anyhow::Result<()> {
    let cycles: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1000);
    let (plant, controller) = (Fmu::load(&plant_fmu())?, Fmu::load(&controller_fmu())?);
    let exp = StepExperiment {
        stop_time_s: 2e-3,
        ..Default::default()
    };
    let fmus3 = [
        Fmu3::load(&fmu3("MrfBearingPlant.fmu"))?,
        Fmu3::load(&fmu3("IgwoPidController.fmu"))?,
    ];
    let mut checksum = 0.0;
    for k in 0..cycles {
        for fmu in &fmus3 {
            checksum += fmi3_cycle(fmu)?;
        }
        if k % 50 == 0 {
            // The refusal paths of the FMI 3.0 entry points, too.
            let report = mrf_tools::fuzz3::run(&[&fmus3[0], &fmus3[1]], 20, k as u64)?;
            anyhow::ensure!(report.first_problem.is_none(), "{report:?}");
        }
        // A fresh pair of instances every cycle, freed when the loop drops.
        let mut closed_loop = ClosedLoop::new(&plant, &controller, false)?;
        let rec = closed_loop.run(&exp, &[], &gains(800.0 - k as f64 * 0.1, 0.001, 144.66))?;
        checksum += last_rotor_y(&rec);
        drop(closed_loop);
        for fmu in [&plant, &controller] {
            life_cycle(fmu, &[])?;
            freed_twice(fmu)?;
            checksum += model_exchange_cycle(fmu, &[])?;
        }
        if k % 10 == 0 {
            // The continuous loop of both ME FMUs.
            let (rec, _) = continuous_master::run(
                &plant,
                &controller,
                &exp,
                &[],
                &gains(800.0, 0.001, 144.66),
                continuous_master::Tolerances::default(),
            )?;
            checksum += last_rotor_y(&rec);
        }
    }
    checksum += model_exchange_cycle(
        &plant,
        &[
            ("model", "linearized"),
            ("grid.n_theta", "24"),
            ("grid.n_z", "5"),
        ],
    )?;
    // The physics models on a coarse grid, a few cycles (each solves an
    // equilibrium and its film coefficients).
    for model in ["linearized", "nonlinear"] {
        for _ in 0..3 {
            life_cycle(
                &plant,
                &[("model", model), ("grid.n_theta", "24"), ("grid.n_z", "5")],
            )?;
        }
    }
    println!("{cycles} cycles, checksum {checksum:e}");
    Ok(())
}
