//! One variable of every FMI 2.0 and FMI 3.0 type and arrays, driven
//! through the C entry points: round trips, refusals with their messages,
//! FMU states with strings and arrays, the XML.

use super::drain::{Log, last_message, record};
use crate::api;
use crate::ffi::*;
use crate::{Model, Values};
use model_description::{Capabilities, Dimension, Elements, ModelDescription, Variability, units};
use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};

crate::variables! {
    /// The rows of the model of every type.
    fn every_type_variables, value references in mod ev {
        TIME = 0 => independent_time();
        F64_IN = 1 => real_input("f64_in", "1", 1.5, "a Float64");
        F32_IN = 2 => float32_input("f32_in", "1", 0.25, "a Float32").range(Some(-1.0), Some(1.0));
        I8_IN = 3 => int8_input("i8_in", -8, "an Int8").int_range(Some(-100), Some(100));
        U8_IN = 4 => uint8_input("u8_in", 8, "a UInt8");
        I16_IN = 5 => int16_input("i16_in", -16, "an Int16");
        U16_IN = 6 => uint16_input("u16_in", 16, "a UInt16");
        I32_IN = 7 => integer_input("i32_in", -32, "an Int32");
        U32_IN = 8 => uint32_input("u32_in", 32, "a UInt32");
        I64_IN = 9 => int64_input("i64_in", -64, "an Int64");
        U64_IN = 10 => uint64_input("u64_in", 64, "a UInt64");
        BOOL_IN = 11 => boolean_input("bool_in", false, "a Boolean");
        NAME = 12 => string_parameter("name", "hello", Variability::Tunable, "a String");
        BYTES_IN = 13 => binary_input("bytes_in", &[1, 2], "a Binary").max_size(4);
        N = 14 => structural_parameter("n", 3, "the length of vector");
        VECTOR = 15 => real_parameter("vector", "1", 0.0, Variability::Tunable, "n numbers")
            .dimensions(&[Dimension::Parameter(N)])
            .start_elements(Elements::Float64(vec![1.0, 2.0, 3.0]));
        PAIR = 16 => int16_input("pair", 0, "two Int16").dimensions(&[Dimension::Fixed(2)]);
        WORDS = 17 => string_input("words", "-", "two Strings").dimensions(&[Dimension::Fixed(2)]);
        GREETING = 18 => string_output("greeting", "name and the words").depends_on(&[WORDS]);
        DOUBLE_F32 = 19 => float32_output("double_f32", "1", "2 f32_in").depends_on(&[F32_IN]);
        DOT = 20 => real_output("dot", "1", "vector times f64_in, summed").depends_on(&[F64_IN]);
        HALF_U64 = 21 => uint64_output("half_u64", "u64_in / 2").depends_on(&[U64_IN]);
        REVERSED = 22 => binary_output("reversed", "bytes_in reversed").depends_on(&[BYTES_IN]);
    }
}

/// Outputs from inputs of every type, read and written typed.
struct EveryType;

impl Model for EveryType {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "EveryType".into(),
            units: vec![units::SECOND, units::ONE],
            variables: every_type_variables(),
            capabilities: Capabilities {
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                ..Default::default()
            },
            ..Default::default()
        }
    }
    fn new(_values: &Values) -> Self {
        EveryType
    }
    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }
    fn initialize(&mut self, values: &mut Values, _: f64, _: bool) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }
    fn update_outputs(&mut self, values: &mut Values) {
        use ev::typed::*;
        let words: Vec<String> = values.get(WORDS);
        let greeting = format!("{} {}", values.get(NAME), words.join(" "));
        values.set(GREETING, greeting);
        values.set(DOUBLE_F32, 2.0 * values.get(F32_IN));
        let vector: Vec<f64> = values.get(VECTOR);
        values.set(DOT, vector.iter().sum::<f64>() * values.get(F64_IN));
        values.set(HALF_U64, values.get(U64_IN) / 2);
        let mut bytes = values.get(BYTES_IN);
        bytes.reverse();
        values.set(REVERSED, bytes);
    }
    fn do_step(&mut self, values: &mut Values, _: f64, _: f64) -> Result<(), String> {
        self.update_outputs(values);
        Ok(())
    }
    fn save_state(&self) -> Vec<f64> {
        Vec::new()
    }
    fn restore_state(_values: &Values, _saved: &[f64]) -> Result<Self, String> {
        Ok(EveryType)
    }
    fn partial_derivative(&self, _: &Values, _: u32, _: u32, _: bool) -> f64 {
        0.0
    }
}

