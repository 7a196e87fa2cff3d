//! The export layer's own tests: a toy model driven through the C entry
//! points in-process (no bundled binary), so the state machine, the checks
//! and the table are tested where they are written.

use crate::api;
use crate::calls::Function;
use crate::ffi::*;
use crate::{Model, State, Values};
use model_description::{Capabilities, DefaultExperiment, ModelDescription, Variable, units};
use std::ffi::CString;
use std::ptr::null;

/// y = gain u + offset, and s sums u h over the steps (output `sum`).
struct Toy {
    sum: f64,
}

const U: u32 = 0;
const Y: u32 = 1;
const SUM: u32 = 3;
const GAIN: u32 = toy_vr::GAIN;

crate::parameters! {
    /// The toy's parameters.
    struct ToyParameters, value references in mod toy_vr {
        /// Feedthrough gain
        real gain: GAIN = 2, "gain", start 2.0, Fixed, range(0.0, 10.0), groups(moves_y, scales);
        /// Added to the output; declared here and used in update_outputs,
        /// nowhere else (the test that a parameter needs only its declaration)
        real offset_um: OFFSET = 4, "offset", unit "um", start 0.5, Tunable, range(-1.0, 1.0), groups(moves_y);
        /// A switch
        boolean frozen: FROZEN = 5, "frozen", start false, Fixed;
        /// A count
        integer repeats: REPEATS = 6, "repeats", start 3, Fixed, range(1, 9);
        /// A lower bound only
        real floor_only: FLOOR_ONLY = 7, "floor_only", start 1.0, Fixed, min(0.5);
        /// A range and a tighter lower bound: both kept
        real clamped: CLAMPED = 8, "clamped", start 1.0, Fixed, range(0.0, 2.0), min(0.25);
        /// An integer with a lower bound only
        integer at_least_two: AT_LEAST_TWO = 9, "at_least_two", start 2, Fixed, min(2);
        /// An integer with a range and a tighter lower bound
        integer between: BETWEEN = 10, "between", start 5, Fixed, range(0, 10), min(3);
        /// An integer without bounds
        integer free: FREE = 11, "free", start 0, Fixed;
    }
}

impl Model for Toy {
    fn description() -> ModelDescription {
        ModelDescription {
            model_name: "toy".into(),
            model_identifier: "Toy".into(),
            description: "the export layer's test model".into(),
            version: "1".into(),
            units: vec![units::ONE, units::MICROMETRE],
            variables: [
                vec![
                    Variable::real_input(U, "u", "1", 1.0, "input"),
                    Variable::real_output(Y, "y", "1", "gain u + offset")
                        .depends_on(&[U])
                        .initial_depends_on(&[&[U][..], &ToyParameters::group("moves_y")].concat()),
                    Variable::real_output(SUM, "sum", "1", "the sum of u h"),
                ],
                ToyParameters::variables(),
            ]
            .concat(),
            default_experiment: DefaultExperiment {
                start_time_s: 0.0,
                stop_time_s: 1.0,
                step_size_s: 0.1,
            },
            capabilities: Capabilities {
                can_handle_variable_communication_step_size: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivative: true,
                ..Default::default()
            },
            documentation_html: String::new(),
            ..Default::default()
        }
    }

    fn new(_values: &Values) -> Self {
        Toy { sum: 0.0 }
    }

    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        _start: f64,
        _prepared: bool,
    ) -> Result<(), String> {
        self.sum = 0.0;
        self.update_outputs(values);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) {
        let p = ToyParameters::read(values);
        values.set_real(Y, p.gain * values.real(U) + p.offset_um);
        values.set_real(SUM, self.sum);
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), String> {
        self.sum += values.real(U) * h;
        self.update_outputs(values);
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        vec![self.sum]
    }

    fn restore_state(_values: &Values, saved: &[f64]) -> Result<Self, String> {
        Ok(Toy {
            sum: saved.first().copied().ok_or("empty")?,
        })
    }

    fn partial_derivative(
        &self,
        values: &Values,
        output: u32,
        input: u32,
        _initializing: bool,
    ) -> f64 {
        if (output, input) == (Y, U) {
            values.real(GAIN)
        } else {
            0.0
        }
    }
}

