//! One FMU instance: its state machine, values, model and logger.

use crate::calls::{Interface, fmi3_wording};
use crate::ffi::fmi3::Fmi3LogMessageCallback;
use crate::ffi::*;
use crate::fmu_state::Snapshot;
use crate::model::Model;
use crate::values::Values;
use model_description::{Causality, LOG_CATEGORIES, ModelDescription, ScalarType, Variable};
use std::any::TypeId;
use std::ffi::{CStr, CString};
use std::sync::{Arc, Mutex};

pub use crate::states::Category;
pub use crate::states::State;
pub(crate) use crate::states::categories_at_instantiation;

/// The variable table and what is derived from it (see [`FmuStatics::shared`]).
pub struct FmuStatics {
    /// The model's variable table, `Model::description()`.
    pub description: ModelDescription,
    /// Its GUID (FMI 2.0 guid, FMI 3.0 instantiationToken).
    pub guid: String,
    /// Each value reference's slot: what the get and set calls check, in one load.
    pub slots: Vec<Option<VarSlot>>,
    /// The number of continuous states (Model Exchange; 0 without).
    pub state_count: usize,
    /// The number of event indicators (Model Exchange).
    pub event_indicator_count: usize,
    /// Some variable is an array (FMI 3.0): the get and set calls count
    /// elements instead of taking one value per value reference.
    pub has_arrays: bool,
}

/// What fmi2Get* and fmi2Set* check of a variable, derived from its row of
/// the table (so the two cannot disagree) and packed for the hot path.
#[derive(Debug, Clone, Copy)]
pub struct VarSlot {
    /// Position in `description.variables`.
    pub index: usize,
    pub scalar_type: ScalarType,
    pub causality: Causality,
    /// The states in which it may be set, as bits (`calls::bit`).
    pub settable_in: u8,
    /// A Real's range, infinite where unbounded: values inside it pass without
    /// a look at the variable's row.
    pub min: f64,
    pub max: f64,
    /// A continuous state, or a state derivative (Model Exchange).
    pub continuous_state: bool,
    pub state_derivative: bool,
    /// An enumeration (an Integer in FMI 2.0, an Int64 in FMI 3.0).
    pub enumeration: bool,
    /// The independent variable: reading it returns the instance's time.
    pub independent: bool,
    /// The FMI 3.0 type (the enumerations: Enumeration).
    pub value_type: model_description::ValueType,
    /// FMI 2.0 has the variable (`Variable::fmi2_type`).
    pub in_fmi2: bool,
    /// The number of elements: 1 for a scalar (FMI 3.0 nValues).
    pub elements: usize,
    /// An array (FMI 3.0 `<Dimension>`), even of one element.
    pub array: bool,
}

impl VarSlot {
    fn new(index: usize, v: &Variable, continuous_state: bool) -> Self {
        use crate::calls::bit;
        let (lo, hi) = v.limits();
        // Between steps: an input in every running state; a tunable
        // parameter in Step Complete or Event Mode (FMI 2.0 3.2.3: not in
        // Continuous-Time Mode, where the solver is integrating).
        // In Continuous-Time Mode only continuous inputs (FMI 2.0 3.2.3:
        // discrete ones change at events only).
        let continuous_input = v.causality == Causality::Input
            && v.variability == model_description::Variability::Continuous;
        let settable_in = [
            (v.settable_before_initialization(), State::Instantiated),
            (
                v.settable_during_initialization(),
                State::InitializationMode,
            ),
            (v.settable_between_steps(), State::StepComplete),
            (v.settable_between_steps(), State::EventMode),
            (continuous_input, State::ContinuousTimeMode),
        ]
        .iter()
        .filter(|(ok, _)| *ok)
        .fold(0, |mask, (_, s)| mask | bit(*s));
        Self {
            index,
            scalar_type: v.scalar_type(),
            causality: v.causality,
            settable_in,
            min: lo.unwrap_or(f64::NEG_INFINITY),
            max: hi.unwrap_or(f64::INFINITY),
            continuous_state,
            state_derivative: v.derivative_of.is_some(),
            enumeration: matches!(v.kind, model_description::Kind::Enumeration { .. }),
            independent: v.causality == Causality::Independent,
            value_type: v.value_type(),
            in_fmi2: v.fmi2_type().is_some(),
            elements: 1,
            array: !v.dimensions.is_empty(),
        }
    }

    /// A finite Real within the range (the common case of fmi2SetReal).
    #[inline]
    pub fn accepts_real(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }
}

