//! What the importer reads from modelDescription.xml: the variables, the
//! ModelStructure, the capability flags, the default experiment.

use anyhow::{anyhow, bail, Context, Result};
use quick_xml::events::Event;

/// Causality as written in the model description.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportedVariable {
    /// The `name` attribute.
    pub name: String,
    /// The `valueReference` attribute.
    pub value_reference: u32,
    /// The `causality` attribute ("local" when absent).
    pub causality: String,
    /// The `variability` attribute ("continuous" when absent).
    pub variability: String,
    /// "Real", "Integer", "Boolean", "String" or "Enumeration".
    pub type_name: String,
    /// The `start` attribute, as written.
    pub start: Option<String>,
    /// For enumerations: the declared type's items (name, value).
    pub items: Vec<(String, i32)>,
    /// The `description` attribute.
    pub description: Option<String>,
    /// The `unit` attribute (of the variable or its declared type).
    pub unit: Option<String>,
    /// The `min` attribute, as written.
    pub min: Option<String>,
    /// The `max` attribute, as written.
    pub max: Option<String>,
    /// The `initial` attribute, if written.
    pub initial: Option<String>,
    /// A Real's `derivative` attribute: the position (0-based) in
    /// ModelVariables of the state it is the derivative of.
    pub derivative: Option<usize>,
}

impl ImportedVariable {
    /// The `min` and `max` attributes as numbers (None where absent or not a number).
    pub fn limits(&self) -> (Option<f64>, Option<f64>) {
        let parse = |s: &Option<String>| s.as_deref().and_then(|x| x.parse::<f64>().ok());
        (parse(&self.min), parse(&self.max))
    }

    /// A known of Initialization Mode (FMI 2.0, 3.2.3): an input, or a
    /// parameter whose start value is exact (the default for parameters).
    pub fn is_initial_known(&self) -> bool {
        self.causality == "input"
            || (self.causality == "parameter"
                && self.initial.as_deref().is_none_or(|i| i == "exact"))
    }
}

/// One `<Unknown>` of the ModelStructure: the variable (its position in
/// `variables`) and what it depends on (positions; None: the attribute is
/// missing, so it may depend on every known).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportedUnknown {
    /// The variable: its position (0-based) in `variables`.
    pub variable: usize,
    /// The positions of what it depends on.
    pub dependencies: Option<Vec<usize>>,
    /// `dependenciesKind`, one per dependency (FMI 2.0 2.2.8: dependent,
    /// constant, fixed, tunable, discrete); None: the attribute is missing.
    pub dependencies_kind: Option<Vec<String>>,
}

/// A value for a variable, of the variable's type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TypedValue {
    /// A Real.
    Real(f64),
    /// A Boolean.
    Boolean(bool),
    /// Integers and enumerations.
    Integer(i32),
}

impl ImportedVariable {
    /// Reads `text` as a value of this variable: a number for Reals and
    /// Integers, "true"/"false" (or 1/0) for Booleans, an item name (or its
    /// number) for enumerations.
    pub fn parse_value(&self, text: &str) -> Result<TypedValue> {
        let name = &self.name;
        Ok(match self.type_name.as_str() {
            "Real" => TypedValue::Real(
                text.parse()
                    .map_err(|_| anyhow!("{name}: {text:?} is not a number"))?,
            ),
            "Boolean" => TypedValue::Boolean(match text {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => bail!("{name}: {text:?} is not true or false"),
            }),
            "Integer" | "Enumeration" => {
                TypedValue::Integer(match self.items.iter().find(|(item, _)| item == text) {
                    Some(&(_, x)) => x,
                    None => text.parse().map_err(|_| {
                        let items: Vec<&str> = self.items.iter().map(|i| i.0.as_str()).collect();
                        anyhow!("{name}: {text:?} is neither a number nor one of {items:?}")
                    })?,
                })
            }
            other => bail!("{name}: setting a {other} is not supported by the tools"),
        })
    }
}

