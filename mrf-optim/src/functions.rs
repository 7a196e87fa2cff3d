//! The benchmark functions of the paper's Table 3 in the form of Mirjalili,
//! Mirjalili and Lewis (2014), 30 dimensions, with their standard bounds, and
//! the same functions shifted so that the optimum is not at the origin.

use crate::Problem;
use rand::Rng;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// sum x^2, bounds +/-100 (Mirjalili F1).
    Sphere,
    /// sum (x + 0.5)^2, bounds +/-100: Mirjalili's released code (F6), to
    /// which his published non-integer means belong.
    Step,
    /// sum floor(x + 0.5)^2, bounds +/-100: the formula his paper prints.
    StepFloor,
    /// sum x^2/4000 - prod cos(x_i / sqrt(i)) + 1, bounds +/-600 (F11).
    Griewank,
    /// sum x^2 - 10 cos(2 pi x) + 10, bounds +/-5.12 (F9).
    Rastrigin,
}

impl Function {
    pub fn name(self) -> &'static str {
        match self {
            Function::Sphere => "Sphere",
            Function::Step => "Step",
            Function::StepFloor => "Step (floor)",
            Function::Griewank => "Griewank",
            Function::Rastrigin => "Rastrigin",
        }
    }

    pub fn bound(self) -> f64 {
        match self {
            Function::Sphere | Function::Step | Function::StepFloor => 100.0,
            Function::Griewank => 600.0,
            Function::Rastrigin => 5.12,
        }
    }

    /// The value at z (z = x - shift).
    pub fn value(self, z: &[f64]) -> f64 {
        match self {
            Function::Sphere => z.iter().map(|v| v * v).sum(),
            Function::Step => z.iter().map(|v| (v + 0.5).powi(2)).sum(),
            Function::StepFloor => z.iter().map(|v| (v + 0.5).floor().powi(2)).sum(),
            Function::Griewank => {
                let s: f64 = z.iter().map(|v| v * v).sum::<f64>() / 4000.0;
                let p: f64 = z
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v / ((i + 1) as f64).sqrt()).cos())
                    .product();
                s - p + 1.0
            }
            Function::Rastrigin => z
                .iter()
                .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos() + 10.0)
                .sum(),
        }
    }

    /// Mirjalili's published GWO mean (Tables 5/6 of his paper; docs/REFERENCE.md section 5).
    pub fn mirjalili_gwo_mean(self) -> Option<f64> {
        match self {
            Function::Sphere => Some(6.59e-28),
            Function::Step => Some(0.816579),
            Function::Rastrigin => Some(0.310521),
            Function::Griewank => Some(0.004485),
            Function::StepFloor => None,
        }
    }

    /// The paper's Table 3 (GWO, IGWO best values).
    pub fn paper_table3(self) -> Option<(f64, f64)> {
        match self {
            Function::Sphere => Some((1.4123e-24, 3.1471e-244)),
            Function::Step => Some((0.013923, 2.6845e-05)),
            Function::Griewank => Some((0.1222, 0.0077865)),
            Function::Rastrigin => Some((4.5421, 0.0)),
            Function::StepFloor => None,
        }
    }
}

/// A benchmark problem: a function in `dimension` dimensions, optionally
/// shifted by a fixed vector.
#[derive(Debug, Clone)]
pub struct Benchmark {
    pub function: Function,
    pub shift: Option<Vec<f64>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Benchmark {
    pub fn new(function: Function, dimension: usize) -> Self {
        let b = function.bound();
        Self {
            function,
            shift: None,
            lower: vec![-b; dimension],
            upper: vec![b; dimension],
        }
    }

    /// The same function with its optimum moved to a fixed point drawn
    /// uniformly within 60 % of the bounds (seeded, so always the same).
    pub fn shifted(function: Function, dimension: usize) -> Self {
        let mut rng = crate::rng(SHIFT_SEED);
        let b = function.bound();
        let shift = (0..dimension)
            .map(|_| (rng.random::<f64>() * 2.0 - 1.0) * 0.6 * b)
            .collect();
        Self {
            shift: Some(shift),
            ..Self::new(function, dimension)
        }
    }

    pub fn name(&self) -> String {
        match self.shift {
            Some(_) => format!("shifted {}", self.function.name()),
            None => self.function.name().to_owned(),
        }
    }
}

/// The seed of the shift vectors.
const SHIFT_SEED: u64 = 0x5_41F7;

impl Problem for Benchmark {
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        match &self.shift {
            None => self.function.value(x),
            Some(s) => {
                let z: Vec<f64> = x.iter().zip(s).map(|(a, b)| a - b).collect();
                self.function.value(&z)
            }
        }
    }
}
