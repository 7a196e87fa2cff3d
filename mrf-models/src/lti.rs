//! Single-input linear time-invariant systems: transfer function to state
//! space, series connection and exact zero-order-hold discretisation.

use nalgebra::{DMatrix, DVector};
use std::fmt;

/// Why a model could not be built from the numbers it was given.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A coefficient is NaN or infinite.
    NotFinite { what: String, value: f64 },
    /// Every denominator coefficient is zero.
    ZeroDenominator { what: String },
    /// The numerator degree is not below the denominator degree, so the
    /// output would respond instantly to the input (direct feedthrough).
    NotStrictlyProper {
        what: String,
        numerator_degree: usize,
        denominator_degree: usize,
    },
    /// Any other inconsistent parameter set.
    Invalid(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NotFinite { what, value } => {
                write!(f, "{what}: coefficient {value} is not a finite number")
            }
            ModelError::ZeroDenominator { what } => write!(
                f,
                "{what}: the denominator has no non-zero coefficient (its leading coefficient is zero)"
            ),
            ModelError::NotStrictlyProper {
                what,
                numerator_degree,
                denominator_degree,
            } => write!(
                f,
                "{what}: numerator degree {numerator_degree} must be below denominator degree \
                 {denominator_degree} (strictly proper: no instantaneous feedthrough)"
            ),
            ModelError::Invalid(msg) => f.write_str(msg),
        }
    }
}

impl std::error::Error for ModelError {}

/// A rational transfer function num(s) / den(s) with coefficients in
/// ascending powers of s: `num[k]` multiplies s^k.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    num: Vec<f64>,
    den: Vec<f64>,
}

fn trim_high_zeros(c: &[f64]) -> Vec<f64> {
    let len = c.iter().rposition(|&x| x != 0.0).map_or(0, |i| i + 1);
    c[..len].to_vec()
}

impl TransferFunction {
    /// Builds a strictly proper transfer function. Coefficients are in
    /// ascending powers of s; trailing (highest-power) zeros are dropped, so
    /// the degree of a polynomial is that of its highest non-zero coefficient.
    ///
    /// An unstable denominator is accepted on purpose: an open-loop unstable
    /// plant is a legitimate control problem and the closed loop may be
    /// stable.
    pub fn new(
        what: &str,
        num_ascending: &[f64],
        den_ascending: &[f64],
    ) -> Result<Self, ModelError> {
        for &v in num_ascending.iter().chain(den_ascending) {
            if !v.is_finite() {
                return Err(ModelError::NotFinite {
                    what: what.into(),
                    value: v,
                });
            }
        }
        let num = trim_high_zeros(num_ascending);
        let den = trim_high_zeros(den_ascending);
        if den.is_empty() {
            return Err(ModelError::ZeroDenominator { what: what.into() });
        }
        let den_degree = den.len() - 1;
        // The zero polynomial is a legitimate (if dull) numerator of degree 0.
        let num_degree = num.len().saturating_sub(1);
        if !num.is_empty() && num_degree >= den_degree || den_degree == 0 {
            return Err(ModelError::NotStrictlyProper {
                what: what.into(),
                numerator_degree: num_degree,
                denominator_degree: den_degree,
            });
        }
        Ok(Self { num, den })
    }

    /// Numerator coefficients, ascending powers of s.
    pub fn numerator(&self) -> &[f64] {
        &self.num
    }

    /// Denominator coefficients, ascending powers of s.
    pub fn denominator(&self) -> &[f64] {
        &self.den
    }

    /// Order of the system (degree of the denominator).
    pub fn order(&self) -> usize {
        self.den.len() - 1
    }

    /// Steady-state gain num(0) / den(0); infinite for a pole at the origin.
    pub fn dc_gain(&self) -> f64 {
        self.num.first().copied().unwrap_or(0.0) / self.den[0]
    }

    /// Controllable canonical realisation: x' = A x + B u, y = C x.
    pub fn to_state_space(&self) -> StateSpace {
        let n = self.order();
        let lead = self.den[n];
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -self.den[j] / lead;
        }
        let mut b = DVector::zeros(n);
        b[n - 1] = 1.0;
        let mut c = DMatrix::zeros(1, n);
        for (j, &v) in self.num.iter().enumerate() {
            c[(0, j)] = v / lead;
        }
        StateSpace { a, b, c }
    }
}

/// x' = A x + B u, y = C x with one input and any number of outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    pub c: DMatrix<f64>,
}

