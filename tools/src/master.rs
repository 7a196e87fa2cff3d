//! The co-simulation master: the plant and controller FMUs coupled through
//! their C API, `rotor_y` -> `measurement`, `coil_current` -> `coil_current`,
//! with only the calling sequences FMI 2.0 allows.
//!
//! Initialization Mode (where set and get may interleave): the parameters,
//! then the controller's inputs from the setpoint at t_0 and the plant's
//! initial output. Then at every communication point t_k: read the outputs of
//! both FMUs, set the inputs of both (no get after a set without a step in
//! between, FMI 2.0.3 section 4.2.4), step both. The controller samples its
//! inputs at its fmi2DoStep and holds its output over the next step, so this
//! is the sampled loop with one step of computational delay, the same in any
//! master, and the loop of the in-process `mrf_models::closed_loop::simulate`
//! to the bit.

use crate::importer::{Fmu, LogLevel, Slave};
use anyhow::{Context, Result};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::metrics::Itae;
use std::io::Write;
use std::path::Path;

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
        })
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
        let t0 = experiment.time_at(0);
        let mut plant_out = vec![0.0; plant_vrs.len()];
        let mut controller_out = vec![0.0; controller_vrs.len()];
        enter_initialization(&mut self.plant, experiment.stop_time_s, plant_params)?;
        enter_initialization(
            &mut self.controller,
            experiment.stop_time_s,
            controller_params,
        )?;
        // The plant's outputs are computed in Initialization Mode.
        self.plant.get_real(plant_vrs, &mut plant_out)?;
        let y0 = plant_out[y_index];
        self.controller.set_real(
            &[w.setpoint, w.measurement],
            &[experiment.setpoint_at(t0), y0],
        )?;
        self.plant.exit_initialization_mode()?;
        self.controller.exit_initialization_mode()?;
        let n = experiment.step_count();
        for k in 0..=n {
            let t = experiment.time_at(k);
            // Every output first (one read serves coupling and recording) ...
            self.plant.get_real(plant_vrs, &mut plant_out)?;
            self.controller
                .get_real(controller_vrs, &mut controller_out)?;
            let (y, u) = (plant_out[y_index], controller_out[u_index]);
            observe(t, &plant_out, &controller_out);
            // ... then every input, then the steps.
            self.controller.set_real(
                &[w.setpoint, w.measurement],
                &[experiment.setpoint_at(t), y],
            )?;
            self.plant.set_real(&[w.plant_input], &[u])?;
            if k < n {
                let h = experiment.time_at(k + 1) - t;
                self.plant.do_step(t, h)?;
                self.controller.do_step(t, h)?;
            }
        }
        self.plant.terminate()?;
        self.controller.terminate()?;
        Ok(())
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
