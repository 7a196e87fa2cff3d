//! `mrf-tools __check-probe`: fmu-check's, as `check` spawns it.

pub use fmu_check::cli::{run_probe as run, ProbeArgs as Args};
