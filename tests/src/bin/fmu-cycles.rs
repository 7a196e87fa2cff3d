//! Drives both bundled FMUs through N full life cycles (instantiate,
//! initialize, step, get/set and serialize the FMU state, terminate, free),
//! for memory checkers: `valgrind --leak-check=full fmu-cycles 1000`.

use integration_tests::{controller_fmu, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_tools::continuous_master;
use mrf_tools::importer::{Fmu, LogLevel};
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
    let mut checksum = 0.0;
    for k in 0..cycles {
        // A fresh pair of instances every cycle, freed when the loop drops.
        let mut closed_loop = ClosedLoop::new(&plant, &controller, false)?;
        let rec = closed_loop.run(&exp, &[], &gains(800.0 - k as f64 * 0.1, 0.001, 144.66))?;
        checksum += last_rotor_y(&rec);
        drop(closed_loop);
        for fmu in [&plant, &controller] {
            life_cycle(fmu, &[])?;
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
