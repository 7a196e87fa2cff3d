//! The FMI 3.0 types beyond FMI 2.0's four (Float32, the integers of 8 to
//! 64 bits, Binary), String of both standards, and arrays (FMI 3.0 section
//! 2.4.7.3, `<Dimension>`): their value types, element lists, checks and
//! constructors.

use crate::Kind;

/// The FMI 3.0 integer types other than Int32 (which is [`Kind::Integer`],
/// FMI 2.0's Integer), FMI 3.0 section 2.4.7.5.
///
/// ```
/// use model_description::{IntType, Kind, ValueType, Variable};
///
/// assert_eq!(IntType::UInt16.range(), (0, 65535));
/// assert_eq!(IntType::Int8.value_type(), ValueType::Int8);
/// let a = Variable::input_of(4, "a", Kind::int(IntType::Int8, Some(-3)), "an Int8");
/// assert_eq!(a.check_int(200).unwrap_err(), "a = 200 refused: not a value of its type Int8 [-128, 127]");
/// assert_eq!(a.fmi2_type(), None); // FMI 2.0 has no Int8: its file leaves a out
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IntType {
    /// `<Int8>`, fmi3GetInt8.
    Int8,
    /// `<UInt8>`, fmi3GetUInt8.
    UInt8,
    /// `<Int16>`, fmi3GetInt16.
    Int16,
    /// `<UInt16>`, fmi3GetUInt16.
    UInt16,
    /// `<UInt32>`, fmi3GetUInt32.
    UInt32,
    /// `<Int64>`, fmi3GetInt64.
    Int64,
    /// `<UInt64>`, fmi3GetUInt64; the type of structural parameters.
    UInt64,
}

impl IntType {
    /// The element name of the FMI 3.0 XML.
    ///
    /// ```
    /// assert_eq!(model_description::IntType::UInt64.name(), "UInt64");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            IntType::Int8 => "Int8",
            IntType::UInt8 => "UInt8",
            IntType::Int16 => "Int16",
            IntType::UInt16 => "UInt16",
            IntType::UInt32 => "UInt32",
            IntType::Int64 => "Int64",
            IntType::UInt64 => "UInt64",
        }
    }

    /// The smallest and largest value of the C type.
    ///
    /// ```
    /// use model_description::IntType;
    /// assert_eq!(IntType::Int64.range(), (i64::MIN as i128, i64::MAX as i128));
    /// ```
    pub fn range(self) -> (i128, i128) {
        match self {
            IntType::Int8 => (i8::MIN.into(), i8::MAX.into()),
            IntType::UInt8 => (0, u8::MAX.into()),
            IntType::Int16 => (i16::MIN.into(), i16::MAX.into()),
            IntType::UInt16 => (0, u16::MAX.into()),
            IntType::UInt32 => (0, u32::MAX.into()),
            IntType::Int64 => (i64::MIN.into(), i64::MAX.into()),
            IntType::UInt64 => (0, u64::MAX.into()),
        }
    }

    /// The value type of a variable of this integer type.
    ///
    /// ```
    /// use model_description::{IntType, ValueType};
    /// assert_eq!(IntType::UInt32.value_type(), ValueType::UInt32);
    /// ```
    pub fn value_type(self) -> ValueType {
        match self {
            IntType::Int8 => ValueType::Int8,
            IntType::UInt8 => ValueType::UInt8,
            IntType::Int16 => ValueType::Int16,
            IntType::UInt16 => ValueType::UInt16,
            IntType::UInt32 => ValueType::UInt32,
            IntType::Int64 => ValueType::Int64,
            IntType::UInt64 => ValueType::UInt64,
        }
    }
}

/// The value type of a variable: what its FMI 3.0 element is called and
/// which fmi3Get/Set function reads it (an enumeration: fmi3GetInt64).
///
/// ```
/// use model_description::{ValueType, Variability, Variable};
///
/// let gain = Variable::float32_parameter(1, "g", "1", 0.5, Variability::Fixed, "a gain");
/// assert_eq!(gain.value_type(), ValueType::Float32);
/// assert_eq!(ValueType::Float32.to_string(), "Float32"); // the FMI 3.0 element
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum ValueType {
    Float64,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
}

