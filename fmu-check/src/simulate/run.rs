//! One run of an FMI 2.0 FMU on an input file: Co-Simulation (the FMU's own
//! solver, fmi2DoStep) or Model Exchange with the checker's integrator
//! (classical fourth-order Runge-Kutta at the communication step, state
//! events found by bisection of the step, time events stepped onto exactly),
//! sampling the recorded variables at every communication point.

use super::signals::{Interpolation, Signals};
use crate::importer::{Fmu, ImportedVariable, LogLevel, Slave};
use anyhow::{bail, Result};

/// Which interface a run drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Interface {
    /// Co-Simulation: fmi2DoStep of the FMU's own solver.
    Cs,
    /// Model Exchange: the checker's RK4 with event handling.
    Me,
}

/// The times of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    /// The start time.
    pub start: f64,
    /// The stop time.
    pub stop: f64,
    /// The communication step (Model Exchange: also the integrator's).
    pub step: f64,
    /// The interface driven.
    pub interface: Interface,
}

/// How a run ended before its stop time.
#[derive(Debug, Clone, PartialEq)]
pub enum EarlyEnd {
    /// The FMU asked to end the simulation (terminateSimulation, or
    /// fmi2Discard with fmi2Terminated under Co-Simulation).
    Terminated {
        /// When.
        time: f64,
    },
    /// A call failed.
    Failed {
        /// The time reached.
        time: f64,
        /// The FMU's message.
        message: String,
    },
}

/// What a run gives: the recorded samples, and how it ended if early.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The recorded variables at each communication point.
    pub result: Signals,
    /// None if the run reached its stop time.
    pub early_end: Option<EarlyEnd>,
}

/// One input column of the input file: the variable it sets.
struct Input {
    column: usize,
    variable: ImportedVariable,
    interpolation: Interpolation,
}

/// The input file over the FMU's inputs.
pub struct Inputs<'s> {
    signals: &'s Signals,
    inputs: Vec<Input>,
    /// The times where an input jumps (a repeated time, or a held input that
    /// changes): Model Exchange stops there and sets them in Event Mode.
    jumps: Vec<f64>,
}

/// How a variable's signal is read between samples: linearly for a
/// continuous Real (the cross-check's rule for inputs), held otherwise.
pub fn interpolation_of(v: &ImportedVariable) -> Interpolation {
    if v.type_name == "Real" && v.variability == "continuous" {
        Interpolation::Linear
    } else {
        Interpolation::Hold
    }
}

impl<'s> Inputs<'s> {
    /// The input file's columns as `variables` of the FMU (each an input).
    pub fn new(signals: &'s Signals, variables: Vec<ImportedVariable>) -> Self {
        let inputs: Vec<Input> = variables
            .into_iter()
            .enumerate()
            .map(|(column, variable)| Input {
                column,
                interpolation: interpolation_of(&variable),
                variable,
            })
            .collect();
        let t = &signals.time;
        let jumps = (1..t.len())
            .filter(|&i| {
                t[i] == t[i - 1]
                    || inputs.iter().any(|input| {
                        let y = &signals.columns[input.column];
                        input.interpolation == Interpolation::Hold && y[i] != y[i - 1]
                    })
            })
            .map(|i| t[i])
            .collect();
        Inputs {
            signals,
            inputs,
            jumps,
        }
    }

    /// Sets the inputs at `t`: all of them, or (Continuous-Time Mode, FMI
    /// 2.0 3.2.3) only the continuous Real ones.
    fn set(&self, slave: &mut Slave<'_>, t: f64, continuous_only: bool) -> Result<()> {
        for input in &self.inputs {
            if continuous_only && input.interpolation != Interpolation::Linear {
                continue;
            }
            let value = self.signals.value_at(input.column, t, input.interpolation);
            let vr = [input.variable.value_reference];
            match input.variable.type_name.as_str() {
                "Real" => slave.set_real(&vr, &[value])?,
                "Boolean" => slave.set_boolean(&vr, &[value != 0.0])?,
                _ => slave.set_integer(&vr, &[value.round() as i32])?,
            }
        }
        Ok(())
    }

