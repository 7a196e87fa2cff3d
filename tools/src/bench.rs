//! Speed figures through the C API of the bundled FMUs (printed, never
//! asserted in tests).

use crate::importer::Fmu;
use crate::master::{initialize, ClosedLoop, ParameterList};
use anyhow::Result;
use mrf_models::closed_loop::{itae, StepExperiment};
use mrf_models::{IdentifiedPlant, PidConfig};
use std::time::{Duration, Instant};

mod numpy;
pub use numpy::{numpy_tuning, NumpyComparison};

/// The shortest of several timings: on a shared machine the least
/// disturbed run is the closest to the code's own cost.
fn best(v: Vec<Duration>) -> Duration {
    v.into_iter().min().unwrap_or_default()
}

/// ns per fmi2DoStep of one FMU, over `steps` steps of 1e-4 s, best of `repeats`.
pub fn ns_per_do_step(fmu: &Fmu, steps: usize, repeats: usize) -> Result<f64> {
    ns_per_do_step_with(fmu, &[], steps, repeats)
}

/// [`ns_per_do_step`] with parameters set at initialization.
pub fn ns_per_do_step_with(
    fmu: &Fmu,
    parameters: &[(String, String)],
    steps: usize,
    repeats: usize,
) -> Result<f64> {
    let mut slave = fmu.instantiate("bench", false)?;
    let h = 1e-4;
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        slave.reset()?;
        initialize(&mut slave, steps as f64 * h * 2.0, parameters)?;
        let start = Instant::now();
        for k in 0..steps {
            slave.do_step(k as f64 * h, h)?;
        }
        times.push(start.elapsed());
    }
    Ok(best(times).as_nanos() as f64 / steps as f64)
}

/// ns per fmi2DoStep per thread when `threads` instances, made and
/// initialized one after the other on this thread (as a master that
/// instantiates everything before it hands instances to its workers), step
/// at once, each on a thread of its own; best of `repeats`. Against
/// [`ns_per_do_step`] it shows what the instances cost each other.
pub fn ns_per_do_step_on_threads(
    fmu: &Fmu,
    threads: usize,
    steps: usize,
    repeats: usize,
) -> Result<f64> {
    let h = 1e-4;
    let mut slaves = (0..threads)
        .map(|i| fmu.instantiate(&format!("bench{i}"), false))
        .collect::<Result<Vec<_>>>()?;
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        for slave in &mut slaves {
            slave.reset()?;
            initialize(slave, steps as f64 * h * 2.0, &[])?;
        }
        let start = Instant::now();
        std::thread::scope(|s| -> Result<()> {
            let running: Vec<_> = slaves
                .iter_mut()
                .map(|slave| {
                    s.spawn(move || -> Result<()> {
                        for k in 0..steps {
                            slave.do_step(k as f64 * h, h)?;
                        }
                        Ok(())
                    })
                })
                .collect();
            for r in running {
                r.join()
                    .map_err(|_| anyhow::anyhow!("a bench thread panicked"))??;
            }
            Ok(())
        })?;
        times.push(start.elapsed());
    }
    Ok(best(times).as_nanos() as f64 / steps as f64)
}

/// us per derivative evaluation under Model Exchange, as a solver makes it:
/// fmi2SetTime, fmi2SetContinuousStates (a new state each time), then
/// fmi2GetDerivatives; best of `repeats` runs of `n`.
pub fn us_per_derivative_evaluation(
    fmu: &Fmu,
    parameters: &[(String, String)],
    n: usize,
    repeats: usize,
) -> Result<f64> {
    let mut s = fmu.instantiate_model_exchange("bench", crate::importer::LogLevel::Off)?;
    crate::master::enter_initialization(&mut s, 1.0, parameters)?;
    s.exit_initialization_mode()?;
    s.settle_events()?;
    s.enter_continuous_time_mode()?;
    let nx = s.state_count();
    let mut dx = vec![0.0; nx];
    // Small moves of every state, as between a solver's stages; made before
    // the clock starts, so that the figure is the FMU's.
    let moves: Vec<Vec<f64>> = (0..64)
        .map(|k| {
            (0..nx)
                .map(|i| 1e-3 * ((k + i) as f64 * 0.1).sin())
                .collect()
        })
        .collect();
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let start = Instant::now();
        for k in 0..n {
            s.set_time(k as f64 * 1e-6)?;
            s.set_continuous_states(&moves[k % moves.len()])?;
            s.get_derivatives(&mut dx)?;
        }
        times.push(start.elapsed());
    }
    std::hint::black_box(&dx);
    Ok(best(times).as_secs_f64() * 1e6 / n as f64)
}