/// The texts the bundler reads through the `fmu_export_*` symbols.
pub struct ExportedTexts {
    /// The FMI 2.0 `modelDescription.xml`.
    pub xml: CString,
    /// The FMI 3.0 description; empty if the table cannot be one (it has no
    /// independent variable).
    pub xml3: CString,
    /// `documentation/index.html` of the FMI 2.0 FMU.
    pub html: CString,
    /// `documentation/index.html` of the FMI 3.0 FMU (FMI 3.0 names).
    pub html3: CString,
    /// The model identifier: the name of the binary and of the `.fmu`.
    pub model_identifier: CString,
}

impl ExportedTexts {
    /// The texts of model `M`, built from its description.
    pub fn new<M: Model>() -> Self {
        let d = FmuStatics::new::<M>().description;
        // A model writes its texts with FMI 2.0's names; the FMI 3.0 files
        // say them in FMI 3.0's (the GUID does not depend on them).
        let mut d3 = d.clone();
        let in_fmi3 = |text: &str| fmi3_wording(text, Interface::CoSimulation);
        d3.documentation_html = in_fmi3(&d.documentation_html);
        for v in &mut d3.variables {
            v.description = in_fmi3(&v.description);
        }
        Self {
            xml: c_string(d.to_xml()),
            xml3: c_string(d3.to_xml_fmi3().unwrap_or_default()),
            html: c_string(d.to_html()),
            html3: c_string(d3.to_html_fmi3()),
            model_identifier: c_string(d.model_identifier.clone()),
        }
    }
}

fn c_string(s: String) -> CString {
    CString::new(s.replace('\0', " ")).expect("NULs were replaced")
}

/// The variable table and what is derived from it, built at the first
/// fmi2Instantiate and shared, read-only, by the instances alive at the same
/// time (building it costs about a hundred microseconds). It holds no state
/// of any instance; the last fmi2FreeInstance releases it, so an unloaded
/// library leaves nothing allocated behind.
static SHARED: Mutex<Option<(TypeId, Arc<FmuStatics>)>> = Mutex::new(None);

/// The addresses of the live instances of this library. Only
/// fmi2Instantiate and fmi2FreeInstance touch it, so that a second
/// fmi2FreeInstance of the same pointer (a master's error the standard
/// leaves undefined, seen in masters' error paths) reads no freed memory:
/// an address not listed here is not dereferenced. Bookkeeping only: no
/// instance reads another's data through it.
static LIVE: Mutex<Vec<usize>> = Mutex::new(Vec::new());

/// Records `c` as a live instance (fmi2Instantiate).
pub(crate) fn register_live(c: *mut std::ffi::c_void) {
    LIVE.lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(c as usize);
}

/// Removes `c` from the live instances; false if it was not one (already
/// freed, or never ours), and then it must not be touched.
pub(crate) fn unregister_live(c: *mut std::ffi::c_void) -> bool {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    match live.iter().position(|&a| a == c as usize) {
        Some(i) => {
            live.swap_remove(i);
            if live.is_empty() {
                // Nothing of the library's heap outlives its last instance:
                // an unloaded library would leave the buffer behind.
                *live = Vec::new();
            }
            true
        }
        None => false,
    }
}

impl FmuStatics {
    /// The table of model `M`, shared with the other live instances: built
    /// when an instance is created while none of `M` is alive, immutable
    /// while shared, dropped with the last instance (`release_unused`).
    pub fn shared<M: Model>() -> Arc<FmuStatics> {
        let mut cache = SHARED.lock().unwrap_or_else(|e| e.into_inner());
        match &*cache {
            Some((id, statics)) if *id == TypeId::of::<M>() => statics.clone(),
            _ => {
                let statics = Arc::new(Self::new::<M>());
                *cache = Some((TypeId::of::<M>(), statics.clone()));
                statics
            }
        }
    }

    /// Drops the shared table once no instance uses it.
    pub fn release_unused() {
        let mut cache = SHARED.lock().unwrap_or_else(|e| e.into_inner());
        if cache
            .as_ref()
            .is_some_and(|(_, statics)| Arc::strong_count(statics) == 1)
        {
            *cache = None;
        }
    }

