//! The film by a primal-dual active-set iteration (semismooth Newton on the
//! complementarity problem P >= 0, A P - b >= 0, P (A P - b) = 0), each
//! step an exact solve of the full-film nodes: the discrete operator is
//! symmetric positive definite (H^3/mu on a face couples its two nodes
//! alike), so its restriction to the full-film nodes is too, and a band
//! Cholesky factorization in column order (the nodes of a column along the
//! bearing's length one after the other) has a band of one column's nodes.
//! Started from the last film's full-film set, a step of a time or of an
//! importer's solver needs one factorization and a check: the result is
//! the same discrete solution the projected SOR converges to, without its
//! dependence on the start (what an error-controlled solver needs).
//!
//! The film is symmetric about the bearing's middle plane (coefficients and
//! source do not vary along the length, both ends are at ambient pressure),
//! and so is the complementarity problem's unique solution: only the nodes
//! up to the middle are unknowns (5 of 9 per column on 60 x 11), the band
//! is about half as wide, the factorization a sixth of the full one's.

use super::*;

/// Active-set steps before the solve gives up and leaves the rest to the
/// projected SOR (a step of a time integration changes the set in one or
/// two; a cold start from the wedge's sign in a handful).
const MAX_ACTIVE_SET_STEPS: usize = 30;

/// A column's coefficients of the unscaled equation: east, west, north
/// (= south), source, diagonal; node (i, j): diagonal P - east P(i+1) -
/// west P(i-1) - north (P(j+1) + P(j-1)) = -source.
pub(super) type Column = [f64; 5];

impl Iteration<'_> {
    /// Solves the film in `p` (the start's pressure: its positive nodes are
    /// the first full-film set; `warm` false: the nodes where the film
    /// converges) and returns the number of active-set steps, or None if
    /// the set did not settle (then `p` is a non-negative start for the
    /// sweeps).
    pub(super) fn active_set(
        &self,
        p: &mut [f64],
        columns: &[Column],
        scaled: &[[f64; 5]],
        warm: bool,
    ) -> Option<usize> {
        let (nt, nz) = (self.nt, self.nz);
        let mut free = vec![false; nt * nz];
        for j in 1..=half(nz) {
            for (i, column) in columns.iter().enumerate() {
                let k = j * nt + i;
                free[k] = !self.clamp || if warm { p[k] > 0.0 } else { column[3] < 0.0 };
            }
        }
        let mut solver = FullFilm::default();
        for step in 1..=MAX_ACTIVE_SET_STEPS {
            if !solver.solve(self, columns, &free, p) {
                break;
            }
            if !self.clamp {
                return Some(step);
            }
            if !self.update_set(p, scaled, &mut free) {
                p.iter_mut().for_each(|v| *v = v.max(0.0));
                return Some(step);
            }
        }
        p.iter_mut().for_each(|v| *v = v.max(0.0));
        None
    }

    /// A node leaves the full-film set where its pressure is negative, joins
    /// it where a sweep would lift it off zero; both beyond the tolerance's
    /// share of the peak, so that rounding cannot cycle. Whether any did.
    /// The nodes up to the middle plane decide (the others mirror them).
    fn update_set(&self, p: &[f64], scaled: &[[f64; 5]], free: &mut [bool]) -> bool {
        let (nt, nz) = (self.nt, self.nz);
        let threshold = self.options.tolerance * p.iter().copied().fold(0.0, f64::max);
        let mut changed = false;
        for j in 1..=half(nz) {
            let row = j * nt;
            for (i, &[e, w, n, s, f]) in scaled.iter().enumerate() {
                let k = row + i;
                let moves = if free[k] {
                    p[k] < -threshold
                } else {
                    let east = row + if i + 1 == nt { 0 } else { i + 1 };
                    let west = row + if i == 0 { nt - 1 } else { i - 1 };
                    let lift = e * p[east] + w * p[west] + n * p[k + nt] + s * p[k - nt] - f;
                    lift > threshold
                };
                if moves {
                    free[k] = !free[k];
                    changed = true;
                }
            }
        }
        changed
    }
}

/// The interior rows up to the middle plane: the unknowns of a column
/// (the middle row itself when `nz` is odd).
fn half(nz: usize) -> usize {
    (nz - 1) / 2
}

