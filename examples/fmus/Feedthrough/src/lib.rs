//! Feedthrough: every input is passed to the output of its type, and the
//! parameters are readable (the Reference FMUs' Feedthrough, written on
//! fmu-export): Float32 and Float64 (fixed and tunable parameters,
//! continuous and discrete inputs and outputs), Int8 to UInt64, Boolean,
//! String, Binary and Enumeration, with the Reference FMU's names and value
//! references. The FMI 2.0 description keeps the types FMI 2.0 has (Real,
//! Integer, Boolean, String, Enumeration); the layer leaves the others out.

use fmu_export::model_description::{
    units, DefaultExperiment, EnumItem, Kind, ModelDescription, Variability, Variable,
};
use fmu_export::{Context, Equations, ModelError, Values};
use Variability::{Discrete, Fixed, Tunable};

fmu_export::variables! {
    /// The rows in the order of the value references (the Reference FMU's),
    /// the enumeration pair spliced in at the end.
    pub fn variables, value references in mod vr {
        TIME = 0 => independent_time();
        FLOAT32_CONTINUOUS_INPUT = 1 => float32_input("Float32_continuous_input", "1", 0.0, "Float32 continuous input");
        FLOAT32_CONTINUOUS_OUTPUT = 2 => float32_output("Float32_continuous_output", "1", "Float32 continuous output: the input")
            .depends_on(&[FLOAT32_CONTINUOUS_INPUT]).initial_depends_on(&[FLOAT32_CONTINUOUS_INPUT]);
        FLOAT32_DISCRETE_INPUT = 3 => float32_input("Float32_discrete_input", "1", 0.0, "Float32 discrete input")
            .with_variability(Discrete);
        FLOAT32_DISCRETE_OUTPUT = 4 => float32_output("Float32_discrete_output", "1", "Float32 discrete output: the input")
            .with_variability(Discrete)
            .depends_on(&[FLOAT32_DISCRETE_INPUT]).initial_depends_on(&[FLOAT32_DISCRETE_INPUT]);
        FLOAT64_FIXED_PARAMETER = 5 => real_parameter("Float64_fixed_parameter", "1", 0.0, Fixed, "Float64 fixed parameter");
        FLOAT64_TUNABLE_PARAMETER = 6 => real_parameter("Float64_tunable_parameter", "1", 0.0, Tunable, "Float64 tunable parameter");
        FLOAT64_CONTINUOUS_INPUT = 7 => real_input("Float64_continuous_input", "1", 0.0, "Float64 continuous input");
        FLOAT64_CONTINUOUS_OUTPUT = 8 => real_output("Float64_continuous_output", "1", "Float64 continuous output: the input")
            .depends_on(&[FLOAT64_CONTINUOUS_INPUT]).initial_depends_on(&[FLOAT64_CONTINUOUS_INPUT]);
        FLOAT64_DISCRETE_INPUT = 9 => real_input("Float64_discrete_input", "1", 0.0, "Float64 discrete input")
            .with_variability(Discrete);
        FLOAT64_DISCRETE_OUTPUT = 10 => real_output("Float64_discrete_output", "1", "Float64 discrete output: the input")
            .with_variability(Discrete)
            .depends_on(&[FLOAT64_DISCRETE_INPUT]).initial_depends_on(&[FLOAT64_DISCRETE_INPUT]);
        INT8_INPUT = 11 => int8_input("Int8_input", 0, "Int8 input");
        INT8_OUTPUT = 12 => int8_output("Int8_output", "Int8 output: the input")
            .depends_on(&[INT8_INPUT]).initial_depends_on(&[INT8_INPUT]);
        UINT8_INPUT = 13 => uint8_input("UInt8_input", 0, "UInt8 input");
        UINT8_OUTPUT = 14 => uint8_output("UInt8_output", "UInt8 output: the input")
            .depends_on(&[UINT8_INPUT]).initial_depends_on(&[UINT8_INPUT]);
        INT16_INPUT = 15 => int16_input("Int16_input", 0, "Int16 input");
        INT16_OUTPUT = 16 => int16_output("Int16_output", "Int16 output: the input")
            .depends_on(&[INT16_INPUT]).initial_depends_on(&[INT16_INPUT]);
        UINT16_INPUT = 17 => uint16_input("UInt16_input", 0, "UInt16 input");
        UINT16_OUTPUT = 18 => uint16_output("UInt16_output", "UInt16 output: the input")
            .depends_on(&[UINT16_INPUT]).initial_depends_on(&[UINT16_INPUT]);
        INT32_INPUT = 19 => integer_input("Int32_input", 0, "Int32 input");
        INT32_OUTPUT = 20 => integer_output("Int32_output", "Int32 output: the input")
            .depends_on(&[INT32_INPUT]).initial_depends_on(&[INT32_INPUT]);
        UINT32_INPUT = 21 => uint32_input("UInt32_input", 0, "UInt32 input");
        UINT32_OUTPUT = 22 => uint32_output("UInt32_output", "UInt32 output: the input")
            .depends_on(&[UINT32_INPUT]).initial_depends_on(&[UINT32_INPUT]);
        INT64_INPUT = 23 => int64_input("Int64_input", 0, "Int64 input");
        INT64_OUTPUT = 24 => int64_output("Int64_output", "Int64 output: the input")
            .depends_on(&[INT64_INPUT]).initial_depends_on(&[INT64_INPUT]);
        UINT64_INPUT = 25 => uint64_input("UInt64_input", 0, "UInt64 input");
        UINT64_OUTPUT = 26 => uint64_output("UInt64_output", "UInt64 output: the input")
            .depends_on(&[UINT64_INPUT]).initial_depends_on(&[UINT64_INPUT]);
        BOOLEAN_INPUT = 27 => boolean_input("Boolean_input", false, "Boolean input");
        BOOLEAN_OUTPUT = 28 => boolean_output("Boolean_output", "Boolean output: the input")
            .depends_on(&[BOOLEAN_INPUT]).initial_depends_on(&[BOOLEAN_INPUT]);
        STRING_INPUT = 29 => string_input("String_input", "Set me!", "String input");
        STRING_OUTPUT = 30 => string_output("String_output", "String output: the input")
            .depends_on(&[STRING_INPUT]).initial_depends_on(&[STRING_INPUT]);
        BINARY_INPUT = 31 => binary_input("Binary_input", b"foo", "Binary input");
        BINARY_OUTPUT = 32 => binary_output("Binary_output", "Binary output: the input")
            .depends_on(&[BINARY_INPUT]).initial_depends_on(&[BINARY_INPUT]);
        .. enumeration_variables();
    }
}

