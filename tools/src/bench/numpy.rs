//! `bench --tuning`'s baseline: the same GWO tuning in numpy.

use super::*;

/// The same GWO tuning in numpy (`bench/gwo.py`, vectorized over the
/// wolves) and in-process on one thread: seconds and best ITAE of each, and
/// the ITAE of one gain set by both loops (the same objective).
#[derive(Debug, Clone, Copy)]
pub struct NumpyComparison {
    pub numpy_s: f64,
    pub numpy_best_itae: f64,
    pub rust_s: f64,
    pub rust_best_itae: f64,
    /// The in-process tuning with the population evaluated on two threads.
    pub rust_two_threads_s: f64,
    pub check_gains: [f64; 3],
    pub numpy_check_itae: f64,
    pub rust_check_itae: f64,
}

/// The Python that runs `bench/gwo.py`: the workspace's `.venv` if it has
/// one, else `python3`.
fn python() -> std::path::PathBuf {
    let venv = crate::bundle::workspace_root().join(".venv/bin/python");
    if venv.exists() {
        venv
    } else {
        "python3".into()
    }
}

/// Runs [`NumpyComparison`] for `budget`; Err says why numpy could not run
/// (no Python, no numpy).
pub fn numpy_tuning(budget: mrf_optim::Budget, seed: u64) -> Result<NumpyComparison> {
    use crate::tune::{Backend, GainBounds, ItaeObjective, PlantVariant, Scenario};
    use mrf_optim::{Gwo, Optimizer};
    let scenario = Scenario::default();
    let experiment = scenario.experiment;
    let plant = IdentifiedPlant::paper();
    let d = plant
        .system()
        .discretize(experiment.step_s)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        m.row_iter().map(|r| r.iter().copied().collect()).collect()
    };
    // rotor_y's row of C, read through the plant: its output at each unit state.
    let states = plant.state().len();
    let rotor_y_row: Vec<f64> = (0..states)
        .map(|j| {
            let mut unit = IdentifiedPlant::paper();
            let mut e = vec![0.0; states];
            e[j] = 1.0;
            unit.set_state(&e).map(|()| unit.rotor_y_um())
        })
        .collect::<Result<_, _>>()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let bounds = GainBounds::default();
    let check_gains = [800.0, 0.001, 144.66];
    let problem = serde_json::json!({
        "ad": rows(&d.ad),
        "bd": d.bd.iter().copied().collect::<Vec<f64>>(),
        "c": rotor_y_row,
        "h": experiment.step_s,
        "steps": experiment.step_count(),
        "setpoint": experiment.setpoint_um,
        "lower": [bounds.kp.0, bounds.ki.0, bounds.kd.0],
        "upper": [bounds.kp.1, bounds.ki.1, bounds.kd.1],
        "population": budget.population,
        "iterations": budget.iterations,
        "seed": seed,
        "check": check_gains,
    });
    let mut child = std::process::Command::new(python())
        .arg("-c")
        .arg(include_str!("gwo.py"))
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| anyhow::anyhow!("{}: {e}", python().display()))?;
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().expect("piped");
        stdin.write_all(problem.to_string().as_bytes())?;
    }
    let out = child.wait_with_output()?;
    if !out.status.success() {
        anyhow::bail!(
            "{} could not run the numpy tuning (is numpy installed?): {}",
            python().display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let answer: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let number = |key: &str| {
        answer[key]
            .as_f64()
            .ok_or_else(|| anyhow::anyhow!("bench/gwo.py gave no {key}"))
    };
    let objective = ItaeObjective::new(scenario, Backend::InProcess, bounds);
    let rust_check_itae = objective.itae(&check_gains, &PlantVariant::NOMINAL);
    let mut tuned = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        // A fresh objective: it remembers what it has evaluated.
        let objective = ItaeObjective::new(Scenario::default(), Backend::InProcess, bounds);
        let start = Instant::now();
        let r = pool.install(|| Gwo.minimize(&objective, budget, seed));
        tuned.push((start.elapsed().as_secs_f64(), r.best_f));
    }
    Ok(NumpyComparison {
        numpy_s: number("seconds")?,
        numpy_best_itae: number("best_itae")?,
        rust_s: tuned[0].0,
        rust_best_itae: tuned[0].1,
        rust_two_threads_s: tuned[1].0,
        check_gains,
        numpy_check_itae: number("check_itae")?,
        rust_check_itae,
    })
}
