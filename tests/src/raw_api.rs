//! The raw FMI 2.0 C API of a bundled FMU, for tests that call it directly
//! with bad arguments.

#![allow(
    clippy::missing_safety_doc,
    clippy::type_complexity,
    clippy::not_unsafe_ptr_arg_deref
)]

use mrf_tools::importer::{CallbackFunctions, Fmu, LogSink};
use std::ffi::{c_char, c_int, c_uint, c_void, CString};
use std::ptr::null;

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;

/// The raw C API of one loaded FMU, with a logger that records messages.
pub struct Api {
    pub fmu: Fmu,
    pub sink: Box<LogSink>,
    pub callbacks: Box<CallbackFunctions>,
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    pub free: unsafe extern "C" fn(Component),
    pub setup: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    pub enter: unsafe extern "C" fn(Component) -> Status,
    pub exit: unsafe extern "C" fn(Component) -> Status,
    pub reset: unsafe extern "C" fn(Component) -> Status,
    pub terminate: unsafe extern "C" fn(Component) -> Status,
    pub get_real: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status,
    pub set_real: unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status,
    pub get_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status,
    pub set_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    pub set_boolean: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status,
    pub do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
    pub set_debug_logging:
        unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status,
    pub get_real_status: unsafe extern "C" fn(Component, c_int, *mut f64) -> Status,
    pub get_status: unsafe extern "C" fn(Component, c_int, *mut Status) -> Status,
    pub get_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    pub set_fmu_state: unsafe extern "C" fn(Component, *mut c_void) -> Status,
    pub free_fmu_state: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status,
    pub get_directional_derivative: unsafe extern "C" fn(
        Component,
        *const c_uint,
        usize,
        *const c_uint,
        usize,
        *const f64,
        *mut f64,
    ) -> Status,
    pub get_output_derivatives:
        unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int, *mut f64) -> Status,
    pub set_input_derivatives:
        unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int, *const f64) -> Status,
}

impl Api {
    pub fn load(path: std::path::PathBuf) -> Self {
        let fmu = Fmu::load(&path).unwrap();
        let sink = LogSink::new(false);
        let callbacks = Box::new(CallbackFunctions::new(&sink));
        unsafe {
            Self {
                instantiate: fmu.raw_symbol("fmi2Instantiate").unwrap(),
                free: fmu.raw_symbol("fmi2FreeInstance").unwrap(),
                setup: fmu.raw_symbol("fmi2SetupExperiment").unwrap(),
                enter: fmu.raw_symbol("fmi2EnterInitializationMode").unwrap(),
                exit: fmu.raw_symbol("fmi2ExitInitializationMode").unwrap(),
                terminate: fmu.raw_symbol("fmi2Terminate").unwrap(),
                reset: fmu.raw_symbol("fmi2Reset").unwrap(),
                get_real: fmu.raw_symbol("fmi2GetReal").unwrap(),
                set_real: fmu.raw_symbol("fmi2SetReal").unwrap(),
                get_integer: fmu.raw_symbol("fmi2GetInteger").unwrap(),
                set_integer: fmu.raw_symbol("fmi2SetInteger").unwrap(),
                set_boolean: fmu.raw_symbol("fmi2SetBoolean").unwrap(),
                do_step: fmu.raw_symbol("fmi2DoStep").unwrap(),
                set_debug_logging: fmu.raw_symbol("fmi2SetDebugLogging").unwrap(),
                get_real_status: fmu.raw_symbol("fmi2GetRealStatus").unwrap(),
                get_status: fmu.raw_symbol("fmi2GetStatus").unwrap(),
                get_fmu_state: fmu.raw_symbol("fmi2GetFMUstate").unwrap(),
                set_fmu_state: fmu.raw_symbol("fmi2SetFMUstate").unwrap(),
                free_fmu_state: fmu.raw_symbol("fmi2FreeFMUstate").unwrap(),
                get_directional_derivative: fmu.raw_symbol("fmi2GetDirectionalDerivative").unwrap(),
                get_output_derivatives: fmu.raw_symbol("fmi2GetRealOutputDerivatives").unwrap(),
                set_input_derivatives: fmu.raw_symbol("fmi2SetRealInputDerivatives").unwrap(),
                fmu,
                sink,
                callbacks,
            }
        }
    }

    pub fn guid(&self) -> CString {
        CString::new(self.fmu.description.guid.clone()).unwrap()
    }

    pub fn new_instance(&self) -> Component {
        let c = unsafe {
            (self.instantiate)(
                c"test".as_ptr(),
                1,
                self.guid().as_ptr(),
                null(),
                &*self.callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", self.sink.take());
        c
    }

    pub fn initialized(&self) -> Component {
        let c = self.new_instance();
        unsafe {
            assert_eq!((self.setup)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((self.enter)(c), OK);
            assert_eq!((self.exit)(c), OK, "{:?}", self.sink.take());
        }
        c
    }

    pub fn vr(&self, name: &str) -> c_uint {
        self.fmu.vr(name).unwrap()
    }

    /// Asserts the call returned fmi2Error and the log names `needle`.
    pub fn assert_refused(&self, status: Status, needle: &str) {
        let log = self.sink.take().join("\n");
        assert_eq!(status, ERROR, "expected fmi2Error; log: {log}");
        assert!(log.contains(needle), "log should mention {needle:?}: {log}");
        assert!(
            log.contains("logStatusError"),
            "logged under logStatusError: {log}"
        );
    }

    pub fn get1(&self, c: Component, vr: c_uint) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { (self.get_real)(c, &vr, 1, &mut v) },
            OK,
            "{:?}",
            self.sink.take()
        );
        v
    }
}
