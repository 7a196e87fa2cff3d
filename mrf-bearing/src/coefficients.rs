//! Film forces in physical units, the static equilibrium under a load, and
//! the eight stiffness and damping coefficients (eqs. 6-7).
//!
//! Frame: x horizontal, y vertical up, the journal turning counter-clockwise
//! seen from the drive end; the static load pulls the journal down (-y).
//! K = -dF/dq and C = -dF/dq_dot of the film force on the journal, so a
//! stable film has positive direct terms. (The paper's eq. 12 has y downwards:
//! there the cross terms change sign.)

use crate::mrf::{yield_stress_pa, ZeroField};
use crate::reynolds::{solve_state_on, Film, FilmGrid, JournalState, SolverOptions};
use std::f64::consts::PI;

/// Geometry and fluid of a plain journal bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearing {
    pub diameter_m: f64,
    pub length_m: f64,
    pub radial_clearance_m: f64,
    /// Viscosity without field eta0 [Pa s].
    pub viscosity_pa_s: f64,
}

impl Bearing {
    /// The paper's Table 1: D = L = 60 mm, C = 0.1 mm, MRF-132DG at 0.11 Pa s.
    pub const TABLE1: Bearing = Bearing {
        diameter_m: 0.060,
        length_m: 0.060,
        radial_clearance_m: 0.1e-3,
        viscosity_pa_s: 0.11,
    };

    pub fn radius_m(&self) -> f64 {
        0.5 * self.diameter_m
    }

    pub fn validate(&self) -> Result<(), String> {
        require_positive(
            "",
            &[
                ("diameter", self.diameter_m),
                ("length", self.length_m),
                ("radial clearance", self.radial_clearance_m),
                ("viscosity", self.viscosity_pa_s),
            ],
        )
    }
}

/// Err naming the first (name, value) that is not a finite positive number;
/// `prefix` (e.g. "rotor ") goes before the name.
pub(crate) fn require_positive(prefix: &str, values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
        Some((name, v)) => Err(format!("{prefix}{name} = {v} must be a positive number")),
        None => Ok(()),
    }
}

/// Speed, static load and field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    pub speed_rpm: f64,
    /// Downward static load on this bearing [N].
    pub load_n: f64,
    /// Flux density in the loaded (lower) half of the film [T]; 0 above.
    pub flux_density_t: f64,
    pub zero_field: ZeroField,
}

impl OperatingPoint {
    pub fn omega_rad_s(&self) -> f64 {
        self.speed_rpm * 2.0 * PI / 60.0
    }
}

/// Force scale eta0 omega R^4 / C^2 [N] of the dimensionless film forces.
fn force_scale(b: &Bearing, op: &OperatingPoint) -> f64 {
    b.viscosity_pa_s * op.omega_rad_s() * b.radius_m().powi(4) / b.radial_clearance_m.powi(2)
}

/// The relative viscosity mu = eta / eta0 of the Bingham film (eq. 11) with
/// the shear rate of the journal surface over the local film, U / h: in the
/// lower half (sin theta < 0) mu = 1 + tau0 C H / (eta0 omega R), above 1.
fn relative_viscosity(b: &Bearing, op: &OperatingPoint) -> impl Fn(f64, f64) -> f64 {
    let tau0 = yield_stress_pa(op.flux_density_t, op.zero_field);
    let k = tau0 * b.radial_clearance_m / (b.viscosity_pa_s * op.omega_rad_s() * b.radius_m());
    // The lower half, where sin(theta) < 0 (theta in (pi, 2 pi) modulo 2 pi):
    // a comparison rather than a sine, the solver calls this at every face.
    move |theta: f64, h: f64| {
        use std::f64::consts::{PI, TAU};
        let lower = if (0.0..TAU).contains(&theta) {
            theta > PI
        } else {
            theta.rem_euclid(TAU) > PI
        };
        if lower {
            1.0 + k * h
        } else {
            1.0
        }
    }
}

/// The film at a dimensionless journal state, and its force [N] on the journal.
pub fn film_force(
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
) -> Result<(Film, [f64; 2]), String> {
    film_force_from(b, op, state, options, None)
}

/// [`film_force`] with the pressure iteration started from a previous film
/// on the same grid (see [`crate::reynolds::solve_state_from`]).
pub fn film_force_from(
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
    initial_pressure: Option<&[f64]>,
) -> Result<(Film, [f64; 2]), String> {
    let grid = FilmGrid::new(options.n_theta);
    film_force_on(&grid, b, op, state, options, initial_pressure)
}

