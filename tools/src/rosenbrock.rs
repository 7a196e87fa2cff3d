//! An integrator for stiff systems: the two-stage Rosenbrock method ROS2
//! (Verwer, Spee, Blom, Hundsdorfer, SIAM J. Sci. Comput. 20, 1999),
//! second order and L-stable, with gamma = 1 + 1/sqrt(2):
//!
//! (I - gamma h J) k1 = f(t, x)
//! (I - gamma h J) k2 = f(t + h, x + h k1) - 2 k1
//! x(t + h) = x + 3/2 h k1 + 1/2 h k2
//!
//! It is second order for any matrix J (a W-method), so the Jacobian of the
//! autonomous system (x, t)' = (f, 1), made by forward differences, is kept
//! from step to step and made again only after a rejected step or every
//! [`JACOBIAN_AGE`] steps. The error is estimated by step doubling (a step
//! by h against two by h/2, whose result goes on): ROS2's embedded
//! first-order solution is not L-stable and would hold a stiff system to the
//! explicit step limit. The samples between steps are the parabola through
//! the start, the middle and the end of the step.
//!
//! The Model Exchange master uses it where the explicit Dormand-Prince solver
//! gives up: the physics plant models, whose squeeze-film damping puts
//! eigenvalues near -5e4 1/s.

use anyhow::{bail, Result};
use nalgebra::{DMatrix, DVector, Dyn, LU};

/// Steps a Jacobian is kept for at the most.
pub const JACOBIAN_AGE: usize = 25;

/// What the integrator did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ros2Stats {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    /// Evaluations of f, those for the Jacobians included.
    pub evaluations: u64,
    pub jacobians: u64,
}

/// The right-hand side: f(t, x) into dx.
pub type RightHandSide<'a> = dyn FnMut(f64, &[f64], &mut [f64]) -> Result<()> + 'a;

