//! The PID controller of the paper's Figure 11, sampled at the communication
//! points of a co-simulation.
//!
//! Discretisation, at sample k taken at time t_k, with h_k the step that
//! follows it:
//!
//! * error e_k = r_k - y_k;
//! * proportional term Kp e_k;
//! * integral term I_k: forward Euler, I_{k+1} = I_k + Ki e_k h_k. It holds
//!   the integral of the sampled-and-held error, so the output at t_k does not
//!   depend on e_k through the integral, and changing Ki during a run does not
//!   make the output jump (the term is stored already multiplied by Ki);
//! * derivative term D_k: backward difference with an optional first-order
//!   filter of time constant Tf, discretised by backward Euler (stable for any
//!   step): D_k = (Tf D_{k-1} + Kd (d_k - d_{k-1})) / (Tf + h_{k-1}), where
//!   d_k = -y_k (derivative on measurement, the default, no kick when the
//!   setpoint steps) or d_k = e_k (derivative on error). With Tf = 0 this is
//!   the plain backward difference Kd (d_k - d_{k-1}) / h_{k-1}. At the first
//!   sample there is no previous one and D_0 = 0;
//! * output u_k = Kp e_k + I_k + D_k, clamped to [u_min, u_max] when limiting.
//!   Anti-windup by conditional integration: while the unclamped output is
//!   beyond a limit, the integral is not advanced in the direction that would
//!   push it further out.

/// Gains and options of the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidConfig {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// true: D acts on -measurement; false: D acts on the error.
    pub derivative_on_measurement: bool,
    /// Time constant of the derivative filter [s]; 0 = no filter.
    pub derivative_filter_time_s: f64,
    /// Output limits [A] (min, max), or None for an unlimited output.
    pub output_limits: Option<(f64, f64)>,
}

impl PidConfig {
    /// The paper's IGWO-PID (Table 4), derivative on the measurement, no limit.
    pub fn paper_igwo() -> Self {
        Self::paper_row(&crate::paper::IGWO)
    }

    /// The gains of a row of Table 4, derivative on the measurement, no limit.
    pub fn paper_row(row: &crate::paper::Table4Row) -> Self {
        Self {
            kp: row.kp,
            ki: row.ki,
            kd: row.kd,
            derivative_on_measurement: true,
            derivative_filter_time_s: 0.0,
            output_limits: None,
        }
    }
}

/// The value the controller puts out at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidSample {
    /// Kp e + I + D before the limit.
    pub unlimited: f64,
    /// What is applied: `unlimited` clamped to the limits.
    pub output: f64,
    error: f64,
    derivative_input: f64,
    derivative_term: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct PreviousSample {
    derivative_input: f64,
    derivative_term: f64,
    step_s: f64,
}

/// Controller memory between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pid {
    integral_term: f64,
    previous: Option<PreviousSample>,
}

impl Pid {
    pub fn new() -> Self {
        Self::default()
    }

    /// The output for the sample (setpoint, measurement) taken now, given the
    /// memory of earlier samples. Does not change the memory.
    pub fn sample(&self, config: &PidConfig, setpoint: f64, measurement: f64) -> PidSample {
        let error = setpoint - measurement;
        let derivative_input = if config.derivative_on_measurement {
            -measurement
        } else {
            error
        };
        let derivative_term = match self.previous {
            None => 0.0,
            Some(prev) => {
                let tf = config.derivative_filter_time_s;
                (tf * prev.derivative_term + config.kd * (derivative_input - prev.derivative_input))
                    / (tf + prev.step_s)
            }
        };
        let unlimited = config.kp * error + self.integral_term + derivative_term;
        let output = match config.output_limits {
            // max/min rather than clamp: limits set inconsistently during
            // initialization (refused at its end) must not panic meanwhile.
            Some((lo, hi)) => unlimited.max(lo).min(hi),
            None => unlimited,
        };
        PidSample {
            unlimited,
            output,
            error,
            derivative_input,
            derivative_term,
        }
    }

