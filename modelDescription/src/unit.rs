//! `<UnitDefinitions>`: units, their base units and display units.

/// A `<Unit>` of `<UnitDefinitions>` (FMI 2.0 section 2.2.2, FMI 3.0
/// section 2.4.3): its name and its `<BaseUnit>`, the exponents of the SI
/// base units (the seven of the SI and the radian), a factor and an offset:
/// value_SI = factor * value + offset.
///
/// ```
/// use model_description::{units, ModelDescription};
///
/// let md = ModelDescription { units: vec![units::MICROMETRE, units::DEGREE_CELSIUS], ..Default::default() };
/// let xml = md.to_xml();
/// assert!(xml.contains(r#"<Unit name="um">
///       <BaseUnit m="1" factor="0.000001"/>"#));
/// assert!(xml.contains(r#"<BaseUnit K="1" offset="273.15"/>"#));
/// // 20 degC in kelvin:
/// let c = units::DEGREE_CELSIUS;
/// assert_eq!(c.factor * 20.0 + c.offset, 293.15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// The `name` attribute, which a Real variable's `unit` refers to
    /// (for example `"um"`).
    pub name: &'static str,
    /// Exponent of the kilogram (`<BaseUnit kg>`).
    pub kg: i32,
    /// Exponent of the metre (`<BaseUnit m>`).
    pub m: i32,
    /// Exponent of the second (`<BaseUnit s>`).
    pub s: i32,
    /// Exponent of the ampere (`<BaseUnit A>`).
    pub a: i32,
    /// Exponent of the kelvin (`<BaseUnit K>`).
    pub kelvin: i32,
    /// Exponent of the mole (`<BaseUnit mol>`).
    pub mol: i32,
    /// Exponent of the candela (`<BaseUnit cd>`).
    pub cd: i32,
    /// Exponent of the radian (`<BaseUnit rad>`).
    pub rad: i32,
    /// `<BaseUnit factor>`: value_SI = factor * value + offset (1e-6 for um).
    pub factor: f64,
    /// `<BaseUnit offset>` (273.15 for degC).
    pub offset: f64,
    /// Units an importer may show values in (`<DisplayUnit>`).
    pub display_units: &'static [DisplayUnit],
}

/// `<DisplayUnit>`: value_display = factor * value (FMI 2.0 2.2.2, FMI 3.0 2.4.3).
///
/// ```
/// use model_description::{DisplayUnit, ModelDescription, Unit};
///
/// const MILLITESLA: DisplayUnit = DisplayUnit { name: "mT", factor: 1e3 };
/// const TESLA: Unit = Unit::new("T", 1, 0, -2, -1, 1.0).displayed_as(&[MILLITESLA]);
/// let xml = ModelDescription { units: vec![TESLA], ..Default::default() }.to_xml_fmi3();
/// assert!(xml.unwrap_err().contains("independent variable")); // FMI 3.0 needs time
/// let xml = ModelDescription { units: vec![TESLA], ..Default::default() }.to_xml();
/// assert!(xml.contains(r#"<DisplayUnit name="mT" factor="1000"/>"#));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    /// The `name` attribute, shown by the importer (for example `"mm"`).
    pub name: &'static str,
    /// The `factor` attribute: value_display = factor * value.
    pub factor: f64,
}

impl Unit {
    /// A unit without display units: `name`, the exponents of kg, m, s and
    /// A, and the factor to SI; the other exponents 0 and no offset (see
    /// [`with_exponents`](Self::with_exponents), [`with_offset`](Self::with_offset)).
    ///
    /// ```
    /// use model_description::Unit;
    /// // 1 kN = 1e3 kg m s^-2
    /// const KILONEWTON: Unit = Unit::new("kN", 1, 1, -2, 0, 1e3);
    /// assert_eq!((KILONEWTON.kg, KILONEWTON.s, KILONEWTON.factor), (1, -2, 1e3));
    /// ```
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, a: i32, factor: f64) -> Self {
        Self {
            name,
            kg,
            m,
            s,
            a,
            kelvin: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor,
            offset: 0.0,
            display_units: &[],
        }
    }

    /// The same unit with the exponents of K, mol, cd and rad.
    ///
    /// ```
    /// use model_description::Unit;
    /// // W/(m.K) = kg m s^-3 K^-1
    /// const CONDUCTIVITY: Unit = Unit::new("W/(m.K)", 1, 1, -3, 0, 1.0).with_exponents(-1, 0, 0, 0);
    /// assert_eq!(CONDUCTIVITY.kelvin, -1);
    /// ```
    pub const fn with_exponents(mut self, kelvin: i32, mol: i32, cd: i32, rad: i32) -> Self {
        self.kelvin = kelvin;
        self.mol = mol;
        self.cd = cd;
        self.rad = rad;
        self
    }

    /// The same unit with an offset: value_SI = factor * value + offset.
    ///
    /// ```
    /// use model_description::Unit;
    /// // degF: K = 5/9 degF + 255.372...
    /// const FAHRENHEIT: Unit = Unit::new("degF", 0, 0, 0, 0, 5.0 / 9.0)
    ///     .with_exponents(1, 0, 0, 0)
    ///     .with_offset(273.15 - 32.0 * 5.0 / 9.0);
    /// assert!((FAHRENHEIT.factor * 212.0 + FAHRENHEIT.offset - 373.15).abs() < 1e-12);
    /// ```
    pub const fn with_offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }

    /// The unit as the GUID hashes it: the fields of the first version in
    /// their original notation, then K, mol, cd, rad and the offset only
    /// where they are not 0, so that a unit without them hashes as before.
    pub(crate) fn fingerprint(&self) -> String {
        let mut s = format!(
            "Unit {{ name: {:?}, kg: {}, m: {}, s: {}, a: {}, factor: {:?}, display_units: {:?} }}",
            self.name, self.kg, self.m, self.s, self.a, self.factor, self.display_units
        );
        for (symbol, exponent) in [
            ("K", self.kelvin),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ] {
            if exponent != 0 {
                s.push_str(&format!(" {symbol}^{exponent}"));
            }
        }
        if self.offset != 0.0 {
            s.push_str(&format!(" offset {:?}", self.offset));
        }
        s
    }

    /// The same unit, with display units (the paper mixes mm, um and mT).
    ///
    /// ```
    /// use model_description::{DisplayUnit, Unit};
    /// const KILOMETRE: DisplayUnit = DisplayUnit { name: "km", factor: 1e-3 };
    /// const METRE: Unit = Unit::new("m", 0, 1, 0, 0, 1.0).displayed_as(&[KILOMETRE]);
    /// assert_eq!(METRE.display_units[0].name, "km");
    /// ```
    pub const fn displayed_as(mut self, display_units: &'static [DisplayUnit]) -> Self {
        self.display_units = display_units;
        self
    }
}