/// Integrates x' = f(t, x) from `t0` (state `x0`) to `t1` with the error per
/// component held to `absolute + relative |x|` (root mean square). Returns
/// the state at t0 + k `sample_s` (k = 0, 1, ...; the last sample at `t1`),
/// and stops after the step at which `after_step(t, x)` returns true (the
/// samples end there).
pub fn integrate(
    f: &mut RightHandSide<'_>,
    after_step: &mut dyn FnMut(f64, &[f64]) -> Result<bool>,
    (t0, t1): (f64, f64),
    x0: &[f64],
    sample_s: f64,
    (relative, absolute): (f64, f64),
) -> Result<(Vec<Vec<f64>>, Ros2Stats)> {
    let n = x0.len();
    let mut stats = Ros2Stats::default();
    let mut eval = |t: f64, x: &DVector<f64>, stats: &mut Ros2Stats| -> Result<DVector<f64>> {
        let mut dx = DVector::zeros(n);
        stats.evaluations += 1;
        f(t, x.as_slice(), dx.as_mut_slice())?;
        Ok(dx)
    };
    let samples = ((t1 - t0) / sample_s).round() as usize + 1;
    let sample_time = |k: usize| {
        if k + 1 >= samples {
            t1
        } else {
            t0 + k as f64 * sample_s
        }
    };
    let (mut t, mut x) = (t0, DVector::from_column_slice(x0));
    let mut fx = eval(t, &x, &mut stats)?;
    let mut out = vec![x0.to_vec()];
    // The first step as Hairer, Norsett and Wanner choose it (Solving ODEs
    // I, II.4): a hundredth of the state's size over its rate, both in
    // units of the tolerance; the controller grows it from there.
    let rms = |v: &DVector<f64>| {
        ((0..n)
            .map(|i| (v[i] / (absolute + relative * x0[i].abs())).powi(2))
            .sum::<f64>()
            / n.max(1) as f64)
            .sqrt()
    };
    let (size, rate) = (rms(&x), rms(&fx));
    let mut h = if size < 1e-5 || rate < 1e-5 {
        1e-6
    } else {
        0.01 * size / rate
    }
    .min(t1 - t0);
    let mut jacobian: Option<DMatrix<f64>> = None;
    let mut age = 0;
    while t < t1 && out.len() < samples {
        h = h.min(t1 - t);
        if h <= 1e-14 * t.abs().max(1.0) {
            bail!(
                "the step size fell below {h:e} s at t = {t} s: the solution changes faster than \
                 the tolerance can follow (an unstable loop, or an input far outside its range?)"
            );
        }
        // The method runs on the autonomous system (x, t)' = (f, 1): its
        // Jacobian has df/dt as a last column, so a time-dependent f (the
        // unbalance, a ramp) keeps the order.
        if jacobian.is_none() || age >= JACOBIAN_AGE {
            let mut jac = DMatrix::zeros(n + 1, n + 1);
            for j in 0..=n {
                let (delta, column) = if j < n {
                    let delta = 1e-8 * x[j].abs().max(1.0);
                    let mut moved = x.clone();
                    moved[j] += delta;
                    (delta, eval(t, &moved, &mut stats)?)
                } else {
                    let delta = 1e-8 * t.abs().max(1.0);
                    (delta, eval(t + delta, &x, &mut stats)?)
                };
                jac.view_mut((0, j), (n, 1))
                    .copy_from(&((column - &fx) / delta));
            }
            stats.jacobians += 1;
            jacobian = Some(jac);
            age = 0;
        }
        let jac = jacobian.as_ref().expect("made above");
        // The step by h and the same in two halves: their difference is
        // the error of the steps themselves (the embedded first-order
        // solution of ROS2 is not L-stable, so on the stiff components it
        // would hold the step to the explicit limit). The halves go on.
        let (whole_lu, half_lu) = (stage_matrix(jac, h), stage_matrix(jac, 0.5 * h));
        let whole = ros2_step(&mut eval, &mut stats, &whole_lu, (t, h), &x, &fx)?;
        let first_half = ros2_step(&mut eval, &mut stats, &half_lu, (t, 0.5 * h), &x, &fx)?;
        let (mid, halves) = match first_half {
            Some(mid) => {
                let f_mid = eval(t + 0.5 * h, &mid, &mut stats)?;
                let end = ros2_step(
                    &mut eval,
                    &mut stats,
                    &half_lu,
                    (t + 0.5 * h, 0.5 * h),
                    &mid,
                    &f_mid,
                )?;
                (mid, end)
            }
            None => (x.clone(), None),
        };
        let (Some(whole), Some(next)) = (whole, halves) else {
            // I - gamma h J singular: a shorter step and a fresh Jacobian.
            h *= 0.25;
            jacobian = None;
            stats.rejected_steps += 1;
            continue;
        };
        // Second order: the halves' error is (halves - whole) / (2^2 - 1).
        let norm = ((0..n)
            .map(|i| {
                let error = (next[i] - whole[i]) / 3.0;
                (error / (absolute + relative * x[i].abs().max(next[i].abs()))).powi(2)
            })
            .sum::<f64>()
            / n.max(1) as f64)
            .sqrt();
        // The local error goes as h^3.
        let factor = if norm > 0.0 {
            (0.9 * norm.powf(-1.0 / 3.0)).clamp(0.2, 4.0)
        } else {
            4.0
        };
        if !norm.is_finite() || norm > 1.0 {
            h *= factor.min(0.5);
            jacobian = None;
            stats.rejected_steps += 1;
            continue;
        }
        let f_next = eval(t + h, &next, &mut stats)?;
        // Samples in (t, t + h]: the parabola through the start, the middle
        // and the end (no slopes: on a stiff component f magnifies the
        // state's error by the stiffness).
        while out.len() < samples && sample_time(out.len()) <= t + h {
            let s = ((sample_time(out.len()) - t) / h).clamp(0.0, 1.0);
            let (l0, l1, l2) = (
                2.0 * (s - 0.5) * (s - 1.0),
                -4.0 * s * (s - 1.0),
                2.0 * s * (s - 0.5),
            );
            let y = &x * l0 + &mid * l1 + &next * l2;
            out.push(y.as_slice().to_vec());
        }
        t += h;
        x = next;
        fx = f_next;
        age += 1;
        stats.accepted_steps += 1;
        h *= factor;
        if after_step(t, x.as_slice())? {
            break;
        }
    }
    Ok((out, stats))
}

/// ROS2's gamma.
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// I - gamma h J, factorized, for the autonomous system's Jacobian `jac`.
fn stage_matrix(jac: &DMatrix<f64>, h: f64) -> LU<f64, Dyn, Dyn> {
    (DMatrix::identity(jac.nrows(), jac.ncols()) - jac * (GAMMA * h)).lu()
}