type M = EveryType;

/// An FMI 3.0 Co-Simulation instance after initialization, logging into `log`.
fn instance3(log: &Log) -> Fmi2Component {
    let token = CString::new(crate::FmuStatics::shared::<M>().guid.clone()).unwrap();
    let env = log as *const Log as *mut c_void;
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let c = api::instantiate_co_simulation::<M>(
            c"every".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            false,
            false,
            null(),
            0,
            env,
            Some(record),
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            api::enter_initialization_mode3::<M>(c, false, 0.0, 0.0, false, 0.0),
            FMI2_OK
        );
        assert_eq!(api::exit_initialization_mode::<M>(c), FMI2_OK);
        c
    }
}

/// The last message logged, which must say `expected`.
fn refused(log: &Log, status: Fmi2Status, expected: &str) {
    assert_eq!(status, FMI2_ERROR, "not refused: {expected}");
    let (_, message) = last_message(log);
    assert!(
        message.contains(expected),
        "{message}\ndoes not say: {expected}"
    );
}

/// fmi3Get{T} and fmi3Set{T} of one numeric type.
macro_rules! round_trip {
    ($c:expr, $get:ident, $set:ident, $vr:expr, $values:expr) => {{
        let vrs = [$vr];
        let put = $values;
        let mut back = put;
        // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
        unsafe {
            assert_eq!(
                api::$set::<M>($c, vrs.as_ptr(), 1, put.as_ptr(), put.len()),
                FMI2_OK
            );
            assert_eq!(
                api::$get::<M>($c, vrs.as_ptr(), 1, back.as_mut_ptr(), back.len()),
                FMI2_OK
            );
        }
        assert_eq!(back, put, "{}", stringify!($get));
    }};
}

#[test]
fn every_numeric_type_and_array_round_trips_through_fmi3() {
    let log = Log::default();
    let c = instance3(&log);
    round_trip!(c, get_float64, set_float64, ev::F64_IN, [-2.5]);
    round_trip!(c, get_float32, set_float32, ev::F32_IN, [0.75f32]);
    round_trip!(c, get_int8, set_int8, ev::I8_IN, [-100i8]);
    round_trip!(c, get_uint8, set_uint8, ev::U8_IN, [u8::MAX]);
    round_trip!(c, get_int16, set_int16, ev::I16_IN, [i16::MIN]);
    round_trip!(c, get_uint16, set_uint16, ev::U16_IN, [u16::MAX]);
    round_trip!(c, get_int32, set_int32, ev::I32_IN, [i32::MIN]);
    round_trip!(c, get_uint32, set_uint32, ev::U32_IN, [u32::MAX]);
    round_trip!(c, get_int64, set_int64, ev::I64_IN, [i64::MIN]);
    round_trip!(c, get_uint64, set_uint64, ev::U64_IN, [u64::MAX]);
    round_trip!(c, get_boolean3, set_boolean3, ev::BOOL_IN, [true]);
    // Arrays: nValues counts every element (FMI 3.0 2.2.6.2).
    round_trip!(c, get_float64, set_float64, ev::VECTOR, [0.5, -1.0, 4.0]);
    round_trip!(c, get_int16, set_int16, ev::PAIR, [7i16, -7]);
    // A scalar and an array in one call, in the order of the value references.
    let (vrs, mut out) = ([ev::DOT, ev::VECTOR, ev::F64_IN], [0.0; 5]);
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    let status = unsafe { api::get_float64::<M>(c, vrs.as_ptr(), 3, out.as_mut_ptr(), 5) };
    assert_eq!(status, FMI2_OK);
    // dot = (0.5 - 1 + 4) * -2.5
    assert_eq!(out, [-8.75, 0.5, -1.0, 4.0, -2.5]);
    let (vr, mut half) = ([ev::HALF_U64], [0u64]);
    // SAFETY: as above.
    unsafe { api::get_uint64::<M>(c, vr.as_ptr(), 1, half.as_mut_ptr(), 1) };
    assert_eq!(half, [u64::MAX / 2]);
    // SAFETY: the FMU's own entry point.
    unsafe { api::free_instance::<M>(c) };
}

