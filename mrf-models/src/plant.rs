//! The paper's identified plant: coil current -> G1 (eq. 19) -> film force ->
//! G2 (eq. 20) -> rotor Y displacement, as one exactly discretised system.
//!
//! Signals are deviations from the operating point at which the transfer
//! functions were identified; the plant starts at rest (all states zero).

use crate::lti::{
    advance_fixed, dot, dot_fixed, DiscretizationCache, Discretized, ModelError, StateSpace,
    StepCache, TransferFunction,
};
use crate::paper;
use nalgebra::DVector;

/// One exact step of N states, as fixed-size arrays: Ad by columns.
#[derive(Debug, Clone, Copy)]
struct FixedStep<const N: usize> {
    ad_columns: [[f64; N]; N],
    bd: [f64; N],
    bs: [f64; N],
}

impl<const N: usize> FixedStep<N> {
    fn new(d: &Discretized) -> Self {
        let (ad, bd, bs) = (d.ad.as_slice(), d.bd.as_slice(), d.bd_slope.as_slice());
        let fixed = |s: &[f64]| -> [f64; N] { s[..N].try_into().expect("N values") };
        Self {
            ad_columns: std::array::from_fn(|j| fixed(&ad[j * N..])),
            bd: fixed(bd),
            bs: fixed(bs),
        }
    }

    #[inline(always)]
    fn advance(&self, x: &[f64; N], u: f64, rate: f64) -> [f64; N] {
        advance_fixed(&self.ad_columns, &self.bd, &self.bs, x, u, rate)
    }
}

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
    /// The rows of the output matrix C, contiguous.
    c_rows: [Vec<f64>; 2],
}

