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
    let omega = options.relaxation;
    let mut sweeps = 0;
    loop {
        sweeps += 1;
        // Two pairs of running maxima (of the change and of the pressure),
        // for alternate nodes: one chain of max operations per node would
        // bound the sweep by its latency. A maximum does not depend on the
        // order it is taken in, so the result is the same to the bit.
        let mut max_change = [0.0f64; 2];
        let mut max_p = [0.0f64; 2];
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
                let [ae, aw, an, asouth, f] = coefficients[i];
                let gs = ae * east + aw * west + an * north[i] + asouth * south[i] - f;
                let old = *row_i;
                let mut new = old + omega * (gs - old);
                if clamp {
                    new = new.max(0.0);
                }
                max_change[lane] = max_change[lane].max((new - old).abs());
                max_p[lane] = max_p[lane].max(new.abs());
                *row_i = new;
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
        let max_change = max_change[0].max(max_change[1]);
        let max_p = max_p[0].max(max_p[1]);
        if max_change <= options.tolerance * max_p.max(1e-300) {
            break;
        }
        if !max_change.is_finite() {
            return Err(format!(
                "the film pressure is not finite after {sweeps} sweeps (state {state:?})"
            ));
        }
        if sweeps >= options.max_sweeps {
            return Err(format!(
                "no convergence in {sweeps} sweeps (last change {max_change:e} of {max_p:e})"
            ));
        }
    }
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
    Ok(Film {
        options: *options,
        eccentricity: eps,
        length_over_radius,
        pressure: p,
        force_x: fx,
        force_y: fy,
        sweeps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn newtonian(_: f64, _: f64) -> f64 {
        1.0
    }

    /// Raimondi and Boyd, L/D = 1 (REFERENCE.md section 3): S at eccentricity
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
            "the load scales linearly with the viscosity (REFERENCE.md section 3 acceptance)"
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
