//! A small FMI 2.0 importer over the C API (libloading), Co-Simulation and
//! Model Exchange: what the checker drives an FMU with, and what a master
//! can use to run the shipped binary itself rather than link the model.

mod archive;
mod description;
mod log;
mod model_exchange;
mod more_values;

pub use archive::{
    archive_files, binary_in_archive, extraction_folder, extraction_root, file_uri,
    gather_extraction_folders, load_binary, read_model_description, remove_extraction_folders,
    xml_error,
};
pub use description::{ImportedDescription, ImportedUnknown, ImportedVariable, TypedValue};
pub use log::{callbacks, LogSink};
pub use model_exchange::DiscreteStates;

use anyhow::{bail, Context, Result};
use libloading::Library;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use crate::fmi2_api::Status;
pub use crate::fmi2_api::{CallbackFunctions, Component, Fmi2Api, Fmi2ModelExchangeApi};

pub use crate::fmi2_api::status::{OK, WARNING};

unsafe extern "C" {
    fn fmu_check_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    unsafe { libc_calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    unsafe { libc_free(p) }
}

unsafe extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(n: usize, size: usize) -> *mut c_void;
    #[link_name = "free"]
    fn libc_free(p: *mut c_void);
}

/// What an instance's log messages echo to stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogLevel {
    /// Nothing echoed (messages are still kept for error reports).
    #[default]
    Off,
    /// Warnings, discards and errors: what the FMU sends with logging off.
    Warnings,
    /// Everything: logging on at instantiation and every category, so every call is traced.
    All,
}

/// `true`: echo everything (the old on/off switch); `false`: nothing.
impl From<bool> for LogLevel {
    fn from(echo_all: bool) -> Self {
        if echo_all {
            LogLevel::All
        } else {
            LogLevel::Off
        }
    }
}

impl LogLevel {
    /// fmi2Instantiate's loggingOn.
    fn logging_on(self) -> bool {
        self == LogLevel::All
    }
}

/// An FMU unpacked and its binary loaded.
pub struct Fmu {
    /// What its modelDescription.xml says.
    pub description: ImportedDescription,
    /// The .fmu file.
    pub path: PathBuf,
    functions: Fmi2Api,
    model_exchange: Option<Fmi2ModelExchangeApi>,
    missing: Vec<&'static str>,
    _library: Library,
    _dir: tempfile::TempDir,
    /// Every instance's log sink and callbacks, kept while the binary is
    /// loaded (dropped after `_library`, fields drop in order): an FMU that
    /// logs through a stale componentEnvironment (a global copy of its
    /// first instance's callbacks) then reaches a sink still there, not
    /// freed memory whose "lock" may never open. A few words per instance.
    logging: std::sync::Mutex<Vec<KeptLogging>>,
}

/// One instance's sink and the callbacks that point to it.
struct KeptLogging {
    _sink: Box<LogSink>,
    _callbacks: Box<CallbackFunctions>,
}

// SAFETY: only held to be freed; the FMU reaches both through the pointers
// it was given, never through this handle.
unsafe impl Send for KeptLogging {}

impl Fmu {
    /// Unpacks `path` (a .fmu) into a temporary folder and loads
    /// `binaries/linux64/<modelIdentifier>.so`.
    /// A binary that lacks a function of the API is refused.
    pub fn load(path: &Path) -> Result<Self> {
        let fmu = Self::load_allowing_missing(path)?;
        match fmu.missing.first() {
            Some(first) => bail!("{}: symbol {first} missing", path.display()),
            None => Ok(fmu),
        }
    }

    /// [`Self::load`], but a function the binary does not export is a stub
    /// that ends the process when called (`fmi2_api::missing_function`), and
    /// [`Self::missing_functions`] names them: what the checker uses, to
    /// report them and still probe the rest.
    pub fn load_allowing_missing(path: &Path) -> Result<Self> {
        let xml = read_model_description(path)?;
        let description =
            ImportedDescription::parse(&xml).with_context(|| format!("{}", path.display()))?;
        let dir = extraction_folder()?;
        let file =
            std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
        zip::ZipArchive::new(file)
            .and_then(|mut archive| archive.extract(dir.path()))
            .map_err(|e| anyhow::anyhow!("cannot unpack {}: {e}", path.display()))?;
        let binary = binary_in_archive(false, &description.model_identifier);
        let library = load_binary(path, dir.path(), &binary)?;
        let (functions, mut missing) = unsafe { Fmi2Api::load_lenient(&library) };
        let model_exchange = match description.model_exchange {
            Some(_) => {
                let (api, also) = unsafe { Fmi2ModelExchangeApi::load_lenient(&library) };
                missing.extend(also);
                Some(api)
            }
            None => None,
        };
        Ok(Self {
            description,
            path: path.to_owned(),
            functions,
            model_exchange,
            missing,
            _library: library,
            _dir: dir,
            logging: Default::default(),
        })
    }