impl StateSpace {
    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    /// `self` drives `next`: the output row `output` of `self` is the input of
    /// `next`. The result's outputs are those of `self` followed by those of
    /// `next`, so intermediate signals stay observable.
    pub fn series(&self, output: usize, next: &StateSpace) -> StateSpace {
        let (n1, n2) = (self.states(), next.states());
        let n = n1 + n2;
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.a);
        let coupling = &next.b * self.c.row(output);
        a.view_mut((n1, 0), (n2, n1)).copy_from(&coupling);
        let mut b = DVector::zeros(n);
        b.rows_mut(0, n1).copy_from(&self.b);
        let (p1, p2) = (self.c.nrows(), next.c.nrows());
        let mut c = DMatrix::zeros(p1 + p2, n);
        c.view_mut((0, 0), (p1, n1)).copy_from(&self.c);
        c.view_mut((p1, n1), (p2, n2)).copy_from(&next.c);
        StateSpace { a, b, c }
    }

    /// Exact discretisation for an input that moves linearly over a step of
    /// `step_s` seconds, u(t_k + tau) = u_k + du_k tau (du_k = 0 is the
    /// zero-order hold): x[k+1] = Ad x[k] + Bd u_k + Bd_slope du_k, from
    /// exp([[A, B, 0], [0, 0, 1], [0, 0, 0]] h) = [[Ad, Bd, Bd_slope], [0, 1, h], [0, 0, 1]].
    ///
    /// A step so long that A h is not representable is refused (the matrix
    /// exponential's scaling would never end).
    pub fn discretize(&self, step_s: f64) -> Result<Discretized, ModelError> {
        let n = self.states();
        let scale = self.a.amax() * step_s.abs();
        if !(step_s.is_finite() && scale.is_finite() && scale < 1e200) {
            return Err(ModelError::Invalid(format!(
                "a step of {step_s} s is too long for this system (max |a_ij| h = {scale:e})"
            )));
        }
        let mut m = DMatrix::zeros(n + 2, n + 2);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * step_s));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * step_s));
        m[(n, n + 1)] = step_s;
        let e = m.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::Invalid(format!(
                "the transition matrix over {step_s} s overflows"
            )));
        }
        Ok(Discretized {
            step_s,
            ad: e.view((0, 0), (n, n)).into_owned(),
            bd: e.view((0, n), (n, 1)).column(0).into_owned(),
            bd_slope: e.view((0, n + 1), (n, 1)).column(0).into_owned(),
        })
    }
}

impl StateSpace {
    /// The scale of each state for a solver: its largest magnitude in the
    /// response to a unit step of the input over `horizon_s` (sampled
    /// exactly every `sample_s`), 1 for a state the input does not reach.
    /// Dividing the states by these makes every one of order 1 in a typical
    /// run, whatever the realisation's coordinates (FMI 2.0 3.2.2: nominals).
    pub fn step_peaks(&self, horizon_s: f64, sample_s: f64) -> Result<Vec<f64>, ModelError> {
        let n = self.states();
        let d = self.discretize(sample_s)?;
        let (mut x, mut next) = (vec![0.0; n], vec![0.0; n]);
        let mut peak = vec![0.0f64; n];
        for _ in 0..(horizon_s / sample_s).ceil() as usize {
            d.advance(&x, &mut next, 1.0, 0.0);
            std::mem::swap(&mut x, &mut next);
            for (p, v) in peak.iter_mut().zip(&x) {
                *p = p.max(v.abs());
            }
        }
        Ok(peak
            .into_iter()
            .map(|p| if p.is_finite() && p > 0.0 { p } else { 1.0 })
            .collect())
    }
}

/// The discretised system for one step length.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretized {
    pub step_s: f64,
    pub ad: DMatrix<f64>,
    pub bd: DVector<f64>,
    pub bd_slope: DVector<f64>,
}

/// Ad x + Bd u + Bs rate for N states: first the input terms, then the
/// columns of Ad in order (the one order of these sums, whichever path steps
/// the plant). A loop of known length unrolls, drops its bounds checks and
/// pairs into SIMD lanes.
#[inline(always)]
pub(crate) fn advance_fixed<const N: usize>(
    ad_columns: &[[f64; N]; N],
    bd: &[f64; N],
    bs: &[f64; N],
    x: &[f64; N],
    u: f64,
    rate: f64,
) -> [f64; N] {
    let mut sum = [0.0; N];
    for i in 0..N {
        sum[i] = bd[i] * u + bs[i] * rate;
    }
    for (column, &xj) in ad_columns.iter().zip(x) {
        for i in 0..N {
            sum[i] += column[i] * xj;
        }
    }
    sum
}

