//! The Model Exchange master: the plant and controller FMUs instantiated for
//! Model Exchange and their states integrated together by an adaptive
//! Dormand-Prince 5(4) solver (the `ode_solvers` crate), or for stiff
//! equations (the physics plant models) the Rosenbrock method ROS2
//! ([`crate::rosenbrock`]), the paper's continuous loop
//! u = (Kp + Ki/s)(r - y) - Kd s y:
//!
//! * plant `rotor_y` -> controller `measurement`, plant `rotor_y_rate` ->
//!   controller `measurement_rate` (neither has direct feedthrough from the
//!   coil current, so the loop is explicit), controller `coil_current` ->
//!   plant `coil_current`;
//! * the setpoint step is a time event: the integration stops there, both
//!   FMUs enter Event Mode, the setpoint is set, the event iteration runs,
//!   and the integration restarts;
//! * a sign change of an event indicator (the plant's journal contact) found
//!   at an accepted step stops the run at the event with the FMU's message.

use crate::importer::{Fmu, LogLevel, Slave};
use crate::master::{enter_initialization, Recording};
use anyhow::{bail, Context, Result};
use mrf_models::closed_loop::StepExperiment;
use ode_solvers::{DVector, Dopri5, System};
use std::cell::RefCell;

/// Solver settings of the continuous loop.
#[derive(Debug, Clone, Copy)]
pub struct Tolerances {
    pub relative: f64,
    pub absolute: f64,
    pub solver: OdeSolver,
}

impl Default for Tolerances {
    /// Tight enough that tr, Mp and ts come out to four digits (the states
    /// are scaled to order 1 by the FMUs).
    fn default() -> Self {
        Self {
            relative: 1e-9,
            absolute: 1e-11,
            solver: OdeSolver::Auto,
        }
    }
}

/// The integrator of the continuous loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum OdeSolver {
    /// Dormand-Prince; if it finds the equations stiff, the run starts
    /// again with ROS2
    #[default]
    Auto,
    /// Dormand-Prince 5(4), explicit (the transfer_function plant)
    Dopri5,
    /// Rosenbrock ROS2, linearly implicit, for stiff equations (the physics
    /// plant models: the squeeze film's damping)
    Ros2,
}

/// Dormand-Prince gave up: the equations are stiff.
#[derive(Debug)]
struct StiffnessDetected {
    time_s: f64,
}

impl std::fmt::Display for StiffnessDetected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the equations are stiff (Dormand-Prince gave up at t = {} s): use the ROS2 solver",
            self.time_s
        )
    }
}

impl std::error::Error for StiffnessDetected {}

/// What the solver did.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolverStats {
    pub derivative_evaluations: u64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    /// The integrator that ran (Dopri5 or Ros2; Auto only before a run).
    pub solver: OdeSolver,
}

struct Wiring {
    rotor_y: u32,
    rotor_y_rate: u32,
    plant_current: u32,
    setpoint: u32,
    measurement: u32,
    measurement_rate: u32,
    controller_current: u32,
}

/// The two instances between solver calls.
struct Pair<'a> {
    plant: Slave<'a>,
    controller: Slave<'a>,
    wiring: Wiring,
    n_plant: usize,
    setpoint_um: f64,
    evaluations: u64,
    indicators: Vec<f64>,
    /// The first failure inside a solver callback (which cannot return one).
    failure: Option<anyhow::Error>,
    /// An event indicator changed sign at this time.
    event_at: Option<f64>,
}

