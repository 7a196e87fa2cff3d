//! The projected SOR sweeps of one film: in place (red-black or
//! lexicographic) and colour-split (vectorized), to the same bits, and the
//! film's forces from the converged pressure.

use super::*;

impl Iteration<'_> {
    /// The sweeps on `p` in natural order: red-black on an even ring,
    /// lexicographic on an odd one; the sweep count once converged, or None
    /// after `limit` sweeps without.
    pub(super) fn in_place(
        &self,
        p: &mut [f64],
        coefficients: &[[f64; 5]],
        limit: usize,
    ) -> Result<Option<usize>, String> {
        let (nt, nz) = (self.nt, self.nz);
        let mut sweeps = 0;
        loop {
            if sweeps == limit {
                return Ok(None);
            }
            sweeps += 1;
            // Two lanes of running maxima, for alternate nodes (`record`).
            let mut maxima = [[0.0f64; 2]; 2];
            // Red-black ordering when the ring has an even node count: the nodes
            // of one colour do not depend on each other, so a sweep has no long
            // dependency chain (same convergence rate as the lexicographic order).
            let (colours, stride) = if nt % 2 == 0 { (2, 2) } else { (1, 1) };
            for (colour, j) in (0..colours).flat_map(|c| (1..nz - 1).map(move |j| (c, j))) {
                // The row and its neighbours as slices of length nt: no index
                // checks inside the row.
                let (before, rest) = p.split_at_mut(j * nt);
                let (row, after) = rest.split_at_mut(nt);
                let (south, north) = (&before[(j - 1) * nt..], &after[..nt]);
                let first = if stride == 2 { (colour + j) % 2 } else { 0 };
                let coefficients = &coefficients[..nt];
                let mut relax = |i: usize, east: f64, west: f64, row_i: &mut f64, lane: usize| {
                    let old = *row_i;
                    *row_i = self.relax(old, coefficients[i], [east, west, north[i], south[i]]);
                    record(&mut maxima, lane, old, *row_i);
                };
                // The ends of the ring wrap around; the nodes between do not.
                if first == 0 {
                    let (east, west) = (row[1], row[nt - 1]);
                    relax(0, east, west, &mut row[0], 0);
                }
                let last = nt - 1;
                let start = if first == 0 { stride } else { first };
                // Two nodes at a time, each into its own pair of maxima.
                let mut i = start;
                while i + stride < last {
                    let (east, west) = (row[i + 1], row[i - 1]);
                    relax(i, east, west, &mut row[i], 0);
                    let k = i + stride;
                    let (east, west) = (row[k + 1], row[k - 1]);
                    relax(k, east, west, &mut row[k], 1);
                    i += 2 * stride;
                }
                if i < last {
                    let (east, west) = (row[i + 1], row[i - 1]);
                    relax(i, east, west, &mut row[i], 0);
                }
                if (last - first) % stride == 0 && last != 0 {
                    let (east, west) = (row[0], row[last - 1]);
                    relax(last, east, west, &mut row[last], 1);
                }
            }
            if self.converged(reduce(&maxima), sweeps)? {
                return Ok(Some(sweeps));
            }
        }
    }
}

impl Iteration<'_> {
    /// The film from its converged pressure: the forces (eqs. 3-4).
    pub(super) fn film(&self, mut p: Vec<f64>, grid: &FilmGrid, sweeps: usize) -> Film {
        let (nt, nz, clamp, options) = (self.nt, self.nz, self.clamp, self.options);
        let (dt, dz) = (self.dt, self.dz);
        let (cos_node, sin_node) = (&grid.cos_node, &grid.sin_node);
        if !clamp {
            p.iter_mut().for_each(|v| *v = v.max(0.0));
        }
        // The pressure pushes the journal along -n, n = (cos, sin)(theta) (eqs. 3-4).
        let (mut fx, mut fy) = (0.0, 0.0);
        for j in 1..nz - 1 {
            for i in 0..nt {
                let a = p[j * nt + i] * dt * dz;
                fx -= a * cos_node[i];
                fy -= a * sin_node[i];
            }
        }
        Film {
            options: *options,
            eccentricity: self.eps,
            length_over_radius: self.length_over_radius,
            pressure: p,
            force_x: fx,
            force_y: fy,
            sweeps,
        }
    }
}

