use super::*;
use crate::functions::{Benchmark, Function};
use crate::stats::{rank_sum, summary};

fn shifted_sphere_5d() -> FnProblem<impl Fn(&[f64]) -> f64 + Sync> {
    let optimum = [12.5, -33.0, 7.25, 60.0, -81.0];
    FnProblem {
        lower: vec![-100.0; 5],
        upper: vec![100.0; 5],
        f: move |x: &[f64]| x.iter().zip(&optimum).map(|(a, b)| (a - b).powi(2)).sum(),
    }
}

fn check_run(r: &OptimizationResult, p: &dyn Problem, iterations: usize, population: usize) {
    assert_eq!(r.history.len(), iterations);
    assert_eq!(r.evaluations, population * iterations);
    assert!(
        r.history.windows(2).all(|w| w[1] <= w[0]),
        "best-so-far never rises"
    );
    assert_eq!(*r.history.last().unwrap(), r.best_f);
    assert_eq!(p.evaluate(&r.best_x), r.best_f);
}

/// Each optimizer must find the optimum of a shifted 5-D sphere
/// to 1e-6. GA and PSO do (30 x 1000; the GA needs more than 500
/// generations). GWO as Mirjalili released it does not: its step is
/// a |C X_leader - X|, which near convergence is about a |X_leader|, so it
/// shrinks to zero only at the origin and the last steps (a = 4 / Nmax) still
/// scatter by ~0.1 around an optimum 80 away; it ends near 1e-3. The paper's
/// IGWO is worse: its inertia w -> 0 multiplies positions, so the late
/// iterations throw the pack towards the origin and it ends near 1. These
/// figures are asserted so that any change of behaviour shows.
#[test]
fn shifted_5d_sphere() {
    let p = shifted_sphere_5d();
    let (population, iterations) = (30, 1000);
    let budget = Budget {
        population,
        iterations,
    };
    for opt in [&Ga::default() as &dyn Optimizer, &Pso::default()] {
        let r = opt.minimize(&p, budget, 1);
        check_run(&r, &p, iterations, population);
        assert!(r.best_f < 1e-6, "{}: {}", opt.name(), r.best_f);
    }
    let gwo = Gwo.minimize(&p, budget, 1);
    check_run(&gwo, &p, iterations, population);
    assert!(
        gwo.best_f < 1e-2 && gwo.best_f > 1e-6,
        "GWO: {}",
        gwo.best_f
    );
    for igwo in [Igwo::default(), Igwo::literal()] {
        let r = igwo.minimize(&p, budget, 1);
        check_run(&r, &p, iterations, population);
        assert!(
            r.best_f < 500.0 && r.best_f > gwo.best_f,
            "{}: {}",
            igwo.name(),
            r.best_f
        );
    }
}

/// Near the origin the GWO family does reach 1e-6: the same sphere with its
/// optimum at 0.01 of the distance.
#[test]
fn gwo_family_refines_near_the_origin() {
    let optimum = [0.125, -0.33, 0.0725, 0.6, -0.81];
    let p = FnProblem {
        lower: vec![-100.0; 5],
        upper: vec![100.0; 5],
        f: move |x: &[f64]| x.iter().zip(&optimum).map(|(a, b)| (a - b).powi(2)).sum(),
    };
    let r = Gwo.minimize(
        &p,
        Budget {
            population: 30,
            iterations: 1000,
        },
        1,
    );
    assert!(r.best_f < 1e-6, "GWO: {}", r.best_f);
}

/// Mirjalili's GWO mean on 30-D Sphere is 6.59e-28 (his Table 5): below
/// 1e-20 in most seeds.
#[test]
fn gwo_reaches_mirjalili_precision_on_sphere() {
    let p = Benchmark::new(Function::Sphere, 30);
    let finals: Vec<f64> = (0..6)
        .map(|s| Gwo.minimize(&p, Budget::BENCHMARK, s).best_f)
        .collect();
    let good = finals.iter().filter(|&&f| f < 1e-20).count();
    assert!(good >= 5, "{finals:?}");
}

#[test]
fn same_seed_is_bit_identical_on_one_and_two_threads() {
    let p = Benchmark::shifted(Function::Rastrigin, 10);
    let budget = Budget {
        population: 20,
        iterations: 60,
    };
    for opt in paper_optimizers() {
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| opt.minimize(&p, budget, 42))
        };
        let (a, b) = (run(1), run(2));
        assert_eq!(a, b, "{}", opt.name());
        assert_ne!(
            a,
            opt.minimize(&p, budget, 43),
            "{}: another seed gives another run",
            opt.name()
        );
    }
}

