//! `mrf-tools simulate`.

use super::prelude::*;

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
    /// 2.0's calling rules (README, "Coupling the two FMUs")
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
        )?;
        println!(
            "model exchange ({:?}): {} accepted steps, {} rejected, {} derivative evaluations of both FMUs",
            stats.solver, stats.accepted_steps, stats.rejected_steps, stats.derivative_evaluations
        );
        return report(&rec, &experiment, &args.output);
    }
    let mut closed_loop = master::ClosedLoop::with_log(&plant, &controller, log)?;
    closed_loop.set_coupling(args.coupling.into());
    let rec = closed_loop.run(&experiment, &args.plant_params, &controller_params)?;
    report(&rec, &experiment, &args.output)
}

/// Writes the recording and prints the step metrics.
fn report(rec: &master::Recording, experiment: &StepExperiment, output: &Path) -> Result<()> {
    rec.write_csv(output)?;
    let y = rec.column("rotor_y").context("no rotor_y")?;
    let m = StepMetrics::from_response(
        &rec.time_s,
        y,
        experiment.setpoint_um,
        experiment.step_time_s,
    );
    println!("wrote {} ({} samples)", output.display(), rec.time_s.len());
    println!("rise time 10-90 %  tr   = {}", fmt_opt(m.rise_time_s));
    println!("overshoot          Mp   = {:.2} %", m.overshoot_percent);
    println!("settling time 2 %  ts   = {}", fmt_opt(m.settling_time_s));
    println!("ITAE (eq. 32)      ITAE = {:.6} um s^2", m.itae);
    Ok(())
}
