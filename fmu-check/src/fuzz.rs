//! A fuzzer of the FMUs' C API: random call sequences with random
//! arguments (NULL pointers, NULL with non-zero lengths, NaN and infinities,
//! unknown value references, wrong types, bad steps, calls in the wrong
//! state, corrupt FMU states). It checks that nothing crashes (a crash ends
//! the process), that no panic had to be caught, and that every refused call
//! on an instance told the logger why.
//!
//! The caller's side of the contract is kept: buffers are as long as the
//! lengths passed with them (or NULL), and freed instances or states are
//! never used again, since no C function can detect those.

use crate::fmi2_api::{CallbackFunctions, Component, Fmi2Api};
use crate::importer::{Fmu, LogSink, TypedValue};
use anyhow::Result;
use rand::Rng as _;
use rand::SeedableRng;
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

mod sequence;
use sequence::Sequence;

/// What a campaign found.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FuzzReport {
    /// Random call sequences run.
    pub sequences: usize,
    /// Calls made.
    pub calls: usize,
    /// Calls the FMU refused (fmi2Error or fmi2Discard).
    pub refused: usize,
    /// Calls that returned fmi2Error or fmi2Discard without a log message.
    pub unexplained_refusals: usize,
    /// Log messages reporting a caught panic (a bug even though caught).
    pub panics_caught: usize,
    /// The first problem found, with its call sequence.
    pub first_problem: Option<String>,
}

impl FuzzReport {
    /// Counts one call of `model` that returned `status` and logged `log`:
    /// a status outside the standard's, a caught panic or a refusal
    /// (error or discard) without a message is a problem.
    pub(crate) fn record(&mut self, model: &str, status: i32, log: &[String]) {
        self.calls += 1;
        if !(0..=4).contains(&status) {
            self.first_problem
                .get_or_insert_with(|| format!("{model} returned status {status}"));
        }
        if log.iter().any(|m| m.contains("internal error")) {
            self.panics_caught += 1;
            self.first_problem.get_or_insert_with(|| log.join(" | "));
        }
        if status == 2 || status == 3 {
            self.refused += 1;
            if log.is_empty() {
                self.unexplained_refusals += 1;
                self.first_problem.get_or_insert_with(|| {
                    format!("{model} returned {status} without a log message")
                });
            }
        }
    }
}

struct Target<'a> {
    fmu: &'a Fmu,
    f: &'a Fmi2Api,
    real_vrs: Vec<u32>,
    boolean_vrs: Vec<u32>,
    integer_vrs: Vec<u32>,
    presets: Vec<Preset>,
}

pub(crate) type Rng = rand_chacha::ChaCha8Rng;

pub(crate) fn real(rng: &mut Rng) -> f64 {
    match rng.random_range(0..10) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4 => -rng.random::<f64>() * 1e3,
        5 => rng.random::<f64>() * 1e-6,
        6 => 1e300,
        _ => rng.random::<f64>() * 20.0 - 5.0,
    }
}

impl Target<'_> {
    fn vr(&self, rng: &mut Rng) -> u32 {
        match rng.random_range(0..8) {
            0 => rng.random(),
            1 => rng.random_range(0..64),
            2 if !self.boolean_vrs.is_empty() => {
                self.boolean_vrs[rng.random_range(0..self.boolean_vrs.len())]
            }
            3 if !self.integer_vrs.is_empty() => {
                self.integer_vrs[rng.random_range(0..self.integer_vrs.len())]
            }
            _ => self.real_vrs[rng.random_range(0..self.real_vrs.len())],
        }
    }

    fn vrs(&self, rng: &mut Rng) -> Vec<u32> {
        let n = rng.random_range(0..4);
        (0..n).map(|_| self.vr(rng)).collect()
    }
}

/// A pointer to `v`'s data, or NULL (then the callee must refuse a non-zero length).
pub(crate) fn ptr_or_null<T>(v: &[T], rng: &mut Rng) -> *const T {
    if !v.is_empty() && rng.random_range(0..10) == 0 {
        null()
    } else {
        v.as_ptr()
    }
}

pub(crate) fn mut_or_null<T>(v: &mut [T], rng: &mut Rng) -> *mut T {
    if !v.is_empty() && rng.random_range(0..10) == 0 {
        null_mut()
    } else {
        v.as_mut_ptr()
    }
}

/// One model-exchange call with random arguments: lengths right or wrong,
/// NULL pointers, NaN and infinite states and times.
unsafe fn model_exchange_call(
    me: &crate::fmi2_api::Fmi2ModelExchangeApi,
    c: crate::fmi2_api::Component,
    rng: &mut Rng,
) -> c_int {
    let n = match rng.random_range(0..4) {
        0 => rng.random_range(0..40),
        _ => 16,
    };
    let mut values: Vec<f64> = (0..n).map(|_| real(rng) * 1e-3).collect();
    let mut flags = [0 as c_int; 2];
    // SAFETY: every buffer is as long as the length passed with it, or NULL
    // (the callee must refuse a NULL with a length).
    unsafe {
        match rng.random_range(0..10) {
            0 => (me.enter_event_mode)(c),
            1 => {
                let mut info = std::mem::zeroed();
                let info_ptr = if rng.random_bool(0.9) {
                    &mut info as *mut _
                } else {
                    null_mut()
                };
                (me.new_discrete_states)(c, info_ptr)
            }
            2 => (me.enter_continuous_time_mode)(c),
            3 => {
                let (a, b) = flags.split_at_mut(1);
                let (a, b) = if rng.random_bool(0.9) {
                    (a.as_mut_ptr(), b.as_mut_ptr())
                } else {
                    (null_mut(), b.as_mut_ptr())
                };
                (me.completed_integrator_step)(c, 1, a, b)
            }
            4 => (me.set_time)(c, real(rng)),
            5 => (me.set_continuous_states)(c, ptr_or_null(&values, rng), n),
            6 => (me.get_derivatives)(c, mut_or_null(&mut values, rng), n),
            7 => {
                let k = rng.random_range(0..3);
                let mut z = vec![0.0; k];
                (me.get_event_indicators)(c, mut_or_null(&mut z, rng), k)
            }
            8 => (me.get_continuous_states)(c, mut_or_null(&mut values, rng), n),
            _ => (me.get_nominals_of_continuous_states)(c, mut_or_null(&mut values, rng), n),
        }
    }
}

