//! Each static rule fires on its fixture (fmu-check/tests/fixtures/static,
//! `<rule>.<fmi2|fmi3>.xml`: a clean description with one defect), and only
//! it; the clean descriptions give nothing.

use super::*;
use std::path::PathBuf;

fn fixture(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/static")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn shown(findings: &[Finding]) -> String {
    findings
        .iter()
        .map(|f| format!("{}: {}\n", f.rule, f.message))
        .collect()
}

#[test]
fn the_clean_fixtures_break_no_rule() {
    for name in ["clean.fmi2.xml", "clean.fmi3.xml"] {
        let findings = check_xml(&fixture(name)).unwrap();
        assert!(findings.is_empty(), "{name}:\n{}", shown(&findings));
    }
}

#[test]
fn every_rule_fires_on_its_fixture_and_no_other_does() {
    for rule in RULES {
        for (standard, clause) in [("fmi2", rule.fmi2), ("fmi3", rule.fmi3)] {
            if clause.is_empty() {
                continue;
            }
            let name = format!("{}.{standard}.xml", rule.id);
            let findings = check_xml(&fixture(&name)).unwrap();
            assert!(
                findings.iter().any(|f| f.rule == rule.id),
                "{name}: {} does not fire:\n{}",
                rule.id,
                shown(&findings)
            );
            let others: Vec<Finding> = findings.into_iter().filter(|f| f.rule != rule.id).collect();
            assert!(
                others.is_empty(),
                "{name}: other rules fire:\n{}",
                shown(&others)
            );
        }
    }
}

/// The Reference FMUs' Feedthrough 2.0 lists two dependencies with one
/// dependenciesKind (fmuCheck reports it); the finding says so, with its
/// line and the clause.
#[test]
fn two_dependencies_with_one_kind_is_a_violation_with_its_clause() {
    let findings = check_xml(&fixture("dependencies-kind-length.fmi2.xml")).unwrap();
    let [f] = findings.as_slice() else {
        panic!("{}", shown(&findings))
    };
    assert_eq!(f.severity, Severity::Violation);
    assert_eq!(f.probe, "static");
    assert!(
        f.clause
            .starts_with("FMI 2.0 2.2.8: if dependenciesKind is present"),
        "{}",
        f.clause
    );
    assert_eq!(
        f.message,
        "line 16: Derivatives/Unknown 2: 2 dependencies and 1 dependenciesKind"
    );
}

