//! The co-simulation master: the plant and controller FMUs coupled through
//! their C API, `rotor_y` -> `measurement`, `coil_current` -> `coil_current`,
//! with only the calling sequences FMI 2.0 allows.
//!
//! Initialization Mode (where set and get may interleave): the parameters,
//! then the controller's inputs from the setpoint at t_0 and the plant's
//! initial output. Then at every communication point t_k one of three orders
//! ([`Coupling`]); in each no fmi2GetXXX follows an fmi2SetXXX on the same
//! FMU without an fmi2DoStep in between (FMI 2.0.3 section 4.2.4). The
//! controller samples its inputs at its fmi2DoStep from t_k and outputs the
//! result from then on, so the order decides the loop:
//!
//! - Jacobi: read the outputs of both, set the inputs of both, step both. The
//!   plant over [t_k, t_k+1] gets u_k-1: the sampled loop with one step of
//!   computational delay, the loop of the in-process
//!   `mrf_models::closed_loop::simulate` to the bit.
//! - Gauss-Seidel, controller first: read the plant, set and step the
//!   controller, read its new output u_k, set it into the plant, step the
//!   plant. The plant over [t_k, t_k+1] gets u_k, computed from y_k: the
//!   sampled loop without computational delay.
//! - Gauss-Seidel, plant first: set the controller's output into the plant,
//!   step it, set its new y_k+1 into the controller, step the controller from
//!   t_k. No delay either, but the controller's clock is a step behind its
//!   measurement: it samples first at t_1, and a setpoint step meets the
//!   measurement a step late.

use crate::importer::{Fmu, LogLevel, Slave};
use anyhow::{Context, Result};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::metrics::Itae;
use std::io::Write;
use std::path::Path;

/// The order of the calls at a communication point (see the module's text).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// Every output read, then every input set, then both step: one step of
    /// delay between the controller's sample and the plant's input.
    #[default]
    Jacobi,
    /// The controller steps first and the plant steps with its new output:
    /// no delay.
    GaussSeidel,
    /// The plant steps first and the controller steps from t_k with the
    /// plant's y_k+1: no delay either, but the controller samples first at
    /// t_1 (its integral and derivative start a sample later).
    GaussSeidelPlantFirst,
}

/// Parameters to set on an FMU by name before initialization.
pub type ParameterList = Vec<(String, String)>;

/// A [`ParameterList`] from (name, value) pairs.
pub fn parameter_list(pairs: &[(&str, &str)]) -> ParameterList {
    pairs
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect()
}

/// A recorded run: time plus every output of both FMUs, in the layout fmpy
/// writes (a column per variable, named as in the model description).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    pub names: Vec<String>,
    pub time_s: Vec<f64>,
    /// columns[i][k]: output `names[i]` at `time_s[k]`.
    pub columns: Vec<Vec<f64>>,
}

impl Recording {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// CSV as fmpy's write_csv writes it: quoted names, then one row a sample.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let mut f = std::io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot write {}", path.display()))?,
        );
        let header: Vec<String> = std::iter::once("time")
            .chain(self.names.iter().map(String::as_str))
            .map(|n| format!("\"{n}\""))
            .collect();
        writeln!(f, "{}", header.join(","))?;
        for k in 0..self.time_s.len() {
            write!(f, "{}", self.time_s[k])?;
            for c in &self.columns {
                write!(f, ",{}", c[k])?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// The variables the master couples.
struct Wiring {
    plant_input: u32,
    /// Position of rotor_y among `plant_outputs`.
    plant_output_index: usize,
    setpoint: u32,
    measurement: u32,
    /// Position of coil_current among `controller_outputs`.
    controller_output_index: usize,
    plant_outputs: Vec<u32>,
    controller_outputs: Vec<u32>,
}

impl Wiring {
    fn new(plant: &Fmu, controller: &Fmu) -> Result<Self> {
        let outs = |f: &Fmu| {
            f.description
                .outputs()
                .map(|v| v.value_reference)
                .collect::<Vec<_>>()
        };
        let plant_outputs = outs(plant);
        let rotor_y = plant.vr("rotor_y")?;
        let plant_output_index = plant_outputs
            .iter()
            .position(|&vr| vr == rotor_y)
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "rotor_y is not an output of {}",
                    plant.description.model_identifier
                )
            })?;
        let controller_outputs = outs(controller);
        let coil_current = controller.vr("coil_current")?;
        let controller_output_index = controller_outputs
            .iter()
            .position(|&vr| vr == coil_current)
            .ok_or_else(|| anyhow::anyhow!("coil_current is not an output of the controller"))?;
        Ok(Self {
            plant_input: plant.vr("coil_current")?,
            plant_output_index,
            setpoint: controller.vr("setpoint")?,
            measurement: controller.vr("measurement")?,
            controller_output_index,
            plant_outputs,
            controller_outputs,
        })
    }
}