    /// The statics of model `M` (its description validated, the GUID, the
    /// slots); [`FmuStatics::shared`] keeps one per process while instances live.
    pub fn new<M: Model>() -> Self {
        let description = M::description();
        let guid = validated_guid::<M>(&description);
        let len = description
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        let states = description.continuous_states();
        let mut slots = vec![None; len];
        for (i, v) in description.variables.iter().enumerate() {
            let state = states.contains(&v.value_reference);
            let mut slot = VarSlot::new(i, v, state);
            slot.elements = v.element_count(&description);
            slots[v.value_reference as usize] = Some(slot);
        }
        Self {
            guid,
            slots,
            // An FMI 3.0 array state counts with its elements.
            state_count: states
                .iter()
                .filter_map(|&s| description.variable(s))
                .map(|v| v.element_count(&description))
                .sum(),
            event_indicator_count: description.number_of_event_indicators(),
            has_arrays: description
                .variables
                .iter()
                .any(|v| !v.dimensions.is_empty()),
            description,
        }
    }
}

/// A GUID is "{" + 36 characters + "}".
const GUID_LEN: usize = 38;

/// GUIDs of the model types met so far, in fixed-size storage (no heap, so
/// nothing is left allocated when the library is unloaded): the hash of the
/// interface costs some 90 us, the rest of an instance's table a third of that.
#[allow(clippy::type_complexity)]
static GUIDS: Mutex<[Option<(TypeId, [u8; GUID_LEN])>; 4]> = Mutex::new([None; 4]);

/// The table's GUID; the first time per model type the table is also
/// validated (it is the same table every time).
fn validated_guid<M: Model>(description: &ModelDescription) -> String {
    let id = TypeId::of::<M>();
    let mut known = GUIDS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, g)) = known.iter().flatten().find(|(t, _)| *t == id) {
        return String::from_utf8_lossy(g).into_owned();
    }
    if let Err(e) = description.validate() {
        panic!("model bug: invalid variable table: {e}");
    }
    let guid = description.guid();
    if let (Ok(bytes), Some(slot)) = (
        <[u8; GUID_LEN]>::try_from(guid.as_bytes()),
        known.iter_mut().find(|s| s.is_none()),
    ) {
        *slot = Some((id, bytes));
    }
    guid
}

/// Guards against a pointer that is not one of our instances (or one already
/// freed, as far as that can be detected).
pub(crate) const MAGIC: u64 = 0x464d_555f_4558_5032; // "FMU_EXP2"

/// The importer's logging callback, of the standard it instantiated through.
#[derive(Clone, Copy)]
pub(crate) enum Logger {
    Fmi2(Fmi2CallbackLogger),
    Fmi3(Fmi3LogMessageCallback),
}

pub(crate) struct Instance<M: Model> {
    pub magic: u64,
    pub statics: Arc<FmuStatics>,
    pub name: CString,
    pub environment: Fmi2ComponentEnvironment,
    /// The importer's callback; its standard is the one the instance was
    /// created through, and messages use that standard's names.
    pub logger: Option<Logger>,
    pub logging_on_at_instantiation: bool,
    /// Which of [`LOG_CATEGORIES`] go to the logger.
    pub categories: [bool; LOG_CATEGORIES.len()],
    pub interface: Interface,
    /// FMI 3.0 Co-Simulation created with eventModeUsed = true: Event Mode
    /// after initialization and between steps (kept by fmi3Reset).
    pub event_mode_used: bool,
    pub state: State,
    pub values: Values,
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// An input changed since the outputs were last computed.
    pub outputs_stale: bool,
    /// The unpacked resources folder the importer named at instantiation.
    pub resources: Option<std::path::PathBuf>,
    /// Co-Simulation: the model ended the simulation (terminateSimulation)
    /// during a step; fmi2GetBooleanStatus(fmi2Terminated) answers it.
    pub terminated: bool,
    /// The Strings and Binaries the last get handed out (FMI 2.0 2.1.7, FMI
    /// 3.0 2.2.6.2: valid until the next such call).
    pub handed_out: crate::values::HandedOut,
}

impl<M: Model> Instance<M> {
    pub fn new(
        statics: Arc<FmuStatics>,
        interface: Interface,
        name: CString,
        environment: Fmi2ComponentEnvironment,
        logger: Option<Logger>,
        logging_on: bool,
        resources: Option<std::path::PathBuf>,
    ) -> Self {
        let values = Values::from_description(&statics.description);
        let mut model = M::new(&values);
        model.set_interface(interface);
        model.set_resource_location(resources.as_deref());
        Self {
            resources,
            terminated: false,
            interface,
            event_mode_used: false,
            magic: MAGIC,
            statics,
            name,
            environment,
            logger,
            logging_on_at_instantiation: logging_on,
            categories: categories_at_instantiation(logging_on),
            state: State::Instantiated,
            values,
            model,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            handed_out: Default::default(),
            outputs_stale: true,
        }
    }