/// The enumeration pair (no typed constructor: an enumeration is read as
/// its Int32 item value).
pub mod enumeration_vr {
    pub const ENUMERATION_INPUT: u32 = 33;
    pub const ENUMERATION_OUTPUT: u32 = 34;
}

/// The items of the enumeration type `Option`.
pub const OPTION: [EnumItem; 2] = [
    EnumItem {
        name: "Option 1",
        value: 1,
        description: "First option",
    },
    EnumItem {
        name: "Option 2",
        value: 2,
        description: "Second option",
    },
];

fn enumeration_variables() -> [Variable; 2] {
    use enumeration_vr::*;
    let option = |start| Kind::Enumeration {
        type_name: "Option",
        items: &OPTION,
        start,
    };
    [
        Variable::input(
            ENUMERATION_INPUT,
            "Enumeration_input",
            option(Some(1)),
            "Enumeration input",
        )
        .with_variability(Discrete),
        Variable::output(
            ENUMERATION_OUTPUT,
            "Enumeration_output",
            option(None),
            "Enumeration output: the input",
        )
        .with_variability(Discrete)
        .depends_on(&[ENUMERATION_INPUT])
        .initial_depends_on(&[ENUMERATION_INPUT]),
    ]
}

#[derive(Default)]
pub struct Feedthrough;

