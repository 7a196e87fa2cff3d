//! Which causality goes with which variability, and which `initial` each
//! pair may have (and has by default): FMI 2.0.4 section 2.2.7 (the tables
//! after the definition of `initial`), FMI 3.0.2 section 2.4.7.4
//! (table-allowed-variability-causality-combinations and
//! table-definition-initial).

use super::Standard;

const VARIABILITIES: [&str; 5] = ["constant", "fixed", "tunable", "discrete", "continuous"];

/// The causalities of the columns, in the standards' order (FMI 2.0 has no
/// structuralParameter).
const CAUSALITIES: [&str; 7] = [
    "structuralParameter",
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
    "independent",
];

/// The cells of FMI 2.0's tables: "--" is a combination not allowed;
/// otherwise the default `initial` first ("" for none: `initial` must not be
/// given), then the other possible values. Rows: VARIABILITIES; columns:
/// CAUSALITIES (structuralParameter does not exist in FMI 2.0).
#[rustfmt::skip]
const FMI2: [[&str; 7]; 5] = [
    ["--", "--", "--", "--", "exact", "exact", "--"],
    ["--", "exact", "calculated approx", "--", "--", "calculated approx", "--"],
    ["--", "exact", "calculated approx", "--", "--", "calculated approx", "--"],
    ["--", "--", "--", "", "calculated exact approx", "calculated exact approx", "--"],
    ["--", "--", "--", "", "calculated exact approx", "calculated exact approx", ""],
];

/// FMI 3.0's cells differ from FMI 2.0's in two columns: structural
/// parameters, fixed or tunable, are exact; inputs have initial exact.
fn fmi3_cell(causality: &str, variability: &str, fmi2: &'static str) -> &'static str {
    match (causality, variability) {
        ("structuralParameter", "fixed" | "tunable") => "exact",
        ("input", "discrete" | "continuous") => "exact",
        _ => fmi2,
    }
}

/// The clause of the tables.
pub fn clause(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => "FMI 2.0 2.2.7: the allowed combinations of variability and causality, and of initial",
        Standard::Fmi3 => "FMI 3.0 2.4.7.4: table-allowed-variability-causality-combinations and table-definition-initial",
    }
}

fn entry(standard: Standard, causality: &str, variability: &str) -> Option<&'static str> {
    let row = VARIABILITIES.iter().position(|&v| v == variability)?;
    let column = CAUSALITIES.iter().position(|&c| c == causality)?;
    let cell = match standard {
        Standard::Fmi2 => FMI2[row][column],
        Standard::Fmi3 => fmi3_cell(causality, variability, FMI2[row][column]),
    };
    Some(cell).filter(|e| *e != "--")
}

/// Whether the standard allows the combination (unknown names are not
/// allowed: the schema lists the causalities and variabilities).
pub fn combination_allowed(standard: Standard, causality: &str, variability: &str) -> bool {
    entry(standard, causality, variability).is_some()
}

/// The values `initial` may take for the combination (empty: it must not be
/// given), or None for a combination not allowed.
pub fn possible(
    standard: Standard,
    causality: &str,
    variability: &str,
) -> Option<Vec<&'static str>> {
    entry(standard, causality, variability).map(|e| e.split_whitespace().collect())
}

/// `initial` as declared, or its default for the combination ("" where it
/// has none, or the combination is not allowed).
pub fn resolve(
    standard: Standard,
    causality: &str,
    variability: &str,
    declared: Option<&str>,
) -> String {
    match declared {
        Some(i) => i.to_owned(),
        None => possible(standard, causality, variability)
            .and_then(|p| p.first().map(|s| s.to_string()))
            .unwrap_or_default(),
    }
}

/// The variability of a variable that declares none: FMI 2.0 2.2.7 makes
/// it "continuous" for every variable; FMI 3.0 2.4.7.4 makes it "fixed" for
/// the parameters, "continuous" for the other Float32 and Float64
/// variables, "discrete" for the rest.
pub fn default_variability(standard: Standard, causality: &str, type_name: &str) -> &'static str {
    let parameter = matches!(
        causality,
        "parameter" | "structuralParameter" | "calculatedParameter"
    );
    match standard {
        Standard::Fmi2 => "continuous",
        Standard::Fmi3 if parameter => "fixed",
        Standard::Fmi3 if matches!(type_name, "Float32" | "Float64") => "continuous",
        Standard::Fmi3 => "discrete",
    }
}
