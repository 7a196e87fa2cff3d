use super::*;

fn sample() -> ModelDescription {
    ModelDescription {
        model_name: "Sample".into(),
        model_identifier: "sample".into(),
        description: "a sample".into(),
        version: "1".into(),
        units: vec![units::AMPERE, units::MICROMETRE],
        variables: vec![
            Variable::real_input(0, "u", "A", 0.0, "input"),
            Variable::real_output(1, "y", "um", "output")
                .depends_on(&[0])
                .initial_depends_on(&[0, 2]),
            Variable::real_parameter(2, "k", "A", 1.0, Variability::Fixed, "gain")
                .range(Some(0.0), Some(10.0)),
            Variable::boolean_parameter(3, "flag", true, Variability::Fixed, "a flag"),
        ],
        default_experiment: DefaultExperiment {
            start_time_s: 0.0,
            stop_time_s: 5.0,
            step_size_s: 1e-4,
        },
        capabilities: Capabilities {
            can_handle_variable_communication_step_size: true,
            ..Default::default()
        },
        documentation_html: "<p>doc</p>".into(),
        ..Default::default()
    }
}

#[test]
fn xml_has_the_fmi2_structure() {
    let md = sample();
    md.validate().unwrap();
    let xml = md.to_xml();
    assert!(xml.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\""
    ));
    assert!(xml.contains(&format!("guid=\"{}\"", md.guid())));
    assert!(xml.contains("<CoSimulation modelIdentifier=\"sample\""));
    assert!(xml.contains("canHandleVariableCommunicationStepSize=\"true\""));
    assert!(xml.contains("<Unit name=\"um\">"));
    assert!(
        xml.contains("<BaseUnit m=\"1\" factor=\"0.000001\"/>")
            || xml.contains("<BaseUnit m=\"1\" factor=\"1e-6\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<Real unit=\"A\" start=\"1\" min=\"0\" max=\"10\"/>"),
        "{xml}"
    );
    assert!(xml.contains("<Boolean start=\"true\"/>"));
    // ModelStructure counts 1-based positions: y is variable 2, u is 1, k is 3.
    assert!(
        xml.contains("<Outputs>\n      <Unknown index=\"2\" dependencies=\"1\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<InitialUnknowns>\n      <Unknown index=\"2\" dependencies=\"1 3\"/>"),
        "{xml}"
    );
    // Element order of the schema's sequence.
    let order = [
        "<CoSimulation",
        "<UnitDefinitions",
        "<LogCategories",
        "<DefaultExperiment",
        "<ModelVariables",
        "<ModelStructure",
    ];
    let pos: Vec<usize> = order.iter().map(|e| xml.find(e).unwrap()).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn guid_follows_the_interface() {
    let a = sample();
    let mut b = sample();
    assert_eq!(a.guid(), b.guid());
    b.variables[2] = b.variables[2].clone().range(Some(0.0), Some(20.0));
    assert_ne!(a.guid(), b.guid());
    let mut c = sample();
    c.variables[0].name = "v".into();
    assert_ne!(a.guid(), c.guid());
    assert_eq!(a.guid().len(), 38);
}

#[test]
fn validate_catches_table_mistakes() {
    let mut md = sample();
    md.variables[1].value_reference = 0;
    assert!(md.validate().unwrap_err().contains("value reference 0"));
    let mut md = sample();
    md.variables[1].depends_on = vec![2];
    assert!(
        md.validate()
            .unwrap_err()
            .contains("neither an input nor a continuous state")
    );
    let mut md = sample();
    md.variables[0] = Variable::real_input(0, "u", "N", 0.0, "input");
    assert!(md.validate().unwrap_err().contains("undeclared unit N"));
    let mut md = sample();
    md.model_identifier = "1bad".into();
    assert!(md.validate().is_err());
}

#[test]
fn range_check_names_variable_value_and_limits() {
    let md = sample();
    let k = md.variable(2).unwrap();
    let msg = k.check_real(12.5).unwrap_err();
    assert!(
        msg.contains("k = 12.5 A") && msg.contains("[0, 10]"),
        "{msg}"
    );
    assert!(
        k.check_real(f64::NAN)
            .unwrap_err()
            .contains("not a finite number")
    );
    assert!(k.check_real(10.0).is_ok());
}

#[test]
fn html_lists_every_variable() {
    let md = sample();
    let html = md.to_html();
    for v in &md.variables {
        assert!(html.contains(&format!("<code>{}</code>", v.name)));
    }
    assert!(html.contains("<p>doc</p>"));
}

