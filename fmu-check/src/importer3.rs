//! The FMI 3.0 importer: an FMI 3.0 FMU unpacked, its binary loaded
//! (`binaries/x86_64-linux/`), its description read (the variables and the
//! ModelStructure by value reference), and instances driven through the one
//! table of `fmi3_api.rs`. The fuzzer, the memcheck cycles and the checker's
//! FMI 3.0 probes use it; messages go to the same `LogSink` as FMI 2.0's.

use crate::fmi3_api::{Fmi3Api, Instance, Status, FMI3_OK};

mod instance;
mod values;
use crate::importer::LogSink;
use anyhow::{bail, Context, Result};
pub use instance::Instance3;
use libloading::Library;
use quick_xml::events::Event;
use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr::null;
pub use values::Values3;

/// One variable of an FMI 3.0 description.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    /// The `name` attribute.
    pub name: String,
    /// The `valueReference` attribute.
    pub value_reference: u32,
    /// The element: Float64, Int32, Boolean, Enumeration, ...
    pub type_name: String,
    /// The `causality` attribute ("local" when absent).
    pub causality: String,
    /// The `variability` attribute (the type's default when absent).
    pub variability: String,
    /// The `start` attribute, as written.
    pub start: Option<String>,
    /// The `min` attribute.
    pub min: Option<f64>,
    /// The `max` attribute.
    pub max: Option<f64>,
    /// An Enumeration's type (its items are in `Description3::enumerations`).
    pub declared_type: Option<String>,
    /// A Float64's `derivative` attribute: the value reference of its state.
    pub derivative: Option<u32>,
    /// `<Dimension>` children: an array variable (FMI 3.0 2.4.7.4); empty
    /// for a scalar.
    pub dimensions: Vec<Dimension>,
    /// `initial`, if written.
    pub initial: Option<String>,
    /// The `clocks` attribute: the clocks this variable belongs to.
    pub clocks: Vec<u32>,
    /// A Clock's `intervalVariability` (constant, fixed, tunable,
    /// changing, countdown, triggered).
    pub interval_variability: Option<String>,
}

/// One `<Dimension>` of an array variable: a fixed size (`start`) or the
/// value reference of the structural parameter that gives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A fixed size: the `start` attribute.
    Fixed(u64),
    /// The value reference of the structural parameter that gives the size.
    Parameter(u32),
}

/// The three interface types of FMI 3.0 (2.4.1: an FMU offers at least one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface3 {
    /// `<ModelExchange>`.
    ModelExchange,
    /// `<CoSimulation>`.
    CoSimulation,
    /// `<ScheduledExecution>`.
    ScheduledExecution,
}

impl Interface3 {
    /// The interface's element name in the model description.
    pub fn element(self) -> &'static str {
        match self {
            Interface3::ModelExchange => "ModelExchange",
            Interface3::CoSimulation => "CoSimulation",
            Interface3::ScheduledExecution => "ScheduledExecution",
        }
    }
}

/// What the importer reads from an FMI 3.0 modelDescription.xml.
#[derive(Debug, Clone, Default)]
pub struct Description3 {
    /// The `fmiVersion` attribute.
    pub fmi_version: String,
    /// The modelIdentifier of the first interface.
    pub model_identifier: String,
    /// The `instantiationToken` attribute.
    pub instantiation_token: String,
    /// Whether the FMU offers `<ModelExchange>`.
    pub model_exchange: bool,
    /// The attributes of `<CoSimulation>` (capability flags).
    pub co_simulation: HashMap<String, String>,
    /// The interfaces offered, each with its attributes, in document order.
    pub interfaces: Vec<(Interface3, HashMap<String, String>)>,
    /// ModelVariables, in order.
    pub variables: Vec<Variable3>,
    /// ModelStructure, by element (Output, ContinuousStateDerivative,
    /// InitialUnknown, EventIndicator): (value reference, dependencies;
    /// None: the attribute is missing).
    pub structure: Vec<(String, u32, Option<Vec<u32>>)>,
    /// The `dependenciesKind` of each entry of `structure`, in its order
    /// (None: the attribute is missing).
    pub dependencies_kind: Vec<Option<Vec<String>>>,
    /// The items (name, value) of each EnumerationType.
    pub enumerations: HashMap<String, Vec<(String, i64)>>,
    /// DefaultExperiment's stepSize.
    pub default_step_size: Option<f64>,
}