/// A continuous loop of both ME FMUs as `simulate --interface
/// model-exchange` runs it: seconds (best of `repeats`), and the solver's work.
pub fn continuous_loop(
    (plant, controller): (&Fmu, &Fmu),
    experiment: &StepExperiment,
    (plant_parameters, controller_parameters): (&ParameterList, &ParameterList),
    tolerances: crate::continuous_master::Tolerances,
    repeats: usize,
) -> Result<(f64, crate::continuous_master::SolverStats)> {
    let mut times = Vec::new();
    let mut stats = Default::default();
    for _ in 0..repeats {
        let start = Instant::now();
        let (_, s) = crate::continuous_master::run(
            plant,
            controller,
            experiment,
            plant_parameters,
            controller_parameters,
            tolerances,
        )?;
        times.push(start.elapsed());
        stats = s;
    }
    Ok((best(times).as_secs_f64(), stats))
}

/// ns per fmi2GetReal and per fmi2SetReal of one value (`output` read,
/// `input` written with a new value each time, as a master does between
/// steps), after initialization; best of `repeats` runs of `n` each.
pub fn ns_per_get_and_set(
    fmu: &Fmu,
    output: &str,
    input: &str,
    n: usize,
    repeats: usize,
) -> Result<(f64, f64)> {
    let (y, u) = (fmu.vr(output)?, fmu.vr(input)?);
    let mut slave = fmu.instantiate("bench", false)?;
    initialize(&mut slave, 1.0, &[])?;
    let set = ns_per_call(n, repeats, |k| {
        slave.set_real(&[u], &[1e-3 * (k % 7) as f64])
    })?;
    // The outputs after the last set are brought up to date once; the rest
    // of the reads are the layer's own cost.
    let mut v = [0.0];
    let get = ns_per_call(n, repeats, |_| slave.get_real(&[y], &mut v))?;
    Ok((get, set))
}

/// ns per `call(k)`, k = 0 .. n, best of `repeats` runs.
fn ns_per_call(n: usize, repeats: usize, mut call: impl FnMut(usize) -> Result<()>) -> Result<f64> {
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let start = Instant::now();
        for k in 0..n {
            std::hint::black_box(call(k)?);
        }
        times.push(start.elapsed());
    }
    Ok(best(times).as_nanos() as f64 / n as f64)
}

/// ns per fmi2GetReal of every output at once (as a recording master reads
/// them), best of `repeats` runs of `n`.
pub fn ns_per_get_of_every_output(fmu: &Fmu, n: usize, repeats: usize) -> Result<(usize, f64)> {
    let vrs: Vec<u32> = fmu
        .description
        .outputs()
        .map(|v| v.value_reference)
        .collect();
    let mut slave = fmu.instantiate("bench", false)?;
    initialize(&mut slave, 1.0, &[])?;
    let mut v = vec![0.0; vrs.len()];
    let ns = ns_per_call(n, repeats, |_| slave.get_real(&vrs, &mut v))?;
    Ok((vrs.len(), ns))
}

/// us per fmi2Instantiate + fmi2FreeInstance, best of `repeats` runs of `n`.
pub fn us_per_instantiate(fmu: &Fmu, n: usize, repeats: usize) -> Result<f64> {
    let ns = ns_per_call(n, repeats, |_| fmu.instantiate("bench", false).map(drop))?;
    Ok(ns * 1e-3)
}

/// What the tuner's 5 s C-API loop (the coupled outputs read, Jacobi)
/// calls, each call timed alone in a loop of its own: ns per call, and the
/// reset and initialization of both FMUs that start each run [us].
#[derive(Debug, Clone, Copy)]
pub struct LoopCallCosts {
    pub plant_get_ns: f64,
    pub controller_get_ns: f64,
    /// fmi2SetReal of the setpoint and the measurement at once.
    pub controller_set_ns: f64,
    pub plant_set_ns: f64,
    pub plant_step_ns: f64,
    pub controller_step_ns: f64,
    pub setup_us: f64,
}

