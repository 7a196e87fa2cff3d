//! What several commands share: the FMU folder, a bearing's arguments, the
//! parsers of NAME=VALUE and of positive numbers, the choices as enums.

use super::prelude::*;

/// The film's cavitation model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Cavitation {
    /// Swift-Stieber: p >= 0 with flow continuity
    Reynolds,
    /// Solve, then clip negative pressures
    HalfSommerfeld,
}

/// How the ITAE is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BackendChoice {
    /// Through the FMUs' C API
    Fmu,
    /// The same model code called directly
    InProcess,
}

impl std::fmt::Display for BackendChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(
            self.to_possible_value()
                .expect("no skipped variant")
                .get_name(),
        )
    }
}

/// What sets the orbit going.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExcitationChoice {
    /// The journals start at rest at the bearing centres
    Release,
    /// Start in equilibrium with --unbalance on the disk
    Unbalance,
}

/// The order of the calls at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CouplingChoice {
    /// Every output read, then every input set, then both step: the plant
    /// gets the current the controller computed one step before
    Jacobi,
    /// The controller steps first, the plant then steps with its new
    /// current: no delay
    GaussSeidel,
    /// The plant steps first, the controller then steps with its new
    /// output: no delay, the controller's first sample at t_1
    GaussSeidelPlantFirst,
}

impl From<CouplingChoice> for mrf_tools::master::Coupling {
    fn from(choice: CouplingChoice) -> Self {
        match choice {
            CouplingChoice::Jacobi => Self::Jacobi,
            CouplingChoice::GaussSeidel => Self::GaussSeidel,
            CouplingChoice::GaussSeidelPlantFirst => Self::GaussSeidelPlantFirst,
        }
    }
}

/// Which FMI interface a master drives the FMUs through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InterfaceChoice {
    /// Co-Simulation: the sampled loop, each FMU steps itself (the paper's
    /// Table 4 to the bit)
    CoSimulation,
    /// Model Exchange: the continuous loop, both FMUs' states integrated
    /// together by an adaptive Dormand-Prince solver
    ModelExchange,
}

/// What `--log` echoes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogChoice {
    /// Warnings, discards and errors
    Warnings,
    /// Everything, a trace of every call
    All,
}

/// The optimizers of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OptimizerChoice {
    Ga,
    Pso,
    Gwo,
    Igwo,
    /// IGWO with eqs. 30 and 31 as printed
    IgwoLiteral,
}

impl OptimizerChoice {
    pub fn build(self) -> Box<dyn Optimizer> {
        studies::optimizer_by_name(
            self.to_possible_value()
                .expect("no skipped variant")
                .get_name(),
        )
        .expect("every choice names an optimizer")
    }
}

#[derive(Args, Clone)]
pub struct FmuArgs {
    /// Folder holding MrfBearingPlant.fmu and IgwoPidController.fmu [default: target/fmu]
    #[arg(long)]
    pub fmu_dir: Option<PathBuf>,
}

impl FmuArgs {
    pub fn dir(&self) -> PathBuf {
        self.fmu_dir.clone().unwrap_or_else(bundle::default_fmu_dir)
    }

    pub fn load(&self) -> Result<(Fmu, Fmu)> {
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

/// Geometry, fluid, speed and solver of one bearing; what is not given
/// comes from the command's bearing (Table 1, or Figure 9's for load-curve).
#[derive(Args, Clone)]
pub struct BearingArgs {
    /// Journal diameter [mm] [default: 60, load-curve 50]
    #[arg(long, value_parser = positive)]
    pub diameter_mm: Option<f64>,
    /// Bearing length [mm] [default: 60, load-curve 50]
    #[arg(long, value_parser = positive)]
    pub length_mm: Option<f64>,
    /// Radial clearance [mm] [default: 0.1]
    #[arg(long, value_parser = positive)]
    pub clearance_mm: Option<f64>,
    /// MRF viscosity without field [Pa s] [default: 0.11, load-curve 0.042]
    #[arg(long, value_parser = positive)]
    pub viscosity: Option<f64>,
    /// Journal speed [rpm]
    #[arg(long, default_value_t = 200.0, value_parser = positive)]
    pub speed_rpm: f64,
    /// Cavitation model of the film
    #[arg(long, value_enum, value_parser = one_of::<Cavitation>(), default_value_t = Cavitation::Reynolds)]
    pub cavitation: Cavitation,
    /// Film grid nodes around the journal
    #[arg(long, default_value_t = 120)]
    pub n_theta: usize,
    /// Film grid nodes along the journal
    #[arg(long, default_value_t = 21)]
    pub n_z: usize,
}

impl BearingArgs {
    pub fn bearing(
        &self,
        defaults: mrf_bearing::coefficients::Bearing,
    ) -> mrf_bearing::coefficients::Bearing {
        mrf_bearing::coefficients::Bearing {
            diameter_m: self.diameter_mm.map_or(defaults.diameter_m, |v| v * 1e-3),
            length_m: self.length_mm.map_or(defaults.length_m, |v| v * 1e-3),
            radial_clearance_m: self
                .clearance_mm
                .map_or(defaults.radial_clearance_m, |v| v * 1e-3),
            viscosity_pa_s: self.viscosity.unwrap_or(defaults.viscosity_pa_s),
        }
    }

    pub fn options(&self) -> mrf_bearing::reynolds::SolverOptions {
        mrf_bearing::reynolds::SolverOptions {
            n_theta: self.n_theta,
            n_z: self.n_z,
            cavitation: match self.cavitation {
                Cavitation::Reynolds => mrf_bearing::reynolds::Cavitation::Reynolds,
                Cavitation::HalfSommerfeld => mrf_bearing::reynolds::Cavitation::HalfSommerfeld,
            },
            ..Default::default()
        }
    }
}

pub use fmu_check::cli::usage::parse_assignment;

/// A finite number above zero (steps, times).
pub fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        Ok(_) => Err("must be a positive number".into()),
        Err(_) => Err(format!("{s:?} is not a number")),
    }
}