impl Pair<'_> {
    /// Outputs to inputs at the present states and time.
    fn couple(&mut self) -> Result<()> {
        let w = &self.wiring;
        let mut y = [0.0; 2];
        self.plant.get_real(&[w.rotor_y, w.rotor_y_rate], &mut y)?;
        self.controller.set_real(
            &[w.setpoint, w.measurement, w.measurement_rate],
            &[self.setpoint_um, y[0], y[1]],
        )?;
        let u = self.controller.get_real1(w.controller_current)?;
        self.plant.set_real(&[w.plant_current], &[u])
    }

    fn set_point(&mut self, t: f64, x: &[f64]) -> Result<()> {
        self.plant.set_time(t)?;
        self.controller.set_time(t)?;
        self.plant.set_continuous_states(&x[..self.n_plant])?;
        self.controller.set_continuous_states(&x[self.n_plant..])?;
        self.couple()
    }

    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        self.evaluations += 1;
        self.set_point(t, x)?;
        let n = self.n_plant;
        self.plant.get_derivatives(&mut dx[..n])?;
        self.controller.get_derivatives(&mut dx[n..])
    }

    fn states(&mut self) -> Result<Vec<f64>> {
        let mut x = vec![0.0; self.n_plant + self.controller.state_count()];
        let n = self.n_plant;
        self.plant.get_continuous_states(&mut x[..n])?;
        self.controller.get_continuous_states(&mut x[n..])?;
        Ok(x)
    }

    /// After an accepted step at (t, x): the FMUs' step hook and the event
    /// indicators; true (and the time kept) if one changed sign.
    fn after_step(&mut self, t: f64, x: &[f64]) -> Result<bool> {
        self.set_point(t, x)?;
        self.plant.completed_integrator_step()?;
        self.controller.completed_integrator_step()?;
        let mut z = vec![0.0; self.indicators.len()];
        self.plant.get_event_indicators(&mut z)?;
        let crossed = z
            .iter()
            .zip(&self.indicators)
            .any(|(now, before)| (now > &0.0) != (before > &0.0));
        self.indicators = z;
        if crossed {
            self.event_at = Some(t);
        }
        Ok(crossed)
    }

    /// Event Mode for both, the setpoint, the event iteration, back to
    /// Continuous-Time Mode.
    fn event(&mut self, setpoint_um: f64) -> Result<()> {
        for s in [&mut self.plant, &mut self.controller] {
            s.enter_event_mode()?;
        }
        self.setpoint_um = setpoint_um;
        self.couple()?;
        self.settle_and_continue()
    }

    /// The event iteration of both (after initialization, as after any
    /// event), then Continuous-Time Mode.
    fn settle_and_continue(&mut self) -> Result<()> {
        for s in [&mut self.plant, &mut self.controller] {
            s.settle_events()?;
            s.enter_continuous_time_mode()?;
        }
        Ok(())
    }
}

/// The solver's view of the pair.
struct Equations<'p, 'a>(&'p RefCell<Pair<'a>>);

impl System<f64, DVector<f64>> for Equations<'_, '_> {
    fn system(&self, t: f64, x: &DVector<f64>, dx: &mut DVector<f64>) {
        let mut pair = self.0.borrow_mut();
        if pair.failure.is_some() {
            dx.fill(0.0);
            return;
        }
        if let Err(e) = pair.derivatives(t, x.as_slice(), dx.as_mut_slice()) {
            pair.failure = Some(e);
            dx.fill(0.0);
        }
    }

    /// After each accepted step: the FMUs' step hook and the event
    /// indicators; stops on a failure or a sign change.
    fn solout(&mut self, t: f64, x: &DVector<f64>, _dx: &DVector<f64>) -> bool {
        let mut pair = self.0.borrow_mut();
        if pair.failure.is_some() {
            return true;
        }
        match pair.after_step(t, x.as_slice()) {
            Ok(stop) => stop,
            Err(e) => {
                pair.failure = Some(e);
                true
            }
        }
    }
}