impl LoopCallCosts {
    /// The loop of `steps` steps as the sum of its calls [s]: at each of the
    /// steps + 1 communication points both reads and both sets, and between
    /// them both steps.
    pub fn loop_s(&self, steps: usize) -> f64 {
        let points = (steps + 1) as f64;
        let exchange =
            self.plant_get_ns + self.controller_get_ns + self.controller_set_ns + self.plant_set_ns;
        let step = self.plant_step_ns + self.controller_step_ns;
        (points * exchange + steps as f64 * step) * 1e-9 + self.setup_us * 1e-6
    }
}

/// Times [`LoopCallCosts`] with the step costs given (from [`run`]).
pub fn loop_call_costs(
    plant: &Fmu,
    controller: &Fmu,
    (plant_step_ns, controller_step_ns): (f64, f64),
    n: usize,
    repeats: usize,
) -> Result<LoopCallCosts> {
    let (rotor_y, current_in) = (plant.vr("rotor_y")?, plant.vr("coil_current")?);
    let (current_out, setpoint, measurement) = (
        controller.vr("coil_current")?,
        controller.vr("setpoint")?,
        controller.vr("measurement")?,
    );
    let mut p = plant.instantiate("bench", false)?;
    let mut c = controller.instantiate("bench", false)?;
    initialize(&mut p, 1.0, &[])?;
    initialize(&mut c, 1.0, &[])?;
    let mut v = [0.0];
    let plant_get_ns = ns_per_call(n, repeats, |_| p.get_real(&[rotor_y], &mut v))?;
    let controller_get_ns = ns_per_call(n, repeats, |_| c.get_real(&[current_out], &mut v))?;
    let controller_set_ns = ns_per_call(n, repeats, |k| {
        c.set_real(&[setpoint, measurement], &[10.0, 1e-3 * (k % 7) as f64])
    })?;
    let plant_set_ns = ns_per_call(n, repeats, |k| {
        p.set_real(&[current_in], &[1e-3 * (k % 7) as f64])
    })?;
    let setup_ns = ns_per_call(n / 100, repeats, |_| {
        p.reset()?;
        c.reset()?;
        initialize(&mut p, 5.0, &[])?;
        initialize(&mut c, 5.0, &[])
    })?;
    Ok(LoopCallCosts {
        plant_get_ns,
        controller_get_ns,
        controller_set_ns,
        plant_set_ns,
        plant_step_ns,
        controller_step_ns,
        setup_us: setup_ns * 1e-3,
    })
}

/// The nonlinear plant's 0.5 s step response through the C API as
/// `simulate --plant-param model=nonlinear --kp 0.9895 --ki 10 --kd 0.0125
/// --stop-time 0.5` runs it (docs/tuning.md's physics-tuned gains, Jacobi,
/// every output recorded): seconds of wall time per simulated second,
/// best of `repeats`.
pub fn nonlinear_real_time_factor(plant: &Fmu, controller: &Fmu, repeats: usize) -> Result<f64> {
    use crate::master::parameter_list;
    let experiment = StepExperiment {
        stop_time_s: 0.5,
        ..StepExperiment::default()
    };
    let plant_parameters = parameter_list(&[("model", "nonlinear")]);
    let gains = parameter_list(&[("Kp", "0.9895"), ("Ki", "10"), ("Kd", "0.0125")]);
    let mut closed_loop = ClosedLoop::new(plant, controller, false)?;
    let mut times = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let start = Instant::now();
        std::hint::black_box(closed_loop.run(&experiment, &plant_parameters, &gains)?);
        times.push(start.elapsed());
    }
    Ok(best(times).as_secs_f64() / experiment.stop_time_s)
}

pub struct BenchReport {
    pub plant_ns_per_step: f64,
    pub controller_ns_per_step: f64,
    pub closed_loop_fmu_s: f64,
    /// The same loop reading only the coupled outputs (the tuner's ITAE).
    pub closed_loop_coupled_fmu_s: f64,
    /// The in-process loop as the tuner runs it (the ITAE, nothing stored).
    pub closed_loop_in_process_s: f64,
    pub steps: usize,
}