    /// The functions of the API (common, Co-Simulation, and Model Exchange
    /// if declared) the binary does not export.
    pub fn missing_functions(&self) -> &[&'static str] {
        &self.missing
    }

    /// The binary's FMI 2.0 functions, for callers that drive the C API
    /// directly (the fuzzer, the checker, raw tests).
    pub fn api(&self) -> &Fmi2Api {
        &self.functions
    }

    /// The model-exchange functions, if the FMU declares `<ModelExchange>`.
    pub fn model_exchange_api(&self) -> Result<&Fmi2ModelExchangeApi> {
        self.model_exchange.as_ref().with_context(|| {
            format!(
                "{} declares no <ModelExchange>",
                self.description.model_identifier
            )
        })
    }

    /// A symbol of the FMU's binary, for tests that call the C API directly.
    ///
    /// # Safety
    /// `T` must be the symbol's true type.
    pub unsafe fn raw_symbol<T: Copy>(&self, name: &str) -> Result<T> {
        Ok(unsafe {
            *self
                ._library
                .get::<T>(name.as_bytes())
                .with_context(|| format!("symbol {name} missing"))?
        })
    }

    /// The value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> Result<u32> {
        Ok(self.description.variable(name)?.value_reference)
    }

    /// A new co-simulation instance; `echo_log` traces every call on stderr.
    pub fn instantiate(&self, instance_name: &str, echo_log: bool) -> Result<Slave<'_>> {
        self.instantiate_logging(instance_name, LogLevel::from(echo_log))
    }

    /// A new co-simulation instance whose messages of `level` echo on stderr.
    pub fn instantiate_logging(&self, instance_name: &str, level: LogLevel) -> Result<Slave<'_>> {
        self.instantiate_as(instance_name, level, crate::fmi2_api::CO_SIMULATION)
    }

    /// A new model-exchange instance (its solver calls are on [`Slave`] too).
    pub fn instantiate_model_exchange(
        &self,
        instance_name: &str,
        level: LogLevel,
    ) -> Result<Slave<'_>> {
        self.model_exchange_api()?;
        self.instantiate_as(instance_name, level, crate::fmi2_api::MODEL_EXCHANGE)
    }

    /// Whether the description says canBeInstantiatedOnlyOncePerProcess
    /// (FMI 2.0 3.3.1, 4.3.1), on either interface.
    pub fn once_per_process(&self) -> bool {
        let flag = "canBeInstantiatedOnlyOncePerProcess";
        self.description.capability(flag)
            || self
                .description
                .model_exchange
                .as_ref()
                .is_some_and(|a| a.get(flag).is_some_and(|v| v == "true"))
    }

    fn instantiate_as(
        &self,
        instance_name: &str,
        level: LogLevel,
        fmu_type: c_int,
    ) -> Result<Slave<'_>> {
        // The capability binds the importer: never a second instance in a
        // process of an FMU that says it cannot have one.
        if self.once_per_process() {
            let mut made = INSTANTIATED_ONCE.lock().unwrap_or_else(|e| e.into_inner());
            let id = &self.description.model_identifier;
            if made.contains(id) {
                return Err(OncePerProcess.into());
            }
            made.push(id.clone());
        }
        // Kept in `self.logging` until the binary is unloaded (its messages
        // are freed with the instance): see the field.
        let kept_sink = LogSink::with_level(level);
        // SAFETY: the box's contents never move and live in self.logging
        // until `self` is dropped; the Slave made below borrows `self`.
        let sink: &LogSink = unsafe { &*(&*kept_sink as *const LogSink) };
        let kept_callbacks = Box::new(callbacks(sink));
        let callbacks: *const CallbackFunctions = &*kept_callbacks;
        self.logging
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(KeptLogging {
                _sink: kept_sink,
                _callbacks: kept_callbacks,
            });
        let name = CString::new(instance_name)?;
        let guid = CString::new(self.description.guid.clone())?;
        // fmuResourceLocation: the URI of the unpacked resources folder (FMUs
        // such as pythonfmu's load their code from there; FMI 2.0 2.1.6).
        let resources = CString::new(file_uri(&self._dir.path().join("resources")))?;
        let c = unsafe {
            (self.functions.instantiate)(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                resources.as_ptr(),
                callbacks,
                0,
                c_int::from(level.logging_on()),
            )
        };
        if c.is_null() {
            bail!(
                "fmi2Instantiate of {} failed: {}",
                self.description.model_identifier,
                sink.messages().join("; ")
            );
        }
        let slave = Slave {
            fmu: self,
            component: c,
            sink,
        };
        if level == LogLevel::All {
            // loggingOn leaves the call trace off.
            slave.trace_every_call();
        }
        Ok(slave)
    }
}

