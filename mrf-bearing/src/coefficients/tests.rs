use super::*;

fn newtonian_point() -> OperatingPoint {
    OperatingPoint {
        speed_rpm: 200.0,
        load_n: 1000.0,
        flux_density_t: 0.0,
        zero_field: ZeroField::Newtonian,
    }
}

#[test]
fn equilibrium_balances_the_load_and_damping_is_symmetric() {
    let opts = SolverOptions {
        n_theta: 120,
        n_z: 21,
        ..Default::default()
    };
    let op = newtonian_point();
    let eq = equilibrium(&Bearing::TABLE1, &op, &opts).unwrap();
    let (_, f) = film_force(&Bearing::TABLE1, &op, &eq.state, &opts).unwrap();
    assert!(f[0].abs() < 1e-6 && (f[1] - 1000.0).abs() < 1e-5, "{f:?}");
    assert!(eq.eccentricity_ratio > 0.1 && eq.eccentricity_ratio < 0.99);
    assert!(eq.state.y < 0.0, "the load pushes the journal down");
    assert!(
        eq.attitude_angle_deg > 0.0,
        "the journal moves with the rotation"
    );
    let k = coefficients(&Bearing::TABLE1, &op, &eq, &opts).unwrap();
    assert!(k.stiffness[0][0] > 0.0 && k.stiffness[1][1] > 0.0);
    assert!(k.damping[0][0] > 0.0 && k.damping[1][1] > 0.0);
    // docs/REFERENCE.md section 3: with Reynolds cavitation the damping matrix is symmetric.
    let (cxy, cyx) = (k.damping[0][1], k.damping[1][0]);
    assert!(
        (cxy - cyx).abs() < 0.02 * cxy.abs().max(cyx.abs()),
        "cxy {cxy} vs cyx {cyx}"
    );
}

#[test]
fn equilibrium_depends_on_load_over_viscosity_times_speed() {
    let opts = SolverOptions {
        n_theta: 90,
        n_z: 15,
        ..Default::default()
    };
    let op = newtonian_point();
    let base = equilibrium(&Bearing::TABLE1, &op, &opts).unwrap();
    let double_visc = Bearing {
        viscosity_pa_s: 0.22,
        ..Bearing::TABLE1
    };
    let both = equilibrium(
        &double_visc,
        &OperatingPoint {
            load_n: 2000.0,
            ..op
        },
        &opts,
    )
    .unwrap();
    assert!((both.eccentricity_ratio - base.eccentricity_ratio).abs() < 1e-7);
    let fast = equilibrium(
        &Bearing::TABLE1,
        &OperatingPoint {
            speed_rpm: 400.0,
            load_n: 2000.0,
            ..op
        },
        &opts,
    )
    .unwrap();
    assert!((fast.eccentricity_ratio - base.eccentricity_ratio).abs() < 1e-7);
}

/// at B = 0 the MRF film is exactly the Newtonian
/// one (same pressures, bit for bit), whatever the zero-field choice of
/// a Newtonian default.
#[test]
fn newtonian_limit_at_zero_field_is_exact() {
    let opts = SolverOptions {
        n_theta: 60,
        n_z: 11,
        ..Default::default()
    };
    let b = Bearing::TABLE1;
    let state = JournalState {
        x: 0.4,
        y: -0.3,
        vx: 0.01,
        vy: -0.02,
    };
    let (film, _) = film_force(&b, &newtonian_point(), &state, &opts).unwrap();
    let plain = crate::reynolds::solve_state_from(
        &state,
        b.length_m / b.radius_m(),
        &opts,
        &|_, _| 1.0,
        None,
    )
    .unwrap();
    assert_eq!(film.pressure, plain.pressure);
    // The literal fit keeps a yield stress at B = 0 and so a stiffer film.
    let literal = OperatingPoint {
        zero_field: ZeroField::Literal,
        ..newtonian_point()
    };
    let (lit, _) = film_force(&b, &literal, &state, &opts).unwrap();
    assert!(lit.load() > 1.01 * film.load());
}

#[test]
fn field_in_the_loaded_half_lifts_the_journal() {
    let opts = SolverOptions {
        n_theta: 90,
        n_z: 15,
        ..Default::default()
    };
    let op = newtonian_point();
    let e0 = equilibrium(&Bearing::TABLE1, &op, &opts)
        .unwrap()
        .eccentricity_ratio;
    let e50 = equilibrium(
        &Bearing::TABLE1,
        &OperatingPoint {
            flux_density_t: 0.05,
            ..op
        },
        &opts,
    )
    .unwrap()
    .eccentricity_ratio;
    assert!(e50 < e0, "50 mT: {e50} vs 0 mT: {e0}");
    assert!(equilibrium(
        &Bearing {
            radial_clearance_m: 0.0,
            ..Bearing::TABLE1
        },
        &op,
        &opts
    )
    .is_err());
}

/// the equilibrium is found on every grid, from the coarsest to
/// the default, for every current and load where the film can carry the
/// load inside the clearance (its capacity at eccentricity 0.99 is checked
/// independently, by the attitude scan of `load_capacity`), and refused
/// with the capacity in the message otherwise.
#[test]
fn equilibrium_converges_wherever_one_exists() {
    let coil = crate::mrf::CoilField::default();
    for (n_theta, n_z) in [(8, 3), (12, 3), (24, 5), (60, 11)] {
        let options = SolverOptions {
            n_theta,
            n_z,
            ..Default::default()
        };
        for current in [0.0, 1.0, 2.0, 8.0] {
            for load in [50.0, 972.8, 5000.0, 10000.0] {
                let op = OperatingPoint {
                    speed_rpm: 200.0,
                    load_n: load,
                    flux_density_t: coil.flux_density_t(current),
                    zero_field: Default::default(),
                };
                let found = equilibrium(&Bearing::TABLE1, &op, &options);
                let capacity = load_capacity(&Bearing::TABLE1, &op, &options, 0.99).unwrap();
                if capacity > 1.02 * load {
                    let e = found.as_ref().unwrap_or_else(|err| panic!("{n_theta} x {n_z}, {current} A, {load} N (capacity {capacity} N at 0.99): {err}"));
                    let (_, f) = film_force(&Bearing::TABLE1, &op, &e.state, &options).unwrap();
                    assert!(
                        f[0].abs() < 1e-6 * load && (f[1] - load).abs() < 1e-6 * load,
                        "{f:?}"
                    );
                    assert!(e.eccentricity_ratio < MAX_ECCENTRICITY);
                }
                if let Err(err) = &found {
                    assert!(err.contains("carries at most"), "{err}");
                }
            }
        }
    }
}
