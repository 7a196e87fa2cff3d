//! The nonlinear rotor: both films re-solved at every internal step (ROS2).

use super::*;

/// The rotor state of the nonlinear simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorState {
    pub time_s: f64,
    /// q = (xc, yc, theta_x, theta_y) [m, rad].
    pub q: [f64; 4],
    /// q' [m/s, rad/s].
    pub q_dot: [f64; 4],
}

/// The nonlinear rotor: both films re-solved twice per internal step from
/// the journals' positions and velocities (warm-started from the last
/// solve's pressures), integrated by the Rosenbrock method ROS2 (the film's
/// squeeze damping makes the system stiff: c / m near 5e4 1/s at the
/// paper's point). Its Jacobian comes from the film-force derivatives,
/// refreshed when a journal has moved more than 5 % of the clearance or the
/// field more than 1 mT since they were taken (or one kept from before
/// serves: [`NonlinearRotor::keep_jacobians`]).
#[derive(Debug, Clone)]
pub struct NonlinearRotor {
    system: RotorSystem,
    pub state: RotorState,
    /// Flux density acting in the films [T].
    flux_density_t: f64,
    pressure: [Vec<f64>; 2],
    /// The film grid's angles, computed once for all the steps.
    grid: FilmGrid,
    jacobian: Jacobian,
    /// M^-1, used twice per internal step.
    mass_inverse: Matrix4<f64>,
    /// The last film forces on the journals [N]: (Fx1, Fy1, Fx2, Fy2).
    pub film_forces_n: [f64; 4],
    pub film_solves: u64,
    /// PSOR sweeps of the time-step film solves.
    pub film_sweeps: u64,
    /// How the time steps' films (and [`Self::set_state_solving`]'s) are
    /// solved, when not as the system's options (the equilibrium's and the
    /// Jacobian's): method and tolerance.
    step_films: Option<(FilmMethod, f64)>,
    /// Jacobians taken before the current one, oldest first, up to
    /// `jacobians_kept`: a field that goes back and forth (a sampled
    /// controller's current) finds its Jacobian again.
    kept_jacobians: Vec<Jacobian>,
    jacobians_kept: usize,
}

#[derive(Debug, Clone, PartialEq)]
struct Jacobian {
    /// M^-1 T^T Kb T and M^-1 (T^T Cb T + omega G).
    stiffness: Matrix4<f64>,
    damping: Matrix4<f64>,
    journals: [JournalState; 2],
    flux_density_t: f64,
}

impl Jacobian {
    /// Where it was taken and its blocks, as numbers (41).
    fn to_numbers(&self, v: &mut Vec<f64>) {
        for j in &self.journals {
            v.extend([j.x, j.y, j.vx, j.vy]);
        }
        v.push(self.flux_density_t);
        v.extend(self.stiffness.iter());
        v.extend(self.damping.iter());
    }

    fn from_numbers(k: &[f64]) -> Self {
        let at = |i: usize| JournalState {
            x: k[i],
            y: k[i + 1],
            vx: k[i + 2],
            vy: k[i + 3],
        };
        Self {
            journals: [at(0), at(4)],
            flux_density_t: k[8],
            stiffness: Matrix4::from_column_slice(&k[9..25]),
            damping: Matrix4::from_column_slice(&k[25..41]),
        }
    }
    /// Whether it may stand for the Jacobian at journal positions `js` and
    /// field `flux_density_t` (never before the first is taken: NaN).
    fn serves(&self, js: &[JournalState; 2], flux_density_t: f64) -> bool {
        let moved = js
            .iter()
            .zip(&self.journals)
            .any(|(a, b)| (a.x - b.x).hypot(a.y - b.y) > 0.05);
        !moved && (flux_density_t - self.flux_density_t).abs() <= 1e-3
    }
}

/// How many numbers [`Jacobian::to_numbers`] writes.
const JACOBIAN_NUMBERS: usize = 41;

/// Static journal position from an equilibrium, in rotor coordinates.
fn centred_q(eq: &Equilibrium, c: f64) -> [f64; 4] {
    [eq.state.x * c, eq.state.y * c, 0.0, 0.0]
}

