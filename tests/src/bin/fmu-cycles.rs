//! Drives both bundled FMUs through N full life cycles (instantiate,
//! initialize, step, get/set and serialize the FMU state, terminate, free),
//! for memory checkers: `valgrind --leak-check=full fmu-cycles 1000`.

use integration_tests::{controller_fmu, plant_fmu};
use mrf_models::closed_loop::StepExperiment;
use mrf_tools::importer::Fmu;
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
        checksum += rec
            .column("rotor_y")
            .unwrap()
            .last()
            .copied()
            .unwrap_or(0.0);
        drop(closed_loop);
        for fmu in [&plant, &controller] {
            life_cycle(fmu, &[])?;
        }
    }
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