impl std::fmt::Display for ValueType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// One `<Dimension>` of an array variable (FMI 3.0 section 2.4.7.3).
///
/// ```
/// use model_description::{units, Dimension, Kind, ModelDescription, Variability, Variable};
///
/// let n = Variable::structural_parameter(1, "n", 3, "the number of states");
/// let x0 = Variable::parameter_of(2, "x0", Kind::real("1", Some(0.0)), Variability::Fixed, "start")
///     .dimensions(&[Dimension::Parameter(1)]);
/// let md = ModelDescription {
///     units: vec![units::ONE, units::SECOND],
///     variables: vec![Variable::independent_time(0), n, x0],
///     ..Default::default()
/// };
/// assert_eq!(md.variables[2].element_count(&md), 3);
/// assert!(md.to_xml_fmi3().unwrap().contains(r#"<Dimension valueReference="1"/>"#));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// `<Dimension start="n"/>`: a fixed size.
    Fixed(u64),
    /// `<Dimension valueReference="vr"/>`: the size is the value of the
    /// structural parameter `vr` ([`Variable::structural_parameter`](crate::Variable::structural_parameter)).
    Parameter(u32),
}

/// The element values of a variable, in row-major order (FMI 3.0 section
/// 2.2.6.2): the start values of an array ([`Variable::start_elements`](crate::Variable::start_elements)) and
/// what the export layer stores. One element for a scalar.
///
/// ```
/// use model_description::{Dimension, Elements, Kind, ModelDescription, ValueType, Variability, Variable};
///
/// let v = Variable::parameter_of(5, "v", Kind::real("1", Some(0.0)), Variability::Tunable, "a vector")
///     .dimensions(&[Dimension::Fixed(2)])
///     .start_elements(Elements::Float64(vec![1.0, 2.5]));
/// let md = ModelDescription { variables: vec![v.clone()], ..Default::default() };
/// let start = v.initial_elements(&md);
/// assert_eq!((start.len(), start.value_type()), (2, ValueType::Float64));
/// assert_eq!(start.texts(), ["1", "2.5"]); // as the XML writes them: start="1 2.5"
/// ```
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
pub enum Elements {
    Float64(Vec<f64>),
    Float32(Vec<f32>),
    Int8(Vec<i8>),
    UInt8(Vec<u8>),
    Int16(Vec<i16>),
    UInt16(Vec<u16>),
    Int32(Vec<i32>),
    UInt32(Vec<u32>),
    Int64(Vec<i64>),
    UInt64(Vec<u64>),
    Boolean(Vec<bool>),
    String(Vec<String>),
    Binary(Vec<Vec<u8>>),
}

/// Runs `$body` with `$v` bound to the vector of any variant.
macro_rules! each_elements {
    ($e:expr, $v:ident => $body:expr) => {
        match $e {
            Elements::Float64($v) => $body,
            Elements::Float32($v) => $body,
            Elements::Int8($v) => $body,
            Elements::UInt8($v) => $body,
            Elements::Int16($v) => $body,
            Elements::UInt16($v) => $body,
            Elements::Int32($v) => $body,
            Elements::UInt32($v) => $body,
            Elements::Int64($v) => $body,
            Elements::UInt64($v) => $body,
            Elements::Boolean($v) => $body,
            Elements::String($v) => $body,
            Elements::Binary($v) => $body,
        }
    };
}

