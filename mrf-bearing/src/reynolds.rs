//! The finite-length Reynolds equation (eq. 2) for an aligned journal,
//! in the dimensionless form
//!
//! d/dtheta(H^3/mu dP/dtheta) + d/dZ(H^3/mu dP/dZ) = 6 dH/dtheta,
//!
//! with H = h/C = 1 + eps cos(theta) (theta from the maximum film, the
//! journal turning towards increasing theta), Z = z/R in [-L/(2R), L/(2R)],
//! P = p C^2 / (eta0 omega R^2) and mu = eta/eta0 the local relative
//! viscosity. Ambient pressure (0) at both ends, periodic in theta. Central
//! differences with H^3/mu on the cell faces; projected successive
//! over-relaxation.

use std::f64::consts::PI;

/// How the film ruptures where the pressure would fall below ambient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cavitation {
    /// Reynolds (Swift-Stieber): P >= 0 everywhere, imposed during the
    /// iteration, so that the pressure gradient vanishes at the rupture line
    /// and the flow stays continuous (the default).
    #[default]
    Reynolds,
    /// Half-Sommerfeld: solve without the constraint, then clip negative
    /// pressures (quick, and off at rupture).
    HalfSommerfeld,
}

/// Grid and iteration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Nodes around the circumference.
    pub n_theta: usize,
    /// Nodes along the length, both ends included.
    pub n_z: usize,
    pub cavitation: Cavitation,
    /// Stop when the largest change of P in a sweep is below this fraction of the largest P.
    pub tolerance: f64,
    pub max_sweeps: usize,
    pub relaxation: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            n_theta: 180,
            n_z: 31,
            cavitation: Cavitation::Reynolds,
            tolerance: 1e-9,
            max_sweeps: 100_000,
            relaxation: 1.85,
        }
    }
}

/// A solved film.
#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub options: SolverOptions,
    pub eccentricity: f64,
    pub length_over_radius: f64,
    /// P at node (i, j), index j * n_theta + i.
    pub pressure: Vec<f64>,
    /// The x and y components of the film force on the journal (eqs. 3-4),
    /// in units of eta0 omega R^4 / C^2.
    pub force_x: f64,
    pub force_y: f64,
    pub sweeps: usize,
}

impl Film {
    /// The load the film carries, |F|, in units of eta0 omega R^4 / C^2.
    pub fn load(&self) -> f64 {
        self.force_x.hypot(self.force_y)
    }

    /// Sommerfeld number S = (R/C)^2 eta0 N / (W / (L D)), N in rev/s:
    /// S = L / (pi R W_dimensionless).
    pub fn sommerfeld_number(&self) -> f64 {
        self.length_over_radius / (PI * self.load())
    }

    /// Largest dimensionless pressure.
    pub fn max_pressure(&self) -> f64 {
        self.pressure.iter().copied().fold(0.0, f64::max)
    }
}

/// Position and velocity of the journal centre, dimensionless: x, y in
/// units of the radial clearance C (x horizontal, y vertical up), vx, vy =
/// (dx/dt, dy/dt) / (C omega). The journal turns counter-clockwise, towards
/// increasing theta, measured from +x.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JournalState {
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
}

impl JournalState {
    pub fn eccentricity(&self) -> f64 {
        self.x.hypot(self.y)
    }

    /// H = h / C at angle theta: the gap closes in the direction of the displacement.
    pub fn film(&self, theta: f64) -> f64 {
        1.0 - self.x * theta.cos() - self.y * theta.sin()
    }
}

/// Solves the film at eccentricity ratio `eps` (0 <= eps < 1) for a bearing
/// of length-to-radius ratio `length_over_radius`, with relative viscosity
/// `mu(theta, H)` (1 for a Newtonian film at eta0). The viscosity may vary
/// around the circumference and with the gap, not along the length (the
/// coil's field is uniform along the bearing): every coefficient of the
/// discrete equation is then the same along a column of nodes. The film starts at the
/// maximum gap, theta = 0 (as Raimondi and Boyd's), i.e. the journal is
/// displaced towards -x.
pub fn solve(
    eps: f64,
    length_over_radius: f64,
    options: &SolverOptions,
    mu: &dyn Fn(f64, f64) -> f64,
) -> Result<Film, String> {
    solve_state(
        &JournalState {
            x: -eps,
            ..Default::default()
        },
        length_over_radius,
        options,
        mu,
    )
}