/// [`film_force_from`] on a grid whose angles are already computed.
pub fn film_force_on(
    grid: &FilmGrid,
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
    initial_pressure: Option<&[f64]>,
) -> Result<(Film, [f64; 2]), String> {
    b.validate()?;
    if !(op.speed_rpm > 0.0 && op.speed_rpm.is_finite()) {
        return Err(format!("speed {} rpm must be positive", op.speed_rpm));
    }
    let film = solve_state_on(
        grid,
        state,
        b.length_m / b.radius_m(),
        options,
        &relative_viscosity(b, op),
        initial_pressure,
    )?;
    let s = force_scale(b, op);
    let f = [film.force_x * s, film.force_y * s];
    Ok((film, f))
}

/// The static equilibrium of the journal under the operating point's load.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    pub state: JournalState,
    pub eccentricity_ratio: f64,
    /// Angle between the load line (-y) and the line of centres [deg], in the direction of rotation.
    pub attitude_angle_deg: f64,
    pub min_film_thickness_m: f64,
    pub max_pressure_pa: f64,
    /// Viscous friction torque on the journal, full film assumed [N m].
    pub friction_torque_nm: f64,
    pub power_loss_w: f64,
    pub newton_iterations: usize,
}

/// Newton iteration on the journal position until the film force balances
/// the load (to 1e-8 of it).
pub fn equilibrium(
    b: &Bearing,
    op: &OperatingPoint,
    options: &SolverOptions,
) -> Result<Equilibrium, String> {
    if !(op.load_n > 0.0 && op.load_n.is_finite()) {
        return Err(format!("load {} N must be positive", op.load_n));
    }
    let start = JournalState {
        x: 0.0,
        y: -0.3,
        ..Default::default()
    };
    // Newton with a line search from the usual start; where it cannot reach
    // the load (coarse grids, heavy loads, strong fields), continuation in the
    // load from a light one, each stage started from the last.
    let mut budget = 400;
    let direct = newton(b, op, options, start, &mut budget);
    let (s, iterations) = match direct? {
        Some(found) => found,
        None => continuation(b, op, options, start, &mut budget)?
            .ok_or_else(|| no_equilibrium(b, op, options))?,
    };
    summarize(b, op, s, options, iterations)
}

/// The eccentricity ratio at which a journal is taken to touch the bearing:
/// no equilibrium beyond it, and a moving journal that reaches it ends the
/// nonlinear simulation (the film breaks down).
pub const MAX_ECCENTRICITY: f64 = 0.995;

