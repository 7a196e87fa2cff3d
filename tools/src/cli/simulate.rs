//! `mrf-tools simulate`.

use super::prelude::*;
use mrf_tools::importer::{ImportedDescription, ImportedVariable, TypedValue};

#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub fmus: FmuArgs,
    /// Setpoint step height [um]
    #[arg(long, default_value_t = 10.0)]
    pub setpoint: f64,
    /// Time of the setpoint step [s], from 0 to before --stop-time
    #[arg(long, default_value_t = 0.0)]
    pub step_time: f64,
    /// Stop time [s]
    #[arg(long, default_value_t = 5.0, value_parser = positive)]
    pub stop_time: f64,
    /// Communication step [s]; at least 10 of them after the setpoint step
    #[arg(long, default_value_t = 1e-4, value_parser = positive)]
    pub step: f64,
    /// Proportional gain Kp [A/um] (default: the FMU's, the paper's IGWO row)
    #[arg(long, value_parser = finite)]
    pub kp: Option<f64>,
    /// Integral gain Ki [A/(um s)] (default: the FMU's)
    #[arg(long, value_parser = finite)]
    pub ki: Option<f64>,
    /// Derivative gain Kd [A s/um] (default: the FMU's)
    #[arg(long, value_parser = finite)]
    pub kd: Option<f64>,
    /// Any other controller parameter, NAME=VALUE (repeatable)
    #[arg(long = "controller-param", value_parser = parse_assignment)]
    pub controller_params: Vec<(String, String)>,
    /// Any plant parameter, NAME=VALUE (repeatable), e.g. G1.num.s1=1300
    #[arg(long = "plant-param", value_parser = parse_assignment)]
    pub plant_params: Vec<(String, String)>,
    /// CSV of time and every output (fmpy's layout)
    #[arg(long, default_value = "out/simulate.csv")]
    pub output: PathBuf,
    /// Echo the FMUs' log messages to stderr: `--log` warnings and errors,
    /// `--log all` also a trace of every call (hundreds of thousands of lines)
    #[arg(long, value_enum, value_parser = one_of::<LogChoice>(), num_args = 0..=1, default_missing_value = "warnings")]
    pub log: Option<LogChoice>,
    /// Order of the calls at each communication point, each within FMI
    /// 2.0's calling rules (docs/coupling.md)
    #[arg(long, value_enum, value_parser = one_of::<CouplingChoice>(), default_value_t = CouplingChoice::Jacobi)]
    pub coupling: CouplingChoice,
    /// co-simulation: the sampled loop (every communication step); model-exchange:
    /// the paper's continuous loop, the FMUs' states integrated together (the
    /// plant's rotor_y_rate drives the controller's measurement_rate); --step is then
    /// the output interval
    #[arg(long, value_enum, value_parser = one_of::<InterfaceChoice>(), default_value_t = InterfaceChoice::CoSimulation)]
    pub interface: InterfaceChoice,
    /// Relative tolerance of the Model Exchange solver
    #[arg(long, default_value_t = 1e-9, value_parser = positive)]
    pub tolerance: f64,
    /// Integrator of the Model Exchange loop (auto: Dormand-Prince, and ROS2
    /// where it finds the equations stiff, as the physics plant models are)
    #[arg(long, value_enum, value_parser = one_of::<continuous_master::OdeSolver>(), default_value_t = continuous_master::OdeSolver::Auto)]
    pub ode_solver: continuous_master::OdeSolver,
}