impl NonlinearRotor {
    /// Starts at rest in the static equilibrium at the system's current.
    pub fn at_equilibrium(system: &RotorSystem) -> Result<Self, String> {
        let eq = system.equilibrium()?;
        let q = centred_q(&eq, system.bearing.radial_clearance_m);
        Self::new(system, q, [0.0; 4])
    }

    /// Starts from rotor coordinates q, q' (e.g. the journals at the
    /// bearing centres, at rest: q = q' = 0).
    pub fn new(system: &RotorSystem, q: [f64; 4], q_dot: [f64; 4]) -> Result<Self, String> {
        system.validate()?;
        let flux = system.flux_density_t();
        let mut r = Self {
            system: *system,
            state: RotorState {
                time_s: 0.0,
                q,
                q_dot,
            },
            flux_density_t: flux,
            pressure: [Vec::new(), Vec::new()],
            grid: FilmGrid::new(system.options.n_theta),
            mass_inverse: system.rotor.mass_inverse(),
            jacobian: Jacobian {
                stiffness: Matrix4::zeros(),
                damping: Matrix4::zeros(),
                journals: [JournalState::default(); 2],
                flux_density_t: f64::NAN,
            },
            film_forces_n: [0.0; 4],
            film_solves: 0,
            film_sweeps: 0,
            step_films: None,
            kept_jacobians: Vec::new(),
            jacobians_kept: 0,
        };
        let journals = r.journal_states()?;
        r.refresh_jacobian(&journals)?;
        r.film_forces_n = r.forces(&journals)?;
        Ok(r)
    }

    pub fn system(&self) -> &RotorSystem {
        &self.system
    }

    /// The relative convergence tolerance of the film solves from now on
    /// (an importer's error-controlled solver needs the film forces smooth
    /// in the state: tighter than a fixed-step integration does); the time
    /// steps' films keep theirs if [`Self::set_step_films`] gave them one.
    pub fn set_film_tolerance(&mut self, tolerance: f64) {
        self.system.options.tolerance = tolerance;
    }

    /// How the films are solved from now on (Model Exchange: the active-set
    /// solve, whose forces do not depend on the start); the time steps'
    /// films keep theirs if [`Self::set_step_films`] gave them one.
    pub fn set_film_method(&mut self, method: FilmMethod) {
        self.system.options.method = method;
    }

    /// How the films of the time steps are solved from now on, with the
    /// equilibrium and the Jacobian's films as the system's options say: a
    /// time step moves the journals, which the projected SOR follows in tens
    /// of sweeps and the active-set solve in one factorization (the
    /// converged film, whatever the start).
    pub fn set_step_films(&mut self, method: FilmMethod, tolerance: f64) {
        self.step_films = Some((method, tolerance));
    }

    /// Keeps up to `count` Jacobians besides the current one, to be used
    /// again where they serve (see `refresh_jacobian`).
    pub fn keep_jacobians(&mut self, count: usize) {
        self.jacobians_kept = count;
        self.kept_jacobians.truncate(count);
    }

    /// The options the films of a time step are solved with.
    fn step_options(&self) -> SolverOptions {
        match self.step_films {
            Some((method, tolerance)) => SolverOptions {
                method,
                tolerance,
                ..self.system.options
            },
            None => self.system.options,
        }
    }

    pub fn flux_density_t(&self) -> f64 {
        self.flux_density_t
    }

    /// Sets the flux density in both films [T] (the field model and any lag
    /// live with the caller).
    pub fn set_flux_density_t(&mut self, flux_density_t: f64) {
        self.flux_density_t = flux_density_t;
    }

    pub fn set_external_load_n(&mut self, load_n: f64) {
        self.system.external_load_n = load_n;
    }

    /// Journal positions (x1, y1, x2, y2) [m].
    pub fn journals_m(&self) -> [f64; 4] {
        let y = journals(
            &self.system.rotor.journal_transform(),
            &Vector4::from(self.state.q),
        );
        [y[0], y[1], y[2], y[3]]
    }