/// Any finite number (gains, currents, loads): NaN and infinities are refused here, by the
/// option's name, before any work.
pub fn finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err("must be a finite number".into()),
        Err(_) => Err(format!("{s:?} is not a number")),
    }
}

/// A value of the choice `E`, refused in one line that names the option and
/// the values (clap's own refusal puts them on lines of their own): use as
/// `value_parser = one_of::<E>()` beside `value_enum`.
pub fn one_of<E: ValueEnum + Clone + Send + Sync + 'static>(
) -> OneLine<clap::builder::EnumValueParser<E>> {
    OneLine(clap::builder::EnumValueParser::new())
}

/// One of `names`, refused in one line as with [`one_of`].
pub fn one_of_names(names: &[&'static str]) -> OneLine<clap::builder::PossibleValuesParser> {
    OneLine(clap::builder::PossibleValuesParser::new(names))
}

/// A value parser of a few values whose refusal is one line.
#[derive(Clone)]
pub struct OneLine<P>(P);

impl<P: clap::builder::TypedValueParser> clap::builder::TypedValueParser for OneLine<P> {
    type Value = P::Value;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<P::Value, clap::Error> {
        self.0.parse_ref(cmd, arg, value).map_err(|_| {
            let names: Vec<String> = self
                .possible_values()
                .into_iter()
                .flatten()
                .filter(|p| !p.is_hide_set())
                .map(|p| p.get_name().to_owned())
                .collect();
            // As clap names the option in its other refusals.
            let option = arg.map_or(String::new(), |arg| format!(" for '{arg}'"));
            clap::Error::raw(
                clap::error::ErrorKind::InvalidValue,
                format!(
                    "invalid value '{}'{option}: one of {}\n",
                    value.to_string_lossy(),
                    names.join(", ")
                ),
            )
            .with_cmd(cmd)
        })
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        self.0.possible_values()
    }
}

/// Whether `help` was asked for among NAME=VALUE parameters: then the FMU's
/// settable variables are printed.
pub fn wants_help(parameters: &[(String, String)]) -> bool {
    parameters.iter().any(|(name, _)| name == "help")
}

/// The folder of the FMI 3.0 FMUs that go with the FMI 2.0 folder `dir`
/// (given by `option`): `<dir>3` beside it, as target/fmu3 is beside
/// target/fmu.
pub fn fmi3_folder_beside(option: &str, dir: &Path) -> Result<PathBuf> {
    let Some(name) = dir.file_name() else {
        return Err(usage(format!(
            "{option} {}: names no folder to put the FMI 3.0 FMUs beside (as <folder>3); give --out3 too",
            dir.display()
        )));
    };
    let mut name = name.to_owned();
    name.push("3");
    Ok(dir.with_file_name(name))
}

pub fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "not reached".into(), |v| format!("{v:.4} s"))
}

pub fn print_bundle((fmus, kind): (Vec<PathBuf>, bundle::BuildKind)) {
    let built = match kind {
        bundle::BuildKind::Portable => "portable: for glibc 2.17 and newer".to_owned(),
        bundle::BuildKind::Native => format!(
            "NOT portable: for this machine's glibc {} and newer only",
            bundle::running_glibc_version()
        ),
    };
    for p in fmus {
        println!("wrote {} ({built})", p.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmi3_folder_is_the_fmi2_folder_with_a_3_beside_it() {
        let beside = |d: &str| fmi3_folder_beside("--out", Path::new(d)).map_err(|e| e.to_string());
        assert_eq!(beside("target/fmu"), Ok(PathBuf::from("target/fmu3")));
        assert_eq!(beside("out/fmus/"), Ok(PathBuf::from("out/fmus3")));
        assert_eq!(beside("/tmp/x"), Ok(PathBuf::from("/tmp/x3")));
        let refused = beside("..").unwrap_err();
        assert!(
            refused.contains("--out ..") && refused.contains("--out3"),
            "{refused}"
        );
    }
}