pub fn run(args: Args) -> Result<()> {
    let experiment = StepExperiment {
        setpoint_um: args.setpoint,
        step_time_s: args.step_time,
        stop_time_s: args.stop_time,
        step_s: args.step,
    };
    check_experiment(&experiment)?;
    let (plant, controller) = args.fmus.load()?;
    if wants_help(&args.plant_params) || wants_help(&args.controller_params) {
        if wants_help(&args.plant_params) {
            print!("{}", plant.description.settable_help());
        }
        if wants_help(&args.controller_params) {
            print!("{}", controller.description.settable_help());
        }
        return Ok(());
    }
    let mut controller_params = Vec::new();
    for (name, v) in [("Kp", args.kp), ("Ki", args.ki), ("Kd", args.kd)] {
        if let Some(v) = v {
            controller_params.push((name.to_owned(), v.to_string()));
        }
    }
    controller_params.extend(args.controller_params);
    check_parameters(
        &plant.description,
        &controller.description,
        &args.plant_params,
        Some(&controller_params),
    )?;
    writable_file("--output", &args.output)?;
    let advice = PhysicsAdvice::of(&plant.description, &args.plant_params, &controller_params);
    let log = match args.log {
        None => LogLevel::Off,
        Some(LogChoice::All) => LogLevel::All,
        Some(LogChoice::Warnings) => LogLevel::Warnings,
    };
    if args.interface == InterfaceChoice::ModelExchange {
        let tolerances = continuous_master::Tolerances {
            relative: args.tolerance,
            absolute: args.tolerance * 1e-2,
            solver: args.ode_solver,
        };
        let (rec, stats) = continuous_master::run(
            &plant,
            &controller,
            &experiment,
            &args.plant_params,
            &controller_params,
            tolerances,
        )
        .map_err(|e| PhysicsAdvice::explain_failure(advice.as_ref(), e))?;
        println!(
            "model exchange ({:?}): {} accepted steps, {} rejected, {} derivative evaluations of both FMUs",
            stats.solver, stats.accepted_steps, stats.rejected_steps, stats.derivative_evaluations
        );
        return report(&rec, &experiment, &args.output, advice.as_ref());
    }
    let mut closed_loop = master::ClosedLoop::with_log(&plant, &controller, log)?;
    closed_loop.set_coupling(args.coupling.into());
    let rec = closed_loop
        .run(&experiment, &args.plant_params, &controller_params)
        .map_err(|e| PhysicsAdvice::explain_failure(advice.as_ref(), e))?;
    report(&rec, &experiment, &args.output, advice.as_ref())
}

/// Writes the recording and prints the step metrics; a physics model's
/// response that left the bearing is an error instead, one that did not
/// settle gets a note on what to set.
fn report(
    rec: &master::Recording,
    experiment: &StepExperiment,
    output: &Path,
    advice: Option<&PhysicsAdvice>,
) -> Result<()> {
    rec.write_csv(output)?;
    let y = rec.column("rotor_y").context("no rotor_y")?;
    let m = StepMetrics::from_response(
        &rec.time_s,
        y,
        experiment.setpoint_um,
        experiment.step_time_s,
    );
    println!("wrote {} ({} samples)", output.display(), rec.time_s.len());
    if let Some(advice) = advice {
        advice.refuse_past_the_clearance(&rec.time_s, y)?;
    }
    println!("rise time 10-90 %  tr   = {}", fmt_opt(m.rise_time_s));
    println!("overshoot          Mp   = {:.2} %", m.overshoot_percent);
    println!("settling time 2 %  ts   = {}", fmt_opt(m.settling_time_s));
    println!("ITAE (eq. 32)      ITAE = {:.6} um s^2", m.itae);
    if let Some(advice) = advice.filter(|_| m.settling_time_s.is_none()) {
        eprintln!("note: {}", advice.unsettled(experiment));
    }
    Ok(())
}

/// Gains that settle a 2 um step on both physics models (IGWO on
/// `model=linearized` with +/- 2 A, docs/tuning.md), to name in advice.
const PHYSICS_GAINS: &str = "--kp 0.9895 --ki 10 --kd 0.0125";

/// Why a run of a physics plant model (`linearized`, `nonlinear`) diverged or
/// did not settle, and what to set: the controller's defaults are the
/// paper's gains for the identified plant, three orders of magnitude too
/// strong for the physics (docs/tuning.md).
struct PhysicsAdvice {
    /// The plant model's name (an item of `model`).
    model: String,
    /// No gain was given: the controller runs the paper's Table 4 gains.
    paper_gains: bool,
    /// The bearing's radial clearance [um]: farther than this from where it
    /// started, the rotor would be through the bearing.
    clearance_um: f64,
}

