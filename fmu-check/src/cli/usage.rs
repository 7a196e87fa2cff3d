//! Mistakes on the command line that clap cannot see, found before any work:
//! each is a [`UsageError`], which the binaries print as one line with exit
//! status 2 (as clap's own), with nothing written.

use crate::importer::{ImportedDescription, TypedValue};
use anyhow::Result;

/// A mistake on the command line found after parsing it.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// A [`UsageError`] as an `anyhow::Error`.
pub fn usage(message: impl Into<String>) -> anyhow::Error {
    UsageError(message.into()).into()
}

/// Whether `error` (or what it wraps) is the user's mistake on the command line.
pub fn is_usage_error(error: &anyhow::Error) -> bool {
    error.chain().any(|e| e.is::<UsageError>())
}

/// NAME=VALUE, or `help` (lists the FMU's settable variables).
pub fn parse_assignment(s: &str) -> Result<(String, String), String> {
    if s.trim() == "help" {
        return Ok(("help".into(), String::new()));
    }
    s.split_once('=')
        .map(|(a, b)| (a.trim().to_owned(), b.trim().to_owned()))
        .filter(|(a, b)| !a.is_empty() && !b.is_empty())
        .ok_or_else(|| format!("{s:?} is not NAME=VALUE (`help` lists the variables)"))
}

/// One `NAME=VALUE` for the FMU `own` (given by `option`), whose variable
/// NAME exists: settable, and a value of its type.
pub fn check_assignment(
    (option, own): (&str, &ImportedDescription),
    name: &str,
    value: &str,
) -> Result<()> {
    let given = format!("{option} {name}={value}");
    let v = own.variable(name)?;
    if !matches!(
        v.causality.as_str(),
        "parameter" | "structuralParameter" | "input"
    ) {
        return Err(usage(format!(
            "{given}: {name} is {} {}, not a parameter or an input",
            if v.causality == "output" { "an" } else { "a" },
            v.causality
        )));
    }
    let parsed = v
        .parse_value(value)
        .map_err(|e| usage(format!("{option} {e}")))?;
    // The description's limits, before any work (the FMU would refuse the
    // value too, but only once the run has begun).
    let number = match parsed {
        TypedValue::Real(x) => x,
        TypedValue::Integer(k) => f64::from(k),
        TypedValue::Boolean(_) => return Ok(()),
    };
    let (min, max) = v.limits();
    if min.is_some_and(|m| number < m) || max.is_some_and(|m| number > m) {
        let shown =
            |l: Option<f64>, default: &str| l.map_or(default.to_string(), |x| x.to_string());
        let unit = v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
        return Err(usage(format!(
            "{given}: {value} is outside the range of {name}, [{}, {}]{unit}",
            shown(min, "-inf"),
            shown(max, "inf")
        )));
    }
    Ok(())
}