/// Damped Newton on the force balance from `s`, with a backtracking line
/// search on the residual (Armijo) that keeps the journal inside
/// [`MAX_ECCENTRICITY`]. Some((state, iterations)) when the residual falls
/// below 1e-8 of the load; None when it stalls or `budget` film-force
/// iterations run out.
fn newton(
    b: &Bearing,
    op: &OperatingPoint,
    options: &SolverOptions,
    mut s: JournalState,
    budget: &mut usize,
) -> Result<Option<(JournalState, usize)>, String> {
    let force = |s: &JournalState| film_force(b, op, s, options).map(|(_, f)| f);
    let residual = |s: &JournalState| -> Result<[f64; 2], String> {
        let f = force(s)?;
        Ok([f[0], f[1] - op.load_n])
    };
    let norm = |r: [f64; 2]| r[0].hypot(r[1]);
    let delta = 1e-6;
    let mut r = residual(&s)?;
    for iteration in 1..=60 {
        if norm(r) <= 1e-8 * op.load_n {
            return Ok(Some((s, iteration)));
        }
        if *budget == 0 {
            return Ok(None);
        }
        *budget -= 1;
        let rx = residual(&JournalState {
            x: s.x + delta,
            ..s
        })?;
        let ry = residual(&JournalState {
            y: s.y + delta,
            ..s
        })?;
        let j = [
            [(rx[0] - r[0]) / delta, (ry[0] - r[0]) / delta],
            [(rx[1] - r[1]) / delta, (ry[1] - r[1]) / delta],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det == 0.0 || !det.is_finite() {
            return Ok(None);
        }
        let dx = -(j[1][1] * r[0] - j[0][1] * r[1]) / det;
        let dy = -(-j[1][0] * r[0] + j[0][0] * r[1]) / det;
        let mut step = 1.0;
        while (s.x + step * dx).hypot(s.y + step * dy) > MAX_ECCENTRICITY {
            step *= 0.5;
        }
        // Backtrack until the residual falls enough.
        let accepted = loop {
            let trial = JournalState {
                x: s.x + step * dx,
                y: s.y + step * dy,
                ..s
            };
            let rt = residual(&trial)?;
            if norm(rt) <= (1.0 - 1e-4 * step) * norm(r) {
                break Some((trial, rt));
            }
            step *= 0.5;
            if step < 1.0 / 1024.0 {
                break None;
            }
        };
        match accepted {
            Some((trial, rt)) => {
                s = trial;
                r = rt;
            }
            None => return Ok(None),
        }
    }
    Ok(None)
}

/// Continuation in the load: solve for a light load, then raise it stage by
/// stage (halving the stage where Newton does not reach the next load).
fn continuation(
    b: &Bearing,
    op: &OperatingPoint,
    options: &SolverOptions,
    start: JournalState,
    budget: &mut usize,
) -> Result<Option<(JournalState, usize)>, String> {
    let mut s = start;
    let mut total = 0;
    let (mut carried, mut stage) = (0.0, 0.1 * op.load_n);
    while carried < op.load_n {
        let load = (carried + stage).min(op.load_n);
        let at = OperatingPoint {
            load_n: load,
            ..*op
        };
        match newton(b, &at, options, s, budget)? {
            Some((next, iterations)) => {
                s = next;
                total += iterations;
                carried = load;
                stage *= 1.5;
            }
            None if stage > 1e-3 * op.load_n && *budget > 0 => stage *= 0.5,
            None => return Ok(None),
        }
    }
    Ok(Some((s, total)))
}

/// The error for a load the film cannot carry inside the clearance: what it
/// carries at the largest eccentricity, straight below the centre and at the
/// attitude of the last equilibrium reached.
fn no_equilibrium(b: &Bearing, op: &OperatingPoint, options: &SolverOptions) -> String {
    let capacity = load_capacity(b, op, options, MAX_ECCENTRICITY).unwrap_or(f64::NAN);
    format!(
        "no equilibrium inside the clearance for {} N at {} rpm: the film carries at most about {capacity:.0} N \
         at eccentricity {MAX_ECCENTRICITY} on this grid",
        op.load_n, op.speed_rpm
    )
}

/// The vertical load the film carries at eccentricity `eps`: the largest
/// vertical film force over the attitude angles where the horizontal force
/// vanishes (scanned, then bisected).
pub fn load_capacity(
    b: &Bearing,
    op: &OperatingPoint,
    options: &SolverOptions,
    eps: f64,
) -> Result<f64, String> {
    let force = |phi: f64| {
        let s = JournalState {
            x: eps * phi.sin(),
            y: -eps * phi.cos(),
            ..Default::default()
        };
        film_force(b, op, &s, options).map(|(_, f)| f)
    };
    let n = 36;
    let angles: Vec<f64> = (0..=n)
        .map(|k| -0.5 * PI + PI * k as f64 / n as f64)
        .collect();
    let forces = angles
        .iter()
        .map(|&a| force(a))
        .collect::<Result<Vec<_>, _>>()?;
    let mut best: f64 = 0.0;
    for k in 0..n {
        let (f0, f1) = (forces[k], forces[k + 1]);
        if f0[0].signum() == f1[0].signum() {
            continue;
        }
        let (mut lo, mut hi, mut f_lo) = (angles[k], angles[k + 1], f0);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let f = force(mid)?;
            if f[0].signum() == f_lo[0].signum() {
                lo = mid;
                f_lo = f;
            } else {
                hi = mid;
            }
        }
        best = best.max(force(0.5 * (lo + hi))?[1]);
    }
    Ok(best)
}