/// Ready-made SI units; declare any other with [`Unit::new`]. A table
/// declares every unit its Real variables name:
///
/// ```
/// use model_description::{units, ModelDescription, Variable};
///
/// let speed = Variable::real_output(1, "v", "m/s", "the speed");
/// let mut md = ModelDescription { variables: vec![speed], ..Default::default() };
/// assert_eq!(md.validate(), Err("variable v uses undeclared unit m/s".to_string()));
/// md.units.push(units::METRE_PER_SECOND);
/// assert_eq!(md.validate(), Ok(()));
/// ```
pub mod units {
    use super::{DisplayUnit, Unit};
    /// The ampere, `A`.
    pub const AMPERE: Unit = Unit::new("A", 0, 0, 0, 1, 1.0);
    /// The newton, `N` = kg m s^-2.
    pub const NEWTON: Unit = Unit::new("N", 1, 1, -2, 0, 1.0);
    /// The micrometre, `um` = 1e-6 m, displayed also in mm.
    pub const MICROMETRE: Unit = Unit::new("um", 0, 1, 0, 0, 1e-6).displayed_as(&[DisplayUnit {
        name: "mm",
        factor: 1e-3,
    }]);
    /// The second, `s`: the unit of [`Variable::independent_time`](crate::Variable::independent_time).
    pub const SECOND: Unit = Unit::new("s", 0, 0, 1, 0, 1.0);
    /// Dimensionless; Real variables without a physical unit carry it.
    pub const ONE: Unit = Unit::new("1", 0, 0, 0, 0, 1.0);
    /// The metre, `m`.
    pub const METRE: Unit = Unit::new("m", 0, 1, 0, 0, 1.0);
    /// The kilogram, `kg`.
    pub const KILOGRAM: Unit = Unit::new("kg", 1, 0, 0, 0, 1.0);
    /// The metre per second, `m/s`.
    pub const METRE_PER_SECOND: Unit = Unit::new("m/s", 0, 1, -1, 0, 1.0);
    /// The metre per second squared, `m/s2`.
    pub const METRE_PER_SECOND_SQUARED: Unit = Unit::new("m/s2", 0, 1, -2, 0, 1.0);
    /// The pascal, `Pa` = kg m^-1 s^-2.
    pub const PASCAL: Unit = Unit::new("Pa", 1, -1, -2, 0, 1.0);
    /// The volt, `V` = kg m^2 s^-3 A^-1.
    pub const VOLT: Unit = Unit::new("V", 1, 2, -3, -1, 1.0);
    /// The watt, `W` = kg m^2 s^-3.
    pub const WATT: Unit = Unit::new("W", 1, 2, -3, 0, 1.0);
    /// The kelvin, `K`.
    pub const KELVIN: Unit = Unit::new("K", 0, 0, 0, 0, 1.0).with_exponents(1, 0, 0, 0);
    /// The degree Celsius, `degC` = K - 273.15.
    pub const DEGREE_CELSIUS: Unit = Unit::new("degC", 0, 0, 0, 0, 1.0)
        .with_exponents(1, 0, 0, 0)
        .with_offset(273.15);
    /// The radian, `rad`.
    pub const RADIAN: Unit = Unit::new("rad", 0, 0, 0, 0, 1.0).with_exponents(0, 0, 0, 1);
    /// The radian per second, `rad/s`.
    pub const RADIAN_PER_SECOND: Unit =
        Unit::new("rad/s", 0, 0, -1, 0, 1.0).with_exponents(0, 0, 0, 1);
}