/// Runs the step experiment on the two FMUs under Model Exchange. The
/// recording holds rotor_y, rotor_y_rate and coil_current every
/// `experiment.step_s`. With [`OdeSolver::Auto`], a run that Dormand-Prince
/// finds stiff starts again, on fresh instances, with ROS2.
pub fn run(
    plant_fmu: &Fmu,
    controller_fmu: &Fmu,
    experiment: &StepExperiment,
    plant_parameters: &[(String, String)],
    controller_parameters: &[(String, String)],
    tolerances: Tolerances,
) -> Result<(Recording, SolverStats)> {
    let with = |solver: OdeSolver| {
        run_with(
            plant_fmu,
            controller_fmu,
            experiment,
            plant_parameters,
            controller_parameters,
            Tolerances {
                solver,
                ..tolerances
            },
        )
    };
    match tolerances.solver {
        OdeSolver::Auto => match with(OdeSolver::Dopri5) {
            Err(e) if e.downcast_ref::<StiffnessDetected>().is_some() => with(OdeSolver::Ros2),
            other => other,
        },
        solver => with(solver),
    }
}

fn run_with(
    plant_fmu: &Fmu,
    controller_fmu: &Fmu,
    experiment: &StepExperiment,
    plant_parameters: &[(String, String)],
    controller_parameters: &[(String, String)],
    tolerances: Tolerances,
) -> Result<(Recording, SolverStats)> {
    let mut plant = plant_fmu.instantiate_model_exchange("plant", LogLevel::Off)?;
    let mut controller = controller_fmu.instantiate_model_exchange("controller", LogLevel::Off)?;
    let stop = experiment.stop_time_s;
    enter_initialization(&mut plant, stop, plant_parameters)?;
    enter_initialization(&mut controller, stop, controller_parameters)?;
    let wiring = Wiring {
        rotor_y: plant_fmu.vr("rotor_y")?,
        rotor_y_rate: plant_fmu.vr("rotor_y_rate").context(
            "the plant has no rotor_y_rate: a continuous PID needs the measurement's rate",
        )?,
        plant_current: plant_fmu.vr("coil_current")?,
        setpoint: controller_fmu.vr("setpoint")?,
        measurement: controller_fmu.vr("measurement")?,
        measurement_rate: controller_fmu.vr("measurement_rate")?,
        controller_current: controller_fmu.vr("coil_current")?,
    };
    let n_plant = plant.state_count();
    let indicators = vec![1.0; plant_fmu.description.number_of_event_indicators];
    let setpoint_at = |t: f64| {
        if t >= experiment.step_time_s {
            experiment.setpoint_um
        } else {
            0.0
        }
    };
    let pair = RefCell::new(Pair {
        plant,
        controller,
        wiring,
        n_plant,
        setpoint_um: setpoint_at(0.0),
        evaluations: 0,
        indicators,
        failure: None,
        event_at: None,
    });
    {
        let mut guard = pair.borrow_mut();
        let p = &mut *guard;
        p.couple()?;
        p.plant.exit_initialization_mode()?;
        p.controller.exit_initialization_mode()?;
        p.settle_and_continue()?;
        let mut z = vec![0.0; p.indicators.len()];
        p.plant.get_event_indicators(&mut z)?;
        p.indicators = z;
    }
    // Segments between the time events (the setpoint step).
    let mut bounds = vec![0.0];
    if experiment.step_time_s > 0.0 && experiment.step_time_s < stop {
        bounds.push(experiment.step_time_s);
    }
    bounds.push(stop);
    let h = experiment.step_s;
    let mut recording_times = Vec::new();
    let mut recording_states: Vec<Vec<f64>> = Vec::new();
    let mut stats = SolverStats {
        solver: tolerances.solver,
        ..SolverStats::default()
    };
    for (segment, window) in bounds.windows(2).enumerate() {
        let (t0, t1) = (window[0], window[1]);
        if segment > 0 {
            pair.borrow_mut().event(setpoint_at(t0))?;
        }
        let x0 = DVector::from_vec(pair.borrow_mut().states()?);
        // The solver lays its dense output at t0 + dx + dx + ...: with dx a
        // hair below h, the summed rounding cannot push the segment's end
        // past t1; the samples are then labelled t0 + k h (at most 1e-9 s
        // off, far below the solver's tolerance in any output).
        let samples = ((t1 - t0) / h).round() as usize + 1;
        let failed =
            |e: anyhow::Error| e.context(format!("the continuous loop failed in [{t0}, {t1}] s"));
        let dense: Vec<Vec<f64>> = match tolerances.solver {
            OdeSolver::Ros2 => {
                let (dense, s) = crate::rosenbrock::integrate(
                    &mut |t, x, dx| pair.borrow_mut().derivatives(t, x, dx),
                    &mut |t, x| pair.borrow_mut().after_step(t, x),
                    (t0, t1),
                    x0.as_slice(),
                    h,
                    (tolerances.relative, tolerances.absolute),
                )
                .map_err(failed)?;
                stats.accepted_steps += s.accepted_steps;
                stats.rejected_steps += s.rejected_steps;
                dense
            }
            _ => {
                let mut solver = Dopri5::new(
                    Equations(&pair),
                    t0,
                    t1,
                    h * (1.0 - 1e-10),
                    x0,
                    tolerances.relative,
                    tolerances.absolute,
                );
                let result = solver.integrate();
                if let Some(e) = pair.borrow_mut().failure.take() {
                    return Err(failed(e));
                }
                let s = result.map_err(|e| match e {
                    ode_solvers::dop_shared::IntegrationError::StiffnessDetected { x } => {
                        anyhow::Error::new(StiffnessDetected { time_s: x })
                    }
                    other => anyhow::anyhow!("the ODE solver failed: {other:?}"),
                })?;
                stats.accepted_steps += s.accepted_steps as u64;
                stats.rejected_steps += s.rejected_steps as u64;
                solver
                    .y_out()
                    .iter()
                    .map(|x| x.as_slice().to_vec())
                    .collect()
            }
        };
        // The dense output on the grid t0 + k h; the segment's end once.
        let skip_first = usize::from(segment > 0);
        for (k, x) in dense.iter().enumerate().take(samples).skip(skip_first) {
            recording_times.push(if k + 1 == samples {
                t1
            } else {
                t0 + k as f64 * h
            });
            recording_states.push(x.clone());
        }
        // The FMUs at the segment's end (the solver left them at its last
        // stage), where the next event happens.
        if let Some(x) = dense.get(samples - 1) {
            pair.borrow_mut().set_point(t1, x)?;
        }
        if let Some(t) = pair.borrow_mut().event_at.take() {
            let mut p = pair.borrow_mut();
            p.plant.enter_event_mode()?;
            let d = p.plant.new_discrete_states()?;
            if d.terminate_simulation {
                bail!(
                    "the plant ended the run at t = {t} s: {}",
                    p.plant.log_messages().last().cloned().unwrap_or_default()
                );
            }
            bail!("an event indicator changed sign at t = {t} s, and this master handles no other events");
        }
    }
    let mut p = pair.into_inner();
    stats.derivative_evaluations = p.evaluations;
    let mut recording = Recording {
        names: vec![
            "rotor_y".into(),
            "rotor_y_rate".into(),
            "coil_current".into(),
        ],
        time_s: Vec::with_capacity(recording_times.len()),
        columns: vec![Vec::new(), Vec::new(), Vec::new()],
    };
    for (t, x) in recording_times.iter().zip(&recording_states) {
        p.setpoint_um = setpoint_at(*t);
        p.set_point(*t, x)?;
        let mut y = [0.0; 2];
        p.plant
            .get_real(&[p.wiring.rotor_y, p.wiring.rotor_y_rate], &mut y)?;
        let u = p.controller.get_real1(p.wiring.controller_current)?;
        recording.time_s.push(*t);
        for (column, v) in recording.columns.iter_mut().zip([y[0], y[1], u]) {
            column.push(v);
        }
    }
    p.plant.terminate()?;
    p.controller.terminate()?;
    Ok((recording, stats))
}