/// Sets up the experiment, enters Initialization Mode and sets the parameters.
pub fn enter_initialization(
    slave: &mut Slave<'_>,
    stop_time_s: f64,
    parameters: &[(String, String)],
) -> Result<()> {
    slave.setup_experiment(0.0, Some(stop_time_s))?;
    slave.enter_initialization_mode()?;
    for (name, value) in parameters {
        slave.set_by_name(name, value)?;
    }
    Ok(())
}

/// Sets the parameters of one FMU and initializes it.
pub fn initialize(
    slave: &mut Slave<'_>,
    stop_time_s: f64,
    parameters: &[(String, String)],
) -> Result<()> {
    enter_initialization(slave, stop_time_s, parameters)?;
    slave.exit_initialization_mode()
}

/// Two instances coupled, reusable across runs through fmi2Reset.
pub struct ClosedLoop<'a> {
    plant: Slave<'a>,
    controller: Slave<'a>,
    wiring: Wiring,
    names: Vec<String>,
    coupling: Coupling,
}

impl<'a> ClosedLoop<'a> {
    /// `echo_log`: trace every call of both instances on stderr.
    pub fn new(plant: &'a Fmu, controller: &'a Fmu, echo_log: bool) -> Result<Self> {
        Self::with_log(plant, controller, LogLevel::from(echo_log))
    }

    /// Both instances echo their messages of `log` on stderr.
    pub fn with_log(plant: &'a Fmu, controller: &'a Fmu, log: LogLevel) -> Result<Self> {
        let wiring = Wiring::new(plant, controller)?;
        let mut names: Vec<String> = plant
            .description
            .outputs()
            .map(|v| v.name.clone())
            .collect();
        for v in controller.description.outputs() {
            // fmpy's layout has one column per name; disambiguate clashes.
            if names.contains(&v.name) {
                names.push(format!(
                    "{}.{}",
                    controller.description.model_identifier, v.name
                ));
            } else {
                names.push(v.name.clone());
            }
        }
        Ok(Self {
            plant: plant.instantiate_logging("plant", log)?,
            controller: controller.instantiate_logging("controller", log)?,
            wiring,
            names,
            coupling: Coupling::default(),
        })
    }

    /// The order of the calls at each communication point of later runs.
    pub fn set_coupling(&mut self, coupling: Coupling) {
        self.coupling = coupling;
    }

    /// One run from t = 0, recording every output of both FMUs; the
    /// instances are reset first, so a ClosedLoop can serve many runs.
    pub fn run(
        &mut self,
        experiment: &StepExperiment,
        plant_params: &[(String, String)],
        controller_params: &[(String, String)],
    ) -> Result<Recording> {
        let n = experiment.step_count();
        let mut rec = Recording {
            names: self.names.clone(),
            time_s: Vec::with_capacity(n + 1),
            columns: vec![Vec::with_capacity(n + 1); self.names.len()],
        };
        self.run_observed(
            experiment,
            plant_params,
            controller_params,
            Read::Every,
            |t, plant_out, controller_out| {
                rec.time_s.push(t);
                for (col, v) in rec
                    .columns
                    .iter_mut()
                    .zip(plant_out.iter().chain(controller_out))
                {
                    col.push(*v);
                }
            },
        )?;
        Ok(rec)
    }

    /// The ITAE (eq. 32) of one run, reading only the coupled outputs and
    /// storing nothing: to the bit the ITAE of [`Self::run`]'s `rotor_y`.
    pub fn itae(
        &mut self,
        experiment: &StepExperiment,
        plant_params: &[(String, String)],
        controller_params: &[(String, String)],
    ) -> Result<f64> {
        let mut itae = Itae::new(experiment.setpoint_um, experiment.step_time_s);
        self.run_observed(
            experiment,
            plant_params,
            controller_params,
            Read::Coupled,
            |t, plant_out, _| itae.push(t, plant_out[0]),
        )?;
        Ok(itae.value())
    }

