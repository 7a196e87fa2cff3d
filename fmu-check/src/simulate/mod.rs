//! The cross-check mode (`fmu-check simulate`): an FMU run on an input file
//! ([`run`]), each output judged against a reference file by the FMI
//! cross-check's tolerance band ([`band`]), the files in the cross-check's
//! CSV ([`signals`]), and a PNG of the bands ([`plot`]).

pub mod band;
pub mod plot;
pub mod run;
pub mod signals;

use crate::importer::{Fmu, ImportedVariable};
use band::{Band, Verdict};
use run::{interpolation_of, Experiment, Inputs, Run};
use signals::Signals;

/// One output against its reference.
#[derive(Debug, Clone)]
pub struct Judged {
    /// The variable's name.
    pub name: String,
    /// The band around its reference.
    pub band: Band,
    /// The band's verdict on the result.
    pub verdict: Verdict,
}

impl Judged {
    /// The report line: PASS, or FAIL with where the output first left the
    /// band and by how much.
    pub fn line(&self) -> String {
        let v = &self.verdict;
        let Some(first) = v.first else {
            return if v.samples == 0 {
                format!(
                    "FAIL {}: no sample of the result strictly inside the reference's span (a smaller --step gives some)",
                    self.name
                )
            } else {
                format!(
                    "PASS {}: all {} samples within the band (half-width {})",
                    self.name, v.samples, self.band.half_width
                )
            };
        };
        let side = if first.value > first.upper {
            "above"
        } else {
            "below"
        };
        let farthest = match v.largest {
            Some(l) if l != first => format!("; farthest {} at t = {}", l.excess(), l.time),
            _ => String::new(),
        };
        let how = if first.value.is_nan() {
            "NaN, outside".to_owned()
        } else {
            format!("{} {side} it", first.excess())
        };
        format!(
            "FAIL {}: leaves the band at t = {}: {} against [{}, {}], {how} ({} of {} samples outside{farthest})",
            self.name, first.time, first.value, first.lower, first.upper, v.outside, v.samples
        )
    }
}

/// A run and its verdicts.
#[derive(Debug, Clone)]
pub struct CrossCheck {
    /// The run.
    pub run: Run,
    /// Each reference column's verdict, in the reference's order.
    pub judged: Vec<Judged>,
}

impl CrossCheck {
    /// Whether the run reached its end (or the FMU ended it) and every
    /// output stayed within its band.
    pub fn passed(&self) -> bool {
        !matches!(self.run.early_end, Some(run::EarlyEnd::Failed { .. }))
            && self.judged.iter().all(|j| j.verdict.passed())
    }
}

/// Runs `fmu` on `inputs` (their columns as `input_variables`) as
/// `experiment` says and judges each column of `reference` (as
/// `reference_variables`, readable variables of the FMU) with the band of
/// relative `tolerance`; `starts` (NAME=VALUE) are set in Initialization Mode.
pub fn cross_check(
    fmu: &Fmu,
    (inputs, input_variables): (&Signals, Vec<ImportedVariable>),
    (reference, reference_variables): (&Signals, Vec<ImportedVariable>),
    experiment: &Experiment,
    tolerance: f64,
    starts: &[(String, String)],
) -> anyhow::Result<CrossCheck> {
    let inputs = Inputs::new(inputs, input_variables);
    let interpolations: Vec<_> = reference_variables.iter().map(interpolation_of).collect();
    let run = run::simulate(fmu, &inputs, reference_variables, experiment, starts)?;
    let judged = reference
        .names
        .iter()
        .zip(&reference.columns)
        .zip(interpolations)
        .zip(&run.result.columns)
        .map(|(((name, y_ref), interpolation), y)| {
            let band = Band::around(&reference.time, y_ref, interpolation, tolerance);
            let verdict = band.judge(&run.result.time, y);
            Judged {
                name: name.clone(),
                band,
                verdict,
            }
        })
        .collect();
    Ok(CrossCheck { run, judged })
}
