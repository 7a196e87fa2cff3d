//! One declaration per parameter: [`parameters!`](macro@crate::parameters) turns a
//! list of entries into the value-reference constants, the rows of the
//! variable table (so the XML, the dispatch and the range checks) and a
//! typed struct that the model reads once, at initialization.
//!
//! ```
//! use fmu_export::model_description::ModelDescription;
//! use fmu_export::Values;
//!
//! fmu_export::parameters! {
//!     /// What the lag is.
//!     pub struct LagParameters, value references in mod lag_vr {
//!         /// Time constant of the lag
//!         real tau_s: TAU = 10, "tau", unit "s", start 0.5, Fixed, range(1e-6, 1e3),
//!             groups(dynamics);
//!         /// Hold the output
//!         boolean frozen: FROZEN = 11, "frozen", start false, Fixed;
//!     }
//! }
//!
//! let rows = LagParameters::variables();
//! assert_eq!(rows[0].name, "tau");
//! assert_eq!(rows[0].description, "Time constant of the lag");
//! let md = ModelDescription { variables: rows, ..Default::default() };
//! let parameters = LagParameters::read(&Values::from_description(&md));
//! assert_eq!(parameters.tau_s, 0.5);
//! assert_eq!(LagParameters::group("dynamics"), [lag_vr::TAU]);
//! ```
//!
//! Adding a parameter is one entry here and the code that uses its field.
//! An entry may name groups (`groups(equilibrium)`): `group("equilibrium")`
//! lists the value references of a group, for the dependencies the model
//! declares on all of them (the entry is then the one place to say so).

use model_description::{EnumItem, Kind, Variability, Variable};

