//! One scalar variable of the table: causality, variability, type, limits,
//! dependencies, and the rules for when it may be set.

/// The `causality` attribute (FMI 2.0 section 2.2.7, FMI 3.0 section
/// 2.4.7.4): what the variable is to the outside.
///
/// ```
/// use model_description::{Causality, Variable};
///
/// let u = Variable::real_input(1, "u", "1", 0.0, "the input");
/// assert_eq!(u.causality, Causality::Input);
/// assert_eq!(Variable::independent_time(0).causality, Causality::Independent);
/// assert_eq!(Variable::continuous_state(2, "x", "1", "a state").causality, Causality::Local);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// `parameter`: set by the importer before (and, if tunable, during)
    /// the simulation; needs a start value.
    Parameter,
    /// `calculatedParameter`: computed by the FMU from parameters, fixed
    /// or tunable like them.
    CalculatedParameter,
    /// `input`: set by the importer, typically from another model's
    /// output; needs a start value.
    Input,
    /// `output`: computed by the FMU, for the importer to read and pass on.
    Output,
    /// `local`: internal, readable for inspection (continuous states are
    /// locals).
    Local,
    /// `independent`: the independent variable, time; at most one
    /// (FMI 3.0 requires exactly one).
    Independent,
    /// FMI 3.0 `structuralParameter`: a UInt64 that sizes arrays
    /// ([`Variable::structural_parameter`]); FMI 2.0 has none.
    StructuralParameter,
}

/// The `variability` attribute (FMI 2.0 section 2.2.7, FMI 3.0 section
/// 2.4.7.4): when the value may change. A tunable parameter may be set
/// between steps, a fixed one only before initialization ends:
///
/// ```
/// use model_description::{Variability, Variable};
///
/// let k = Variable::real_parameter(1, "k", "1", 2.0, Variability::Tunable, "the gain");
/// let m = Variable::real_parameter(2, "m", "kg", 1.0, Variability::Fixed, "the mass");
/// assert!(k.settable_between_steps() && !m.settable_between_steps());
/// assert!(m.settable_before_initialization() && m.settable_during_initialization());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// `constant`: never changes (its start value is the value).
    Constant,
    /// `fixed`: set before initialization only, constant afterwards.
    Fixed,
    /// `tunable`: constant between events (Model Exchange) or between
    /// communication points (Co-Simulation), where the importer may change
    /// it.
    Tunable,
    /// `discrete`: changes only at events or communication points.
    Discrete,
    /// `continuous`: may change at any time; Real variables only.
    Continuous,
}

/// The `initial` attribute (FMI 2.0 section 2.2.7, FMI 3.0 section
/// 2.4.7.4): how the value at initialization is found.
///
/// ```
/// use model_description::{Initial, Kind, Variable};
///
/// let y = Variable::real_output(1, "y", "1", "computed");
/// assert_eq!(y.initial, Some(Initial::Calculated));
/// // A state that is an output: the importer may set its start value.
/// let x = y.exact(Kind::real("1", Some(1.0)));
/// assert_eq!((x.initial, x.has_start()), (Some(Initial::Exact), true));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// `exact`: initialized with the start value.
    Exact,
    /// `approx`: the start value is a guess for an iteration of the FMU.
    Approx,
    /// `calculated`: computed during initialization from other variables
    /// (no start value).
    Calculated,
}