/// The full-film nodes' linear system in column order and its band
/// factorization L D L^T (no square roots: the pivots' chain, one unknown
/// after the other, is a division, a product and a multiply-add long).
/// A column takes part when any of its nodes is full film; then all of
/// its nodes up to the middle are unknowns, the cavitated ones an identity
/// row (pressure 0, coupled to nothing), so that unknown r of column slot
/// s and row j is r = s * m + j - 1 and the band is a whole number of
/// columns: no map from nodes to unknowns. Column r of the factor (its
/// pivot, then the `band` entries below it) is at `factor[r * (band + 1)..]`,
/// then `band` columns of padding (zero), so that every column's update
/// has the same length.
#[derive(Default)]
struct FullFilm {
    /// The columns taking part, in elimination order.
    columns: Vec<usize>,
    /// Each column's place in `columns`, or NONE.
    slot: Vec<usize>,
    band: usize,
    factor: Vec<f64>,
    inverse_pivot: Vec<f64>,
    rhs: Vec<f64>,
}

const NONE: usize = usize::MAX;

impl FullFilm {
    /// Solves for the nodes marked `free` (the others 0) into `p`; false if
    /// the factorization broke down (not positive definite: never for a
    /// film, but then the sweeps take over).
    fn solve(&mut self, it: &Iteration, columns: &[Column], free: &[bool], p: &mut [f64]) -> bool {
        self.assemble(it, columns, free);
        if !self.factorize() {
            return false;
        }
        self.substitute();
        p.iter_mut().for_each(|v| *v = 0.0);
        let (nt, nz, m) = (it.nt, it.nz, half(it.nz));
        for (s, &i) in self.columns.iter().enumerate() {
            for j in 1..=m {
                let value = self.rhs[s * m + j - 1];
                p[j * nt + i] = value;
                p[(nz - 1 - j) * nt + i] = value;
            }
        }
        true
    }

    /// Orders the columns with a full-film node, then fills the band. A
    /// column all cavitated cuts the ring: from there the columns in turn,
    /// and the band is one column's nodes; a ring without one is folded
    /// (0, nt - 1, 1, nt - 2, ...: the neighbours of a column at most two
    /// columns away, the band two columns' nodes).
    fn assemble(&mut self, it: &Iteration, columns: &[Column], free: &[bool]) {
        let (nt, nz) = (it.nt, it.nz);
        let m = half(nz);
        let has_free = |i: usize| (1..=m).any(|j| free[j * nt + i]);
        self.columns.clear();
        match (0..nt).find(|&i| !has_free(i)) {
            Some(cut) => {
                let ring = (cut + 1..nt).chain(0..cut);
                self.columns.extend(ring.filter(|&i| has_free(i)));
                self.band = m;
            }
            None => {
                let folded = (0..nt).map(|s| if s % 2 == 0 { s / 2 } else { nt - 1 - s / 2 });
                self.columns.extend(folded);
                self.band = 2 * m;
            }
        }
        self.slot.clear();
        self.slot.resize(nt, NONE);
        for (s, &i) in self.columns.iter().enumerate() {
            self.slot[i] = s;
        }
        let (n, band) = (self.columns.len() * m, self.band);
        let stride = band + 1;
        self.factor.clear();
        self.factor.resize((n + band) * stride, 0.0);
        self.rhs.clear();
        self.rhs.resize(n + band, 0.0);
        self.inverse_pivot.resize(n, 0.0);
        for (s, &i) in self.columns.iter().enumerate() {
            let [e, w, north, source, diagonal] = columns[i];
            let (east, west) = (
                if i + 1 == nt { 0 } else { i + 1 },
                if i == 0 { nt - 1 } else { i - 1 },
            );
            for j in 1..=m {
                let (k, r) = (j * nt + i, s * m + j - 1);
                let column = &mut self.factor[r * stride..(r + 1) * stride];
                if !free[j * nt + i] {
                    column[0] = 1.0;
                    continue;
                }
                // The middle row of an odd count is its own mirror: its
                // north and south neighbours are one unknown (2 north),
                // the row halved to keep the system symmetric; with an even
                // count the last row's north neighbour is its own mirror.
                let middle = 2 * j == nz - 1;
                let weight = if middle { 0.5 } else { 1.0 };
                column[0] = diagonal * weight;
                if j == m && !middle {
                    column[0] -= north;
                }
                if j < m && free[k + nt] {
                    column[1] = -north;
                }
                for (neighbour, c) in [(east, e * weight), (west, w * weight)] {
                    let later = self.slot[neighbour];
                    if later != NONE && later > s && free[j * nt + neighbour] {
                        column[(later - s) * m] = -c;
                    }
                }
                self.rhs[r] = -source * weight;
            }
        }
    }

