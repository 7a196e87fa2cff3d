use super::*;

fn coarse() -> RotorSystem {
    let mut sys = RotorSystem::paper();
    sys.options.n_theta = 36;
    sys.options.n_z = 7;
    sys
}

/// The paper (section "The performance evaluation"): with current the
/// orbit is smaller and the rotor settles at a point. A short, coarse run.
#[test]
fn released_rotor_spirals_to_a_higher_point_with_current() {
    let orbits =
        orbits_for_currents(&coarse(), &[0.0, 2.0], Excitation::Release, 0.6, 2e-4).unwrap();
    let (o0, o2) = (&orbits[0], &orbits[1]);
    // Released at the centre, each ends at its own static equilibrium.
    for o in &orbits {
        let last = o.samples.last().unwrap();
        let d = o.distance_to_equilibrium(last);
        assert!(d < 1.0, "{} A ends {d} um from equilibrium", o.current_a);
        assert!(o.spiral_overshoot_um() > 0.0 && o.settling_time_s(1.0).is_some());
    }
    assert!(
        o2.equilibrium_um.1 > o0.equilibrium_um.1,
        "current lifts the journal"
    );
    assert!(
        o2.max_excursion_um() < o0.max_excursion_um(),
        "2 A {} um vs 0 A {} um",
        o2.max_excursion_um(),
        o0.max_excursion_um()
    );
    let md = orbit_table(&orbits, Excitation::Release, 0.6);
    assert_eq!(md.lines().count(), 4, "{md}");
}

/// An ellipse traced at 200 rpm, sampled every millisecond for `duration_s`.
fn ellipse(duration_s: f64) -> Orbit {
    let omega = 200.0 * std::f64::consts::PI / 30.0;
    let n = (duration_s / 1e-3).round() as usize;
    Orbit {
        current_a: 0.0,
        speed_rpm: 200.0,
        external_load_n: 1000.0,
        samples: (0..=n)
            .map(|k| {
                let t = k as f64 * 1e-3;
                (t, 3.0 * (omega * t).cos(), (omega * t).sin())
            })
            .collect(),
        equilibrium_um: (0.0, 0.0),
        film_solves: 0,
        film_sweeps: 0,
        wall_time_s: 0.0,
    }
}

/// The signed area of a closed polyline (positive: counter-clockwise).
fn signed_area(lap: &[(f64, f64, f64)]) -> f64 {
    0.5 * lap
        .windows(2)
        .map(|w| w[0].1 * w[1].2 - w[1].1 * w[0].2)
        .sum::<f64>()
}

#[test]
fn the_steady_lap_is_the_last_revolution_closed() {
    let orbit = ellipse(1.0);
    let lap = orbit.steady_lap().unwrap();
    let (first, last) = (lap[0], *lap.last().unwrap());
    assert_eq!((first.1, first.2), (last.1, last.2), "closed");
    // One revolution at 200 rpm is 0.3 s: 300 samples from 0.7 s, and the
    // first again at 1.0 s.
    assert!(
        (first.0 - 0.7).abs() < 1e-9 && (last.0 - 1.0).abs() < 1e-9,
        "{first:?} {last:?}"
    );
    assert_eq!(lap.len(), 301 + 1);
    assert!((last.0 - first.0 - orbit.revolution_s()).abs() < 1e-12);
    // The whole ellipse, once: pi a b.
    assert!((signed_area(&lap) - std::f64::consts::PI * 3.0).abs() < 2e-3);
    assert!(
        ellipse(0.25).steady_lap().is_none(),
        "shorter than a revolution"
    );
}

#[test]
fn the_settled_tail_stays_within_the_band() {
    let orbits = orbits_for_currents(&coarse(), &[0.0], Excitation::Release, 0.6, 2e-4).unwrap();
    let o = &orbits[0];
    let tail = o.settled_tail(1.0);
    assert!(!tail.is_empty() && tail.len() < o.samples.len());
    assert!(tail.iter().all(|s| o.distance_to_equilibrium(s) <= 1.0));
    let before = o.samples[o.samples.len() - tail.len() - 1];
    assert!(o.distance_to_equilibrium(&before) > 1.0);
    assert_eq!(Some(tail[0].0), o.settling_time_s(1.0));
}