    /// Journal velocities (x1', y1', x2', y2') [m/s].
    pub fn journal_rates_m_per_s(&self) -> [f64; 4] {
        let v = journals(
            &self.system.rotor.journal_transform(),
            &Vector4::from(self.state.q_dot),
        );
        [v[0], v[1], v[2], v[3]]
    }

    fn journal_states(&self) -> Result<[JournalState; 2], String> {
        self.journal_states_of(&self.state)
    }

    fn journal_states_of(&self, state: &RotorState) -> Result<[JournalState; 2], String> {
        let t = self.system.rotor.journal_transform();
        let y = journals(&t, &Vector4::from(state.q));
        let v = journals(&t, &Vector4::from(state.q_dot));
        let (c, w) = (
            self.system.bearing.radial_clearance_m,
            self.system.omega_rad_s(),
        );
        let js = [0, 1].map(|i| JournalState {
            x: y[2 * i] / c,
            y: y[2 * i + 1] / c,
            vx: v[2 * i] / (c * w),
            vy: v[2 * i + 1] / (c * w),
        });
        for (i, j) in js.iter().enumerate() {
            let eps = j.eccentricity();
            if eps.is_nan() || eps >= crate::coefficients::MAX_ECCENTRICITY {
                return Err(format!(
                    "journal {} touches the bearing: eccentricity ratio {eps:.4} at t = {} s",
                    i + 1,
                    self.state.time_s
                ));
            }
        }
        Ok(js)
    }

    /// Film forces on both journals [N]; a symmetric rotor's two identical
    /// journal states are solved once.
    fn forces(&mut self, js: &[JournalState; 2]) -> Result<[f64; 4], String> {
        let op = self.system.operating_point(self.flux_density_t);
        let o = &self.step_options();
        let b = &self.system.bearing;
        let g = &self.grid;
        let (film, f1) = film_force_on(g, b, &op, &js[0], o, Some(&self.pressure[0]))?;
        self.film_solves += 1;
        self.film_sweeps += film.sweeps as u64;
        let f2 = if js[1] == js[0] {
            self.pressure[1].clone_from(&film.pressure);
            f1
        } else {
            let (film2, f2) = film_force_on(g, b, &op, &js[1], o, Some(&self.pressure[1]))?;
            self.film_solves += 1;
            self.film_sweeps += film2.sweeps as u64;
            self.pressure[1] = film2.pressure;
            f2
        };
        self.pressure[0] = film.pressure;
        Ok([f1[0], f1[1], f2[0], f2[1]])
    }

    /// A Jacobian serves while the journals are within 5 % of the clearance
    /// and the field within 1 mT of where it was taken; the current one
    /// first, then the kept ones (the nearest field), else a new one.
    fn refresh_jacobian(&mut self, js: &[JournalState; 2]) -> Result<(), String> {
        if self.jacobian.serves(js, self.flux_density_t) {
            return Ok(());
        }
        let flux = self.flux_density_t;
        let kept = self
            .kept_jacobians
            .iter()
            .enumerate()
            .filter(|(_, j)| j.serves(js, flux))
            .min_by(|(_, a), (_, b)| {
                let distance = |j: &Jacobian| (j.flux_density_t - flux).abs();
                distance(a).total_cmp(&distance(b))
            })
            .map(|(k, _)| k);
        let next = match kept {
            Some(k) => self.kept_jacobians.remove(k),
            None => self.jacobian_at(js, flux)?,
        };
        let last = std::mem::replace(&mut self.jacobian, next);
        if self.jacobians_kept > 0 && !last.flux_density_t.is_nan() {
            if self.kept_jacobians.len() == self.jacobians_kept {
                self.kept_jacobians.remove(0);
            }
            self.kept_jacobians.push(last);
        }
        Ok(())
    }