/// Solves the film for a journal at `state` (position and squeeze velocity).
pub fn solve_state(
    state: &JournalState,
    length_over_radius: f64,
    options: &SolverOptions,
    mu: &dyn Fn(f64, f64) -> f64,
) -> Result<Film, String> {
    solve_state_from(state, length_over_radius, options, mu, None)
}

/// The angles of a ring of `n_theta` columns and their cosines and sines,
/// at the nodes and at the faces between them: what every film on that grid
/// needs, computed once for a sequence of films (a time simulation).
#[derive(Debug, Clone, PartialEq)]
pub struct FilmGrid {
    n_theta: usize,
    cos_node: Vec<f64>,
    sin_node: Vec<f64>,
    cos_face: Vec<f64>,
    sin_face: Vec<f64>,
}

impl FilmGrid {
    pub fn new(n_theta: usize) -> Self {
        let dt = 2.0 * PI / n_theta as f64;
        let (sin_node, cos_node) = (0..n_theta).map(|i| (i as f64 * dt).sin_cos()).unzip();
        let (sin_face, cos_face) = (0..n_theta)
            .map(|i| ((i as f64 + 0.5) * dt).sin_cos())
            .unzip();
        Self {
            n_theta,
            cos_node,
            sin_node,
            cos_face,
            sin_face,
        }
    }

    pub fn n_theta(&self) -> usize {
        self.n_theta
    }
}

/// [`solve_state`] starting the iteration from `initial_pressure` (a
/// previous film on the same grid, e.g. the last time step's): a journal
/// that moved a little converges in a fraction of the sweeps.
pub fn solve_state_from(
    state: &JournalState,
    length_over_radius: f64,
    options: &SolverOptions,
    mu: &dyn Fn(f64, f64) -> f64,
    initial_pressure: Option<&[f64]>,
) -> Result<Film, String> {
    let grid = FilmGrid::new(options.n_theta);
    solve_state_on(
        &grid,
        state,
        length_over_radius,
        options,
        mu,
        initial_pressure,
    )
}

/// [`solve_state_from`] on a grid whose angles are already computed (it must
/// have `options.n_theta` columns).
pub fn solve_state_on(
    grid: &FilmGrid,
    state: &JournalState,
    length_over_radius: f64,
    options: &SolverOptions,
    mu: &dyn Fn(f64, f64) -> f64,
    initial_pressure: Option<&[f64]>,
) -> Result<Film, String> {
    solve_with(
        grid,
        state,
        length_over_radius,
        options,
        mu,
        initial_pressure,
        Layout::Fastest,
    )
}

/// How the sweeps hold the pressure field: the same operations, node for
/// node, either way, so the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    /// Colour-split (vectorized) where the ring allows and the solve is long:
    /// every cold start; a warm start after [`WARM_SWEEPS_IN_PLACE`] sweeps.
    Fastest,
    /// In place throughout (the reference the other is tested against).
    #[cfg(test)]
    InPlace,
}

/// In-place sweeps a warm start gets before it changes to the colour-split
/// layout: a time step converges within them (a sweep or two); a solve to a
/// tight tolerance (Model Exchange: 1e-14) goes on for tens of sweeps,
/// which then run vectorized.
const WARM_SWEEPS_IN_PLACE: usize = 4;

