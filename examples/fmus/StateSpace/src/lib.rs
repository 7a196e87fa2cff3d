//! StateSpace: the linear time-invariant system x' = A x + B u,
//! y = C x + D u, x(0) = x0, with m inputs, n states and r outputs (the
//! Reference FMUs' StateSpace, written on fmu-export): the matrices, the
//! input, the output and the state are FMI 3.0 arrays whose dimensions are
//! the structural parameters m, n and r. FMI 3.0 only: FMI 2.0 has no arrays.
//!
//! The layer has no Configuration Mode, so m, n and r are fixed at their
//! start values (3, as the Reference FMU's); the matrices, x0 and u can be
//! set (A, B, C, D and x0 are tunable parameters, u is an input).

use fmu_export::model_description::{
    units, DefaultExperiment, Dimension, Elements, ModelDescription, Unit, Variability,
};
use fmu_export::{Context, Equations, ModelError, Values};
use Dimension::Parameter as Sized;
use Variability::Tunable;

/// The unit of der(x).
const PER_SECOND: Unit = Unit::new("1/s", 0, 0, -1, 0, 1.0);

/// The 3 x 3 identity, row-major: the Reference FMU's start of A, B, C, D.
fn identity() -> Elements {
    Elements::Float64(vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
}

fmu_export::variables! {
    /// The rows, with the Reference FMU's names and value references.
    pub fn variables, value references in mod vr {
        TIME = 0 => independent_time();
        M = 1 => structural_parameter("m", 3, "Number of inputs");
        N = 2 => structural_parameter("n", 3, "Number of states");
        R = 3 => structural_parameter("r", 3, "Number of outputs");
        A = 4 => real_parameter("A", "1", 0.0, Tunable, "Matrix coefficient A (n x n)")
            .dimensions(&[Sized(N), Sized(N)]).start_elements(identity());
        B = 5 => real_parameter("B", "1", 0.0, Tunable, "Matrix coefficient B (n x m)")
            .dimensions(&[Sized(N), Sized(M)]).start_elements(identity());
        C = 6 => real_parameter("C", "1", 0.0, Tunable, "Matrix coefficient C (r x n)")
            .dimensions(&[Sized(R), Sized(N)]).start_elements(identity());
        D = 7 => real_parameter("D", "1", 0.0, Tunable, "Matrix coefficient D (r x m)")
            .dimensions(&[Sized(R), Sized(M)]).start_elements(identity());
        X0 = 8 => real_parameter("x0", "1", 0.0, Tunable, "Initial state vector")
            .dimensions(&[Sized(N)]);
        U = 9 => real_input("u", "1", 0.0, "Input vector")
            .dimensions(&[Sized(M)]).start_elements(Elements::Float64(vec![1.0, 2.0, 3.0]));
        Y = 10 => real_output("y", "1", "Output vector y = C x + D u")
            .dimensions(&[Sized(R)])
            .depends_on(&[U, X])
            .initial_depends_on(&[C, D, X0, U]);
        X = 11 => continuous_state("x", "1", "State vector")
            .dimensions(&[Sized(N)])
            .initial_depends_on(&[X0]);
        DER_X = 12 => state_derivative("der(x)", "1/s", X, "Derivative of the state vector A x + B u")
            .dimensions(&[Sized(N)])
            .depends_on(&[X, U])
            .initial_depends_on(&[A, B, X0, U]);
    }
}

/// `out` = `a` `x` + `b` `u`, with `a` of `x.len()` columns and `b` of
/// `u.len()` columns, both row-major with `out.len()` rows.
fn affine(a: &[f64], x: &[f64], b: &[f64], u: &[f64], out: &mut [f64]) {
    let row = |m: &[f64], v: &[f64], i: usize| -> f64 {
        m[i * v.len()..(i + 1) * v.len()]
            .iter()
            .zip(v)
            .map(|(mij, vj)| mij * vj)
            .sum()
    };
    for (i, o) in out.iter_mut().enumerate() {
        *o = row(a, x, i) + row(b, u, i);
    }
}

#[derive(Default)]
pub struct StateSpace;

impl Equations for StateSpace {
    fn description() -> ModelDescription {
        ModelDescription {
            model_name: "StateSpace".into(),
            model_identifier: "StateSpace".into(),
            description: "This model implements a linear time-invariant (LTI) system".into(),
            units: vec![units::ONE, units::SECOND, PER_SECOND],
            variables: variables(),
            default_experiment: DefaultExperiment {
                start_time_s: 0.0,
                stop_time_s: 10.0,
                step_size_s: 0.1,
            },
            capabilities: fmu_export::ode_capabilities(),
            ..Default::default()
        }
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        x: &mut [f64],
        _ctx: &mut Context,
    ) -> Result<(), ModelError> {
        x.copy_from_slice(v.slice::<f64>(vr::X0));
        Ok(())
    }

    fn derivatives(
        &self,
        v: &Values,
        x: &[f64],
        _t: f64,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let (a, b, u) = (v.slice(vr::A), v.slice(vr::B), v.slice(vr::U));
        affine(a, x, b, u, dx);
        Ok(())
    }

    fn outputs(
        &mut self,
        v: &mut Values,
        x: &[f64],
        _t: f64,
        _ctx: &mut Context,
    ) -> Result<(), ModelError> {
        let mut y = vec![0.0; v.element_count(vr::Y)];
        affine(v.slice(vr::C), x, v.slice(vr::D), v.slice(vr::U), &mut y);
        v.set(vr::typed::Y, y);
        Ok(())
    }
}

fmu_export::export_fmu!(fmu_export::Ode<StateSpace>);

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_export::{Model, Ode};

    #[test]
    fn the_table_is_valid() {
        assert_eq!(fmu_export::check_equations::<StateSpace>(), Ok(()));
    }

    #[test]
    fn affine_multiplies_row_major_matrices() {
        // [1 2; 3 4] [1; -1] + [5; 6] [2] = [-1 + 10; -1 + 12]
        let mut out = [0.0; 2];
        affine(
            &[1.0, 2.0, 3.0, 4.0],
            &[1.0, -1.0],
            &[5.0, 6.0],
            &[2.0],
            &mut out,
        );
        assert_eq!(out, [9.0, 11.0]);
    }

    #[test]
    fn a_co_simulation_step_follows_the_exponential() {
        // A = I, B = I, x0 = 0, u = (1, 2, 3): x_i(t) = u_i (e^t - 1), y = x + u.
        let mut values = Values::from_description(&StateSpace::description());
        let mut fmu = Ode::<StateSpace>::new(&values);
        fmu.initialize(&mut values, 0.0, false).unwrap();
        fmu.do_step(&mut values, 0.0, 1.0).unwrap();
        let grown = 1f64.exp() - 1.0;
        for (i, (x, y)) in values
            .slice::<f64>(vr::X)
            .iter()
            .zip(values.slice::<f64>(vr::Y))
            .enumerate()
        {
            let u = (i + 1) as f64;
            assert!((x - u * grown).abs() < 1e-10, "x[{i}] = {x}");
            assert!((y - u * (grown + 1.0)).abs() < 1e-10, "y[{i}] = {y}");
        }
    }

    #[test]
    fn the_fmi3_xml_declares_the_arrays_by_their_structural_parameters() {
        let xml = StateSpace::description().to_xml_fmi3().unwrap();
        for expected in [
            r#"<ContinuousStateDerivative valueReference="12" dependencies="9 11"/>"#,
            r#"<Dimension valueReference="2"/>"#,
            r#"start="1 0 0 0 1 0 0 0 1""#,
            r#"derivative="11""#,
        ] {
            assert!(xml.contains(expected), "{expected} missing:\n{xml}");
        }
    }
}
