//! A model description as the static rules read it: FMI 2.0 and FMI 3.0 in
//! one shape, every attribute as written (nothing defaulted, nothing
//! resolved), with the line it is on for the messages.

use crate::check::oracle::{self, Standard};
use anyhow::{bail, Context, Result};
use roxmltree::{Document, Node};

/// One variable (FMI 2.0 ScalarVariable with its type element; FMI 3.0
/// Float64, Int32, ... element).
#[derive(Debug, Clone, Default)]
pub struct Var {
    /// 1-based position in ModelVariables (FMI 2.0's ScalarVariable index).
    pub index: usize,
    /// The `name` attribute.
    pub name: String,
    /// The `valueReference` attribute (None where missing or not a number).
    pub value_reference: Option<u64>,
    /// Real, Integer, Boolean, String, Enumeration (2.0); Float64, Int32,
    /// Binary, Clock, ... (3.0).
    pub type_name: String,
    /// As declared, "local" when absent (both standards' default).
    pub causality: String,
    /// The `variability` attribute, as written.
    pub variability: Option<String>,
    /// The `initial` attribute, as written.
    pub initial: Option<String>,
    /// The start attribute, or FMI 3.0's `<Start>` elements joined by spaces.
    pub start: Option<String>,
    /// The `min` attribute, as written.
    pub min: Option<String>,
    /// The `max` attribute, as written.
    pub max: Option<String>,
    /// The `unit` attribute, as written.
    pub unit: Option<String>,
    /// The `displayUnit` attribute, as written.
    pub display_unit: Option<String>,
    /// The `declaredType` attribute, as written.
    pub declared_type: Option<String>,
    /// FMI 2.0: a ScalarVariable index; FMI 3.0: a value reference.
    pub derivative: Option<String>,
    /// FMI 3.0 `<Dimension>`s: (start, valueReference).
    pub dimensions: Vec<(Option<String>, Option<String>)>,
    /// FMI 3.0: the variable has a `clocks` attribute.
    pub clocked: bool,
    /// FMI 3.0 `<Alias>` names of the variable.
    pub aliases: Vec<String>,
    /// The `reinit` attribute, as written.
    pub reinit: Option<String>,
    /// The `canHandleMultipleSetPerTimeInstant` attribute, as written.
    pub multiple_set: Option<String>,
    /// Its line in the XML.
    pub line: u32,
}

/// The lists of ModelStructure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum List {
    /// `<Outputs>` (FMI 2.0) or `<Output>` (FMI 3.0).
    Output,
    /// `<Derivatives>` or `<ContinuousStateDerivative>`.
    Derivative,
    /// `<InitialUnknowns>` or `<InitialUnknown>`.
    InitialUnknown,
    /// FMI 3.0 `<ClockedState>`.
    ClockedState,
    /// FMI 3.0 `<EventIndicator>`.
    EventIndicator,
}

/// One element of ModelStructure (FMI 2.0 `Unknown`).
#[derive(Debug, Clone)]
pub struct Unknown {
    /// The list it belongs to.
    pub list: List,
    /// The element's name as written (Outputs/Unknown, ContinuousStateDerivative, ...).
    pub element: String,
    /// FMI 2.0 index or FMI 3.0 value reference, as written.
    pub reference: String,
    /// The `dependencies` attribute (None where missing).
    pub dependencies: Option<Vec<String>>,
    /// The `dependenciesKind` attribute (None where missing).
    pub dependencies_kind: Option<Vec<String>>,
    /// Its line in the XML.
    pub line: u32,
}

/// A unit and its display units.
#[derive(Debug, Clone)]
pub struct Unit {
    pub name: String,
    pub display_units: Vec<String>,
}

/// A type definition: its name, the kind of variable it is for (Real, or
/// Float64 from Float64Type), its unit.
#[derive(Debug, Clone)]
pub struct TypeDefinition {
    pub name: String,
    pub type_name: String,
    pub unit: Option<String>,
}

/// An enumeration type: its name and its items (name, value, line).
#[derive(Debug, Clone)]
pub struct Enumeration {
    pub name: String,
    pub items: Vec<(String, String, u32)>,
}