/// Copies every input to its output, typed: the value type comes from the
/// declaration, so a pair of different types does not compile.
fn pass_through(v: &mut Values) {
    use vr::typed::*;
    macro_rules! pass {
        ($($input:ident => $output:ident),* $(,)?) => {
            $(let value = v.get($input); v.set($output, value);)*
        };
    }
    pass!(
        FLOAT32_CONTINUOUS_INPUT => FLOAT32_CONTINUOUS_OUTPUT,
        FLOAT32_DISCRETE_INPUT => FLOAT32_DISCRETE_OUTPUT,
        FLOAT64_CONTINUOUS_INPUT => FLOAT64_CONTINUOUS_OUTPUT,
        FLOAT64_DISCRETE_INPUT => FLOAT64_DISCRETE_OUTPUT,
        INT8_INPUT => INT8_OUTPUT,
        UINT8_INPUT => UINT8_OUTPUT,
        INT16_INPUT => INT16_OUTPUT,
        UINT16_INPUT => UINT16_OUTPUT,
        INT32_INPUT => INT32_OUTPUT,
        UINT32_INPUT => UINT32_OUTPUT,
        INT64_INPUT => INT64_OUTPUT,
        UINT64_INPUT => UINT64_OUTPUT,
        BOOLEAN_INPUT => BOOLEAN_OUTPUT,
        STRING_INPUT => STRING_OUTPUT,
        BINARY_INPUT => BINARY_OUTPUT,
    );
    use enumeration_vr::*;
    v.set_integer(ENUMERATION_OUTPUT, v.integer(ENUMERATION_INPUT));
}

impl Equations for Feedthrough {
    fn description() -> ModelDescription {
        ModelDescription {
            model_name: "Feedthrough".into(),
            model_identifier: "Feedthrough".into(),
            description: "A model to test different variable types, causalities, and variabilities"
                .into(),
            units: vec![units::ONE, units::SECOND],
            variables: variables(),
            default_experiment: DefaultExperiment {
                start_time_s: 0.0,
                stop_time_s: 2.0,
                step_size_s: 1e-2,
            },
            capabilities: fmu_export::ode_capabilities(),
            ..Default::default()
        }
    }

    fn outputs(
        &mut self,
        v: &mut Values,
        _x: &[f64],
        _t: f64,
        _ctx: &mut Context,
    ) -> Result<(), ModelError> {
        pass_through(v);
        Ok(())
    }
}

fmu_export::export_fmu!(fmu_export::Ode<Feedthrough>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_valid_for_both_standards() {
        assert_eq!(fmu_export::check_equations::<Feedthrough>(), Ok(()));
    }

    #[test]
    fn every_output_is_its_input() {
        use vr::typed::*;
        let mut v = Values::from_description(&Feedthrough::description());
        v.set(FLOAT32_CONTINUOUS_INPUT, -1.5);
        v.set(FLOAT64_DISCRETE_INPUT, 2.25);
        v.set(INT8_INPUT, i8::MIN);
        v.set(UINT16_INPUT, u16::MAX);
        v.set(UINT64_INPUT, u64::MAX);
        v.set(BOOLEAN_INPUT, true);
        v.set(STRING_INPUT, "passed".to_owned());
        v.set(BINARY_INPUT, vec![0, 255]);
        v.set_integer(enumeration_vr::ENUMERATION_INPUT, 2);
        pass_through(&mut v);
        assert_eq!(v.get(FLOAT32_CONTINUOUS_OUTPUT), -1.5);
        assert_eq!(v.get(FLOAT64_DISCRETE_OUTPUT), 2.25);
        assert_eq!(v.get(INT8_OUTPUT), i8::MIN);
        assert_eq!(v.get(UINT16_OUTPUT), u16::MAX);
        assert_eq!(v.get(UINT64_OUTPUT), u64::MAX);
        assert!(v.get(BOOLEAN_OUTPUT));
        assert_eq!(v.get(STRING_OUTPUT), "passed");
        assert_eq!(v.get(BINARY_OUTPUT), [0, 255]);
        assert_eq!(v.integer(enumeration_vr::ENUMERATION_OUTPUT), 2);
        // The Binary input's start value is the Reference FMU's "foo".
        let fresh = Values::from_description(&Feedthrough::description());
        assert_eq!(fresh.get(BINARY_INPUT), b"foo");
    }

    #[test]
    fn fmi2_keeps_the_fmi2_types_and_fmi3_has_all() {
        let d = Feedthrough::description();
        let xml2 = d.to_xml();
        let xml3 = d.to_xml_fmi3().unwrap();
        for v in &d.variables {
            let quoted = format!("name=\"{}\"", v.name);
            assert!(xml3.contains(&quoted), "{} missing in FMI 3.0", v.name);
            assert_eq!(
                xml2.contains(&quoted),
                v.fmi2_type().is_some(),
                "{} in FMI 2.0",
                v.name
            );
        }
        for fmi2 in ["String_input", "Int32_output", "Enumeration_input"] {
            assert!(xml2.contains(&format!("name=\"{fmi2}\"")), "{fmi2}");
        }
    }
}