    /// The Jacobian's blocks with the film derivatives at the journals'
    /// positions `js` and the field `flux_density_t`.
    fn jacobian_at(
        &mut self,
        js: &[JournalState; 2],
        flux_density_t: f64,
    ) -> Result<Jacobian, String> {
        let op = self.system.operating_point(flux_density_t);
        let b = &self.system.bearing;
        // With films of their own for the time steps the derivatives' films
        // are solved that way too, each from its journal's last film (eight
        // sweeps from zero to grid.tolerance were most of a step's cost).
        let (o, warm) = match self.step_films {
            Some(_) => (self.step_options(), true),
            None => (self.system.options, false),
        };
        let at = |j: &JournalState, last: &Vec<f64>| {
            // Positions only: the velocity enters the film linearly.
            let at_rest = JournalState {
                vx: 0.0,
                vy: 0.0,
                ..*j
            };
            let start = (warm && !last.is_empty()).then_some(last.as_slice());
            force_derivatives_on(&self.grid, b, &op, &at_rest, &o, start)
        };
        let d1 = at(&js[0], &self.pressure[0])?;
        let d2 = if js[1] == js[0] {
            d1
        } else {
            at(&js[1], &self.pressure[1])?
        };
        self.film_solves += 16;
        let r = &self.system.rotor;
        let t = r.journal_transform();
        let m_inv = self.mass_inverse;
        let kb = block_diagonal(d1.stiffness, d2.stiffness);
        let cb = block_diagonal(d1.damping, d2.damping);
        Ok(Jacobian {
            stiffness: m_inv * t.transpose() * kb * t,
            damping: m_inv
                * (t.transpose() * cb * t + r.gyroscopic_matrix(self.system.omega_rad_s())),
            journals: *js,
            flux_density_t,
        })
    }

