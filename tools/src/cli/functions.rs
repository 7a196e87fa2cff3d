//! `mrf-tools functions`.

use super::prelude::*;

/// The benchmark functions of Table 3 (plain and shifted) with every
/// optimizer; writes table3.md, table3.csv and the Figure 7 curves.
#[derive(Args)]
pub struct Args {
    /// Seeds per function and optimizer (at least 1)
    #[arg(long, default_value_t = 30, value_parser = at_least_one("run no optimizer and write an empty table3.md"))]
    pub seeds: usize,
    /// Candidates per iteration of each run, at least 4
    #[arg(long, default_value_t = 30)]
    pub population: usize,
    /// Iterations of each run
    #[arg(long, default_value_t = 500)]
    pub iterations: usize,
    /// Output folder: table3.md, table3.csv and figure7_*.png (the files of
    /// `reproduce` of the same name are overwritten)
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn run(
    Args {
        seeds,
        population,
        iterations,
        out,
    }: Args,
) -> Result<()> {
    functions_study(seeds, budget(population, iterations)?, &out)?;
    Ok(())
}

pub fn functions_study(seeds: usize, budget: Budget, out: &Path) -> Result<()> {
    writable_folder("--out", out)?;
    let optimizers: Vec<Box<dyn Optimizer>> = paper_optimizers();
    let problems = studies::table3_problems();
    let progress = Progress::start(
        &format!(
            "Table 3 and Figure 7: {} functions x {} optimizers x {seeds} seeds, {} x {} evaluations each",
            problems.len(),
            optimizers.len(),
            budget.population,
            budget.iterations
        ),
        (problems.len() * optimizers.len() * seeds) as u64,
        "optimizer runs",
    );
    let results = studies::table3(&optimizers, budget, seeds, &progress);
    progress.finish();
    let md = studies::table3_markdown(&results, budget, seeds);
    write_file(&out.join("table3.md"), &md)?;
    write_file(&out.join("table3.csv"), studies::table3_csv(&results))?;
    let figures = studies::plot_figure7(&results, out)?;
    println!("{md}");
    println!(
        "wrote {}/table3.md, table3.csv and {} Figure 7 plots",
        out.display(),
        figures.len()
    );
    Ok(())
}
