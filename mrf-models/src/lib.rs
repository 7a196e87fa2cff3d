//! Plain-Rust models of the active MRF journal bearing control loop.
//!
//! Nothing here knows about FMI: the FMU crates wrap these types, and the
//! tools use them directly for fast in-process studies.
//!
//! * [`lti`]: transfer functions, their state-space realisation and exact
//!   zero-order-hold discretisation (the paper's identified plant, eqs. 19-20).
//! * [`plant`]: the identified plant G2(s) G1(s) as one discrete-time system.
//! * [`pid`]: the PID controller sampled at the communication points.
//! * [`metrics`]: rise time, overshoot, settling time and ITAE (eq. 32).
//! * [`paper`]: the numbers the paper and docs/REFERENCE.md publish.

pub mod closed_loop;
pub mod lti;
pub mod metrics;
pub mod paper;
pub mod pid;
pub mod plant;

pub use lti::{ModelError, StateSpace, TransferFunction};
pub use metrics::StepMetrics;
pub use pid::{ContinuousPid, Pid, PidConfig, PidInputs};
pub use plant::IdentifiedPlant;