    /// Everything the next steps depend on, as numbers: time, q, q', the
    /// flux density, the last film forces, where the Jacobian was taken and
    /// both films' pressures (the warm start), the Jacobian's blocks, then
    /// each kept Jacobian, so that a restored rotor continues bit for bit.
    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![self.state.time_s];
        v.extend(self.state.q);
        v.extend(self.state.q_dot);
        v.push(self.flux_density_t);
        v.extend(self.film_forces_n);
        for j in &self.jacobian.journals {
            v.extend([j.x, j.y, j.vx, j.vy]);
        }
        v.push(self.jacobian.flux_density_t);
        for p in &self.pressure {
            v.push(p.len() as f64);
            v.extend(p);
        }
        v.extend(self.jacobian.stiffness.iter());
        v.extend(self.jacobian.damping.iter());
        v.push(self.kept_jacobians.len() as f64);
        for kept in &self.kept_jacobians {
            kept.to_numbers(&mut v);
        }
        v
    }

    /// Restores what [`Self::save`] wrote (for the same system); returns how
    /// many numbers it read.
    pub fn restore(&mut self, saved: &[f64]) -> Result<usize, String> {
        let mut pos = 0;
        let mut take = |n: usize| -> Result<&[f64], String> {
            let s = saved
                .get(pos..pos + n)
                .ok_or_else(|| format!("the rotor memory ends at {} numbers", saved.len()))?;
            pos += n;
            Ok(s)
        };
        let head = take(23)?.to_vec();
        if head.iter().any(|v| !v.is_finite()) {
            return Err("the rotor memory holds a number that is not finite".into());
        }
        let grid = self.system.options.n_theta * self.system.options.n_z;
        let mut pressure = [Vec::new(), Vec::new()];
        for p in &mut pressure {
            let n = take(1)?[0];
            if n != 0.0 && n != grid as f64 {
                return Err(format!(
                    "the memory holds a film of {n} nodes, the grid has {grid}"
                ));
            }
            *p = take(n as usize)?.to_vec();
        }
        let blocks = take(32)?.to_vec();
        let n = take(1)?[0];
        if !(n >= 0.0 && n <= self.jacobians_kept as f64 && n.fract() == 0.0) {
            return Err(format!(
                "the memory keeps {n} Jacobians, the rotor at most {}",
                self.jacobians_kept
            ));
        }
        let kept = take(JACOBIAN_NUMBERS * n as usize)?.to_vec();
        if blocks.iter().chain(&kept).any(|v| !v.is_finite()) {
            return Err("a Jacobian in the rotor memory is not finite".into());
        }
        self.state = RotorState {
            time_s: head[0],
            q: head[1..5].try_into().expect("4"),
            q_dot: head[5..9].try_into().expect("4"),
        };
        self.flux_density_t = head[9];
        self.film_forces_n = head[10..14].try_into().expect("4");
        // The Jacobians as they were (their films started from films long
        // gone: solved again, they could differ in the last bits).
        let mut current = head[14..23].to_vec();
        current.extend(&blocks);
        self.jacobian = Jacobian::from_numbers(&current);
        self.kept_jacobians = kept
            .chunks_exact(JACOBIAN_NUMBERS)
            .map(Jacobian::from_numbers)
            .collect();
        self.pressure = pressure;
        Ok(pos)
    }

    /// q'' from the film forces `f` and the loads at `state`.
    fn acceleration(&self, f: &[f64; 4], state: &RotorState) -> Vector4<f64> {
        let s = &self.system;
        let r = &s.rotor;
        let w = s.omega_rad_s();
        let m = r.mass_kg();
        let phase = w * state.time_s;
        let unbalance = s.unbalance_kg_m * w * w;
        let external = Vector4::new(
            unbalance * phase.cos(),
            -m * s.gravity_m_per_s2 - s.external_load_n + unbalance * phase.sin(),
            0.0,
            0.0,
        );
        let t = r.journal_transform();
        let q_dot = Vector4::from(state.q_dot);
        let generalized =
            t.transpose() * Vector4::from(*f) + external - r.gyroscopic_matrix(w) * q_dot;
        self.mass_inverse * generalized
    }

    /// For an importer's solver (Model Exchange): puts the rotor at `state`
    /// and solves both films there, warm-started from the last solve; their
    /// forces are then `film_forces_n`. A journal at or beyond the contact
    /// limit is refused and changes nothing.
    pub fn set_state_solving(&mut self, state: RotorState) -> Result<(), String> {
        let js = self.journal_states_of(&state)?;
        let forces = self.forces(&js)?;
        self.state = state;
        self.film_forces_n = forces;
        Ok(())
    }

    /// Moves the rotor, at rest, onto the static equilibrium of its own film
    /// solves (Newton on q with the film stiffness, the unbalance left out):
    /// the equilibrium it starts from is held to 1e-8 of the load, which
    /// under Model Exchange leaves a residual acceleration the importer's
    /// solver would integrate as a slow drift. Stops when a step moves q by
    /// less than 1e-15 of the clearance or after `MAX_SETTLE_STEPS`.
    pub fn settle_at_rest(&mut self) -> Result<(), String> {
        const MAX_SETTLE_STEPS: usize = 4;
        let unbalance = std::mem::replace(&mut self.system.unbalance_kg_m, 0.0);
        let c = self.system.bearing.radial_clearance_m;
        let mut result = Ok(());
        for _ in 0..MAX_SETTLE_STEPS {
            let at_rest = RotorState {
                q_dot: [0.0; 4],
                ..self.state.clone()
            };
            if let Err(e) = self.set_state_solving(at_rest) {
                result = Err(e);
                break;
            }
            let a = Vector4::from(self.acceleration_now());
            let Some(dq) = self.jacobian.stiffness.lu().solve(&a) else {
                result = Err("the film stiffness is singular".to_string());
                break;
            };
            let q = Vector4::from(self.state.q) + dq;
            self.state.q = q.into();
            if dq.amax() < 1e-15 * c {
                break;
            }
        }
        self.system.unbalance_kg_m = unbalance;
        result.and_then(|()| self.set_state_solving(self.state.clone()))
    }

    /// q'' at the present state from the film forces of the last solve
    /// (`set_state_solving`): with q' the state derivative of (q, q').
    pub fn acceleration_now(&self) -> [f64; 4] {
        let a = self.acceleration(&self.film_forces_n, &self.state);
        [a[0], a[1], a[2], a[3]]
    }

    /// Advances by `step_s` in internal steps of at most `max_step_s`.
    pub fn advance(&mut self, step_s: f64, max_step_s: f64) -> Result<(), String> {
        if !(step_s > 0.0 && step_s.is_finite() && max_step_s > 0.0) {
            return Err(format!(
                "step {step_s} s (internal {max_step_s} s) must be positive"
            ));
        }
        let n = (step_s / max_step_s).ceil().max(1.0);
        if n > MAX_INTERNAL_STEPS {
            return Err(format!(
                "a step of {step_s} s would need {n:e} internal steps"
            ));
        }
        let h = step_s / n;
        let end = self.state.time_s + step_s;
        for k in 0..n as u64 {
            self.internal_step(h)?;
            if k + 1 == n as u64 {
                self.state.time_s = end;
            }
        }
        Ok(())
    }

    /// Solves (I - gamma h J) k = r for the state derivative's Jacobian
    /// J = [[0, I], [-Kq, -Cq]], through the 4 x 4 velocity block:
    /// (I + g Cq + g^2 Kq) k_v = r_v - g Kq r_q, k_q = r_q + g k_v, g = gamma h.
    fn solve_stage(
        &self,
        g: f64,
        r_q: &Vector4<f64>,
        r_v: &Vector4<f64>,
    ) -> Result<(Vector4<f64>, Vector4<f64>), String> {
        let (kq, cq) = (&self.jacobian.stiffness, &self.jacobian.damping);
        let lhs = Matrix4::identity() + cq * g + kq * (g * g);
        let k_v = lhs
            .lu()
            .solve(&(r_v - kq * r_q * g))
            .ok_or("singular implicit step matrix")?;
        Ok((r_q + k_v * g, k_v))
    }

    /// One step of the two-stage Rosenbrock method ROS2 (Verwer et al.,
    /// SIAM J. Sci. Comput. 20, 1999), second order for any Jacobian and
    /// L-stable: the stiff squeeze modes are damped, the whirl is not (a
    /// first-order implicit Euler step damps an oscillation at a rate near
    /// omega^2 h / 2, which hides oil whirl at high speed).
    /// (I - gamma h J) k1 = F(y_n), (I - gamma h J) k2 = F(y_n + h k1) - 2 k1,
    /// y_n+1 = y_n + h (3 k1 + k2) / 2, gamma = 1 + 1/sqrt(2).
    fn internal_step(&mut self, h: f64) -> Result<(), String> {
        const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
        let g = GAMMA * h;
        let js = self.journal_states()?;
        self.refresh_jacobian(&js)?;
        let f1 = self.forces(&js)?;
        let (q, v) = (Vector4::from(self.state.q), Vector4::from(self.state.q_dot));
        let a1 = self.acceleration(&f1, &self.state);
        let (k1q, k1v) = self.solve_stage(g, &v, &a1)?;
        let stage = RotorState {
            time_s: self.state.time_s + h,
            q: (q + k1q * h).into(),
            q_dot: (v + k1v * h).into(),
        };
        let js2 = self.journal_states_of(&stage)?;
        let f2 = self.forces(&js2)?;
        let a2 = self.acceleration(&f2, &stage);
        let (k2q, k2v) = self.solve_stage(
            g,
            &(Vector4::from(stage.q_dot) - k1q * 2.0),
            &(a2 - k1v * 2.0),
        )?;
        let q_new = q + (k1q * 3.0 + k2q) * (0.5 * h);
        let v_new = v + (k1v * 3.0 + k2v) * (0.5 * h);
        if !(q_new.iter().chain(v_new.iter()).all(|x| x.is_finite())) {
            return Err(format!(
                "the rotor state diverged at t = {} s",
                self.state.time_s
            ));
        }
        self.state.q = q_new.into();
        self.state.q_dot = v_new.into();
        self.state.time_s += h;
        // The film at the stage point, y_n + h k1: a first-order estimate of the end's.
        self.film_forces_n = f2;
        Ok(())
    }
}