#[test]
fn what_is_not_a_model_description_is_an_error_not_a_finding() {
    assert!(check_xml("<fmiModelDescription").is_err());
    let e = check_xml("<other/>").unwrap_err();
    assert!(e.to_string().contains("<other>"), "{e}");
    let e = check_xml(r#"<fmiModelDescription fmiVersion="1.0"/>"#).unwrap_err();
    assert!(e.to_string().contains("1.0"), "{e}");
}

/// The oracle's view of a variable, read from a description: Feedthrough's
/// case, a discrete input, may not be set in Continuous-Time Mode; the
/// state x may.
#[test]
fn the_oracle_judges_the_variables_of_a_description() {
    use crate::check::oracle::{may_set, Interface, State};
    let xml = fixture("clean.fmi2.xml").replace(
        r#"name="u" valueReference="2" causality="input" variability="continuous""#,
        r#"name="u" valueReference="2" causality="input" variability="discrete""#,
    );
    let model = Model::parse(&xml).unwrap();
    let me = Interface::ModelExchange;
    let set = |name: &str, state| {
        let v = model.oracle_variable(name).unwrap();
        may_set(Standard::Fmi2, me, state, &v).unwrap()
    };
    let refused = set("u", State::ContinuousTimeMode);
    assert!(!refused.may_call());
    assert_eq!(
        refused.clause,
        "FMI 2.0 3.2.3: fmi2SetReal in ContinuousTimeMode, note 5"
    );
    assert!(set("u", State::EventMode).may_call());
    let x = model.oracle_variable("x").unwrap();
    assert!(x.is_state && !x.is_initial_unknown && x.initial == "exact");
    assert!(set("x", State::ContinuousTimeMode).may_call());
    assert!(model.oracle_variable("der(x)").unwrap().is_initial_unknown);
    assert!(model.oracle_variable("nothing").is_none());
}

/// reinit on a continuous-time state of a Model Exchange FMU, and
/// canHandleMultipleSetPerTimeInstant on its input, are where they belong.
#[test]
fn reinit_on_a_state_and_multiple_set_on_an_input_are_allowed() {
    let xml = fixture("clean.fmi2.xml")
        .replace(
            r#"<CoSimulation modelIdentifier="M"/>"#,
            r#"<ModelExchange modelIdentifier="M"/><CoSimulation modelIdentifier="M"/>"#,
        )
        .replace(
            r#"<Real start="1" unit="m" displayUnit="mm"/>"#,
            r#"<Real start="1" unit="m" displayUnit="mm" reinit="true"/>"#,
        )
        .replace(
            r#"causality="input" variability="continuous""#,
            r#"causality="input" variability="continuous" canHandleMultipleSetPerTimeInstant="false""#,
        );
    assert!(xml.contains("reinit") && xml.contains("ModelExchange"));
    let findings = check_xml(&xml).unwrap();
    assert!(findings.is_empty(), "{}", shown(&findings));
}

/// FMI 3.0 2.4.7.3: an alias's name must be unique among all variables and
/// aliases.
#[test]
fn an_alias_named_as_a_variable_breaks_unique_names() {
    let clean = fixture("clean.fmi3.xml");
    let with_alias = |name: &str| {
        clean.replace(
            r#"<Float64 name="u" valueReference="3" causality="input" start="0"/>"#,
            &format!(
                r#"<Float64 name="u" valueReference="3" causality="input" start="0"><Alias name="{name}"/></Float64>"#
            ),
        )
    };
    assert!(check_xml(&with_alias("u_alias")).unwrap().is_empty());
    let findings = check_xml(&with_alias("x")).unwrap();
    let [f] = findings.as_slice() else {
        panic!("{}", shown(&findings))
    };
    assert_eq!(f.rule, "unique-names");
    assert!(
        f.message.contains("\"x\" is declared twice"),
        "{}",
        f.message
    );
}

/// FMI 2.0 2.2.7 asks one unit of an alias set, and 2.2.3 makes a
/// SimpleType's unit the default of the variables that declare it: an alias
/// whose unit comes from its declaredType (Dymola's and OpenModelica's
/// `mass.a` of declaredType Acceleration, aliasing `der(mass.v)` in m/s2)
/// has the same unit. A declaredType of another unit is still a violation.
#[test]
fn an_aliass_unit_through_its_declared_type_is_its_unit() {
    let xml = fixture("alias-unit-through-declared-type.fmi2.xml");
    let findings = check_xml(&xml).unwrap();
    assert!(findings.is_empty(), "{}", shown(&findings));
    let other_unit = xml.replace(
        r#"<Real declaredType="Modelica.SIunits.Acceleration"/>"#,
        r#"<Real declaredType="Modelica.SIunits.Velocity"/>"#,
    );
    let findings = check_xml(&other_unit).unwrap();
    let [f] = findings.as_slice() else {
        panic!("{}", shown(&findings))
    };
    assert_eq!(
        (f.rule.as_str(), f.severity),
        ("alias-unit", Severity::Violation)
    );
    assert!(
        f.message.ends_with(
            "alias set {der(mass.v), mass.a} has different units (der(mass.v): m/s2, mass.a: m/s)"
        ),
        "{}",
        f.message
    );
}

/// FMI 3.0 2.4.4: a Float64Type's unit is the default of its variables, so
/// a displayUnit is looked up in the declaredType's unit.
#[test]
fn a_display_unit_is_one_of_the_declared_types_unit_in_fmi3() {
    let clean = fixture("clean.fmi3.xml");
    let with_display = |display: &str| {
        clean.replace(
            r#"declaredType="Length"/>"#,
            &format!(r#"declaredType="Length" displayUnit="{display}"/>"#),
        )
    };
    assert!(with_display("mm").contains(r#"displayUnit="mm""#));
    let findings = check_xml(&with_display("mm")).unwrap();
    assert!(findings.is_empty(), "{}", shown(&findings));
    let findings = check_xml(&with_display("km")).unwrap();
    assert!(
        findings
            .iter()
            .any(|f| f.rule == "display-unit-not-defined"),
        "{}",
        shown(&findings)
    );
}