    /// Partial derivatives (d output / d setpoint, d output / d measurement) of
    /// [`Self::sample`]'s output: zero while the output is clamped.
    pub fn sensitivity(&self, config: &PidConfig, setpoint: f64, measurement: f64) -> (f64, f64) {
        let s = self.sample(config, setpoint, measurement);
        if s.output != s.unlimited {
            return (0.0, 0.0);
        }
        let d = match self.previous {
            None => 0.0,
            Some(prev) => config.kd / (config.derivative_filter_time_s + prev.step_s),
        };
        let d_setpoint = if config.derivative_on_measurement {
            0.0
        } else {
            d
        };
        (config.kp + d_setpoint, -config.kp - d)
    }

    /// Takes the sample (setpoint, measurement) as the one at the start of a
    /// step of `step_s` seconds and advances the memory over that step.
    /// Returns the output held during the step.
    pub fn commit(
        &mut self,
        config: &PidConfig,
        setpoint: f64,
        measurement: f64,
        step_s: f64,
    ) -> PidSample {
        let s = self.sample(config, setpoint, measurement);
        let increment = config.ki * s.error * step_s;
        let winding_up = match config.output_limits {
            Some((lo, hi)) => {
                (s.unlimited > hi && increment > 0.0) || (s.unlimited < lo && increment < 0.0)
            }
            None => false,
        };
        if !winding_up {
            self.integral_term += increment;
        }
        self.previous = Some(PreviousSample {
            derivative_input: s.derivative_input,
            derivative_term: s.derivative_term,
            step_s,
        });
        s
    }

    /// The integral term Ki * integral(e dt) accumulated so far.
    pub fn integral_term(&self) -> f64 {
        self.integral_term
    }

    /// The memory as numbers: [integral term, 1 if a previous sample exists,
    /// its derivative input, its derivative term, the step after it].
    pub fn to_values(&self) -> [f64; 5] {
        match self.previous {
            None => [self.integral_term, 0.0, 0.0, 0.0, 0.0],
            Some(p) => [
                self.integral_term,
                1.0,
                p.derivative_input,
                p.derivative_term,
                p.step_s,
            ],
        }
    }

    /// The inverse of [`Self::to_values`]; None if the numbers cannot be a memory.
    pub fn from_values(v: &[f64]) -> Option<Self> {
        if v.len() != 5 || v.iter().any(|x| !x.is_finite()) || !(v[1] == 0.0 || v[1] == 1.0) {
            return None;
        }
        let previous = (v[1] == 1.0).then_some(PreviousSample {
            derivative_input: v[2],
            derivative_term: v[3],
            step_s: v[4],
        });
        if previous.is_some_and(|p| p.step_s <= 0.0) {
            return None;
        }
        Some(Self {
            integral_term: v[0],
            previous,
        })
    }
}

/// The same PID in continuous time, for Model Exchange, where the
/// importer's solver integrates the loop:
///
/// * u = Kp e + I + D, clamped to the limits when limiting;
/// * I' = Ki e, except while the unclamped output is beyond a limit and e
///   would push it further (conditional integration, as sampled);
/// * D: with Tf = 0, D = Kd d', where d' = -measurement_rate (derivative on
///   the measurement) or the error's rate taken as -measurement_rate too
///   (the setpoint is piecewise constant); with Tf > 0 the filtered
///   derivative D = Kd (d - w) / Tf with the filter state w' = (d - w) / Tf,
///   which needs no rate.
///
/// With the derivative on the measurement and no limit this is the paper's
/// loop, u = (Kp + Ki/s)(r - y) - Kd s y.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContinuousPid {
    /// The integral term I (already multiplied by Ki) [A].
    pub integral: f64,
    /// The derivative filter's state w (the filtered d) [um].
    pub filter: f64,
}

/// The inputs of the continuous PID at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidInputs {
    pub setpoint: f64,
    pub measurement: f64,
    /// d measurement / dt.
    pub measurement_rate: f64,
}