/// The type of a variable and its type-specific attributes (FMI 2.0
/// section 2.2.7, FMI 3.0 section 2.4.7.5). `start`, `min` and `max` are
/// `None` where the XML attribute is left out.
///
/// ```
/// use model_description::{Kind, ScalarType, Variable};
///
/// let p = Variable::output(1, "p", Kind::Boolean { start: None }, "the switch is on");
/// assert_eq!(p.scalar_type(), ScalarType::Boolean);
/// let r = Variable::input(2, "r", Kind::real("m", Some(0.1)), "the radius").range(Some(0.0), None);
/// assert_eq!(r.kind, Kind::Real { unit: "m", start: Some(0.1), min: Some(0.0), max: None });
/// assert_eq!(r.limits(), (Some(0.0), None));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// FMI 2.0 `<Real>`, FMI 3.0 `<Float64>`.
    Real {
        /// Name of a unit from [`ModelDescription::units`](crate::ModelDescription::units).
        unit: &'static str,
        /// The `start` attribute.
        start: Option<f64>,
        /// The `min` attribute: smaller values are refused.
        min: Option<f64>,
        /// The `max` attribute: larger values are refused.
        max: Option<f64>,
    },
    /// `<Boolean>` (FMI 2.0 `fmi2Boolean`, FMI 3.0 `fmi3Boolean`).
    Boolean {
        /// The `start` attribute.
        start: Option<bool>,
    },
    /// FMI 2.0 `<Integer>`, FMI 3.0 `<Int32>`.
    Integer {
        /// The `start` attribute.
        start: Option<i32>,
        /// The `min` attribute (inclusive).
        min: Option<i32>,
        /// The `max` attribute (inclusive).
        max: Option<i32>,
    },
    /// An enumeration: FMI 2.0 `<Enumeration>` read and written with
    /// fmi2Get/SetInteger, its type a `<SimpleType>` of `<TypeDefinitions>`;
    /// FMI 3.0 `<Enumeration>` read and written with fmi3Get/SetInt64, its
    /// type an `<EnumerationType>`.
    Enumeration {
        /// The type's `name`, which the variable's `declaredType` refers to;
        /// variables of the same type must list the same items.
        type_name: &'static str,
        /// The type's `<Item>`s.
        items: &'static [EnumItem],
        /// The `start` attribute: the value of one of the items.
        start: Option<i32>,
    },
    /// FMI 3.0 `<Float32>` (FMI 2.0 has no such type).
    Float32 {
        /// Name of a unit from [`ModelDescription::units`](crate::ModelDescription::units).
        unit: &'static str,
        /// The `start` attribute.
        start: Option<f32>,
        /// The `min` attribute.
        min: Option<f32>,
        /// The `max` attribute.
        max: Option<f32>,
    },
    /// FMI 3.0 `<Int8>`, `<UInt8>`, `<Int16>`, `<UInt16>`, `<UInt32>`,
    /// `<Int64>`, `<UInt64>` (FMI 2.0 has none); values widened to i128.
    Int {
        /// Which of them.
        ty: crate::IntType,
        /// The `start` attribute.
        start: Option<i128>,
        /// The `min` attribute (inclusive).
        min: Option<i128>,
        /// The `max` attribute (inclusive).
        max: Option<i128>,
    },
    /// `<String>`: FMI 2.0 `start` attribute, FMI 3.0 `<Start value>`.
    String {
        /// The start value.
        start: Option<String>,
    },
    /// FMI 3.0 `<Binary>` (FMI 2.0 has none): bytes, start written in hex.
    Binary {
        /// The start value.
        start: Option<Vec<u8>>,
        /// The `mimeType` attribute.
        mime_type: &'static str,
        /// The `maxSize` attribute: longer values are refused.
        max_size: Option<usize>,
    },
}

impl Kind {
    /// A Real without limits.
    ///
    /// ```
    /// use model_description::Kind;
    /// let k = Kind::real("N", Some(1.0));
    /// assert_eq!(k, Kind::Real { unit: "N", start: Some(1.0), min: None, max: None });
    /// ```
    pub fn real(unit: &'static str, start: Option<f64>) -> Self {
        Kind::Real {
            unit,
            start,
            min: None,
            max: None,
        }
    }
}

/// One `<Item>` of an enumeration type (FMI 2.0 section 2.2.3, FMI 3.0
/// section 2.4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
///
/// ```
/// use model_description::{EnumItem, Variability, Variable};
///
/// const SHAPES: &[EnumItem] = &[
///     EnumItem { name: "plain", value: 1, description: "a plain journal" },
///     EnumItem { name: "grooved", value: 2, description: "with grooves" },
/// ];
/// let shape = Variable::enumeration_parameter(1, "shape", "Shape", SHAPES, 1, Variability::Fixed, "the bearing");
/// assert_eq!(shape.item_name(2), Some("grooved"));
/// assert_eq!(shape.check_integer(3).unwrap_err(), "shape = 3 refused: not an item of Shape (1 = plain, 2 = grooved)");
/// ```
pub struct EnumItem {
    /// The item's `name`.
    pub name: &'static str,
    /// The item's `value`, what fmi2Get/SetInteger carry.
    pub value: i32,
    /// The item's `description`.
    pub description: &'static str,
}

