//! FMI 2.0 and FMI 3.0 export layer (Co-Simulation and Model Exchange from
//! one binary).
//!
//! A model implements [`Equations`] (exported as [`Ode`]) or [`Model`]; one
//! line, `fmu_export::export_fmu!(MyModel);`, stamps out every function of the
//! FMI 2.0 and FMI 3.0 common, co-simulation and model-exchange APIs for it
//! (the model-exchange ones refuse every call unless the description declares
//! Model Exchange). [`Equations`] has a whole model as its example;
//! [`variables!`] and [`parameters!`] declare each variable once. This layer:
//!
//! * keeps the instance state machines (instantiated, initialization mode,
//!   step complete or event and continuous-time mode, terminated, error) and
//!   refuses calls that are not allowed in the current state;
//! * checks every argument: NULL pointers, unknown value references, the type
//!   of each variable, whether it may be set now, NaN and infinities, the
//!   min/max of the table, step sizes and communication points;
//! * catches every panic at the C boundary, so nothing unwinds into the
//!   importer;
//! * logs through the importer's logger under the standard categories, with
//!   the instance name and component environment handed back.
//!
//! A refused call returns fmi2Error, logs why, and changes nothing: the
//! instance keeps its state and values. A failure inside the model during a
//! step puts the instance into the error state (only fmi2Get*, fmi2Reset and
//! fmi2FreeInstance are then allowed), as FMI 2.0 section 4.2.4 prescribes.
//!
//! There is no mutable global state: every instance owns its data, so several
//! instances may run in one process on several threads. The only statics are
//! the variable table of the live instances (`FmuStatics`: the table, its
//! XML and GUID, immutable while shared, built with the first live instance
//! and dropped with the last) and the list of live instance addresses that
//! lets fmi2FreeInstance ignore a pointer it freed already. Nor need instances
//! share cache lines: [`isolating_allocator!`] (opt-in) makes the FMU
//! library's heap [`IsolatingAllocator`].
//!
//! ```
//! use fmu_export::model_description::{units, ModelDescription, Variable};
//! use fmu_export::Equations;
//!
//! #[derive(Default)]
//! struct Clock; // the smallest model: time only
//!
//! impl Equations for Clock {
//!     fn description() -> ModelDescription {
//!         let variables = vec![Variable::independent_time(0)];
//!         ModelDescription { units: vec![units::SECOND], variables, ..Default::default() }
//!     }
//! }
//!
//! // One table for both standards: the FMI 2.0 guid is the FMI 3.0 instantiationToken.
//! assert_eq!(fmu_export::check_equations::<Clock>(), Ok(()));
//! let (md, guid) = (Clock::description(), Clock::description().guid());
//! assert!(md.to_xml().contains(&format!(r#"guid="{guid}""#)));
//! assert!(md.to_xml_fmi3().unwrap().contains(&format!(r#"instantiationToken="{guid}""#)));
//! // In the model's cdylib: fmu_export::export_fmu!(fmu_export::Ode<Clock>);
//! ```
//!
//! Every public item of the user-facing API has a runnable example. What the
//! macros need in the model's crate (the module `api`, the per-standard
//! export macros, `ExportedTexts`, `FmuStatics`, the row builders of
//! `parameters`) is `#[doc(hidden)]`: not an API to call.

#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

/// The functions every exported symbol forwards to: public only because the
/// macros of [`export_fmu!`] expand in the model's crate; not an API to call
/// (their safety contract is the C API's, which an importer upholds).
#[doc(hidden)]
pub mod api;
pub mod calls;
mod export;
/// The FMI 2.0 C types and constants (the fmu-ffi crate).
pub use fmu_ffi as ffi;
mod fmu_state;
mod instance;
mod isolating_alloc;
mod model;
mod ode;
pub mod parameters;
mod resources;
mod states;
mod values;
pub mod variables;

#[cfg(test)]
mod tests;

pub use instance::State;
/// What [`export_fmu!`] builds the bundler's texts and the shared table
/// with; not an API to call.
#[doc(hidden)]
pub use instance::{ExportedTexts, FmuStatics};
pub use isolating_alloc::{ISOLATION_BYTES, IsolatingAllocator};
pub use model::{EventUpdate, LogCategory, LogMessage, Model};
pub use model_description;
pub use ode::{
    Context, Equations, ErrorStatus, ModelError, Ode, check_equations, ode_capabilities,
};
pub use resources::path_from_file_uri;
pub use values::{Element, Values};
pub use variables::{ArrayElement, Var, VarType};
