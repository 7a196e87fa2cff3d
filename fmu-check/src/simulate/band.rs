//! The FMI cross-check's verdict on one output: a tolerance band around the
//! reference signal, and the result's samples outside it.
//!
//! The cross-check's rules compare results "with specified epsilon bands"
//! (modelica/fmi-cross-check, FMI-CROSS-CHECK-RULES.md, section 3); the
//! band is the one fmpy's `fmpy.util.validate_signal` draws for the
//! cross-check (CATIA-Systems/FMPy, fmpy/util.py), rebuilt here:
//!
//! 1. the reference resampled on 1000 evenly spaced times over its span
//!    (linearly for a Real, held for Integer and Boolean signals);
//! 2. a half-width `w` = tolerance x the resampled reference's range
//!    (max - min); for a constant reference tolerance x |value|, or 0.5 if
//!    that value is 0;
//! 3. lower and upper limits: the running minimum and maximum of the
//!    resampled reference over 20 samples (a horizontal tolerance of 2 % of
//!    the span, so an event a little early or late is no failure), minus
//!    and plus `w`;
//! 4. a result sample strictly inside the span is outside the band if it is
//!    below the lower or above the upper limit, both read linearly between
//!    the band's times. fmpy's tolerance (`dy`) is 0.1.
//!
//! One difference: a NaN in the result is outside here (fmpy's comparisons
//! let it pass).

use super::signals::{sample_at, Interpolation};

/// The band's number of samples over the reference's span (fmpy's `num`).
pub const BAND_SAMPLES: usize = 1000;
/// The running minimum's and maximum's window, in band samples (fmpy's `dx`).
pub const BAND_WINDOW: usize = 20;
/// The default half-width, relative to the reference's range (fmpy's `dy`).
pub const DEFAULT_TOLERANCE: f64 = 0.1;

/// The tolerance band around one reference signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// The band's evenly spaced times over the reference's span.
    pub time: Vec<f64>,
    /// The resampled reference.
    pub reference: Vec<f64>,
    /// The lower limit at each time.
    pub lower: Vec<f64>,
    /// The upper limit at each time.
    pub upper: Vec<f64>,
    /// The half-width added to the running maximum (and taken from the minimum).
    pub half_width: f64,
}

impl Band {
    /// The band around `y_ref` over `t_ref` (non-decreasing; a repeated time
    /// is an event), with `tolerance` relative to its range.
    pub fn around(
        t_ref: &[f64],
        y_ref: &[f64],
        interpolation: Interpolation,
        tolerance: f64,
    ) -> Self {
        let (first, last) = (t_ref[0], t_ref[t_ref.len() - 1]);
        let time: Vec<f64> = (0..BAND_SAMPLES)
            .map(|k| first + (last - first) * k as f64 / (BAND_SAMPLES - 1) as f64)
            .collect();
        let reference: Vec<f64> = time
            .iter()
            .map(|&t| sample_at(t_ref, y_ref, t, interpolation))
            .collect();
        let min = reference.iter().copied().fold(f64::INFINITY, f64::min);
        let max = reference.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let half_width = if min < max {
            (max - min) * tolerance
        } else if min == 0.0 {
            0.5
        } else {
            min.abs() * tolerance
        };
        // The window of sample k is [k - 10, k + 9], as scipy's centred
        // filters of even size lay it; at the ends it is cut off (the same
        // extremes as scipy's reflecting boundary).
        let window = |k: usize| {
            let from = k.saturating_sub(BAND_WINDOW / 2);
            let to = (k + BAND_WINDOW - BAND_WINDOW / 2).min(reference.len());
            &reference[from..to]
        };
        let lower = (0..reference.len())
            .map(|k| window(k).iter().copied().fold(f64::INFINITY, f64::min) - half_width)
            .collect();
        let upper = (0..reference.len())
            .map(|k| window(k).iter().copied().fold(f64::NEG_INFINITY, f64::max) + half_width)
            .collect();
        Band {
            time,
            reference,
            lower,
            upper,
            half_width,
        }
    }

    /// The lower and upper limits at `t`, read linearly between the band's times.
    pub fn limits_at(&self, t: f64) -> (f64, f64) {
        (
            sample_at(&self.time, &self.lower, t, Interpolation::Linear),
            sample_at(&self.time, &self.upper, t, Interpolation::Linear),
        )
    }

    /// Whether a sample at `t` is judged: fmpy counts none at the span's
    /// ends, nor beyond them.
    pub fn judges(&self, t: f64) -> bool {
        t > self.time[0] && t < self.time[self.time.len() - 1]
    }

