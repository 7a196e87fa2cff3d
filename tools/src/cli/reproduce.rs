//! `mrf-tools reproduce`.

use super::prelude::*;

/// Bundle the FMUs, then reproduce the paper: Table 4 and Figure 12 by
/// co-simulation, Table 3 and Figure 7 (benchmark functions), and Table 4
/// again by tuning with GA, PSO, GWO and IGWO.
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub fmus: FmuArgs,
    /// Output folder
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Use the FMUs already in --fmu-dir instead of building them
    #[arg(long)]
    pub no_bundle: bool,
    /// Seeds of the tuning study (0 skips it)
    #[arg(long, default_value_t = 10)]
    pub tuning_seeds: usize,
    /// Seeds of the benchmark-function study (0 skips it)
    #[arg(long, default_value_t = 30)]
    pub function_seeds: usize,
}

pub fn run(
    Args {
        fmus,
        out,
        no_bundle,
        tuning_seeds,
        function_seeds,
    }: Args,
) -> Result<()> {
    writable_folder("--out", &out)?;
    // FMI 2.0 into --fmu-dir, FMI 3.0 beside it (target/fmu3), as `bundle` does.
    let bundle_into = if no_bundle {
        None
    } else {
        let dirs = (fmus.dir(), fmi3_folder_beside("--fmu-dir", &fmus.dir())?);
        writable_folder("--fmu-dir", &dirs.0)?;
        writable_folder("--fmu-dir", &dirs.1)?;
        Some(dirs)
    };
    let phases = 4 + usize::from(function_seeds > 0) + usize::from(tuning_seeds > 0);
    // Each phase's wall time, so the times a user reads come from this run.
    let mut clock = PhaseClock::new(phases);
    clock.next("building the two FMUs (cargo) and bundling each as FMI 2.0 and FMI 3.0, and the example FMUs");
    if let Some((dir2, dir3)) = &bundle_into {
        let targets = [
            (bundle::FmiVersion::Two, dir2.as_path()),
            (bundle::FmiVersion::Three, dir3.as_path()),
        ];
        print_bundle(bundle::build_and_bundle_versions(&targets, false)?);
        // The toolkit's examples (the Reference FMUs' models) beside them,
        // as `bundle --examples` builds them.
        print_bundle(bundle::build_and_bundle_examples(
            &bundle::default_examples_dir(),
            &[bundle::FmiVersion::Two, bundle::FmiVersion::Three],
        )?);
    } else {
        announce("  --no-bundle: using the FMUs already there");
    }
    let (plant, controller) = fmus.load()?;
    let experiment = StepExperiment::default();
    clock.next(&format!(
        "Table 4 and Figure 12: 4 closed loops of the two FMUs, {} s at h = {} s ({} steps each)",
        experiment.stop_time_s,
        experiment.step_s,
        (experiment.stop_time_s / experiment.step_s).round()
    ));
    let results = reproduce::run_table4(&plant, &controller, &experiment)?;
    let (md, written) = reproduce::write_outputs(&results, &experiment, &out)?;
    println!("\n{md}");
    for p in written {
        println!("wrote {}", p.display());
    }
    let options = mrf_bearing::reynolds::SolverOptions {
        n_theta: 120,
        n_z: 21,
        ..Default::default()
    };
    clock.next("Figure 9 and the bearing against current (Reynolds equation on 120 x 21 nodes)");
    mrf_tools::bearing_study::write_figure9(&out, &options)?;
    let table = mrf_tools::bearing_study::current_table_markdown(
        &mrf_tools::bearing_study::current_table(&options)?,
    );
    write_file(&out.join("bearing_vs_current.md"), &table)?;
    println!(
        "{table}\nwrote {}/figure9.csv, figure9.png, bearing_vs_current.md",
        out.display()
    );
    clock.next("Figure 10: 6 nonlinear rotor orbits (0, 1, 2 A; released and unbalanced), films re-solved every 1e-4 s");
    figure10(&out)?;
    if function_seeds > 0 {
        clock.next("Table 3 and Figure 7: the optimizers on the benchmark functions");
        super::functions::functions_study(function_seeds, Budget::BENCHMARK, &out)?;
    }
    if tuning_seeds > 0 {
        clock.next("Table 4 by tuning: every optimizer on the in-process closed loop");
        let args = ObjectiveArgs {
            fmus,
            backend: BackendChoice::InProcess,
            kp_bounds: <[f64; 2]>::from(GainBounds::PAPER.kp).to_vec(),
            ki_bounds: <[f64; 2]>::from(GainBounds::PAPER.ki).to_vec(),
            kd_bounds: <[f64; 2]>::from(GainBounds::PAPER.kd).to_vec(),
            limit_current: None,
            robust: None,
            stop_time: 5.0,
            step: 1e-4,
            setpoint: 10.0,
            plant_params: Vec::new(),
        };
        super::tune_study::tune_study(&args, tuning_seeds, Budget::PID, &out, "table4_tuned")?;
    }
    clock.finish();
    Ok(())
}