fn solve_with(
    grid: &FilmGrid,
    state: &JournalState,
    length_over_radius: f64,
    options: &SolverOptions,
    mu: &dyn Fn(f64, f64) -> f64,
    initial_pressure: Option<&[f64]>,
    layout: Layout,
) -> Result<Film, String> {
    if grid.n_theta != options.n_theta {
        return Err(format!(
            "the film grid has {} columns, the options {}",
            grid.n_theta, options.n_theta
        ));
    }
    let eps = state.eccentricity();
    if !(0.0..1.0).contains(&eps) {
        return Err(format!("eccentricity ratio {eps} must be in [0, 1)"));
    }
    if ![state.vx, state.vy].iter().all(|v| v.is_finite()) {
        return Err("journal velocity is not finite".into());
    }
    if !(length_over_radius > 0.0 && length_over_radius.is_finite()) {
        return Err(format!(
            "length over radius {length_over_radius} must be positive"
        ));
    }
    let (nt, nz) = (options.n_theta, options.n_z);
    if nt < 8 || nz < 3 {
        return Err(format!("grid {nt} x {nz} is too coarse (at least 8 x 3)"));
    }
    let dt = 2.0 * PI / nt as f64;
    let dz = length_over_radius / (nz - 1) as f64;
    let theta = |i: f64| i * dt;
    // Everything that depends on theta only, once per column: H at the
    // nodes and at the faces i + 1/2, from the grid's cosines and sines.
    let (cos_node, sin_node) = (&grid.cos_node, &grid.sin_node);
    let h_node: Vec<f64> = (0..nt)
        .map(|i| 1.0 - state.x * cos_node[i] - state.y * sin_node[i])
        .collect();
    let h_face: Vec<f64> = (0..nt)
        .map(|i| 1.0 - state.x * grid.cos_face[i] - state.y * grid.sin_face[i])
        .collect();
    let west_of = |i: usize| if i == 0 { nt - 1 } else { i - 1 };
    // Flow conductances H^3/mu on the faces of a column: theta faces
    // (i + 1/2) and z faces (i, j + 1/2), the same for every j.
    let g_theta: Vec<f64> = (0..nt)
        .map(|i| h_face[i].powi(3) / mu(theta(i as f64 + 0.5), h_face[i]))
        .collect();
    let g_z: Vec<f64> = (0..nt)
        .map(|i| h_node[i].powi(3) / mu(theta(i as f64), h_node[i]))
        .collect();
    // Coefficients per column (east, west, north, south, source: wedge
    // 6 dH/dtheta and squeeze 12 dH/dtau), each scaled by the diagonal once,
    // so that a sweep is multiply-adds only.
    let (dt2, dz2) = (dt * dt, dz * dz);
    let coefficients: Vec<[f64; 5]> = (0..nt)
        .map(|i| {
            let (e, w) = (g_theta[i] / dt2, g_theta[west_of(i)] / dt2);
            let n = g_z[i] / dz2;
            let inv = 1.0 / (e + w + n + n);
            let squeeze = -(state.vx * cos_node[i] + state.vy * sin_node[i]);
            let source = 6.0 * (h_face[i] - h_face[west_of(i)]) / dt + 12.0 * squeeze;
            [e * inv, w * inv, n * inv, n * inv, source * inv]
        })
        .collect();
    let mut p = match initial_pressure {
        Some(p0) if p0.len() == nt * nz && options.cavitation == Cavitation::Reynolds => {
            p0.to_vec()
        }
        _ => vec![0.0; nt * nz],
    };
    let clamp = options.cavitation == Cavitation::Reynolds;
    let iteration = Iteration {
        nt,
        nz,
        dt,
        dz,
        eps,
        length_over_radius,
        omega: options.relaxation,
        clamp,
        options,
        state,
    };
    // A cold start iterates for long: there the colour-split sweeps, which
    // vectorize, pay for their change of layout; a warm start (a time step)
    // usually converges in a sweep or two, in place.
    let splittable = nt % 2 == 0 && nt >= 16 && layout == Layout::Fastest;
    let sweeps = if splittable && (initial_pressure.is_none() || !clamp) {
        iteration.colour_split(&mut p, &coefficients, 0)?
    } else if splittable {
        match iteration.in_place(&mut p, &coefficients, WARM_SWEEPS_IN_PLACE)? {
            Some(sweeps) => sweeps,
            None => iteration.colour_split(&mut p, &coefficients, WARM_SWEEPS_IN_PLACE)?,
        }
    } else {
        let no_limit = usize::MAX;
        let sweeps = iteration.in_place(&mut p, &coefficients, no_limit)?;
        sweeps.expect("in_place ends by converging or with an error")
    };
    Ok(iteration.film(p, grid, sweeps))
}