impl IdentifiedPlant {
    pub fn new(g1: TransferFunction, g2: TransferFunction) -> Self {
        let system = g1.to_state_space().series(0, &g2.to_state_space());
        let n = system.states();
        let c_rows =
            [FILM_FORCE_ROW, ROTOR_Y_ROW].map(|r| system.c.row(r).iter().copied().collect());
        Self {
            g1,
            g2,
            c_rows,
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

    /// The series system G1 -> G2 the plant steps (outputs: film force, rotor y).
    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    /// Back to rest: every state zero.
    pub fn reset(&mut self) {
        self.state.fill(0.0);
    }

    /// Advances by `step_s` seconds with the coil current held at
    /// `coil_current_a` (zero-order hold), exactly for this linear system.
    pub fn step(&mut self, coil_current_a: f64, step_s: f64) {
        self.step_ramp(coil_current_a, 0.0, step_s);
    }

    /// Advances by `step_s` seconds with the coil current moving linearly
    /// from `coil_current_a` at the rate `current_rate_a_per_s` (first-order
    /// hold), exactly.
    /// A step that cannot be taken (see [`Self::try_step_ramp`]) leaves the
    /// state NaN, so that the failure shows in every output.
    pub fn step_ramp(&mut self, coil_current_a: f64, current_rate_a_per_s: f64, step_s: f64) {
        if self
            .try_step_ramp(coil_current_a, current_rate_a_per_s, step_s)
            .is_err()
        {
            self.state.fill(f64::NAN);
        }
    }

    /// As [`Self::step_ramp`], but says why a step cannot be taken (a step so
    /// long that the transition matrix is not representable) and then leaves
    /// the state as it was.
    pub fn try_step_ramp(
        &mut self,
        coil_current_a: f64,
        current_rate_a_per_s: f64,
        step_s: f64,
    ) -> Result<(), ModelError> {
        let d = self.cache.get(&self.system, step_s)?;
        d.advance(
            self.state.as_slice(),
            self.scratch.as_mut_slice(),
            coil_current_a,
            current_rate_a_per_s,
        );
        std::mem::swap(&mut self.state, &mut self.scratch);
        Ok(())
    }

    fn output(&self, row: usize) -> f64 {
        // Over a contiguous copy of the row of C (the matrix is column-major:
        // its rows are strided).
        dot(&self.c_rows[row], self.state.as_slice())
    }

    /// Film force deviation [N].
    pub fn film_force_n(&self) -> f64 {
        self.output(FILM_FORCE_ROW)
    }

    /// Rotor Y displacement deviation [um].
    pub fn rotor_y_um(&self) -> f64 {
        self.output(ROTOR_Y_ROW)
    }

    /// Time derivative of an output row for the current `coil_current_a`:
    /// C (A x + B u).
    fn output_rate(&self, row: usize, coil_current_a: f64) -> f64 {
        let ax = &self.system.a * &self.state;
        let c = self.system.c.row(row);
        c.iter()
            .zip(ax.iter().zip(self.system.b.iter()))
            .map(|(c, (ax, b))| c * (ax + b * coil_current_a))
            .sum()
    }

    /// d(film force)/dt [N/s] at the current state and coil current.
    pub fn film_force_rate(&self, coil_current_a: f64) -> f64 {
        self.output_rate(FILM_FORCE_ROW, coil_current_a)
    }

    /// d(rotor y)/dt [um/s], the rotor velocity (independent of the current:
    /// G2 G1 has relative degree 3).
    pub fn rotor_y_rate(&self, coil_current_a: f64) -> f64 {
        self.output_rate(ROTOR_Y_ROW, coil_current_a)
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

/// An [`IdentifiedPlant`] of N states held in fixed-size arrays for a long
/// run of steps (the in-process closed loop): the state in registers, the
/// exact steps of the last few step lengths copied out. The same operations
/// as [`IdentifiedPlant::step`], so the same bits; the state goes back into
/// the plant when this is dropped.
pub struct FixedSizePlant<'a, const N: usize> {
    plant: &'a mut IdentifiedPlant,
    state: [f64; N],
    c_rows: [[f64; N]; 2],
    /// The exact steps of the step lengths met so far (a handful).
    steps: StepCache<FixedStep<N>>,
}

impl<'a, const N: usize> FixedSizePlant<'a, N> {
    /// Step lengths kept (a master with t_k = k h meets about 20 over 5 s).
    const CAPACITY: usize = 32;

    /// None unless the plant has N states.
    pub fn new(plant: &'a mut IdentifiedPlant) -> Option<Self> {
        let state = plant.state.as_slice().try_into().ok()?;
        let row = |r: usize| plant.c_rows[r].as_slice().try_into().ok();
        let c_rows = [row(FILM_FORCE_ROW)?, row(ROTOR_Y_ROW)?];
        Some(Self {
            plant,
            state,
            c_rows,
            steps: StepCache::new(Self::CAPACITY),
        })
    }

    /// As [`IdentifiedPlant::step`].
    #[inline(always)]
    pub fn step(&mut self, coil_current_a: f64, step_s: f64) {
        let plant = &mut *self.plant;
        let step = self.steps.get_or_try_insert(step_s, || {
            // Only whether it failed matters here (the state goes NaN).
            plant
                .cache
                .get(&plant.system, step_s)
                .map(FixedStep::new)
                .map_err(|_| ())
        });
        self.state = match step {
            Ok(step) => step.advance(&self.state, coil_current_a, 0.0),
            Err(_) => [f64::NAN; N],
        };
    }

    /// As [`IdentifiedPlant::rotor_y_um`].
    #[inline(always)]
    pub fn rotor_y_um(&self) -> f64 {
        dot_fixed(&self.c_rows[ROTOR_Y_ROW], &self.state)
    }

    /// As [`IdentifiedPlant::film_force_n`].
    #[inline(always)]
    pub fn film_force_n(&self) -> f64 {
        dot_fixed(&self.c_rows[FILM_FORCE_ROW], &self.state)
    }
}

impl<const N: usize> Drop for FixedSizePlant<'_, N> {
    fn drop(&mut self) {
        self.plant.state.as_mut_slice().copy_from_slice(&self.state);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_settles_at_dc_gain() {
        // docs/REFERENCE.md section 1: G1(0) = 807.9 N/A; G1 has poles at about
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
    fn ramped_steps_compose_and_rates_match_differences() {
        let (mut a, mut b) = (IdentifiedPlant::paper(), IdentifiedPlant::paper());
        a.step_ramp(1.0, 4.0, 0.2);
        b.step_ramp(1.0, 4.0, 0.1);
        b.step_ramp(1.4, 4.0, 0.1);
        assert!((a.rotor_y_um() - b.rotor_y_um()).abs() < 1e-12 * a.rotor_y_um().abs());
        assert!((a.film_force_n() - b.film_force_n()).abs() < 1e-10 * a.film_force_n().abs());
        // Rates against a central difference of tiny steps with the current held.
        let u = 1.8;
        let (f_rate, y_rate) = (a.film_force_rate(u), a.rotor_y_rate(u));
        let h = 1e-6;
        let mut fwd = a.clone();
        fwd.step(u, h);
        assert!(((fwd.film_force_n() - a.film_force_n()) / h - f_rate).abs() < 1e-4 * f_rate.abs());
        assert!(((fwd.rotor_y_um() - a.rotor_y_um()) / h - y_rate).abs() < 1e-4 * y_rate.abs());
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

    /// The fixed-size copy the in-process loop runs steps the plant to the
    /// same bits as the plant itself, over step lengths a few ulps apart (as
    /// t_k = k h gives them) and a step length met again after others, and
    /// hands the state back.
    #[test]
    fn fixed_size_plant_steps_to_the_same_bits() {
        let mut reference = IdentifiedPlant::paper();
        let mut fixed_owner = IdentifiedPlant::paper();
        let steps: Vec<f64> = (0..400)
            .map(|k| ((k + 1) as f64 * 1e-4).min(0.035) - (k as f64 * 1e-4).min(0.035))
            .filter(|h| *h > 0.0)
            .chain([2e-3, 1e-4, 2e-3])
            .collect();
        {
            let mut fixed = FixedSizePlant::<6>::new(&mut fixed_owner).expect("6 states");
            for (k, &h) in steps.iter().enumerate() {
                let u = (k as f64 * 0.37).sin();
                reference.step(u, h);
                fixed.step(u, h);
                assert_eq!(
                    fixed.rotor_y_um().to_bits(),
                    reference.rotor_y_um().to_bits()
                );
                assert_eq!(
                    fixed.film_force_n().to_bits(),
                    reference.film_force_n().to_bits()
                );
            }
        }
        let bits = |p: &IdentifiedPlant| p.state().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fixed_owner), bits(&reference));
        assert!(FixedSizePlant::<4>::new(&mut fixed_owner).is_none());
    }
}