/// The model identifiers of the FMUs instantiable only once per process of
/// which this process made an instance. (Locked only here, never while an
/// FMU runs.)
static INSTANTIATED_ONCE: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// The error of a second instantiation, in one process, of an FMU that
/// declares canBeInstantiatedOnlyOncePerProcess: the importer does not make
/// it (a caller that needs a second instance needs another process).
#[derive(Debug)]
pub struct OncePerProcess;

impl std::fmt::Display for OncePerProcess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the FMU can be instantiated only once per process (canBeInstantiatedOnlyOncePerProcess) and this process made an instance already"
        )
    }
}

impl std::error::Error for OncePerProcess {}

/// Whether `error` (or what it wraps) is [`OncePerProcess`].
pub fn is_once_per_process(error: &anyhow::Error) -> bool {
    error.chain().any(|e| e.is::<OncePerProcess>())
}

/// A call the FMU answered with fmi2Discard, fmi2Error or fmi2Fatal: the
/// FMU's answer, which a caller can tell from the importer's own errors.
#[derive(Debug, Clone)]
pub struct Refusal {
    /// The function called, `fmi2DoStep`.
    pub function: String,
    /// `fmi2Error`.
    pub status: &'static str,
    /// The FMU's last log message, if it gave one.
    pub message: Option<String>,
    /// Its model identifier.
    pub model_identifier: String,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.message {
            Some(message) => write!(f, "{message}"),
            None => write!(
                f,
                "{} of {} returned {} without a message",
                self.function, self.model_identifier, self.status
            ),
        }
    }
}

impl std::error::Error for Refusal {}

/// The [`Refusal`] in `error`'s chain, if the FMU refused a call.
pub fn refusal(error: &anyhow::Error) -> Option<&Refusal> {
    error.chain().find_map(|e| e.downcast_ref::<Refusal>())
}

/// One instance. Freed on drop.
pub struct Slave<'a> {
    fmu: &'a Fmu,
    component: Component,
    sink: &'a LogSink,
}

// SAFETY: an FMU instance may be called from any thread as long as calls do
// not overlap (FMI 2.0 forbids only concurrent calls on one instance); a
// Slave is used through &mut self, so calls on it never overlap.
unsafe impl Send for Slave<'_> {}

