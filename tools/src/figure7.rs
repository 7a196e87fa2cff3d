//! Figure 7 of the paper: convergence on the benchmark functions, as the
//! median over the seeds of the best value so far between its quartiles.

use crate::plot::{line_plot, Band, LinePlot, Series};
use crate::studies::FunctionResult;
use anyhow::Result;
use mrf_optim::OptimizationResult;
use std::path::Path;

/// The lower quartile, median and upper quartile of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartiles {
    pub q25: f64,
    pub median: f64,
    pub q75: f64,
}

/// The `p` quantile (0 <= p <= 1) of sorted values, linearly interpolated
/// between order statistics at rank p (n - 1) (Hyndman and Fan's type 7,
/// numpy's and R's default); the median of an even count is the mean of the
/// middle two, as in [`summary`].
fn quantile_of_sorted(sorted: &[f64], p: f64) -> f64 {
    let rank = p * (sorted.len() - 1) as f64;
    let (below, frac) = (rank.floor() as usize, rank.fract());
    match sorted.get(below + 1) {
        Some(next) if frac > 0.0 => sorted[below] + frac * (next - sorted[below]),
        _ => sorted[below],
    }
}

/// The quartiles of a non-empty sample.
pub fn quartiles(values: &[f64]) -> Quartiles {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    Quartiles {
        q25: quantile_of_sorted(&sorted, 0.25),
        median: quantile_of_sorted(&sorted, 0.5),
        q75: quantile_of_sorted(&sorted, 0.75),
    }
}

/// The quartiles over the runs of the best value so far, at each iteration.
pub fn history_quartiles(runs: &[OptimizationResult]) -> Vec<Quartiles> {
    let n = runs.first().map_or(0, |r| r.history.len());
    (0..n)
        .map(|k| quartiles(&runs.iter().map(|r| r.history[k]).collect::<Vec<_>>()))
        .collect()
}

/// log10 of a positive value; None for 0 (the Step function reaches it), which
/// a log axis cannot show.
fn log10_positive(v: f64) -> Option<f64> {
    (v > 0.0).then(|| v.log10())
}

/// One optimizer's Figure 7 curve: log10 of the median against iteration, as
/// far as the median is positive, and the label (which says where it reaches 0).
fn median_curve(r: &FunctionResult) -> Series {
    let points: Vec<(f64, f64)> = r
        .history
        .iter()
        .enumerate()
        .map_while(|(k, q)| log10_positive(q.median).map(|y| ((k + 1) as f64, y)))
        .collect();
    let label = if points.len() < r.history.len() {
        format!(
            "{} (median 0 from iteration {})",
            r.optimizer,
            points.len() + 1
        )
    } else {
        r.optimizer.clone()
    };
    Series { label, points }
}

/// The interquartile band of series `index` in log10, from `floor` up (a
/// lower quartile of 0 is drawn down to the floor).
fn quartile_band(index: usize, r: &FunctionResult, floor: f64) -> Band {
    let points = r
        .history
        .iter()
        .enumerate()
        .filter_map(|(k, q)| {
            let upper = log10_positive(q.q75)?;
            let lower = log10_positive(q.q25).map_or(floor, |v| v.max(floor));
            Some(((k + 1) as f64, lower, upper))
        })
        .collect();
    Band {
        series: index,
        points,
    }
}

