//! The rotor against its physics: masses, equilibrium, whirl, linear vs nonlinear.

use super::*;

/// Table 2 with the documented assumptions (60 mm shaft, 0.84 m span).
#[test]
fn masses_and_inertias_of_table2() {
    let r = Rotor::TABLE2;
    assert!(
        (r.shaft_mass_kg() - 19.85).abs() < 0.01,
        "{}",
        r.shaft_mass_kg()
    );
    assert!(
        (r.disk_mass_kg() - 76.58).abs() < 0.01,
        "{}",
        r.disk_mass_kg()
    );
    assert!((r.polar_inertia_kg_m2() - 2.4021).abs() < 1e-3);
    assert!((r.transverse_inertia_kg_m2() - 2.5568).abs() < 1e-3);
    // Each bearing carries half of the weight and of W = 1000 N.
    let s = RotorSystem::paper();
    assert!(
        (s.bearing_load_n() - 972.8).abs() < 0.1,
        "{}",
        s.bearing_load_n()
    );
    let bad = Rotor {
        bearing_span_m: 1.0,
        ..Rotor::TABLE2
    };
    assert!(bad.validate().unwrap_err().contains("span"));
}

/// The classic oil whirl of a rigid rotor on plain journal bearings (e.g.
/// Childs, Turbomachinery Rotordynamics, 1993, ch. 3): the slow mode
/// whirls forward at half the running speed, and at light load (high
/// speed, low eccentricity) it loses its damping. For the Table 2 rotor
/// the threshold lies between 10000 and 12000 rpm; at the paper's
/// 200 rpm the rotor is far from it. The nonlinear rotor agrees: a small
/// kick decays below the threshold and grows above it.
#[test]
fn half_frequency_whirl_and_its_threshold() {
    let at = |rpm: f64| {
        let mut sys = RotorSystem::paper();
        sys.speed_rpm = rpm;
        sys.options.n_theta = 36;
        sys.options.n_z = 7;
        sys
    };
    let slowest = |rpm: f64| {
        let lin = at(rpm).linearize().unwrap();
        lin.eigenvalues()
            .into_iter()
            .filter(|e| e.im > 0.0 && e.re.abs() < 1e3)
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap()
    };
    for rpm in [200.0, 1000.0, 10000.0, 14000.0] {
        let e = slowest(rpm);
        let omega = rpm * PI / 30.0;
        assert!(
            (e.im / omega - 0.5).abs() < 0.04,
            "{rpm} rpm: whirl ratio {}",
            e.im / omega
        );
        assert_eq!(e.re < 0.0, rpm <= 10000.0, "{rpm} rpm: {e}");
    }
    // Nonlinear: a 1 mm/s kick of the journals from equilibrium, 0.25 s.
    let growth = |rpm: f64| {
        let sys = at(rpm);
        let eq = NonlinearRotor::at_equilibrium(&sys).unwrap();
        let q0 = eq.state.q;
        let mut r = NonlinearRotor::new(&sys, q0, [1e-3, 0.0, 0.0, 0.0]).unwrap();
        let dist = |r: &NonlinearRotor| (r.state.q[0] - q0[0]).hypot(r.state.q[1] - q0[1]);
        // Largest excursion over the first and the last 50 ms of 0.25 s.
        let d: Vec<f64> = (0..100)
            .map(|_| {
                r.advance(0.0025, 1e-4).unwrap();
                dist(&r)
            })
            .collect();
        let peak = |w: &[f64]| w.iter().copied().fold(0.0, f64::max);
        peak(&d[80..]) / peak(&d[..20])
    };
    let (below, above) = (growth(8000.0), growth(14000.0));
    assert!(below < 0.5, "8000 rpm: the kick decays ({below})");
    assert!(above > 3.0, "14000 rpm: the whirl grows ({above})");
}