impl Slave<'_> {
    #[inline]
    fn check(&self, function: &str, status: Status) -> Result<()> {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            self.failed(function, status)
        }
    }

    /// The error of a call that failed: kept out of line, so that the
    /// check of every successful call is one comparison.
    #[cold]
    #[inline(never)]
    fn failed(&self, function: &str, status: Status) -> Result<()> {
        let log = self.sink.last_message().unwrap_or_default();
        let status_name = match status {
            2 => "fmi2Discard",
            3 => "fmi2Error",
            4 => "fmi2Fatal",
            5 => "fmi2Pending",
            _ => "an unknown status",
        };
        // The FMU's own message says what is wrong; the call and status only
        // when it said nothing.
        let message = match log.split_once(": ") {
            Some((_, message)) if !message.is_empty() => Some(message.to_owned()),
            _ => None,
        };
        Err(Refusal {
            function: function.to_owned(),
            status: status_name,
            message,
            model_identifier: self.fmu.description.model_identifier.clone(),
        }
        .into())
    }

    /// The FMU of this instance.
    pub fn fmu(&self) -> &Fmu {
        self.fmu
    }

    /// The instance, for calls through [`Fmu::api`].
    pub fn component(&self) -> Component {
        self.component
    }

    /// The instance's log messages so far (a copy).
    pub fn log_messages(&self) -> Vec<String> {
        self.sink.messages()
    }

    /// fmi2SetupExperiment: no tolerance, start time `start`, stop time `stop` if given.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        let s = unsafe {
            (self.fmu.functions.setup_experiment)(
                self.component,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.fmu.functions.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.fmu.functions.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        let s = unsafe { (self.fmu.functions.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> Result<()> {
        let s = unsafe { (self.fmu.functions.reset)(self.component) };
        self.check("fmi2Reset", s)?;
        if self.sink.echo_all() {
            // fmi2Reset returns to the categories of instantiation, which
            // leave the call trace off.
            self.trace_every_call();
        }
        Ok(())
    }

    /// Every log category on (nCategories = 0, FMI 2.0 2.1.5), the call
    /// trace (logAll) included.
    fn trace_every_call(&self) {
        unsafe { (self.fmu.functions.set_debug_logging)(self.component, 1, 0, std::ptr::null()) };
    }

    /// fmi2GetReal of `vrs` into `values`.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let s = unsafe {
            (self.fmu.functions.get_real)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetReal", s)
    }

    /// fmi2GetReal of one value reference.
    pub fn get_real1(&mut self, vr: u32) -> Result<f64> {
        let mut v = [0.0];
        self.get_real(&[vr], &mut v)?;
        Ok(v[0])
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let s = unsafe {
            (self.fmu.functions.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let v: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        let s = unsafe {
            (self.fmu.functions.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), v.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let s = unsafe {
            (self.fmu.functions.set_integer)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
            )
        };
        self.check("fmi2SetInteger", s)
    }

    /// Sets a parameter by name from text: "true"/"false" for Booleans,
    /// a number for Reals and Integers, an item name (or its number) for
    /// enumerations.
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<()> {
        let v = self.fmu.description.variable(name)?;
        let vr = [v.value_reference];
        match v.parse_value(value)? {
            TypedValue::Real(x) => self.set_real(&vr, &[x]),
            TypedValue::Boolean(b) => self.set_boolean(&vr, &[b]),
            TypedValue::Integer(x) => self.set_integer(&vr, &[x]),
        }
    }

    /// The instance's FMU state, serialized (a checkpoint).
    pub fn serialize_state(&mut self) -> Result<Vec<u8>> {
        let f = &self.fmu.functions;
        let mut state = std::ptr::null_mut();
        self.check("fmi2GetFMUstate", unsafe {
            (f.get_fmu_state)(self.component, &mut state)
        })?;
        let mut size = 0;
        let mut result = self.check("fmi2SerializedFMUstateSize", unsafe {
            (f.serialized_fmu_state_size)(self.component, state, &mut size)
        });
        let mut bytes = vec![0u8; size];
        if result.is_ok() {
            result = self.check("fmi2SerializeFMUstate", unsafe {
                (f.serialize_fmu_state)(
                    self.component,
                    state,
                    bytes.as_mut_ptr() as *mut c_char,
                    size,
                )
            });
        }
        unsafe { (f.free_fmu_state)(self.component, &mut state) };
        result.map(|_| bytes)
    }

    /// Restores a checkpoint written by [`Self::serialize_state`], possibly by another process.
    pub fn restore_serialized_state(&mut self, bytes: &[u8]) -> Result<()> {
        let f = &self.fmu.functions;
        let mut state = std::ptr::null_mut();
        self.check("fmi2DeSerializeFMUstate", unsafe {
            (f.deserialize_fmu_state)(
                self.component,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut state,
            )
        })?;
        let result = self.check("fmi2SetFMUstate", unsafe {
            (f.set_fmu_state)(self.component, state)
        });
        unsafe { (f.free_fmu_state)(self.component, &mut state) };
        result
    }

    /// fmi2DoStep from `t` over `h` (newStep true).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let s = unsafe { (self.fmu.functions.do_step)(self.component, t, h, 1) };
        self.check("fmi2DoStep", s)
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        unsafe { (self.fmu.functions.free_instance)(self.component) };
        // The messages go with the instance; the sink stays (see instantiate_as).
        self.sink.take();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FMI 2.0 2.1.5 lets an FMU call the logger from any of its threads:
    /// every message is kept, none twice, while the checker takes them.
    #[test]
    fn a_sink_keeps_every_message_of_threads_logging_at_once() {
        let sink = LogSink::new(false);
        let mut taken = Vec::new();
        std::thread::scope(|scope| {
            for t in 0..4 {
                let sink = &sink;
                scope.spawn(move || {
                    for i in 0..1000 {
                        sink.record("m", OK, "logAll", &format!("{t}/{i}"));
                    }
                });
            }
            for _ in 0..100 {
                taken.extend(sink.take());
            }
        });
        taken.extend(sink.take());
        taken.sort();
        taken.dedup();
        assert_eq!(taken.len(), 4000);
        // Oldest first within one thread's messages.
        sink.record("m", OK, "logAll", "first");
        sink.record("m", OK, "logAll", "second");
        assert_eq!(
            sink.last_message().as_deref(),
            Some("[m] logAll status 0: second")
        );
        assert_eq!(
            sink.take(),
            ["[m] logAll status 0: first", "[m] logAll status 0: second"]
        );
    }
}