impl Description3 {
    /// Reads `xml`; an error says where in it (line and column).
    pub fn parse(xml: &str) -> Result<Self> {
        let mut reader = quick_xml::Reader::from_str(xml);
        let d = Self::read_elements(&mut reader)
            .map_err(|e| crate::importer::xml_error(xml, &reader, format!("{e:#}")))?;
        if d.fmi_version != "3.0" {
            bail!("fmiVersion {:?} is not 3.0", d.fmi_version);
        }
        Ok(d)
    }

    fn read_elements(reader: &mut quick_xml::Reader<&[u8]>) -> Result<Self> {
        let mut d = Description3::default();
        let mut in_structure = false;
        let mut enumeration: Option<String> = None;
        loop {
            // As text: the error repeats its cause as its source.
            let event = reader.read_event().map_err(|e| anyhow::anyhow!("{e}"))?;
            let (e, _empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) if e.name().as_ref() == b"ModelStructure" => {
                    in_structure = false;
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let mut attributes = HashMap::new();
            for a in e.attributes() {
                let a = a.context("an attribute of modelDescription.xml")?;
                attributes.insert(
                    String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                    a.unescape_value()?.into_owned(),
                );
            }
            let get = |k: &str| attributes.get(k).cloned();
            match tag.as_str() {
                "fmiModelDescription" => {
                    d.fmi_version = get("fmiVersion").unwrap_or_default();
                    d.instantiation_token = get("instantiationToken").unwrap_or_default();
                }
                "ModelExchange" | "CoSimulation" | "ScheduledExecution" => {
                    let interface = match tag.as_str() {
                        "ModelExchange" => Interface3::ModelExchange,
                        "CoSimulation" => Interface3::CoSimulation,
                        _ => Interface3::ScheduledExecution,
                    };
                    d.model_exchange |= interface == Interface3::ModelExchange;
                    if interface == Interface3::CoSimulation {
                        d.co_simulation = attributes.clone();
                    }
                    // One binary serves every interface on this platform;
                    // Co-Simulation's name wins where they differ.
                    if d.model_identifier.is_empty() || interface == Interface3::CoSimulation {
                        d.model_identifier = get("modelIdentifier").unwrap_or_default();
                    }
                    d.interfaces.push((interface, attributes.clone()));
                }
                "Dimension" if !in_structure => {
                    if let Some(v) = d.variables.last_mut() {
                        let dimension = match (get("start"), get("valueReference")) {
                            (Some(n), _) => Dimension::Fixed(n.parse()?),
                            (None, Some(vr)) => Dimension::Parameter(vr.parse()?),
                            _ => bail!("a Dimension of {} without start or valueReference", v.name),
                        };
                        v.dimensions.push(dimension);
                    }
                }
                "Start" if !in_structure => {
                    // String and Binary start values are child elements.
                    if let Some(v) = d.variables.last_mut() {
                        let value = get("value").unwrap_or_default();
                        v.start = Some(match v.start.take() {
                            Some(earlier) => format!("{earlier} {value}"),
                            None => value,
                        });
                    }
                }
                "ModelStructure" => in_structure = true,
                "DefaultExperiment" => {
                    d.default_step_size = get("stepSize").and_then(|h| h.parse().ok());
                }
                "EnumerationType" => {
                    let name = get("name").unwrap_or_default();
                    d.enumerations.insert(name.clone(), Vec::new());
                    enumeration = Some(name);
                }
                "Item" => {
                    if let Some(items) =
                        enumeration.as_ref().and_then(|t| d.enumerations.get_mut(t))
                    {
                        items.push((
                            get("name").unwrap_or_default(),
                            get("value").unwrap_or_default().parse()?,
                        ));
                    }
                }
                _ if in_structure => {
                    let vr = get("valueReference").context("an unknown without valueReference")?;
                    let dependencies = get("dependencies").map(|s| {
                        s.split_whitespace()
                            .filter_map(|x| x.parse().ok())
                            .collect()
                    });
                    d.structure.push((tag, vr.parse()?, dependencies));
                    d.dependencies_kind.push(
                        get("dependenciesKind")
                            .map(|k| k.split_whitespace().map(String::from).collect()),
                    );
                }
                "Float32" | "Float64" | "Int8" | "UInt8" | "Int16" | "UInt16" | "Int32"
                | "UInt32" | "Int64" | "UInt64" | "Boolean" | "String" | "Binary" | "Clock"
                | "Enumeration"
                    if attributes.contains_key("valueReference") =>
                {
                    d.variables.push(Variable3 {
                        name: get("name").unwrap_or_default(),
                        value_reference: get("valueReference").unwrap_or_default().parse()?,
                        type_name: tag,
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        variability: get("variability").unwrap_or_else(|| "continuous".into()),
                        start: get("start"),
                        min: get("min").and_then(|x| x.parse().ok()),
                        max: get("max").and_then(|x| x.parse().ok()),
                        declared_type: get("declaredType"),
                        derivative: get("derivative").and_then(|x| x.parse().ok()),
                        dimensions: Vec::new(),
                        initial: get("initial"),
                        clocks: get("clocks")
                            .map(|c| {
                                c.split_whitespace()
                                    .filter_map(|x| x.parse().ok())
                                    .collect()
                            })
                            .unwrap_or_default(),
                        interval_variability: get("intervalVariability"),
                    });
                }
                _ => {}
            }
        }
        Ok(d)
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Result<&Variable3> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .with_context(|| format!("no variable {name}"))
    }

    /// The entries of ModelStructure element `element`.
    pub fn unknowns<'a>(
        &'a self,
        element: &'a str,
    ) -> impl Iterator<Item = (u32, Option<&'a [u32]>)> + 'a {
        self.structure
            .iter()
            .filter(move |(tag, _, _)| tag == element)
            .map(|(_, vr, deps)| (*vr, deps.as_deref()))
    }

    /// A capability flag of `<CoSimulation>` (of the first interface if
    /// the FMU offers no Co-Simulation).
    pub fn flag(&self, name: &str) -> bool {
        let attributes = match self.interface(Interface3::CoSimulation) {
            Some(a) => Some(a),
            None => self.interfaces.first().map(|(_, a)| a),
        };
        attributes.is_some_and(|a| a.get(name).is_some_and(|v| v == "true"))
    }

    /// The attributes of `interface`, if the FMU offers it.
    pub fn interface(&self, interface: Interface3) -> Option<&HashMap<String, String>> {
        self.interfaces
            .iter()
            .find(|(i, _)| *i == interface)
            .map(|(_, a)| a)
    }

    /// A capability flag of `interface` (false if absent or not offered).
    pub fn flag_of(&self, interface: Interface3, name: &str) -> bool {
        self.interface(interface)
            .is_some_and(|a| a.get(name).is_some_and(|v| v == "true"))
    }

    /// The variable of value reference `vr`.
    pub fn variable_by_vr(&self, vr: u32) -> Option<&Variable3> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The number of values of `v`: 1 for a scalar, else the product of its
    /// dimensions, a structural parameter's at its start value (FMI 3.0
    /// 2.4.7.4; `sizes` overrides starts, by value reference).
    pub fn element_count(&self, v: &Variable3, sizes: &HashMap<u32, u64>) -> Result<usize> {
        let mut n = 1usize;
        for dimension in &v.dimensions {
            let size = match *dimension {
                Dimension::Fixed(size) => size,
                Dimension::Parameter(vr) => match sizes.get(&vr) {
                    Some(&size) => size,
                    None => self
                        .variable_by_vr(vr)
                        .and_then(|p| p.start.as_deref())
                        .and_then(|s| s.trim().parse().ok())
                        .with_context(|| {
                            format!(
                                "{}: its dimension's parameter (vr {vr}) has no start value",
                                v.name
                            )
                        })?,
                },
            };
            n = n.saturating_mul(usize::try_from(size)?);
        }
        Ok(n)
    }
}

/// fmi3ClockUpdateCallback: nothing to do (the checker polls the clocks).
extern "C" fn clock_update(_env: *mut c_void) {}

/// fmi3LockPreemptionCallback and fmi3UnlockPreemptionCallback: one task
/// runs at a time here, so there is nothing to lock.
extern "C" fn preemption() {}

/// An FMI 3.0 FMU unpacked and its binary loaded.
pub struct Fmu3 {
    /// What its modelDescription.xml says.
    pub description: Description3,
    /// The .fmu file.
    pub path: PathBuf,
    /// The FMI 3.0 functions of its binary.
    pub api: Fmi3Api,
    /// Where its instances' log messages go.
    pub sink: Box<LogSink>,
    missing: Vec<&'static str>,
    token: CString,
    /// resourcePath: the unpacked `resources` folder, an absolute path with
    /// a trailing separator (FMI 3.0 2.3.1, fmi3InstantiateXXX).
    resources: CString,
    _library: Library,
    _dir: tempfile::TempDir,
}

/// The FMI 3.0 log callback: the message into the `LogSink` behind `env`.
///
/// # Safety
/// `env` is NULL or the `LogSink` this importer passed as instanceEnvironment;
/// `category` and `message` are NULL or C strings (FMI 3.0 2.3.1).
pub unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU passes C strings (FMI 3.0 2.3.1).
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        // SAFETY: env is the LogSink this importer handed to fmi3Instantiate*.
        let sink = unsafe { &*(env as *const LogSink) };
        sink.record("", status, &text(category), &text(message));
    });
}