/// At rest in its equilibrium the nonlinear rotor stays there, and a
/// small flux step moves it as the linear model (eq. 18) predicts.
#[test]
fn nonlinear_rotor_rests_at_equilibrium_and_matches_the_linear_model() {
    let sys = RotorSystem::paper();
    let lin = sys.linearize().unwrap();
    assert!(
        lin.eigenvalues().iter().all(|e| e.re < 0.0),
        "the paper's point is stable: {:?}",
        lin.eigenvalues()
    );
    let mut nl = NonlinearRotor::at_equilibrium(&sys).unwrap();
    let y0 = nl.journals_m();
    nl.advance(0.01, 1e-4).unwrap();
    let drift = nl
        .journals_m()
        .iter()
        .zip(&y0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(drift < 1e-9, "drift {drift} m");
    // 1 mT more: the linear and nonlinear vertical responses after 0.2 s.
    let db = 1e-3;
    nl.set_flux_density_t(sys.flux_density_t() + db);
    let h = 1e-4;
    let n = 2000;
    let sys_lin = mrf_models::lti::StateSpace {
        a: lin.a.clone(),
        b: lin.b_flux.clone(),
        c: DMatrix::identity(8, 8),
    };
    let d = sys_lin.discretize(h).unwrap();
    let mut z = DVector::zeros(8);
    for _ in 0..n {
        nl.advance(h, h).unwrap();
        z = &d.ad * &z + &d.bd * db;
    }
    let dy_nl = nl.journals_m()[1] - y0[1];
    let dy_lin = z[1];
    assert!(dy_lin > 0.0, "the field lifts the journal: {dy_lin}");
    assert!(
        (dy_nl / dy_lin - 1.0).abs() < 0.03,
        "nonlinear {dy_nl:e} m vs linear {dy_lin:e} m"
    );
}

/// Settled onto the equilibrium of its own (active-set) film solves, the
/// rotor at rest keeps no acceleration beyond rounding, where the
/// equilibrium's Newton iteration (to 1e-8 of the load) leaves one a
/// Model Exchange solver would integrate as a drift (measured: 2.4e-11
/// m/s^2 before, 4.5e-14 after, the centre moved by 1.3e-17 m).
#[test]
fn settled_rotor_rests_in_its_own_films() {
    let mut sys = RotorSystem::paper();
    sys.options.tolerance = 1e-14;
    let mut rotor = NonlinearRotor::at_equilibrium(&sys).unwrap();
    rotor.set_film_method(FilmMethod::ActiveSet);
    rotor.set_state_solving(rotor.state.clone()).unwrap();
    let largest = |r: &NonlinearRotor| {
        r.acceleration_now()
            .iter()
            .fold(0.0f64, |m, a| m.max(a.abs()))
    };
    let (before, q0) = (largest(&rotor), rotor.state.q);
    rotor.settle_at_rest().unwrap();
    let after = largest(&rotor);
    assert!(
        before > 0.0 && after < 1e-2 * before,
        "{before:e} -> {after:e} m/s^2"
    );
    assert!(after < 1e-12 * STANDARD_GRAVITY, "{after:e} m/s^2");
    let moved = rotor
        .state
        .q
        .iter()
        .zip(q0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(moved < 1e-12, "{moved:e} m");
    assert_eq!(rotor.state.q_dot, [0.0; 4]);
}

/// A field that goes back and forth (a sampled controller's current)
/// finds the Jacobians taken before; a restored rotor holds them as they
/// were and continues bit for bit, without new ones.
#[test]
fn kept_jacobians_are_used_again_and_restored() {
    let mut sys = RotorSystem::paper();
    (sys.options.n_theta, sys.options.n_z) = (36, 7);
    let configured = |sys: &RotorSystem| {
        let mut rotor = NonlinearRotor::at_equilibrium(sys).unwrap();
        rotor.set_step_films(FilmMethod::ActiveSet, 1e-14);
        rotor.keep_jacobians(4);
        rotor
    };
    let mut rotor = configured(&sys);
    // Three fields more than 1 mT apart, in turn.
    let field = |k: usize| 0.02 * (k % 3) as f64;
    let step = |r: &mut NonlinearRotor, k: usize| {
        r.set_flux_density_t(field(k));
        r.advance(1e-4, 1e-4).unwrap();
    };
    for k in 0..6 {
        step(&mut rotor, k);
    }
    let saved = rotor.save();
    let mut restored = configured(&sys);
    restored.restore(&saved).unwrap();
    let (solves, restored_solves) = (rotor.film_solves, restored.film_solves);
    for k in 6..12 {
        step(&mut rotor, k);
        step(&mut restored, k);
    }
    // Two films per step (identical journals: one solve each), no Jacobian.
    assert_eq!(rotor.film_solves - solves, 2 * 6);
    assert_eq!(restored.film_solves - restored_solves, 2 * 6);
    assert_eq!(rotor.save(), restored.save());
}
