//! The FMI 3.0 entry points of the shipped binaries, called the way an
//! importer does, with good and bad arguments: every refusal is fmi3Error
//! with a message in FMI 3.0's names, every promise of the FMI 3.0
//! description (dependencies, counts, adjoint derivatives) is what the
//! binary answers.

#![allow(clippy::type_complexity)]

use integration_tests::fmu3;
use std::ffi::{c_char, c_void, CStr};
use std::io::Read;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

const OK: i32 = 0;
const ERROR: i32 = 3;

type Instance = *mut c_void;
type LogMessage = unsafe extern "C" fn(*mut c_void, i32, *const c_char, *const c_char);

/// The messages of one FMU's instances.
struct Log(Mutex<Vec<String>>);

unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.0
        .lock()
        .unwrap()
        .push(format!("[{status}] {} {}", text(category), text(message)));
}

/// One FMI 3.0 FMU: its extracted files, its library, its description.
struct Fmu3 {
    _dir: tempfile::TempDir,
    lib: libloading::Library,
    xml: String,
    token: std::ffi::CString,
    log: Box<Log>,
}

impl Fmu3 {
    fn load(name: &str) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu3(name)).unwrap()).unwrap();
        archive.extract(dir.path()).unwrap();
        let mut xml = String::new();
        std::fs::File::open(dir.path().join("modelDescription.xml"))
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        let id = name.trim_end_matches(".fmu");
        let so = dir.path().join(format!("binaries/x86_64-linux/{id}.so"));
        let lib = unsafe { libloading::Library::new(so) }.unwrap();
        let token = attribute(&xml, "instantiationToken");
        Self {
            _dir: dir,
            lib,
            token: std::ffi::CString::new(token).unwrap(),
            xml,
            log: Box::new(Log(Mutex::new(Vec::new()))),
        }
    }

    fn f<T: Copy>(&self, name: &str) -> T {
        *unsafe { self.lib.get::<T>(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    fn env(&self) -> *mut c_void {
        &*self.log as *const Log as *mut c_void
    }

    fn take_log(&self) -> String {
        std::mem::take(&mut *self.log.0.lock().unwrap()).join("\n")
    }

    /// fmi3InstantiateCoSimulation with the given eventModeUsed and required intermediate variables.
    fn co_simulation(
        &self,
        token: *const c_char,
        event_mode_used: bool,
        required: &[u32],
    ) -> Instance {
        let f: unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            bool,
            bool,
            bool,
            bool,
            *const u32,
            usize,
            *mut c_void,
            Option<LogMessage>,
            *const c_void,
        ) -> Instance = self.f("fmi3InstantiateCoSimulation");
        unsafe {
            f(
                c"t".as_ptr(),
                token,
                null(),
                false,
                false,
                event_mode_used,
                false,
                required.as_ptr(),
                required.len(),
                self.env(),
                Some(log_message),
                null(),
            )
        }
    }

    fn model_exchange(&self) -> Instance {
        let f: unsafe extern "C" fn(
            *const c_char,
            *const c_char,
            *const c_char,
            bool,
            bool,
            *mut c_void,
            Option<LogMessage>,
        ) -> Instance = self.f("fmi3InstantiateModelExchange");
        let c = unsafe {
            f(
                c"me".as_ptr(),
                self.token.as_ptr(),
                null(),
                false,
                false,
                self.env(),
                Some(log_message),
            )
        };
        assert!(!c.is_null(), "{}", self.take_log());
        c
    }

    fn enter_initialization(&self, c: Instance, stop: Option<f64>) {
        let f: unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> i32 =
            self.f("fmi3EnterInitializationMode");
        assert_eq!(
            unsafe { f(c, false, 0.0, 0.0, stop.is_some(), stop.unwrap_or(0.0)) },
            OK,
            "{}",
            self.take_log()
        );
    }

    fn simple(&self, name: &str, c: Instance) -> i32 {
        let f: unsafe extern "C" fn(Instance) -> i32 = self.f(name);
        unsafe { f(c) }
    }

    fn get_float64(&self, c: Instance, vrs: &[u32], n_values: usize) -> (i32, Vec<f64>) {
        let f: unsafe extern "C" fn(Instance, *const u32, usize, *mut f64, usize) -> i32 =
            self.f("fmi3GetFloat64");
        let mut v = vec![f64::NAN; n_values.max(vrs.len())];
        let status = unsafe { f(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n_values) };
        (status, v)
    }

    fn vr(&self, name: &str) -> u32 {
        let at = self
            .xml
            .find(&format!("name=\"{name}\""))
            .unwrap_or_else(|| panic!("{name}"));
        attribute(&self.xml[at..], "valueReference")
            .parse()
            .unwrap()
    }

    /// The dependencies `<element valueReference="vr" dependencies="...">` declares.
    fn declared(&self, element: &str, vr: u32) -> Vec<u32> {
        let tag = format!("<{element} valueReference=\"{vr}\"");
        let at = self.xml.find(&tag).unwrap_or_else(|| panic!("{tag}"));
        attribute(&self.xml[at..], "dependencies")
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect()
    }

    fn refused(&self, status: i32, needle: &str) {
        let log = self.take_log();
        assert_eq!(status, ERROR, "expected fmi3Error; log: {log}");
        assert!(log.contains(needle), "the log should say {needle:?}: {log}");
        assert!(!log.contains("fmi2"), "FMI 3.0 names only: {log}");
    }
}

fn attribute(xml: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let start = xml.find(&key).unwrap() + key.len();
    xml[start..start + xml[start..].find('"').unwrap()].to_owned()
}

#[test]
fn instantiation_refuses_what_the_description_does_not_offer() {
    let fmu = Fmu3::load("MrfBearingPlant.fmu");
    let bad = c"{00000000-0000-0000-0000-000000000000}";
    assert!(fmu.co_simulation(bad.as_ptr(), false, &[]).is_null());
    assert!(fmu
        .take_log()
        .contains("instantiationToken {00000000-0000-0000-0000-000000000000} does not match"));
    assert!(fmu.co_simulation(null(), false, &[]).is_null());
    assert!(fmu.take_log().contains("instantiationToken is NULL"));
    // providesIntermediateUpdate = false (FMI 3.0 4.2.1).
    assert!(fmu.co_simulation(fmu.token.as_ptr(), false, &[1]).is_null());
    assert!(fmu
        .take_log()
        .contains("providesIntermediateUpdate = false"));
    let se: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        *mut c_void,
        Option<LogMessage>,
        *const c_void,
        *const c_void,
        *const c_void,
    ) -> Instance = fmu.f("fmi3InstantiateScheduledExecution");
    let c = unsafe {
        se(
            c"se".as_ptr(),
            fmu.token.as_ptr(),
            null(),
            false,
            false,
            fmu.env(),
            Some(log_message),
            null(),
            null(),
            null(),
        )
    };
    assert!(c.is_null());
    assert!(fmu.take_log().contains("Scheduled Execution"));
    let version: unsafe extern "C" fn() -> *const c_char = fmu.f("fmi3GetVersion");
    assert_eq!(
        unsafe { CStr::from_ptr(version()) }.to_str().unwrap(),
        "3.0"
    );
}