impl Fmu3 {
    /// Unpacks `path` into a temporary folder and loads its binary; one
    /// that lacks a function of the API is refused.
    pub fn load(path: &Path) -> Result<Self> {
        let fmu = Self::load_allowing_missing(path)?;
        match fmu.missing.first() {
            Some(first) => anyhow::bail!("{}: symbol {first} missing", path.display()),
            None => Ok(fmu),
        }
    }

    /// [`Self::load`], but a function the binary lacks is a stub that ends
    /// the process when called, and [`Self::missing_functions`] names them
    /// (as `importer::Fmu::load_allowing_missing`).
    pub fn load_allowing_missing(path: &Path) -> Result<Self> {
        let xml = crate::importer::read_model_description(path)?;
        let description =
            Description3::parse(&xml).with_context(|| format!("{}", path.display()))?;
        let dir = crate::importer::extraction_folder()?;
        let file =
            std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
        zip::ZipArchive::new(file)
            .and_then(|mut archive| archive.extract(dir.path()))
            .map_err(|e| anyhow::anyhow!("cannot unpack {}: {e}", path.display()))?;
        let binary = crate::importer::binary_in_archive(true, &description.model_identifier);
        let library = crate::importer::load_binary(path, dir.path(), &binary)?;
        // SAFETY: an FMI 3.0 binary: its symbols have the types of fmi3FunctionTypes.h.
        let (api, missing) = unsafe { Fmi3Api::load_lenient(&library) };
        let resources = format!("{}/resources/", dir.path().display());
        Ok(Self {
            token: CString::new(description.instantiation_token.clone())?,
            resources: CString::new(resources)?,
            description,
            path: path.to_owned(),
            api,
            sink: LogSink::new(false),
            missing,
            _library: library,
            _dir: dir,
        })
    }

