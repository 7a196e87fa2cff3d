//! The current value of every variable, indexed by value reference.

use model_description::{Elements, Kind, ModelDescription};
use std::ffi::CString;

#[derive(Debug, Clone, PartialEq)]
enum Slot {
    Unused,
    Real(f64),
    Boolean(bool),
    Integer(i32),
    /// A scalar of a type new in FMI 3.0 or a String (one element), or an
    /// array of any type (its elements in row-major order). Boxed, so that a
    /// slot stays 16 bytes and the Real values of a model as close together
    /// as before.
    Elements(Box<Elements>),
}

/// Values of all variables of one instance: parameters, inputs and outputs.
/// Starts from the start values of the table.
///
/// ```
/// use fmu_export::model_description::{ModelDescription, Variability, Variable};
/// use fmu_export::Values;
///
/// let md = ModelDescription {
///     variables: vec![
///         Variable::real_parameter(0, "m", "kg", 2.0, Variability::Fixed, "the mass"),
///         Variable::boolean_parameter(1, "on", true, Variability::Tunable, "the switch"),
///         Variable::string_parameter(2, "label", "rotor", Variability::Fixed, "a name"),
///     ],
///     ..Default::default()
/// };
/// let mut values = Values::from_description(&md);
/// assert_eq!((values.real(0), values.boolean(1)), (2.0, true));
/// values.set_real(0, 3.0);
/// assert_eq!(values.slice::<f64>(0), [3.0]);
/// assert_eq!(values.slice::<String>(2), ["rotor"]);
/// assert_eq!(values.try_slice::<i32>(0), None); // m is not an Int32
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    slots: Vec<Slot>,
}

/// What the last String and Binary gets of an instance handed out: they
/// stay valid until the next such call (FMI 2.0 2.1.7, FMI 3.0 2.2.6.2).
/// Kept beside the values, not in them, so that the values stay one vector
/// (the copies fmi2SetReal makes of them cost nothing more).
#[derive(Debug, Default)]
pub(crate) struct HandedOut {
    /// The C strings of fmi2GetString/fmi3GetString.
    pub strings: Vec<CString>,
    /// The bytes of fmi3GetBinary.
    pub bytes: Vec<Vec<u8>>,
}

impl Values {
    /// The start values of every variable of `md` (0, false where none).
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!((values.real(0), values.integer(1), values.boolean(2)), (0.5, 3, false));
    /// ```
    pub fn from_description(md: &ModelDescription) -> Self {
        let len = md
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        let mut slots = vec![Slot::Unused; len];
        for v in &md.variables {
            slots[v.value_reference as usize] = match v.kind {
                _ if !v.dimensions.is_empty() => Slot::Elements(Box::new(v.initial_elements(md))),
                Kind::Real { start, .. } => Slot::Real(start.unwrap_or(0.0)),
                Kind::Boolean { start } => Slot::Boolean(start.unwrap_or(false)),
                Kind::Integer { start, .. } | Kind::Enumeration { start, .. } => {
                    Slot::Integer(start.unwrap_or(0))
                }
                _ => Slot::Elements(Box::new(v.initial_elements(md))),
            };
        }
        Self { slots }
    }

    /// The elements of `vr`, of element type `T` (`f64` for a Float64,
    /// `String` for a String, `Vec<u8>` for a Binary, ...): one for a
    /// scalar, all of an array in row-major order. A model asking for a
    /// value reference of another type is a bug in the model.
    #[inline]
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!(values.slice::<i32>(1), [3]);
    /// ```
    pub fn slice<T: Element>(&self, vr: u32) -> &[T] {
        match T::slice(self, vr) {
            Some(elements) => elements,
            None => self.not_of_type::<T>(vr),
        }
    }

    #[cold]
    #[inline(never)]
    fn not_of_type<T>(&self, vr: u32) -> ! {
        panic!(
            "model bug: vr {vr} is not of element type {} ({:?})",
            std::any::type_name::<T>(),
            self.slots.get(vr as usize)
        )
    }

    /// The elements of `vr` if they are of type `T`.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!(values.try_slice::<bool>(2), Some(&[false][..]));
    /// assert_eq!(values.try_slice::<f64>(2), None); // not a Float64
    /// assert_eq!(values.try_slice::<f64>(9), None); // no such variable
    /// ```
    pub fn try_slice<T: Element>(&self, vr: u32) -> Option<&[T]> {
        T::slice(self, vr)
    }

    /// The elements of `vr` to write (their number is fixed).
    #[inline]
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// values.slice_mut::<f64>(0)[0] = 2.0;
    /// assert_eq!(values.real(0), 2.0);
    /// ```
    pub fn slice_mut<T: Element>(&mut self, vr: u32) -> &mut [T] {
        match T::slice_mut(self, vr) {
            Some(elements) => elements,
            None => not_of_type_mut::<T>(vr),
        }
    }