/// What the importer reads from modelDescription.xml.
#[derive(Debug, Clone, Default)]
pub struct ImportedDescription {
    /// The `fmiVersion` attribute ("2.0").
    pub fmi_version: String,
    /// The `guid` attribute.
    pub guid: String,
    /// The `modelName` attribute.
    pub model_name: String,
    /// The modelIdentifier of `<CoSimulation>` (else of `<ModelExchange>`).
    pub model_identifier: String,
    /// ModelVariables, in order.
    pub variables: Vec<ImportedVariable>,
    /// `<DefaultExperiment stopTime>`.
    pub default_stop_time: Option<f64>,
    /// `<DefaultExperiment stepSize>`.
    pub default_step_size: Option<f64>,
    /// The attributes of `<CoSimulation>` (capability flags).
    pub co_simulation: std::collections::HashMap<String, String>,
    /// The attributes of `<ModelExchange>`, if the FMU declares it.
    pub model_exchange: Option<std::collections::HashMap<String, String>>,
    /// The `numberOfEventIndicators` attribute.
    pub number_of_event_indicators: usize,
    /// `<Outputs>`.
    pub outputs: Vec<ImportedUnknown>,
    /// `<Derivatives>`: the state derivatives, in the order of the state vector.
    pub derivatives: Vec<ImportedUnknown>,
    /// `<InitialUnknowns>`.
    pub initial_unknowns: Vec<ImportedUnknown>,
}

impl ImportedDescription {
    /// Whether the FMU declares `<CoSimulation>` (else only Model Exchange).
    pub fn offers_co_simulation(&self) -> bool {
        !self.co_simulation.is_empty()
    }

    /// A Boolean capability flag of `<CoSimulation>` (false if absent).
    pub fn capability(&self, name: &str) -> bool {
        self.co_simulation.get(name).is_some_and(|v| v == "true")
    }

    /// `<CoSimulation maxOutputDerivativeOrder>` (0 if absent).
    pub fn max_output_derivative_order(&self) -> u32 {
        self.co_simulation
            .get("maxOutputDerivativeOrder")
            .and_then(|v| v.parse().ok())
            .unwrap_or(0)
    }
}

fn attribute(e: &quick_xml::events::BytesStart<'_>, name: &str) -> Result<Option<String>> {
    for a in e.attributes() {
        let a = a?;
        if a.key.as_ref() == name.as_bytes() {
            return Ok(Some(a.unescape_value()?.into_owned()));
        }
    }
    Ok(None)
}

impl ImportedDescription {
    /// Reads `xml`; an error says where in it (line and column).
    pub fn parse(xml: &str) -> Result<Self> {
        let mut reader = quick_xml::Reader::from_str(xml);
        let md = Self::read_elements(&mut reader)
            .map_err(|e| super::xml_error(xml, &reader, format!("{e:#}")))?;
        if md.fmi_version != "2.0" {
            bail!("fmiVersion {:?} is not 2.0", md.fmi_version);
        }
        if md.model_identifier.is_empty() {
            bail!("neither <CoSimulation> nor <ModelExchange> gives a modelIdentifier");
        }
        Ok(md)
    }