pub fn run(plant: &Fmu, controller: &Fmu, repeats: usize) -> Result<BenchReport> {
    let plant_ns_per_step = ns_per_do_step(plant, 100_000, repeats)?;
    let controller_ns_per_step = ns_per_do_step(controller, 100_000, repeats)?;
    let experiment = StepExperiment::default();
    let mut closed_loop = ClosedLoop::new(plant, controller, false)?;
    let mut fmu_times = Vec::new();
    let mut coupled_times = Vec::new();
    let mut in_process_times = Vec::new();
    for _ in 0..repeats {
        let start = Instant::now();
        closed_loop.run(&experiment, &[], &[])?;
        fmu_times.push(start.elapsed());
        let start = Instant::now();
        std::hint::black_box(closed_loop.itae(&experiment, &[], &[])?);
        coupled_times.push(start.elapsed());
        let mut plant = IdentifiedPlant::paper();
        let start = Instant::now();
        std::hint::black_box(itae(&mut plant, &PidConfig::paper_igwo(), &experiment));
        in_process_times.push(start.elapsed());
    }
    Ok(BenchReport {
        plant_ns_per_step,
        controller_ns_per_step,
        closed_loop_fmu_s: best(fmu_times).as_secs_f64(),
        closed_loop_coupled_fmu_s: best(coupled_times).as_secs_f64(),
        closed_loop_in_process_s: best(in_process_times).as_secs_f64(),
        steps: experiment.step_count(),
    })
}

/// Time per ITAE evaluation and of a full 30 x 100 IGWO tuning run, in-process
/// and through the FMUs, on 1 and 2 threads. Returns printable lines.
pub fn tuning(plant: &Fmu, controller: &Fmu) -> Result<Vec<String>> {
    use crate::tune::{Backend, GainBounds, ItaeObjective, Scenario};
    use mrf_optim::{Budget, Igwo, Optimizer};
    let mut lines = Vec::new();
    for fmu_backend in [false, true] {
        let make = || {
            let backend = if fmu_backend {
                Backend::fmu(plant, controller)
            } else {
                Backend::InProcess
            };
            ItaeObjective::new(Scenario::default(), backend, GainBounds::default())
        };
        let name = if fmu_backend {
            "through the FMUs"
        } else {
            "in-process"
        };
        let objective = make();
        let x = [800.0, 0.001, 144.66];
        // One closed-loop run each (the objective itself remembers repeats).
        let run = || objective.itae(&x, &crate::tune::PlantVariant::NOMINAL);
        run();
        let n = 20;
        let start = Instant::now();
        for _ in 0..n {
            std::hint::black_box(run());
        }
        let single_s = start.elapsed().as_secs_f64() / n as f64;
        lines.push(format!(
            "ITAE evaluation (5 s at 1e-4 s), {name}: {:8.2} ms",
            single_s * 1e3
        ));
        // Long enough (about 0.5 s) that starting the threads does not count.
        let n = ((0.5 / single_s) as usize).max(n);
        // The same evaluations on two threads at once, each its own
        // instances: what the hardware and the FMUs give to a parallel tuner
        // without its synchronisation.
        let start = Instant::now();
        std::thread::scope(|s| {
            for _ in 0..2 {
                s.spawn(|| {
                    let objective = make();
                    for _ in 0..n {
                        std::hint::black_box(
                            objective.itae(&x, &crate::tune::PlantVariant::NOMINAL),
                        );
                    }
                });
            }
        });
        lines.push(format!(
            "ITAE evaluations, {name}, 2 threads each with its own objective: {:8.2} ms per evaluation per thread",
            start.elapsed().as_secs_f64() * 1e3 / n as f64
        ));
        let mut one_thread_s = f64::NAN;
        for threads in [1, 2] {
            let objective = make();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()?;
            let start = Instant::now();
            let r = pool.install(|| Igwo::default().minimize(&objective, Budget::PID, 1));
            let s = start.elapsed().as_secs_f64();
            if threads == 1 {
                one_thread_s = s;
            }
            lines.push(format!(
                "IGWO tuning 30 x 100, {name}, {threads} thread(s): {s:8.2} s (ITAE {:.6}){}",
                r.best_f,
                if threads > 1 {
                    format!(", speed-up {:.2}", one_thread_s / s)
                } else {
                    String::new()
                }
            ));
        }
    }
    // A tune-study sweep as `reproduce` runs it (whole runs of several seeds
    // in parallel, each population in parallel too), in-process.
    let optimizers: Vec<Box<dyn Optimizer>> = vec![Box::new(Igwo::default())];
    let budget = Budget {
        population: 30,
        iterations: 20,
    };
    let mut one_thread_s = f64::NAN;
    for threads in [1, 2] {
        // A fresh objective: it remembers what it has evaluated.
        let objective = ItaeObjective::new(
            Scenario::default(),
            Backend::InProcess,
            GainBounds::default(),
        );
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let start = Instant::now();
        let r = pool.install(|| crate::studies::tuning_study(&objective, &optimizers, budget, 4));
        let s = start.elapsed().as_secs_f64();
        if threads == 1 {
            one_thread_s = s;
        }
        lines.push(format!(
            "tune-study sweep, IGWO 4 seeds x 30 x 20, in-process, {threads} thread(s): {s:8.2} s (best ITAE {:.6}){}",
            r[0].best.best_f,
            if threads > 1 {
                format!(", speed-up {:.2}", one_thread_s / s)
            } else {
                String::new()
            }
        ));
    }
    Ok(lines)
}