/// [`advance_fixed`] over slices (Ad column-major) of N states.
fn advance_n<const N: usize>(
    ad: &[f64],
    bd: &[f64],
    bs: &[f64],
    x: &[f64],
    next: &mut [f64],
    u: f64,
    rate: f64,
) {
    fn fixed<const N: usize>(s: &[f64]) -> &[f64; N] {
        s[..N].try_into().expect("N values")
    }
    let (columns, _) = ad[..N * N].as_chunks::<N>();
    let columns: &[[f64; N]; N] = columns.try_into().expect("N columns");
    next[..N].copy_from_slice(&advance_fixed(
        columns,
        fixed(bd),
        fixed(bs),
        fixed(x),
        u,
        rate,
    ));
}

/// The dot product of N values, summed in order as `Iterator::sum` does.
pub(crate) fn dot_fixed<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// [`advance_fixed`] for any number of states.
fn advance_any(ad: &[f64], bd: &[f64], bs: &[f64], x: &[f64], next: &mut [f64], u: f64, rate: f64) {
    let n = x.len();
    for ((v, &b), &b1) in next.iter_mut().zip(bd).zip(bs) {
        *v = b * u + b1 * rate;
    }
    for (column, &xj) in ad.chunks_exact(n).zip(x) {
        for (v, &a) in next.iter_mut().zip(column) {
            *v += a * xj;
        }
    }
}

/// The dot product, summed in order as `Iterator::sum` does, with the
/// usual lengths (the paper's G2 has 4 states, G2 G1 6) unrolled.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    fn fixed<const N: usize>(a: &[f64], b: &[f64]) -> Option<f64> {
        Some(dot_fixed::<N>(a.try_into().ok()?, b.try_into().ok()?))
    }
    fixed::<6>(a, b)
        .or_else(|| fixed::<4>(a, b))
        .unwrap_or_else(|| a.iter().zip(b).map(|(a, b)| a * b).sum())
}

impl Discretized {
    /// next = Ad x + Bd u + Bs rate: the exact step with the input ramping
    /// from `u` at `rate`. The same sums in the same order for every number
    /// of states; 4 and 6 states unrolled.
    pub fn advance(&self, x: &[f64], next: &mut [f64], u: f64, rate: f64) {
        let (ad, bd, bs) = (
            self.ad.as_slice(),
            self.bd.as_slice(),
            self.bd_slope.as_slice(),
        );
        match x.len() {
            6 => advance_n::<6>(ad, bd, bs, x, next, u, rate),
            4 => advance_n::<4>(ad, bd, bs, x, next, u, rate),
            _ => advance_any(ad, bd, bs, x, next, u, rate),
        }
    }
}

/// A few values kept by step length (its exact bits). A master computing
/// t_k = k h gets a handful of step lengths a few ulps apart, often
/// alternating between two: entries stay where they are (no reordering on a
/// hit), the one used last is tried first, then the one before it, then the
/// rest; once full, a miss replaces the entries in turn.
#[derive(Debug, Clone)]
pub struct StepCache<T> {
    entries: Vec<(u64, T)>,
    capacity: usize,
    last: usize,
    before_last: usize,
    victim: usize,
}

impl<T> StepCache<T> {
    pub fn new(capacity: usize) -> Self {
        Self {
            entries: Vec::new(),
            capacity: capacity.max(1),
            last: 0,
            before_last: 0,
            victim: 0,
        }
    }

    /// The value for `step_s`, made by `make` if it is not kept; an error of
    /// `make` leaves the cache as it was.
    #[inline(always)]
    pub fn get_or_try_insert<E>(
        &mut self,
        step_s: f64,
        make: impl FnOnce() -> Result<T, E>,
    ) -> Result<&T, E> {
        let bits = step_s.to_bits();
        if !self.holds(self.last, bits) {
            let i = if self.holds(self.before_last, bits) {
                self.before_last
            } else {
                self.find_or_insert(bits, make)?
            };
            self.before_last = self.last;
            self.last = i;
        }
        Ok(&self.entries[self.last].1)
    }

    #[inline(always)]
    fn holds(&self, i: usize, bits: u64) -> bool {
        self.entries.get(i).is_some_and(|e| e.0 == bits)
    }

