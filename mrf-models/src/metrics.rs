//! Step-response figures of Table 4 and the ITAE of eq. 32.
//!
//! Conventions (docs/REFERENCE.md section 1): overshoot and the settling band are
//! relative to the setpoint, which is the final value because the loop has
//! integral action; times are measured from the instant the step is applied;
//! crossings are interpolated linearly between samples.

/// tr, Mp, ts and ITAE of one step response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepMetrics {
    /// Rise time from 10 % to 90 % of the setpoint [s]; None if never reached.
    pub rise_time_s: Option<f64>,
    /// Overshoot above the setpoint, in percent of the setpoint (0 if none).
    pub overshoot_percent: f64,
    /// Time after which the response stays within +/- 2 % of the setpoint [s];
    /// None if it is outside the band at the end of the run.
    pub settling_time_s: Option<f64>,
    /// Integral of t |e(t)| dt over the run (trapezoidal rule), in
    /// (unit of the signal) s^2: um s^2 for the rotor displacement.
    pub itae: f64,
}

/// Time at which the piecewise-linear signal first reaches `level` going up.
fn first_rise_crossing(time: &[f64], y: &[f64], level: f64) -> Option<f64> {
    if y[0] >= level {
        return Some(time[0]);
    }
    (1..y.len()).find(|&k| y[k] >= level).map(|k| {
        let (y0, y1) = (y[k - 1], y[k]);
        time[k - 1] + (level - y0) / (y1 - y0) * (time[k] - time[k - 1])
    })
}

impl StepMetrics {
    /// Figures of the response `y` sampled at `time` to a step of height
    /// `setpoint` applied at `step_time_s` (samples before it are ignored).
    pub fn from_response(time: &[f64], y: &[f64], setpoint: f64, step_time_s: f64) -> Self {
        assert_eq!(time.len(), y.len(), "time and response differ in length");
        let start = time
            .iter()
            .position(|&t| t >= step_time_s)
            .unwrap_or(time.len());
        let t: Vec<f64> = time[start..].iter().map(|&t| t - step_time_s).collect();
        // Work on the response normalised to a positive unit step.
        let y: Vec<f64> = y[start..].iter().map(|&v| v / setpoint).collect();
        if t.len() < 2 || !setpoint.is_finite() || setpoint == 0.0 {
            return Self {
                rise_time_s: None,
                overshoot_percent: 0.0,
                settling_time_s: None,
                itae: f64::NAN,
            };
        }
        let rise_time_s = match (
            first_rise_crossing(&t, &y, 0.1),
            first_rise_crossing(&t, &y, 0.9),
        ) {
            (Some(a), Some(b)) => Some(b - a),
            _ => None,
        };
        let peak = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let overshoot_percent = ((peak - 1.0) * 100.0).max(0.0);

        let band = 0.02;
        let outside = |v: f64| (v - 1.0).abs() > band;
        let settling_time_s = match y.iter().rposition(|&v| outside(v)) {
            None => Some(0.0),
            Some(k) if k + 1 == y.len() => None,
            Some(k) => {
                // Interpolate where the error re-enters the band between k and k+1.
                let (e0, e1) = ((y[k] - 1.0).abs(), (y[k + 1] - 1.0).abs());
                let frac = if e0 == e1 {
                    1.0
                } else {
                    (e0 - band) / (e0 - e1)
                };
                Some(t[k] + frac.clamp(0.0, 1.0) * (t[k + 1] - t[k]))
            }
        };

        let mut itae = Itae::new(setpoint, 0.0);
        for (&t, &y) in t.iter().zip(&y) {
            itae.push_normalised(t, y);
        }
        let itae = itae.value();
        Self {
            rise_time_s,
            overshoot_percent,
            settling_time_s,
            itae,
        }
    }
}

/// The ITAE of eq. 32 accumulated sample by sample (trapezoidal rule), so a
/// tuning run need not store its trajectories: the same sums in the same
/// order as [`StepMetrics::from_response`], which uses it.
#[derive(Debug, Clone, Copy)]
pub struct Itae {
    setpoint: f64,
    step_time_s: f64,
    /// (time since the step, integrand) of the last sample taken.
    last: Option<(f64, f64)>,
    sum: f64,
}

impl Itae {
    /// For a step of height `setpoint` applied at `step_time_s`.
    pub fn new(setpoint: f64, step_time_s: f64) -> Self {
        Self {
            setpoint,
            step_time_s,
            last: None,
            sum: 0.0,
        }
    }

    /// Takes the response `y` at `time`; samples before the step are ignored.
    pub fn push(&mut self, time: f64, y: f64) {
        if time >= self.step_time_s {
            self.push_normalised(time - self.step_time_s, y / self.setpoint);
        }
    }

    /// `t` since the step, `y` as a share of the setpoint.
    fn push_normalised(&mut self, t: f64, y: f64) {
        let integrand = t * (1.0 - y).abs() * self.setpoint.abs();
        if let Some((t0, i0)) = self.last {
            self.sum += 0.5 * (i0 + integrand) * (t - t0);
        }
        self.last = Some((t, integrand));
    }

    /// The integral so far [unit of y times s^2].
    pub fn value(&self) -> f64 {
        self.sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_response() {
        // y = 1 - e^{-t}: tr = ln 9 = 2.1972, ts = ln 50 = 3.912, no overshoot,
        // ITAE = int t e^{-t} dt over [0, 20] ~ 1.
        let h = 1e-3;
        let time: Vec<f64> = (0..=20_000).map(|k| k as f64 * h).collect();
        let y: Vec<f64> = time.iter().map(|&t| 2.0 * (1.0 - (-t).exp())).collect();
        let m = StepMetrics::from_response(&time, &y, 2.0, 0.0);
        assert!((m.rise_time_s.unwrap() - 9f64.ln()).abs() < 1e-5);
        assert!((m.settling_time_s.unwrap() - 50f64.ln()).abs() < 1e-5);
        assert_eq!(m.overshoot_percent, 0.0);
        // With a step of height 2 the ITAE doubles.
        assert!((m.itae - 2.0).abs() < 1e-5, "{}", m.itae);
    }

    #[test]
    fn overshoot_and_unsettled() {
        let time = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 1.2, 1.0, 1.1];
        let m = StepMetrics::from_response(&time, &y, 1.0, 0.0);
        assert!((m.overshoot_percent - 20.0).abs() < 1e-9);
        assert_eq!(m.settling_time_s, None);
    }

    #[test]
    fn step_time_offsets_the_clock() {
        let time: Vec<f64> = (0..=8000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = time
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    0.0
                } else {
                    1.0 - (-(t - 1.0)).exp()
                }
            })
            .collect();
        let m = StepMetrics::from_response(&time, &y, 1.0, 1.0);
        assert!((m.rise_time_s.unwrap() - 9f64.ln()).abs() < 1e-5);
        // Streamed, the ITAE is the same to the bit.
        let mut itae = Itae::new(1.0, 1.0);
        time.iter().zip(&y).for_each(|(&t, &v)| itae.push(t, v));
        assert_eq!(itae.value().to_bits(), m.itae.to_bits());
    }
}
