//! `mrf-tools tune`.

use super::prelude::*;

#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub objective: ObjectiveArgs,
    /// The optimizer that tunes the gains
    #[arg(long, value_enum, value_parser = one_of::<OptimizerChoice>(), default_value_t = OptimizerChoice::Igwo, alias = "algorithm")]
    pub optimizer: OptimizerChoice,
    /// Candidates per iteration (wolves, particles, individuals), at least 4
    #[arg(long, default_value_t = 30)]
    pub population: usize,
    /// Iterations: population x iterations ITAE evaluations
    #[arg(long, default_value_t = 100)]
    pub iterations: usize,
    /// Seed of the optimizer's random numbers (the same seed, the same gains)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (result.json, convergence.csv, step_response.csv,
    /// step_response.png), checked to be writable before the tuning
    #[arg(long, default_value = "out/tune")]
    pub out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    if plant_help_asked(&args.objective)? {
        return Ok(());
    }
    let optimizer = args.optimizer.build();
    let budget = budget(args.population, args.iterations)?;
    let fmus = load_for(&args.objective)?;
    let mut objective = objective(&args.objective, &fmus)?;
    writable_folder("--out", &args.out)?;
    let progress = Progress::start(
        &format!("tuning with {}, seed {}", optimizer.name(), args.seed),
        (budget.population * budget.iterations) as u64,
        "ITAE evaluations",
    );
    let tick = progress.clone();
    objective.on_evaluation = Some(Box::new(move |_| tick.inc(1)));
    let result = optimizer.minimize(&objective, budget, args.seed);
    progress.finish();
    let x = &result.best_x;
    let m = studies::step_metrics(&objective, x);
    println!(
        "{} with {}, seed {}, {} evaluations",
        args.objective.title(),
        optimizer.name(),
        args.seed,
        result.evaluations
    );
    println!(
        "Kp = {:.6} A/um, Ki = {:.6} A/(um s), Kd = {:.6} A s/um",
        x[0], x[1], x[2]
    );
    println!("ITAE = {:.6} um s^2", result.best_f);
    println!(
        "tr = {}, Mp = {:.2} %, ts = {}",
        fmt_opt(m.rise_time_s),
        m.overshoot_percent,
        fmt_opt(m.settling_time_s)
    );
    let mut csv = String::from("iteration,best_itae_um_s2\n");
    for (k, v) in result.history.iter().enumerate() {
        csv += &format!("{},{v}\n", k + 1);
    }
    write_file(&args.out.join("convergence.csv"), csv)?;
    // One run's result as one record, for sweeps that gather many runs.
    let result_json = serde_json::json!({
        "optimizer": optimizer.name(),
        "seed": args.seed,
        "population": budget.population,
        "iterations": budget.iterations,
        "evaluations": result.evaluations,
        "kp_a_per_um": x[0],
        "ki_a_per_um_s": x[1],
        "kd_a_s_per_um": x[2],
        "itae_um_s2": result.best_f,
        "rise_time_s": m.rise_time_s,
        "overshoot_percent": m.overshoot_percent,
        "settling_time_s": m.settling_time_s,
    });
    write_file(
        &args.out.join("result.json"),
        serde_json::to_string_pretty(&result_json)?,
    )?;
    let exp = objective.scenario.experiment;
    let rec = objective.nominal_response(x)?;
    let rotor_y = rec.column("rotor_y").unwrap_or(&[]).to_vec();
    rec.write_csv(&args.out.join("step_response.csv"))?;
    let peak = rotor_y.iter().copied().fold(exp.setpoint_um, f64::max);
    mrf_tools::plot::line_plot(
        &args.out.join("step_response.png"),
        &mrf_tools::plot::LinePlot {
            title: &format!("Step response with the {} gains", optimizer.name()),
            x_label: "time (s)",
            y_label: "rotor_y (um)",
            x_range: (0.0, exp.stop_time_s),
            y_range: (
                0.0_f64.min(rotor_y.iter().copied().fold(0.0, f64::min)),
                peak * 1.1,
            ),
            reference: Some((exp.setpoint_um, "setpoint")),
            ..Default::default()
        },
        &[mrf_tools::plot::Series {
            label: optimizer.name(),
            points: mrf_tools::plot::decimate(&rec.time_s, &rotor_y, 2500),
        }],
    )?;
    println!(
        "wrote {}/result.json, convergence.csv, step_response.csv, step_response.png",
        args.out.display()
    );
    Ok(())
}
