//! An FMI 3.0 array as a continuous state (StateSpace's x): its elements
//! count as states of their own, after the scalar state before it, through
//! the C entry points of Model Exchange and in a Co-Simulation step.

use crate::api;
use crate::ffi::*;
use crate::{Equations, Model, ModelError, Ode, Values};
use model_description::{Dimension, Elements, ModelDescription, Variability, units};
use std::ffi::CString;
use std::ptr::null;

crate::variables! {
    /// A scalar state s and a state vector v of two elements: der(s) = 1,
    /// der(v) = -rate v.
    fn decay_variables, value references in mod dv {
        TIME = 0 => independent_time();
        S = 1 => continuous_state("s", "1", "a scalar state");
        DER_S = 2 => state_derivative("der(s)", "1", S, "one");
        V = 3 => continuous_state("v", "1", "a state vector")
            .dimensions(&[Dimension::Fixed(2)]);
        DER_V = 4 => state_derivative("der(v)", "1", V, "-rate v")
            .dimensions(&[Dimension::Fixed(2)])
            .depends_on(&[V]);
        RATE = 5 => real_parameter("rate", "1", 0.5, Variability::Fixed, "the decay rate");
        V0 = 6 => real_parameter("v0", "1", 0.0, Variability::Fixed, "v at the start")
            .dimensions(&[Dimension::Fixed(2)])
            .start_elements(Elements::Float64(vec![1.0, -2.0]));
    }
}

#[derive(Default)]
struct Decay;

impl Equations for Decay {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "Decay".into(),
            units: vec![units::ONE, units::SECOND],
            variables: decay_variables(),
            capabilities: crate::ode_capabilities(),
            ..Default::default()
        }
    }
    fn initialize(
        &mut self,
        v: &mut Values,
        x: &mut [f64],
        _: &mut crate::Context,
    ) -> Result<(), ModelError> {
        x[1..].copy_from_slice(v.slice::<f64>(dv::V0));
        Ok(())
    }
    fn derivatives(&self, v: &Values, x: &[f64], _: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = 1.0;
        let rate = v.real(dv::RATE);
        (1..3).for_each(|k| dx[k] = -rate * x[k]);
        Ok(())
    }
}

type M = Ode<Decay>;

#[test]
fn array_states_count_with_their_elements_under_model_exchange() {
    let token = CString::new(crate::FmuStatics::shared::<M>().guid.clone()).unwrap();
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let c = api::instantiate_model_exchange::<M>(
            c"decay".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            std::ptr::null_mut(),
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            api::enter_initialization_mode3::<M>(c, false, 0.0, 0.0, false, 0.0),
            FMI2_OK
        );
        assert_eq!(api::exit_initialization_mode::<M>(c), FMI2_OK);
        let mut n = 0;
        assert_eq!(
            api::get_number_of_continuous_states::<M>(c, &mut n),
            FMI2_OK
        );
        assert_eq!(n, 3);
        let mut x = [0.0; 3];
        assert_eq!(
            api::get_continuous_states::<M>(c, x.as_mut_ptr(), 3),
            FMI2_OK
        );
        assert_eq!(x, [0.0, 1.0, -2.0]);
        // Two states were a wrong count before array states.
        assert_eq!(
            api::get_continuous_states::<M>(c, x.as_mut_ptr(), 2),
            FMI2_ERROR
        );
        assert_eq!(api::enter_continuous_time_mode::<M>(c), FMI2_OK);
        let set = [0.5, 4.0, 6.0];
        assert_eq!(api::set_continuous_states::<M>(c, set.as_ptr(), 3), FMI2_OK);
        let mut dx = [0.0; 3];
        assert_eq!(api::get_derivatives::<M>(c, dx.as_mut_ptr(), 3), FMI2_OK);
        assert_eq!(dx, [1.0, -2.0, -3.0]);
        // The array's variables hold the elements the solver set.
        let (vrs, mut values) = ([dv::V, dv::DER_V, dv::S], [0.0; 5]);
        let status = api::get_float64::<M>(c, vrs.as_ptr(), 3, values.as_mut_ptr(), 5);
        assert_eq!(status, FMI2_OK);
        assert_eq!(values, [4.0, 6.0, -2.0, -3.0, 0.5]);
        api::free_instance::<M>(c);
    }
}

#[test]
fn a_co_simulation_step_integrates_every_element() {
    let mut values = Values::from_description(&Decay::description());
    let mut fmu = M::new(&values);
    fmu.initialize(&mut values, 0.0, false).unwrap();
    fmu.do_step(&mut values, 0.0, 2.0).unwrap();
    let decayed = (-0.5f64 * 2.0).exp();
    let v = values.slice::<f64>(dv::V);
    assert!(
        (v[0] - decayed).abs() < 1e-10 && (v[1] + 2.0 * decayed).abs() < 1e-10,
        "{v:?}"
    );
    assert!((values.real(dv::S) - 2.0).abs() < 1e-12);
}

#[test]
fn a_derivative_must_have_its_states_dimensions() {
    let mut d = Decay::description();
    let der_v = d
        .variables
        .iter_mut()
        .find(|v| v.value_reference == dv::DER_V);
    der_v.unwrap().dimensions = vec![Dimension::Fixed(3)];
    let error = d.validate().unwrap_err();
    assert!(
        error.contains("der(v) has dimensions [Fixed(3)], its state v [Fixed(2)]"),
        "{error}"
    );
    // Without arrays in FMI 2.0, its description has the scalar state only.
    let xml2 = Decay::description().to_xml();
    assert!(
        xml2.contains("<Derivatives>") && !xml2.contains("\"der(v)\""),
        "{xml2}"
    );
}
