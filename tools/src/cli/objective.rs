//! The ITAE objective's arguments, shared by tune, tune-study and exhaustive.

use super::prelude::*;

#[derive(Args, Clone)]
pub struct ObjectiveArgs {
    #[command(flatten)]
    pub fmus: FmuArgs,
    /// Evaluate the ITAE through the FMUs' C API or in-process (same model code)
    #[arg(long, value_enum, value_parser = one_of::<BackendChoice>(), default_value_t = BackendChoice::InProcess)]
    pub backend: BackendChoice,
    /// Bounds of Kp [A/um]
    #[arg(long, num_args = 2, default_values_t = <[f64; 2]>::from(GainBounds::PAPER.kp))]
    pub kp_bounds: Vec<f64>,
    /// Bounds of Ki [A/(um s)]
    #[arg(long, num_args = 2, default_values_t = <[f64; 2]>::from(GainBounds::PAPER.ki))]
    pub ki_bounds: Vec<f64>,
    /// Bounds of Kd [A s/um]
    #[arg(long, num_args = 2, default_values_t = <[f64; 2]>::from(GainBounds::PAPER.kd))]
    pub kd_bounds: Vec<f64>,
    /// Limit the coil current to +/- this many A (anti-windup on)
    #[arg(long)]
    pub limit_current: Option<f64>,
    /// Minimise the worst ITAE over the plant with G1 and G2 gains scaled by
    /// +/- this fraction (e.g. 0.3)
    #[arg(long)]
    pub robust: Option<f64>,
    /// Stop time of each run [s]
    #[arg(long, default_value_t = 5.0, value_parser = positive)]
    pub stop_time: f64,
    /// Communication step [s]
    #[arg(long, default_value_t = 1e-4, value_parser = positive)]
    pub step: f64,
    /// Setpoint step height [um]
    #[arg(long, default_value_t = 10.0)]
    pub setpoint: f64,
    /// A plant parameter, NAME=VALUE (repeatable; needs --backend fmu),
    /// e.g. model=linearized
    #[arg(long = "plant-param", value_parser = parse_assignment)]
    pub plant_params: Vec<(String, String)>,
}

impl ObjectiveArgs {
    /// The loop and the box as the in-process tasks take them (unchecked).
    pub fn spec(&self) -> StudySpec {
        let pair = |v: &[f64]| (v[0], v.get(1).copied().unwrap_or(f64::NAN));
        StudySpec {
            stop_time_s: self.stop_time,
            step_s: self.step,
            setpoint_um: self.setpoint,
            limit_current_a: self.limit_current,
            robust_spread: self.robust,
            kp_bounds: pair(&self.kp_bounds),
            ki_bounds: pair(&self.ki_bounds),
            kd_bounds: pair(&self.kd_bounds),
        }
    }

    /// The closed loop to tune on; every mistake is a [`UsageError`](fmu_check::cli::usage::UsageError).
    pub fn scenario(&self) -> Result<Scenario> {
        let spec = self.spec();
        check_experiment(&spec.experiment())?;
        let scenario = spec.scenario().map_err(|e| usage(e.to_string()))?;
        if !self.plant_params.is_empty() && self.backend != BackendChoice::Fmu {
            return Err(usage("--plant-param needs --backend fmu: the in-process plant is the identified transfer-function model"));
        }
        Ok(Scenario {
            plant_parameters: self.plant_params.clone(),
            ..scenario
        })
    }

    pub fn bounds(&self) -> Result<GainBounds> {
        self.spec().bounds().map_err(|e| usage(e.to_string()))
    }

    pub fn title(&self) -> String {
        self.spec().title(&self.backend.to_string())
    }
}

/// Prints the plant's settable variables when `--plant-param help` was given.
pub fn plant_help_asked(args: &ObjectiveArgs) -> Result<bool> {
    if !wants_help(&args.plant_params) {
        return Ok(false);
    }
    let (plant, _) = args.fmus.load()?;
    print!("{}", plant.description.settable_help());
    Ok(true)
}

/// Loads the FMUs when the FMU backend is asked for, and checks the
/// arguments against them: every mistake before any work.
pub fn load_for(args: &ObjectiveArgs) -> Result<Option<(Fmu, Fmu)>> {
    args.scenario()?;
    args.bounds()?;
    if args.backend != BackendChoice::Fmu {
        return Ok(None);
    }
    let (plant, controller) = args.fmus.load()?;
    check_parameters(
        &plant.description,
        &controller.description,
        &args.plant_params,
        None,
    )?;
    Ok(Some((plant, controller)))
}

pub fn objective<'a>(
    args: &ObjectiveArgs,
    fmus: &'a Option<(Fmu, Fmu)>,
) -> Result<ItaeObjective<'a>> {
    let backend = match fmus {
        Some((p, c)) => Backend::fmu(p, c),
        None => Backend::InProcess,
    };
    Ok(ItaeObjective::new(
        args.scenario()?,
        backend,
        args.bounds()?,
    ))
}

pub fn budget(population: usize, iterations: usize) -> Result<Budget> {
    if population < 4 {
        return Err(usage(format!(
            "--population {population}: must be at least 4"
        )));
    }
    if iterations < 1 {
        return Err(usage("--iterations 0: must be at least 1"));
    }
    Ok(Budget {
        population,
        iterations,
    })
}