/// Figure 7: the median over the seeds of the best value so far (log10)
/// against iteration, shaded between the quartiles, one PNG per problem.
/// (The mean is not shown: one seed stuck in a local minimum moves it by
/// orders of magnitude.)
pub fn plot_figure7(results: &[FunctionResult], out_dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    let mut written = Vec::new();
    let mut problems: Vec<&str> = Vec::new();
    for r in results {
        if !problems.contains(&r.problem.as_str()) {
            problems.push(&r.problem);
        }
    }
    for p in problems {
        let rows: Vec<&FunctionResult> = results.iter().filter(|r| r.problem == p).collect();
        let series: Vec<Series> = rows.iter().map(|r| median_curve(r)).collect();
        let logs = rows
            .iter()
            .flat_map(|r| r.history.iter())
            .flat_map(|q| [q.q25, q.median, q.q75])
            .filter_map(log10_positive);
        let (lo, hi) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        // A decade, or 4 % of the span (Sphere spans 180 decades), each side.
        let pad = (0.04 * (hi - lo)).max(1.0);
        let y_range = (lo - pad, hi + pad);
        let bands: Vec<Band> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| quartile_band(i, r, y_range.0))
            .collect();
        let n = rows[0].history.len() as f64;
        let seeds = rows[0].finals.len();
        let source = if rows[0].shifted {
            "not in the paper"
        } else {
            "paper Figure 7"
        };
        let path = out_dir.join(format!(
            "figure7_{}.png",
            p.to_lowercase().replace([' ', '(', ')'], "_")
        ));
        line_plot(
            &path,
            &LinePlot {
                title: &format!(
                    "Convergence on {p}: median of {seeds} seeds, shaded 25-75 % ({source})"
                ),
                x_label: "iteration",
                y_label: "log10 best value so far",
                x_range: (1.0, n),
                y_range,
                x_integer: true,
                bands: &bands,
                ..Default::default()
            },
            &series,
        )?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrf_optim::functions::Function;
    use mrf_optim::stats::summary;

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        // By hand (type 7, as numpy.percentile): ranks 0.75, 1.5, 2.25 of 1, 2, 3, 4.
        let even = quartiles(&[4.0, 1.0, 3.0, 2.0]);
        assert_eq!(
            even,
            Quartiles {
                q25: 1.75,
                median: 2.5,
                q75: 3.25
            }
        );
        // Ranks 0.5, 1, 1.5 of 1, 3, 5.
        let odd = quartiles(&[5.0, 1.0, 3.0]);
        assert_eq!((odd.q25, odd.median, odd.q75), (2.0, 3.0, 4.0));
        assert_eq!(quartiles(&[7.0]).q25, 7.0);
        // Ranks 2.25, 4.5, 6.75 of 0, 0, 0, 1, 10, 100, 1000, 1e4, 1e5, 1e6.
        let skewed = [1e6, 0.0, 10.0, 0.0, 1e3, 1.0, 1e5, 0.0, 100.0, 1e4];
        let q = quartiles(&skewed);
        assert_eq!((q.q25, q.median, q.q75), (0.25, 55.0, 7750.0));
        // The median is Table 3's.
        assert_eq!(q.median, summary(&skewed).median);
    }

    fn run_with_history(history: &[f64]) -> OptimizationResult {
        OptimizationResult {
            best_x: vec![0.0],
            best_f: *history.last().unwrap(),
            history: history.to_vec(),
            evaluations: 0,
        }
    }

    #[test]
    fn figure7_draws_the_median_between_the_quartiles_and_stops_at_zero() {
        // Four seeds, three iterations; by hand: iteration 1 has 8, 9, 10, 1000
        // (quartiles 8.75, 9.5, 257.5: the mean, 256.75, would sit near the top).
        let runs: Vec<OptimizationResult> = [
            [8.0, 4.0, 0.0],
            [9.0, 2.0, 0.0],
            [10.0, 1.0, 0.0],
            [1000.0, 1000.0, 3.0],
        ]
        .iter()
        .map(|h| run_with_history(h))
        .collect();
        let history = history_quartiles(&runs);
        assert_eq!(history.len(), 3);
        assert_eq!(
            history[0],
            Quartiles {
                q25: 8.75,
                median: 9.5,
                q75: 257.5
            }
        );
        assert_eq!((history[2].median, history[2].q75), (0.0, 0.75));
        let r = FunctionResult {
            problem: "Step".into(),
            function: Function::Step,
            shifted: false,
            optimizer: "X".into(),
            summary: summary(&[0.0, 0.0, 0.0, 3.0]),
            finals: vec![0.0, 0.0, 0.0, 3.0],
            history,
        };
        let curve = median_curve(&r);
        assert_eq!(curve.points.len(), 2, "a log axis cannot show the median 0");
        assert_eq!(curve.label, "X (median 0 from iteration 3)");
        let band = quartile_band(0, &r, -5.0);
        // The third iteration: q25 = 0 is drawn down to the floor.
        assert_eq!(band.points[2], (3.0, -5.0, 0.75f64.log10()));
        for (&(x, lower, upper), &(cx, median)) in band.points.iter().zip(&curve.points) {
            assert_eq!(x, cx);
            assert!(
                lower <= median && median <= upper,
                "{lower} {median} {upper}"
            );
        }
    }
}