    fn read_elements(reader: &mut quick_xml::Reader<&[u8]>) -> Result<Self> {
        let mut md = ImportedDescription::default();
        let mut current: Option<ImportedVariable> = None;
        // TypeDefinitions come before ModelVariables (FMI 2.0 schema).
        let mut types: std::collections::HashMap<String, Vec<(String, i32)>> = Default::default();
        let mut current_type: Option<String> = None;
        let mut structure_section: Option<Vec<u8>> = None;
        loop {
            // As text: the error repeats its cause as its source.
            let (e, is_empty) = match reader.read_event().map_err(|e| anyhow!("{e}"))? {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    if e.name().as_ref() == b"ScalarVariable" {
                        md.variables.extend(current.take());
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match e.name().as_ref() {
                b"fmiModelDescription" => {
                    md.fmi_version = attribute(&e, "fmiVersion")?.unwrap_or_default();
                    md.guid = attribute(&e, "guid")?.context("no guid")?;
                    md.model_name = attribute(&e, "modelName")?.unwrap_or_default();
                    md.number_of_event_indicators = attribute(&e, "numberOfEventIndicators")?
                        .map(|n| n.parse())
                        .transpose()?
                        .unwrap_or(0);
                }
                b"ModelExchange" => {
                    let mut attributes = std::collections::HashMap::new();
                    for a in e.attributes() {
                        let a = a?;
                        attributes.insert(
                            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                            a.unescape_value()?.into_owned(),
                        );
                    }
                    // An FMU with Model Exchange only names its binary here.
                    if md.model_identifier.is_empty() {
                        md.model_identifier = attributes
                            .get("modelIdentifier")
                            .cloned()
                            .unwrap_or_default();
                    }
                    md.model_exchange = Some(attributes);
                }
                b"CoSimulation" => {
                    md.model_identifier =
                        attribute(&e, "modelIdentifier")?.context("no modelIdentifier")?;
                    for a in e.attributes() {
                        let a = a?;
                        md.co_simulation.insert(
                            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                            a.unescape_value()?.into_owned(),
                        );
                    }
                }
                section @ (b"Outputs" | b"Derivatives" | b"InitialUnknowns") => {
                    structure_section = Some(section.to_vec());
                }
                b"Unknown" => {
                    let index: usize = attribute(&e, "index")?
                        .context("Unknown without index")?
                        .parse()?;
                    let dependencies = attribute(&e, "dependencies")?
                        .map(|d| {
                            d.split_whitespace()
                                .map(|i| i.parse::<usize>().map(|i| i.saturating_sub(1)))
                                .collect::<Result<Vec<_>, _>>()
                        })
                        .transpose()?;
                    let unknown = ImportedUnknown {
                        variable: index.saturating_sub(1),
                        dependencies,
                        dependencies_kind: attribute(&e, "dependenciesKind")?
                            .map(|k| k.split_whitespace().map(String::from).collect()),
                    };
                    match structure_section.as_deref() {
                        Some(b"Outputs") => md.outputs.push(unknown),
                        Some(b"Derivatives") => md.derivatives.push(unknown),
                        Some(b"InitialUnknowns") => md.initial_unknowns.push(unknown),
                        _ => {}
                    }
                }
                b"DefaultExperiment" => {
                    md.default_stop_time = attribute(&e, "stopTime")?.and_then(|s| s.parse().ok());
                    md.default_step_size = attribute(&e, "stepSize")?.and_then(|s| s.parse().ok());
                }
                b"SimpleType" => current_type = attribute(&e, "name")?,
                b"Item" => {
                    if let (Some(t), Some(name), Some(value)) = (
                        current_type.clone(),
                        attribute(&e, "name")?,
                        attribute(&e, "value")?.and_then(|v| v.parse().ok()),
                    ) {
                        types.entry(t).or_default().push((name, value));
                    }
                }
                b"ScalarVariable" => {
                    let v = ImportedVariable {
                        name: attribute(&e, "name")?.context("variable without name")?,
                        value_reference: attribute(&e, "valueReference")?
                            .context("variable without valueReference")?
                            .parse()?,
                        causality: attribute(&e, "causality")?.unwrap_or_else(|| "local".into()),
                        variability: attribute(&e, "variability")?
                            .unwrap_or_else(|| "continuous".into()),
                        type_name: String::new(),
                        start: None,
                        items: Vec::new(),
                        description: attribute(&e, "description")?,
                        unit: None,
                        min: None,
                        max: None,
                        initial: attribute(&e, "initial")?,
                        derivative: None,
                    };
                    if is_empty {
                        md.variables.push(v);
                    } else {
                        current = Some(v);
                    }
                }
                name @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration") => {
                    if let Some(v) = current.as_mut() {
                        v.type_name = String::from_utf8_lossy(name).into_owned();
                        v.start = attribute(&e, "start")?;
                        v.unit = attribute(&e, "unit")?;
                        v.min = attribute(&e, "min")?;
                        v.max = attribute(&e, "max")?;
                        v.derivative = attribute(&e, "derivative")?
                            .map(|d| d.parse::<usize>().map(|i| i.saturating_sub(1)))
                            .transpose()?;
                        if let Some(t) = attribute(&e, "declaredType")? {
                            v.items = types.get(&t).cloned().unwrap_or_default();
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(md)
    }

    /// The variable named `name`; the error suggests close names.
    pub fn variable(&self, name: &str) -> Result<&ImportedVariable> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| {
                let close = self.closest_names(name);
                let hint = if close.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; did you mean {}?",
                        close
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(" or ")
                    )
                };
                anyhow!("{} has no variable {name:?}{hint}", self.model_identifier)
            })
    }

    /// Up to three variable names like `name`: the same but for case first,
    /// then by Jaro-Winkler similarity.
    pub fn closest_names(&self, name: &str) -> Vec<&str> {
        let lower = name.to_lowercase();
        let mut scored: Vec<(f64, &str)> = self
            .variables
            .iter()
            .map(|v| {
                let candidate = v.name.to_lowercase();
                let score = if candidate == lower {
                    2.0
                } else {
                    strsim::jaro_winkler(&lower, &candidate)
                };
                (score, v.name.as_str())
            })
            .filter(|(score, _)| *score >= 0.8)
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        scored.into_iter().take(3).map(|(_, n)| n).collect()
    }

    /// The variables a user can set (parameters and inputs), a line each with
    /// type, unit, range, default and description.
    pub fn settable_help(&self) -> String {
        let mut s = format!(
            "{}: variables settable as NAME=VALUE\n",
            self.model_identifier
        );
        for v in self
            .variables
            .iter()
            .filter(|v| matches!(v.causality.as_str(), "parameter" | "input"))
        {
            let kind = if v.items.is_empty() {
                v.type_name.clone()
            } else {
                let items: Vec<&str> = v.items.iter().map(|i| i.0.as_str()).collect();
                format!("one of {}", items.join(", "))
            };
            let range = match (&v.min, &v.max) {
                (None, None) => String::new(),
                (min, max) => format!(
                    ", range [{}, {}]",
                    min.as_deref().unwrap_or("-inf"),
                    max.as_deref().unwrap_or("inf")
                ),
            };
            let default = v.start.as_deref().map_or(String::new(), |d| {
                let item = v
                    .items
                    .iter()
                    .find(|i| d.parse() == Ok(i.1))
                    .map(|i| i.0.clone());
                format!(", default {}", item.unwrap_or_else(|| d.to_owned()))
            });
            let unit = v
                .unit
                .as_deref()
                .map_or(String::new(), |u| format!(" [{u}]"));
            let description = v
                .description
                .as_deref()
                .map_or(String::new(), |d| format!(": {d}"));
            s += &format!(
                "  {}{unit} ({} {}, {kind}{range}{default}){description}\n",
                v.name, v.variability, v.causality
            );
        }
        s
    }

    /// The variables of causality output.
    pub fn outputs(&self) -> impl Iterator<Item = &ImportedVariable> {
        self.variables.iter().filter(|v| v.causality == "output")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Model Exchange only names the binary there (FMI 2.0 2.2.1); the
    /// dependenciesKind of each dependency is kept (2.2.8).
    #[test]
    fn a_model_exchange_only_description_with_dependencies_kind_is_read() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" guid="{g}" modelName="m">
          <ModelExchange modelIdentifier="Me"/>
          <ModelVariables>
            <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
            <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
            <ScalarVariable name="y_alias" valueReference="2" causality="output"><Real/></ScalarVariable>
          </ModelVariables>
          <ModelStructure><Outputs><Unknown index="2" dependencies="1" dependenciesKind="constant"/></Outputs></ModelStructure>
        </fmiModelDescription>"#;
        let d = ImportedDescription::parse(xml).unwrap();
        assert_eq!(d.model_identifier, "Me");
        assert!(!d.offers_co_simulation() && d.model_exchange.is_some());
        assert_eq!(
            d.outputs[0].dependencies_kind,
            Some(vec!["constant".to_string()])
        );
        let no_identifier = xml.replace(r#" modelIdentifier="Me""#, "");
        assert!(ImportedDescription::parse(&no_identifier).is_err());
    }
}