    /// The number of elements of `vr` (1 for a scalar, 0 if unknown).
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!((values.element_count(0), values.element_count(9)), (1, 0));
    /// ```
    pub fn element_count(&self, vr: u32) -> usize {
        match self.slots.get(vr as usize) {
            Some(Slot::Elements(e)) => e.len(),
            Some(Slot::Unused) | None => 0,
            Some(_) => 1,
        }
    }

    /// The elements of `vr` as the table's type, for checks of a restored
    /// FMU state.
    pub(crate) fn elements(&self, vr: u32) -> Option<Elements> {
        Some(match self.slots.get(vr as usize)? {
            Slot::Unused => return None,
            Slot::Real(x) => Elements::Float64(vec![*x]),
            Slot::Boolean(b) => Elements::Boolean(vec![*b]),
            Slot::Integer(i) => Elements::Int32(vec![*i]),
            Slot::Elements(e) => (**e).clone(),
        })
    }

    /// The Real with value reference `vr`. A model asking for a value
    /// reference that is not a Real of its own table is a bug in the model.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!(values.real(0), 0.5);
    /// ```
    pub fn real(&self, vr: u32) -> f64 {
        match self.slots.get(vr as usize) {
            Some(Slot::Real(v)) => *v,
            other => panic!("model bug: vr {vr} is not a Real ({other:?})"),
        }
    }

    /// Writes the Real with value reference `vr`.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// values.set_real(0, -1.0);
    /// assert_eq!(values.real(0), -1.0);
    /// ```
    pub fn set_real(&mut self, vr: u32, value: f64) {
        match self.slots.get_mut(vr as usize) {
            Some(Slot::Real(v)) => *v = value,
            other => panic!("model bug: vr {vr} is not a Real ({other:?})"),
        }
    }

    /// An Integer or enumeration value.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert_eq!(values.integer(1), 3);
    /// ```
    pub fn integer(&self, vr: u32) -> i32 {
        match self.slots.get(vr as usize) {
            Some(Slot::Integer(v)) => *v,
            other => panic!("model bug: vr {vr} is not an Integer ({other:?})"),
        }
    }

    /// Writes an Integer or enumeration value.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// values.set_integer(1, 4);
    /// assert_eq!(values.integer(1), 4);
    /// ```
    pub fn set_integer(&mut self, vr: u32, value: i32) {
        match self.slots.get_mut(vr as usize) {
            Some(Slot::Integer(v)) => *v = value,
            other => panic!("model bug: vr {vr} is not an Integer ({other:?})"),
        }
    }

    /// A Boolean value.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// assert!(!values.boolean(2));
    /// ```
    pub fn boolean(&self, vr: u32) -> bool {
        match self.slots.get(vr as usize) {
            Some(Slot::Boolean(v)) => *v,
            other => panic!("model bug: vr {vr} is not a Boolean ({other:?})"),
        }
    }

    /// Writes a Boolean value.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let mut values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// values.set_boolean(2, true);
    /// assert!(values.boolean(2));
    /// ```
    pub fn set_boolean(&mut self, vr: u32, value: bool) {
        match self.slots.get_mut(vr as usize) {
            Some(Slot::Boolean(v)) => *v = value,
            other => panic!("model bug: vr {vr} is not a Boolean ({other:?})"),
        }
    }
}

#[cold]
#[inline(never)]
fn not_of_type_mut<T>(vr: u32) -> ! {
    panic!(
        "model bug: vr {vr} is not of element type {}",
        std::any::type_name::<T>()
    )
}

mod sealed {
    /// How an element type finds its slot; sealed: the types are the
    /// standard's.
    pub trait Access: Sized {
        fn slice(values: &crate::Values, vr: u32) -> Option<&[Self]>;
        fn slice_mut(values: &mut crate::Values, vr: u32) -> Option<&mut [Self]>;
    }
}

/// The element types of the variable table: `f64` (Float64), `f32`, `i8`,
/// `u8`, `i16`, `u16`, `i32` (Int32 and enumerations), `u32`, `i64`,
/// `u64`, `bool`, `String`, `Vec<u8>` (Binary). [`Values::slice`] reads a
/// variable's elements as one of them.
///
/// ```
/// use fmu_export::model_description::{Kind, ModelDescription, Variability, Variable};
/// use fmu_export::{Element, Values};
///
/// let md = ModelDescription {
///     variables: vec![Variable::float32_parameter(5, "g", "1", 0.5, Variability::Fixed, "a gain")],
///     ..Default::default()
/// };
/// fn first<T: Element>(values: &Values, vr: u32) -> Option<T> {
///     values.try_slice::<T>(vr)?.first().cloned()
/// }
/// let values = Values::from_description(&md);
/// assert_eq!(first::<f32>(&values, 5), Some(0.5));
/// assert_eq!(first::<f64>(&values, 5), None); // a Float32 is not a Float64
/// ```
pub trait Element: sealed::Access + Clone + 'static {}

