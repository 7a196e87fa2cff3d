//! `mrf-tools check`: fmu-check's command line and run, unchanged (the
//! `fmu-check` binary offers the same).

pub use fmu_check::cli::{run, Args};