    /// Whether `value` at `t` is within the band (a NaN never is).
    pub fn contains(&self, t: f64, value: f64) -> bool {
        let (lower, upper) = self.limits_at(t);
        value >= lower && value <= upper
    }

    /// Judges the result `y` over `t` against the band.
    pub fn judge(&self, t: &[f64], y: &[f64]) -> Verdict {
        let mut verdict = Verdict::default();
        for (&time, &value) in t.iter().zip(y) {
            if !self.judges(time) {
                continue;
            }
            verdict.samples += 1;
            if self.contains(time, value) {
                continue;
            }
            let (lower, upper) = self.limits_at(time);
            verdict.outside += 1;
            let departure = Departure {
                time,
                value,
                lower,
                upper,
            };
            if verdict.first.is_none() {
                verdict.first = Some(departure);
            }
            // A NaN is the farthest out of all.
            let distance = |d: &Departure| {
                let e = d.excess();
                if e.is_nan() {
                    f64::INFINITY
                } else {
                    e
                }
            };
            if verdict
                .largest
                .is_none_or(|l| distance(&departure) > distance(&l))
            {
                verdict.largest = Some(departure);
            }
        }
        verdict
    }
}

/// A result sample outside the band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Departure {
    /// Its time.
    pub time: f64,
    /// Its value.
    pub value: f64,
    /// The band's lower limit there.
    pub lower: f64,
    /// The band's upper limit there.
    pub upper: f64,
}

impl Departure {
    /// How far outside the band the value is (NaN for a NaN).
    pub fn excess(&self) -> f64 {
        if self.value > self.upper {
            self.value - self.upper
        } else if self.value < self.lower {
            self.lower - self.value
        } else {
            f64::NAN
        }
    }
}

/// What the band says of one result signal.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Verdict {
    /// The result's samples judged (those strictly inside the reference's span).
    pub samples: usize,
    /// How many of them are outside the band.
    pub outside: usize,
    /// The first sample outside.
    pub first: Option<Departure>,
    /// The sample farthest outside (a NaN, if any).
    pub largest: Option<Departure>,
}

impl Verdict {
    /// Whether every sample judged is within the band (and some were judged).
    pub fn passed(&self) -> bool {
        self.outside == 0 && self.samples > 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 / 100.0).collect();
        (t.clone(), t)
    }

    #[test]
    fn the_half_width_is_the_tolerance_times_the_range_or_the_value_or_one_half() {
        let (t, y) = ramp();
        assert_eq!(
            Band::around(&t, &y, Interpolation::Linear, 0.1).half_width,
            0.1
        );
        let three = vec![3.0; t.len()];
        assert!(
            (Band::around(&t, &three, Interpolation::Linear, 0.1).half_width - 0.3).abs() < 1e-15
        );
        let zero = vec![0.0; t.len()];
        assert_eq!(
            Band::around(&t, &zero, Interpolation::Linear, 0.1).half_width,
            0.5
        );
    }

    #[test]
    fn a_result_just_inside_passes_and_just_outside_fails_at_its_first_sample() {
        let (t, y) = ramp();
        let band = Band::around(&t, &y, Interpolation::Linear, 0.1);
        // The window reaches 10 samples (0.01 s) back: at t the lower limit
        // is (t - 0.01) - 0.1 and the upper (t + 0.009) + 0.1.
        let inside: Vec<f64> = y.iter().map(|v| v + 0.1).collect();
        assert!(band.judge(&t, &inside).passed());
        let outside: Vec<f64> = y
            .iter()
            .zip(&t)
            .map(|(v, &s)| if s >= 0.5 { v + 0.2 } else { *v })
            .collect();
        let verdict = band.judge(&t, &outside);
        assert!(!verdict.passed());
        let first = verdict.first.unwrap();
        assert_eq!(first.time, 0.5);
        assert!(
            (first.excess() - (0.2 - 0.1 - 0.009)).abs() < 2e-3,
            "{first:?}"
        );
        // 0.5 ..= 0.99: the end sample is not judged.
        assert_eq!(verdict.outside, 50);
    }

    #[test]
    fn a_step_a_little_late_is_within_the_horizontal_tolerance_and_a_nan_is_not() {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 / 1000.0).collect();
        let step = |at: f64| {
            t.iter()
                .map(|&s| f64::from(u8::from(s >= at)))
                .collect::<Vec<_>>()
        };
        let band = Band::around(&t, &step(0.5), Interpolation::Hold, 0.1);
        assert!(band.judge(&t, &step(0.505)).passed());
        assert!(!band.judge(&t, &step(0.6)).passed());
        let mut with_nan = step(0.5);
        with_nan[300] = f64::NAN;
        assert_eq!(band.judge(&t, &with_nan).outside, 1);
    }
}