/// One ROS2 step from (t, x), f(t, x) = `fx`, by h, on the autonomous
/// system (x, t)' = (f, 1); `lu` is [`stage_matrix`] for this h. None if
/// I - gamma h J is singular.
fn ros2_step(
    eval: &mut impl FnMut(f64, &DVector<f64>, &mut Ros2Stats) -> Result<DVector<f64>>,
    stats: &mut Ros2Stats,
    lu: &LU<f64, Dyn, Dyn>,
    (t, h): (f64, f64),
    x: &DVector<f64>,
    fx: &DVector<f64>,
) -> Result<Option<DVector<f64>>> {
    let n = x.len();
    let Some(k1) = lu.solve(&fx.push(1.0)) else {
        return Ok(None);
    };
    let f1 = eval(t + h * k1[n], &(x + k1.rows(0, n) * h), stats)?;
    let Some(k2) = lu.solve(&(f1.push(1.0) - &k1 * 2.0)) else {
        return Ok(None);
    };
    Ok(Some(
        x + k1.rows(0, n) * (1.5 * h) + k2.rows(0, n) * (0.5 * h),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x1' = -x1, x2' = -1e5 (x2 - cos t): stiff (eigenvalues -1 and -1e5).
    /// The exact x1 is exp(-t); x2 follows cos t to within 1e-5 after the
    /// first microseconds. An explicit solver needs h < 3e-5 s here.
    #[test]
    fn a_stiff_system_in_few_steps_and_to_its_tolerance() {
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<()> {
            dx[0] = -x[0];
            dx[1] = -1e5 * (x[1] - t.cos());
            Ok(())
        };
        let mut steps_seen = 0;
        let (out, stats) = integrate(
            &mut f,
            &mut |_, _| {
                steps_seen += 1;
                Ok(false)
            },
            (0.0, 2.0),
            &[1.0, 0.0],
            0.1,
            (1e-6, 1e-9),
        )
        .unwrap();
        assert_eq!(out.len(), 21);
        for (k, x) in out.iter().enumerate() {
            let t = k as f64 * 0.1;
            assert!((x[0] - (-t).exp()).abs() < 2e-5, "x1({t}) = {}", x[0]);
            if t > 0.0 {
                assert!((x[1] - t.cos()).abs() < 2e-5, "x2({t}) = {}", x[1]);
            }
        }
        assert_eq!(steps_seen, stats.accepted_steps);
        assert!(
            stats.accepted_steps < 3000,
            "{stats:?}: an explicit method needs about 7e4 steps"
        );
        assert!(stats.jacobians >= 1);
    }

    /// A tighter tolerance gives a smaller error (second order: about 10x
    /// per 100x in the tolerance), on x' = -x.
    #[test]
    fn the_error_follows_the_tolerance() {
        let error = |tol: f64| {
            let mut f = |_: f64, x: &[f64], dx: &mut [f64]| -> Result<()> {
                dx[0] = -x[0];
                Ok(())
            };
            let (out, _) = integrate(
                &mut f,
                &mut |_, _| Ok(false),
                (0.0, 1.0),
                &[1.0],
                1.0,
                (tol, tol),
            )
            .unwrap();
            (out.last().unwrap()[0] - (-1.0f64).exp()).abs()
        };
        // Local error control: the global error is the tolerance times
        // the number of steps, give or take.
        let (coarse, fine) = (error(1e-4), error(1e-8));
        assert!(fine < coarse / 30.0, "{coarse:e} -> {fine:e}");
        assert!(fine < 1e-5, "{fine:e}");
    }

    #[test]
    fn stops_after_the_step_the_hook_asks_for() {
        let mut f = |_: f64, _: &[f64], dx: &mut [f64]| -> Result<()> {
            dx[0] = 1.0;
            Ok(())
        };
        let mut stopped_at = f64::NAN;
        let (out, stats) = integrate(
            &mut f,
            &mut |t, _| {
                stopped_at = t;
                Ok(t > 0.05)
            },
            (0.0, 1.0),
            &[0.0],
            0.01,
            (1e-6, 1e-6),
        )
        .unwrap();
        assert!(stopped_at > 0.05 && stopped_at < 1.0, "{stopped_at}");
        // The samples up to the step it stopped after, no further.
        assert_eq!(out.len(), (stopped_at / 0.01).floor() as usize + 1);
        assert!(stats.accepted_steps >= 1);
        // x = t exactly (a linear solution is reproduced).
        for (k, x) in out.iter().enumerate() {
            assert!((x[0] - k as f64 * 0.01).abs() < 1e-12);
        }
    }
}