/// Announces the phases of `reproduce` as `[k/n] what` and, as each ends,
/// its wall time; `finish` ends the last and prints the whole run's. The
/// times a user reads (README, docs/setup.md) come from this run, not a page.
struct PhaseClock<W: std::io::Write = std::io::Stderr> {
    out: W,
    phases: usize,
    phase: usize,
    run_start: std::time::Instant,
    phase_start: std::time::Instant,
}

impl PhaseClock {
    fn new(phases: usize) -> Self {
        Self::to(std::io::stderr(), phases)
    }
}

impl<W: std::io::Write> PhaseClock<W> {
    fn to(out: W, phases: usize) -> Self {
        let now = std::time::Instant::now();
        Self {
            out,
            phases,
            phase: 0,
            run_start: now,
            phase_start: now,
        }
    }

    fn say(&mut self, line: &str) {
        // Progress only: a closed stderr must not end the run.
        let _ = writeln!(self.out, "{line}");
    }

    fn end_phase(&mut self) {
        if self.phase > 0 {
            let seconds = self.phase_start.elapsed().as_secs_f64();
            let line = format!("[{}/{}] took {seconds:.1} s", self.phase, self.phases);
            self.say(&line);
        }
    }

    fn next(&mut self, what: &str) {
        self.end_phase();
        self.phase += 1;
        self.phase_start = std::time::Instant::now();
        let line = format!("\n[{}/{}] {what}", self.phase, self.phases);
        self.say(&line);
    }

    fn finish(mut self) -> W {
        self.end_phase();
        let line = format!(
            "reproduce: done in {:.1} s",
            self.run_start.elapsed().as_secs_f64()
        );
        self.say(&line);
        self.out
    }
}

/// Figure 10 on the defaults: the released rotor and the unbalance orbit
/// for 0, 1 and 2 A (see `mrf_tools::orbit_study`).
pub fn figure10(out: &Path) -> Result<()> {
    use mrf_tools::orbit_study::{orbits_for_currents, write_orbits, Excitation};
    let system = mrf_bearing::rotor::RotorSystem::paper();
    let mut md = String::from("# Figure 10: shaft-centre orbits (rigid rotor of Table 2 on two Table 1 bearings, 200 rpm, W = 1000 N)\n\n");
    for (excitation, stem, duration) in [
        (Excitation::Release, "figure10", 0.6),
        (
            Excitation::Unbalance {
                unbalance_kg_m: mrf_bearing::rotor::ISO_G2_5_UNBALANCE_KG_M,
            },
            "figure10_unbalance",
            1.0,
        ),
    ] {
        let orbits = orbits_for_currents(&system, &[0.0, 1.0, 2.0], excitation, duration, 1e-4)?;
        md.push_str(&write_orbits(out, stem, &orbits, excitation, duration)?);
        md.push('\n');
    }
    write_file(&out.join("figure10.md"), &md)?;
    println!(
        "{md}wrote {0}/figure10.csv, figure10.png, figure10_unbalance.csv, figure10_unbalance.png, figure10.md",
        out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::PhaseClock;

    #[test]
    fn each_phase_is_announced_and_timed_and_so_is_the_run() {
        let mut clock = PhaseClock::to(Vec::new(), 2);
        clock.next("building");
        clock.next("Table 4");
        let printed = String::from_utf8(clock.finish()).unwrap();
        let lines: Vec<&str> = printed.lines().filter(|l| !l.is_empty()).collect();
        assert_eq!(lines.len(), 5, "{printed}");
        assert_eq!(lines[0], "[1/2] building");
        assert!(
            lines[1].starts_with("[1/2] took ") && lines[1].ends_with(" s"),
            "{printed}"
        );
        assert_eq!(lines[2], "[2/2] Table 4");
        assert!(lines[3].starts_with("[2/2] took "), "{printed}");
        assert!(lines[4].starts_with("reproduce: done in "), "{printed}");
    }
}