/// The FMI 2.0 scalar types (which fmi2Get/Set function family a variable
/// is accessed with), for messages and type checks.
///
/// ```
/// use model_description::{ScalarType, Variable};
///
/// let name = Variable::string_input(1, "name", "rotor", "a label");
/// assert_eq!(name.fmi2_type(), Some(ScalarType::String));
/// assert_eq!(ScalarType::Integer.to_string(), "Integer");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    /// fmi2GetReal/fmi2SetReal.
    Real,
    /// fmi2GetInteger/fmi2SetInteger, also for enumerations.
    Integer,
    /// fmi2GetBoolean/fmi2SetBoolean.
    Boolean,
    /// fmi2GetString/fmi2SetString ([`Kind::String`]).
    String,
}

impl std::fmt::Display for ScalarType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        })
    }
}

/// One scalar variable: FMI 2.0 `<ScalarVariable>` (section 2.2.7), FMI
/// 3.0 `<Float64>`, `<Int32>`, `<Boolean>` or `<Enumeration>` (section
/// 2.4.7). Build it with a constructor ([`Variable::real_input`], ...) and
/// the builder methods ([`Variable::range`], [`Variable::depends_on`], ...).
///
/// ```
/// use model_description::{Causality, Initial, Variable};
/// let force = Variable::real_output(3, "force", "N", "Bearing force")
///     .range(Some(-1e4), Some(1e4))
///     .depends_on(&[2]);
/// assert_eq!(force.causality, Causality::Output);
/// assert_eq!(force.initial, Some(Initial::Calculated));
/// assert!(force.check_real(2e4).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `name`: unique in the FMU; the files use the `structured` naming
    /// convention (`a.b`, `a[1]`).
    pub name: String,
    /// `valueReference`: the handle of the C calls, unique in the FMU.
    pub value_reference: u32,
    /// `description`: what the variable means (required by
    /// [`ModelDescription::validate`](crate::ModelDescription::validate)).
    pub description: String,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`; `None` leaves the attribute out (the standard's default
    /// for the causality and variability applies).
    pub initial: Option<Initial>,
    /// The type and its type-specific attributes.
    pub kind: Kind,
    /// For outputs: value references of the inputs this output depends on
    /// directly (within a communication point). Empty: none.
    pub depends_on: Vec<u32>,
    /// For outputs with initial = calculated: value references of the inputs
    /// and exact parameters the value at initialization depends on.
    pub initial_depends_on: Vec<u32>,
    /// For a state derivative (Model Exchange): the value reference of the
    /// continuous state it is the derivative of.
    pub derivative_of: Option<u32>,
    /// An event indicator of Model Exchange: the FMU's fmi2GetEventIndicators
    /// (fmi3GetEventIndicators) returns its value, in the order of the table.
    pub event_indicator: bool,
    /// FMI 3.0 `<Dimension>`s: empty for a scalar, else an array of their
    /// product of elements (FMI 2.0 leaves arrays out).
    pub dimensions: Vec<crate::Dimension>,
    /// The start values of an array's elements in row-major order; `None`:
    /// every element starts with the kind's start.
    pub start_elements: Option<crate::Elements>,
}

impl Variable {
    fn new(
        vr: u32,
        name: &str,
        description: &str,
        causality: Causality,
        variability: Variability,
        kind: Kind,
    ) -> Self {
        Self {
            name: name.to_owned(),
            value_reference: vr,
            description: description.to_owned(),
            causality,
            variability,
            initial: None,
            kind,
            depends_on: Vec::new(),
            initial_depends_on: Vec::new(),
            derivative_of: None,
            event_indicator: false,
            dimensions: Vec::new(),
            start_elements: None,
        }
    }

    /// The independent variable, time in seconds (FMI 3.0 requires exactly
    /// one; FMI 2.0 allows it). Reading it returns the instance's time.
    ///
    /// ```
    /// use model_description::{Causality, Variable};
    /// let t = Variable::independent_time(0);
    /// assert_eq!((t.name.as_str(), t.causality, t.unit()), ("time", Causality::Independent, Some("s")));
    /// ```
    pub fn independent_time(vr: u32) -> Self {
        Self::new(
            vr,
            "time",
            "Simulation time",
            Causality::Independent,
            Variability::Continuous,
            Kind::real("s", None),
        )
    }

    /// An event indicator of Model Exchange (a local Real the FMU computes:
    /// an event when it crosses zero); `depends_on` holds what it depends on.
    ///
    /// ```
    /// use model_description::{units, Capabilities, ModelDescription, Variable};
    ///
    /// let h = Variable::continuous_state(1, "h", "m", "the height");
    /// let z = Variable::event_indicator(3, "z", "m", "h: a bounce where it reaches 0").depends_on(&[1]);
    /// let md = ModelDescription {
    ///     units: vec![units::METRE],
    ///     variables: vec![h, z],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.number_of_event_indicators(), 1);
    /// assert!(md.to_xml().contains(r#"numberOfEventIndicators="1""#));
    /// ```
    pub fn event_indicator(vr: u32, name: &str, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Local,
            Variability::Continuous,
            Kind::real(unit, None),
        );
        v.initial = Some(Initial::Calculated);
        v.event_indicator = true;
        v
    }

    /// A continuous state of Model Exchange: a local Real the FMU computes
    /// at initialization (initial = calculated) and the importer's solver
    /// integrates afterwards.
    ///
    /// ```
    /// use model_description::{Causality, Initial, Variable};
    /// let x = Variable::continuous_state(1, "x", "m", "the position");
    /// assert_eq!((x.causality, x.initial), (Causality::Local, Some(Initial::Calculated)));
    /// ```
    pub fn continuous_state(vr: u32, name: &str, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Local,
            Variability::Continuous,
            Kind::real(unit, None),
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// The time derivative of the continuous state `state_vr` (a local Real
    /// with the `derivative` attribute); `depends_on` holds the states and
    /// inputs it depends on.
    ///
    /// ```
    /// use model_description::{units, Capabilities, ModelDescription, Variable};
    ///
    /// let x = Variable::continuous_state(1, "x", "m", "the position");
    /// let v = Variable::state_derivative(2, "der(x)", "m/s", 1, "the speed").depends_on(&[1]);
    /// assert!(x.is_state_of(&v));
    /// let md = ModelDescription {
    ///     units: vec![units::METRE, units::METRE_PER_SECOND],
    ///     variables: vec![x, v],
    ///     capabilities: Capabilities { model_exchange: true, ..Default::default() },
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.validate(), Ok(()));
    /// assert!(md.to_xml().contains(r#"<Real unit="m/s" derivative="1"/>"#)); // 1-based index of x
    /// ```
    pub fn state_derivative(
        vr: u32,
        name: &str,
        unit: &'static str,
        state_vr: u32,
        description: &str,
    ) -> Self {
        let mut v = Self::continuous_state(vr, name, unit, description);
        v.derivative_of = Some(state_vr);
        v
    }

    /// A continuous state (it has a derivative among the variables).
    ///
    /// ```
    /// use model_description::Variable;
    /// let x = Variable::continuous_state(1, "x", "1", "a state");
    /// let dx = Variable::state_derivative(2, "der(x)", "1", 1, "its derivative");
    /// assert!(x.is_state_of(&dx) && !dx.is_state_of(&x));
    /// ```
    pub fn is_state_of(&self, derivative: &Variable) -> bool {
        derivative.derivative_of == Some(self.value_reference)
    }

    /// A continuous Real input, with its start value (required for inputs).
    ///
    /// ```
    /// use model_description::{units, Variable};
    ///
    /// let i = Variable::real_input(1, "i", "A", 0.0, "the coil current").range(Some(-2.0), Some(2.0));
    /// assert_eq!(i.check_real(1.5), Ok(()));
    /// assert_eq!(i.check_real(3.0).unwrap_err(), "i = 3 A refused: outside its range [-2, 2] A");
    /// assert!(i.check_real(f64::NAN).is_err());
    /// # let _ = units::AMPERE;
    /// ```
    pub fn real_input(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f64,
        description: &str,
    ) -> Self {
        let kind = Kind::real(unit, Some(start));
        Self::new(
            vr,
            name,
            description,
            Causality::Input,
            Variability::Continuous,
            kind,
        )
    }

    /// A continuous Real output, calculated by the model.
    ///
    /// ```
    /// use model_description::{Initial, Variable};
    /// let y = Variable::real_output(3, "y", "N", "the force");
    /// assert_eq!((y.initial, y.has_start()), (Some(Initial::Calculated), false));
    /// ```
    pub fn real_output(vr: u32, name: &str, unit: &'static str, description: &str) -> Self {
        let kind = Kind::real(unit, None);
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Output,
            Variability::Continuous,
            kind,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A parameter of any kind, set by the importer (initial = exact).
    fn parameter(
        vr: u32,
        name: &str,
        description: &str,
        variability: Variability,
        kind: Kind,
    ) -> Self {
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Parameter,
            variability,
            kind,
        );
        v.initial = Some(Initial::Exact);
        v
    }

    /// A Real parameter (initial = exact).
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variability, Variable};
    ///
    /// let c = Variable::real_parameter(1, "c", "N", 5.0, Variability::Fixed, "the load");
    /// let md = ModelDescription { units: vec![units::NEWTON], variables: vec![c], ..Default::default() };
    /// assert!(md.to_xml().contains(r#"causality="parameter" variability="fixed" initial="exact">
    ///       <Real unit="N" start="5"/>"#));
    /// ```
    pub fn real_parameter(
        vr: u32,
        name: &str,
        unit: &'static str,
        start: f64,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::real(unit, Some(start));
        Self::parameter(vr, name, description, variability, kind)
    }

    /// A Boolean parameter (initial = exact).
    ///
    /// ```
    /// use model_description::{ModelDescription, Variability, Variable};
    /// let on = Variable::boolean_parameter(1, "on", true, Variability::Fixed, "enabled");
    /// let md = ModelDescription { variables: vec![on], ..Default::default() };
    /// assert!(md.to_xml().contains(r#"<Boolean start="true"/>"#));
    /// ```
    pub fn boolean_parameter(
        vr: u32,
        name: &str,
        start: bool,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Boolean { start: Some(start) };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// An Integer parameter (initial = exact) with inclusive limits.
    ///
    /// ```
    /// use model_description::{Variability, Variable};
    /// let n = Variable::integer_parameter(1, "n", 3, (1, 10), Variability::Fixed, "a count");
    /// assert_eq!(n.check_integer(11).unwrap_err(), "n = 11 refused: outside its range [1, 10]");
    /// ```
    pub fn integer_parameter(
        vr: u32,
        name: &str,
        start: i32,
        (min, max): (i32, i32),
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Integer {
            start: Some(start),
            min: Some(min),
            max: Some(max),
        };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// An enumeration parameter (initial = exact).
    ///
    /// ```
    /// use model_description::{EnumItem, ModelDescription, Variability, Variable};
    /// const ITEMS: &[EnumItem] = &[EnumItem { name: "a", value: 1, description: "first" }];
    /// let e = Variable::enumeration_parameter(1, "e", "Choice", ITEMS, 1, Variability::Fixed, "a choice");
    /// let md = ModelDescription { variables: vec![e], ..Default::default() };
    /// assert!(md.to_xml().contains(r#"<Enumeration declaredType="Choice" start="1"/>"#));
    /// ```
    pub fn enumeration_parameter(
        vr: u32,
        name: &str,
        type_name: &'static str,
        items: &'static [EnumItem],
        start: i32,
        variability: Variability,
        description: &str,
    ) -> Self {
        let kind = Kind::Enumeration {
            type_name,
            items,
            start: Some(start),
        };
        Self::parameter(vr, name, description, variability, kind)
    }

    /// An output of any type, calculated by the model (continuous; use
    /// [`Variable::with_variability`] for a discrete one).
    ///
    /// ```
    /// use model_description::{Kind, Variability, Variable};
    /// let y = Variable::output(1, "y", Kind::real("1", None), "an output");
    /// assert_eq!(y.variability, Variability::Continuous);
    /// ```
    pub fn output(vr: u32, name: &str, kind: Kind, description: &str) -> Self {
        let mut v = Self::new(
            vr,
            name,
            description,
            Causality::Output,
            Variability::Continuous,
            kind,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// An input of any type (its `kind` holds the start value; continuous
    /// unless [`Variable::with_variability`] says otherwise).
    ///
    /// ```
    /// use model_description::{Kind, Variable};
    /// let u = Variable::input(1, "u", Kind::real("1", Some(2.0)), "an input");
    /// assert_eq!(u.kind, Kind::real("1", Some(2.0)));
    /// ```
    pub fn input(vr: u32, name: &str, kind: Kind, description: &str) -> Self {
        Self::new(
            vr,
            name,
            description,
            Causality::Input,
            Variability::Continuous,
            kind,
        )
    }

    /// The same variable with another variability (a discrete input or output).
    ///
    /// ```
    /// use model_description::{Kind, Variability, Variable};
    ///
    /// let n = Variable::output(1, "n", Kind::Integer { start: None, min: None, max: None }, "the count")
    ///     .with_variability(Variability::Discrete);
    /// assert_eq!(n.variability, Variability::Discrete);
    /// ```
    pub fn with_variability(mut self, variability: Variability) -> Self {
        self.variability = variability;
        self
    }

    /// The same variable with initial = exact and its `kind` (holding the
    /// start value): an output whose start the importer may set, as a
    /// state that is also an output.
    ///
    /// ```
    /// use model_description::{Initial, Kind, Variable};
    /// let x = Variable::continuous_state(1, "x", "1", "a state").exact(Kind::real("1", Some(1.0)));
    /// assert_eq!((x.initial, x.settable_before_initialization()), (Some(Initial::Exact), true));
    /// ```
    pub fn exact(mut self, kind: Kind) -> Self {
        self.initial = Some(Initial::Exact);
        self.kind = kind;
        self
    }

    /// Sets the physical limits of a Real or Float32: values outside are refused.
    ///
    /// ```
    /// use model_description::Variable;
    /// let gap = Variable::real_input(1, "gap", "m", 1e-4, "the gap").range(Some(0.0), None);
    /// assert_eq!(gap.limits(), (Some(0.0), None));
    /// assert!(gap.check_real(-1e-6).is_err());
    /// ```
    pub fn range(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        match &mut self.kind {
            Kind::Real { min, max, .. } => (*min, *max) = (lo, hi),
            Kind::Float32 { min, max, .. } => {
                (*min, *max) = (lo.map(|x| x as f32), hi.map(|x| x as f32))
            }
            _ => {}
        }
        self
    }

    /// Declares the inputs (and, for Model Exchange, the continuous states)
    /// an output or a state derivative depends on directly.
    ///
    /// ```
    /// use model_description::{ModelDescription, Variable};
    /// let md = ModelDescription {
    ///     variables: vec![
    ///         Variable::real_input(1, "u", "1", 0.0, "the input"),
    ///         Variable::real_output(2, "y", "1", "depends on u").depends_on(&[1]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert!(md.to_xml().contains(r#"<Unknown index="2" dependencies="1"/>"#));
    /// ```
    pub fn depends_on(mut self, vrs: &[u32]) -> Self {
        self.depends_on = vrs.to_vec();
        self
    }

    /// Declares what an output's initial value depends on.
    ///
    /// ```
    /// use model_description::{units, ModelDescription, Variability, Variable};
    ///
    /// let md = ModelDescription {
    ///     units: vec![units::ONE],
    ///     variables: vec![
    ///         Variable::real_input(1, "u", "1", 0.0, "the input"),
    ///         Variable::real_parameter(2, "k", "1", 2.0, Variability::Fixed, "the gain"),
    ///         Variable::real_output(3, "y", "1", "k u").depends_on(&[1]).initial_depends_on(&[1, 2]),
    ///     ],
    ///     ..Default::default()
    /// };
    /// assert_eq!(md.dependencies(3, false), Some(&[1][..]));
    /// assert_eq!(md.dependencies(3, true), Some(&[1, 2][..]));
    /// assert!(md.to_xml().contains(r#"<InitialUnknowns>
    ///       <Unknown index="3" dependencies="1 2"/>"#));
    /// ```
    pub fn initial_depends_on(mut self, vrs: &[u32]) -> Self {
        self.initial_depends_on = vrs.to_vec();
        self
    }
}