impl PhysicsAdvice {
    /// The advice for a run of a physics model; `None` for the identified
    /// plant (`transfer_function`), the one the paper's gains are for, and for
    /// a plant without these variables.
    fn of(
        plant: &ImportedDescription,
        plant_params: &[(String, String)],
        controller_params: &[(String, String)],
    ) -> Option<Self> {
        // The value the run sets (the last one given), else the description's start.
        let value_of = |name: &str| -> Option<(&ImportedVariable, TypedValue)> {
            let variable = plant.variable(name).ok()?;
            let given = plant_params.iter().rev().find(|(n, _)| n == name);
            let value = given
                .map(|(_, v)| v.as_str())
                .or(variable.start.as_deref())?;
            Some((variable, variable.parse_value(value).ok()?))
        };
        let (variable, TypedValue::Integer(k)) = value_of("model")? else {
            return None;
        };
        let (model, _) = variable.items.iter().find(|(_, number)| *number == k)?;
        let Some((_, TypedValue::Real(clearance_m))) = value_of("bearing.radial_clearance") else {
            return None;
        };
        let paper_gains = !controller_params
            .iter()
            .any(|(name, _)| matches!(name.as_str(), "Kp" | "Ki" | "Kd"));
        (model != "transfer_function").then(|| Self {
            model: model.clone(),
            paper_gains,
            clearance_um: clearance_m * 1e6,
        })
    }

    /// What to set, as one clause.
    fn what_to_set(&self) -> String {
        let model = &self.model;
        if self.paper_gains {
            format!(
                "the paper's gains (Table 4) are for model=transfer_function; for model={model} \
                 try {PHYSICS_GAINS} (docs/tuning.md)"
            )
        } else {
            format!(
                "these gains do not hold model={model}; tune some with `tune --backend fmu \
                 --plant-param model={model}` (docs/tuning.md; {PHYSICS_GAINS} settle a 2 um step \
                 about 0 A)"
            )
        }
    }

    /// A run that failed in a step (a coil current that became infinite, a
    /// journal that touched its bearing), with what to set.
    fn explain_failure(advice: Option<&Self>, error: anyhow::Error) -> anyhow::Error {
        match advice {
            Some(advice) if format!("{error:#}").contains("fmi2DoStep") => {
                anyhow::anyhow!("{error:#}; {}", advice.what_to_set())
            }
            _ => error,
        }
    }

    /// A response that went farther from where it started than the bearing's
    /// clearance is an error: no rotor goes there (the linearized model does
    /// not know the bearing's wall), and its tr, Mp and ts mean nothing.
    fn refuse_past_the_clearance(&self, time_s: &[f64], rotor_y: &[f64]) -> Result<()> {
        // NaN counts as past: a response that is no number left the bearing too.
        let past = |y: f64| y.is_nan() || y.abs() > self.clearance_um;
        match time_s.iter().zip(rotor_y).find(|(_, y)| past(**y)) {
            None => Ok(()),
            Some((t, y)) => bail!(
                "rotor_y reached {y:.4} um at {t:.4} s, past the bearing's radial clearance of {} um: {}",
                shown(self.clearance_um),
                self.what_to_set()
            ),
        }
    }

    /// Why a response inside the clearance did not settle.
    fn unsettled(&self, experiment: &StepExperiment) -> String {
        if self.model == "nonlinear" && experiment.setpoint_um < 0.0 {
            // The yield stress is even in the field (docs/physics.md).
            return "model=nonlinear cannot pull the rotor down: the film answers |B|, so a \
                    negative current lifts the rotor as a positive one does, and the controller \
                    holds no bias current to lower (docs/physics.md)"
                .into();
        }
        format!("rotor_y did not settle; {}", self.what_to_set())
    }
}
