//! `mrf-tools sweep`.

use super::prelude::*;
use mrf_tools::sweep::{self, Sampling, SweepRange, SweepSpec};

/// A grid or Monte Carlo sweep over the PID gains and the plant's G1, G2
/// gains, in-process: tr, Mp, ts and ITAE of every point.
#[derive(Args)]
pub struct Args {
    /// Kp [A/um]: one value, or the low and high end of its range
    #[arg(long, num_args = 1..=2, value_parser = finite, default_values_t = [200.0, 800.0])]
    kp: Vec<f64>,
    /// Ki [A/(um s)]: one value, or a range
    #[arg(long, num_args = 1..=2, value_parser = finite, default_values_t = [0.001])]
    ki: Vec<f64>,
    /// Kd [A s/um]: one value, or a range
    #[arg(long, num_args = 1..=2, value_parser = finite, default_values_t = [100.0, 200.0])]
    kd: Vec<f64>,
    /// Factor on the gain of G1 (1 = the paper's identified plant): one value, or a range
    #[arg(long, num_args = 1..=2, value_parser = finite, default_values_t = [0.7, 1.3])]
    g1_gain: Vec<f64>,
    /// Factor on the gain of G2: one value, or a range
    #[arg(long, num_args = 1..=2, value_parser = finite, default_values_t = [1.0])]
    g2_gain: Vec<f64>,
    /// Points per swept range of the grid
    #[arg(long, default_value_t = 3, value_parser = at_least_one("sweep no point; 1 holds each range at its low end"), conflicts_with = "monte_carlo")]
    grid: usize,
    /// Draw this many points uniformly in the ranges instead of a grid
    #[arg(long, value_parser = at_least_one("draw no point; for a grid, leave --monte-carlo out"))]
    monte_carlo: Option<usize>,
    /// Seed of the Monte Carlo draw
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Limit the coil current to +/- this many A (anti-windup on)
    #[arg(long)]
    limit_current: Option<f64>,
    /// Stop time of each run [s]
    #[arg(long, default_value_t = 5.0, value_parser = positive)]
    stop_time: f64,
    /// Communication step [s]
    #[arg(long, default_value_t = 1e-4, value_parser = positive)]
    step: f64,
    /// Setpoint step height [um]
    #[arg(long, default_value_t = 10.0)]
    setpoint: f64,
    /// Output folder: sweep.md and sweep.csv (every number in full)
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

fn range(v: &[f64]) -> SweepRange {
    SweepRange {
        low: v[0],
        high: *v.last().expect("clap gives one or two values"),
    }
}

pub fn run(args: Args) -> Result<()> {
    let study = StudySpec {
        stop_time_s: args.stop_time,
        step_s: args.step,
        setpoint_um: args.setpoint,
        limit_current_a: args.limit_current,
        ..Default::default()
    };
    check_experiment(&study.experiment())?;
    let scenario = study.scenario().map_err(|e| usage(e.to_string()))?;
    let spec = SweepSpec {
        kp: range(&args.kp),
        ki: range(&args.ki),
        kd: range(&args.kd),
        g1_gain: range(&args.g1_gain),
        g2_gain: range(&args.g2_gain),
        sampling: match args.monte_carlo {
            Some(samples) => Sampling::MonteCarlo {
                samples,
                seed: args.seed,
            },
            None => Sampling::Grid {
                points_per_axis: args.grid,
            },
        },
    };
    let points = spec.points().map_err(|e| usage(e.to_string()))?;
    writable_folder("--out", &args.out)?;
    let rows = sweep::sweep(&scenario, &points);
    let md = sweep::sweep_markdown(&scenario, &rows);
    write_file(&args.out.join("sweep.md"), &md)?;
    write_file(&args.out.join("sweep.csv"), sweep::sweep_csv(&rows))?;
    println!("{md}");
    println!("wrote {}/sweep.md and sweep.csv", args.out.display());
    Ok(())
}