/// One film's projected SOR iteration: the grid, the relaxation, when to stop.
pub(super) struct Iteration<'a> {
    pub(super) nt: usize,
    pub(super) nz: usize,
    /// The node spacings around the ring and along the length.
    pub(super) dt: f64,
    pub(super) dz: f64,
    pub(super) eps: f64,
    pub(super) length_over_radius: f64,
    pub(super) omega: f64,
    pub(super) clamp: bool,
    pub(super) options: &'a SolverOptions,
    pub(super) state: &'a JournalState,
}

/// Takes one relaxed node (`old` -> `new`) into lane `lane` of the running
/// maxima of the change and of the pressure. Several lanes, for successive
/// nodes, keep the chains of max operations independent (one chain would
/// bound the sweep by its latency); a maximum does not depend on the order
/// it is taken in, so the result is the same to the bit.
#[inline(always)]
fn record<const N: usize>(maxima: &mut [[f64; N]; 2], lane: usize, old: f64, new: f64) {
    maxima[0][lane] = maxima[0][lane].max((new - old).abs());
    maxima[1][lane] = maxima[1][lane].max(new.abs());
}

/// The largest change and the largest pressure of a sweep, from its lanes.
fn reduce<const N: usize>(maxima: &[[f64; N]; 2]) -> [f64; 2] {
    maxima.map(|lanes| lanes.iter().copied().fold(0.0, f64::max))
}

/// Nodes relaxed together in a vectorized run: two AVX2 registers of four
/// doubles, so that the running maxima form two independent chains (one
/// chain of max operations would bound the run by its latency).
const LANES: usize = 8;

