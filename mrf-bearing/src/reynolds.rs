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

mod active_set;
mod sweeps;
use sweeps::Iteration;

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

/// How a film is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilmMethod {
    /// Projected successive over-relaxation until a sweep changes P by less
    /// than `tolerance` of its peak (the default: every static study, the
    /// equilibrium and the rotor's orbits).
    #[default]
    ProjectedSor,
    /// The primal-dual active-set iteration with an exact (Cholesky) solve
    /// of the full-film nodes, started from the last film's full-film set:
    /// the converged solution of the same discrete problem, independent of
    /// the start, in one factorization for a small move (the plant's films
    /// under Model Exchange and in its Co-Simulation steps).
    /// A nodes leaves or joins the set beyond `tolerance` of the peak
    /// pressure; should the set not settle, the sweeps finish the solve.
    ActiveSet,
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
    pub method: FilmMethod,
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
            method: FilmMethod::ProjectedSor,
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
    // Coefficients per column (east, west, north, source: wedge 6 dH/dtheta
    // and squeeze 12 dH/dtau, diagonal), and each scaled by the diagonal
    // once, so that a sweep is multiply-adds only.
    let (dt2, dz2) = (dt * dt, dz * dz);
    let columns: Vec<active_set::Column> = (0..nt)
        .map(|i| {
            let (e, w) = (g_theta[i] / dt2, g_theta[west_of(i)] / dt2);
            let n = g_z[i] / dz2;
            let squeeze = -(state.vx * cos_node[i] + state.vy * sin_node[i]);
            let source = 6.0 * (h_face[i] - h_face[west_of(i)]) / dt + 12.0 * squeeze;
            [e, w, n, source, e + w + n + n]
        })
        .collect();
    let coefficients: Vec<[f64; 5]> = columns
        .iter()
        .map(|&[e, w, n, source, diagonal]| {
            let inv = 1.0 / diagonal;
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
    let sweeps = match options.method {
        FilmMethod::ActiveSet => {
            let warm = initial_pressure.is_some_and(|p0| p0.len() == nt * nz);
            match iteration.active_set(&mut p, &columns, &coefficients, warm) {
                Some(steps) => steps,
                None => sweep(&iteration, &mut p, &coefficients, true, layout)?,
            }
        }
        FilmMethod::ProjectedSor => {
            let warm = initial_pressure.is_some();
            sweep(&iteration, &mut p, &coefficients, warm, layout)?
        }
    };
    Ok(iteration.film(p, grid, sweeps))
}

/// The projected SOR sweeps from `p` until converged: their count.
fn sweep(
    iteration: &Iteration,
    p: &mut [f64],
    coefficients: &[[f64; 5]],
    warm: bool,
    layout: Layout,
) -> Result<usize, String> {
    let nt = iteration.nt;
    let clamp = iteration.clamp;
    // A cold start iterates for long: there the colour-split sweeps, which
    // vectorize, pay for their change of layout; a warm start (a time step)
    // usually converges in a sweep or two, in place.
    let splittable = nt.is_multiple_of(2) && nt >= 16 && layout == Layout::Fastest;
    Ok(if splittable && (!warm || !clamp) {
        iteration.colour_split(p, coefficients, 0)?
    } else if splittable {
        match iteration.in_place(p, coefficients, WARM_SWEEPS_IN_PLACE)? {
            Some(sweeps) => sweeps,
            None => iteration.colour_split(p, coefficients, WARM_SWEEPS_IN_PLACE)?,
        }
    } else {
        let no_limit = usize::MAX;
        let sweeps = iteration.in_place(p, coefficients, no_limit)?;
        sweeps.expect("in_place ends by converging or with an error")
    })
}

#[cfg(test)]
mod tests;