impl Iteration<'_> {
    /// The sweeps on `p` in natural order: red-black on an even ring,
    /// lexicographic on an odd one; the sweep count once converged, or None
    /// after `limit` sweeps without.
    fn in_place(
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
    fn film(&self, mut p: Vec<f64>, grid: &FilmGrid, sweeps: usize) -> Film {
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
struct Iteration<'a> {
    nt: usize,
    nz: usize,
    /// The node spacings around the ring and along the length.
    dt: f64,
    dz: f64,
    eps: f64,
    length_over_radius: f64,
    omega: f64,
    clamp: bool,
    options: &'a SolverOptions,
    state: &'a JournalState,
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
    fn colour_split(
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

#[cfg(test)]
mod tests {
    use super::*;

    fn newtonian(_: f64, _: f64) -> f64 {
        1.0
    }

    /// A cold start runs the colour-split (vectorized) sweeps, a start from
    /// a given field the in-place ones: from the same zero field they must
    /// give the same film to the bit (pressure, forces, sweep count), on
    /// rings whose runs end in every remainder of the vector lanes.
    #[test]
    fn colour_split_sweeps_give_the_in_place_bits() {
        let mu = |theta: f64, h: f64| {
            if theta.sin() < 0.0 {
                1.0 + 0.4 * h
            } else {
                1.0
            }
        };
        for (n_theta, n_z) in [(16, 5), (36, 7), (60, 11), (58, 9), (120, 21)] {
            let options = SolverOptions {
                n_theta,
                n_z,
                tolerance: 1e-8,
                ..Default::default()
            };
            let state = JournalState {
                x: 0.2,
                y: -0.5,
                vx: 0.01,
                vy: -0.02,
            };
            let cold = solve_state(&state, 2.0, &options, &mu).unwrap();
            let zeros = vec![0.0; n_theta * n_z];
            let in_place = solve_state_from(&state, 2.0, &options, &mu, Some(&zeros)).unwrap();
            let bits = |f: &Film| f.pressure.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&cold), bits(&in_place), "{n_theta} x {n_z}");
            assert_eq!(
                (cold.force_x.to_bits(), cold.force_y.to_bits(), cold.sweeps),
                (
                    in_place.force_x.to_bits(),
                    in_place.force_y.to_bits(),
                    in_place.sweeps
                )
            );
            assert!(
                cold.sweeps > 10 && cold.load() > 0.0,
                "a real solve: {} sweeps",
                cold.sweeps
            );
        }
    }

    /// A warm start (Reynolds cavitation, the films of a time step or of
    /// Model Exchange) changes to the colour-split layout after
    /// WARM_SWEEPS_IN_PLACE sweeps; pressure, forces and sweep count stay
    /// those of sweeping in place throughout, for a solve that converges
    /// within those sweeps and for ones that go on (tight tolerances).
    #[test]
    fn warm_starts_give_the_in_place_bits_whatever_the_layout() {
        let mu = |_: f64, h: f64| 1.0 + 0.3 * h;
        for (n_theta, n_z, tolerance) in [
            (60, 11, 1e-6),
            (60, 11, 1e-14),
            (58, 9, 1e-14),
            (36, 7, 1e-12),
        ] {
            let options = SolverOptions {
                n_theta,
                n_z,
                tolerance,
                ..Default::default()
            };
            let at = |dx: f64| JournalState {
                x: 0.3 + dx,
                y: -0.45,
                vx: 0.005,
                vy: -0.01,
            };
            let start = solve_state(&at(0.0), 2.0, &options, &mu).unwrap();
            let grid = FilmGrid::new(n_theta);
            let warm = |layout| {
                solve_with(
                    &grid,
                    &at(1e-4),
                    2.0,
                    &options,
                    &mu,
                    Some(&start.pressure),
                    layout,
                )
                .unwrap()
            };
            let (fastest, in_place) = (warm(Layout::Fastest), warm(Layout::InPlace));
            let bits = |f: &Film| {
                let p: Vec<u64> = f.pressure.iter().map(|p| p.to_bits()).collect();
                (p, f.force_x.to_bits(), f.force_y.to_bits(), f.sweeps)
            };
            assert_eq!(
                bits(&fastest),
                bits(&in_place),
                "{n_theta} x {n_z}, {tolerance:e}"
            );
            if tolerance < 1e-10 {
                assert!(
                    fastest.sweeps > WARM_SWEEPS_IN_PLACE,
                    "{n_theta} x {n_z}: {} sweeps do not reach the change of layout",
                    fastest.sweeps
                );
            }
        }
    }

    /// Raimondi and Boyd, L/D = 1 (docs/REFERENCE.md section 3): S at eccentricity
    /// ratio 0.1 ... 0.97, within 2 % with Reynolds cavitation.
    #[test]
    fn sommerfeld_numbers_match_raimondi_and_boyd() {
        let table = [
            (0.1, 1.33),
            (0.2, 0.631),
            (0.4, 0.264),
            (0.6, 0.121),
            (0.8, 0.0446),
            (0.9, 0.0188),
            (0.97, 0.00474),
        ];
        for (eps, s_ref) in table {
            let n_theta = if eps > 0.85 { 720 } else { 180 };
            let options = SolverOptions {
                n_theta,
                ..Default::default()
            };
            let film = solve(eps, 2.0, &options, &newtonian).unwrap();
            let s = film.sommerfeld_number();
            assert!(
                (s / s_ref - 1.0).abs() < 0.02,
                "eps {eps}: S = {s:.5} vs {s_ref} ({} sweeps)",
                film.sweeps
            );
        }
    }

    /// Grid convergence at eps = 0.6: the error shrinks as the grid is refined
    /// (about second order) and the fine grid is within 1 % of Raimondi and Boyd.
    #[test]
    fn grid_convergence() {
        let s = |n_theta, n_z| {
            solve(
                0.6,
                2.0,
                &SolverOptions {
                    n_theta,
                    n_z,
                    ..Default::default()
                },
                &newtonian,
            )
            .unwrap()
            .sommerfeld_number()
        };
        let (coarse, mid, fine) = (s(45, 11), s(90, 21), s(180, 41));
        let (d1, d2) = ((coarse - mid).abs(), (mid - fine).abs());
        assert!(d2 < 0.5 * d1, "changes {d1:e} then {d2:e}");
        assert!((fine / 0.121 - 1.0).abs() < 0.01, "{fine}");
    }

    #[test]
    fn load_scales_with_viscosity_and_cavitation_matters() {
        let options = SolverOptions::default();
        let one = solve(0.6, 2.0, &options, &newtonian).unwrap();
        let thick = solve(0.6, 2.0, &options, &|_, _| 2.0).unwrap();
        assert!(
            (thick.load() / one.load() - 2.0).abs() < 1e-6,
            "the load scales linearly with the viscosity (docs/REFERENCE.md section 3 acceptance)"
        );
        let half = solve(
            0.6,
            2.0,
            &SolverOptions {
                cavitation: Cavitation::HalfSommerfeld,
                ..options
            },
            &newtonian,
        )
        .unwrap();
        assert!((half.load() / one.load() - 1.0).abs() > 0.01);
        assert!(one.pressure.iter().all(|&p| p >= 0.0));
        assert!(solve(1.0, 2.0, &options, &newtonian).is_err());
    }
}