    /// The first input jump after `t`.
    fn next_jump(&self, t: f64) -> f64 {
        let k = self.jumps.partition_point(|&j| j <= t);
        self.jumps.get(k).copied().unwrap_or(f64::INFINITY)
    }
}

/// Reads the recorded variables of an instance.
struct Recorder {
    variables: Vec<ImportedVariable>,
    result: Signals,
}

impl Recorder {
    fn new(variables: Vec<ImportedVariable>) -> Self {
        let result = Signals {
            names: variables.iter().map(|v| v.name.clone()).collect(),
            time: Vec::new(),
            columns: vec![Vec::new(); variables.len()],
        };
        Recorder { variables, result }
    }

    fn sample(&mut self, slave: &mut Slave<'_>, t: f64) -> Result<()> {
        let mut row = Vec::with_capacity(self.variables.len());
        for v in &self.variables {
            let vr = [v.value_reference];
            row.push(match v.type_name.as_str() {
                "Real" => slave.get_real1(vr[0])?,
                "Boolean" => {
                    let mut b = [false];
                    slave.get_boolean(&vr, &mut b)?;
                    f64::from(u8::from(b[0]))
                }
                _ => {
                    let mut k = [0];
                    slave.get_integer(&vr, &mut k)?;
                    f64::from(k[0])
                }
            });
        }
        self.result.time.push(t);
        for (column, value) in self.result.columns.iter_mut().zip(row) {
            column.push(value);
        }
        Ok(())
    }
}

/// The communication points after `start`: every `step`, the last one the
/// stop time (a step that would end within a millionth of a step of the
/// stop time is stretched to it, not followed by a sliver).
fn communication_points(e: &Experiment) -> Vec<f64> {
    let steps = ((e.stop - e.start) / e.step - 1e-6).ceil().max(1.0) as usize;
    (1..=steps)
        .map(|k| {
            if k == steps {
                e.stop
            } else {
                e.start + k as f64 * e.step
            }
        })
        .collect()
}

/// Runs `fmu` on `inputs` as `experiment` says, with the start values
/// `starts` (NAME=VALUE) set in Initialization Mode, recording `recorded`.
/// A failed call of the FMU ends the run early (with the samples so far);
/// only the importer's own errors are an `Err`.
pub fn simulate(
    fmu: &Fmu,
    inputs: &Inputs<'_>,
    recorded: Vec<ImportedVariable>,
    experiment: &Experiment,
    starts: &[(String, String)],
) -> Result<Run> {
    let mut recorder = Recorder::new(recorded);
    let mut time = experiment.start;
    let early_end = match experiment.interface {
        Interface::Cs => {
            let mut slave = fmu.instantiate_logging("simulate", LogLevel::Off)?;
            co_simulation(
                &mut slave,
                (inputs, starts),
                &mut recorder,
                experiment,
                &mut time,
            )
        }
        Interface::Me => {
            let mut slave = fmu.instantiate_model_exchange("simulate", LogLevel::Off)?;
            model_exchange(
                &mut slave,
                (inputs, starts),
                &mut recorder,
                experiment,
                &mut time,
            )
        }
    };
    let early_end = match early_end {
        Ok(end) => end,
        Err(e) => Some(EarlyEnd::Failed {
            time,
            message: format!("{e:#}"),
        }),
    };
    Ok(Run {
        result: recorder.result,
        early_end,
    })
}