impl Iteration<'_> {
    /// Whether the sweeps have converged, given the largest change and the
    /// largest pressure of the last; an error if they diverged or ran out.
    fn converged(&self, [max_change, max_p]: [f64; 2], sweeps: usize) -> Result<bool, String> {
        if max_change <= self.options.tolerance * max_p.max(1e-300) {
            return Ok(true);
        }
        if !max_change.is_finite() {
            return Err(format!(
                "the film pressure is not finite after {sweeps} sweeps (state {:?})",
                self.state
            ));
        }
        if sweeps >= self.options.max_sweeps {
            return Err(format!(
                "no convergence in {sweeps} sweeps (last change {max_change:e} of {max_p:e})"
            ));
        }
        Ok(false)
    }

    /// One node relaxed from its neighbours: the arithmetic of the in-place
    /// sweep, operation for operation.
    #[inline(always)]
    fn relax(
        &self,
        old: f64,
        [e, w, n, s, f]: [f64; 5],
        [east, west, north, south]: [f64; 4],
    ) -> f64 {
        let gs = e * east + w * west + n * north + s * south - f;
        let new = old + self.omega * (gs - old);
        if self.clamp {
            new.max(0.0)
        } else {
            new
        }
    }

    /// The red-black sweeps with each colour in an array of its own, row by
    /// row (node (i, j) has colour (i + j) % 2 and index j * nt/2 + i/2
    /// there): a colour's nodes depend only on the other colour, so a row of
    /// one colour is a run of independent nodes, which the compiler
    /// vectorizes (for AVX2 where the CPU has it). The same operations on
    /// the same values as the in-place sweep, in an order that cannot change
    /// them, so the same bits. `p` is in natural order before and after;
    /// `done` sweeps were made before (they count towards the limit and the
    /// total returned).
    pub(super) fn colour_split(
        &self,
        p: &mut [f64],
        coefficients: &[[f64; 5]],
        done: usize,
    ) -> Result<usize, String> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { self.colour_split_avx2(p, coefficients, done) };
        }
        self.colour_split_portable(p, coefficients, done)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn colour_split_avx2(
        &self,
        p: &mut [f64],
        coefficients: &[[f64; 5]],
        done: usize,
    ) -> Result<usize, String> {
        self.colour_split_portable(p, coefficients, done)
    }

    #[inline(always)]
    fn colour_split_portable(
        &self,
        p: &mut [f64],
        coefficients: &[[f64; 5]],
        done: usize,
    ) -> Result<usize, String> {
        let (nt, nz) = (self.nt, self.nz);
        let m = nt / 2;
        let mut colours = [vec![0.0; m * nz], vec![0.0; m * nz]];
        for (j, row) in p.chunks_exact(nt).enumerate() {
            for (k, pair) in row.chunks_exact(2).enumerate() {
                // i = 2k has colour j % 2, i = 2k + 1 the other.
                colours[j % 2][j * m + k] = pair[0];
                colours[1 - j % 2][j * m + k] = pair[1];
            }
        }
        // The coefficients of the nodes i = 2k + parity, one array per kind.
        let by_parity = |parity: usize| -> [Vec<f64>; 5] {
            std::array::from_fn(|kind| {
                coefficients[..nt]
                    .iter()
                    .skip(parity)
                    .step_by(2)
                    .map(|c| c[kind])
                    .collect()
            })
        };
        let parities = [by_parity(0), by_parity(1)];
        let mut sweeps = done;
        loop {
            sweeps += 1;
            let mut maxima = [[0.0f64; LANES]; 2];
            for colour in 0..2 {
                let [red, black] = &mut colours;
                let (this, other) = if colour == 0 {
                    (red, &*black)
                } else {
                    (black, &*red)
                };
                for j in 1..nz - 1 {
                    let parity = (colour + j) % 2;
                    let row = &mut this[j * m..(j + 1) * m];
                    let around = [
                        &other[j * m..(j + 1) * m],
                        &other[(j + 1) * m..(j + 2) * m],
                        &other[(j - 1) * m..j * m],
                    ];
                    self.relax_run(row, around, &parities[parity], parity, &mut maxima);
                }
            }
            if self.converged(reduce(&maxima), sweeps)? {
                break;
            }
        }
        for (j, row) in p.chunks_exact_mut(nt).enumerate() {
            for (k, pair) in row.chunks_exact_mut(2).enumerate() {
                pair[0] = colours[j % 2][j * m + k];
                pair[1] = colours[1 - j % 2][j * m + k];
            }
        }
        Ok(sweeps)
    }

    /// One colour's nodes of one row, i = 2k + parity. `around` is the other
    /// colour's row j (whose nodes k and k - 1, or k + 1 and k, are the
    /// east and west neighbours, wrapping around the ring), row j + 1 and
    /// row j - 1 (node k the north and south neighbour).
    #[inline(always)]
    fn relax_run(
        &self,
        row: &mut [f64],
        [beside, north, south]: [&[f64]; 3],
        c: &[Vec<f64>; 5],
        parity: usize,
        maxima: &mut [[f64; LANES]; 2],
    ) {
        let m = row.len();
        let mut node = |k: usize, east: f64, west: f64, lane: usize, row: &mut [f64]| {
            let old = row[k];
            let coefficient = [c[0][k], c[1][k], c[2][k], c[3][k], c[4][k]];
            row[k] = self.relax(old, coefficient, [east, west, north[k], south[k]]);
            record(maxima, lane, old, row[k]);
        };
        // The node whose neighbour is across the seam of the ring.
        node(
            if parity == 0 { 0 } else { m - 1 },
            beside[0],
            beside[m - 1],
            0,
            row,
        );
        // The run between: east beside[k + parity], west beside[k + parity - 1];
        // every slice cut to the run's length, so no index is checked in it.
        let (start, n) = (1 - parity, m - 1);
        let run = start..start + n;
        let row = &mut row[run.clone()];
        let east = &beside[start + parity..start + parity + n];
        let west = &beside[start + parity - 1..start + parity - 1 + n];
        let (north, south) = (&north[run.clone()], &south[run.clone()]);
        let c: [&[f64]; 5] = std::array::from_fn(|kind| &c[kind][run.clone()]);
        let lanes = |s: &[f64], at: usize| -> [f64; LANES] {
            s[at..at + LANES].try_into().expect("LANES values")
        };
        let whole = n - n % LANES;
        for at in (0..whole).step_by(LANES) {
            let old = lanes(row, at);
            let (ce, cw, cn, cs, cf) = (
                lanes(c[0], at),
                lanes(c[1], at),
                lanes(c[2], at),
                lanes(c[3], at),
                lanes(c[4], at),
            );
            let (e, w, no, so) = (
                lanes(east, at),
                lanes(west, at),
                lanes(north, at),
                lanes(south, at),
            );
            let mut new = [0.0; LANES];
            for l in 0..LANES {
                new[l] = self.relax(
                    old[l],
                    [ce[l], cw[l], cn[l], cs[l], cf[l]],
                    [e[l], w[l], no[l], so[l]],
                );
                record(maxima, l, old[l], new[l]);
            }
            row[at..at + LANES].copy_from_slice(&new);
        }
        for k in whole..n {
            let old = row[k];
            row[k] = self.relax(
                old,
                [c[0][k], c[1][k], c[2][k], c[3][k], c[4][k]],
                [east[k], west[k], north[k], south[k]],
            );
            record(maxima, 0, old, row[k]);
        }
    }
}
