//! The macros that stamp out the C API of both standards for a model:
//! `export_fmu!` (the one a model crate calls) and the per-standard macros
//! it invokes, one per group of functions (`fmi2.rs`, `fmi3.rs`,
//! `fmi3_simulation.rs`). Each symbol forwards to the function of the same
//! name in [`crate::api`].

mod fmi2;
mod fmi3;
mod fmi3_simulation;

/// Exports the FMI 2.0 and FMI 3.0 C APIs for the model type `$model`, plus
/// the helper symbols that the bundler reads (`fmu_export_model_description_xml`,
/// `fmu_export_model_description_xml3`, `fmu_export_documentation_html`,
/// `fmu_export_documentation_html3`, `fmu_export_model_identifier`): use it
/// once, in a cdylib. The library keeps the heap of its crate; see
/// [`isolating_allocator!`](crate::isolating_allocator) to give each
/// instance its own cache lines.
///
/// ```
/// use fmu_export::model_description::{units, ModelDescription, Variable};
/// use fmu_export::{Equations, Ode};
/// use std::ffi::{c_char, CStr};
///
/// #[derive(Default)]
/// struct Clock; // only time: nothing to integrate
///
/// impl Equations for Clock {
///     fn description() -> ModelDescription {
///         let time = Variable::independent_time(0);
///         let (model_identifier, units) = ("Clock".into(), vec![units::SECOND]);
///         ModelDescription { model_identifier, units, variables: vec![time], ..Default::default() }
///     }
/// }
///
/// fmu_export::export_fmu!(Ode<Clock>);
///
/// fn main() {
///     // SAFETY: these symbols return NUL-terminated strings that live as long as the library.
///     let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned();
///     assert_eq!(text(__fmi2_exports::fmi2GetVersion()), "2.0");
///     assert_eq!(text(__fmi3_exports::fmi3GetVersion()), "3.0");
///     assert_eq!(text(__fmi2_exports::fmu_export_model_identifier()), "Clock");
///     let xml = text(__fmi2_exports::fmu_export_model_description_xml());
///     assert!(xml.contains(r#"<CoSimulation modelIdentifier="Clock""#));
/// }
/// ```
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::c_char;
            use $crate::api;
            use $crate::ffi::*;

            fn texts() -> &'static $crate::ExportedTexts {
                // Only the bundler asks for these; importers never build them.
                static TEXTS: std::sync::OnceLock<$crate::ExportedTexts> =
                    std::sync::OnceLock::new();
                TEXTS.get_or_init($crate::ExportedTexts::new::<$model>)
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_model_description_xml() -> *const c_char {
                api::guarded_ptr(|| texts().xml.as_ptr())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_model_description_xml3() -> *const c_char {
                api::guarded_ptr(|| texts().xml3.as_ptr())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_documentation_html() -> *const c_char {
                api::guarded_ptr(|| texts().html.as_ptr())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_documentation_html3() -> *const c_char {
                api::guarded_ptr(|| texts().html3.as_ptr())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_model_identifier() -> *const c_char {
                api::guarded_ptr(|| texts().model_identifier.as_ptr())
            }

            $crate::fmi2_lifecycle!($model);
            $crate::fmi2_values!($model);
            $crate::fmi2_fmu_state!($model);
            $crate::fmi2_derivatives!($model);
            $crate::fmi2_co_simulation!($model);
            $crate::fmi2_model_exchange!($model);
        }
        $crate::export_fmi3!($model);
    };
}

/// Installs [`IsolatingAllocator`](crate::IsolatingAllocator) as the FMU
/// library's heap, so that two instances stepped on two threads never share
/// a cache line (opt-in: a crate with its own `#[global_allocator]` keeps it).
/// Use it once, beside [`export_fmu!`](crate::export_fmu).
///
/// ```
/// fmu_export::isolating_allocator!();
///
/// fn main() {
///     // Even one byte gets a whole block of its own.
///     let (a, b) = (Box::new(1u8), Box::new(2u8));
///     let (a, b) = (&*a as *const u8 as usize, &*b as *const u8 as usize);
///     assert_eq!(a % fmu_export::ISOLATION_BYTES, 0);
///     assert!(a.abs_diff(b) >= fmu_export::ISOLATION_BYTES);
/// }
/// ```
#[macro_export]
macro_rules! isolating_allocator {
    () => {
        #[global_allocator]
        static FMU_HEAP: $crate::IsolatingAllocator = $crate::IsolatingAllocator;
    };
}

/// The entry points whose only argument is the instance, of either
/// standard: a symbol and the shared function (with its fixed arguments)
/// it calls.
#[doc(hidden)]
#[macro_export]
macro_rules! instance_entry_points {
    ($model:ty, $instance:ty, $status:ty; $($symbol:ident => $function:ident $(($($fixed:expr),*))?;)*) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $symbol(c: $instance) -> $status {
                $crate::api::$function::<$model>(c $($(, $fixed)*)?)
            }
        )*
    };
}
