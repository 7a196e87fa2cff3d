//! Time signals in the CSV of the FMI cross-check (its rules, appendix B
//! "CSV Rules", modelica/fmi-cross-check FMI-CROSS-CHECK-RULES.md; fmpy's
//! `read_csv` and `write_csv` read and write the same): a header line of
//! names (quoted with `"` or not), time first; then one row of numbers per
//! time, times non-decreasing (a repeated time is an event: the values
//! before it, then after).

use anyhow::{bail, Context, Result};
use std::path::Path;

/// Named columns over one time axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signals {
    /// The column names after the time's.
    pub names: Vec<String>,
    /// The times, non-decreasing.
    pub time: Vec<f64>,
    /// One column per name, each as long as `time`.
    pub columns: Vec<Vec<f64>>,
}

/// How a signal is read between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight lines between samples: continuous Real signals (the
    /// cross-check's rule for continuous inputs).
    Linear,
    /// The last sample's value until the next: discrete, Integer, Boolean.
    Hold,
}

impl Signals {
    /// Reads a cross-check CSV file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Self::parse(&text).with_context(|| path.display().to_string())
    }

    /// Reads the text of a cross-check CSV file.
    pub fn parse(text: &str) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().context("the file is empty: no header line")?;
        let mut names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_owned())
            .collect();
        if names.len() < 2 {
            bail!("the header {header:?} names no signal after the time");
        }
        names.remove(0);
        let mut signals = Signals {
            columns: vec![Vec::new(); names.len()],
            names,
            time: Vec::new(),
        };
        for (index, line) in lines {
            let row = index + 1;
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != signals.names.len() + 1 {
                bail!(
                    "line {row} has {} values, the header {} names",
                    cells.len(),
                    signals.names.len() + 1
                );
            }
            let number = |cell: &str| -> Result<f64> {
                match cell {
                    "true" => Ok(1.0),
                    "false" => Ok(0.0),
                    _ => cell
                        .parse()
                        .map_err(|_| anyhow::anyhow!("line {row}: {cell:?} is not a number")),
                }
            };
            let t = number(cells[0])?;
            if signals.time.last().is_some_and(|&last| t < last) {
                bail!("line {row}: time {t} is before the line above's (times must not decrease)");
            }
            signals.time.push(t);
            for (column, cell) in signals.columns.iter_mut().zip(&cells[1..]) {
                column.push(number(cell)?);
            }
        }
        if signals.time.is_empty() {
            bail!("no data line after the header");
        }
        Ok(signals)
    }

    /// The file as the cross-check writes it: names quoted, each number in
    /// the fewest digits that read back as the same double.
    pub fn to_csv(&self) -> String {
        let mut text = std::iter::once("time")
            .chain(self.names.iter().map(String::as_str))
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
        for (row, t) in self.time.iter().enumerate() {
            text.push_str(&format!("{t}"));
            for column in &self.columns {
                text.push_str(&format!(",{}", column[row]));
            }
            text.push('\n');
        }
        text
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[k])
    }

    /// Column `k` at time `t`: after the last sample at or before `t` (the
    /// value after an event at `t` itself), clamped to the first and last
    /// samples outside the file's span.
    pub fn value_at(&self, k: usize, t: f64, interpolation: Interpolation) -> f64 {
        sample_at(&self.time, &self.columns[k], t, interpolation)
    }
}

/// `y` over `time` read at `t`, as [`Signals::value_at`].
pub fn sample_at(time: &[f64], y: &[f64], t: f64, interpolation: Interpolation) -> f64 {
    let after = time.partition_point(|&s| s <= t);
    if after == 0 {
        return y[0];
    }
    let i = after - 1;
    if i + 1 == time.len() || interpolation == Interpolation::Hold {
        return y[i];
    }
    // time[i] <= t < time[i + 1]: no division by zero.
    let fraction = (t - time[i]) / (time[i + 1] - time[i]);
    y[i] + fraction * (y[i + 1] - y[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_and_bare_headers_read_alike_and_a_file_reads_back_as_written() {
        let quoted = Signals::parse("\"time\",\"u\"\n0,1\n1,3\n").unwrap();
        let bare = Signals::parse("time, u\n0, 1\n1, 3\n").unwrap();
        assert_eq!(quoted, bare);
        assert_eq!(Signals::parse(&quoted.to_csv()).unwrap(), quoted);
    }

    #[test]
    fn linear_and_hold_read_between_samples_and_an_event_gives_the_value_after() {
        let s = Signals::parse("time,u\n0,0\n1,2\n1,5\n2,5\n").unwrap();
        assert_eq!(s.value_at(0, 0.5, Interpolation::Linear), 1.0);
        assert_eq!(s.value_at(0, 0.5, Interpolation::Hold), 0.0);
        assert_eq!(s.value_at(0, 1.0, Interpolation::Linear), 5.0);
        assert_eq!(s.value_at(0, 9.0, Interpolation::Linear), 5.0);
        assert_eq!(s.value_at(0, -1.0, Interpolation::Linear), 0.0);
    }

    #[test]
    fn decreasing_times_and_ragged_rows_are_refused_with_their_line() {
        let e = Signals::parse("time,u\n1,0\n0,1\n").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = Signals::parse("time,u\n0,0,0\n").unwrap_err();
        assert!(e.to_string().contains("line 2 has 3 values"), "{e}");
    }
}
