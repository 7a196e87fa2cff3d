//! The call-table probes judge by the checker's own oracle (check::oracle):
//! the FMI 3.0 one catches the FMU that refuses fmi3GetFloat64 in
//! Initialization Mode (FMI 3.0 2.3.3 allows it) and finds nothing in ours.

use fmu_check::check::{check, CheckOptions, Severity};
use std::path::Path;

mod common;
use common::fmu;

fn findings(path: &Path) -> Vec<fmu_check::check::Finding> {
    let exe = Path::new(env!("CARGO_BIN_EXE_fmu-check"));
    let report = check(exe, path, &CheckOptions::default()).unwrap();
    report
        .findings
        .into_iter()
        .filter(|f| f.probe.ends_with("call-table"))
        .collect()
}

#[test]
fn the_fmi3_call_table_probe_catches_a_refused_call_and_passes_ours() {
    let refused = findings(&fmu("fmu-broken3", "BrokenRefusedCall.fmu"));
    let get = refused
        .iter()
        .find(|f| {
            f.message
                .starts_with("fmi3GetFloat64 in state InitializationMode")
        })
        .unwrap_or_else(|| panic!("{refused:#?}"));
    assert_eq!(get.severity, Severity::Violation);
    assert_eq!(get.rule, "refuses-allowed-call");
    assert_eq!(
        get.clause,
        "FMI 3.0 2.3.3 (InitializationMode): fmi3GetFloat64"
    );
    for name in ["MrfBearingPlant.fmu", "IgwoPidController.fmu"] {
        for dir in ["fmu", "fmu3"] {
            let found = findings(&fmu(dir, name));
            assert!(found.is_empty(), "{dir}/{name}: {found:#?}");
        }
    }
}