/// Runs `sequences` random call sequences against both FMUs.
pub fn run(fmus: &[&Fmu], sequences: usize, seed: u64) -> Result<FuzzReport> {
    run_with(fmus, sequences, seed, &[])
}

/// A parameter set on every fresh (or reset) instance of the FMU that has it.
#[derive(Debug, Clone, Copy)]
struct Preset {
    vr: u32,
    value: TypedValue,
}

fn presets_for(fmu: &Fmu, presets: &[(String, String)]) -> Result<Vec<Preset>> {
    presets
        .iter()
        .filter_map(|(name, text)| {
            let v = fmu.description.variable(name).ok()?;
            Some(v.parse_value(text).map(|value| Preset {
                vr: v.value_reference,
                value,
            }))
        })
        .collect()
}

/// [`run`] with `presets` (NAME, VALUE) applied to each new or reset
/// instance of the FMUs that have them, e.g. the plant's model = nonlinear.
pub fn run_with(
    fmus: &[&Fmu],
    sequences: usize,
    seed: u64,
    presets: &[(String, String)],
) -> Result<FuzzReport> {
    let mut rng = Rng::seed_from_u64(seed);
    let targets: Vec<Target<'_>> = fmus
        .iter()
        .map(|fmu| Target::new(fmu, presets))
        .collect::<Result<_>>()?;
    let sink = LogSink::new(false);
    let callbacks = crate::importer::callbacks(&sink);
    let categories: Vec<CString> = ["logEvents", "logAll", "logStatusError", "logNothing"]
        .iter()
        .map(|s| CString::new(*s).unwrap())
        .collect();
    let mut report = FuzzReport {
        sequences,
        ..Default::default()
    };
    for _ in 0..sequences {
        let t = &targets[rng.random_range(0..targets.len())];
        let guid = CString::new(t.fmu.description.guid.clone())?;
        // SAFETY: the arguments, alive during the call (or NULL on purpose).
        let c = unsafe { t.instantiate(&guid, &callbacks, &mut rng) };
        report.calls += 1;
        sink.take();
        if c.is_null() {
            continue;
        }
        let mut sequence = Sequence {
            t,
            c,
            sink: &sink,
            categories: &categories,
            states: Vec::new(),
            time: 0.0,
        };
        sequence.apply_presets();
        for _ in 0..rng.random_range(1..40) {
            // SAFETY: `c` is a live instance of the target's FMU.
            let status = unsafe { sequence.call(&mut rng) };
            report.record(&t.fmu.description.model_identifier, status, &sink.take());
        }
        // SAFETY: our states and instance, each freed once.
        unsafe { sequence.free() };
        report.calls += 1;
        sink.take();
    }
    Ok(report)
}

impl<'a> Target<'a> {
    /// The FMU's value references by type and its presets.
    fn new(fmu: &'a Fmu, presets: &[(String, String)]) -> Result<Self> {
        let pick = |t: &str| {
            fmu.description
                .variables
                .iter()
                .filter(|v| v.type_name == t)
                .map(|v| v.value_reference)
                .collect()
        };
        Ok(Target {
            fmu,
            presets: presets_for(fmu, presets)?,
            f: fmu.api(),
            real_vrs: pick("Real"),
            boolean_vrs: pick("Boolean"),
            integer_vrs: [pick("Integer"), pick("Enumeration")].concat(),
        })
    }

    /// Mostly a valid instance; sometimes a refused instantiation.
    unsafe fn instantiate(
        &self,
        guid: &CString,
        callbacks: &CallbackFunctions,
        rng: &mut Rng,
    ) -> Component {
        let f = self.f;
        // SAFETY: the arguments, alive during the call (or NULL on purpose).
        unsafe {
            match rng.random_range(0..20) {
                0 => (f.instantiate)(null(), 1, guid.as_ptr(), null(), callbacks, 0, 0),
                1 => (f.instantiate)(c"x".as_ptr(), 0, guid.as_ptr(), null(), callbacks, 0, 0),
                2 => (f.instantiate)(c"x".as_ptr(), 1, c"{bad}".as_ptr(), null(), callbacks, 0, 0),
                3 => (f.instantiate)(c"x".as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0),
                4 => (f.instantiate)(
                    c"x".as_ptr(),
                    rng.random(),
                    guid.as_ptr(),
                    null(),
                    callbacks,
                    1,
                    1,
                ),
                // Both interfaces where the FMU declares Model Exchange.
                _ => (f.instantiate)(
                    c"fuzz".as_ptr(),
                    if self.fmu.model_exchange_api().is_ok() && rng.random_bool(0.4) {
                        0
                    } else {
                        1
                    },
                    guid.as_ptr(),
                    null(),
                    callbacks,
                    0,
                    c_int::from(rng.random_bool(0.3)),
                ),
            }
        }
    }
}