/// fmi3GetString of `vrs`, copied out of the FMU's buffers.
fn strings(c: Fmi2Component, vrs: &[u32], n_values: usize) -> (Fmi2Status, Vec<String>) {
    let mut out = vec![null::<c_char>(); n_values];
    // SAFETY: the FMU's own entry point; the pointers are read before the next call.
    unsafe {
        let status = api::get_string3::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n_values);
        let text = out
            .iter()
            .filter(|p| !p.is_null())
            .map(|&p| CStr::from_ptr(p).to_string_lossy().into_owned())
            .collect();
        (status, text)
    }
}

fn set_strings(c: Fmi2Component, vrs: &[u32], texts: &[&CStr]) -> Fmi2Status {
    let pointers: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
    // SAFETY: the FMU's own entry point, with valid C strings.
    unsafe {
        api::set_string3::<M>(
            c,
            vrs.as_ptr(),
            vrs.len(),
            pointers.as_ptr(),
            pointers.len(),
        )
    }
}

/// fmi3GetBinary of one value reference.
fn binary(c: Fmi2Component, vr: u32) -> Vec<u8> {
    let (mut size, mut data) = (0usize, null::<u8>());
    // SAFETY: the FMU's own entry point; the bytes are copied before the next call.
    unsafe {
        assert_eq!(
            api::get_binary::<M>(c, &vr, 1, &mut size, &mut data, 1),
            FMI2_OK
        );
        std::slice::from_raw_parts(data, size).to_vec()
    }
}

fn set_binary(c: Fmi2Component, vr: u32, bytes: &[u8]) -> Fmi2Status {
    let (size, data) = (bytes.len(), bytes.as_ptr());
    // SAFETY: the FMU's own entry point, with a valid buffer.
    unsafe { api::set_binary::<M>(c, &vr, 1, &size, &data, 1) }
}

#[test]
fn strings_and_binaries_are_copied_in_and_handed_out() {
    let log = Log::default();
    let c = instance3(&log);
    assert_eq!(
        strings(c, &[ev::NAME], 1),
        (FMI2_OK, vec!["hello".to_owned()])
    );
    // The importer's buffers are its own again after the call.
    let mut word = CString::new("wörld").unwrap().into_bytes_with_nul();
    let words = [c"big", CStr::from_bytes_with_nul(&word).unwrap()];
    assert_eq!(set_strings(c, &[ev::WORDS], &words), FMI2_OK);
    word[0] = b'W';
    assert_eq!(set_strings(c, &[ev::NAME], &[c"hi"]), FMI2_OK);
    let (status, got) = strings(c, &[ev::GREETING, ev::WORDS], 3);
    assert_eq!(status, FMI2_OK);
    assert_eq!(got, ["hi big wörld", "big", "wörld"]);
    assert_eq!(binary(c, ev::BYTES_IN), [1, 2]);
    assert_eq!(set_binary(c, ev::BYTES_IN, &[9, 8, 7]), FMI2_OK);
    assert_eq!(binary(c, ev::REVERSED), [7, 8, 9]);
    assert_eq!(set_binary(c, ev::BYTES_IN, &[]), FMI2_OK);
    assert_eq!(binary(c, ev::REVERSED), Vec::<u8>::new());
    // SAFETY: the FMU's own entry point.
    unsafe { api::free_instance::<M>(c) };
}