/// Timings of the bearing physics on one film grid.
#[derive(Debug, Clone)]
pub struct BearingBench {
    pub n_theta: usize,
    pub n_z: usize,
    /// One cold static Reynolds solve at the paper's equilibrium (eps near 0.6) [ms].
    pub static_solve_ms: f64,
    pub static_sweeps: usize,
    /// Equilibrium plus the 8 coefficients, Table 1 bearing, 200 rpm, 973 N [ms].
    pub equilibrium_and_coefficients_ms: f64,
    /// Wall time per simulated second of the nonlinear rotor with unbalance,
    /// internal step 1e-4 s [s].
    pub orbit_s_per_simulated_s: f64,
    /// One step of 1e-4 s of the nonlinear rotor at rest in its equilibrium
    /// (what the plant FMU's nonlinear model does per fmi2DoStep) [us].
    pub step_at_rest_us: f64,
}

/// The exponent b of a least-squares fit cost = a n^b over (n, cost) pairs.
pub fn growth_exponent(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|&(n, c)| (n.ln(), c.ln())).collect();
    let k = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / k, b + y / k));
    let (sxy, sxx) = logs.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    sxy / sxx
}

/// Times the bearing solver on each grid (median of `repeats` for the
/// solves; one 0.1 s orbit per grid).
pub fn bearing(grids: &[(usize, usize)], repeats: usize) -> Result<Vec<BearingBench>> {
    use mrf_bearing::coefficients::{equilibrium, film_force, force_derivatives};
    use mrf_bearing::rotor::{NonlinearRotor, RotorSystem};
    let err = |e: String| anyhow::anyhow!(e);
    grids
        .iter()
        .map(|&(n_theta, n_z)| {
            let mut sys = RotorSystem::paper();
            sys.options.n_theta = n_theta;
            sys.options.n_z = n_z;
            sys.options.tolerance = 1e-7;
            let op = sys.operating_point(0.0);
            let eq = equilibrium(&sys.bearing, &op, &sys.options).map_err(err)?;
            let mut solves = Vec::new();
            let mut sweeps = 0;
            let mut full = Vec::new();
            for _ in 0..repeats {
                let t = Instant::now();
                let (film, _) =
                    film_force(&sys.bearing, &op, &eq.state, &sys.options).map_err(err)?;
                solves.push(t.elapsed());
                sweeps = film.sweeps;
                let t = Instant::now();
                let e = equilibrium(&sys.bearing, &op, &sys.options).map_err(err)?;
                force_derivatives(&sys.bearing, &op, &e.state, &sys.options).map_err(err)?;
                full.push(t.elapsed());
            }
            let mut at_rest = NonlinearRotor::at_equilibrium(&sys).map_err(err)?;
            at_rest.advance(1e-4, 1e-4).map_err(err)?;
            let mut rest_times = Vec::new();
            for _ in 0..repeats {
                let t = Instant::now();
                for _ in 0..20 {
                    at_rest.advance(1e-4, 1e-4).map_err(err)?;
                }
                rest_times.push(t.elapsed() / 20);
            }
            sys.unbalance_kg_m = mrf_bearing::rotor::ISO_G2_5_UNBALANCE_KG_M;
            let mut rotor = NonlinearRotor::at_equilibrium(&sys).map_err(err)?;
            let t = Instant::now();
            let simulated = 0.1;
            rotor.advance(simulated, 1e-4).map_err(err)?;
            let orbit = t.elapsed().as_secs_f64() / simulated;
            Ok(BearingBench {
                n_theta,
                n_z,
                static_solve_ms: best(solves).as_secs_f64() * 1e3,
                static_sweeps: sweeps,
                equilibrium_and_coefficients_ms: best(full).as_secs_f64() * 1e3,
                orbit_s_per_simulated_s: orbit,
                step_at_rest_us: best(rest_times).as_secs_f64() * 1e6,
            })
        })
        .collect()
}