    /// Neither of the last two: search, or make and insert (off the hot path).
    #[cold]
    #[inline(never)]
    fn find_or_insert<E>(
        &mut self,
        bits: u64,
        make: impl FnOnce() -> Result<T, E>,
    ) -> Result<usize, E> {
        if let Some(i) = self.entries.iter().position(|e| e.0 == bits) {
            return Ok(i);
        }
        let value = make()?;
        Ok(if self.entries.len() < self.capacity {
            self.entries.push((bits, value));
            self.entries.len() - 1
        } else {
            let i = self.victim;
            self.entries[i] = (bits, value);
            self.victim = (i + 1) % self.capacity;
            i
        })
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// A few recently used discretisations, so that a fixed step (or a master that
/// alternates between a few step sizes) costs one matrix exponential per step
/// size rather than one per step.
#[derive(Debug, Clone)]
pub struct DiscretizationCache {
    steps: StepCache<Discretized>,
}

impl Default for DiscretizationCache {
    fn default() -> Self {
        Self {
            steps: StepCache::new(Self::CAPACITY),
        }
    }
}

impl DiscretizationCache {
    const CAPACITY: usize = 8;

    pub fn get(&mut self, system: &StateSpace, step_s: f64) -> Result<&Discretized, ModelError> {
        self.steps
            .get_or_try_insert(step_s, || system.discretize(step_s))
    }

    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_degenerate_polynomials() {
        assert!(matches!(
            TransferFunction::new("G", &[1.0], &[0.0, 0.0]),
            Err(ModelError::ZeroDenominator { .. })
        ));
        assert!(matches!(
            TransferFunction::new("G", &[1.0, 1.0], &[1.0, 1.0]),
            Err(ModelError::NotStrictlyProper { .. })
        ));
        assert!(matches!(
            TransferFunction::new("G", &[1.0], &[f64::NAN, 1.0]),
            Err(ModelError::NotFinite { .. })
        ));
        // A zero leading coefficient lowers the degree: (s+1)/(0 s^2 + s + 1) is not strictly proper.
        assert!(TransferFunction::new("G", &[1.0, 1.0], &[1.0, 1.0, 0.0]).is_err());
        // Unstable plants are accepted (a controller may stabilise them).
        assert!(TransferFunction::new("G", &[1.0], &[-1.0, 1.0]).is_ok());
    }

    #[test]
    fn first_order_lag_discretises_exactly() {
        // G = 2 / (s + 3): step response 2/3 (1 - e^{-3t}).
        let g = TransferFunction::new("G", &[2.0], &[3.0, 1.0]).unwrap();
        let d = g.to_state_space().discretize(0.1).unwrap();
        let ss = g.to_state_space();
        let mut x = DVector::zeros(1);
        for _ in 0..10 {
            x = &d.ad * &x + &d.bd * 1.0;
        }
        let y = (&ss.c * &x)[0];
        let exact = 2.0 / 3.0 * (1.0 - (-3.0f64).exp());
        assert!((y - exact).abs() < 1e-14, "{y} vs {exact}");
    }

    #[test]
    fn ramp_input_discretises_exactly() {
        // G = 1 / s (an integrator) driven by u = 2 + 3 t: x(h) = 2 h + 1.5 h^2.
        let g = TransferFunction::new("G", &[1.0], &[0.0, 1.0])
            .unwrap()
            .to_state_space();
        let d = g.discretize(0.5).unwrap();
        let x = d.bd[0] * 2.0 + d.bd_slope[0] * 3.0;
        assert!((x - (2.0 * 0.5 + 1.5 * 0.25)).abs() < 1e-14, "{x}");
    }

    #[test]
    fn series_dc_gain_is_product() {
        let g1 = TransferFunction::new("G1", &[43.54, 1265.0], &[0.05389, 1.615, 1.0]).unwrap();
        let g2 = TransferFunction::new(
            "G2",
            &[1.815, 36.73],
            &[58.55, 5442.0, 818200.0, 3646.0, 4.1],
        )
        .unwrap();
        let s = g1.to_state_space().series(0, &g2.to_state_space());
        // DC gain from the state space: -C A^-1 B.
        let x = s.a.clone().lu().solve(&s.b).unwrap();
        let dc = -(&s.c * x);
        assert!((dc[0] - g1.dc_gain()).abs() < 1e-9 * g1.dc_gain());
        assert!((dc[1] - g1.dc_gain() * g2.dc_gain()).abs() < 1e-9 * dc[1].abs());
    }

    #[test]
    fn cache_reuses_and_bounds_entries() {
        let g = TransferFunction::new("G", &[1.0], &[1.0, 1.0])
            .unwrap()
            .to_state_space();
        let mut cache = DiscretizationCache::default();
        for k in 0..20 {
            let h = 0.01 * (k % 10 + 1) as f64;
            assert_eq!(cache.get(&g, h).unwrap().step_s, h);
        }
        assert!(cache.steps.len() <= DiscretizationCache::CAPACITY);
        let first = cache.get(&g, 0.1).unwrap().ad.clone();
        assert!(cache.get(&g, 1e300).is_err() && g.discretize(f64::INFINITY).is_err());
        assert_eq!(first, g.discretize(0.1).unwrap().ad);
    }
}
