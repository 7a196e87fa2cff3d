//! `mrf-tools tune-study`.

use super::prelude::*;

/// Tune with every optimizer over several seeds: Table 4 by tuning, with
/// rank-sum tests of IGWO against the others.
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub objective: ObjectiveArgs,
    /// Seeds per optimizer (at least 1)
    #[arg(long, default_value_t = 10, value_parser = at_least_one("tune nothing and write an empty table"))]
    seeds: usize,
    /// Candidates per iteration of each run, at least 4
    #[arg(long, default_value_t = 30)]
    pub population: usize,
    /// Iterations of each run
    #[arg(long, default_value_t = 100)]
    pub iterations: usize,
    /// Output folder: tuning.md and tuning_history.csv (tuning_limited*,
    /// tuning_robust*, tuning_limited_robust* with --limit-current, --robust)
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn run(
    Args {
        objective,
        seeds,
        population,
        iterations,
        out,
    }: Args,
) -> Result<()> {
    if plant_help_asked(&objective)? {
        return Ok(());
    }
    let name = objective.spec().report_name();
    tune_study(
        &objective,
        seeds,
        budget(population, iterations)?,
        &out,
        name,
    )?;
    Ok(())
}

pub fn tune_study(
    objective_args: &ObjectiveArgs,
    seeds: usize,
    budget: Budget,
    out: &Path,
    name: &str,
) -> Result<String> {
    let fmus = load_for(objective_args)?;
    let mut objective = objective(objective_args, &fmus)?;
    writable_folder("--out", out)?;
    let optimizers = paper_optimizers();
    let evaluations_per_run = budget.population * budget.iterations;
    let progress = Progress::start(
        &format!(
            "Table 4 by tuning: {} optimizers x {seeds} seeds x {evaluations_per_run} evaluations \
             ({} x {}), each a {} s closed loop at h = {} s",
            optimizers.len(),
            budget.population,
            budget.iterations,
            objective.scenario.experiment.stop_time_s,
            objective.scenario.experiment.step_s
        ),
        (optimizers.len() * seeds * evaluations_per_run) as u64,
        "ITAE evaluations",
    );
    let tick = progress.clone();
    objective.on_evaluation = Some(Box::new(move |_| tick.inc(1)));
    let results = studies::tuning_study(&objective, &optimizers, budget, seeds);
    progress.finish();
    objective.on_evaluation = None;
    let md = studies::tuning_markdown(&objective, &results, budget, seeds, &objective_args.title());
    write_file(&out.join(format!("{name}.md")), &md)?;
    write_file(
        &out.join(format!("{name}_history.csv")),
        studies::tuning_history_csv(&results),
    )?;
    println!("{md}");
    println!("wrote {}/{name}.md and {name}_history.csv", out.display());
    Ok(md)
}