fn summarize(
    b: &Bearing,
    op: &OperatingPoint,
    s: JournalState,
    options: &SolverOptions,
    newton_iterations: usize,
) -> Result<Equilibrium, String> {
    let (film, _) = film_force(b, op, &s, options)?;
    let eps = s.eccentricity();
    // The line of centres points along (x, y); the load along -y.
    let attitude = s.x.atan2(-s.y).to_degrees();
    let scale_p =
        b.viscosity_pa_s * op.omega_rad_s() * b.radius_m().powi(2) / b.radial_clearance_m.powi(2);
    // Couette shear eta U / h over the whole film with the local viscosity.
    let mu = relative_viscosity(b, op);
    let n = 720;
    let mut torque = 0.0;
    for i in 0..n {
        let t = (i as f64 + 0.5) * 2.0 * PI / n as f64;
        let h = s.film(t);
        let shear = b.viscosity_pa_s * mu(t, h) * op.omega_rad_s() * b.radius_m()
            / (b.radial_clearance_m * h);
        torque += shear * b.radius_m() * b.length_m * b.radius_m() * 2.0 * PI / n as f64;
    }
    Ok(Equilibrium {
        state: s,
        eccentricity_ratio: eps,
        attitude_angle_deg: attitude,
        min_film_thickness_m: b.radial_clearance_m * (1.0 - eps),
        max_pressure_pa: film.max_pressure() * scale_p,
        friction_torque_nm: torque,
        power_loss_w: torque * op.omega_rad_s(),
        newton_iterations,
    })
}

/// K [N/m] and C [N s/m], row = force component (x, y), column = motion (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    pub stiffness: [[f64; 2]; 2],
    pub damping: [[f64; 2]; 2],
}

/// The eight coefficients by central differences about the equilibrium
/// (displacements and velocities of 1e-4 C and 1e-4 C omega).
pub fn coefficients(
    b: &Bearing,
    op: &OperatingPoint,
    eq: &Equilibrium,
    options: &SolverOptions,
) -> Result<Coefficients, String> {
    force_derivatives(b, op, &eq.state, options)
}

/// -dF/dq and -dF/dq_dot of the film force at any journal state (the
/// coefficients when the state is an equilibrium).
pub fn force_derivatives(
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
) -> Result<Coefficients, String> {
    let grid = FilmGrid::new(options.n_theta);
    force_derivatives_on(&grid, b, op, state, options, None)
}

/// [`force_derivatives`] on a grid whose angles are already computed, each
/// of its films started from `initial_pressure` (a film near `state`).
pub fn force_derivatives_on(
    grid: &FilmGrid,
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
    initial_pressure: Option<&[f64]>,
) -> Result<Coefficients, String> {
    let d = 1e-4;
    let c = b.radial_clearance_m;
    let w = op.omega_rad_s();
    let force =
        |s: JournalState| film_force_on(grid, b, op, &s, options, initial_pressure).map(|(_, f)| f);
    let s0 = *state;
    let mut k = [[0.0; 2]; 2];
    let mut damping = [[0.0; 2]; 2];
    for col in 0..2 {
        let shift = |s: JournalState, sign: f64, velocity: bool| -> JournalState {
            let mut s = s;
            match (col, velocity) {
                (0, false) => s.x += sign * d,
                (1, false) => s.y += sign * d,
                (0, true) => s.vx += sign * d,
                _ => s.vy += sign * d,
            }
            s
        };
        let (fp, fm) = (
            force(shift(s0, 1.0, false))?,
            force(shift(s0, -1.0, false))?,
        );
        let (vp, vm) = (force(shift(s0, 1.0, true))?, force(shift(s0, -1.0, true))?);
        for row in 0..2 {
            k[row][col] = -(fp[row] - fm[row]) / (2.0 * d * c);
            damping[row][col] = -(vp[row] - vm[row]) / (2.0 * d * c * w);
        }
    }
    Ok(Coefficients {
        stiffness: k,
        damping,
    })
}

/// dF/dB [N/T] of the film force at a fixed journal state: how strongly
/// the field in the loaded half pushes the journal, by a central difference
/// of 1 mT (one-sided at B = 0, where the yield stress has a kink).
pub fn field_sensitivity(
    b: &Bearing,
    op: &OperatingPoint,
    state: &JournalState,
    options: &SolverOptions,
) -> Result<[f64; 2], String> {
    let d = 1e-3;
    let at = |flux: f64| {
        let op = OperatingPoint {
            flux_density_t: flux,
            ..*op
        };
        film_force(b, &op, state, options).map(|(_, f)| f)
    };
    let (lo, hi) = if op.flux_density_t >= d {
        (op.flux_density_t - d, op.flux_density_t + d)
    } else {
        (op.flux_density_t, op.flux_density_t + d)
    };
    let (f_lo, f_hi) = (at(lo)?, at(hi)?);
    Ok([0, 1].map(|k| (f_hi[k] - f_lo[k]) / (hi - lo)))
}

#[cfg(test)]
mod tests;