impl ContinuousPid {
    /// At rest at the start: no integral, the filter at the derivative's
    /// input, so the derivative term starts at 0 as in the sampled PID.
    pub fn at_rest(config: &PidConfig, setpoint: f64, measurement: f64) -> Self {
        Self {
            integral: 0.0,
            filter: derivative_input(config, setpoint, measurement),
        }
    }

    fn derivative_term(&self, config: &PidConfig, x: &PidInputs) -> f64 {
        let tf = config.derivative_filter_time_s;
        if tf > 0.0 {
            config.kd * (derivative_input(config, x.setpoint, x.measurement) - self.filter) / tf
        } else {
            -config.kd * x.measurement_rate
        }
    }

    /// Kp e + I + D before the limit.
    pub fn unlimited(&self, config: &PidConfig, x: &PidInputs) -> f64 {
        config.kp * (x.setpoint - x.measurement) + self.integral + self.derivative_term(config, x)
    }

    /// The output: `unlimited` clamped when limiting.
    pub fn output(&self, config: &PidConfig, x: &PidInputs) -> f64 {
        let u = self.unlimited(config, x);
        match config.output_limits {
            Some((lo, hi)) => u.max(lo).min(hi),
            None => u,
        }
    }

    /// Whether the output is clamped now.
    pub fn saturated(&self, config: &PidConfig, x: &PidInputs) -> bool {
        self.output(config, x) != self.unlimited(config, x)
    }

    /// Whether the output is clamped and the error would push the integral
    /// further out: then it is held (conditional integration).
    fn winding_up(&self, config: &PidConfig, x: &PidInputs) -> bool {
        let push = config.ki * (x.setpoint - x.measurement);
        let u = self.unlimited(config, x);
        match config.output_limits {
            Some((lo, hi)) => (u > hi && push > 0.0) || (u < lo && push < 0.0),
            None => false,
        }
    }

    /// (I', w').
    pub fn derivatives(&self, config: &PidConfig, x: &PidInputs) -> [f64; 2] {
        let e = x.setpoint - x.measurement;
        let integral_rate = if self.winding_up(config, x) {
            0.0
        } else {
            config.ki * e
        };
        let tf = config.derivative_filter_time_s;
        let filter_rate = if tf > 0.0 {
            (derivative_input(config, x.setpoint, x.measurement) - self.filter) / tf
        } else {
            0.0
        };
        [integral_rate, filter_rate]
    }

    /// d output / d (setpoint, measurement, measurement_rate, integral,
    /// filter): 0 while clamped.
    pub fn output_partials(&self, config: &PidConfig, x: &PidInputs) -> [f64; 5] {
        if self.saturated(config, x) {
            return [0.0; 5];
        }
        let tf = config.derivative_filter_time_s;
        let (d_by_r, d_by_y) = derivative_input_partials(config);
        if tf > 0.0 {
            let g = config.kd / tf;
            [
                config.kp + g * d_by_r,
                -config.kp + g * d_by_y,
                0.0,
                1.0,
                -g,
            ]
        } else {
            [config.kp, -config.kp, -config.kd, 1.0, 0.0]
        }
    }

    /// d (I', w') / d (setpoint, measurement, measurement_rate, integral,
    /// filter). Conditional integration makes I' 0 on a set of states; there
    /// its partials are 0.
    pub fn derivative_partials(&self, config: &PidConfig, x: &PidInputs) -> [[f64; 5]; 2] {
        let integral = if self.winding_up(config, x) {
            [0.0; 5]
        } else {
            [config.ki, -config.ki, 0.0, 0.0, 0.0]
        };
        let tf = config.derivative_filter_time_s;
        let filter = if tf > 0.0 {
            let (d_by_r, d_by_y) = derivative_input_partials(config);
            [d_by_r / tf, d_by_y / tf, 0.0, 0.0, -1.0 / tf]
        } else {
            [0.0; 5]
        };
        [integral, filter]
    }
}

/// d: what the derivative acts on.
fn derivative_input(config: &PidConfig, setpoint: f64, measurement: f64) -> f64 {
    if config.derivative_on_measurement {
        -measurement
    } else {
        setpoint - measurement
    }
}