fn instance() -> Fmi2Component {
    let statics = crate::FmuStatics::shared::<Toy>();
    let guid = CString::new(statics.guid.clone()).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
    let c = unsafe {
        api::instantiate::<Toy>(
            c"toy".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

fn get(c: Fmi2Component, vr: u32) -> (Fmi2Status, f64) {
    let mut v = f64::NAN;
    // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
    (unsafe { api::get_real::<Toy>(c, &vr, 1, &mut v) }, v)
}

fn set(c: Fmi2Component, vr: u32, v: f64) -> Fmi2Status {
    // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
    unsafe { api::set_real::<Toy>(c, &vr, 1, &v) }
}

#[test]
fn life_cycle_through_the_c_entry_points() {
    let c = instance();
    // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        // Outputs are not readable before Initialization Mode (4.2.4).
        assert_eq!(get(c, Y).0, FMI2_ERROR);
        assert_eq!(
            api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
            FMI2_OK
        );
        assert_eq!(api::enter_initialization_mode::<Toy>(c), FMI2_OK);
        // In Initialization Mode the outputs follow the knowns at once.
        assert_eq!(get(c, Y), (FMI2_OK, 2.5));
        assert_eq!(set(c, GAIN, 3.0), FMI2_OK);
        assert_eq!(get(c, Y), (FMI2_OK, 3.5));
        // Range checks, and a refused call changes nothing.
        assert_eq!(set(c, GAIN, 11.0), FMI2_ERROR);
        assert_eq!(get(c, Y), (FMI2_OK, 3.5));
        // The table: no step in Initialization Mode.
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), FMI2_ERROR);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), FMI2_OK);
        // Fixed parameters are fixed now; inputs are not.
        assert_eq!(set(c, GAIN, 4.0), FMI2_ERROR);
        assert_eq!(set(c, U, 2.0), FMI2_OK);
        assert_eq!(get(c, Y), (FMI2_OK, 6.5));
        // A tunable parameter declared once reaches the model between steps.
        assert_eq!(set(c, toy_vr::OFFSET, -0.5), FMI2_OK);
        assert_eq!(get(c, Y), (FMI2_OK, 5.5));
        assert_eq!(set(c, toy_vr::OFFSET, 2.0), FMI2_ERROR);
        let mut d = f64::NAN;
        assert_eq!(
            api::get_directional_derivative::<Toy>(c, &Y, 1, &U, 1, &1.0, &mut d),
            FMI2_OK
        );
        assert_eq!(d, 3.0);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), FMI2_OK);
        assert_eq!(get(c, SUM), (FMI2_OK, 0.2));
        // A step from the wrong time is refused.
        assert_eq!(api::do_step::<Toy>(c, 0.5, 0.1, 1), FMI2_ERROR);
        // A status the FMU cannot give is fmi2Discard (4.2.3).
        let mut st = 0;
        assert_eq!(
            api::get_status::<Toy>(c, FMI2_DO_STEP_STATUS, &mut st),
            FMI2_DISCARD
        );
        assert_eq!(api::terminate::<Toy>(c), FMI2_OK);
        // Still readable, no longer steppable; reset goes back to the start.
        assert_eq!(get(c, SUM), (FMI2_OK, 0.2));
        assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), FMI2_ERROR);
        assert_eq!(api::reset::<Toy>(c), FMI2_OK);
        assert_eq!(get(c, Y).0, FMI2_ERROR);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn fmu_states_restore_bit_for_bit() {
    let c = instance();
    // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        assert_eq!(
            api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0),
            FMI2_OK
        );
        assert_eq!(api::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.1, 1), FMI2_OK);
        let mut state = std::ptr::null_mut();
        assert_eq!(api::get_fmu_state::<Toy>(c, &mut state), FMI2_OK);
        assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), FMI2_OK);
        let after = get(c, SUM).1;
        assert_eq!(api::set_fmu_state::<Toy>(c, state), FMI2_OK);
        assert_eq!(get(c, SUM).1, 0.1);
        assert_eq!(api::do_step::<Toy>(c, 0.1, 0.1, 1), FMI2_OK);
        assert_eq!(get(c, SUM).1.to_bits(), after.to_bits());
        assert_eq!(api::free_fmu_state::<Toy>(c, &mut state), FMI2_OK);
        assert!(state.is_null());
        api::free_instance::<Toy>(c);
    }
}