/// The doc comment of an entry as one line.
#[doc(hidden)]
pub fn description(doc: &str) -> String {
    doc.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The row of a Real parameter.
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn real(
    vr: u32,
    name: &str,
    unit: Option<&'static str>,
    start: f64,
    variability: Variability,
    range: Option<(f64, f64)>,
    min: Option<f64>,
    _items: Option<(&'static str, &'static [EnumItem])>,
    doc: &str,
) -> Variable {
    let v = Variable::real_parameter(
        vr,
        name,
        unit.unwrap_or("1"),
        start,
        variability,
        &description(doc),
    );
    let (lo, hi) = bounds(range, min);
    if lo.is_none() && hi.is_none() {
        v
    } else {
        v.range(lo, hi)
    }
}

/// The declared bounds: `range(lo, hi)` and `min(m)` together keep both
/// (the lower bound is the larger of `lo` and `m`), so no declared limit is lost.
fn bounds<T: PartialOrd + Copy>(range: Option<(T, T)>, min: Option<T>) -> (Option<T>, Option<T>) {
    let (lo, hi) = range.map_or((None, None), |(lo, hi)| (Some(lo), Some(hi)));
    let lo = match (lo, min) {
        (Some(lo), Some(m)) => Some(if m > lo { m } else { lo }),
        (lo, m) => lo.or(m),
    };
    (lo, hi)
}

/// The row of a Boolean parameter.
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn boolean(
    vr: u32,
    name: &str,
    _unit: Option<&'static str>,
    start: bool,
    variability: Variability,
    _range: Option<(bool, bool)>,
    _min: Option<bool>,
    _items: Option<(&'static str, &'static [EnumItem])>,
    doc: &str,
) -> Variable {
    Variable::boolean_parameter(vr, name, start, variability, &description(doc))
}

/// The row of an Integer parameter, with the bounds its entry declares
/// (`range`, `min`, both or none).
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn integer(
    vr: u32,
    name: &str,
    _unit: Option<&'static str>,
    start: i32,
    variability: Variability,
    range: Option<(i32, i32)>,
    min: Option<i32>,
    _items: Option<(&'static str, &'static [EnumItem])>,
    doc: &str,
) -> Variable {
    let mut v = Variable::integer_parameter(
        vr,
        name,
        start,
        (i32::MIN, i32::MAX),
        variability,
        &description(doc),
    );
    if let Kind::Integer {
        min: lo, max: hi, ..
    } = &mut v.kind
    {
        (*lo, *hi) = bounds(range, min);
    }
    v
}

/// The row of an enumeration parameter.
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn enumeration(
    vr: u32,
    name: &str,
    _unit: Option<&'static str>,
    start: i32,
    variability: Variability,
    _range: Option<(i32, i32)>,
    _min: Option<i32>,
    items: Option<(&'static str, &'static [EnumItem])>,
    doc: &str,
) -> Variable {
    let (type_name, items) = items.expect("an enumeration entry names its type and items");
    Variable::enumeration_parameter(
        vr,
        name,
        type_name,
        items,
        start,
        variability,
        &description(doc),
    )
}

/// The Rust type of an entry's kind.
#[doc(hidden)]
#[macro_export]
macro_rules! __parameter_type {
    (real) => {
        f64
    };
    (boolean) => {
        bool
    };
    (integer) => {
        i32
    };
    (enumeration) => {
        i32
    };
}

/// Declares parameters once; see the [module](mod@crate::parameters). Each
/// entry is `kind field: CONSTANT = vr, "name"`, then optionally `unit`,
/// then `start`, the variability, and optionally `range`, `min`, `items`
/// (enumerations) and `groups`; bounds become the row's min and max:
///
/// ```
/// use fmu_export::model_description::EnumItem;
///
/// const MODES: &[EnumItem] = &[
///     EnumItem { name: "off", value: 1, description: "no control" },
///     EnumItem { name: "pid", value: 2, description: "the PID law" },
/// ];
/// fmu_export::parameters! {
///     /// How the controller runs.
///     pub struct Control, value references in mod control_vr {
///         /// The control law
///         enumeration mode: MODE = 20, "mode", start 2, Fixed, items("Mode", MODES);
///         /// Attempts before giving up
///         integer retries: RETRIES = 21, "retries", start 3, Tunable, min(0);
///     }
/// }
///
/// let rows = Control::variables();
/// assert_eq!(rows[0].item_name(2), Some("pid"));
/// assert_eq!(rows[1].check_integer(-1).unwrap_err(), "retries = -1 refused: outside its range [0, unbounded]");
/// ```
#[macro_export]
macro_rules! parameters {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident, value references in mod $vrmod:ident {
            $(
                $(#[doc = $doc:literal])*
                $kind:ident $field:ident : $vrname:ident = $vr:literal, $pname:literal
                    $(, unit $unit:literal)?
                    , start $start:expr
                    , $variability:ident
                    $(, range($lo:expr, $hi:expr))?
                    $(, min($min:expr))?
                    $(, items($type_name:literal, $items:expr))?
                    $(, groups($($group:ident),+))?
                ;
            )*
        }
    ) => {
        /// The value references of the parameters (the contract other tools
        /// script against).
        #[allow(dead_code)]
        $vis mod $vrmod {
            $(pub const $vrname: u32 = $vr;)*
        }

        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        $vis struct $name {
            $($(#[doc = $doc])* pub $field: $crate::__parameter_type!($kind),)*
        }

        impl $name {
            /// The rows of the variable table, in declaration order.
            pub fn variables() -> Vec<$crate::model_description::Variable> {
                vec![$(
                    $crate::parameters::$kind(
                        $vr,
                        $pname,
                        None $(.or(Some($unit)))?,
                        $start,
                        $crate::model_description::Variability::$variability,
                        None $(.or(Some(($lo, $hi))))?,
                        None $(.or(Some($min)))?,
                        None $(.or(Some(($type_name, $items))))?,
                        concat!($($doc, "\n",)*),
                    ),
                )*]
            }

            /// The value references of the parameters whose entries name
            /// `group` in `groups(...)`, in declaration order: what a model
            /// declares once per parameter, such as "moves the initial
            /// equilibrium" for the dependencies of its initial outputs.
            #[allow(dead_code)]
            pub fn group(group: &str) -> Vec<u32> {
                let groups: &[(u32, &[&str])] = &[$(($vr, &[$($(stringify!($group)),+)?])),*];
                groups
                    .iter()
                    .filter(|(_, names)| names.contains(&group))
                    .map(|&(vr, _)| vr)
                    .collect()
            }

            /// The parameters as the instance holds them.
            pub fn read(values: &$crate::Values) -> Self {
                // The value types of `variables!`: one typed read for both.
                Self {
                    $($field: <$crate::__parameter_type!($kind) as $crate::VarType>::get(values, $vr),)*
                }
            }
        }
    };
}
