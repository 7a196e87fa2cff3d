//! The constructors and checks of the variables of the FMI 3.0 types and
//! arrays (the types themselves are in `types.rs`).

use crate::types::*;
use crate::{Causality, Initial, Kind, ModelDescription, ScalarType, Variability, Variable};

/// The constructors of one integer type: input, output, parameter.
macro_rules! int_constructors {
    ($($ty:ident, $t:ty, $input:ident, $output:ident, $parameter:ident;)*) => {
        $(
            #[doc = concat!("A discrete ", stringify!($ty), " input (FMI 3.0 only).")]
            ///
            /// ```
            /// use model_description::{units, ModelDescription, Variability, Variable};
            #[doc = concat!("let v = Variable::", stringify!($input), "(1, \"n\", 3, \"a number\");")]
            /// let time = Variable::independent_time(0);
            /// let md = ModelDescription { units: vec![units::SECOND], variables: vec![time, v], ..Default::default() };
            #[doc = concat!("let element = r#\"<", stringify!($ty), " name=\"n\" valueReference=\"1\"\"#;")]
            /// assert!(md.to_xml_fmi3().unwrap().contains(element));
            /// assert!(!md.to_xml().contains(r#"name="n""#)); // FMI 2.0 has no such type
            /// # let _ = Variability::Fixed;
            /// ```
            pub fn $input(vr: u32, name: &str, start: $t, description: &str) -> Self {
                let kind = Kind::int(IntType::$ty, Some(start.into()));
                Self::input_of(vr, name, kind, description)
            }
            #[doc = concat!("A discrete ", stringify!($ty), " output, calculated (FMI 3.0 only).")]
            ///
            /// ```
            /// use model_description::{units, ModelDescription, Variability, Variable};
            #[doc = concat!("let v = Variable::", stringify!($output), "(1, \"n\", \"a number\");")]
            /// let time = Variable::independent_time(0);
            /// let md = ModelDescription { units: vec![units::SECOND], variables: vec![time, v], ..Default::default() };
            #[doc = concat!("let element = r#\"<", stringify!($ty), " name=\"n\" valueReference=\"1\"\"#;")]
            /// assert!(md.to_xml_fmi3().unwrap().contains(element));
            /// assert!(!md.to_xml().contains(r#"name="n""#)); // FMI 2.0 has no such type
            /// # let _ = Variability::Fixed;
            /// ```
            pub fn $output(vr: u32, name: &str, description: &str) -> Self {
                Self::output_of(vr, name, Kind::int(IntType::$ty, None), description)
            }
            #[doc = concat!("A ", stringify!($ty), " parameter, initial = exact (FMI 3.0 only).")]
            ///
            /// ```
            /// use model_description::{units, ModelDescription, Variability, Variable};
            #[doc = concat!("let v = Variable::", stringify!($parameter), "(1, \"n\", 3, Variability::Fixed, \"a number\");")]
            /// let time = Variable::independent_time(0);
            /// let md = ModelDescription { units: vec![units::SECOND], variables: vec![time, v], ..Default::default() };
            #[doc = concat!("let element = r#\"<", stringify!($ty), " name=\"n\" valueReference=\"1\"\"#;")]
            /// assert!(md.to_xml_fmi3().unwrap().contains(element));
            /// assert!(!md.to_xml().contains(r#"name="n""#)); // FMI 2.0 has no such type
            /// # let _ = Variability::Fixed;
            /// ```
            pub fn $parameter(
                vr: u32,
                name: &str,
                start: $t,
                variability: Variability,
                description: &str,
            ) -> Self {
                let kind = Kind::int(IntType::$ty, Some(start.into()));
                Self::parameter_of(vr, name, kind, variability, description)
            }
        )*
    };
}

impl Variable {
    /// An input of any kind: continuous if a float, discrete otherwise
    /// (FMI 3.0 2.4.7.4: only floats are continuous).
    ///
    /// ```
    /// use model_description::{IntType, Kind, Variability, Variable};
    /// let n = Variable::input_of(1, "n", Kind::int(IntType::UInt16, Some(4)), "a count");
    /// assert_eq!(n.variability, Variability::Discrete); // only floats are continuous
    /// let f = Variable::input_of(2, "f", Kind::float32("1", Some(0.5)), "a level");
    /// assert_eq!(f.variability, Variability::Continuous);
    /// ```
    pub fn input_of(vr: u32, name: &str, kind: Kind, description: &str) -> Self {
        let mut v = Self::real_input(vr, name, "", 0.0, description);
        v.variability = if kind.is_float() {
            Variability::Continuous
        } else {
            Variability::Discrete
        };
        v.kind = kind;
        v
    }

