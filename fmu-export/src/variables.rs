//! One declaration per variable of any kind: [`variables!`](macro@crate::variables)
//! turns a list of entries, each a value-reference constant and the
//! [`Variable`](model_description::Variable) constructor of its row, into
//! the constants (plain `u32` and typed [`Var`]) and the rows of the table
//! in declaration order, so a variable's value reference, its row and the
//! type the model reads it with are written once, in one place.
//!
//! ```
//! use fmu_export::model_description::Variable;
//! use fmu_export::Values;
//!
//! fmu_export::variables! {
//!     /// The rows of a first-order lag y' = (u - y) / tau.
//!     pub fn lag_variables, value references in mod lag_vr {
//!         /// The input u
//!         U = 0 => real_input("u", "1", 0.0, "the input");
//!         /// The output y: it is the state, so it depends on the state only
//!         Y = 1 => continuous_state("y", "1", "the lagged input");
//!         DER_Y = 2 => state_derivative("der(y)", "1/s", Y, "(u - y) / tau").depends_on(&[U, Y]);
//!         TIME = 3 => independent_time();
//!     }
//! }
//!
//! let rows = lag_variables();
//! assert_eq!(rows.len(), 4);
//! assert_eq!(rows[2].derivative_of, Some(lag_vr::Y));
//! assert_eq!(rows[2].depends_on, [lag_vr::U, lag_vr::Y]);
//! // Typed access: the type comes from the constructor, not from the caller.
//! let md = fmu_export::model_description::ModelDescription {
//!     variables: rows,
//!     ..Default::default()
//! };
//! let mut values = Values::from_description(&md);
//! values.set(lag_vr::typed::U, 2.5);
//! let u: f64 = values.get(lag_vr::typed::U);
//! assert_eq!(u, 2.5);
//! ```
//!
//! An entry `.. expression;` splices in rows built elsewhere (a
//! [`parameters!`](macro@crate::parameters) list's `variables()`), where the
//! declaration order of ModelVariables wants them.

use crate::Values;
use std::marker::PhantomData;

/// The value reference of a variable whose value type is `T` (`f64` for a
/// Real, `i32` for an Integer or enumeration, `bool` for a Boolean, `f32`,
/// `i8` ... `u64` for the FMI 3.0 numbers, `String`, `Vec<u8>` for a
/// Binary or a UInt8 array, `Vec<T>` for an array of another type), as
/// [`variables!`](macro@crate::variables) declares it: read and written with
/// [`Values::get`] and [`Values::set`], which need no type in the call.
///
/// ```
/// use fmu_export::model_description::{ModelDescription, Variable};
/// use fmu_export::{Values, Var};
///
/// const COUNT: Var<i32> = Var::new(4);
/// let md = ModelDescription {
///     variables: vec![Variable::integer_output(4, "count", "events so far")],
///     ..Default::default()
/// };
/// let mut values = Values::from_description(&md);
/// values.set(COUNT, 7);
/// assert_eq!(values.get(COUNT), 7);
/// assert_eq!(values.integer(COUNT.vr), 7);
/// ```
#[derive(Debug)]
pub struct Var<T> {
    /// The value reference.
    pub vr: u32,
    value_type: PhantomData<fn() -> T>,
}

impl<T> Clone for Var<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Var<T> {}

impl<T: VarType> Var<T> {
    /// The variable with value reference `vr`. [`variables!`](macro@crate::variables)
    /// makes these from the row's constructor, so type and row agree.
    ///
    /// ```
    /// use fmu_export::Var;
    /// const ON: Var<bool> = Var::new(3);
    /// assert_eq!(ON.vr, 3);
    /// ```
    pub const fn new(vr: u32) -> Self {
        Self {
            vr,
            value_type: PhantomData,
        }
    }
}