/// A model description as the static rules read it: every element they judge, with its line.
#[derive(Debug, Clone)]
pub struct Model {
    /// The standard of the description (its fmiVersion).
    pub standard: Standard,
    /// ModelVariables, in order.
    pub variables: Vec<Var>,
    /// UnitDefinitions.
    pub units: Vec<Unit>,
    /// TypeDefinitions (but the enumerations).
    pub types: Vec<TypeDefinition>,
    /// ModelStructure, every list in order.
    pub structure: Vec<Unknown>,
    /// Interfaces declared: ModelExchange, CoSimulation, ScheduledExecution.
    pub interfaces: Vec<String>,
    /// Each interface's modelIdentifier, with its line.
    pub model_identifiers: Vec<(String, u32)>,
    /// The enumeration types of TypeDefinitions.
    pub enumerations: Vec<Enumeration>,
    /// The first variable (0-based position) of each value reference.
    by_value_reference: std::collections::HashMap<u64, usize>,
}

fn line(doc: &Document, node: Node) -> u32 {
    doc.text_pos_at(node.range().start).row
}

fn attr(node: Node, name: &str) -> Option<String> {
    node.attribute(name).map(str::to_owned)
}

fn list_of(text: Option<&str>) -> Option<Vec<String>> {
    text.map(|t| t.split_whitespace().map(str::to_owned).collect())
}

