//! The paper's identified plant: coil current -> G1 (eq. 19) -> film force ->
//! G2 (eq. 20) -> rotor Y displacement, as one exactly discretised system.
//!
//! Signals are deviations from the operating point at which the transfer
//! functions were identified; the plant starts at rest (all states zero).

use crate::lti::{DiscretizationCache, ModelError, StateSpace, TransferFunction};
use crate::paper;
use nalgebra::DVector;

/// Output rows of the series system.
const FILM_FORCE_ROW: usize = 0;
const ROTOR_Y_ROW: usize = 1;

#[derive(Debug, Clone)]
pub struct IdentifiedPlant {
    g1: TransferFunction,
    g2: TransferFunction,
    system: StateSpace,
    state: DVector<f64>,
    scratch: DVector<f64>,
    cache: DiscretizationCache,
}

impl IdentifiedPlant {
    pub fn new(g1: TransferFunction, g2: TransferFunction) -> Self {
        let system = g1.to_state_space().series(0, &g2.to_state_space());
        let n = system.states();
        Self {
            g1,
            g2,
            system,
            state: DVector::zeros(n),
            scratch: DVector::zeros(n),
            cache: DiscretizationCache::default(),
        }
    }

    /// The plant of eqs. 19 and 20.
    pub fn paper() -> Self {
        Self::from_coefficients(
            &paper::G1_NUM,
            &paper::G1_DEN,
            &paper::G2_NUM,
            &paper::G2_DEN,
        )
        .expect("the paper's transfer functions are valid")
    }

    /// Builds the plant from coefficients in ascending powers of s.
    pub fn from_coefficients(
        g1_num: &[f64],
        g1_den: &[f64],
        g2_num: &[f64],
        g2_den: &[f64],
    ) -> Result<Self, ModelError> {
        Ok(Self::new(
            TransferFunction::new("G1 (coil current -> film force)", g1_num, g1_den)?,
            TransferFunction::new("G2 (film force -> rotor y)", g2_num, g2_den)?,
        ))
    }

    pub fn g1(&self) -> &TransferFunction {
        &self.g1
    }

    pub fn g2(&self) -> &TransferFunction {
        &self.g2
    }

    /// Back to rest: every state zero.
    pub fn reset(&mut self) {
        self.state.fill(0.0);
    }

    /// Advances by `step_s` seconds with the coil current held at
    /// `coil_current_a` (zero-order hold), exactly for this linear system.
    pub fn step(&mut self, coil_current_a: f64, step_s: f64) {
        let d = self.cache.get(&self.system, step_s);
        // x' = Ad x + Bd u over the column-major storage: a few dozen
        // multiply-adds, faster by hand than a general matrix-vector product.
        let n = self.state.len();
        let next = self.scratch.as_mut_slice();
        next.copy_from_slice(d.bd.as_slice());
        next.iter_mut().for_each(|v| *v *= coil_current_a);
        for (column, &x) in d.ad.as_slice().chunks_exact(n).zip(self.state.iter()) {
            for (v, &a) in next.iter_mut().zip(column) {
                *v += a * x;
            }
        }
        std::mem::swap(&mut self.state, &mut self.scratch);
    }

    /// Film force deviation [N].
    pub fn film_force_n(&self) -> f64 {
        self.system
            .c
            .row(FILM_FORCE_ROW)
            .dot(&self.state.transpose())
    }

    /// Rotor Y displacement deviation [um].
    pub fn rotor_y_um(&self) -> f64 {
        self.system.c.row(ROTOR_Y_ROW).dot(&self.state.transpose())
    }

    /// Internal state (controllable canonical coordinates of G1, then G2).
    pub fn state(&self) -> &[f64] {
        self.state.as_slice()
    }

    /// Puts the plant into a state saved with [`Self::state`].
    pub fn set_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        if state.len() != self.state.len() {
            return Err(ModelError::Invalid(format!(
                "a plant state has {} values, this plant has {} states",
                state.len(),
                self.state.len()
            )));
        }
        if let Some(v) = state.iter().find(|v| !v.is_finite()) {
            return Err(ModelError::NotFinite {
                what: "plant state".into(),
                value: *v,
            });
        }
        self.state.as_mut_slice().copy_from_slice(state);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_settles_at_dc_gain() {
        // REFERENCE.md section 1: G1(0) = 807.9 N/A; G1 has poles at about
        // -0.034 and -1.58 rad/s, so 300 s is many time constants.
        let mut p = IdentifiedPlant::paper();
        for _ in 0..300 {
            p.step(1.0, 1.0);
        }
        assert!(
            (p.film_force_n() - 807.9).abs() < 0.1,
            "{}",
            p.film_force_n()
        );
        assert!((p.g1().dc_gain() - 807.9).abs() < 0.05);
        assert!((p.g2().dc_gain() - 0.0310).abs() < 0.00005);
    }

    #[test]
    fn no_direct_feedthrough() {
        let mut p = IdentifiedPlant::paper();
        p.step(1.0, 1e-4);
        // One short step of current moves the force but barely the rotor.
        assert!(p.film_force_n() > 0.0);
        assert!(p.rotor_y_um().abs() < 1e-9);
    }

    #[test]
    fn one_long_step_equals_many_short_steps() {
        let mut a = IdentifiedPlant::paper();
        let mut b = IdentifiedPlant::paper();
        a.step(2.0, 0.5);
        for _ in 0..5000 {
            b.step(2.0, 1e-4);
        }
        let rel = (a.rotor_y_um() - b.rotor_y_um()).abs() / b.rotor_y_um().abs();
        assert!(rel < 1e-9, "rel {rel}");
    }
}
