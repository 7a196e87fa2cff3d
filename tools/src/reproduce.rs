//! Table 4 and Figure 12 of the paper, through co-simulation of the two FMUs.

use crate::importer::Fmu;
use crate::master::{gains, ClosedLoop, Recording};
use crate::plot::{decimate, line_plot, LinePlot, Series};
use anyhow::{Context, Result};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::paper::{Table4Row, TABLE4};
use mrf_models::StepMetrics;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One reproduced row: the paper's figures and ours.
#[derive(Debug, Clone)]
pub struct Table4Result {
    pub row: Table4Row,
    pub metrics: StepMetrics,
    pub recording: Recording,
}

/// Runs the four gain sets of Table 4 through the FMUs.
pub fn run_table4(
    plant: &Fmu,
    controller: &Fmu,
    experiment: &StepExperiment,
) -> Result<Vec<Table4Result>> {
    let mut closed_loop = ClosedLoop::new(plant, controller, false)?;
    TABLE4
        .iter()
        .map(|row| {
            let recording = closed_loop.run(experiment, &[], &gains(row.kp, row.ki, row.kd))?;
            let y = recording.column("rotor_y").context("no rotor_y")?;
            let metrics = StepMetrics::from_response(
                &recording.time_s,
                y,
                experiment.setpoint_um,
                experiment.step_time_s,
            );
            Ok(Table4Result {
                row: *row,
                metrics,
                recording,
            })
        })
        .collect()
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "n/a".into(), |v| format!("{v:.digits$}"))
}

/// The markdown table printed and written by `reproduce`.
pub fn markdown(results: &[Table4Result], experiment: &StepExperiment) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 4 reproduced by co-simulation of MrfBearingPlant.fmu and IgwoPidController.fmu \
         ({} um step, {} s run, communication step {} s; paper values in brackets).\n",
        experiment.setpoint_um, experiment.stop_time_s, experiment.step_s
    );
    let _ = writeln!(
        s,
        "| Controller | Kp | Ki | Kd | tr 10-90 % (s) | Mp (%) | ts 2 % (s) | ITAE (um s^2) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in results {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} [{}] | {:.2} [{}] | {} [{}] | {:.4} |",
            r.row.controller,
            r.row.kp,
            r.row.ki,
            r.row.kd,
            fmt_opt(m.rise_time_s, 4),
            r.row.paper_rise_time_s,
            m.overshoot_percent,
            r.row.paper_overshoot_percent,
            fmt_opt(m.settling_time_s, 3),
            r.row.paper_settling_time_s,
            m.itae
        );
    }
    s
}

/// The CSV beside it: one row per controller, ours next to the paper's.
pub fn csv(results: &[Table4Result]) -> String {
    let mut s = String::from(
        "controller,Kp,Ki,Kd,rise_time_s,paper_rise_time_s,overshoot_percent,paper_overshoot_percent,settling_time_s,paper_settling_time_s,itae_um_s2\n",
    );
    for r in results {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.row.controller,
            r.row.kp,
            r.row.ki,
            r.row.kd,
            fmt_opt(m.rise_time_s, 6),
            r.row.paper_rise_time_s,
            m.overshoot_percent,
            r.row.paper_overshoot_percent,
            fmt_opt(m.settling_time_s, 6),
            r.row.paper_settling_time_s,
            m.itae
        );
    }
    s
}

/// Figure 12: the four step responses.
pub fn plot_figure12(
    results: &[Table4Result],
    experiment: &StepExperiment,
    path: &Path,
) -> Result<()> {
    let series: Vec<Series> = results
        .iter()
        .map(|r| Series {
            label: r.row.controller.to_string(),
            points: decimate(
                &r.recording.time_s,
                r.recording.column("rotor_y").unwrap_or(&[]),
                2500,
            ),
        })
        .collect();
    let peak = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(experiment.setpoint_um, f64::max);
    // The whole run over which Table 4's metrics are taken: its tail shows
    // that every loop holds the setpoint.
    let setpoint_label = format!("setpoint ({} µm)", experiment.setpoint_um);
    line_plot(
        path,
        &LinePlot {
            title: "Step response of the rotor Y displacement (paper Figure 12)",
            x_label: "time (s)",
            y_label: "rotor_y (µm)",
            x_range: (0.0, experiment.stop_time_s),
            y_range: (0.0, peak * 1.1),
            reference: Some((experiment.setpoint_um, &setpoint_label)),
            ..Default::default()
        },
        &series,
    )
}

/// Writes table4.md, table4.csv, figure12.png and one trajectory CSV per
/// controller into `out_dir`; returns the markdown table.
pub fn write_outputs(
    results: &[Table4Result],
    experiment: &StepExperiment,
    out_dir: &Path,
) -> Result<(String, Vec<PathBuf>)> {
    std::fs::create_dir_all(out_dir)?;
    let md = markdown(results, experiment);
    let mut written = vec![
        out_dir.join("table4.md"),
        out_dir.join("table4.csv"),
        out_dir.join("figure12.png"),
    ];
    std::fs::write(&written[0], &md)?;
    std::fs::write(&written[1], csv(results))?;
    plot_figure12(results, experiment, &written[2])?;
    for r in results {
        let p = out_dir.join(format!(
            "step_{}.csv",
            r.row.controller.to_lowercase().replace('-', "_")
        ));
        r.recording.write_csv(&p)?;
        written.push(p);
    }
    Ok((md, written))
}