macro_rules! element {
    ($t:ty, $variant:ident $(, $scalar:ident)?) => {
        impl sealed::Access for $t {
            #[inline]
            fn slice(values: &Values, vr: u32) -> Option<&[Self]> {
                match values.slots.get(vr as usize)? {
                    Slot::Elements(e) => match &**e {
                        Elements::$variant(v) => Some(v),
                        _ => None,
                    },
                    $(Slot::$scalar(x) => Some(std::slice::from_ref(x)),)?
                    _ => None,
                }
            }
            #[inline]
            fn slice_mut(values: &mut Values, vr: u32) -> Option<&mut [Self]> {
                match values.slots.get_mut(vr as usize)? {
                    Slot::Elements(e) => match &mut **e {
                        Elements::$variant(v) => Some(v),
                        _ => None,
                    },
                    $(Slot::$scalar(x) => Some(std::slice::from_mut(x)),)?
                    _ => None,
                }
            }
        }
        impl Element for $t {}
    };
}

element!(f64, Float64, Real);
element!(f32, Float32);
element!(i8, Int8);
element!(u8, UInt8);
element!(i16, Int16);
element!(u16, UInt16);
element!(i32, Int32, Integer);
element!(u32, UInt32);
element!(i64, Int64);
element!(u64, UInt64);
element!(bool, Boolean, Boolean);
element!(String, String);
element!(Vec<u8>, Binary);

/// Little-endian reader of a byte buffer that says what is missing.
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0 }
    }

    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.bytes.len() - self.pos < n {
            return Err(format!(
                "truncated: {what} needs {n} bytes at offset {}, only {} left",
                self.pos,
                self.bytes.len() - self.pos
            ));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }

    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }

    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }

    pub fn position(&self) -> usize {
        self.pos
    }

    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
}

impl Values {
    /// Appends the values: a count, then a tag and payload per slot.
    pub(crate) fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&(self.slots.len() as u32).to_le_bytes());
        for s in &self.slots {
            match s {
                Slot::Unused => out.push(0),
                Slot::Real(v) => {
                    out.push(1);
                    out.extend_from_slice(&v.to_le_bytes());
                }
                Slot::Boolean(b) => {
                    out.push(2);
                    out.push(u8::from(*b));
                }
                Slot::Integer(v) => {
                    out.push(3);
                    out.extend_from_slice(&v.to_le_bytes());
                }
                Slot::Elements(e) => {
                    out.push(4);
                    crate::fmu_state::encode_elements(e, out);
                }
            }
        }
    }

    /// Reads values written by [`Self::encode`]; the layout must be the one
    /// of `template` (the same variable table).
    pub(crate) fn decode(reader: &mut Reader<'_>, template: &Values) -> Result<Values, String> {
        let n = reader.u32("the number of values")? as usize;
        if n != template.slots.len() {
            return Err(format!(
                "the state holds {n} value slots, this model has {}",
                template.slots.len()
            ));
        }
        let mut slots = Vec::with_capacity(n);
        for (vr, t) in template.slots.iter().enumerate() {
            let tag = reader.u8("a value tag")?;
            let slot = match (tag, t) {
                (0, Slot::Unused) => Slot::Unused,
                (1, Slot::Real(_)) => Slot::Real(reader.f64("a Real value")?),
                (2, Slot::Boolean(_)) => match reader.u8("a Boolean value")? {
                    0 => Slot::Boolean(false),
                    1 => Slot::Boolean(true),
                    other => {
                        return Err(format!(
                            "value reference {vr}: Boolean byte {other} is neither 0 nor 1"
                        ));
                    }
                },
                (3, Slot::Integer(_)) => Slot::Integer(reader.u32("an Integer value")? as i32),
                (4, Slot::Elements(e)) => Slot::Elements(Box::new(
                    crate::fmu_state::decode_elements(reader, e)
                        .map_err(|why| format!("value reference {vr}: {why}"))?,
                )),
                _ => {
                    return Err(format!(
                        "value reference {vr}: tag {tag} does not match this model's variable"
                    ));
                }
            };
            slots.push(slot);
        }
        Ok(Values { slots })
    }
}