#[test]
fn refusals_name_the_variable_and_the_rule() {
    let log = Log::default();
    let c = instance3(&log);
    let one = |vr: u32| [vr];
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let vr = one(ev::F32_IN);
        let status = api::set_float32::<M>(c, vr.as_ptr(), 1, [2.0f32].as_ptr(), 1);
        refused(
            &log,
            status,
            "f32_in = 2 refused: outside its range [-1, 1]",
        );
        let status = api::set_float32::<M>(c, vr.as_ptr(), 1, [f32::NAN].as_ptr(), 1);
        refused(&log, status, "f32_in = NaN refused: not a finite number");
        let status = api::get_int8::<M>(c, vr.as_ptr(), 1, [0i8].as_mut_ptr(), 1);
        refused(
            &log,
            status,
            "f32_in (value reference 2) is a Float32, not an Int8",
        );
        let status = api::get_real::<M>(c, vr.as_ptr(), 1, &mut 0.0);
        refused(&log, status, "is a Float32 (FMI 3.0 only), not a Real");
        let vr = one(ev::I8_IN);
        let status = api::set_int8::<M>(c, vr.as_ptr(), 1, [-101i8].as_ptr(), 1);
        refused(
            &log,
            status,
            "i8_in = -101 refused: outside its range [-100, 100]",
        );
        let vr = one(ev::HALF_U64);
        let status = api::set_uint64::<M>(c, vr.as_ptr(), 1, [1u64].as_ptr(), 1);
        refused(
            &log,
            status,
            "cannot set half_u64 (value reference 21): it is an output",
        );
        let vr = one(ev::N);
        let status = api::set_uint64::<M>(c, vr.as_ptr(), 1, [4u64].as_ptr(), 1);
        refused(&log, status, "cannot set n (value reference 14)");
        // FMI 3.0 2.2.6.2: nValues is the number of elements.
        let vr = one(ev::VECTOR);
        let status = api::set_float64::<M>(c, vr.as_ptr(), 1, [1.0, 2.0].as_ptr(), 2);
        refused(
            &log,
            status,
            "nValues = 2 but nValueReferences = 1, whose variables have 3 values",
        );
        let status = api::get_real::<M>(c, vr.as_ptr(), 1, &mut 0.0);
        refused(
            &log,
            status,
            "vector (value reference 15) is a Float64 array (FMI 3.0 only), not a Real",
        );
        let vr = one(ev::NAME);
        let status = api::set_string3::<M>(c, vr.as_ptr(), 1, [null()].as_ptr(), 1);
        refused(&log, status, "value[0] is NULL, not a string");
        let bad_utf8 = [0xffu8, 0];
        let status = api::set_string3::<M>(
            c,
            vr.as_ptr(),
            1,
            [bad_utf8.as_ptr() as *const c_char].as_ptr(),
            1,
        );
        refused(&log, status, "value[0] is not UTF-8");
    }
    refused(
        &log,
        set_binary(c, ev::BYTES_IN, &[0; 5]),
        "bytes_in refused: 5 bytes, more than its maxSize 4",
    );
    // Nothing of the refused calls changed a value.
    assert_eq!(binary(c, ev::BYTES_IN), [1, 2]);
    assert_eq!(strings(c, &[ev::NAME], 1).1, ["hello"]);
    let mut f = [0f32];
    // SAFETY: as above.
    unsafe { api::get_float32::<M>(c, [ev::F32_IN].as_ptr(), 1, f.as_mut_ptr(), 1) };
    assert_eq!(f, [0.25]);
    // SAFETY: the FMU's own entry point.
    unsafe { api::free_instance::<M>(c) };
}

#[test]
fn fmi2_reads_and_writes_strings_and_refuses_the_fmi3_types() {
    let guid = CString::new(crate::FmuStatics::shared::<M>().guid.clone()).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        let c = api::instantiate::<M>(
            c"every2".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        let text = CString::new("copied").unwrap();
        let vr = [ev::NAME];
        assert_eq!(
            api::set_string::<M>(c, vr.as_ptr(), 1, &text.as_ptr()),
            FMI2_OK
        );
        drop(text);
        assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(api::enter_initialization_mode::<M>(c), FMI2_OK);
        let mut out = null();
        assert_eq!(api::get_string::<M>(c, vr.as_ptr(), 1, &mut out), FMI2_OK);
        assert_eq!(CStr::from_ptr(out), c"copied");
        let mut x = 0;
        assert_eq!(
            api::get_integer::<M>(c, [ev::I8_IN].as_ptr(), 1, &mut x),
            FMI2_ERROR
        );
        assert_eq!(
            api::get_string::<M>(c, [ev::WORDS].as_ptr(), 1, &mut out),
            FMI2_ERROR
        );
        api::free_instance::<M>(c);
    }
}