/// A value type of the variable table: what a [`Var`] reads and writes.
///
/// ```
/// use fmu_export::model_description::{ModelDescription, Variable};
/// use fmu_export::{Values, Var, VarType};
///
/// /// Swaps the values of two variables of one type, whatever it is.
/// fn swap<T: VarType>(values: &mut Values, a: Var<T>, b: Var<T>) {
///     let (va, vb) = (values.get(a), values.get(b));
///     values.set(a, vb);
///     values.set(b, va);
/// }
/// let md = ModelDescription {
///     variables: vec![
///         Variable::string_input(0, "first", "left", "a text"),
///         Variable::string_input(1, "second", "right", "another"),
///     ],
///     ..Default::default()
/// };
/// let mut values = Values::from_description(&md);
/// swap::<String>(&mut values, Var::new(0), Var::new(1));
/// assert_eq!(values.get(Var::<String>::new(0)), "right");
/// ```
pub trait VarType: Clone {
    /// The value of `vr`.
    ///
    /// ```
    /// use fmu_export::model_description::{ModelDescription, Variable};
    /// use fmu_export::{Values, VarType};
    /// let md = ModelDescription { variables: vec![Variable::boolean_input(0, "b", true, "a flag")], ..Default::default() };
    /// assert!(<bool as VarType>::get(&Values::from_description(&md), 0));
    /// ```
    fn get(values: &Values, vr: u32) -> Self;
    /// Writes the value of `vr`.
    ///
    /// ```
    /// use fmu_export::model_description::{ModelDescription, Variable};
    /// use fmu_export::{Values, VarType};
    /// let md = ModelDescription { variables: vec![Variable::integer_input(0, "n", 1, "a count")], ..Default::default() };
    /// let mut values = Values::from_description(&md);
    /// <i32 as VarType>::set(&mut values, 0, 5);
    /// assert_eq!(values.integer(0), 5);
    /// ```
    fn set(values: &mut Values, vr: u32, value: Self);
}

impl VarType for f64 {
    fn get(values: &Values, vr: u32) -> Self {
        values.real(vr)
    }
    fn set(values: &mut Values, vr: u32, value: Self) {
        values.set_real(vr, value)
    }
}

impl VarType for i32 {
    fn get(values: &Values, vr: u32) -> Self {
        values.integer(vr)
    }
    fn set(values: &mut Values, vr: u32, value: Self) {
        values.set_integer(vr, value)
    }
}

impl VarType for bool {
    fn get(values: &Values, vr: u32) -> Self {
        values.boolean(vr)
    }
    fn set(values: &mut Values, vr: u32, value: Self) {
        values.set_boolean(vr, value)
    }
}

/// The scalars of the types new in FMI 3.0, and String: one element.
macro_rules! scalar_var_type {
    ($($t:ty),*) => {
        $(impl VarType for $t {
            fn get(values: &Values, vr: u32) -> Self {
                values.slice::<$t>(vr)[0].clone()
            }
            fn set(values: &mut Values, vr: u32, value: Self) {
                values.slice_mut::<$t>(vr)[0] = value;
            }
        })*
    };
}
scalar_var_type!(f32, i8, u8, i16, u16, u32, i64, u64, String);

/// The element types of arrays read as a whole with `Var<Vec<T>>` (UInt8
/// arrays share `Vec<u8>` with Binary, below).
///
/// ```
/// use fmu_export::model_description::{Dimension, Kind, ModelDescription, Variable};
/// use fmu_export::{Values, Var};
///
/// // An FMI 3.0 Float64 input of 3 elements, start 0.
/// let u = Variable::input_of(7, "u", Kind::real("1", Some(0.0)), "the inputs")
///     .dimensions(&[Dimension::Fixed(3)]);
/// let md = ModelDescription { variables: vec![u], ..Default::default() };
/// let mut values = Values::from_description(&md);
/// const U: Var<Vec<f64>> = Var::new(7);
/// values.set(U, vec![1.0, 2.0, 3.0]);
/// assert_eq!(values.get(U), [1.0, 2.0, 3.0]);
/// assert_eq!(values.element_count(7), 3);
/// ```
pub trait ArrayElement: crate::values::Element {}
macro_rules! array_element {
    ($($t:ty),*) => { $(impl ArrayElement for $t {})* };
}
array_element!(
    f64,
    f32,
    i8,
    i16,
    u16,
    i32,
    u32,
    i64,
    u64,
    bool,
    String,
    Vec<u8>
);

/// Copies `value` into the elements of `vr`; their number is fixed by the
/// table, so another length is a bug in the model.
fn set_all<T: crate::values::Element>(values: &mut Values, vr: u32, value: &[T]) {
    let elements = values.slice_mut::<T>(vr);
    assert_eq!(
        elements.len(),
        value.len(),
        "model bug: vr {vr} has {} elements, not {}",
        elements.len(),
        value.len()
    );
    elements.clone_from_slice(value);
}