/// The inertia weight of IGWO multiplies positions and so pulls the pack to
/// the origin; GWO's C X_leader term does too (a known defect of GWO). Both
/// look far better on the 30-D Sphere, whose optimum is the origin, than on
/// the same function shifted, whereas PSO hardly cares where the optimum is.
#[test]
fn gwo_and_igwo_are_biased_towards_the_origin() {
    let budget = Budget {
        population: 30,
        iterations: 300,
    };
    let plain = Benchmark::new(Function::Sphere, 30);
    let shifted = Benchmark::shifted(Function::Sphere, 30);
    let run = |opt: &dyn Optimizer, p: &Benchmark| opt.minimize(p, budget, 3).best_f;
    let igwo = Igwo::default();
    let (ip, is) = (run(&igwo, &plain), run(&igwo, &shifted));
    assert!(ip < 1e-60 && is > 1e-3, "IGWO plain {ip} vs shifted {is}");
    let (gp, gs) = (run(&Gwo, &plain), run(&Gwo, &shifted));
    assert!(gp < 1e-10 && gs > 1e-3, "GWO plain {gp} vs shifted {gs}");
    let pso = Pso::default();
    let (pp, ps) = (run(&pso, &plain), run(&pso, &shifted));
    assert!(
        ps < 100.0 * pp && pp < 100.0 * ps,
        "PSO plain {pp} vs shifted {ps}"
    );
}

#[test]
fn igwo_schedules_follow_eqs_29_and_31() {
    assert_eq!(Igwo::a(0, 100), 2.0);
    assert!(Igwo::a(100, 100).abs() < 1e-15);
    // Nonlinear: below the linear schedule in the middle (faster decrease).
    assert!(Igwo::a(50, 100) < 1.0);
    let p = Igwo::default();
    assert_eq!(p.w(0, 100), 2.0);
    assert_eq!(p.w(50, 100), 1.0);
    // Eq. 31 as printed is the constant 0.5 for wi = 2, wf = 0.
    let lit = Igwo::literal();
    assert_eq!(lit.w(0, 100), 0.5);
    assert_eq!(lit.w(77, 100), 0.5);
}

#[test]
fn benchmark_functions_have_their_optima() {
    let z = vec![0.0; 30];
    assert_eq!(Function::Sphere.value(&z), 0.0);
    assert_eq!(Function::Rastrigin.value(&z), 0.0);
    assert!(Function::Griewank.value(&z).abs() < 1e-15);
    assert_eq!(Function::StepFloor.value(&z), 0.0);
    // The released Step has its minimum at -0.5, the printed one anywhere in [-0.5, 0.5).
    assert_eq!(Function::Step.value(&vec![-0.5; 30]), 0.0);
    assert_eq!(Function::StepFloor.value(&vec![0.3; 30]), 0.0);
    assert!(Function::Step.value(&vec![0.3; 30]) > 0.0);
    let s = Benchmark::shifted(Function::Rastrigin, 30);
    let opt = s.shift.clone().unwrap();
    assert_eq!(s.evaluate(&opt), 0.0);
    assert!(opt.iter().all(|v| v.abs() <= 0.6 * 5.12));
    assert!(
        s.evaluate(&z) > 1.0,
        "the origin is not the optimum any more"
    );
}

#[test]
fn rank_sum_matches_scipy() {
    // scipy.stats.ranksums([1,2,3,4,5], [6,7,8,9,10]): statistic -2.6111648, p 0.0090234.
    let r = rank_sum(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0]);
    assert!((r.z + 2.6111648).abs() < 1e-6, "{}", r.z);
    assert!((r.p_value - 0.0090234).abs() < 1e-6, "{}", r.p_value);
    // Identical samples: no difference.
    let same = rank_sum(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]);
    assert_eq!(same.z, 0.0);
    assert!((same.p_value - 1.0).abs() < 1e-6);
}

#[test]
fn summary_statistics() {
    let s = summary(&[3.0, 1.0, 2.0, 10.0]);
    assert_eq!(s.best, 1.0);
    assert_eq!(s.mean, 4.0);
    assert_eq!(s.median, 2.5);
    assert!((s.std - (50.0f64 / 3.0).sqrt()).abs() < 1e-12);
}

#[test]
fn summary_spread_of_tiny_values_does_not_underflow() {
    // IGWO's Table 3 Sphere results are near 1e-177: their squared deviations
    // (1e-354) underflow, and a naive sample std printed 0 while best and
    // mean differed. The same set scaled up by 1e170 must give the same
    // relative spread.
    let tiny = [1.0e-170, 3.0e-170, 2.0e-170, 6.0e-170];
    let unit: Vec<f64> = tiny.iter().map(|v| v * 1e170).collect();
    let (s_tiny, s_unit) = (summary(&tiny), summary(&unit));
    assert!(s_tiny.std > 0.0);
    let relative = (s_tiny.std * 1e170 - s_unit.std).abs() / s_unit.std;
    assert!(relative < 1e-12, "std {} vs {}", s_tiny.std, s_unit.std);
    // Sample std of 1, 3, 2, 6: mean 3, squared deviations 4 + 0 + 1 + 9 = 14, / 3.
    assert!((s_unit.std - (14.0f64 / 3.0).sqrt()).abs() < 1e-12);
    assert_eq!(summary(&[5e-300, 5e-300]).std, 0.0);
}