/// (d d / d setpoint, d d / d measurement).
fn derivative_input_partials(config: &PidConfig) -> (f64, f64) {
    if config.derivative_on_measurement {
        (0.0, -1.0)
    } else {
        (1.0, -1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(kp: f64, ki: f64, kd: f64) -> PidConfig {
        PidConfig {
            kp,
            ki,
            kd,
            derivative_on_measurement: true,
            derivative_filter_time_s: 0.0,
            output_limits: None,
        }
    }

    #[test]
    fn memory_round_trips_through_values() {
        let c = config(1.0, 2.0, 3.0);
        let mut pid = Pid::new();
        assert_eq!(Pid::from_values(&pid.to_values()), Some(pid));
        pid.commit(&c, 1.0, 0.5, 0.01);
        assert_eq!(Pid::from_values(&pid.to_values()), Some(pid));
        assert_eq!(Pid::from_values(&[0.0, 2.0, 0.0, 0.0, 0.0]), None);
        assert_eq!(Pid::from_values(&[0.0, 1.0, 0.0, 0.0, -1.0]), None);
        assert_eq!(Pid::from_values(&[f64::NAN, 0.0, 0.0, 0.0, 0.0]), None);
    }

    #[test]
    fn sensitivity_matches_differences() {
        for on_measurement in [true, false] {
            let mut c = config(3.0, 2.0, 0.5);
            c.derivative_on_measurement = on_measurement;
            c.derivative_filter_time_s = 0.02;
            let mut pid = Pid::new();
            pid.commit(&c, 1.0, 0.2, 0.01);
            let (dr, dy) = pid.sensitivity(&c, 1.5, 0.4);
            let e = 1e-6;
            let f = |r, y| pid.sample(&c, r, y).output;
            assert!(((f(1.5 + e, 0.4) - f(1.5 - e, 0.4)) / (2.0 * e) - dr).abs() < 1e-6);
            assert!(((f(1.5, 0.4 + e) - f(1.5, 0.4 - e)) / (2.0 * e) - dy).abs() < 1e-6);
        }
        let mut c = config(10.0, 0.0, 0.0);
        c.output_limits = Some((-1.0, 1.0));
        assert_eq!(Pid::new().sensitivity(&c, 5.0, 0.0), (0.0, 0.0));
    }

    #[test]
    fn proportional_and_integral() {
        let c = config(2.0, 3.0, 0.0);
        let mut pid = Pid::new();
        assert_eq!(pid.sample(&c, 1.0, 0.0).output, 2.0);
        pid.commit(&c, 1.0, 0.0, 0.5);
        // I = 3 * 1 * 0.5 = 1.5 after one step of error 1.
        assert_eq!(pid.sample(&c, 1.0, 0.0).output, 2.0 + 1.5);
    }

    #[test]
    fn derivative_on_measurement_has_no_kick() {
        let mut on_meas = config(0.0, 0.0, 1.0);
        let mut pid = Pid::new();
        pid.commit(&on_meas, 0.0, 0.0, 0.1);
        // Setpoint steps, measurement does not move: no derivative action.
        assert_eq!(pid.sample(&on_meas, 5.0, 0.0).output, 0.0);
        // Measurement rises 0.2 in 0.1 s: D = -Kd * 2.
        assert!((pid.sample(&on_meas, 5.0, 0.2).output + 2.0).abs() < 1e-12);
        on_meas.derivative_on_measurement = false;
        // On the error the setpoint step kicks: Kd * 5 / 0.1 = 50.
        assert!((pid.sample(&on_meas, 5.0, 0.0).output - 50.0).abs() < 1e-12);
    }

    #[test]
    fn filtered_derivative_tends_to_the_unfiltered_slope() {
        let mut c = config(0.0, 0.0, 1.0);
        c.derivative_filter_time_s = 0.01;
        let mut pid = Pid::new();
        // Measurement ramps at -1 per second: D -> Kd * 1 = 1 after a few Tf.
        let h = 1e-3;
        let mut last = 0.0;
        for k in 0..200 {
            last = pid.commit(&c, 0.0, -(k as f64) * h, h).output;
        }
        assert!((last - 1.0).abs() < 1e-6, "{last}");
    }

    #[test]
    fn limit_and_anti_windup() {
        let mut c = config(10.0, 100.0, 0.0);
        c.output_limits = Some((-2.0, 2.0));
        let mut pid = Pid::new();
        for _ in 0..100 {
            let s = pid.commit(&c, 1.0, 0.0, 0.01);
            assert_eq!(s.output, 2.0);
        }
        // Saturated high with positive error the whole time: no wind-up.
        assert_eq!(pid.integral_term(), 0.0);
        // Without the limit the integral winds up: 100 * 1 * 0.01 * 100 = 100.
        c.output_limits = None;
        let mut free = Pid::new();
        for _ in 0..100 {
            free.commit(&c, 1.0, 0.0, 0.01);
        }
        assert!((free.integral_term() - 100.0).abs() < 1e-9);
    }

    /// The continuous PID's partials against central differences, with and
    /// without the filter, on the error and on the measurement.
    #[test]
    fn continuous_partials_match_differences() {
        for (on_measurement, tf) in [(true, 0.0), (false, 0.0), (true, 0.02), (false, 0.05)] {
            let mut c = config(3.0, 2.0, 0.5);
            c.derivative_on_measurement = on_measurement;
            c.derivative_filter_time_s = tf;
            let pid = ContinuousPid {
                integral: 0.3,
                filter: -0.1,
            };
            let point = [1.5, 0.4, -2.0, 0.3, -0.1];
            let eval = |p: [f64; 5]| {
                let pid = ContinuousPid {
                    integral: p[3],
                    filter: p[4],
                };
                let x = PidInputs {
                    setpoint: p[0],
                    measurement: p[1],
                    measurement_rate: p[2],
                };
                let d = pid.derivatives(&c, &x);
                [pid.output(&c, &x), d[0], d[1]]
            };
            let x = PidInputs {
                setpoint: 1.5,
                measurement: 0.4,
                measurement_rate: -2.0,
            };
            let out = pid.output_partials(&c, &x);
            let der = pid.derivative_partials(&c, &x);
            for k in 0..5 {
                let h = 1e-6;
                let (mut up, mut down) = (point, point);
                up[k] += h;
                down[k] -= h;
                let (a, b) = (eval(up), eval(down));
                let fd: Vec<f64> = (0..3).map(|i| (a[i] - b[i]) / (2.0 * h)).collect();
                assert!(
                    (fd[0] - out[k]).abs() < 1e-6,
                    "output by {k}: {} vs {}",
                    fd[0],
                    out[k]
                );
                assert!((fd[1] - der[0][k]).abs() < 1e-6, "I' by {k}");
                assert!((fd[2] - der[1][k]).abs() < 1e-6, "w' by {k}");
            }
        }
    }

    /// At rest the derivative term is 0, as the sampled PID's first sample;
    /// a clamped output winds no further.
    #[test]
    fn continuous_rest_and_anti_windup() {
        let mut c = config(10.0, 5.0, 1.0);
        c.derivative_filter_time_s = 0.1;
        let pid = ContinuousPid::at_rest(&c, 2.0, 0.5);
        let x = PidInputs {
            setpoint: 2.0,
            measurement: 0.5,
            measurement_rate: 0.0,
        };
        assert_eq!(pid.output(&c, &x), Pid::new().sample(&c, 2.0, 0.5).output);
        c.output_limits = Some((-1.0, 1.0));
        assert_eq!(pid.output(&c, &x), 1.0);
        assert_eq!(pid.derivatives(&c, &x)[0], 0.0, "no wind-up into the limit");
        // Beyond the upper limit by its integral, with a negative error.
        let wound = ContinuousPid {
            integral: 20.0,
            ..pid
        };
        let below = PidInputs {
            setpoint: 0.0,
            measurement: 0.5,
            ..x
        };
        assert_eq!(wound.output(&c, &below), 1.0);
        assert_eq!(
            wound.derivatives(&c, &below)[0],
            5.0 * -0.5,
            "integrates out of it"
        );
    }
}