/// The start values and inputs of a run.
type Settings<'i, 's> = (&'i Inputs<'s>, &'i [(String, String)]);

/// fmi2SetupExperiment; in Initialization Mode the start values and the
/// inputs at the start time; fmi2ExitInitializationMode.
fn initialize(
    slave: &mut Slave<'_>,
    (inputs, starts): Settings<'_, '_>,
    e: &Experiment,
) -> Result<()> {
    slave.setup_experiment(e.start, Some(e.stop))?;
    slave.enter_initialization_mode()?;
    for (name, value) in starts {
        slave.set_by_name(name, value)?;
    }
    inputs.set(slave, e.start, false)?;
    slave.exit_initialization_mode()
}

/// The Co-Simulation master: at each communication point the inputs there
/// (held over the step), then fmi2DoStep; the outputs sampled after the
/// inputs are set, so an output with direct feedthrough shows the input of
/// its own time.
fn co_simulation(
    slave: &mut Slave<'_>,
    settings: Settings<'_, '_>,
    recorder: &mut Recorder,
    e: &Experiment,
    time: &mut f64,
) -> Result<Option<EarlyEnd>> {
    initialize(slave, settings, e)?;
    let inputs = settings.0;
    recorder.sample(slave, e.start)?;
    for t in communication_points(e) {
        if let Err(error) = slave.do_step(*time, t - *time) {
            if !slave.terminated() {
                return Err(error);
            }
            // The outputs where the slave ended (fmi2GetXXX is allowed
            // after a discarded step, FMI 2.0 4.2.4).
            match slave.last_successful_time() {
                Some(end) if end > *time => return ended_at(slave, recorder, end),
                _ => return Ok(Some(EarlyEnd::Terminated { time: *time })),
            }
        }
        *time = t;
        inputs.set(slave, t, false)?;
        recorder.sample(slave, t)?;
    }
    slave.terminate()?;
    Ok(None)
}

/// The relative width to which a state event's time is bisected.
const EVENT_TIME_RESOLUTION: f64 = 1e-12;

/// Whether an event indicator changed sign between `before` and `after`
/// (FMI 2.0 3.1: an event when z changes from z > 0 to z <= 0 or back).
fn crossed(before: &[f64], after: &[f64]) -> bool {
    before
        .iter()
        .zip(after)
        .any(|(b, a)| (*b > 0.0) != (*a > 0.0))
}

/// The Model Exchange instance at a point of its trajectory.
struct Trajectory<'i, 's, 'f> {
    slave: &'i mut Slave<'f>,
    inputs: &'i Inputs<'s>,
}

impl Trajectory<'_, '_, '_> {
    /// Time, states and continuous inputs set (Continuous-Time Mode).
    fn set_point(&mut self, t: f64, x: &[f64]) -> Result<()> {
        self.slave.set_time(t)?;
        if !x.is_empty() {
            self.slave.set_continuous_states(x)?;
        }
        self.inputs.set(self.slave, t, true)
    }

    fn derivatives(&mut self, t: f64, x: &[f64]) -> Result<Vec<f64>> {
        self.set_point(t, x)?;
        let mut dx = vec![0.0; x.len()];
        if !x.is_empty() {
            self.slave.get_derivatives(&mut dx)?;
        }
        Ok(dx)
    }

    fn indicators(&mut self, t: f64, x: &[f64]) -> Result<Vec<f64>> {
        self.set_point(t, x)?;
        let mut z = vec![0.0; self.slave.fmu().description.number_of_event_indicators];
        if !z.is_empty() {
            self.slave.get_event_indicators(&mut z)?;
        }
        Ok(z)
    }

    fn states(&mut self) -> Result<Vec<f64>> {
        let mut x = vec![0.0; self.slave.state_count()];
        if !x.is_empty() {
            self.slave.get_continuous_states(&mut x)?;
        }
        Ok(x)
    }

    /// One classical Runge-Kutta step from (t, x) over h.
    fn rk4(&mut self, t: f64, x: &[f64], h: f64) -> Result<Vec<f64>> {
        let along = |x: &[f64], k: &[f64], c: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(x, k)| x + c * k).collect()
        };
        let k1 = self.derivatives(t, x)?;
        let k2 = self.derivatives(t + h / 2.0, &along(x, &k1, h / 2.0))?;
        let k3 = self.derivatives(t + h / 2.0, &along(x, &k2, h / 2.0))?;
        let k4 = self.derivatives(t + h, &along(x, &k3, h))?;
        Ok((0..x.len())
            .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect())
    }

    /// Event Mode at the present point: all inputs at `t`, the event
    /// iteration; back in Continuous-Time Mode unless the FMU ended the
    /// run. Returns the next time event (infinity: none), or None if the
    /// FMU asks to terminate.
    fn event(&mut self, t: f64) -> Result<Option<f64>> {
        self.slave.enter_event_mode()?;
        self.inputs.set(self.slave, t, false)?;
        self.settle()
    }

    /// The event iteration, then Continuous-Time Mode (see [`Self::event`]).
    fn settle(&mut self) -> Result<Option<f64>> {
        let d = self.slave.iterate_events()?;
        if d.terminate_simulation {
            return Ok(None);
        }
        self.slave.enter_continuous_time_mode()?;
        Ok(Some(d.next_event_time.unwrap_or(f64::INFINITY)))
    }
}

