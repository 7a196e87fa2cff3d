//! What a variable's row says about its values: its type, unit and limits,
//! the checks of a value, and when it may be set.

use crate::{Causality, Initial, Kind, ScalarType, Variability, Variable};

impl Variable {
    /// The fmi2Get/Set family the variable is accessed with; for an FMI
    /// 3.0-only type the nearest (Real for Float32, Integer for the
    /// integers, String for Binary): [`Variable::fmi2_type`] tells whether
    /// FMI 2.0 has the variable at all.
    ///
    /// ```
    /// use model_description::{ScalarType, Variable};
    /// assert_eq!(Variable::real_input(1, "u", "1", 0.0, "u").scalar_type(), ScalarType::Real);
    /// ```
    pub fn scalar_type(&self) -> ScalarType {
        match self.kind {
            Kind::Real { .. } | Kind::Float32 { .. } => ScalarType::Real,
            Kind::Boolean { .. } => ScalarType::Boolean,
            Kind::Integer { .. } | Kind::Enumeration { .. } | Kind::Int { .. } => {
                ScalarType::Integer
            }
            Kind::String { .. } | Kind::Binary { .. } => ScalarType::String,
        }
    }

    /// The unit of a Real or Float32; `None` for the other kinds.
    ///
    /// ```
    /// use model_description::Variable;
    /// assert_eq!(Variable::real_input(1, "i", "A", 0.0, "current").unit(), Some("A"));
    /// assert_eq!(Variable::boolean_input(2, "on", false, "switch").unit(), None);
    /// ```
    pub fn unit(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { unit, .. } | Kind::Float32 { unit, .. } => Some(unit),
            _ => None,
        }
    }

    /// `(min, max)` of a Real or Float32; `(None, None)` for the other kinds.
    ///
    /// ```
    /// use model_description::Variable;
    /// let u = Variable::real_input(1, "u", "1", 0.0, "u").range(Some(-1.0), Some(1.0));
    /// assert_eq!(u.limits(), (Some(-1.0), Some(1.0)));
    /// ```
    pub fn limits(&self) -> (Option<f64>, Option<f64>) {
        match self.kind {
            Kind::Real { min, max, .. } => (min, max),
            Kind::Float32 { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
            _ => (None, None),
        }
    }

    /// Whether `value` lies within the variable's min/max; the error text
    /// names the variable, the value and the limits.
    ///
    /// ```
    /// use model_description::Variable;
    /// let u = Variable::real_input(1, "u", "V", 0.0, "u").range(None, Some(10.0));
    /// assert_eq!(u.check_real(12.0).unwrap_err(), "u = 12 V refused: outside its range [unbounded, 10] V");
    /// ```
    pub fn check_real(&self, value: f64) -> Result<(), String> {
        let unit = self.unit().unwrap_or("");
        if !value.is_finite() {
            return Err(format!(
                "{} = {value} refused: not a finite number",
                self.name
            ));
        }
        let (lo, hi) = self.limits();
        let below = lo.is_some_and(|lo| value < lo);
        let above = hi.is_some_and(|hi| value > hi);
        if below || above {
            let fmt = |b: Option<f64>| b.map_or_else(|| "unbounded".to_owned(), |b| format!("{b}"));
            return Err(format!(
                "{} = {value} {unit} refused: outside its range [{}, {}] {unit}",
                self.name,
                fmt(lo),
                fmt(hi)
            ));
        }
        Ok(())
    }

    /// Whether `value` is allowed for an Integer (within min/max) or an
    /// enumeration (one of its items); the error names the variable, the
    /// value and what is allowed.
    ///
    /// ```
    /// use model_description::{Variability, Variable};
    /// let n = Variable::integer_parameter(1, "n", 1, (0, 5), Variability::Fixed, "a count");
    /// assert!(n.check_integer(5).is_ok() && n.check_integer(6).is_err());
    /// ```
    pub fn check_integer(&self, value: i32) -> Result<(), String> {
        match &self.kind {
            Kind::Integer { min, max, .. } => {
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
                    let fmt = |b: Option<i32>| {
                        b.map_or_else(|| "unbounded".to_owned(), |b| b.to_string())
                    };
                    return Err(format!(
                        "{} = {value} refused: outside its range [{}, {}]",
                        self.name,
                        fmt(*min),
                        fmt(*max)
                    ));
                }
                Ok(())
            }
            Kind::Enumeration {
                items, type_name, ..
            } => {
                if items.iter().any(|i| i.value == value) {
                    return Ok(());
                }
                let allowed: Vec<String> = items
                    .iter()
                    .map(|i| format!("{} = {}", i.value, i.name))
                    .collect();
                Err(format!(
                    "{} = {value} refused: not an item of {type_name} ({})",
                    self.name,
                    allowed.join(", ")
                ))
            }
            _ => Err(format!("{} is not an Integer", self.name)),
        }
    }

    /// The name of an enumeration's item `value`.
    ///
    /// ```
    /// use model_description::{EnumItem, Variability, Variable};
    /// const ITEMS: &[EnumItem] = &[EnumItem { name: "low", value: 1, description: "low" }];
    /// let e = Variable::enumeration_parameter(1, "e", "Level", ITEMS, 1, Variability::Fixed, "a level");
    /// assert_eq!((e.item_name(1), e.item_name(2)), (Some("low"), None));
    /// ```
    pub fn item_name(&self, value: i32) -> Option<&'static str> {
        match &self.kind {
            Kind::Enumeration { items, .. } => {
                items.iter().find(|i| i.value == value).map(|i| i.name)
            }
            _ => None,
        }
    }

    /// The FMI 2.0 rules for when fmi2SetXXX may change this variable
    /// (FMI 2.0 sections 3.2.3 and 4.2.4, the state machines): in
    /// Instantiated, before `fmi2EnterInitializationMode`, any non-constant
    /// input or variable with `initial` exact or approx.
    /// A structural parameter is settable in Configuration Mode only, which
    /// this layer does not offer: never.
    ///
    /// ```
    /// use model_description::Variable;
    /// assert!(Variable::real_input(1, "u", "1", 0.0, "u").settable_before_initialization());
    /// assert!(!Variable::real_output(2, "y", "1", "y").settable_before_initialization());
    /// ```
    pub fn settable_before_initialization(&self) -> bool {
        self.variability != Variability::Constant
            && self.causality != Causality::StructuralParameter
            && (self.causality == Causality::Input
                || self.initial.is_some_and(|i| i != Initial::Calculated))
    }

    /// In Initialization Mode: any non-constant input or variable with
    /// `initial` exact.
    ///
    /// ```
    /// use model_description::Variable;
    /// assert!(!Variable::continuous_state(1, "x", "1", "calculated").settable_during_initialization());
    /// ```
    pub fn settable_during_initialization(&self) -> bool {
        self.variability != Variability::Constant
            && self.causality != Causality::StructuralParameter
            && (self.causality == Causality::Input || self.initial == Some(Initial::Exact))
    }

    /// After initialization (between steps, in Event or Continuous-Time
    /// Mode): inputs and tunable parameters.
    ///
    /// ```
    /// use model_description::Variable;
    /// assert!(Variable::real_input(1, "u", "1", 0.0, "u").settable_between_steps());
    /// ```
    pub fn settable_between_steps(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}
