//! The tools of the project: bundle the FMUs, import them through their C
//! API, co-simulate the closed loop, reproduce the paper, benchmark.

pub mod bearing_study;
pub mod bench;
pub mod bundle;
// The checker and the FMU importers are the fmu-check crate's; the masters,
// the benchmarks and the tests reach them under their old paths too.
pub use fmu_check::{check, fmi2_api, fmi3_api, fuzz, fuzz3, importer, importer3};
pub mod continuous_master;
pub mod figure7;
pub mod fingerprint;
pub mod master;
pub mod orbit_study;
pub mod platforms;
pub mod plot;
pub mod progress;
pub mod reproduce;
pub mod rosenbrock;
pub mod ssp;
pub mod studies;
pub mod sweep;
pub mod tasks;
pub mod tune;