    /// The factorization and the substitutions with the band a constant
    /// (unrolled, in registers) where it is one of the grids of `bench
    /// --bearing` (half a column: 3, 5, 10, 15; a folded ring's 6, 10, 20,
    /// 30); others run with their own (`B` = 0).
    fn factorize(&mut self) -> bool {
        let (f, d, band) = (&mut self.factor, &mut self.inverse_pivot, self.band);
        match band {
            3 => factorize_band::<3>(f, d, band),
            5 => factorize_band::<5>(f, d, band),
            6 => factorize_band::<6>(f, d, band),
            10 => factorize_band::<10>(f, d, band),
            15 => factorize_band::<15>(f, d, band),
            20 => factorize_band::<20>(f, d, band),
            30 => factorize_band::<30>(f, d, band),
            _ => factorize_band::<0>(f, d, band),
        }
    }

    fn substitute(&mut self) {
        let (f, d, y, band) = (&self.factor, &self.inverse_pivot, &mut self.rhs, self.band);
        match band {
            3 => substitute_band::<3>(f, d, y, band),
            5 => substitute_band::<5>(f, d, y, band),
            6 => substitute_band::<6>(f, d, y, band),
            10 => substitute_band::<10>(f, d, y, band),
            15 => substitute_band::<15>(f, d, y, band),
            20 => substitute_band::<20>(f, d, y, band),
            30 => substitute_band::<30>(f, d, y, band),
            _ => substitute_band::<0>(f, d, y, band),
        }
    }
}

/// Right-looking band L D L^T in place, column by column: subtract the
/// column's outer product over its pivot from the `band` columns after it,
/// then keep the column divided by the pivot (L). `inverse_pivot` (one
/// per unknown) gets 1 / D_kk. `B`, when not 0, is `band` known at compile
/// time: each column's window then has a fixed length, its loops unroll.
fn factorize_band<const B: usize>(
    factor: &mut [f64],
    inverse_pivot: &mut [f64],
    band: usize,
) -> bool {
    let band = if B == 0 { band } else { B };
    let stride = band + 1;
    for (k, inverse) in inverse_pivot.iter_mut().enumerate() {
        // Column k and the `band` columns it updates (padding at the end).
        let window = &mut factor[k * stride..(k + 1 + band) * stride];
        let pivot = window[0];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let scale = 1.0 / pivot;
        *inverse = scale;
        for c in 1..=band {
            let l_c = window[c] * scale;
            for q in c..=band {
                window[c * stride + q - c] -= window[q] * l_c;
            }
        }
        for l in &mut window[1..stride] {
            *l *= scale;
        }
    }
    true
}

/// L y = b, then D L^T x = y, in `rhs` (padded with `band` zeros); `B` as
/// for [`factorize_band`].
fn substitute_band<const B: usize>(
    factor: &[f64],
    inverse_pivot: &[f64],
    rhs: &mut [f64],
    band: usize,
) {
    let band = if B == 0 { band } else { B };
    let (stride, n) = (band + 1, inverse_pivot.len());
    for k in 0..n {
        let column = &factor[k * stride..(k + 1) * stride];
        let window = &mut rhs[k..k + stride];
        let y = window[0];
        for c in 1..=band {
            window[c] -= column[c] * y;
        }
    }
    for k in (0..n).rev() {
        let column = &factor[k * stride..(k + 1) * stride];
        let window = &mut rhs[k..k + stride];
        // The unknowns solved longest ago first: only the last product
        // waits for the unknown just solved.
        let mut sum = 0.0;
        for c in (1..=band).rev() {
            sum += column[c] * window[c];
        }
        window[0] = window[0] * inverse_pivot[k] - sum;
    }
}