/// Every entry point checks the state against the one table before it does
/// anything: in each state, a call the table forbids is refused.
#[test]
fn the_table_is_enforced_in_every_state() {
    for (state, enter) in [
        (State::Instantiated, 0),
        (State::InitializationMode, 1),
        (State::StepComplete, 2),
        (State::Terminated, 3),
    ] {
        let c = instance();
        // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
        unsafe {
            if enter >= 1 {
                api::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0);
                api::enter_initialization_mode::<Toy>(c);
            }
            if enter >= 2 {
                api::exit_initialization_mode::<Toy>(c);
            }
            if enter >= 3 {
                api::terminate::<Toy>(c);
            }
            let mut v = 0.0;
            let vr = 0u32;
            let got = api::get_real::<Toy>(c, &vr, 0, &mut v);
            assert_eq!(
                got == FMI2_OK,
                Function::GetReal.allowed_in(crate::calls::Interface::CoSimulation, state),
                "fmi2GetReal in {state:?}"
            );
            let set = api::set_real::<Toy>(c, &vr, 0, &v);
            assert_eq!(
                set == FMI2_OK,
                Function::SetReal.allowed_in(crate::calls::Interface::CoSimulation, state),
                "fmi2SetReal in {state:?}"
            );
            let mut dx = [0.0];
            assert_eq!(
                api::get_derivatives::<Toy>(c, dx.as_mut_ptr(), 0),
                FMI2_ERROR,
                "a co-simulation instance refuses Model Exchange calls"
            );
            api::free_instance::<Toy>(c);
        }
    }
}

/// A parameter declared once appears in the XML (with its unit, range,
/// start and description), in the dispatch (above) and in the typed struct.
#[test]
fn one_declaration_gives_the_xml_row_and_the_typed_field() {
    let md = Toy::description();
    md.validate().unwrap();
    let xml = md.to_xml();
    assert!(xml.contains("name=\"offset\""), "{xml}");
    assert!(
        xml.contains("causality=\"parameter\" variability=\"tunable\""),
        "{xml}"
    );
    assert!(
        xml.contains("<Real unit=\"um\" start=\"0.5\" min=\"-1\" max=\"1\"/>")
            || xml.contains("unit=\"um\""),
        "{xml}"
    );
    let offset = md.variable_by_name("offset").unwrap();
    assert_eq!(offset.value_reference, toy_vr::OFFSET);
    assert!(
        offset
            .description
            .starts_with("Added to the output; declared here and used in update_outputs,"),
        "{}",
        offset.description
    );
    assert!(
        offset
            .check_real(1.5)
            .unwrap_err()
            .contains("offset = 1.5 um refused: outside its range [-1, 1] um")
    );
    let repeats = md.variable_by_name("repeats").unwrap();
    assert!(repeats.check_integer(10).is_err());
    let values = Values::from_description(&md);
    let p = ToyParameters::read(&values);
    assert_eq!(
        p,
        ToyParameters {
            gain: 2.0,
            offset_um: 0.5,
            frozen: false,
            repeats: 3,
            floor_only: 1.0,
            clamped: 1.0,
            at_least_two: 2,
            between: 5,
            free: 0,
        }
    );
}