impl<T: ArrayElement> VarType for Vec<T> {
    fn get(values: &Values, vr: u32) -> Self {
        values.slice::<T>(vr).to_vec()
    }
    fn set(values: &mut Values, vr: u32, value: Self) {
        set_all(values, vr, &value)
    }
}

/// A Binary's bytes, or a UInt8 array's elements.
impl VarType for Vec<u8> {
    fn get(values: &Values, vr: u32) -> Self {
        match values.try_slice::<Vec<u8>>(vr) {
            Some(binary) => binary.first().cloned().unwrap_or_default(),
            None => values.slice::<u8>(vr).to_vec(),
        }
    }
    fn set(values: &mut Values, vr: u32, value: Self) {
        if values.try_slice::<Vec<u8>>(vr).is_some() {
            values.slice_mut::<Vec<u8>>(vr)[0] = value;
        } else {
            set_all(values, vr, &value)
        }
    }
}

impl Values {
    /// The value of `var`, of the type its declaration gives it.
    ///
    /// ```
    /// # use fmu_export::model_description::{ModelDescription, Variability, Variable};
    /// # use fmu_export::Values;
    /// # let md = ModelDescription { variables: vec![
    /// #     Variable::real_input(0, "u", "1", 0.5, "a Real"),
    /// #     Variable::integer_input(1, "n", 3, "an Integer"),
    /// #     Variable::boolean_input(2, "on", false, "a Boolean"),
    /// # ], ..Default::default() };
    /// let values = Values::from_description(&md); // u = 0.5, n = 3, on = false
    /// const N: fmu_export::Var<i32> = fmu_export::Var::new(1);
    /// assert_eq!(values.get(N), 3);
    /// ```
    pub fn get<T: VarType>(&self, var: Var<T>) -> T {
        T::get(self, var.vr)
    }

    /// Writes the value of `var`.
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
    /// const ON: fmu_export::Var<bool> = fmu_export::Var::new(2);
    /// values.set(ON, true);
    /// assert!(values.boolean(2));
    /// ```
    pub fn set<T: VarType>(&mut self, var: Var<T>, value: T) {
        T::set(self, var.vr, value)
    }
}

/// The value type of a [`Variable`](model_description::Variable) constructor.
#[doc(hidden)]
#[macro_export]
macro_rules! __constructor_type {
    (real_input) => {
        f64
    };
    (real_output) => {
        f64
    };
    (continuous_state) => {
        f64
    };
    (state_derivative) => {
        f64
    };
    (event_indicator) => {
        f64
    };
    (independent_time) => {
        f64
    };
    (real_parameter) => {
        f64
    };
    (boolean_parameter) => {
        bool
    };
    (integer_parameter) => {
        i32
    };
    (enumeration_parameter) => {
        i32
    };
    (integer_input) => { i32 };
    (integer_output) => { i32 };
    (boolean_input) => { bool };
    (boolean_output) => { bool };
    (float32_input) => { f32 };
    (float32_output) => { f32 };
    (float32_parameter) => { f32 };
    (int8_input) => { i8 };
    (int8_output) => { i8 };
    (int8_parameter) => { i8 };
    (uint8_input) => { u8 };
    (uint8_output) => { u8 };
    (uint8_parameter) => { u8 };
    (int16_input) => { i16 };
    (int16_output) => { i16 };
    (int16_parameter) => { i16 };
    (uint16_input) => { u16 };
    (uint16_output) => { u16 };
    (uint16_parameter) => { u16 };
    (uint32_input) => { u32 };
    (uint32_output) => { u32 };
    (uint32_parameter) => { u32 };
    (int64_input) => { i64 };
    (int64_output) => { i64 };
    (int64_parameter) => { i64 };
    (uint64_input) => { u64 };
    (uint64_output) => { u64 };
    (uint64_parameter) => { u64 };
    (structural_parameter) => { u64 };
    (string_input) => { ::std::string::String };
    (string_output) => { ::std::string::String };
    (string_parameter) => { ::std::string::String };
    (binary_input) => { ::std::vec::Vec<u8> };
    (binary_output) => { ::std::vec::Vec<u8> };
    (binary_parameter) => { ::std::vec::Vec<u8> };
}

/// The value type of a row: its constructor's, or a `Vec` of it if a
/// builder method `dimensions` makes it an array.
#[doc(hidden)]
#[macro_export]
macro_rules! __row_type {
    ($t:ty;) => { $t };
    ($t:ty; dimensions $($rest:ident)*) => { ::std::vec::Vec<$t> };
    ($t:ty; $other:ident $($rest:ident)*) => { $crate::__row_type!($t; $($rest)*) };
}

