//! `fmu-check simulate`, the cross-check mode, run as a program: the
//! toolkit's examples of the Reference FMUs' models (target/fmu-examples)
//! against references computed here from their exact solutions or from an
//! integration of their equations of our own, our plant FMU (target/fmu)
//! against its transfer functions integrated here, a deliberately wrong
//! reference, the PNG, and the command line's mistakes.

use std::path::{Path, PathBuf};

mod common;
use common::fmu;

#[path = "common/simulate_run.rs"]
mod simulate_run;
use simulate_run::{file, simulate};

fn example(name: &str) -> PathBuf {
    fmu("fmu-examples/2.0", &format!("{name}.fmu"))
}

/// A cross-check CSV of `names` sampled from `f(t)` at `times`.
fn csv(
    names: &[&str],
    times: impl IntoIterator<Item = f64>,
    f: impl Fn(f64) -> Vec<f64>,
) -> String {
    let mut text = std::iter::once("time")
        .chain(names.iter().copied())
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for t in times {
        let row: Vec<String> = std::iter::once(t)
            .chain(f(t))
            .map(|v| v.to_string())
            .collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

/// `n + 1` evenly spaced times over [0, stop].
fn grid(stop: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |k| stop * k as f64 / n as f64)
}

/// The classical RK4 solution of x' = f(t, x) from x0 at `times` (each
/// interval cut into steps of at most `h`): the tests' own integrator, not
/// the checker's, for models without a closed-form solution.
fn solution(
    f: impl Fn(f64, &[f64]) -> Vec<f64>,
    x0: &[f64],
    times: &[f64],
    h: f64,
) -> Vec<Vec<f64>> {
    let mut x = x0.to_vec();
    let mut out = vec![x.clone()];
    for w in times.windows(2) {
        let n = ((w[1] - w[0]) / h).ceil().max(1.0) as usize;
        let dt = (w[1] - w[0]) / n as f64;
        for k in 0..n {
            let t = w[0] + k as f64 * dt;
            let along = |x: &[f64], d: &[f64], c: f64| -> Vec<f64> {
                x.iter().zip(d).map(|(x, d)| x + c * d).collect()
            };
            let k1 = f(t, &x);
            let k2 = f(t + dt / 2.0, &along(&x, &k1, dt / 2.0));
            let k3 = f(t + dt / 2.0, &along(&x, &k2, dt / 2.0));
            let k4 = f(t + dt, &along(&x, &k3, dt));
            for i in 0..x.len() {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        out.push(x.clone());
    }
    out
}

#[test]
fn dahlquist_follows_its_exact_solution_under_both_interfaces() {
    let dir = tempfile::tempdir().unwrap();
    // x' = -k x, x(0) = 1, k = 1 (the model's defaults): x = exp(-t).
    let reference = file(
        &dir,
        "ref.csv",
        &csv(&["x"], grid(10.0, 200), |t| vec![(-t).exp()]),
    );
    for interface in ["cs", "me"] {
        // A tenth of the cross-check's band: RK4 at the default step 0.1
        // is closer than that.
        let run = simulate(
            &example("Dahlquist"),
            &[
                "--reference",
                &reference,
                "--interface",
                interface,
                "--tolerance",
                "0.01",
            ],
        );
        assert_eq!(run.status, 0, "{interface}: {run:?}");
        assert!(run.stdout.starts_with("PASS x: all "), "{run:?}");
    }
}

#[test]
fn a_wrong_reference_fails_naming_the_output_where_it_left_the_band_and_plots_it() {
    let dir = tempfile::tempdir().unwrap();
    // exp(-t / 2) where the model gives exp(-t).
    let wrong = file(
        &dir,
        "wrong.csv",
        &csv(&["x"], grid(10.0, 200), |t| vec![(-t / 2.0).exp()]),
    );
    let png = dir.path().join("differs.png");
    let result = dir.path().join("result.csv");
    let run = simulate(
        &example("Dahlquist"),
        &[
            "--reference",
            &wrong,
            "--plot",
            png.to_str().unwrap(),
            "--output",
            result.to_str().unwrap(),
        ],
    );
    assert_eq!(run.status, 1, "{run:?}");
    let line = run.stdout.lines().next().unwrap();
    assert!(
        line.starts_with("FAIL x: leaves the band at t = "),
        "{run:?}"
    );
    // The band's half-width is a tenth of the range (1 - exp(-5)); exp(-t)
    // and exp(-t/2) part by more than that, less the 2 % horizontal
    // window, near t = 0.4.
    let t: f64 = line["FAIL x: leaves the band at t = ".len()..]
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((0.2..0.8).contains(&t), "{line}");
    assert!(
        run.stderr.contains("1 of 1 outputs outside the band"),
        "{run:?}"
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 10_000,
        "{} bytes",
        bytes.len()
    );
    // The result as written is the model's exp(-t), not the reference.
    let written = std::fs::read_to_string(&result).unwrap();
    let last = written.lines().last().unwrap();
    let (t, x) = last.split_once(',').unwrap();
    let (t, x): (f64, f64) = (t.parse().unwrap(), x.parse().unwrap());
    assert_eq!(t, 10.0);
    assert!((x - (-10.0f64).exp()).abs() < 1e-5, "{last}");
}

/// The ball's height and speed, dropped from 1 m (g = -9.81, e = 0.7; at
/// rest once a bounce leaves it slower than v_min = 0.1 m/s): the
/// parabolas between bounces in closed form.
fn bouncing_ball(t: f64) -> Vec<f64> {
    let (g, e, v_min): (f64, f64, f64) = (-9.81, 0.7, 0.1);
    let (mut t0, mut h0, mut v0): (f64, f64, f64) = (0.0, 1.0, 0.0);
    loop {
        // h0 + v0 s + g s^2 / 2 = 0
        let s = (-v0 - (v0 * v0 - 2.0 * g * h0).sqrt()) / g;
        if t < t0 + s {
            let s = t - t0;
            return vec![h0 + v0 * s + g * s * s / 2.0, v0 + g * s];
        }
        let v = -e * (v0 + g * s);
        if v < v_min {
            return vec![0.0, 0.0];
        }
        (t0, h0, v0) = (t0 + s, 0.0, v);
    }
}

#[test]
fn bouncing_ball_bounces_where_its_parabolas_meet_the_ground() {
    let dir = tempfile::tempdir().unwrap();
    let reference = file(
        &dir,
        "ref.csv",
        &csv(&["h", "v"], grid(3.0, 3000), bouncing_ball),
    );
    // Under Model Exchange the checker's own integrator finds the state
    // events (the indicator h) by bisection: within a tenth of the
    // cross-check's band; without them the ball would fall through.
    let me = simulate(
        &example("BouncingBall"),
        &[
            "--reference",
            &reference,
            "--interface",
            "me",
            "--tolerance",
            "0.01",
        ],
    );
    assert_eq!(me.status, 0, "{me:?}");
    let cs = simulate(
        &example("BouncingBall"),
        &["--reference", &reference, "--interface", "cs"],
    );
    assert_eq!(cs.status, 0, "{cs:?}");
    assert!(
        cs.stdout.contains("PASS h: ") && cs.stdout.contains("PASS v: "),
        "{cs:?}"
    );
}

#[test]
fn stair_steps_at_its_time_events_and_ends_where_it_ends_the_simulation() {
    let dir = tempfile::tempdir().unwrap();
    // counter = 1 + floor(t), up to 10 at t = 9, when the FMU ends the run.
    let reference = file(
        &dir,
        "ref.csv",
        &csv(&["counter"], grid(10.0, 100), |t| {
            vec![(1.0 + t.floor()).min(10.0)]
        }),
    );
    for interface in ["me", "cs"] {
        let run = simulate(
            &example("Stair"),
            &["--reference", &reference, "--interface", interface],
        );
        assert_eq!(run.status, 0, "{interface}: {run:?}");
        assert!(run.stdout.contains("PASS counter: "), "{run:?}");
        assert!(
            run.stdout
                .contains("NOTE the FMU ended the simulation at t = 9"),
            "{interface}: {run:?}"
        );
    }
    // A counter one second late is outside the band.
    let late = file(
        &dir,
        "late.csv",
        &csv(&["counter"], grid(10.0, 100), |t| {
            vec![t.floor().clamp(1.0, 10.0)]
        }),
    );
    let run = simulate(
        &example("Stair"),
        &["--reference", &late, "--interface", "me"],
    );
    assert_eq!(run.status, 1, "{run:?}");
    assert!(
        run.stdout.contains("FAIL counter: leaves the band at t = "),
        "{run:?}"
    );
}

#[test]
fn feedthrough_follows_an_input_file_of_ramps_and_jumps_under_both_interfaces() {
    let dir = tempfile::tempdir().unwrap();
    // A ramp of the continuous input (read linearly between rows); at t = 1
    // a repeated row: the discrete inputs jump (held between rows).
    let rows = "0,0,0,0,0\n1,2,0,0,0\n1,2,1.5,3,1\n2,-1,1.5,3,1\n";
    let input = file(
        &dir,
        "in.csv",
        &format!(
            "\"time\",\"Float64_continuous_input\",\"Float64_discrete_input\",\"Int32_input\",\"Boolean_input\"\n{rows}"
        ),
    );
    let reference = file(
        &dir,
        "ref.csv",
        &format!(
            "time,Float64_continuous_output,Float64_discrete_output,Int32_output,Boolean_output\n{rows}"
        ),
    );
    for interface in ["cs", "me"] {
        let run = simulate(
            &example("Feedthrough"),
            &[
                "--input",
                &input,
                "--reference",
                &reference,
                "--interface",
                interface,
                "--tolerance",
                "0.01",
            ],
        );
        assert_eq!(run.status, 0, "{interface}: {run:?}");
        assert_eq!(run.stdout.matches("PASS ").count(), 4, "{run:?}");
    }
}

#[test]
fn van_der_pol_agrees_with_an_integration_of_its_equations() {
    let dir = tempfile::tempdir().unwrap();
    // x0' = x1, x1' = mu (1 - x0^2) x1 - x0; mu = 1, x(0) = (2, 0).
    let times: Vec<f64> = grid(20.0, 400).collect();
    let mu = 1.0;
    let x = solution(
        |_, x| vec![x[1], mu * (1.0 - x[0] * x[0]) * x[1] - x[0]],
        &[2.0, 0.0],
        &times,
        1e-3,
    );
    let reference = file(
        &dir,
        "ref.csv",
        &csv(&["x0", "x1"], times.iter().copied(), |t| {
            x[times.iter().position(|&s| s == t).unwrap()].clone()
        }),
    );
    for interface in ["cs", "me"] {
        let run = simulate(
            &example("VanDerPol"),
            &[
                "--reference",
                &reference,
                "--interface",
                interface,
                "--tolerance",
                "0.01",
            ],
        );
        assert_eq!(run.status, 0, "{interface}: {run:?}");
    }
}

/// Coefficients in ascending powers of s.
struct TransferFunction<'a> {
    numerator: &'a [f64],
    denominator: &'a [f64],
}

impl TransferFunction<'_> {
    /// z' of the controllable canonical form (z the states, `u` the input).
    fn derivatives(&self, z: &[f64], u: f64) -> Vec<f64> {
        let n = self.denominator.len() - 1;
        let lead = self.denominator[n];
        let mut dz: Vec<f64> = z[1..].to_vec();
        dz.push(
            u - (0..n)
                .map(|i| self.denominator[i] / lead * z[i])
                .sum::<f64>(),
        );
        dz
    }

    /// The output of the canonical form.
    fn output(&self, z: &[f64]) -> f64 {
        let lead = self.denominator[self.denominator.len() - 1];
        self.numerator
            .iter()
            .zip(z)
            .map(|(b, z)| b / lead * z)
            .sum()
    }
}

#[test]
fn our_plant_follows_its_transfer_functions_from_a_coil_current_file() {
    // The plant's documented transfer_function model (its description,
    // the paper's eqs. 19 and 20): coil current -> G1 -> film force -> G2
    // -> rotor_y, integrated here on their own.
    let g1 = TransferFunction {
        numerator: &[43.54, 1265.0],
        denominator: &[0.05389, 1.615, 1.0],
    };
    let g2 = TransferFunction {
        numerator: &[1.815, 36.73],
        denominator: &[58.55, 5442.0, 818200.0, 3646.0, 4.1],
    };
    // A ramp to 1 A over [0.1, 0.3] s, held, a ramp down to 0.5 A over [1, 1.2] s.
    let current_rows = [
        (0.0, 0.0),
        (0.1, 0.0),
        (0.3, 1.0),
        (1.0, 1.0),
        (1.2, 0.5),
        (2.0, 0.5),
    ];
    let current = |t: f64| {
        let k = current_rows.iter().rposition(|&(s, _)| s <= t).unwrap();
        match current_rows.get(k + 1) {
            Some(&(t1, u1)) => {
                let (t0, u0) = current_rows[k];
                u0 + (u1 - u0) * (t - t0) / (t1 - t0)
            }
            None => current_rows[k].1,
        }
    };
    let times: Vec<f64> = grid(2.0, 400).collect();
    let states = solution(
        |t, z| {
            let u = current(t);
            let mut dz = g1.derivatives(&z[..2], u);
            dz.extend(g2.derivatives(&z[2..], g1.output(&z[..2])));
            dz
        },
        &[0.0; 6],
        &times,
        1e-4,
    );
    let dir = tempfile::tempdir().unwrap();
    let input = file(
        &dir,
        "in.csv",
        &csv(&["coil_current"], current_rows.map(|r| r.0), |t| {
            vec![current(t)]
        }),
    );
    let reference = file(
        &dir,
        "ref.csv",
        &csv(&["film_force", "rotor_y"], times.iter().copied(), |t| {
            let z = &states[times.iter().position(|&s| s == t).unwrap()];
            vec![g1.output(&z[..2]), g2.output(&z[2..])]
        }),
    );
    let plant = fmu("fmu", "MrfBearingPlant.fmu");
    for interface in ["cs", "me"] {
        let run = simulate(
            &plant,
            &[
                "--input",
                &input,
                "--reference",
                &reference,
                "--interface",
                interface,
                "--step",
                "1e-3",
                "--tolerance",
                "0.01",
            ],
        );
        assert_eq!(run.status, 0, "{interface}: {run:?}");
        assert!(run.stdout.contains("PASS rotor_y: "), "{run:?}");
    }
    // The same plant against a reference of twice the gain: rotor_y fails.
    let doubled = file(
        &dir,
        "doubled.csv",
        &csv(&["rotor_y"], times.iter().copied(), |t| {
            let z = &states[times.iter().position(|&s| s == t).unwrap()];
            vec![2.0 * g2.output(&z[2..])]
        }),
    );
    let run = simulate(
        &plant,
        &["--input", &input, "--reference", &doubled, "--step", "1e-3"],
    );
    assert_eq!(run.status, 1, "{run:?}");
    assert!(
        run.stdout
            .starts_with("FAIL rotor_y: leaves the band at t = "),
        "{run:?}"
    );
}

/// The fixtures `tests/fixtures/simulate/closed_loop_*.csv` are the CSV
/// `mrf-tools simulate --stop-time 1 --step 2e-3` wrote (the closed loop of
/// our two FMUs, the paper's IGWO gains, the plant's transfer_function
/// model), split into the controller's coil current and the plant's
/// rotor_y and film_force.
fn closed_loop_fixture(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/simulate")
        .join(name);
    path.to_str().unwrap().to_owned()
}

#[test]
fn our_plant_alone_fed_the_closed_loops_coil_current_gives_its_rotor_y() {
    let plant = fmu("fmu", "MrfBearingPlant.fmu");
    let input = closed_loop_fixture("closed_loop_coil_current.csv");
    let reference = closed_loop_fixture("closed_loop_rotor_y.csv");
    // Co-Simulation at the loop's step holds each current over its step,
    // as the loop did: the same samples, within a hundredth of the band.
    let cs = simulate(
        &plant,
        &[
            "--input",
            &input,
            "--reference",
            &reference,
            "--step",
            "2e-3",
            "--tolerance",
            "0.001",
        ],
    );
    assert_eq!(cs.status, 0, "{cs:?}");
    assert!(
        cs.stdout.contains("PASS rotor_y: ") && cs.stdout.contains("PASS film_force: "),
        "{cs:?}"
    );
    // Model Exchange reads the held current linearly between rows, as the
    // cross-check's rule says: half a step off, within the cross-check's band.
    let me = simulate(
        &plant,
        &[
            "--input",
            &input,
            "--reference",
            &reference,
            "--step",
            "2e-3",
            "--interface",
            "me",
        ],
    );
    assert_eq!(me.status, 0, "{me:?}");
}
