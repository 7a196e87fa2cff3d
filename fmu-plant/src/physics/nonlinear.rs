//! The nonlinear rotor: both films re-solved at every internal step.

use super::linearized::initial_partial;
use super::*;
use crate::plant_model::{LinearForm, PlantModel};
use crate::{vr, MODEL_NONLINEAR};
use fmu_export::Values;
use mrf_bearing::reynolds::FilmMethod;
use mrf_bearing::rotor::NonlinearRotor;
use mrf_models::lti::{DiscretizationCache, StateSpace};
use nalgebra::{DMatrix, DVector};

/// The film tolerance under Model Exchange (grid.tolerance if smaller):
/// the active-set solve's threshold for a node to change sides.
pub const MODEL_EXCHANGE_FILM_TOLERANCE: f64 = 1e-14;

/// Jacobians the rotor keeps besides its current one (each 8 film solves
/// by the sweeps when taken: the physics-tuned 0.5 s step response under
/// the Jacobi master takes about 290 with this many kept, 4600 with none).
const JACOBIANS_KEPT: usize = 64;

/// The nonlinear rotor with the lags; the current's lags advance exactly
/// over each internal step, the films see the flux density at its start.
#[derive(Debug, Clone)]
pub struct NonlinearPlant {
    rotor: NonlinearRotor,
    lag_system: Option<StateSpace>,
    lag_cache: DiscretizationCache,
    lag_state: DVector<f64>,
    /// Flux density [T] = flux_c . lag_state + flux_direct * current.
    flux_c: DVector<f64>,
    flux_direct: f64,
    max_step_s: f64,
    yc0_m: f64,
    film_force0_n: f64,
    /// Model Exchange coordinates: the equilibrium and the lags at rest
    /// there; z = (q - q_eq, q', lag - lag_eq).
    q_eq: [f64; 4],
    lag_eq: DVector<f64>,
    /// The films were solved at the present state for this flux density [T]
    /// (Model Exchange: a new state or field solves them again).
    films_solved_for: Option<f64>,
    /// For the partial derivatives of the initial outputs: the linear rotor
    /// at the same equilibrium, built when first asked for.
    linearization: std::cell::OnceCell<Result<LinearizedPlant, String>>,
    /// Under Model Exchange the field follows the current at once (its
    /// direct term); under Co-Simulation the outputs hold the last step's.
    under_model_exchange: bool,
    /// Moved onto the equilibrium of the Model Exchange film solves, or
    /// restored (then in the coordinates it saved).
    settled: bool,
}

impl NonlinearPlant {
    pub fn new(values: &Values) -> Result<Self, String> {
        let sys = rotor_system(values)?;
        let mut rotor = NonlinearRotor::at_equilibrium(&sys)?;
        // A step moves the journals: the active-set solve gives the
        // converged film in one factorization where the projected SOR
        // sweeps tens of times (the equilibrium and the Jacobian keep the
        // sweeps at grid.tolerance).
        rotor.set_step_films(
            FilmMethod::ActiveSet,
            sys.options.tolerance.min(MODEL_EXCHANGE_FILM_TOLERANCE),
        );
        // A sampled controller's current may swing by amperes from step to
        // step (the Jacobi master's delay): the field then goes back and
        // forth over Jacobians already taken.
        rotor.keep_jacobians(JACOBIANS_KEPT);
        let lag = FieldLag::from_values(values);
        let (a, b, flux_c, flux_direct) = lag.matrices();
        let lag_system = (lag.states() > 0).then(|| StateSpace {
            c: DMatrix::identity(a.nrows(), a.nrows()),
            a,
            b,
        });
        let f = rotor.film_forces_n;
        let yc0 = rotor.state.q[1];
        Ok(Self {
            q_eq: rotor.state.q,
            lag_eq: lag.rest(sys.coil_current_a),
            films_solved_for: None,
            lag_state: lag.rest(sys.coil_current_a),
            lag_system,
            lag_cache: DiscretizationCache::default(),
            flux_c,
            flux_direct,
            max_step_s: crate::PlantParameters::read(values).max_internal_step_s,
            yc0_m: yc0,
            film_force0_n: f[1] + f[3],
            rotor,
            linearization: std::cell::OnceCell::new(),
            under_model_exchange: false,
            settled: false,
        })
    }

