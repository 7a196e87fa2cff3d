//! The checks of a command line that clap cannot make, done before any
//! work: a mistake found here is a
//! [`UsageError`](fmu_check::cli::usage::UsageError), which `main` prints as
//! one line with exit status 2 (as clap's own), and nothing has been written.

use super::prelude::*;
use mrf_tools::importer::{ImportedDescription, TypedValue};

// The usage errors and the check of one NAME=VALUE are fmu-check's, which
// `check` shares: one type, so `main` knows a usage error of either.
pub use fmu_check::cli::usage::{check_assignment, usage};

/// A count that must be at least 1 (`--seeds`, `--grid`, `--monte-carlo`):
/// 0 would run nothing and write empty tables over real ones. `zero_would`
/// finishes "0 would ..." for the option, so that the message is the
/// command's own.
pub fn at_least_one(
    zero_would: &'static str,
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    move |s| match s.parse::<usize>() {
        Ok(0) => Err(format!("must be at least 1 (0 would {zero_would})")),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("{s:?} is not a whole number")),
    }
}

/// Fewer communication steps than this from the setpoint step to the stop
/// time cannot resolve tr, Mp and ts (`--step 10` at 5 s gave Mp 13627 %).
pub const MIN_STEPS_AFTER_SETPOINT: f64 = 10.0;

/// A step experiment a closed loop can be measured on: the setpoint step at
/// or after 0 s and before the stop time, and at least
/// [`MIN_STEPS_AFTER_SETPOINT`] communication steps after it.
pub fn check_experiment(experiment: &StepExperiment) -> Result<()> {
    let StepExperiment {
        step_time_s,
        stop_time_s,
        step_s,
        setpoint_um,
    } = *experiment;
    if !(0.0..stop_time_s).contains(&step_time_s) {
        return Err(usage(format!(
            "--step-time {step_time_s}: the setpoint step must come at 0 s or later and before \
             --stop-time {stop_time_s} s"
        )));
    }
    let span_s = stop_time_s - step_time_s;
    // A relative margin so that 0.001 s at 1e-4 s counts as 10 steps.
    if span_s / step_s < MIN_STEPS_AFTER_SETPOINT * (1.0 - 1e-9) {
        return Err(usage(format!(
            "--step {step_s}: longer than a tenth of the {} s from the setpoint step (--step-time \
             {step_time_s}) to --stop-time {stop_time_s}; tr, Mp and ts need at least \
             {MIN_STEPS_AFTER_SETPOINT} communication steps there: use --step {} or less",
            shown(span_s),
            shown(span_s / MIN_STEPS_AFTER_SETPOINT)
        )));
    }
    if !(setpoint_um.is_finite() && setpoint_um != 0.0) {
        return Err(usage(format!(
            "--setpoint {setpoint_um}: must be a non-zero number of um"
        )));
    }
    Ok(())
}

/// `x` to 6 significant digits, without trailing zeros (0.01, not
/// 0.009999999999999787).
pub fn shown(x: f64) -> String {
    format!("{x:.5e}").parse::<f64>().unwrap_or(x).to_string()
}

/// An output folder that can be written, made now so that a read-only or
/// file-valued `--out` is refused before the work and not after it.
pub fn writable_folder(option: &str, dir: &Path) -> Result<()> {
    let refuse = |e: std::io::Error| {
        usage(format!(
            "{option} {}: cannot write into this folder: {e}",
            dir.display()
        ))
    };
    std::fs::create_dir_all(dir).map_err(refuse)?;
    // Creating a file is the only sure test (permissions, read-only mounts, root).
    tempfile::Builder::new()
        .prefix(".mrf-tools-write-test")
        .tempfile_in(dir)
        .map_err(refuse)?;
    Ok(())
}

/// An output file whose folder can be written and which is not a folder.
pub fn writable_file(option: &str, file: &Path) -> Result<()> {
    if file.is_dir() {
        return Err(usage(format!(
            "{option} {}: is a folder; give a file name",
            file.display()
        )));
    }
    let parent = file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    writable_folder(option, parent)
}

/// Writes `contents` to `path`, the path in the error.
pub fn write_file(path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
    std::fs::write(path, contents).with_context(|| format!("cannot write {}", path.display()))
}

/// Checks `NAME=VALUE` of `--plant-param` and `--controller-param` against
/// both descriptions: a name of the other FMU is told where it belongs.
/// `controller_params` is `None` for a command without `--controller-param`.
pub fn check_parameters(
    plant: &ImportedDescription,
    controller: &ImportedDescription,
    plant_params: &[(String, String)],
    controller_params: Option<&[(String, String)]>,
) -> Result<()> {
    let controller_option = if controller_params.is_some() {
        "--controller-param"
    } else {
        ""
    };
    let (plant, controller) = (("--plant-param", plant), (controller_option, controller));
    let controller_params = controller_params.unwrap_or_default();
    for (own, other, params) in [
        (plant, controller, plant_params),
        (controller, plant, controller_params),
    ] {
        for (name, value) in params {
            if !own.1.variables.iter().any(|v| &v.name == name) {
                return Err(unknown_variable(own, &[other], name, value));
            }
            check_assignment(own, name, value)?;
            check_declared_value(own, name, value)?;
        }
    }
    Ok(())
}

/// What [`check_assignment`] lets through and the FMU would refuse only once
/// the run has begun: a Real that is not finite (NaN compares with no limit,
/// and neither FMU takes an infinity) and an enumeration value that is none
/// of its items.
fn check_declared_value(
    (option, own): (&str, &ImportedDescription),
    name: &str,
    value: &str,
) -> Result<()> {
    let v = own.variable(name)?;
    let given = format!("{option} {name}={value}");
    match v.parse_value(value)? {
        TypedValue::Real(x) if !x.is_finite() => {
            let unit = v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
            let takes = match v.limits() {
                (None, None) => format!("any finite number{unit}"),
                (min, max) => format!(
                    "a number in [{}, {}]{unit}",
                    min.map_or("-inf".into(), |m| m.to_string()),
                    max.map_or("inf".into(), |m| m.to_string())
                ),
            };
            Err(usage(format!(
                "{given}: {value} is not a finite number; {name} takes {takes}"
            )))
        }
        TypedValue::Integer(k) if !v.items.is_empty() && !v.items.iter().any(|i| i.1 == k) => {
            let items: Vec<String> = v
                .items
                .iter()
                .map(|(item, number)| format!("{item} ({number})"))
                .collect();
            Err(usage(format!(
                "{given}: {k} is none of the items of {name}: {}",
                items.join(", ")
            )))
        }
        _ => Ok(()),
    }
}

/// `{option} NAME=VALUE: X has no variable "NAME"; did you mean ...?`, with
/// close names of `own` and of the `others` (each with its option, if the
/// command has one: "" for none).
pub fn unknown_variable(
    (option, own): (&str, &ImportedDescription),
    others: &[(&str, &ImportedDescription)],
    name: &str,
    value: &str,
) -> anyhow::Error {
    let mut hints: Vec<String> = own
        .closest_names(name)
        .iter()
        .map(|n| format!("`{n}`"))
        .collect();
    for (other_option, other) in others {
        hints.extend(other.closest_names(name).iter().map(|n| {
            let how = if other_option.is_empty() {
                String::new()
            } else {
                format!(" ({other_option} {n}={value})")
            };
            format!("`{n}` of {}{how}", other.model_identifier)
        }));
    }
    let hint = if hints.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", hints.join(" or "))
    };
    usage(format!(
        "{option} {name}={value}: {} has no variable {name:?}{hint}",
        own.model_identifier
    ))
}