    /// An output of any kind, calculated: continuous if a float, discrete
    /// otherwise.
    ///
    /// ```
    /// use model_description::{Initial, Kind, Variable};
    /// let s = Variable::output_of(3, "state", Kind::String { start: None }, "the phase");
    /// assert_eq!((s.initial, s.has_start()), (Some(Initial::Calculated), false));
    /// ```
    pub fn output_of(vr: u32, name: &str, kind: Kind, description: &str) -> Self {
        let mut v = Self::input_of(vr, name, kind, description);
        v.causality = Causality::Output;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A parameter of any kind (initial = exact).
    ///
    /// ```
    /// use model_description::{Causality, IntType, Kind, Variability, Variable};
    /// let p = Variable::parameter_of(4, "seed", Kind::int(IntType::UInt64, Some(7)), Variability::Fixed, "the seed");
    /// assert_eq!(p.causality, Causality::Parameter);
    /// assert!(p.settable_before_initialization() && !p.settable_between_steps());
    /// ```
    pub fn parameter_of(
        vr: u32,
        name: &str,
        kind: Kind,
        variability: Variability,
        description: &str,
    ) -> Self {
        let mut v = Self::input_of(vr, name, kind, description);
        v.causality = Causality::Parameter;
        v.variability = variability;
        v.initial = Some(Initial::Exact);
        v
    }

    /// A continuous Float32 input (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{ValueType, Variable};
    /// let x = Variable::float32_input(1, "x", "1", 0.25, "a Float32").range(Some(0.0), Some(1.0));
    /// assert_eq!(x.value_type(), ValueType::Float32);
    /// assert_eq!(x.check_float32(2.0).unwrap_err(), "x = 2 refused: outside its range [0, 1]");
    /// ```
    pub fn float32_input(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f32,
        description: &str,
    ) -> Self {
        Self::input_of(vr, name, Kind::float32(unit, Some(start)), description)
    }

    /// A continuous Float32 output, calculated (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{ValueType, Variable};
    /// let y = Variable::float32_output(2, "y", "V", "a voltage");
    /// assert_eq!((y.value_type(), y.unit()), (ValueType::Float32, Some("V")));
    /// ```
    pub fn float32_output(vr: u32, name: &str, unit: &'static str, description: &str) -> Self {
        Self::output_of(vr, name, Kind::float32(unit, None), description)
    }

    /// A Float32 parameter (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{Variability, Variable};
    /// let g = Variable::float32_parameter(3, "g", "1", 0.5, Variability::Tunable, "a gain");
    /// assert!(g.has_start() && g.settable_between_steps());
    /// ```
    pub fn float32_parameter(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f32,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::float32(unit, Some(start));
        Self::parameter_of(vr, name, kind, variability, description)
    }

    /// A discrete Integer (FMI 3.0 Int32) input.
    ///
    /// ```
    /// use model_description::{ScalarType, Variable};
    /// let n = Variable::integer_input(1, "n", 3, "a count");
    /// assert_eq!(n.fmi2_type(), Some(ScalarType::Integer)); // FMI 3.0: Int32
    /// assert_eq!(n.check_integer(i32::MIN), Ok(()));
    /// ```
    pub fn integer_input(vr: u32, name: &str, start: i32, description: &str) -> Self {
        let kind = Kind::Integer {
            start: Some(start),
            min: None,
            max: None,
        };
        Self::input_of(vr, name, kind, description)
    }

    /// A discrete Integer (FMI 3.0 Int32) output, calculated.
    ///
    /// ```
    /// use model_description::{Initial, Variability, Variable};
    /// let n = Variable::integer_output(2, "n", "events so far");
    /// assert_eq!((n.variability, n.initial), (Variability::Discrete, Some(Initial::Calculated)));
    /// ```
    pub fn integer_output(vr: u32, name: &str, description: &str) -> Self {
        let kind = Kind::Integer {
            start: None,
            min: None,
            max: None,
        };
        Self::output_of(vr, name, kind, description)
    }

    /// A discrete Boolean input.
    ///
    /// ```
    /// use model_description::{ScalarType, Variable};
    /// let on = Variable::boolean_input(1, "on", true, "the switch");
    /// assert_eq!(on.scalar_type(), ScalarType::Boolean);
    /// assert!(on.settable_between_steps());
    /// ```
    pub fn boolean_input(vr: u32, name: &str, start: bool, description: &str) -> Self {
        Self::input_of(vr, name, Kind::Boolean { start: Some(start) }, description)
    }

    /// A discrete Boolean output, calculated.
    ///
    /// ```
    /// use model_description::{Causality, Variable};
    /// let done = Variable::boolean_output(2, "done", "the run has ended");
    /// assert_eq!((done.causality, done.has_start()), (Causality::Output, false));
    /// ```
    pub fn boolean_output(vr: u32, name: &str, description: &str) -> Self {
        Self::output_of(vr, name, Kind::Boolean { start: None }, description)
    }

    int_constructors! {
        Int8, i8, int8_input, int8_output, int8_parameter;
        UInt8, u8, uint8_input, uint8_output, uint8_parameter;
        Int16, i16, int16_input, int16_output, int16_parameter;
        UInt16, u16, uint16_input, uint16_output, uint16_parameter;
        UInt32, u32, uint32_input, uint32_output, uint32_parameter;
        Int64, i64, int64_input, int64_output, int64_parameter;
        UInt64, u64, uint64_input, uint64_output, uint64_parameter;
    }

    /// A discrete String input (FMI 2.0 and 3.0).
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let label = Variable::string_input(1, "label", "rotor", "a name");
    /// let md = ModelDescription { variables: vec![label], ..Default::default() };
    /// assert!(md.to_xml().contains(r#"<String start="rotor"/>"#));
    /// ```
    pub fn string_input(vr: u32, name: &str, start: &str, description: &str) -> Self {
        let kind = Kind::String {
            start: Some(start.to_owned()),
        };
        Self::input_of(vr, name, kind, description)
    }

    /// A discrete String output, calculated.
    ///
    /// ```
    /// use model_description::{ScalarType, Variable};
    /// assert_eq!(Variable::string_output(2, "phase", "what runs").fmi2_type(), Some(ScalarType::String));
    /// ```
    pub fn string_output(vr: u32, name: &str, description: &str) -> Self {
        Self::output_of(vr, name, Kind::String { start: None }, description)
    }

    /// A String parameter (initial = exact).
    ///
    /// ```
    /// use model_description::{Variability, Variable};
    /// let file = Variable::string_parameter(3, "file", "table.csv", Variability::Fixed, "the table");
    /// assert!(file.settable_during_initialization() && !file.settable_between_steps());
    /// ```
    pub fn string_parameter(
        vr: u32,
        name: &str,
        start: &str,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::String {
            start: Some(start.to_owned()),
        };
        Self::parameter_of(vr, name, kind, variability, description)
    }

    fn binary_kind(start: Option<&[u8]>) -> Kind {
        Kind::Binary {
            start: start.map(<[u8]>::to_vec),
            mime_type: "application/octet-stream",
            max_size: None,
        }
    }

    /// A discrete Binary input (FMI 3.0 only), MIME type
    /// `application/octet-stream`.
    ///
    /// ```
    /// use model_description::{ValueType, Variable};
    /// let frame = Variable::binary_input(1, "frame", b"\x01\x02", "a message").max_size(4);
    /// assert_eq!((frame.value_type(), frame.fmi2_type()), (ValueType::Binary, None)); // FMI 3.0 only
    /// assert_eq!(frame.check_binary(4), Ok(()));
    /// assert_eq!(frame.check_binary(5).unwrap_err(), "frame refused: 5 bytes, more than its maxSize 4");
    /// ```
    pub fn binary_input(vr: u32, name: &str, start: &[u8], description: &str) -> Self {
        Self::input_of(vr, name, Self::binary_kind(Some(start)), description)
    }

    /// A discrete Binary output, calculated (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{ValueType, Variable};
    /// assert_eq!(Variable::binary_output(2, "frame", "a message").value_type(), ValueType::Binary);
    /// ```
    pub fn binary_output(vr: u32, name: &str, description: &str) -> Self {
        Self::output_of(vr, name, Self::binary_kind(None), description)
    }

    /// A Binary parameter (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{Variability, Variable};
    /// let key = Variable::binary_parameter(3, "key", &[1, 2], Variability::Fixed, "a key").max_size(2);
    /// assert!(key.check_binary(3).is_err());
    /// ```
    pub fn binary_parameter(
        vr: u32,
        name: &str,
        start: &[u8],
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Self::binary_kind(Some(start));
        Self::parameter_of(vr, name, kind, variability, description)
    }

    /// A structural parameter (FMI 3.0 only): a fixed UInt64 that an
    /// array's [`Dimension::Parameter`] names as its size. This layer has
    /// no Configuration Mode, so the size is its start value.
    ///
    /// ```
    /// use model_description::{Causality, Variable};
    /// let n = Variable::structural_parameter(1, "n", 3, "the size of x");
    /// assert_eq!(n.causality, Causality::StructuralParameter);
    /// assert!(!n.settable_before_initialization()); // no Configuration Mode
    /// assert_eq!(n.fmi2_type(), None);
    /// ```
    pub fn structural_parameter(vr: u32, name: &str, start: u64, description: &str) -> Self {
        let kind = Kind::int(IntType::UInt64, Some(start.into()));
        let mut v = Self::parameter_of(vr, name, kind, Variability::Fixed, description);
        v.causality = Causality::StructuralParameter;
        v
    }

    /// Makes the variable an array of these dimensions (FMI 3.0 only).
    ///
    /// ```
    /// use model_description::{Dimension, Kind, ModelDescription, Variable};
    /// let a = Variable::input_of(1, "a", Kind::real("1", Some(0.0)), "a matrix")
    ///     .dimensions(&[Dimension::Fixed(2), Dimension::Fixed(3)]);
    /// let md = ModelDescription { variables: vec![a.clone()], ..Default::default() };
    /// assert_eq!((a.element_count(&md), a.fmi2_type()), (6, None)); // FMI 2.0 has no arrays
    /// ```
    pub fn dimensions(mut self, dimensions: &[Dimension]) -> Self {
        self.dimensions = dimensions.to_vec();
        self
    }

    /// The start values of an array's elements, in row-major order (instead
    /// of the kind's start for every element).
    ///
    /// ```
    /// use model_description::{Dimension, Elements, Kind, ModelDescription, Variable};
    /// let u = Variable::input_of(1, "u", Kind::int(model_description::IntType::Int16, Some(0)), "two levels")
    ///     .dimensions(&[Dimension::Fixed(2)])
    ///     .start_elements(Elements::Int16(vec![-1, 1]));
    /// let md = ModelDescription { variables: vec![u.clone()], ..Default::default() };
    /// assert_eq!(u.initial_elements(&md), Elements::Int16(vec![-1, 1]));
    /// ```
    pub fn start_elements(mut self, elements: Elements) -> Self {
        self.start_elements = Some(elements);
        self
    }

    /// Sets a Binary's `maxSize`: longer values are refused.
    ///
    /// ```
    /// use model_description::Variable;
    /// let frame = Variable::binary_input(1, "frame", b"", "a message").max_size(8);
    /// assert!(frame.check_binary(8).is_ok() && frame.check_binary(9).is_err());
    /// ```
    pub fn max_size(mut self, bytes: usize) -> Self {
        if let Kind::Binary { max_size, .. } = &mut self.kind {
            *max_size = Some(bytes);
        }
        self
    }

    /// Sets the inclusive limits of an Integer or of an FMI 3.0 integer.
    ///
    /// ```
    /// use model_description::{IntType, Kind, Variable};
    /// let level = Variable::input_of(1, "level", Kind::int(IntType::Int16, Some(0)), "a level")
    ///     .int_range(Some(-10), Some(10));
    /// assert_eq!(level.check_int(-10), Ok(()));
    /// assert!(level.check_int(11).unwrap_err().contains("outside its range [-10, 10]"));
    /// ```
    pub fn int_range(mut self, lo: Option<i128>, hi: Option<i128>) -> Self {
        match &mut self.kind {
            Kind::Int { min, max, .. } => (*min, *max) = (lo, hi),
            Kind::Integer { min, max, .. } => {
                *min = lo.and_then(|x| i32::try_from(x).ok());
                *max = hi.and_then(|x| i32::try_from(x).ok());
            }
            _ => {}
        }
        self
    }

    /// The value type: the FMI 3.0 element name.
    ///
    /// ```
    /// use model_description::{ValueType, Variable};
    /// assert_eq!(Variable::integer_input(1, "n", 0, "a count").value_type(), ValueType::Int32);
    /// ```
    pub fn value_type(&self) -> ValueType {
        match &self.kind {
            Kind::Real { .. } => ValueType::Float64,
            Kind::Float32 { .. } => ValueType::Float32,
            Kind::Integer { .. } => ValueType::Int32,
            Kind::Int { ty, .. } => ty.value_type(),
            Kind::Boolean { .. } => ValueType::Boolean,
            Kind::String { .. } => ValueType::String,
            Kind::Binary { .. } => ValueType::Binary,
            Kind::Enumeration { .. } => ValueType::Enumeration,
        }
    }

    /// The FMI 2.0 type; `None` for a variable FMI 2.0 cannot express (an
    /// FMI 3.0 type, an array, a structural parameter), which the FMI 2.0
    /// XML leaves out.
    ///
    /// ```
    /// use model_description::{ScalarType, Variable};
    /// assert_eq!(Variable::real_output(1, "y", "1", "y").fmi2_type(), Some(ScalarType::Real));
    /// assert_eq!(Variable::structural_parameter(2, "n", 2, "a size").fmi2_type(), None);
    /// ```
    pub fn fmi2_type(&self) -> Option<ScalarType> {
        if !self.dimensions.is_empty() || self.causality == Causality::StructuralParameter {
            return None;
        }
        match self.kind {
            Kind::Real { .. } => Some(ScalarType::Real),
            Kind::Boolean { .. } => Some(ScalarType::Boolean),
            Kind::Integer { .. } | Kind::Enumeration { .. } => Some(ScalarType::Integer),
            Kind::String { .. } => Some(ScalarType::String),
            _ => None,
        }
    }

    /// The number of elements (FMI 3.0 nValues of this variable): 1 for a
    /// scalar, the product of the dimensions for an array, a structural
    /// parameter counting with its start value (0 if `md` has none).
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let u = Variable::real_input(1, "u", "1", 0.0, "a scalar");
    /// assert_eq!(u.element_count(&ModelDescription::default()), 1);
    /// ```
    pub fn element_count(&self, md: &ModelDescription) -> usize {
        self.dimensions
            .iter()
            .map(|d| match *d {
                Dimension::Fixed(n) => usize::try_from(n).unwrap_or(usize::MAX),
                Dimension::Parameter(vr) => match md.variable(vr).map(|p| &p.kind) {
                    Some(Kind::Int { start: Some(s), .. }) => usize::try_from(*s).unwrap_or(0),
                    _ => 0,
                },
            })
            .product()
    }

    /// The values the variable starts with, one per element.
    ///
    /// ```
    /// use model_description::{Elements, ModelDescription, Variable};
    /// let u = Variable::real_input(1, "u", "1", 0.25, "a scalar");
    /// assert_eq!(u.initial_elements(&ModelDescription::default()), Elements::Float64(vec![0.25]));
    /// ```
    pub fn initial_elements(&self, md: &ModelDescription) -> Elements {
        match &self.start_elements {
            Some(e) => e.clone(),
            None => Elements::filled(&self.kind, self.element_count(md)),
        }
    }

    /// Whether the table gives a start value.
    ///
    /// ```
    /// use model_description::Variable;
    /// assert!(Variable::real_input(1, "u", "1", 0.0, "an input").has_start());
    /// assert!(!Variable::real_output(2, "y", "1", "an output").has_start());
    /// ```
    pub fn has_start(&self) -> bool {
        self.start_elements.is_some()
            || match &self.kind {
                Kind::Real { start, .. } => start.is_some(),
                Kind::Float32 { start, .. } => start.is_some(),
                Kind::Boolean { start } => start.is_some(),
                Kind::Integer { start, .. } | Kind::Enumeration { start, .. } => start.is_some(),
                Kind::Int { start, .. } => start.is_some(),
                Kind::String { start } => start.is_some(),
                Kind::Binary { start, .. } => start.is_some(),
            }
    }

    /// Whether a Float32 `value` is finite and within min/max.
    ///
    /// ```
    /// use model_description::Variable;
    /// let x = Variable::float32_input(1, "x", "1", 0.0, "a level");
    /// assert_eq!(x.check_float32(f32::INFINITY).unwrap_err(), "x = inf refused: not a finite number");
    /// ```
    pub fn check_float32(&self, value: f32) -> Result<(), String> {
        match self.kind {
            Kind::Float32 { min, max, .. } => self.check_number(
                Number::Float(value.into()),
                min.map(f64::from).map(Number::Float),
                max.map(f64::from).map(Number::Float),
            ),
            _ => Err(format!("{} is not a Float32", self.name)),
        }
    }

    /// Whether an integer `value` is within its type's range and min/max
    /// (FMI 3.0 integers, and the Integer/Int32 and enumerations).
    ///
    /// ```
    /// use model_description::Variable;
    /// let n = Variable::integer_input(1, "n", 0, "a count");
    /// assert!(n.check_int(i32::MAX as i128).is_ok());
    /// assert!(n.check_int(i32::MAX as i128 + 1).is_err()); // beyond Int32
    /// ```
    pub fn check_int(&self, value: i128) -> Result<(), String> {
        match self.kind {
            Kind::Int { ty, min, max, .. } => {
                let (lo, hi) = ty.range();
                if value < lo || value > hi {
                    return Err(format!(
                        "{} = {value} refused: not a value of its type {} [{lo}, {hi}]",
                        self.name,
                        ty.name()
                    ));
                }
                self.check_number(
                    Number::Int(value),
                    min.map(Number::Int),
                    max.map(Number::Int),
                )
            }
            _ => match i32::try_from(value) {
                Ok(x) => self.check_integer(x),
                Err(_) => Err(format!(
                    "{} = {value} refused: not a value of its type {}",
                    self.name,
                    self.value_type()
                )),
            },
        }
    }

    /// Whether a Binary value of `len` bytes fits its `maxSize`.
    ///
    /// ```
    /// use model_description::Variable;
    /// let frame = Variable::binary_input(1, "frame", b"", "any length"); // no maxSize
    /// assert_eq!(frame.check_binary(1 << 20), Ok(()));
    /// ```
    pub fn check_binary(&self, len: usize) -> Result<(), String> {
        match self.kind {
            Kind::Binary {
                max_size: Some(m), ..
            } if len > m => Err(format!(
                "{} refused: {len} bytes, more than its maxSize {m}",
                self.name
            )),
            _ => Ok(()),
        }
    }

    fn check_number(
        &self,
        value: Number,
        lo: Option<Number>,
        hi: Option<Number>,
    ) -> Result<(), String> {
        let text = |n: Number| match n {
            Number::Float(x) => x.to_string(),
            Number::Int(x) => x.to_string(),
        };
        let less = |a: Number, b: Number| match (a, b) {
            (Number::Float(a), Number::Float(b)) => a < b,
            (Number::Int(a), Number::Int(b)) => a < b,
            _ => false,
        };
        if let Number::Float(x) = value
            && !x.is_finite()
        {
            return Err(format!("{} = {x} refused: not a finite number", self.name));
        }
        if lo.is_some_and(|lo| less(value, lo)) || hi.is_some_and(|hi| less(hi, value)) {
            let bound = |b: Option<Number>| b.map_or_else(|| "unbounded".to_owned(), text);
            return Err(format!(
                "{} = {} refused: outside its range [{}, {}]",
                self.name,
                text(value),
                bound(lo),
                bound(hi)
            ));
        }
        Ok(())
    }

    /// Whether every one of `elements` is a value this variable may take
    /// (range, finiteness, enumeration items, maxSize).
    ///
    /// ```
    /// use model_description::{Dimension, Elements, Kind, Variable};
    /// let u = Variable::input_of(1, "u", Kind::real("1", Some(0.0)), "two inputs")
    ///     .range(Some(-1.0), Some(1.0))
    ///     .dimensions(&[Dimension::Fixed(2)]);
    /// assert_eq!(u.check_elements(&Elements::Float64(vec![0.5, -1.0])), Ok(()));
    /// assert!(u.check_elements(&Elements::Float64(vec![0.5, f64::INFINITY])).is_err());
    /// ```
    pub fn check_elements(&self, elements: &Elements) -> Result<(), String> {
        (0..elements.len()).try_for_each(|i| self.check_element(elements, i))
    }

    /// Element `i` of `elements` checked as a value of this variable.
    fn check_element(&self, elements: &Elements, i: usize) -> Result<(), String> {
        match (elements.number(i), &self.kind) {
            (Some(Number::Float(x)), Kind::Real { .. }) => self.check_real(x),
            (Some(Number::Float(x)), _) => self.check_float32(x as f32),
            (Some(Number::Int(x)), _) => self.check_int(x),
            (None, _) => match elements {
                Elements::Binary(b) => self.check_binary(b[i].len()),
                _ => Ok(()),
            },
        }
    }

    /// The FMI 3.0 rules the standard adds for the types and arrays of this
    /// module: start values within the limits, structural parameters of the
    /// right type, dimensions that name one, array start lists of the right
    /// type and length, array states and their derivatives of the same
    /// dimensions; the toolkit's limits (no array event indicator or
    /// enumeration).
    pub(crate) fn validate_fmi3(&self, md: &ModelDescription) -> Result<(), String> {
        let name = &self.name;
        if self.causality == Causality::StructuralParameter {
            let uint64 = matches!(
                self.kind,
                Kind::Int {
                    ty: IntType::UInt64,
                    ..
                }
            );
            if !uint64
                || !self.dimensions.is_empty()
                || !matches!(self.variability, Variability::Fixed | Variability::Tunable)
            {
                return Err(format!(
                    "the structural parameter {name} must be a scalar fixed or tunable UInt64"
                ));
            }
        }
        if !self.kind.is_float() && self.variability == Variability::Continuous {
            return Err(format!(
                "{name} is a {}, which cannot be continuous (FMI 3.0 2.4.7.4)",
                self.value_type()
            ));
        }
        for d in &self.dimensions {
            if let Dimension::Parameter(vr) = *d {
                let ok = md.variable(vr).is_some_and(|p| {
                    p.causality == Causality::StructuralParameter
                        || (p.variability == Variability::Constant
                            && p.value_type() == ValueType::UInt64)
                });
                if !ok {
                    return Err(format!(
                        "{name}: dimension vr {vr} is neither a structural parameter nor a UInt64 constant"
                    ));
                }
            }
        }
        let array = !self.dimensions.is_empty();
        if array && (self.event_indicator || matches!(self.kind, Kind::Enumeration { .. })) {
            return Err(format!(
                "{name}: an array cannot be an event indicator or enumeration here"
            ));
        }
        if let Some(state) = self.derivative_of.and_then(|s| md.variable(s)) {
            // A state and its derivative have one element per element
            // (FMI 3.0 2.4.7.4: derivative of an array state).
            if state.dimensions != self.dimensions {
                return Err(format!(
                    "{name} has dimensions {:?}, its state {} {:?}",
                    self.dimensions, state.name, state.dimensions
                ));
            }
        }
        let checked = match &self.start_elements {
            Some(_) if !array => {
                return Err(format!("{name} has start elements but no dimensions"));
            }
            Some(e) => {
                let (want, got) = (self.element_count(md), e.len());
                let storage = Elements::filled(&self.kind, 0).value_type();
                if e.value_type() != storage || want != got {
                    return Err(format!(
                        "{name}: {got} start elements of type {}, but it has {want} of type {storage}",
                        e.value_type()
                    ));
                }
                e.clone()
            }
            None if self.has_start() => Elements::filled(&self.kind, 1),
            None => return Ok(()),
        };
        (0..checked.len()).try_for_each(|i| {
            self.check_element(&checked, i)
                .map_err(|e| format!("start value: {e}"))
        })
    }
}