    /// One run from t = 0, handing (t, plant outputs, controller outputs)
    /// of every communication point to `observe`: every output, or with
    /// [`Read::Coupled`] only rotor_y and coil_current (in that order).
    pub fn run_observed(
        &mut self,
        experiment: &StepExperiment,
        plant_params: &[(String, String)],
        controller_params: &[(String, String)],
        read: Read,
        mut observe: impl FnMut(f64, &[f64], &[f64]),
    ) -> Result<()> {
        self.plant.reset()?;
        self.controller.reset()?;
        let w = &self.wiring;
        let (plant_vrs, controller_vrs, y_index, u_index) = match read {
            Read::Every => (
                w.plant_outputs.as_slice(),
                w.controller_outputs.as_slice(),
                w.plant_output_index,
                w.controller_output_index,
            ),
            Read::Coupled => (
                std::slice::from_ref(&w.plant_outputs[w.plant_output_index]),
                std::slice::from_ref(&w.controller_outputs[w.controller_output_index]),
                0,
                0,
            ),
        };
        let mut run = Run {
            plant: &mut self.plant,
            controller: &mut self.controller,
            wiring: w,
            plant_vrs,
            controller_vrs,
            y_index,
            u_index,
            plant_out: vec![0.0; plant_vrs.len()],
            controller_out: vec![0.0; controller_vrs.len()],
        };
        run.initialize(experiment, plant_params, controller_params)?;
        match self.coupling {
            Coupling::Jacobi => run.jacobi(experiment, &mut observe)?,
            Coupling::GaussSeidel => run.gauss_seidel(experiment, &mut observe)?,
            Coupling::GaussSeidelPlantFirst => {
                run.gauss_seidel_plant_first(experiment, &mut observe)?
            }
        }
        run.plant.terminate()?;
        run.controller.terminate()
    }
}

/// One run: the two instances, what it couples, the value references it
/// reads (where rotor_y and coil_current are among them) and their values.
struct Run<'s, 'a> {
    plant: &'s mut Slave<'a>,
    controller: &'s mut Slave<'a>,
    wiring: &'s Wiring,
    plant_vrs: &'s [u32],
    controller_vrs: &'s [u32],
    y_index: usize,
    u_index: usize,
    plant_out: Vec<f64>,
    controller_out: Vec<f64>,
}

impl Run<'_, '_> {
    /// Initialization Mode, where set and get may interleave: the parameters,
    /// then the controller's inputs from the setpoint at t_0 and the plant's
    /// initial output (computed in this mode).
    fn initialize(
        &mut self,
        experiment: &StepExperiment,
        plant_params: &[(String, String)],
        controller_params: &[(String, String)],
    ) -> Result<()> {
        let w = self.wiring;
        enter_initialization(self.plant, experiment.stop_time_s, plant_params)?;
        enter_initialization(self.controller, experiment.stop_time_s, controller_params)?;
        self.plant.get_real(self.plant_vrs, &mut self.plant_out)?;
        self.controller.set_real(
            &[w.setpoint, w.measurement],
            &[
                experiment.setpoint_at(experiment.time_at(0)),
                self.plant_out[self.y_index],
            ],
        )?;
        self.plant.exit_initialization_mode()?;
        self.controller.exit_initialization_mode()
    }

    /// Sets the controller's inputs at t from the plant's outputs read.
    fn set_controller_inputs(&mut self, experiment: &StepExperiment, t: f64) -> Result<()> {
        let w = self.wiring;
        self.controller.set_real(
            &[w.setpoint, w.measurement],
            &[experiment.setpoint_at(t), self.plant_out[self.y_index]],
        )
    }

    /// Jacobi: at each t_k every output read, then every input set, then both
    /// step; the plant over [t_k, t_k+1] gets the controller's output of its
    /// step from t_k-1.
    fn jacobi(
        &mut self,
        experiment: &StepExperiment,
        observe: &mut impl FnMut(f64, &[f64], &[f64]),
    ) -> Result<()> {
        let n = experiment.step_count();
        for k in 0..=n {
            let t = experiment.time_at(k);
            // Every output first (one read serves coupling and recording) ...
            self.plant.get_real(self.plant_vrs, &mut self.plant_out)?;
            self.controller
                .get_real(self.controller_vrs, &mut self.controller_out)?;
            observe(t, &self.plant_out, &self.controller_out);
            // ... then every input, then the steps.
            self.set_controller_inputs(experiment, t)?;
            let u = self.controller_out[self.u_index];
            self.plant.set_real(&[self.wiring.plant_input], &[u])?;
            if k < n {
                let h = experiment.time_at(k + 1) - t;
                self.plant.do_step(t, h)?;
                self.controller.do_step(t, h)?;
            }
        }
        Ok(())
    }