/// The `u32` constants of a [`variables!`](macro@crate::variables) body.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_constants {
    () => {};
    (.. $splice:expr; $($rest:tt)*) => { $crate::__variables_constants! { $($rest)* } };
    ($(#[$doc:meta])* $name:ident = $vr:literal => $constructor:ident ($($args:tt)*)
        $(. $method:ident ($($method_args:tt)*))*; $($rest:tt)*) => {
        $(#[$doc])*
        pub const $name: u32 = $vr;
        $crate::__variables_constants! { $($rest)* }
    };
}

/// The typed constants of a [`variables!`](macro@crate::variables) body.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_typed {
    () => {};
    (.. $splice:expr; $($rest:tt)*) => { $crate::__variables_typed! { $($rest)* } };
    ($(#[$doc:meta])* $name:ident = $vr:literal => $constructor:ident ($($args:tt)*)
        $(. $method:ident ($($method_args:tt)*))*; $($rest:tt)*) => {
        $(#[$doc])*
        pub const $name: $crate::Var<
            $crate::__row_type!($crate::__constructor_type!($constructor); $($method)*)
        > = $crate::Var::new($vr);
        $crate::__variables_typed! { $($rest)* }
    };
}

/// The rows of a [`variables!`](macro@crate::variables) body, pushed in order.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_rows {
    ($rows:ident;) => {};
    ($rows:ident; .. $splice:expr; $($rest:tt)*) => {
        $rows.extend($splice);
        $crate::__variables_rows! { $rows; $($rest)* }
    };
    ($rows:ident; $(#[$doc:meta])* $name:ident = $vr:literal => $constructor:ident ($($args:tt)*)
        $(. $method:ident ($($method_args:tt)*))*; $($rest:tt)*) => {
        $rows.push(
            $crate::model_description::Variable::$constructor($vr, $($args)*)
                $(.$method($($method_args)*))*,
        );
        $crate::__variables_rows! { $rows; $($rest)* }
    };
}

/// Declares variables once; see the [module](mod@crate::variables). An
/// entry `.. rows;` splices in rows built elsewhere, here a
/// [`parameters!`](macro@crate::parameters) list's:
///
/// ```
/// fmu_export::parameters! {
///     /// The gain of y = k u.
///     pub struct GainParameters, value references in mod gain_parameter_vr {
///         /// The gain k
///         real k: K = 1, "k", start 2.0, Tunable;
///     }
/// }
///
/// fmu_export::variables! {
///     /// The rows of y = k u, in the order of ModelVariables.
///     pub fn gain_variables, value references in mod gain_vr {
///         /// The input u
///         U = 0 => real_input("u", "1", 0.0, "the input");
///         .. GainParameters::variables();
///         /// The output y
///         Y = 2 => real_output("y", "1", "k u").depends_on(&[U]);
///     }
/// }
///
/// let names: Vec<_> = gain_variables().into_iter().map(|v| v.name).collect();
/// assert_eq!(names, ["u", "k", "y"]);
/// let y: fmu_export::Var<f64> = gain_vr::typed::Y;
/// assert_eq!((y.vr, gain_vr::U, gain_parameter_vr::K), (2, 0, 1));
/// ```
#[macro_export]
macro_rules! variables {
    (
        $(#[$meta:meta])*
        $vis:vis fn $rows_fn:ident, value references in mod $vrmod:ident {
            $($body:tt)*
        }
    ) => {
        /// The value references (the contract other tools script against);
        /// `typed` holds the same as [`Var`](crate::Var)s of their value type.
        #[allow(dead_code)]
        $vis mod $vrmod {
            $crate::__variables_constants! { $($body)* }
            /// The value references with their value types.
            pub mod typed {
                $crate::__variables_typed! { $($body)* }
            }
        }

        $(#[$meta])*
        // Rows are pushed one by one, spliced lists extended in between.
        #[allow(clippy::vec_init_then_push)]
        $vis fn $rows_fn() -> ::std::vec::Vec<$crate::model_description::Variable> {
            #[allow(unused_imports)]
            use $vrmod::*;
            let mut rows = ::std::vec::Vec::new();
            $crate::__variables_rows! { rows; $($body)* }
            rows
        }
    };
}