impl Model {
    /// Reads a model description; only what is not XML, or names no FMI
    /// version, is refused (the rules judge the rest).
    pub fn parse(xml: &str) -> Result<Model> {
        let doc = Document::parse(xml).context("modelDescription.xml is not well-formed XML")?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            bail!(
                "the root element of modelDescription.xml is <{}>, not <fmiModelDescription>",
                root.tag_name().name()
            );
        }
        let standard = match root.attribute("fmiVersion") {
            Some("2.0") => Standard::Fmi2,
            Some(v) if v.starts_with("3.") => Standard::Fmi3,
            other => bail!("fmiVersion {other:?}: the static rules know FMI 2.0 and 3.0"),
        };
        let child = |name: &str| root.children().find(|c| c.has_tag_name(name));
        fn elements<'a, 'i>(parent: Option<Node<'a, 'i>>) -> Vec<Node<'a, 'i>> {
            parent.map_or_else(Vec::new, |p| {
                p.children().filter(Node::is_element).collect()
            })
        }
        let variables: Vec<Var> = elements(child("ModelVariables"))
            .into_iter()
            .enumerate()
            .map(|(i, node)| match standard {
                Standard::Fmi2 => variable2(&doc, node, i + 1),
                Standard::Fmi3 => variable3(&doc, node, i + 1),
            })
            .collect();
        let units = elements(child("UnitDefinitions"))
            .into_iter()
            .map(|u| Unit {
                name: attr(u, "name").unwrap_or_default(),
                display_units: u
                    .children()
                    .filter(|d| d.has_tag_name("DisplayUnit"))
                    .filter_map(|d| attr(d, "name"))
                    .collect(),
            })
            .collect();
        let types = elements(child("TypeDefinitions"))
            .into_iter()
            .map(|t| {
                // FMI 2.0: SimpleType with one type element; FMI 3.0: Float64Type.
                let typed = t
                    .children()
                    .find(Node::is_element)
                    .filter(|_| standard == Standard::Fmi2);
                let node = typed.unwrap_or(t);
                TypeDefinition {
                    name: attr(t, "name").unwrap_or_default(),
                    type_name: node.tag_name().name().trim_end_matches("Type").to_owned(),
                    unit: attr(node, "unit"),
                }
            })
            .collect();
        let structure = structure(&doc, child("ModelStructure"), standard);
        let model_identifiers = ["ModelExchange", "CoSimulation", "ScheduledExecution"]
            .into_iter()
            .filter_map(child)
            .map(|i| {
                (
                    attr(i, "modelIdentifier").unwrap_or_default(),
                    line(&doc, i),
                )
            })
            .collect();
        let enumerations = elements(child("TypeDefinitions"))
            .into_iter()
            .filter_map(|t| enumeration(&doc, t, standard))
            .collect();
        let mut by_value_reference = std::collections::HashMap::new();
        for (i, v) in variables.iter().enumerate() {
            if let Some(vr) = v.value_reference {
                by_value_reference.entry(vr).or_insert(i);
            }
        }
        let interfaces = ["ModelExchange", "CoSimulation", "ScheduledExecution"]
            .into_iter()
            .filter(|i| child(i).is_some())
            .map(str::to_owned)
            .collect();
        Ok(Model {
            standard,
            variables,
            units,
            types,
            structure,
            interfaces,
            model_identifiers,
            enumerations,
            by_value_reference,
        })
    }

    /// The variable an FMI 2.0 index (1-based) or FMI 3.0 value reference
    /// refers to.
    pub fn referenced(&self, reference: &str) -> Option<&Var> {
        match self.standard {
            Standard::Fmi2 => {
                let i: usize = reference.parse().ok()?;
                self.variables.get(i.checked_sub(1)?)
            }
            Standard::Fmi3 => {
                let vr: u64 = reference.parse().ok()?;
                self.variables.get(*self.by_value_reference.get(&vr)?)
            }
        }
    }

    /// The variable named `name` as the oracle's rules of setting and
    /// getting see it (`oracle::may_set`, `may_get`): variability and
    /// initial resolved to their defaults, whether it is a continuous-time
    /// state and an initial unknown.
    pub fn oracle_variable(&self, name: &str) -> Option<oracle::Variable> {
        let v = self.variables.iter().find(|v| v.name == name)?;
        let listed = |list: List| {
            self.structure
                .iter()
                .filter(move |u| u.list == list)
                .filter_map(|u| self.referenced(&u.reference))
        };
        let is_state = self.is_state(v);
        Some(oracle::Variable {
            causality: v.causality.clone(),
            variability: super::variables::variability(self, v),
            initial: super::variables::resolved_initial(self, v),
            is_state,
            is_initial_unknown: listed(List::InitialUnknown).any(|u| u.index == v.index),
        })
    }

    /// Whether `v` is a continuous-time state: the variable a state
    /// derivative listed in ModelStructure is the derivative of.
    pub fn is_state(&self, v: &Var) -> bool {
        self.structure
            .iter()
            .filter(|u| u.list == List::Derivative)
            .filter_map(|u| self.referenced(&u.reference))
            .filter_map(|d| d.derivative.as_deref())
            .filter_map(|r| self.referenced(r))
            .any(|state| state.index == v.index)
    }

    /// The word for a reference in messages.
    pub fn reference_word(&self) -> &'static str {
        match self.standard {
            Standard::Fmi2 => "index",
            Standard::Fmi3 => "value reference",
        }
    }

    /// Whether a type is a floating-point one (FMI 2.0 Real, FMI 3.0 Float32/64).
    pub fn is_float(type_name: &str) -> bool {
        matches!(type_name, "Real" | "Float32" | "Float64")
    }
}

fn variable2(doc: &Document, node: Node, index: usize) -> Var {
    let typed = node.children().find(Node::is_element);
    let t = |name: &str| typed.and_then(|n| attr(n, name));
    Var {
        index,
        name: attr(node, "name").unwrap_or_default(),
        value_reference: node
            .attribute("valueReference")
            .and_then(|v| v.parse().ok()),
        type_name: typed
            .map(|n| n.tag_name().name().to_owned())
            .unwrap_or_default(),
        causality: attr(node, "causality").unwrap_or_else(|| "local".into()),
        variability: attr(node, "variability"),
        initial: attr(node, "initial"),
        start: t("start"),
        min: t("min"),
        max: t("max"),
        unit: t("unit"),
        display_unit: t("displayUnit"),
        declared_type: t("declaredType"),
        derivative: t("derivative"),
        dimensions: vec![],
        clocked: false,
        aliases: vec![],
        reinit: t("reinit"),
        multiple_set: attr(node, "canHandleMultipleSetPerTimeInstant"),
        line: line(doc, node),
    }
}