#[test]
fn co_simulation_calls_and_bad_arguments() {
    let fmu = Fmu3::load("MrfBearingPlant.fmu");
    let c = fmu.co_simulation(fmu.token.as_ptr(), false, &[]);
    assert!(!c.is_null(), "{}", fmu.take_log());
    let (y, u, time) = (fmu.vr("rotor_y"), fmu.vr("coil_current"), fmu.vr("time"));
    // Getters are not allowed in Instantiated (FMI 3.0 table of 4.2).
    fmu.refused(
        fmu.get_float64(c, &[y], 1).0,
        "fmi3GetFloat64: not allowed in state Instantiated",
    );
    fmu.enter_initialization(c, Some(0.01));
    // No arrays: one value per value reference.
    fmu.refused(
        fmu.get_float64(c, &[y], 2).0,
        "nValues = 2 but nValueReferences = 1",
    );
    fmu.refused(
        fmu.get_float64(c, &[12345], 1).0,
        "unknown value reference 12345",
    );
    let get_f32: unsafe extern "C" fn(Instance, *const u32, usize, *mut f32, usize) -> i32 =
        fmu.f("fmi3GetFloat32");
    let mut x = 0f32;
    fmu.refused(
        unsafe { get_f32(c, &y, 1, &mut x, 1) },
        "rotor_y (value reference 1) is a Float64, not a Float32",
    );
    assert_eq!(unsafe { get_f32(c, null(), 0, null_mut(), 0) }, OK);
    let get_i32: unsafe extern "C" fn(Instance, *const u32, usize, *mut i32, usize) -> i32 =
        fmu.f("fmi3GetInt32");
    let mut i = 0;
    fmu.refused(
        unsafe { get_i32(c, &fmu.vr("model"), 1, &mut i, 1) },
        "is an Int64 (an enumeration), not an Int32",
    );
    let get_clock: unsafe extern "C" fn(Instance, *const u32, usize, *mut bool) -> i32 =
        fmu.f("fmi3GetClock");
    let mut tick = false;
    fmu.refused(unsafe { get_clock(c, &y, 1, &mut tick) }, "not a Clock");
    // A C bool of any non-zero byte is true (read as a byte, no UB).
    let set_bool: unsafe extern "C" fn(Instance, *const u32, usize, *const u8, usize) -> i32 =
        fmu.f("fmi3SetBoolean");
    let get_bool: unsafe extern "C" fn(Instance, *const u32, usize, *mut bool, usize) -> i32 =
        fmu.f("fmi3GetBoolean");
    let literal = fmu.vr("fluid.zero_field_literal");
    assert_eq!(
        unsafe { set_bool(c, &literal, 1, &2u8, 1) },
        OK,
        "{}",
        fmu.take_log()
    );
    let mut b = false;
    assert_eq!(unsafe { get_bool(c, &literal, 1, &mut b, 1) }, OK);
    assert!(b);
    assert_eq!(unsafe { set_bool(c, &literal, 1, &0u8, 1) }, OK);
    assert_eq!(
        fmu.simple("fmi3ExitInitializationMode", c),
        OK,
        "{}",
        fmu.take_log()
    );
    // Event Mode only with eventModeUsed; Configuration Mode, clocks: not offered.
    fmu.refused(fmu.simple("fmi3EnterStepMode", c), "eventModeUsed = true");
    fmu.refused(fmu.simple("fmi3EnterEventMode", c), "eventModeUsed = true");
    fmu.refused(
        fmu.simple("fmi3EnterConfigurationMode", c),
        "no structural parameters",
    );
    fmu.refused(
        fmu.simple("fmi3EvaluateDiscreteStates", c),
        "providesEvaluateDiscreteStates = false",
    );
    let set_time: unsafe extern "C" fn(Instance, f64) -> i32 = fmu.f("fmi3SetTime");
    fmu.refused(unsafe { set_time(c, 0.0) }, "Model Exchange function");
    // fmi3DoStep: its flags, NULL outputs refused, the stop time of fmi3EnterInitializationMode.
    let do_step: unsafe extern "C" fn(
        Instance,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> i32 = fmu.f("fmi3DoStep");
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
    fmu.refused(
        unsafe {
            do_step(
                c,
                0.0,
                1e-3,
                false,
                null_mut(),
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        "eventHandlingNeeded is NULL",
    );
    let set_f64: unsafe extern "C" fn(Instance, *const u32, usize, *const f64, usize) -> i32 =
        fmu.f("fmi3SetFloat64");
    assert_eq!(unsafe { set_f64(c, &u, 1, &1.0, 1) }, OK);
    assert_eq!(
        unsafe {
            do_step(
                c,
                0.0,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        OK,
        "{}",
        fmu.take_log()
    );
    assert!(!event && !terminate && !early && last == 1e-3);
    assert_eq!(fmu.get_float64(c, &[time], 1).1[0], 1e-3);
    fmu.refused(
        unsafe {
            do_step(
                c,
                1e-3,
                0.1,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        "given to fmi3EnterInitializationMode",
    );
    fmu.refused(
        unsafe {
            do_step(
                c,
                5.0,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        "fmi3DoStep: currentCommunicationPoint = 5 s",
    );
    // Output derivatives of order 1 (maxOutputDerivativeOrder = 1), nValues checked.
    let out_der: unsafe extern "C" fn(
        Instance,
        *const u32,
        usize,
        *const i32,
        *mut f64,
        usize,
    ) -> i32 = fmu.f("fmi3GetOutputDerivatives");
    let mut d = 0.0;
    assert_eq!(
        unsafe { out_der(c, &y, 1, &1, &mut d, 1) },
        OK,
        "{}",
        fmu.take_log()
    );
    assert!(d > 0.0, "rotor_y rises after a positive current step: {d}");
    fmu.refused(
        unsafe { out_der(c, &y, 1, &2, &mut d, 1) },
        "maxOutputDerivativeOrder is 1",
    );
    assert_eq!(fmu.simple("fmi3Terminate", c), OK);
    fmu.refused(
        unsafe {
            do_step(
                c,
                1e-3,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        "not allowed in state Terminated",
    );
    let free: unsafe extern "C" fn(Instance) = fmu.f("fmi3FreeInstance");
    unsafe { free(c) };
}

/// hasEventMode = true (FMI 3.0 4.2): an instance created with
/// eventModeUsed = true starts in Event Mode after initialization and goes
/// through it whenever the master wants to set inputs there; it steps
/// exactly like one created without.
#[test]
fn co_simulation_with_event_mode_steps_as_without() {
    let fmu = Fmu3::load("MrfBearingPlant.fmu");
    assert!(fmu.xml.contains("hasEventMode=\"true\""));
    let plain = fmu.co_simulation(fmu.token.as_ptr(), false, &[]);
    let evented = fmu.co_simulation(fmu.token.as_ptr(), true, &[]);
    assert!(!plain.is_null() && !evented.is_null(), "{}", fmu.take_log());
    let (y, u) = (fmu.vr("rotor_y"), fmu.vr("coil_current"));
    let do_step: unsafe extern "C" fn(
        Instance,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> i32 = fmu.f("fmi3DoStep");
    let set_f64: unsafe extern "C" fn(Instance, *const u32, usize, *const f64, usize) -> i32 =
        fmu.f("fmi3SetFloat64");
    let update: unsafe extern "C" fn(
        Instance,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> i32 = fmu.f("fmi3UpdateDiscreteStates");
    let step = |c: Instance, t: f64| {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
        let status = unsafe {
            do_step(
                c,
                t,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert_eq!(status, OK, "{}", fmu.take_log());
        assert!(
            !event && !terminate && !early,
            "the event flags are always false"
        );
    };
    let event_iteration = |c: Instance| {
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        let [a, b, cc, d, e] = &mut flags;
        assert_eq!(
            unsafe { update(c, a, b, cc, d, e, &mut next) },
            OK,
            "{}",
            fmu.take_log()
        );
        assert_eq!(
            flags, [false; 5],
            "no discrete states, no event, no next event time"
        );
    };
    for c in [plain, evented] {
        fmu.enter_initialization(c, Some(0.05));
        assert_eq!(
            fmu.simple("fmi3ExitInitializationMode", c),
            OK,
            "{}",
            fmu.take_log()
        );
    }
    // In Event Mode: no step until fmi3EnterStepMode.
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    fmu.refused(
        unsafe {
            do_step(
                evented,
                0.0,
                1e-3,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        },
        "not allowed in state EventMode",
    );
    event_iteration(evented);
    assert_eq!(
        fmu.simple("fmi3EnterStepMode", evented),
        OK,
        "{}",
        fmu.take_log()
    );
    fmu.refused(
        fmu.simple("fmi3EnterStepMode", evented),
        "not allowed in state StepMode",
    );
    fmu.refused(
        unsafe {
            update(
                evented,
                &mut event,
                &mut terminate,
                &mut early,
                &mut event,
                &mut early,
                &mut last,
            )
        },
        "not allowed in state StepMode",
    );
    for k in 0..40 {
        let t = k as f64 * 1e-3;
        if k == 10 || k == 25 {
            // The current changes at an event of the evented instance; the other is set between steps.
            let current = if k == 10 { 1.0 } else { 0.3 };
            assert_eq!(
                fmu.simple("fmi3EnterEventMode", evented),
                OK,
                "{}",
                fmu.take_log()
            );
            assert_eq!(
                unsafe { set_f64(evented, &u, 1, &current, 1) },
                OK,
                "{}",
                fmu.take_log()
            );
            // The outputs in Event Mode follow the input just set, as between steps.
            assert_eq!(unsafe { set_f64(plain, &u, 1, &current, 1) }, OK);
            assert_eq!(
                fmu.get_float64(evented, &[y], 1),
                fmu.get_float64(plain, &[y], 1)
            );
            event_iteration(evented);
            assert_eq!(
                fmu.simple("fmi3EnterStepMode", evented),
                OK,
                "{}",
                fmu.take_log()
            );
        }
        step(plain, t);
        step(evented, t);
        let (a, b) = (
            fmu.get_float64(plain, &[y], 1).1[0],
            fmu.get_float64(evented, &[y], 1).1[0],
        );
        assert_eq!(a.to_bits(), b.to_bits(), "rotor_y at t = {} s", t + 1e-3);
    }
    assert!(
        fmu.get_float64(plain, &[y], 1).1[0] != 0.0,
        "the current moved the rotor"
    );
    // Terminate from Event Mode too.
    assert_eq!(fmu.simple("fmi3EnterEventMode", evented), OK);
    assert_eq!(
        fmu.simple("fmi3Terminate", evented),
        OK,
        "{}",
        fmu.take_log()
    );
    // fmi3Reset keeps the instance's eventModeUsed: Event Mode again after initialization.
    assert_eq!(fmu.simple("fmi3Reset", evented), OK);
    fmu.enter_initialization(evented, None);
    assert_eq!(fmu.simple("fmi3ExitInitializationMode", evented), OK);
    assert_eq!(
        fmu.simple("fmi3EnterStepMode", evented),
        OK,
        "{}",
        fmu.take_log()
    );
    let free: unsafe extern "C" fn(Instance) = fmu.f("fmi3FreeInstance");
    unsafe {
        free(plain);
        free(evented);
    }
}

#[test]
fn dependencies_and_adjoint_derivatives_are_what_the_description_says() {
    let fmu = Fmu3::load("IgwoPidController.fmu");
    let c = fmu.co_simulation(fmu.token.as_ptr(), false, &[]);
    let count: unsafe extern "C" fn(Instance, u32, *mut usize) -> i32 =
        fmu.f("fmi3GetNumberOfVariableDependencies");
    let deps: unsafe extern "C" fn(
        Instance,
        u32,
        *mut usize,
        *mut u32,
        *mut usize,
        *mut i32,
        usize,
    ) -> i32 = fmu.f("fmi3GetVariableDependencies");
    let answer = |vr: u32| {
        let mut n = 0;
        assert_eq!(unsafe { count(c, vr, &mut n) }, OK, "{}", fmu.take_log());
        let (mut de, mut ind, mut ie, mut kinds) = (vec![9; n], vec![0; n], vec![9; n], vec![0; n]);
        assert_eq!(
            unsafe {
                deps(
                    c,
                    vr,
                    de.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ie.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    n,
                )
            },
            OK
        );
        assert!(
            de.iter().chain(&ie).all(|&e| e == 0) && kinds.iter().all(|&k| k == 5),
            "scalars, fmi3Dependent"
        );
        ind.sort_unstable();
        ind
    };
    let (u, r, y) = (
        fmu.vr("coil_current"),
        fmu.vr("setpoint"),
        fmu.vr("measurement"),
    );
    // Before initialization: the InitialUnknown entry; afterwards the Output entry.
    assert_eq!(answer(u), fmu.declared("InitialUnknown", u));
    fmu.enter_initialization(c, None);
    assert_eq!(answer(u), fmu.declared("InitialUnknown", u));
    let mut n = 0;
    fmu.refused(
        unsafe { count(c, fmu.vr("Kp"), &mut n) },
        "Kp is no unknown of ModelStructure",
    );
    // Adjoint = transpose of the directional derivatives (Initialization Mode: u = Kp e + ...).
    let dd: unsafe extern "C" fn(
        Instance,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> i32 = fmu.f("fmi3GetDirectionalDerivative");
    let ad: unsafe extern "C" fn(
        Instance,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> i32 = fmu.f("fmi3GetAdjointDerivative");
    let knowns = [r, y];
    let mut column = [0.0; 2];
    for (j, k) in knowns.iter().enumerate() {
        let mut du = 0.0;
        assert_eq!(
            unsafe { dd(c, &u, 1, k, 1, &1.0, 1, &mut du, 1) },
            OK,
            "{}",
            fmu.take_log()
        );
        column[j] = du;
    }
    assert_eq!(
        column,
        [800.0, -800.0],
        "Kp e: d/d setpoint = Kp, d/d measurement = -Kp (Table 4, IGWO)"
    );
    let mut sensitivity = [0.0; 2];
    assert_eq!(
        unsafe {
            ad(
                c,
                &u,
                1,
                knowns.as_ptr(),
                2,
                &0.5,
                1,
                sensitivity.as_mut_ptr(),
                2,
            )
        },
        OK,
        "{}",
        fmu.take_log()
    );
    assert_eq!(sensitivity, [0.5 * column[0], 0.5 * column[1]]);
    fmu.refused(
        unsafe {
            ad(
                c,
                &u,
                1,
                knowns.as_ptr(),
                2,
                &0.5,
                1,
                sensitivity.as_mut_ptr(),
                1,
            )
        },
        "nSensitivity = 1",
    );
    fmu.refused(
        unsafe {
            dd(
                c,
                &u,
                1,
                knowns.as_ptr(),
                2,
                [1.0, 1.0].as_ptr(),
                1,
                sensitivity.as_mut_ptr(),
                1,
            )
        },
        "nSeed = 1",
    );
    assert_eq!(fmu.simple("fmi3ExitInitializationMode", c), OK);
    assert_eq!(answer(u), fmu.declared("Output", u));
    assert_eq!(fmu.simple("fmi3Reset", c), OK);
    let free: unsafe extern "C" fn(Instance) = fmu.f("fmi3FreeInstance");
    unsafe { free(c) };
}

#[test]
fn model_exchange_counts_and_flags() {
    let fmu = Fmu3::load("MrfBearingPlant.fmu");
    let c = fmu.model_exchange();
    let states: unsafe extern "C" fn(Instance, *mut usize) -> i32 =
        fmu.f("fmi3GetNumberOfContinuousStates");
    let indicators: unsafe extern "C" fn(Instance, *mut usize) -> i32 =
        fmu.f("fmi3GetNumberOfEventIndicators");
    let (mut nx, mut nz) = (0, 0);
    assert_eq!(unsafe { states(c, &mut nx) }, OK);
    assert_eq!(unsafe { indicators(c, &mut nz) }, OK);
    // As many as the description's ContinuousStateDerivative and EventIndicator elements.
    assert_eq!(nx, fmu.xml.matches("<ContinuousStateDerivative ").count());
    assert_eq!((nx, nz), (16, fmu.xml.matches("<EventIndicator ").count()));
    fmu.refused(unsafe { states(c, null_mut()) }, "NULL");
    fmu.enter_initialization(c, None);
    assert_eq!(
        fmu.simple("fmi3ExitInitializationMode", c),
        OK,
        "{}",
        fmu.take_log()
    );
    let update: unsafe extern "C" fn(
        Instance,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> i32 = fmu.f("fmi3UpdateDiscreteStates");
    let mut flags = [true; 5];
    let mut next = 0.0;
    let [a, b, cc, d, e] = &mut flags;
    fmu.refused(
        unsafe { update(c, a, b, cc, d, null_mut(), &mut next) },
        "nextEventTimeDefined is NULL",
    );
    assert_eq!(
        unsafe { update(c, a, b, cc, d, e, &mut next) },
        OK,
        "{}",
        fmu.take_log()
    );
    assert_eq!(flags, [false; 5], "no discrete states, no event at rest");
    assert_eq!(fmu.simple("fmi3EnterContinuousTimeMode", c), OK);
    let derivatives: unsafe extern "C" fn(Instance, *mut f64, usize) -> i32 =
        fmu.f("fmi3GetContinuousStateDerivatives");
    let mut dx = vec![f64::NAN; 16];
    assert_eq!(
        unsafe { derivatives(c, dx.as_mut_ptr(), 16) },
        OK,
        "{}",
        fmu.take_log()
    );
    assert!(
        dx.iter().all(|d| *d == 0.0),
        "at rest with no current: {dx:?}"
    );
    fmu.refused(
        unsafe { derivatives(c, dx.as_mut_ptr(), 3) },
        "fmi3GetContinuousStateDerivatives: nx = 3",
    );
    let completed: unsafe extern "C" fn(Instance, bool, *mut bool, *mut bool) -> i32 =
        fmu.f("fmi3CompletedIntegratorStep");
    let (mut enter, mut stop) = (true, true);
    assert_eq!(unsafe { completed(c, true, &mut enter, &mut stop) }, OK);
    assert!(!enter && !stop);
    // The event indicator is the variable ModelStructure names.
    let z_vr: u32 = attribute(
        &fmu.xml[fmu.xml.find("<EventIndicator ").unwrap()..],
        "valueReference",
    )
    .parse()
    .unwrap();
    let get_z: unsafe extern "C" fn(Instance, *mut f64, usize) -> i32 =
        fmu.f("fmi3GetEventIndicators");
    let mut z = 0.0;
    assert_eq!(unsafe { get_z(c, &mut z, 1) }, OK);
    assert_eq!(fmu.get_float64(c, &[z_vr], 1).1[0], z);
    assert_eq!(
        z, 0.99,
        "transfer_function has eccentricity 0: the margin is the contact ratio"
    );
    let free: unsafe extern "C" fn(Instance) = fmu.f("fmi3FreeInstance");
    unsafe { free(c) };
}

/// A seeded campaign of the FMI 3.0 fuzzer (`mrf-tools fuzz --fmi-version
/// 3`) over both FMUs: random order, NULL or valid pointers, wrong nValues,
/// unknown value references, NaN, corrupt FMU states. Nothing crashes, no
/// panic is caught, every refusal is explained.
#[test]
fn seeded_fmi3_fuzz_campaign_finds_nothing() {
    use mrf_tools::importer3::Fmu3 as Imported;
    let plant = Imported::load(&fmu3("MrfBearingPlant.fmu")).unwrap();
    let controller = Imported::load(&fmu3("IgwoPidController.fmu")).unwrap();
    let report = mrf_tools::fuzz3::run(&[&plant, &controller], 3000, 20261216).unwrap();
    assert_eq!(report.first_problem, None);
    assert_eq!((report.panics_caught, report.unexplained_refusals), (0, 0));
    // The campaign reached the FMUs: many calls, many of them refused.
    assert!(
        report.calls > 30_000 && report.refused > 10_000,
        "{report:?}"
    );
}