    /// Gauss-Seidel, controller first: at each t_k the plant's outputs read,
    /// the controller set and stepped, its new output read (after its step,
    /// as FMI 2.0 wants) and set into the plant, the plant stepped; the plant
    /// over [t_k, t_k+1] gets the output the controller computed from y_k.
    /// The controller's outputs observed at t_k are those it has at t_k, the
    /// ones the plant had over the step before.
    fn gauss_seidel(
        &mut self,
        experiment: &StepExperiment,
        observe: &mut impl FnMut(f64, &[f64], &[f64]),
    ) -> Result<()> {
        // Its output at t_0, u_init, before any set of this mode.
        self.controller
            .get_real(self.controller_vrs, &mut self.controller_out)?;
        let n = experiment.step_count();
        for k in 0..=n {
            let t = experiment.time_at(k);
            self.plant.get_real(self.plant_vrs, &mut self.plant_out)?;
            observe(t, &self.plant_out, &self.controller_out);
            if k == n {
                break;
            }
            let h = experiment.time_at(k + 1) - t;
            self.step_controller(experiment, t, h)?;
            self.step_plant(t, h)?;
        }
        Ok(())
    }

    /// Gauss-Seidel, plant first: at each t_k the controller's output set
    /// into the plant, the plant stepped, its new outputs read and set into
    /// the controller with the setpoint at t_k, the controller stepped from
    /// t_k: its sample of y_k+1 acts over [t_k+1, t_k+2], and over [t_0, t_1]
    /// the plant gets u_init. The outputs observed at t_k are both FMUs' at
    /// t_k.
    fn gauss_seidel_plant_first(
        &mut self,
        experiment: &StepExperiment,
        observe: &mut impl FnMut(f64, &[f64], &[f64]),
    ) -> Result<()> {
        self.plant.get_real(self.plant_vrs, &mut self.plant_out)?;
        self.controller
            .get_real(self.controller_vrs, &mut self.controller_out)?;
        let n = experiment.step_count();
        for k in 0..=n {
            let t = experiment.time_at(k);
            observe(t, &self.plant_out, &self.controller_out);
            if k == n {
                break;
            }
            let h = experiment.time_at(k + 1) - t;
            self.step_plant(t, h)?;
            self.plant.get_real(self.plant_vrs, &mut self.plant_out)?;
            self.step_controller(experiment, t, h)?;
        }
        Ok(())
    }

    /// Gauss-Seidel's half for the controller: its inputs from the plant's
    /// outputs read, a step from t, its new outputs read (after the step).
    fn step_controller(&mut self, experiment: &StepExperiment, t: f64, h: f64) -> Result<()> {
        self.set_controller_inputs(experiment, t)?;
        self.controller.do_step(t, h)?;
        self.controller
            .get_real(self.controller_vrs, &mut self.controller_out)
    }

    /// Gauss-Seidel's half for the plant: the controller's current read set
    /// into it, a step from t.
    fn step_plant(&mut self, t: f64, h: f64) -> Result<()> {
        let u = self.controller_out[self.u_index];
        self.plant.set_real(&[self.wiring.plant_input], &[u])?;
        self.plant.do_step(t, h)
    }
}

/// Which outputs a run reads at each communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Read {
    /// Every output of both FMUs (for a recording).
    Every,
    /// Only those the loop couples: rotor_y and coil_current.
    Coupled,
}

/// Convenience: one closed-loop run of the two FMUs.
pub fn run_closed_loop(
    plant: &Fmu,
    controller: &Fmu,
    experiment: &StepExperiment,
    plant_params: &[(String, String)],
    controller_params: &[(String, String)],
) -> Result<Recording> {
    ClosedLoop::new(plant, controller, false)?.run(experiment, plant_params, controller_params)
}

/// Controller parameters for a set of gains.
pub fn gains(kp: f64, ki: f64, kd: f64) -> ParameterList {
    vec![
        ("Kp".into(), kp.to_string()),
        ("Ki".into(), ki.to_string()),
        ("Kd".into(), kd.to_string()),
    ]
}