/// The FMU ended the simulation at `time`: its outputs there are the last sample.
fn ended_at(slave: &mut Slave<'_>, recorder: &mut Recorder, time: f64) -> Result<Option<EarlyEnd>> {
    recorder.sample(slave, time)?;
    Ok(Some(EarlyEnd::Terminated { time }))
}

/// The Model Exchange master of FMI 2.0 3.2.3's pseudo-code: after
/// initialization the event iteration; then steps of at most the
/// communication step, cut at the next time event (the FMU's nextEventTime
/// or an input jump); an event indicator that changes sign over a step
/// makes the step shorter, bisected until the crossing's time is known to
/// 1e-12 relative, and the event is handled just after it; so is a step
/// event (fmi2CompletedIntegratorStep's enterEventMode).
fn model_exchange(
    slave: &mut Slave<'_>,
    settings: Settings<'_, '_>,
    recorder: &mut Recorder,
    e: &Experiment,
    time: &mut f64,
) -> Result<Option<EarlyEnd>> {
    initialize(slave, settings, e)?;
    let inputs = settings.0;
    let mut m = Trajectory { slave, inputs };
    let Some(mut next_time_event) = m.settle()? else {
        return ended_at(m.slave, recorder, e.start);
    };
    let mut x = m.states()?;
    let mut z = m.indicators(e.start, &x)?;
    recorder.sample(m.slave, e.start)?;
    for t_out in communication_points(e) {
        while *time < t_out {
            let t = *time;
            let t_end = t_out.min(next_time_event).min(inputs.next_jump(t));
            if t_end <= t {
                // An event at a time already handled would repeat forever.
                bail!(
                    "the FMU's nextEventTime {next_time_event} is not after the time reached, {t}"
                );
            }
            let mut x_end = m.rk4(t, &x, t_end - t)?;
            let mut z_end = m.indicators(t_end, &x_end)?;
            let mut reached = t_end;
            let state_event = crossed(&z, &z_end);
            if state_event {
                // Bisection: `before` has no crossing yet, `reached` has one.
                let mut before = t;
                while reached - before > EVENT_TIME_RESOLUTION * reached.abs().max(1.0) {
                    let middle = before + (reached - before) / 2.0;
                    let x_middle = m.rk4(t, &x, middle - t)?;
                    let z_middle = m.indicators(middle, &x_middle)?;
                    if crossed(&z, &z_middle) {
                        (reached, x_end, z_end) = (middle, x_middle, z_middle);
                    } else {
                        before = middle;
                    }
                }
                m.set_point(reached, &x_end)?;
            }
            *time = reached;
            x = x_end;
            z = z_end;
            let (step_event, terminate) = m.slave.completed_integrator_step()?;
            if terminate {
                return ended_at(m.slave, recorder, reached);
            }
            let time_event = reached >= next_time_event || reached >= inputs.next_jump(t);
            if state_event || time_event || step_event {
                match m.event(reached)? {
                    Some(next) => next_time_event = next,
                    None => return ended_at(m.slave, recorder, reached),
                }
                x = m.states()?;
                z = m.indicators(reached, &x)?;
            }
        }
        recorder.sample(m.slave, t_out)?;
    }
    m.slave.terminate()?;
    Ok(None)
}
