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

mod band;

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
/// factorization L D L^T (no square roots: a pivot's chain to the next is
/// a division, a product and a multiply-add).
///
/// A column takes part when any of its nodes is full film; then all of
/// its nodes up to the middle are unknowns, the cavitated ones an identity
/// row (pressure 0, coupled to nothing), so that the unknowns of a column
/// are one block and the band a whole number of blocks: no map from nodes
/// to unknowns.
///
/// A ring cut by a cavitated column is a chain of columns; its middle
/// column separates two halves that do not couple, each eliminated towards
/// it (the second from its far end), the two in the same loop: two
/// independent chains of pivots the processor overlaps. The separator's
/// block, updated by both, is eliminated last. A ring without a cut is
/// folded into one chain (0, nt - 1, 1, nt - 2, ...: neighbours at most two
/// columns apart, the band two blocks).
#[derive(Default)]
struct FullFilm {
    halves: [band::System; 2],
    /// The columns in order (a chain from the cut, or folded).
    order: Vec<usize>,
    /// Scratch: a column's block in the half being assembled, or NONE.
    slot: Vec<usize>,
}

const NONE: usize = usize::MAX;

impl FullFilm {
    /// Solves for the nodes marked `free` (the others 0) into `p`; false if
    /// the factorization broke down (not positive definite: never for a
    /// film, but then the sweeps take over).
    fn solve(&mut self, it: &Iteration, columns: &[Column], free: &[bool], p: &mut [f64]) -> bool {
        let (nt, nz, m) = (it.nt, it.nz, half(it.nz));
        let band_blocks = self.order_columns(nt, m, free);
        let split = band_blocks == 1 && self.order.len() >= 3;
        let [first, second] = &mut self.halves;
        if split {
            let separator = self.order.len() / 2;
            first.columns.clear();
            first.columns.extend(&self.order[..=separator]);
            second.columns.clear();
            second.columns.extend(self.order[separator..].iter().rev());
        } else {
            first.columns.clone_from(&self.order);
            second.columns.clear();
        }
        let separator = if split { m } else { 0 };
        let band = band_blocks * m;
        assemble(first, it, columns, free, band, true, &mut self.slot);
        assemble(second, it, columns, free, band, false, &mut self.slot);
        if !band::solve_halves(&mut self.halves, separator, band) {
            return false;
        }
        p.iter_mut().for_each(|v| *v = 0.0);
        for h in &self.halves {
            for (b, &i) in h.columns.iter().enumerate() {
                for j in 1..=m {
                    let value = h.rhs[b * m + j - 1];
                    p[j * nt + i] = value;
                    p[(nz - 1 - j) * nt + i] = value;
                }
            }
        }
        true
    }

    /// The columns with a full-film node into `order`, from a cut (a column
    /// all cavitated) around the ring, or folded where there is none; the
    /// band in blocks.
    fn order_columns(&mut self, nt: usize, m: usize, free: &[bool]) -> usize {
        let has_free = |i: usize| (1..=m).any(|j| free[j * nt + i]);
        self.order.clear();
        match (0..nt).find(|&i| !has_free(i)) {
            Some(cut) => {
                let ring = (cut + 1..nt).chain(0..cut);
                self.order.extend(ring.filter(|&i| has_free(i)));
                1
            }
            None => {
                let folded = (0..nt).map(|s| if s % 2 == 0 { s / 2 } else { nt - 1 - s / 2 });
                self.order.extend(folded);
                2
            }
        }
    }
}

/// Fills `system` for its columns (blocks in elimination order): each
/// node's diagonal, source and couplings to later unknowns. The last
/// block's own equations only where `own_last` (a separator's belong to
/// the first half; the second half only adds its updates to them).
fn assemble(
    system: &mut band::System,
    it: &Iteration,
    columns: &[Column],
    free: &[bool],
    band: usize,
    own_last: bool,
    slot: &mut Vec<usize>,
) {
    let (nt, nz) = (it.nt, it.nz);
    let m = half(nz);
    slot.clear();
    slot.resize(nt, NONE);
    for (b, &i) in system.columns.iter().enumerate() {
        slot[i] = b;
    }
    let blocks = system.columns.len();
    system.reset(blocks * m, band);
    let stride = band + 1;
    for (b, &i) in system.columns.iter().enumerate() {
        if b + 1 == blocks && !own_last {
            break;
        }
        let [e, w, north, source, diagonal] = columns[i];
        let (east, west) = (
            if i + 1 == nt { 0 } else { i + 1 },
            if i == 0 { nt - 1 } else { i - 1 },
        );
        for j in 1..=m {
            let (k, r) = (j * nt + i, b * m + j - 1);
            let column = &mut system.factor[r * stride..(r + 1) * stride];
            if !free[k] {
                column[0] = 1.0;
                continue;
            }
            // The middle row of an odd count is its own mirror: its north
            // and south neighbours are one unknown (2 north), the row
            // halved to keep the system symmetric; with an even count the
            // last row's north neighbour is its own mirror.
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
                let later = slot[neighbour];
                if later != NONE && later > b && free[j * nt + neighbour] {
                    column[(later - b) * m] = -c;
                }
            }
            system.rhs[r] = -source * weight;
        }
    }
}