    /// The instance's state as a value (fmi2GetFMUstate).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            outputs_stale: self.outputs_stale,
            values: self.values.clone(),
            model: self.model.save_state(),
        }
    }

    /// Checks that `snapshot` can be restored: every parameter and input within
    /// its range, and a model the memory can be rebuilt from.
    pub fn check_snapshot(&self, snapshot: &Snapshot) -> Result<M, String> {
        if !snapshot
            .state
            .belongs_to(self.interface, self.event_mode_used)
        {
            return Err(format!(
                "the state was taken in state {:?}, which an instance of {:?} has not",
                snapshot.state, self.interface
            ));
        }
        for v in &self.description().variables {
            if matches!(
                v.causality,
                model_description::Causality::Parameter | model_description::Causality::Input
            ) && let Some(elements) = snapshot.values.elements(v.value_reference)
            {
                v.check_elements(&elements)?;
            }
        }
        let mut model = M::restore_state(&snapshot.values, &snapshot.model)?;
        model.set_interface(self.interface);
        model.set_resource_location(self.resources.as_deref());
        Ok(model)
    }

    /// fmi2SetFMUstate: everything as it was when the state was taken.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), String> {
        let model = self.check_snapshot(snapshot)?;
        self.model = model;
        self.values = snapshot.values.clone();
        self.state = snapshot.state;
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.stop_time = snapshot.stop_time;
        self.outputs_stale = snapshot.outputs_stale;
        self.terminated = false;
        Ok(())
    }

    /// Back to the state right after fmi2Instantiate.
    pub fn reset(&mut self) {
        self.values = Values::from_description(&self.statics.description);
        self.model = M::new(&self.values);
        self.model.set_interface(self.interface);
        self.model.set_resource_location(self.resources.as_deref());
        self.terminated = false;
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.outputs_stale = true;
        self.categories = categories_at_instantiation(self.logging_on_at_instantiation);
    }

    pub fn description(&self) -> &ModelDescription {
        &self.statics.description
    }

    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        self.logger.is_some() && self.categories[category as usize]
    }

    /// Sends `message` to the importer's logger if its category is on.
    pub fn log(&self, status: Fmi2Status, category: Category, message: &str) {
        let Some(logger) = self.logger else { return };
        if !self.enabled(category) {
            return;
        }
        let category_name = LOG_CATEGORIES[category as usize].0;
        let category_c = c_string(category_name.to_owned());
        match logger {
            Logger::Fmi2(logger) => {
                let message_c = c_string(message.to_owned());
                // The text goes in as the argument of "%s", never as the format: a
                // '%' in a message must not be read by printf.
                // SAFETY: the importer's logger (FMI 2.0), with C strings that live
                // until it returns.
                unsafe {
                    logger(
                        self.environment,
                        self.name.as_ptr(),
                        status,
                        category_c.as_ptr(),
                        c"%s".as_ptr(),
                        message_c.as_ptr(),
                    )
                };
            }
            Logger::Fmi3(log_message) => {
                // FMI 3.0 passes no instance name: it leads the message.
                let message_c = c_string(format!(
                    "{}: {}",
                    self.name.to_string_lossy(),
                    fmi3_wording(message, self.interface)
                ));
                // SAFETY: the importer's fmi3LogMessageCallback (FMI 3.0), with C
                // strings that live until it returns; the status codes are the same.
                unsafe {
                    log_message(
                        self.environment,
                        status,
                        category_c.as_ptr(),
                        message_c.as_ptr(),
                    )
                };
            }
        }
    }

    pub fn log_error(&self, message: &str) {
        self.log(FMI2_ERROR, Category::Error, message);
    }

    pub fn log_event(&self, message: &str) {
        self.log(FMI2_OK, Category::Events, message);
    }

    #[inline]
    pub fn log_call(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.log(FMI2_OK, Category::All, &message());
        }
    }

    pub fn log_discard(&self, message: &str) {
        self.log(FMI2_DISCARD, Category::Discard, message);
    }

    /// Sets the categories of fmi2SetDebugLogging; unknown names are refused
    /// before anything changes.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&CStr]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            let s = n.to_string_lossy();
            match LOG_CATEGORIES.iter().position(|(c, _)| *c == s) {
                Some(i) => idx.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
                    return Err(format!(
                        "unknown log category {s:?}; the categories are {}",
                        known.join(", ")
                    ));
                }
            }
        }
        if idx.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
        } else {
            for i in idx {
                self.categories[i] = on;
            }
        }
        Ok(())
    }
}