    /// d flux_density / dt [T/s] with the current at `current_a` changing
    /// at `current_rate` [A/s].
    pub fn flux_rate(&self, current_a: f64, current_rate: f64) -> f64 {
        let lag_rate = self.lag_system.as_ref().map_or(0.0, |sys| {
            let s_dot = &sys.a * &self.lag_state + &sys.b * current_a;
            self.flux_c.dot(&s_dot)
        });
        lag_rate + self.flux_direct * current_rate
    }

    fn flux_t(&self, current_a: f64) -> f64 {
        self.flux_c.dot(&self.lag_state) + self.flux_direct * current_a
    }

    /// Advances by `step_s`, the current [A, A/s] and the load [N, N/s]
    /// ramping over the step (held over each internal step).
    pub fn step(
        &mut self,
        [current_a, current_rate]: [f64; 2],
        [load_n, load_rate]: [f64; 2],
        step_s: f64,
    ) -> Result<(), String> {
        let n = (step_s / self.max_step_s).ceil().max(1.0);
        if n > mrf_bearing::rotor::MAX_INTERNAL_STEPS {
            return Err(format!(
                "a step of {step_s} s needs {n:e} internal steps of nonlinear.max_internal_step = {} s",
                self.max_step_s
            ));
        }
        let h = step_s / n;
        for k in 0..n as usize {
            let i_k = current_a + current_rate * h * k as f64;
            self.rotor
                .set_external_load_n(load_n + load_rate * h * (k as f64 + 0.5));
            self.rotor.set_flux_density_t(self.flux_t(i_k));
            self.rotor.advance(h, h)?;
            if let Some(sys) = &self.lag_system {
                let d = self.lag_cache.get(sys, h).map_err(|e| e.to_string())?;
                self.lag_state = &d.ad * &self.lag_state + &d.bd * i_k + &d.bd_slope * current_rate;
            }
        }
        let i_end = current_a + current_rate * step_s;
        self.rotor.set_flux_density_t(self.flux_t(i_end));
        Ok(())
    }

    /// The rotor, for tests that solve its films another way (the projected
    /// SOR reference).
    #[cfg(test)]
    pub(crate) fn rotor_mut(&mut self) -> &mut NonlinearRotor {
        &mut self.rotor
    }

    pub fn outputs(&self) -> PhysicsOutputs {
        let y = self.rotor.journals_m();
        let f = self.rotor.film_forces_n;
        let c = self.rotor.system().bearing.radial_clearance_m;
        let (eps, h_min) = bearing_outputs(c, y);
        PhysicsOutputs {
            journals_um: y.map(|v| v * 1e6),
            rotor_y_um: (self.rotor.state.q[1] - self.yc0_m) * 1e6,
            film_force_n: f[1] + f[3] - self.film_force0_n,
            eccentricity_ratio: eps,
            min_film_thickness_um: h_min,
            flux_density_mt: self.rotor.flux_density_t() * 1e3,
            rotor_y_rate_um_per_s: self.rotor.state.q_dot[1] * 1e6,
            journals_rate_um_per_s: self.rotor.journal_rates_m_per_s().map(|v| v * 1e6),
        }
    }

    /// Time, q, q', lag states and the rotor's solver memory.
    /// Then the equilibrium the Model Exchange coordinates count from and
    /// the film tolerance (so a restored instance continues in the same
    /// coordinates, whatever its parameters' tolerance solved).
    pub fn save(&self) -> Vec<f64> {
        let mut v = self.rotor.save();
        v.push(self.lag_state.len() as f64);
        v.extend(self.lag_state.iter());
        v.extend(self.q_eq);
        v.push(self.rotor.system().options.tolerance);
        v
    }