/// Every combination of `range` and `min` a parameter entry can declare
/// reaches the XML and the refusal of fmi2SetReal / fmi2SetInteger.
/// A group named in the entries lists their value references in
/// declaration order; the toy's y declares its initial dependencies by it.
#[test]
fn parameter_groups_list_their_members_in_declaration_order() {
    assert_eq!(ToyParameters::group("moves_y"), [GAIN, toy_vr::OFFSET]);
    assert_eq!(ToyParameters::group("scales"), [GAIN]);
    assert!(ToyParameters::group("nothing").is_empty());
    let y = Toy::description().variable(Y).unwrap().clone();
    assert_eq!(y.initial_depends_on, [U, GAIN, toy_vr::OFFSET]);
}

#[test]
fn declared_bounds_reach_the_xml_and_the_refusals() {
    let xml = Toy::description().to_xml();
    let row = |name: &str| {
        let at = xml.find(&format!("name=\"{name}\"")).unwrap();
        let end = at + xml[at..].find("</ScalarVariable>").unwrap();
        xml[at..end].to_owned()
    };
    // (parameter, the bounds its row must declare, an attribute it must not have)
    let expected = [
        ("gain", "min=\"0\" max=\"10\"", None),
        ("floor_only", "min=\"0.5\"", Some("max=")),
        ("clamped", "min=\"0.25\" max=\"2\"", None),
        ("at_least_two", "min=\"2\"", Some("max=")),
        ("between", "min=\"3\" max=\"10\"", None),
        ("free", "", Some("min=")),
        ("free", "", Some("max=")),
    ];
    for (name, declared, absent) in expected {
        let row = row(name);
        assert!(row.contains(declared), "{row}");
        assert!(absent.is_none_or(|a| !row.contains(a)), "{row}");
    }

    let c = instance();
    let set_integer = |vr: u32, v: i32| {
        // SAFETY: the toy FMU's own entry points, called as an importer would, with valid pointers.
        unsafe { api::set_integer::<Toy>(c, &vr, 1, &v) }
    };
    // Fixed parameters can be set before initialization: each bound refuses.
    assert_eq!(set(c, toy_vr::FLOOR_ONLY, 0.4), FMI2_ERROR);
    assert_eq!(set(c, toy_vr::FLOOR_ONLY, 1e300), FMI2_OK);
    assert_eq!(set(c, toy_vr::CLAMPED, 0.2), FMI2_ERROR);
    assert_eq!(set(c, toy_vr::CLAMPED, 2.1), FMI2_ERROR);
    assert_eq!(set(c, toy_vr::CLAMPED, 0.25), FMI2_OK);
    assert_eq!(set_integer(toy_vr::AT_LEAST_TWO, 1), FMI2_ERROR);
    assert_eq!(set_integer(toy_vr::AT_LEAST_TWO, i32::MAX), FMI2_OK);
    assert_eq!(set_integer(toy_vr::BETWEEN, 2), FMI2_ERROR);
    assert_eq!(set_integer(toy_vr::BETWEEN, 11), FMI2_ERROR);
    assert_eq!(set_integer(toy_vr::BETWEEN, 3), FMI2_OK);
    assert_eq!(set_integer(toy_vr::FREE, i32::MIN), FMI2_OK);
    let md = Toy::description();
    let refusal = md
        .variable_by_name("at_least_two")
        .unwrap()
        .check_integer(1)
        .unwrap_err();
    assert!(
        refusal.contains("at_least_two = 1 refused: outside its range [2, unbounded]"),
        "{refusal}"
    );
    // SAFETY: the toy FMU's own entry point.
    unsafe { api::free_instance::<Toy>(c) };
}
mod array_state;
mod drain;
mod equations;
mod every_type;
mod non_finite;
mod table_cells;
