//! `mrf-tools bench`.

use super::prelude::*;

/// Time fmi2DoStep of each FMU and the 5 s closed loop through the C API.
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub fmus: FmuArgs,
    /// Repetitions (the best is reported: on a shared machine the least
    /// disturbed run is the closest to the code's own cost)
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Also time ITAE evaluations and a full 30 x 100 IGWO tuning, in-process
    /// and through the FMUs, on 1 and 2 threads, and a 30 x 10 GWO tuning
    /// against the same in numpy (tools/src/bench/gwo.py, with the
    /// workspace's .venv/bin/python if there is one, else python3) (a few
    /// minutes)
    #[arg(long)]
    pub tuning: bool,
    /// Also time the bearing physics per film grid: a static Reynolds
    /// solve, an equilibrium with its coefficients, a second of nonlinear orbit
    #[arg(long)]
    pub bearing: bool,
    /// Also time Model Exchange: one derivative evaluation of each plant
    /// model and of the controller, and the 5 s continuous loop
    #[arg(long)]
    pub model_exchange: bool,
}

pub fn run(
    Args {
        fmus,
        repeats,
        tuning,
        bearing,
        model_exchange,
    }: Args,
) -> Result<()> {
    if model_exchange {
        let (plant, controller) = fmus.load()?;
        // The baseline of every figure here: one film of the same run.
        let m = bench::moved_film(60, 11, repeats.max(1))?;
        let film_us = m.sor_from_last.0;
        let in_films = |us: f64| format!("{:9.4} SOR films", us / film_us);
        println!(
            "baseline: one film at a moved state (60 x 11), projected SOR to 1e-14 from the last film: {film_us:.2} us ({:.1} sweeps)",
            m.sor_from_last.1
        );
        let grid = [("grid.n_theta", "60"), ("grid.n_z", "11")];
        for (model, n) in [
            ("transfer_function", 100_000),
            ("linearized", 100_000),
            ("nonlinear", 2_000),
        ] {
            let mut p = vec![("model".to_string(), model.to_string())];
            p.extend(grid.iter().map(|(k, v)| (k.to_string(), v.to_string())));
            let us = bench::us_per_derivative_evaluation(&plant, &p, n, repeats.max(1))?;
            println!(
                "Model Exchange, plant model = {model} (60 x 11 grid), fmi2SetTime + fmi2SetContinuousStates + fmi2GetDerivatives: {} ({us:.3} us)",
                in_films(us)
            );
        }
        let us = bench::us_per_derivative_evaluation(&controller, &[], 100_000, repeats.max(1))?;
        println!(
            "Model Exchange, controller, fmi2SetTime + fmi2SetContinuousStates + fmi2GetDerivatives: {} ({us:.3} us)",
            in_films(us)
        );
        use mrf_tools::continuous_master::{OdeSolver, Tolerances};
        let named = mrf_tools::master::parameter_list;
        let step_at = |step_time_s: f64, stop_time_s: f64, step_s: f64| StepExperiment {
            step_time_s,
            stop_time_s,
            step_s,
            ..StepExperiment::default()
        };
        let stiff = Tolerances {
            relative: 1e-7,
            absolute: 1e-9,
            solver: OdeSolver::Ros2,
        };
        // (what, experiment, plant and controller parameters, tolerances)
        let loops = [
            (
                "5 s, transfer_function plant (Dormand-Prince, rtol 1e-9)",
                step_at(0.0, 5.0, 1e-3),
                vec![],
                vec![],
                Tolerances::default(),
            ),
            (
                "0.2 s, linearized plant, step at 0.05 s (ROS2, rtol 1e-7)",
                step_at(0.05, 0.2, 1e-3),
                named(&[("model", "linearized")]),
                vec![],
                stiff,
            ),
            (
                "50 ms, nonlinear plant 60 x 11, step at 20 ms, Kp 0.05 A/um, Ki 0.001 (ROS2, rtol 1e-7)",
                step_at(0.02, 0.05, 1e-4),
                named(&[("model", "nonlinear")]),
                named(&[("Kp", "0.05"), ("Ki", "0.001"), ("Kd", "0")]),
                stiff,
            ),
        ];
        for (what, experiment, p, c, tolerances) in loops {
            let (s, stats) = bench::continuous_loop(
                (&plant, &controller),
                &experiment,
                (&p, &c),
                tolerances,
                repeats.max(1),
            )?;
            println!(
                "continuous loop of the two ME FMUs, {what}: {} ({:.2} ms; {} accepted steps, {} rejected, {} evaluations of both FMUs)",
                in_films(s * 1e6),
                s * 1e3,
                stats.accepted_steps,
                stats.rejected_steps,
                stats.derivative_evaluations
            );
        }
        for (what, (us, sweeps)) in [
            ("projected SOR to 1e-14 from the last film", m.sor_from_last),
            (
                "projected SOR to 1e-14 from the last two extrapolated",
                m.sor_extrapolated,
            ),
            ("projected SOR to 1e-10 from the last film", m.sor_loose),
            (
                "active set from the last film's full-film set (the plant's, both interfaces)",
                m.active_set,
            ),
        ] {
            println!(
                "one film at a moved state (60 x 11), {what}: {} ({us:.2} us, {sweeps:.1} sweeps or steps)",
                in_films(us)
            );
        }
        return Ok(());
    }
    if bearing {
        let grids = [(36, 7), (60, 11), (120, 21), (180, 31)];
        let (plant, _) = fmus.load()?;
        // The baseline of every figure here: one film of the same run.
        let film_us = bench::moved_film(60, 11, repeats.max(1))?.sor_from_last.0;
        let in_films = |us: f64| format!("{:9.3} SOR films", us / film_us);
        println!(
            "baseline: one film at a moved state (60 x 11), projected SOR to 1e-14 from the last film: {film_us:.2} us"
        );
        for model in ["transfer_function", "linearized", "nonlinear"] {
            let p = [("model".to_string(), model.to_string())];
            let steps = if model == "nonlinear" { 2000 } else { 20000 };
            let ns = bench::ns_per_do_step_with(&plant, &p, steps, repeats.max(1))?;
            println!(
                "fmi2DoStep of the plant FMU, model = {model} (h = 1e-4 s, default grid): {} ({ns:.1} ns/step)",
                in_films(ns * 1e-3)
            );
        }
        println!("film grid | static solve (SOR films; ms, PSOR sweeps) | equilibrium + 8 coefficients (SOR films; ms) | nonlinear step at rest (SOR films; us, 1e-4 s) | nonlinear orbit (s per simulated s, step 1e-4 s)");
        let benches = bench::bearing(&grids, repeats.max(1))?;
        for b in &benches {
            println!(
                "{:>4} x {:<3} | {} ({:.3}, {}) | {} ({:.2}) | {} ({:.1}) | {:8.2}",
                b.n_theta,
                b.n_z,
                in_films(b.static_solve_ms * 1e3),
                b.static_solve_ms,
                b.static_sweeps,
                in_films(b.equilibrium_and_coefficients_ms * 1e3),
                b.equilibrium_and_coefficients_ms,
                in_films(b.step_at_rest_us),
                b.step_at_rest_us,
                b.orbit_s_per_simulated_s
            );
        }
        let fit = |cost: fn(&bench::BearingBench) -> f64| {
            let points: Vec<(f64, f64)> = benches
                .iter()
                .map(|b| ((b.n_theta * b.n_z) as f64, cost(b)))
                .collect();
            bench::growth_exponent(&points)
        };
        println!(
            "cost ~ nodes^b over these grids: static solve b = {:.2}, equilibrium + coefficients b = {:.2}, step at rest b = {:.2}, orbit b = {:.2}",
            fit(|b| b.static_solve_ms),
            fit(|b| b.equilibrium_and_coefficients_ms),
            fit(|b| b.step_at_rest_us),
            fit(|b| b.orbit_s_per_simulated_s)
        );
        println!("film grid | one film at a moved state: projected SOR to 1e-14 from the last film (SOR films of 60 x 11; us, sweeps) | active set, the plant's (SOR films of 60 x 11; us, steps)");
        let mut moved = Vec::new();
        for &(n_theta, n_z) in &grids {
            let m = bench::moved_film(n_theta, n_z, repeats.max(1))?;
            println!(
                "{n_theta:>4} x {n_z:<3} | {} ({:.1}, {:.1}) | {} ({:.1}, {:.1})",
                in_films(m.sor_from_last.0),
                m.sor_from_last.0,
                m.sor_from_last.1,
                in_films(m.active_set.0),
                m.active_set.0,
                m.active_set.1
            );
            moved.push(((n_theta * n_z) as f64, m));
        }
        let fit_moved = |cost: fn(&bench::MovedFilmBench) -> f64| {
            let points: Vec<(f64, f64)> = moved.iter().map(|(n, m)| (*n, cost(m))).collect();
            bench::growth_exponent(&points)
        };
        println!(
            "cost ~ nodes^b over these grids: moved film by projected SOR b = {:.2}, by the active set b = {:.2}",
            fit_moved(|m| m.sor_from_last.0),
            fit_moved(|m| m.active_set.0)
        );
        return Ok(());
    }
    let (plant, controller) = fmus.load()?;
    // The baseline of every figure here: the in-process loop of the same run
    // (a ratio carries from one machine to the next, a time does not).
    let r = bench::run(&plant, &controller, repeats.max(1))?;
    let loop_step_ns = r.closed_loop_in_process_s * 1e9 / r.steps as f64;
    let in_loop_steps = |ns: f64| format!("{:7.2} in-process loop steps", ns / loop_step_ns);
    println!(
        "baseline: closed loop 5 s at h = 1e-4 s, in-process: {:8.3} ms ({loop_step_ns:.1} ns per step)",
        r.closed_loop_in_process_s * 1e3
    );
    for fmu in [&plant, &controller] {
        let us = bench::us_per_instantiate(fmu, 1000, repeats.max(1))?;
        println!(
            "fmi2Instantiate + fmi2FreeInstance, {}: {} ({us:.1} us)",
            fmu.description.model_identifier,
            in_loop_steps(us * 1e3)
        );
    }
    for (fmu, output, input) in [
        (&plant, "rotor_y", "coil_current"),
        (&controller, "coil_current", "measurement"),
    ] {
        let (get, set) = bench::ns_per_get_and_set(fmu, output, input, 200_000, repeats.max(1))?;
        println!(
            "fmi2GetReal of {output} / fmi2SetReal of {input}, {}: {} / {} ({get:.1} / {set:.1} ns per call)",
            fmu.description.model_identifier,
            in_loop_steps(get),
            in_loop_steps(set)
        );
    }
    for fmu in [&plant, &controller] {
        let (count, ns) = bench::ns_per_get_of_every_output(fmu, 200_000, repeats.max(1))?;
        println!(
            "fmi2GetReal of all {count} outputs, {}: {} ({ns:.1} ns per call)",
            fmu.description.model_identifier,
            in_loop_steps(ns)
        );
    }
    println!(
        "fmi2DoStep, MrfBearingPlant (h = 1e-4 s): {} ({:.1} ns/step)",
        in_loop_steps(r.plant_ns_per_step),
        r.plant_ns_per_step
    );
    println!(
        "fmi2DoStep, IgwoPidController (h = 1e-4 s): {} ({:.1} ns/step)",
        in_loop_steps(r.controller_ns_per_step),
        r.controller_ns_per_step
    );
    let of_in_process = |s: f64| s / r.closed_loop_in_process_s;
    println!(
        "closed loop 5 s at h = 1e-4 s, C API, every output recorded: {:7.2} x the in-process loop ({:.2} ms)",
        of_in_process(r.closed_loop_fmu_s),
        r.closed_loop_fmu_s * 1e3
    );
    let calls = bench::loop_call_costs(
        &plant,
        &controller,
        (r.plant_ns_per_step, r.controller_ns_per_step),
        200_000,
        repeats.max(1),
    )?;
    let sum_s = calls.loop_s(r.steps);
    println!(
        "closed loop 5 s, C API, only the coupled outputs read (the tuner's ITAE): {:7.2} x the in-process loop ({:.2} ms); the sum of its calls, each timed alone: {:7.2} x ({:.2} ms: per step plant get {:.1}, controller get {:.1}, controller set of 2 {:.1}, plant set {:.1}, plant step {:.1}, controller step {:.1} ns; resets and initializations {:.1} us); the loop / that sum: {:.2}",
        of_in_process(r.closed_loop_coupled_fmu_s),
        r.closed_loop_coupled_fmu_s * 1e3,
        of_in_process(sum_s),
        sum_s * 1e3,
        calls.plant_get_ns,
        calls.controller_get_ns,
        calls.controller_set_ns,
        calls.plant_set_ns,
        calls.plant_step_ns,
        calls.controller_step_ns,
        calls.setup_us,
        r.closed_loop_coupled_fmu_s / sum_s
    );
    for fmu in [&plant, &controller] {
        let ns = bench::ns_per_do_step_on_threads(fmu, 2, 1_000_000, repeats.max(1))?;
        println!(
            "fmi2DoStep, {}, 2 instances made on one thread, stepped on 2 threads at once: {} per thread ({ns:.1} ns/step)",
            fmu.description.model_identifier,
            in_loop_steps(ns)
        );
    }
    let rtf = bench::nonlinear_real_time_factor(&plant, &controller, repeats.clamp(1, 3))?;
    println!(
        "nonlinear plant 60 x 11, 0.5 s step response with the physics-tuned gains (Kp 0.9895, Ki 10, Kd 0.0125; Jacobi, h = 1e-4 s, every output recorded): real-time factor {rtf:.3} (wall s per simulated s)"
    );
    if tuning {
        // The baseline of the tuning figures: the same GWO tuning in numpy.
        let budget = mrf_optim::Budget {
            population: 30,
            iterations: 10,
        };
        match bench::numpy_tuning(budget, 1) {
            Ok(n) => println!(
                "GWO tuning {} x {} in-process against numpy vectorized over the wolves: {:.2} x faster on one thread, {:.2} x on two ({:.3} s / {:.3} s, best ITAE {:.6}; numpy {:.3} s, best ITAE {:.6}; the ITAE at Kp, Ki, Kd = {:?}: {:.9} here, {:.9} by numpy)",
                budget.population,
                budget.iterations,
                n.numpy_s / n.rust_s,
                n.numpy_s / n.rust_two_threads_s,
                n.rust_s,
                n.rust_two_threads_s,
                n.rust_best_itae,
                n.numpy_s,
                n.numpy_best_itae,
                n.check_gains,
                n.rust_check_itae,
                n.numpy_check_itae
            ),
            Err(e) => println!("GWO tuning against numpy: not measured: {e:#}"),
        }
        for t in bench::tuning(&plant, &controller)? {
            println!("{t}");
        }
    }
    Ok(())
}
