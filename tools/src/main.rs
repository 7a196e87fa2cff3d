use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use mrf_models::closed_loop::StepExperiment;
use mrf_models::StepMetrics;
use mrf_tools::{bench, bundle, importer::Fmu, master, reproduce};
use std::path::PathBuf;

/// Tools of the active MRF journal bearing with IGWO-PID control: build the
/// FMI 2.0 FMUs, co-simulate them, reproduce the paper.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the plant and controller cdylibs (release) and pack them into
    /// <modelIdentifier>.fmu files.
    Bundle {
        /// Output folder [default: target/fmu]
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Co-simulate the closed loop of the two FMUs through their C API and
    /// print tr, Mp, ts and ITAE.
    Simulate(SimulateArgs),
    /// Bundle the FMUs, then reproduce the paper's Table 4 and Figure 12 by
    /// co-simulation (writes table4.md, table4.csv, figure12.png).
    Reproduce {
        #[command(flatten)]
        fmus: FmuArgs,
        /// Output folder
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Use the FMUs already in --fmu-dir instead of building them
        #[arg(long)]
        no_bundle: bool,
    },
    /// Time fmi2DoStep of each FMU and the 5 s closed loop through the C API.
    Bench {
        #[command(flatten)]
        fmus: FmuArgs,
        /// Repetitions (the median is reported)
        #[arg(long, default_value_t = 5)]
        repeats: usize,
    },
}

#[derive(Args)]
struct FmuArgs {
    /// Folder holding MrfBearingPlant.fmu and IgwoPidController.fmu [default: target/fmu]
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
}

impl FmuArgs {
    fn dir(&self) -> PathBuf {
        self.fmu_dir.clone().unwrap_or_else(bundle::default_fmu_dir)
    }

    fn load(&self) -> Result<(Fmu, Fmu)> {
        let (p, c) = bundle::fmu_paths(&self.dir());
        if !p.exists() || !c.exists() {
            bail!(
                "{} or {} is missing: run `mrf-tools bundle` first",
                p.display(),
                c.display()
            );
        }
        Ok((Fmu::load(&p)?, Fmu::load(&c)?))
    }
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    fmus: FmuArgs,
    /// Setpoint step height [um]
    #[arg(long, default_value_t = 10.0)]
    setpoint: f64,
    /// Time of the setpoint step [s]
    #[arg(long, default_value_t = 0.0)]
    step_time: f64,
    /// Stop time [s]
    #[arg(long, default_value_t = 5.0)]
    stop_time: f64,
    /// Communication step [s]
    #[arg(long, default_value_t = 1e-4)]
    step: f64,
    /// Controller gains (default: the FMU's, the paper's IGWO row)
    #[arg(long)]
    kp: Option<f64>,
    #[arg(long)]
    ki: Option<f64>,
    #[arg(long)]
    kd: Option<f64>,
    /// Any other controller parameter, NAME=VALUE (repeatable)
    #[arg(long = "controller-param", value_parser = parse_assignment)]
    controller_params: Vec<(String, String)>,
    /// Any plant parameter, NAME=VALUE (repeatable), e.g. G1.num.s1=1300
    #[arg(long = "plant-param", value_parser = parse_assignment)]
    plant_params: Vec<(String, String)>,
    /// CSV of time and every output (fmpy's layout)
    #[arg(long, default_value = "out/simulate.csv")]
    output: PathBuf,
    /// Echo the FMUs' log messages to stderr
    #[arg(long)]
    log: bool,
}

fn parse_assignment(s: &str) -> Result<(String, String), String> {
    s.split_once('=')
        .map(|(a, b)| (a.trim().to_owned(), b.trim().to_owned()))
        .filter(|(a, b)| !a.is_empty() && !b.is_empty())
        .ok_or_else(|| format!("{s:?} is not NAME=VALUE"))
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "not reached".into(), |v| format!("{v:.4} s"))
}

fn simulate(args: SimulateArgs) -> Result<()> {
    if !(args.step > 0.0
        && args.stop_time > 0.0
        && args.step.is_finite()
        && args.stop_time.is_finite())
    {
        bail!(
            "--step and --stop-time must be positive (got {} and {})",
            args.step,
            args.stop_time
        );
    }
    let (plant, controller) = args.fmus.load()?;
    let experiment = StepExperiment {
        setpoint_um: args.setpoint,
        step_time_s: args.step_time,
        stop_time_s: args.stop_time,
        step_s: args.step,
    };
    let mut controller_params = Vec::new();
    for (name, v) in [("Kp", args.kp), ("Ki", args.ki), ("Kd", args.kd)] {
        if let Some(v) = v {
            controller_params.push((name.to_owned(), v.to_string()));
        }
    }
    controller_params.extend(args.controller_params);
    let rec = master::ClosedLoop::new(&plant, &controller, args.log)?.run(
        &experiment,
        &args.plant_params,
        &controller_params,
    )?;
    rec.write_csv(&args.output)?;
    let y = rec.column("rotor_y").context("no rotor_y")?;
    let m = StepMetrics::from_response(
        &rec.time_s,
        y,
        experiment.setpoint_um,
        experiment.step_time_s,
    );
    println!(
        "wrote {} ({} samples)",
        args.output.display(),
        rec.time_s.len()
    );
    println!("rise time 10-90 %  tr   = {}", fmt_opt(m.rise_time_s));
    println!("overshoot          Mp   = {:.2} %", m.overshoot_percent);
    println!("settling time 2 %  ts   = {}", fmt_opt(m.settling_time_s));
    println!("ITAE (eq. 32)      ITAE = {:.6} um s^2", m.itae);
    Ok(())
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Bundle { out } => {
            let out = out.unwrap_or_else(bundle::default_fmu_dir);
            for p in bundle::build_and_bundle(&out)? {
                println!("wrote {}", p.display());
            }
        }
        Command::Simulate(args) => simulate(args)?,
        Command::Reproduce {
            fmus,
            out,
            no_bundle,
        } => {
            if !no_bundle {
                for p in bundle::build_and_bundle(&fmus.dir())? {
                    println!("wrote {}", p.display());
                }
            }
            let (plant, controller) = fmus.load()?;
            let experiment = StepExperiment::default();
            let results = reproduce::run_table4(&plant, &controller, &experiment)?;
            let (md, written) = reproduce::write_outputs(&results, &experiment, &out)?;
            println!("\n{md}");
            for p in written {
                println!("wrote {}", p.display());
            }
        }
        Command::Bench { fmus, repeats } => {
            let (plant, controller) = fmus.load()?;
            let r = bench::run(&plant, &controller, repeats.max(1))?;
            println!(
                "fmi2DoStep, MrfBearingPlant (h = 1e-4 s):     {:8.1} ns/step",
                r.plant_ns_per_step
            );
            println!(
                "fmi2DoStep, IgwoPidController (h = 1e-4 s):   {:8.1} ns/step",
                r.controller_ns_per_step
            );
            println!(
                "closed loop 5 s at h = 1e-4 s, C API:         {:8.2} ms",
                r.closed_loop_fmu_s * 1e3
            );
            println!(
                "closed loop 5 s at h = 1e-4 s, in-process:    {:8.2} ms",
                r.closed_loop_in_process_s * 1e3
            );
        }
    }
    Ok(())
}