/// A released orbit sampled every 10 ms for 0.6 s whose distance to
/// its equilibrium (at the origin) is `distance(t)`, along x.
fn approach(current_a: f64, distance: impl Fn(f64) -> f64) -> Orbit {
    Orbit {
        samples: (0..=60)
            .map(|k| {
                let t = k as f64 * 0.01;
                (t, distance(t), 0.0)
            })
            .collect(),
        current_a,
        ..ellipse(0.0)
    }
}

/// The legend of Figure 10's right panel says how far each path ends
/// from its equilibrium, the number the samples give, and which paths
/// never come within the band; the title claims no path reaches it.
#[test]
fn the_settled_panels_texts_say_where_each_path_ends() {
    let settled = approach(0.0, |t| 50.0 * (-20.0 * t).exp());
    let ends_off = approach(2.0, |t| if t < 0.5 { 40.0 * (0.5 - t) } else { 0.51 });
    let never_in = approach(1.0, |t| 30.0 - 40.0 * t);
    assert_eq!(
        settled_label(&settled, 1.0),
        "0 A (0 mT): 0.00 µm off at the end"
    );
    assert_eq!(
        settled_label(&ends_off, 1.0),
        "2 A (50 mT): 0.51 µm off at the end"
    );
    assert_eq!(
        settled_label(&never_in, 1.0),
        "1 A (25 mT): not within 1 µm by the end (6.00 µm off), not drawn"
    );
    assert!(never_in.settled_tail(1.0).is_empty(), "so it is not drawn");
    for o in [&settled, &ends_off, &never_in] {
        let last = o.samples.last().unwrap();
        let off = format!("{:.2} µm off", o.distance_to_equilibrium(last));
        assert!(settled_label(o, 1.0).contains(&off), "{off}");
    }
    let title = settled_panel_title(1.0, 0.6);
    assert_eq!(
        title,
        "From where each stays within 1 µm of its equilibrium to the end of the run (0.60 s)"
    );
    assert!(!title.to_lowercase().contains("settle") && !title.contains("reach"));
}

/// With an unbalance the orbit is a steady ellipse that does not shrink
/// to a point, but it is smaller with current (the film is stiffer).
#[test]
fn unbalance_orbit_shrinks_with_current() {
    let excitation = Excitation::Unbalance {
        unbalance_kg_m: 0.05,
    };
    let orbits = orbits_for_currents(&coarse(), &[0.0, 2.0], excitation, 0.6, 2e-4).unwrap();
    let (p0, p2) = (
        orbits[0].peak_to_peak_after(0.3),
        orbits[1].peak_to_peak_after(0.3),
    );
    assert!(p0.0 > 0.1 && p0.1 > 0.1, "a steady orbit remains: {p0:?}");
    assert!(p2.0 < p0.0, "x: 2 A {p2:?} vs 0 A {p0:?}");
    // figure10_unbalance.png's lap: one revolution (0.3 s at 200 rpm),
    // closed, whirling forward (counter-clockwise, with the shaft).
    for o in &orbits {
        let lap = o.steady_lap().unwrap();
        let (first, last) = (lap[0], *lap.last().unwrap());
        assert_eq!((first.1, first.2), (last.1, last.2));
        // From the sample 0.3 s before the end (every 2 ms) to the end.
        let end = o.samples.last().unwrap().0;
        assert!((first.0 - (end - 0.3)).abs() < 1e-9, "{first:?}, end {end}");
        assert_eq!(lap[lap.len() - 2].0, end);
        assert!((last.0 - first.0 - o.revolution_s()).abs() < 1e-12);
        assert!(
            signed_area(&lap) > 0.0,
            "{} A whirls backwards",
            o.current_a
        );
    }
}