#[test]
fn fmu_states_keep_strings_binaries_and_arrays() {
    let log = Log::default();
    let c = instance3(&log);
    assert_eq!(
        set_strings(c, &[ev::NAME, ev::WORDS], &[c"saved", c"a", c"b"]),
        FMI2_OK
    );
    assert_eq!(set_binary(c, ev::BYTES_IN, &[5, 6]), FMI2_OK);
    let vector = [ev::VECTOR];
    // SAFETY: the FMU's own entry points, called as an importer would, with valid pointers.
    unsafe {
        assert_eq!(
            api::set_float64::<M>(c, vector.as_ptr(), 1, [7.0, 8.0, 9.0].as_ptr(), 3),
            FMI2_OK
        );
        let mut state = null_mut();
        assert_eq!(api::get_fmu_state::<M>(c, &mut state), FMI2_OK);
        let mut size = 0;
        assert_eq!(
            api::serialized_fmu_state_size::<M>(c, state, &mut size),
            FMI2_OK
        );
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(
            api::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size),
            FMI2_OK
        );
        // Change everything, then go back: from the state, and from its bytes.
        assert_eq!(
            set_strings(c, &[ev::NAME, ev::WORDS], &[c"lost", c"x", c"y"]),
            FMI2_OK
        );
        assert_eq!(set_binary(c, ev::BYTES_IN, &[0]), FMI2_OK);
        assert_eq!(
            api::set_float64::<M>(c, vector.as_ptr(), 1, [0.0; 3].as_ptr(), 3),
            FMI2_OK
        );
        let mut restored = null_mut();
        assert_eq!(
            api::deserialize_fmu_state::<M>(c, bytes.as_ptr(), size, &mut restored),
            FMI2_OK
        );
        for s in [state, restored] {
            assert_eq!(api::set_fmu_state::<M>(c, s), FMI2_OK);
            assert_eq!(
                strings(c, &[ev::GREETING, ev::WORDS], 3).1,
                ["saved a b", "a", "b"]
            );
            assert_eq!(binary(c, ev::REVERSED), [6, 5]);
            let mut v = [0.0; 3];
            api::get_float64::<M>(c, vector.as_ptr(), 1, v.as_mut_ptr(), 3);
            assert_eq!(v, [7.0, 8.0, 9.0]);
        }
        // A corrupted element count is refused, not read past.
        let at = size - 8 - 1;
        bytes[at] ^= 1;
        assert_eq!(
            api::deserialize_fmu_state::<M>(c, bytes.as_ptr(), size, &mut restored),
            FMI2_ERROR
        );
        api::free_fmu_state::<M>(c, &mut state);
        api::free_fmu_state::<M>(c, &mut restored);
        api::free_instance::<M>(c);
    }
}

#[test]
fn the_xml_of_both_standards_declares_what_each_has() {
    let texts = crate::ExportedTexts::new::<M>();
    let xml3 = texts.xml3.to_str().unwrap();
    for expected in [
        r#"<Binary name="bytes_in" valueReference="13" description="a Binary" causality="input" variability="discrete" mimeType="application/octet-stream" maxSize="4">"#,
        r#"<Start value="0102"/>"#,
        r#"<UInt64 name="n" valueReference="14" description="the length of vector" causality="structuralParameter" variability="fixed" initial="exact" start="3"/>"#,
        r#"start="1 2 3">"#,
        r#"<Dimension valueReference="14"/>"#,
        r#"<Int16 name="pair" valueReference="16" description="two Int16" causality="input" variability="discrete" start="0 0">"#,
        r#"<Start value="-"/>"#,
    ] {
        assert!(xml3.contains(expected), "{expected} missing:\n{xml3}");
    }
    let xml2 = texts.xml.to_str().unwrap();
    assert!(xml2.contains(r#"<String start="hello"/>"#), "{xml2}");
    for fmi3_only in ["f32_in", "bytes_in", "vector", "pair", "words", "half_u64"] {
        assert!(
            !xml2.contains(&format!("\"{fmi3_only}\"")),
            "{fmi3_only} in:\n{xml2}"
        );
    }
}

#[test]
fn typed_access_reads_each_type_as_declared() {
    let mut values = Values::from_description(&M::description());
    use ev::typed::*;
    let vector: Vec<f64> = values.get(VECTOR);
    assert_eq!(vector, [1.0, 2.0, 3.0]);
    let pair: Vec<i16> = values.get(PAIR);
    assert_eq!(pair, [0, 0]);
    let bytes: Vec<u8> = values.get(BYTES_IN);
    assert_eq!(bytes, [1, 2]);
    let n: u64 = values.get(N);
    assert_eq!(n, 3);
    values.set(NAME, "typed".to_owned());
    assert_eq!(values.get(NAME), "typed");
    values.set(F32_IN, -0.5);
    assert_eq!(values.slice::<f32>(ev::F32_IN), [-0.5]);
    values.set(U8_IN, 200);
    let u8_in: u8 = values.get(U8_IN);
    assert_eq!(u8_in, 200);
}
