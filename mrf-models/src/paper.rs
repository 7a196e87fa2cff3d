//! Numbers published in the paper this project reproduces (*Research on
//! control strategy of an active magnetorheological fluid bearing based on
//! improved gray wolf optimization approach*) and worked out since
//! (`docs/REFERENCE.md`), in one place so that tests,
//! defaults and reports cite the same values.

/// Eq. 19, current [A] -> film force [N]: (1265 s + 43.54) / (s^2 + 1.615 s + 0.05389).
/// Coefficients in ascending powers of s.
pub const G1_NUM: [f64; 2] = [43.54, 1265.0];
pub const G1_DEN: [f64; 3] = [0.05389, 1.615, 1.0];

/// Eq. 20, film force [N] -> rotor Y displacement [um]:
/// (36.73 s + 1.815) / (4.1 s^4 + 3646 s^3 + 818200 s^2 + 5442 s + 58.55).
pub const G2_NUM: [f64; 2] = [1.815, 36.73];
pub const G2_DEN: [f64; 5] = [58.55, 5442.0, 818200.0, 3646.0, 4.1];

/// The step of the paper's Section "PID parameters optimized...": 10 um.
pub const SETPOINT_UM: f64 = 10.0;

/// One row of Table 4: gains and the paper's step-response figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table4Row {
    pub controller: &'static str,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Paper's rise time 10-90 % [s].
    pub paper_rise_time_s: f64,
    /// Paper's overshoot [%].
    pub paper_overshoot_percent: f64,
    /// Paper's 2 % settling time [s].
    pub paper_settling_time_s: f64,
    /// docs/REFERENCE.md section 1 (python-control, continuous loop with the
    /// derivative on the measurement, 0-5 s): tr [s], Mp [%], ts [s] and ITAE
    /// of a unit step [s^2].
    pub reference_rise_time_s: f64,
    pub reference_overshoot_percent: f64,
    pub reference_settling_time_s: f64,
    pub reference_itae_unit_step: f64,
}

/// Table 4 of the paper.
pub const TABLE4: [Table4Row; 4] = [
    Table4Row {
        controller: "GA-PID",
        kp: 300.0,
        ki: 0.001,
        kd: 76.8,
        paper_rise_time_s: 0.517,
        paper_overshoot_percent: 4.4,
        paper_settling_time_s: 1.48,
        reference_rise_time_s: 0.5174,
        reference_overshoot_percent: 4.47,
        reference_settling_time_s: 1.487,
        reference_itae_unit_step: 0.15186,
    },
    Table4Row {
        controller: "PSO-PID",
        kp: 299.2,
        ki: 4.59,
        kd: 61.48,
        paper_rise_time_s: 0.446,
        paper_overshoot_percent: 10.0,
        paper_settling_time_s: 1.5,
        reference_rise_time_s: 0.4461,
        reference_overshoot_percent: 10.04,
        reference_settling_time_s: 1.508,
        reference_itae_unit_step: 0.20783,
    },
    Table4Row {
        controller: "GWO-PID",
        kp: 500.0,
        ki: 0.001,
        kd: 106.56,
        paper_rise_time_s: 0.399,
        paper_overshoot_percent: 4.3,
        paper_settling_time_s: 1.12,
        reference_rise_time_s: 0.3983,
        reference_overshoot_percent: 4.43,
        reference_settling_time_s: 1.132,
        reference_itae_unit_step: 0.09108,
    },
    Table4Row {
        controller: "IGWO-PID",
        kp: 800.0,
        ki: 0.001,
        kd: 144.66,
        paper_rise_time_s: 0.320,
        paper_overshoot_percent: 3.8,
        paper_settling_time_s: 0.87,
        reference_rise_time_s: 0.3189,
        reference_overshoot_percent: 3.91,
        reference_settling_time_s: 0.879,
        reference_itae_unit_step: 0.05681,
    },
];

/// The IGWO row: the controller FMU's default gains.
pub const IGWO: Table4Row = TABLE4[3];