    /// The functions of the API the binary does not export.
    pub fn missing_functions(&self) -> &[&'static str] {
        &self.missing
    }

    /// The value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> Result<u32> {
        Ok(self.description.variable(name)?.value_reference)
    }

    /// The state that the derivative `name` is the derivative of.
    pub fn derivative_of(&self, name: &str) -> Option<u32> {
        self.description.variable(name).ok()?.derivative
    }

    fn env(&self) -> *mut c_void {
        &*self.sink as *const LogSink as *mut c_void
    }

    /// The messages since the last call.
    pub fn take_log(&self) -> Vec<String> {
        self.sink.take()
    }

    /// A new Co-Simulation instance (no event mode, no intermediate update).
    pub fn instantiate_cs(&self, name: &str) -> Result<Instance3<'_>> {
        self.co_simulation(name, false)
    }

    /// A new Co-Simulation instance with eventModeUsed = true (FMI 3.0 4.2:
    /// for an FMU that declares hasEventMode).
    pub fn instantiate_cs_with_event_mode(&self, name: &str) -> Result<Instance3<'_>> {
        self.co_simulation(name, true)
    }

    fn co_simulation(&self, name: &str, event_mode_used: bool) -> Result<Instance3<'_>> {
        let name_c = CString::new(name)?;
        // SAFETY: the arguments of fmi3InstantiateCoSimulation, alive during the call.
        let c = unsafe {
            (self.api.instantiate_co_simulation)(
                name_c.as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ptr(),
                false,
                false,
                event_mode_used,
                false,
                null(),
                0,
                self.env(),
                Some(log_message),
                null(),
            )
        };
        self.instance(c)
    }

    /// A new Model Exchange instance.
    pub fn instantiate_me(&self, name: &str) -> Result<Instance3<'_>> {
        let name_c = CString::new(name)?;
        // SAFETY: the arguments of fmi3InstantiateModelExchange, alive during the call.
        let c = unsafe {
            (self.api.instantiate_model_exchange)(
                name_c.as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ptr(),
                false,
                false,
                self.env(),
                Some(log_message),
            )
        };
        self.instance(c)
    }

    /// A new Scheduled Execution instance, with callbacks that do nothing
    /// (FMI 3.0 5.2.1: the FMU may call them; this importer schedules no
    /// task of its own).
    pub fn instantiate_se(&self, name: &str) -> Result<Instance3<'_>> {
        let name_c = CString::new(name)?;
        // SAFETY: the arguments of fmi3InstantiateScheduledExecution, alive
        // during the call; the callbacks are plain functions.
        let c = unsafe {
            (self.api.instantiate_scheduled_execution)(
                name_c.as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ptr(),
                false,
                false,
                self.env(),
                Some(log_message),
                clock_update as *const c_void,
                preemption as *const c_void,
                preemption as *const c_void,
            )
        };
        self.instance(c)
    }

    /// The interfaces this FMU offers.
    pub fn offers(&self, interface: Interface3) -> bool {
        self.description.interface(interface).is_some()
    }

    fn instance(&self, c: Instance) -> Result<Instance3<'_>> {
        if c.is_null() {
            bail!("instantiation refused: {}", self.take_log().join("; "));
        }
        Ok(Instance3 { fmu: self, c })
    }
}