/// One film re-solved at each of a sequence of journal states a little
/// apart (a variable-step solver's successive evaluations), each way it
/// could be: us per solve and the sweeps (or active-set steps) per solve.
#[derive(Debug, Clone, Copy)]
pub struct MovedFilmBench {
    /// Projected SOR to 1e-14, started from the last film (today's Model Exchange).
    pub sor_from_last: (f64, f64),
    /// The same from the last two films extrapolated linearly (clamped at 0).
    pub sor_extrapolated: (f64, f64),
    /// Projected SOR to 1e-10 from the last film (a looser tolerance).
    pub sor_loose: (f64, f64),
    /// The active-set solve from the last film's full-film set.
    pub active_set: (f64, f64),
}

/// Times [`MovedFilmBench`] on one grid: the paper's bearing at its
/// equilibrium, 64 states moved by up to 1e-3 (of the clearance, and of
/// C omega for the velocities) around it, best of `repeats`.
pub fn moved_film(n_theta: usize, n_z: usize, repeats: usize) -> Result<MovedFilmBench> {
    use mrf_bearing::coefficients::{equilibrium, film_force_on};
    use mrf_bearing::reynolds::{FilmGrid, FilmMethod, JournalState, SolverOptions};
    use mrf_bearing::rotor::RotorSystem;
    let err = |e: String| anyhow::anyhow!(e);
    let mut sys = RotorSystem::paper();
    (sys.options.n_theta, sys.options.n_z) = (n_theta, n_z);
    let op = sys.operating_point(0.0);
    let eq = equilibrium(&sys.bearing, &op, &sys.options).map_err(err)?;
    let grid = FilmGrid::new(n_theta);
    let states: Vec<JournalState> = (0..64)
        .map(|k| {
            let d = |phase: usize| 1e-3 * ((k + phase) as f64 * 0.1).sin();
            JournalState {
                x: eq.state.x + d(0),
                y: eq.state.y + d(1),
                vx: d(4),
                vy: d(5),
            }
        })
        .collect();
    let run = |tolerance: f64, method: FilmMethod, extrapolate: bool| -> Result<(f64, f64)> {
        let options = SolverOptions {
            tolerance,
            method,
            ..sys.options
        };
        let solve = |state: &JournalState, start: &[f64]| {
            film_force_on(&grid, &sys.bearing, &op, state, &options, Some(start)).map_err(err)
        };
        let mut last = solve(&states[0], &[])?.0.pressure;
        let mut before = last.clone();
        let (mut times, mut sweeps) = (Vec::new(), 0);
        for _ in 0..repeats {
            sweeps = 0;
            let t = Instant::now();
            for state in &states {
                let start: Vec<f64> = if extrapolate {
                    last.iter()
                        .zip(&before)
                        .map(|(a, b)| (2.0 * a - b).max(0.0))
                        .collect()
                } else {
                    last.clone()
                };
                let film = solve(state, &start)?.0;
                sweeps += film.sweeps;
                before = std::mem::replace(&mut last, film.pressure);
            }
            times.push(t.elapsed());
        }
        let n = states.len() as f64;
        Ok((best(times).as_secs_f64() * 1e6 / n, sweeps as f64 / n))
    };
    Ok(MovedFilmBench {
        sor_from_last: run(1e-14, FilmMethod::ProjectedSor, false)?,
        sor_extrapolated: run(1e-14, FilmMethod::ProjectedSor, true)?,
        sor_loose: run(1e-10, FilmMethod::ProjectedSor, false)?,
        active_set: run(1e-14, FilmMethod::ActiveSet, false)?,
    })
}

#[cfg(test)]
mod tests {
    use super::growth_exponent;

    #[test]
    fn growth_exponent_of_a_power_law() {
        let points: Vec<(f64, f64)> = [100.0, 400.0, 2500.0, 5600.0]
            .iter()
            .map(|&n: &f64| (n, 3e-6 * n.powf(1.5)))
            .collect();
        assert!((growth_exponent(&points) - 1.5).abs() < 1e-12);
    }
}