    pub fn restore(values: &Values, saved: &[f64]) -> Result<Self, String> {
        let mut p = Self::new(values)?;
        let used = p.rotor.restore(saved)?;
        let rest = &saved[used..];
        let (&n, rest) = rest
            .split_first()
            .ok_or("no lag states in the plant memory")?;
        let nl = p.lag_state.len();
        let [q1, q2, q3, q4, tolerance] = rest.get(nl..).unwrap_or(&[]) else {
            return Err(format!(
                "the memory holds {n} lag states and {} more numbers, the parameters define {nl} lag states and 5",
                rest.len().saturating_sub(nl)
            ));
        };
        if n as usize != nl {
            return Err(format!(
                "the memory holds {n} lag states, the parameters define {nl}"
            ));
        }
        let q_eq = [*q1, *q2, *q3, *q4];
        if !(q_eq.iter().all(|q| q.is_finite()) && *tolerance > 0.0 && tolerance.is_finite()) {
            return Err("the equilibrium or tolerance in the plant memory is not valid".into());
        }
        p.lag_state = DVector::from_column_slice(&rest[..nl]);
        p.q_eq = q_eq;
        p.rotor.set_film_tolerance(*tolerance);
        p.settled = true;
        Ok(p)
    }
}

impl PlantModel for NonlinearPlant {
    fn model(&self) -> i32 {
        MODEL_NONLINEAR
    }

    fn step(&mut self, current: [f64; 2], load: [f64; 2], step_s: f64) -> Result<(), String> {
        NonlinearPlant::step(self, current, load, step_s)
    }

    fn write_outputs(&self, values: &mut Values, _current_a: f64) {
        write_physics(values, &self.outputs());
    }

    fn output_rate(&self, values: &Values, output: u32, current_rate: f64) -> f64 {
        match output {
            vr::FLUX_DENSITY => {
                self.flux_rate(values.get(vr::typed::COIL_CURRENT), current_rate) * 1e3
            }
            // Not known to the model (the films would have to be differentiated).
            vr::FILM_FORCE => 0.0,
            _ => physics_rate(&self.outputs(), values, output).unwrap_or(0.0),
        }
    }

    /// Co-Simulation: the outputs hold the values of the last step, no
    /// feedthrough. Model Exchange: flux_density = flux_c . lags +
    /// flux_direct * coil_current, so d flux_density / d coil_current is
    /// the direct term (25 mT/A without a coil lag).
    fn direct_partial(&self, _values: &Values, output: u32, input: u32) -> f64 {
        match (output, input) {
            (vr::FLUX_DENSITY, vr::COIL_CURRENT) if self.under_model_exchange => {
                self.flux_direct * 1e3
            }
            _ => 0.0,
        }
    }

    /// From the linear rotor at the same equilibrium, built when first asked for.
    fn initial_partial(&self, values: &Values, output: u32, input: u32) -> f64 {
        match self
            .linearization
            .get_or_init(|| LinearizedPlant::new(values))
        {
            Ok(p) => initial_partial(p, values, output, input),
            Err(_) => f64::NAN,
        }
    }

    fn save(&self) -> Vec<f64> {
        NonlinearPlant::save(self)
    }

    fn boxed_clone(&self) -> Box<dyn PlantModel> {
        Box::new(self.clone())
    }

    fn linear_form(&self) -> Result<LinearForm, String> {
        Err("the nonlinear model has no linear form".into())
    }

    /// The film forces smooth in the state: each film is the converged
    /// solution of its discrete problem, by the active-set solve (an exact
    /// solve of the full-film nodes, from the last film's set), which does
    /// not depend on where it started; with the sweeps' own stopping rule
    /// CVode's error control took the solves' scatter for stiffness and
    /// stalled (measured: mxstep at 0.1 ms with the default tolerance; at
    /// 1e-12 the run agreed with the Co-Simulation run to 1e-5 of the step,
    /// at 1e-14 to 5e-7). The set changes by nodes beyond 1e-14 of the peak
    /// pressure (grid.tolerance if smaller).
    fn prepare_for_model_exchange(&mut self) {
        self.under_model_exchange = true;
        let tolerance = self
            .rotor
            .system()
            .options
            .tolerance
            .min(MODEL_EXCHANGE_FILM_TOLERANCE);
        self.rotor.set_film_tolerance(tolerance);
        self.rotor.set_film_method(FilmMethod::ActiveSet);
        // At rest in the equilibrium of these film solves (a shift of about
        // 1e-13 m): z = 0 is then at rest to rounding, not to the 1e-8 of the
        // load the equilibrium's Newton iteration stops at.
        // A restored instance keeps the coordinates it saved.
        let at_rest = self.rotor.state.q_dot == [0.0; 4] && self.rotor.state.q == self.q_eq;
        if at_rest && !self.settled {
            let before = self.rotor.clone();
            match self.rotor.settle_at_rest() {
                Ok(()) => {
                    self.q_eq = self.rotor.state.q;
                    self.yc0_m = self.q_eq[1];
                    let f = self.rotor.film_forces_n;
                    self.film_force0_n = f[1] + f[3];
                }
                Err(_) => self.rotor = before,
            }
            self.settled = true;
        }
        self.films_solved_for = None;
    }