/// The FMI 3.0 file of the same table (FMI 3.0 2.4: typed variables,
/// instantiationToken, ModelStructure by value reference).
#[test]
fn xml_has_the_fmi3_structure() {
    let mut md = sample();
    assert!(md.to_xml_fmi3().unwrap_err().contains("independent"));
    md.variables.push(Variable::independent_time(9));
    md.units.push(units::SECOND);
    md.validate().unwrap();
    let xml = md.to_xml_fmi3().unwrap();
    println!("{xml}");
    assert!(xml.contains("<fmiModelDescription fmiVersion=\"3.0\""));
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", md.guid())));
    assert!(
        xml.contains("<CoSimulation modelIdentifier=\"sample\""),
        "{xml}"
    );
    assert!(
        xml.contains("providesDirectionalDerivatives=\"false\""),
        "{xml}"
    );
    assert!(
        xml.contains("<Float64 name=\"u\" valueReference=\"0\" description=\"input\" causality=\"input\" variability=\"continuous\" unit=\"A\" start=\"0\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<Boolean name=\"flag\" valueReference=\"3\""),
        "{xml}"
    );
    assert!(xml.contains("causality=\"independent\""), "{xml}");
    // By value reference: y (vr 1) depends on u (vr 0); initially on u and k (vr 2).
    assert!(
        xml.contains("<Output valueReference=\"1\" dependencies=\"0\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<InitialUnknown valueReference=\"1\" dependencies=\"0 2\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<DisplayUnit name=\"mm\" factor=\"0.001\"/>"),
        "{xml}"
    );
    assert!(!xml.contains("canInterpolateInputs"));
}

/// The capability flags a model sets reach both files (FMI 2.0 3.3 and 4.3,
/// FMI 3.0 3.4 and 4.4), and the GUID hashes a flag only where it differs
/// from the value it had before it could be set (the same interface keeps
/// its GUID).
#[test]
fn capability_flags_reach_the_xml_and_the_guid() {
    let mut md = sample();
    md.variables.push(Variable::independent_time(9));
    md.units.push(units::SECOND);
    md.capabilities.model_exchange = true;
    let before = md.guid();
    let xml2 = md.to_xml();
    let xml3 = md.to_xml_fmi3().unwrap();
    assert!(
        xml2.contains("completedIntegratorStepNotNeeded=\"true\""),
        "{xml2}"
    );
    assert!(
        xml3.contains("needsCompletedIntegratorStep=\"false\""),
        "{xml3}"
    );
    assert!(xml3.contains("hasEventMode=\"true\""), "{xml3}");
    md.capabilities.has_event_mode = false;
    md.capabilities.needs_completed_integrator_step = true;
    assert!(
        md.to_xml()
            .contains("completedIntegratorStepNotNeeded=\"false\"")
    );
    let xml3 = md.to_xml_fmi3().unwrap();
    assert!(
        xml3.contains("needsCompletedIntegratorStep=\"true\""),
        "{xml3}"
    );
    assert!(xml3.contains("hasEventMode=\"false\""), "{xml3}");
    assert_ne!(md.guid(), before);
    md.guid_namespace = "urn:another-vendor".into();
    let other_vendor = md.guid();
    md.guid_namespace = crate::DEFAULT_GUID_NAMESPACE.into();
    assert_ne!(md.guid(), other_vendor);
}

/// Every base unit of `<BaseUnit>` (FMI 2.0 2.2.2, FMI 3.0 2.4.3: kg, m, s,
/// A, K, mol, cd, rad, factor, offset) reaches both files.
#[test]
fn base_units_of_every_kind_reach_the_xml() {
    let mut md = sample();
    md.variables.push(Variable::independent_time(9));
    md.units.extend([
        units::SECOND,
        units::DEGREE_CELSIUS,
        Unit::new("mol/(cd.rad)", 0, 0, 0, 0, 2.0).with_exponents(0, 1, -1, -1),
    ]);
    for xml in [md.to_xml(), md.to_xml_fmi3().unwrap()] {
        assert!(
            xml.contains("<Unit name=\"degC\">\n      <BaseUnit K=\"1\" offset=\"273.15\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("<BaseUnit mol=\"1\" cd=\"-1\" rad=\"-1\" factor=\"2\"/>"),
            "{xml}"
        );
    }
}

/// FMI 3.0 has no Pending status (fmi3Status, FMI 3.0 2.2.4): its file
/// declares no category for it; FMI 2.0's does (fmi2Pending, 2.1.3).
#[test]
fn only_fmi2_declares_a_category_for_pending() {
    let mut md = sample();
    md.variables.push(Variable::independent_time(9));
    md.units.push(units::SECOND);
    assert!(md.to_xml().contains("name=\"logStatusPending\""));
    let xml3 = md.to_xml_fmi3().unwrap();
    assert!(!xml3.contains("Pending"), "{xml3}");
    assert!(xml3.contains("name=\"logStatusError\""));
}