fn variable3(doc: &Document, node: Node, index: usize) -> Var {
    let starts: Vec<String> = node
        .children()
        .filter(|c| c.has_tag_name("Start"))
        .map(|c| attr(c, "value").unwrap_or_default())
        .collect();
    Var {
        index,
        name: attr(node, "name").unwrap_or_default(),
        value_reference: node
            .attribute("valueReference")
            .and_then(|v| v.parse().ok()),
        type_name: node.tag_name().name().to_owned(),
        causality: attr(node, "causality").unwrap_or_else(|| "local".into()),
        variability: attr(node, "variability"),
        initial: attr(node, "initial"),
        start: attr(node, "start").or((!starts.is_empty()).then(|| starts.join(" "))),
        min: attr(node, "min"),
        max: attr(node, "max"),
        unit: attr(node, "unit"),
        display_unit: attr(node, "displayUnit"),
        declared_type: attr(node, "declaredType"),
        derivative: attr(node, "derivative"),
        dimensions: node
            .children()
            .filter(|c| c.has_tag_name("Dimension"))
            .map(|d| (attr(d, "start"), attr(d, "valueReference")))
            .collect(),
        clocked: node.attribute("clocks").is_some(),
        aliases: node
            .children()
            .filter(|c| c.has_tag_name("Alias"))
            .filter_map(|a| attr(a, "name"))
            .collect(),
        reinit: attr(node, "reinit"),
        multiple_set: attr(node, "canHandleMultipleSetPerTimeInstant"),
        line: line(doc, node),
    }
}

/// An enumeration type of TypeDefinitions (FMI 2.0 SimpleType/Enumeration,
/// FMI 3.0 EnumerationType), None for another type.
fn enumeration(doc: &Document, t: Node, standard: Standard) -> Option<Enumeration> {
    let e = match standard {
        Standard::Fmi2 => t.children().find(|c| c.has_tag_name("Enumeration"))?,
        Standard::Fmi3 => Some(t).filter(|t| t.has_tag_name("EnumerationType"))?,
    };
    let items = e.children().filter(|c| c.has_tag_name("Item"));
    Some(Enumeration {
        name: attr(t, "name").unwrap_or_default(),
        items: items
            .map(|i| {
                let (name, value) = (attr(i, "name"), attr(i, "value"));
                (
                    name.unwrap_or_default(),
                    value.unwrap_or_default(),
                    line(doc, i),
                )
            })
            .collect(),
    })
}

fn structure(doc: &Document, node: Option<Node>, standard: Standard) -> Vec<Unknown> {
    let Some(node) = node else { return vec![] };
    let mut unknowns = Vec::new();
    let mut push = |e: Node, list: List, element: String, reference: &str| {
        unknowns.push(Unknown {
            list,
            element,
            reference: e.attribute(reference).unwrap_or_default().to_owned(),
            dependencies: list_of(e.attribute("dependencies")),
            dependencies_kind: list_of(e.attribute("dependenciesKind")),
            line: line(doc, e),
        })
    };
    for e in node.children().filter(Node::is_element) {
        let name = e.tag_name().name();
        match standard {
            Standard::Fmi2 => {
                let list = match name {
                    "Outputs" => List::Output,
                    "Derivatives" => List::Derivative,
                    "InitialUnknowns" => List::InitialUnknown,
                    _ => continue,
                };
                for u in e.children().filter(|c| c.has_tag_name("Unknown")) {
                    push(u, list, format!("{name}/Unknown"), "index");
                }
            }
            Standard::Fmi3 => {
                let list = match name {
                    "Output" => List::Output,
                    "ContinuousStateDerivative" => List::Derivative,
                    "InitialUnknown" => List::InitialUnknown,
                    "ClockedState" => List::ClockedState,
                    "EventIndicator" => List::EventIndicator,
                    _ => continue,
                };
                push(e, list, name.to_owned(), "valueReference");
            }
        }
    }
    unknowns
}