    fn write_me_state(&self, z: &mut [f64]) -> usize {
        let s = &self.rotor.state;
        for ((zk, q), q0) in z.iter_mut().zip(s.q).zip(self.q_eq) {
            *zk = q - q0;
        }
        z[4..8].copy_from_slice(&s.q_dot);
        for (zk, (l, l0)) in z[8..]
            .iter_mut()
            .zip(self.lag_state.iter().zip(self.lag_eq.iter()))
        {
            *zk = l - l0;
        }
        8 + self.lag_state.len()
    }

    fn set_me_state(&mut self, z: &[f64]) -> Result<(), String> {
        let n = 8 + self.lag_state.len();
        if z.len() != n {
            return Err(format!(
                "the nonlinear plant has {n} states, not {}",
                z.len()
            ));
        }
        for i in 0..4 {
            self.rotor.state.q[i] = self.q_eq[i] + z[i];
            self.rotor.state.q_dot[i] = z[4 + i];
        }
        for (k, l) in self.lag_state.iter_mut().enumerate() {
            *l = self.lag_eq[k] + z[8 + k];
        }
        self.films_solved_for = None;
        Ok(())
    }

    /// Both films solved at the present state and field (once per state and
    /// current): what the film force and the accelerations need.
    fn me_refresh(&mut self, current_a: f64) -> Result<(), String> {
        let flux_t = self.flux_t(current_a);
        if self.films_solved_for == Some(flux_t) {
            return Ok(());
        }
        self.rotor.set_flux_density_t(flux_t);
        self.rotor.set_state_solving(self.rotor.state.clone())?;
        self.films_solved_for = Some(flux_t);
        Ok(())
    }

    /// (q', q'', the lags' rates) with the films solved at the present
    /// state: each evaluation re-solves them (warm-started).
    fn me_derivatives(
        &mut self,
        current_a: f64,
        load_n: f64,
        time_s: f64,
        dz: &mut [f64],
    ) -> Result<(), String> {
        self.rotor.set_external_load_n(load_n);
        self.rotor.state.time_s = time_s;
        self.me_refresh(current_a)?;
        let a = self.rotor.acceleration_now();
        dz[..4].copy_from_slice(&self.rotor.state.q_dot);
        dz[4..8].copy_from_slice(&a);
        if let Some(sys) = &self.lag_system {
            let rate = &sys.a * &self.lag_state + &sys.b * current_a;
            dz[8..8 + rate.len()].copy_from_slice(rate.as_slice());
        }
        Ok(())
    }

    /// Positions by the clearance (angles by the clearance over half the
    /// span), velocities by those times the shaft speed, the coil current by
    /// 1 A and the field by its flux per ampere.
    fn me_scales(&self) -> Vec<f64> {
        let sys = self.rotor.system();
        let c = sys.bearing.radial_clearance_m;
        let angle = c / (0.5 * sys.rotor.bearing_span_m);
        let w = sys.omega_rad_s();
        let mut s = vec![c, c, angle, angle, c * w, c * w, angle * w, angle * w];
        let k = sys.coil.tesla_per_ampere;
        let lag_scales: Vec<f64> = match self.lag_state.len() {
            0 => vec![],
            1 if self.flux_c[0] == 1.0 => vec![k],
            1 => vec![1.0],
            _ => vec![1.0, k],
        };
        s.extend(
            lag_scales
                .into_iter()
                .map(|v| if v > 0.0 { v } else { 1.0 }),
        );
        s
    }
}