/// fmi3OK as a constant for callers comparing statuses.
pub const OK: Status = FMI3_OK;

#[cfg(test)]
mod tests {
    use super::*;

    /// A Scheduled-Execution-only description with an array whose size a
    /// structural parameter fixes, a String start as a child element and
    /// a dependenciesKind (FMI 3.0 2.4.1, 2.4.7.4, 2.4.8).
    #[test]
    fn interfaces_dimensions_and_structure_are_read() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}">
          <ScheduledExecution modelIdentifier="Clocks"/>
          <DefaultExperiment stepSize="0.5"/>
          <ModelVariables>
            <UInt64 name="n" valueReference="2" causality="structuralParameter" variability="fixed" start="3"/>
            <Float64 name="x" valueReference="11" causality="output"><Dimension valueReference="2"/><Dimension start="2"/></Float64>
            <String name="s" valueReference="29" causality="input"><Start value="Set me!"/></String>
            <Clock name="c" valueReference="1001" causality="input" intervalVariability="countdown" clocks="7"/>
          </ModelVariables>
          <ModelStructure><Output valueReference="11" dependencies="29" dependenciesKind="discrete"/></ModelStructure>
        </fmiModelDescription>"#;
        let d = Description3::parse(xml).unwrap();
        assert_eq!(d.model_identifier, "Clocks");
        assert!(d.interface(Interface3::ScheduledExecution).is_some());
        assert!(d.interface(Interface3::CoSimulation).is_none() && !d.model_exchange);
        assert_eq!(d.default_step_size, Some(0.5));
        let x = d.variable("x").unwrap();
        assert_eq!(x.dimensions, [Dimension::Parameter(2), Dimension::Fixed(2)]);
        assert_eq!(d.element_count(x, &HashMap::new()).unwrap(), 6);
        assert_eq!(d.element_count(x, &HashMap::from([(2, 5)])).unwrap(), 10);
        assert_eq!(d.variable("s").unwrap().start.as_deref(), Some("Set me!"));
        let c = d.variable("c").unwrap();
        assert_eq!(
            (c.clocks.as_slice(), c.interval_variability.as_deref()),
            (&[7][..], Some("countdown"))
        );
        assert_eq!(d.dependencies_kind, [Some(vec!["discrete".to_string()])]);
    }
}