/// Lowercase hexadecimal, the FMI 3.0 notation of a Binary start value.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Elements {
    /// The number of elements.
    ///
    /// ```
    /// assert_eq!(model_description::Elements::Int8(vec![1, 2, 3]).len(), 3);
    /// ```
    pub fn len(&self) -> usize {
        each_elements!(self, v => v.len())
    }

    /// No elements.
    ///
    /// ```
    /// assert!(model_description::Elements::Boolean(vec![]).is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value type the elements are of.
    ///
    /// ```
    /// use model_description::{Elements, ValueType};
    /// assert_eq!(Elements::Binary(vec![vec![0xff]]).value_type(), ValueType::Binary);
    /// ```
    pub fn value_type(&self) -> ValueType {
        match self {
            Elements::Float64(_) => ValueType::Float64,
            Elements::Float32(_) => ValueType::Float32,
            Elements::Int8(_) => ValueType::Int8,
            Elements::UInt8(_) => ValueType::UInt8,
            Elements::Int16(_) => ValueType::Int16,
            Elements::UInt16(_) => ValueType::UInt16,
            Elements::Int32(_) => ValueType::Int32,
            Elements::UInt32(_) => ValueType::UInt32,
            Elements::Int64(_) => ValueType::Int64,
            Elements::UInt64(_) => ValueType::UInt64,
            Elements::Boolean(_) => ValueType::Boolean,
            Elements::String(_) => ValueType::String,
            Elements::Binary(_) => ValueType::Binary,
        }
    }

    /// Each element as the XML writes it (a number, `true`/`false`, the
    /// string itself, hexadecimal bytes).
    ///
    /// ```
    /// use model_description::Elements;
    /// assert_eq!(Elements::Boolean(vec![true, false]).texts(), ["true", "false"]);
    /// ```
    pub fn texts(&self) -> Vec<String> {
        match self {
            Elements::Boolean(v) => v.iter().map(|b| b.to_string()).collect(),
            Elements::String(v) => v.clone(),
            Elements::Binary(v) => v.iter().map(|b| hex(b)).collect(),
            Elements::Float64(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::Float32(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::Int8(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::UInt8(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::Int16(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::UInt16(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::Int32(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::UInt32(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::Int64(v) => v.iter().map(|x| x.to_string()).collect(),
            Elements::UInt64(v) => v.iter().map(|x| x.to_string()).collect(),
        }
    }

    /// Element `i` widened for a range check: an integer as i128, a float
    /// as f64; `None` for the other types.
    pub(crate) fn number(&self, i: usize) -> Option<Number> {
        Some(match self {
            Elements::Float64(v) => Number::Float(v[i]),
            Elements::Float32(v) => Number::Float(v[i].into()),
            Elements::Int8(v) => Number::Int(v[i].into()),
            Elements::UInt8(v) => Number::Int(v[i].into()),
            Elements::Int16(v) => Number::Int(v[i].into()),
            Elements::UInt16(v) => Number::Int(v[i].into()),
            Elements::Int32(v) => Number::Int(v[i].into()),
            Elements::UInt32(v) => Number::Int(v[i].into()),
            Elements::Int64(v) => Number::Int(v[i].into()),
            Elements::UInt64(v) => Number::Int(v[i].into()),
            _ => return None,
        })
    }

    /// `n` elements of the type of `kind`, each its start value (or 0,
    /// false, empty where it has none).
    ///
    /// ```
    /// use model_description::{Elements, Kind};
    /// let zeros = Elements::filled(&Kind::real("1", Some(0.0)), 3);
    /// assert_eq!(zeros, Elements::Float64(vec![0.0; 3]));
    /// ```
    pub fn filled(kind: &Kind, n: usize) -> Elements {
        fn int<T: TryFrom<i128> + Default + Clone>(start: Option<i128>, n: usize) -> Vec<T> {
            let x = start.and_then(|s| T::try_from(s).ok()).unwrap_or_default();
            vec![x; n]
        }
        match kind {
            Kind::Real { start, .. } => Elements::Float64(vec![start.unwrap_or(0.0); n]),
            Kind::Float32 { start, .. } => Elements::Float32(vec![start.unwrap_or(0.0); n]),
            Kind::Boolean { start } => Elements::Boolean(vec![start.unwrap_or(false); n]),
            Kind::Integer { start, .. } | Kind::Enumeration { start, .. } => {
                Elements::Int32(vec![start.unwrap_or(0); n])
            }
            Kind::Int { ty, start, .. } => match ty {
                IntType::Int8 => Elements::Int8(int(*start, n)),
                IntType::UInt8 => Elements::UInt8(int(*start, n)),
                IntType::Int16 => Elements::Int16(int(*start, n)),
                IntType::UInt16 => Elements::UInt16(int(*start, n)),
                IntType::UInt32 => Elements::UInt32(int(*start, n)),
                IntType::Int64 => Elements::Int64(int(*start, n)),
                IntType::UInt64 => Elements::UInt64(int(*start, n)),
            },
            Kind::String { start } => Elements::String(vec![start.clone().unwrap_or_default(); n]),
            Kind::Binary { start, .. } => {
                Elements::Binary(vec![start.clone().unwrap_or_default(); n])
            }
        }
    }
}

/// A number widened for range checks.
#[derive(Clone, Copy)]
pub(crate) enum Number {
    Float(f64),
    Int(i128),
}

impl Kind {
    /// A Float32 without limits.
    ///
    /// ```
    /// use model_description::Kind;
    /// assert!(Kind::float32("V", Some(1.5)).is_float());
    /// ```
    pub fn float32(unit: &'static str, start: Option<f32>) -> Self {
        Kind::Float32 {
            unit,
            start,
            min: None,
            max: None,
        }
    }

    /// An integer of type `ty` without limits other than the type's.
    ///
    /// ```
    /// use model_description::{IntType, Kind, Variable};
    /// let v = Variable::input_of(1, "n", Kind::int(IntType::UInt8, Some(255)), "a byte");
    /// assert_eq!(v.check_int(256).unwrap_err(), "n = 256 refused: not a value of its type UInt8 [0, 255]");
    /// ```
    pub fn int(ty: IntType, start: Option<i128>) -> Self {
        Kind::Int {
            ty,
            start,
            min: None,
            max: None,
        }
    }
}

impl Kind {
    /// A Float64 (Real) or Float32.
    ///
    /// ```
    /// use model_description::Kind;
    /// assert!(Kind::real("1", None).is_float());
    /// assert!(!Kind::Boolean { start: None }.is_float());
    /// ```
    pub fn is_float(&self) -> bool {
        matches!(self, Kind::Real { .. } | Kind::Float32 { .. })
    }
}
