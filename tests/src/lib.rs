//! Helpers of the integration tests: where the bundled FMUs are.
//!
//! The tests load the `.fmu` files that `mrf-tools bundle` writes (the
//! README's test command bundles first), and refuse one that was built from
//! other sources than the working tree's. `MRF_FMU_DIR` points elsewhere.

use mrf_models::paper::Table4Row;
use mrf_models::StepMetrics;
use std::path::PathBuf;

pub fn fmu_dir() -> PathBuf {
    std::env::var_os("MRF_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(mrf_tools::bundle::default_fmu_dir)
}

fn existing(name: &str) -> PathBuf {
    current(fmu_dir().join(name))
}

/// `p`, which must exist and be bundled from the working tree's sources
/// (`mrf_tools::fingerprint`): a test never runs a stale FMU silently.
pub fn current(p: PathBuf) -> PathBuf {
    assert!(
        p.exists(),
        "{} is missing: run `cargo run -p mrf-tools -- bundle` first (./test.sh does)",
        p.display()
    );
    let workspace = mrf_tools::bundle::workspace_root();
    if let Err(e) = mrf_tools::fingerprint::ensure_current(&workspace, &p) {
        panic!("{e:#}");
    }
    p
}

/// The FMI 3.0 FMUs of the same binaries (`bundle` writes them to target/fmu3).
pub fn fmu3_dir() -> PathBuf {
    std::env::var_os("MRF_FMU3_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(mrf_tools::bundle::default_fmu3_dir)
}

/// `<fmu3_dir>/<name>`, which must exist.
pub fn fmu3(name: &str) -> PathBuf {
    current(fmu3_dir().join(name))
}

pub fn plant_fmu() -> PathBuf {
    existing("MrfBearingPlant.fmu")
}

pub fn controller_fmu() -> PathBuf {
    existing("IgwoPidController.fmu")
}

/// Acceptance: within 2 % of docs/REFERENCE.md section 1 on tr and ts
/// and within 0.3 percentage points on Mp.
pub fn assert_matches_reference(row: &Table4Row, m: &StepMetrics) {
    let tr = m.rise_time_s.expect("rise time reached");
    let ts = m.settling_time_s.expect("settled");
    assert!(
        (tr / row.reference_rise_time_s - 1.0).abs() < 0.02,
        "{}: tr {tr} vs {}",
        row.controller,
        row.reference_rise_time_s
    );
    assert!(
        (ts / row.reference_settling_time_s - 1.0).abs() < 0.02,
        "{}: ts {ts} vs {}",
        row.controller,
        row.reference_settling_time_s
    );
    assert!(
        (m.overshoot_percent - row.reference_overshoot_percent).abs() < 0.3,
        "{}: Mp {} vs {}",
        row.controller,
        m.overshoot_percent,
        row.reference_overshoot_percent
    );
}
pub mod raw_api;
