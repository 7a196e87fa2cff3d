//! The fuzzer of the FMI 3.0 entry points: random call sequences on FMI 3.0
//! instances of both interfaces, with the arguments FMI 3.0 adds (nValues,
//! the flags of instantiation, the output arguments of fmi3DoStep and
//! fmi3UpdateDiscreteStates, the functions of other types and of clocks).
//! The same contract and report as the FMI 2.0 fuzzer (`fuzz.rs`): nothing
//! crashes, no panic is caught, every refusal is explained.

use crate::fmi3_api::{Fmi3Api, FmuState, Instance};
use crate::fuzz::{mut_or_null, ptr_or_null, real, FuzzReport, Rng};
use crate::importer3::Fmu3;
use anyhow::Result;
use rand::Rng as _;
use rand::SeedableRng;
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

/// Value references to call with: the FMU's own of the type `of`, others of
/// the FMU, or random ones.
fn vrs(fmu: &Fmu3, of: &str, rng: &mut Rng) -> Vec<u32> {
    let own: Vec<u32> = fmu
        .description
        .variables
        .iter()
        .filter(|v| v.type_name == of)
        .map(|v| v.value_reference)
        .collect();
    (0..rng.random_range(0..4))
        .map(|_| match rng.random_range(0..8) {
            0 => rng.random(),
            1 => rng.random_range(0..128),
            _ if !own.is_empty() => own[rng.random_range(0..own.len())],
            _ => rng.random_range(0..128),
        })
        .collect()
}

/// nValues: mostly right, sometimes not.
fn n_values(n: usize, rng: &mut Rng) -> usize {
    if rng.random_range(0..8) == 0 {
        n + 1
    } else {
        n
    }
}

/// fmi3Get<T> or fmi3Set<T>, at random, of the variables `v` with the
/// buffer `x` (one longer than `v`) and a random nValues.
macro_rules! get_or_set {
    ($rng:expr, $c:expr, $get:expr, $set:expr, $v:expr, $x:expr) => {
        if $rng.random() {
            ($get)(
                $c,
                $v.as_ptr(),
                $v.len(),
                $x.as_mut_ptr(),
                n_values($v.len(), $rng),
            )
        } else {
            ($set)(
                $c,
                $v.as_ptr(),
                $v.len(),
                $x.as_ptr(),
                n_values($v.len(), $rng),
            )
        }
    };
}

/// What every call draws first: value references of Float64 variables and
/// a buffer of reals longer than them (at least 17).
struct Drawn {
    real_vrs: Vec<u32>,
    reals: Vec<f64>,
}

/// One random FMI 3.0 call on `c`.
unsafe fn call(fmu: &Fmu3, c: Instance, states: &mut Vec<FmuState>, rng: &mut Rng) -> i32 {
    let f = &fmu.api;
    let real_vrs = vrs(fmu, "Float64", rng);
    let n = real_vrs.len();
    let reals: Vec<f64> = (0..n.max(16) + 1).map(|_| real(rng)).collect();
    let mut drawn = Drawn { real_vrs, reals };
    // SAFETY: every buffer is as long as the length passed with it (nValues
    // may exceed the references by one: the buffers have room), or NULL.
    unsafe {
        match rng.random_range(0..30) {
            0 => (f.enter_initialization_mode)(
                c,
                rng.random(),
                real(rng),
                real(rng),
                rng.random(),
                real(rng),
            ),
            1 => (f.exit_initialization_mode)(c),
            k @ 2..=8 => values(fmu, c, k, &mut drawn, rng),
            9 => do_step(f, c, rng),
            k @ 10..=13 => derivatives(f, c, k, &mut drawn, rng),
            14 => {
                let mut s = null_mut();
                let st = (f.get_fmu_state)(c, &mut s);
                if st == 0 {
                    states.push(s);
                }
                st
            }
            15 if !states.is_empty() => {
                (f.set_fmu_state)(c, states[rng.random_range(0..states.len())])
            }
            16 if !states.is_empty() => serialize_round_trip(f, c, states, rng),
            k @ 17..=23 => model_exchange(f, c, k, &mut drawn.reals, rng),
            24 => (f.enter_event_mode)(c),
            25 => (f.enter_continuous_time_mode)(c),
            26 => match rng.random_range(0..7) {
                0..=2 => (f.enter_step_mode)(c),
                3 => (f.enter_configuration_mode)(c),
                4 => (f.evaluate_discrete_states)(c),
                5 => (f.get_shift_decimal)(c, drawn.real_vrs.as_ptr(), n, drawn.reals.as_mut_ptr()),
                _ => (f.activate_model_partition)(c, 0, real(rng)),
            },
            27 => (f.terminate)(c),
            28 => (f.reset)(c),
            _ => set_debug_logging(f, c, rng),
        }
    }
}

/// Calls 2 to 8 of [`call`]: fmi3Get/fmi3Set of Float64, Int64
/// (enumerations), Int32 and Boolean, fmi3GetFloat32 and fmi3GetClock.
unsafe fn values(fmu: &Fmu3, c: Instance, which: i32, drawn: &mut Drawn, rng: &mut Rng) -> i32 {
    let f = &fmu.api;
    let Drawn { real_vrs, reals } = drawn;
    let n = real_vrs.len();
    // SAFETY: as in `call`.
    unsafe {
        match which {
            2 => (f.get_float64)(
                c,
                ptr_or_null(real_vrs, rng),
                n,
                mut_or_null(reals, rng),
                n_values(n, rng),
            ),
            3 => (f.set_float64)(
                c,
                ptr_or_null(real_vrs, rng),
                n,
                ptr_or_null(reals, rng),
                n_values(n, rng),
            ),
            4 => {
                let v = vrs(fmu, "Enumeration", rng);
                let mut x: Vec<i64> = (0..v.len() + 1).map(|_| rng.random_range(-2..5)).collect();
                get_or_set!(rng, c, f.get_int64, f.set_int64, v, x)
            }
            5 => {
                let v = vrs(fmu, "Int32", rng);
                let mut x: Vec<i32> = (0..v.len() + 1)
                    .map(|_| rng.random_range(-5..200))
                    .collect();
                get_or_set!(rng, c, f.get_int32, f.set_int32, v, x)
            }
            6 => {
                let v = vrs(fmu, "Boolean", rng);
                let mut x = vec![false; v.len() + 1];
                get_or_set!(rng, c, f.get_boolean, f.set_boolean, v, x)
            }
            7 => {
                let mut x = vec![0f32; n + 1];
                (f.get_float32)(c, real_vrs.as_ptr(), n, x.as_mut_ptr(), n)
            }
            _ => {
                let mut x = vec![false; n + 1];
                (f.get_clock)(c, real_vrs.as_ptr(), n, x.as_mut_ptr())
            }
        }
    }
}

/// fmi3DoStep from 0 with its output arguments (the last sometimes NULL).
unsafe fn do_step(f: &Fmi3Api, c: Instance, rng: &mut Rng) -> i32 {
    let mut flags = [false; 3];
    let [a, b, cc] = &mut flags;
    let mut t = 0.0;
    // SAFETY: the outputs are locals, or NULL.
    unsafe {
        (f.do_step)(
            c,
            t,
            real(rng).abs() * 1e-3,
            rng.random(),
            a,
            b,
            cc,
            if rng.random_range(0..10) == 0 {
                null_mut()
            } else {
                &mut t
            },
        )
    }
}

/// Calls 10 to 13 of [`call`]: output, directional and adjoint
/// derivatives, and the variable dependencies.
unsafe fn derivatives(
    f: &Fmi3Api,
    c: Instance,
    which: i32,
    drawn: &mut Drawn,
    rng: &mut Rng,
) -> i32 {
    let Drawn { real_vrs, reals } = drawn;
    let n = real_vrs.len();
    // SAFETY: as in `call`.
    unsafe {
        match which {
            10 => (f.get_output_derivatives)(
                c,
                real_vrs.as_ptr(),
                n,
                [1, 2, 0, -1][..n.min(4)].as_ptr(),
                reals.as_mut_ptr(),
                n,
            ),
            11 => {
                let k = rng.random_range(0..3);
                (f.get_directional_derivative)(
                    c,
                    real_vrs.as_ptr(),
                    n,
                    real_vrs.as_ptr(),
                    n,
                    reals.as_ptr(),
                    n_values(n, rng),
                    reals.as_mut_ptr(),
                    n + k % 2,
                )
            }
            12 => (f.get_adjoint_derivative)(
                c,
                real_vrs.as_ptr(),
                n,
                real_vrs.as_ptr(),
                n,
                reals.as_ptr(),
                n,
                reals.as_mut_ptr(),
                n_values(n, rng),
            ),
            _ => variable_dependencies(f, c, real_vrs, rng),
        }
    }
}

/// fmi3GetNumberOfVariableDependencies (the count sometimes to NULL), then
/// fmi3GetVariableDependencies with room for that count or one more.
unsafe fn variable_dependencies(f: &Fmi3Api, c: Instance, real_vrs: &[u32], rng: &mut Rng) -> i32 {
    let vr = real_vrs.first().copied().unwrap_or(rng.random());
    let mut count = 0;
    // SAFETY: the outputs are locals as long as said, or NULL.
    unsafe {
        let s = (f.get_number_of_variable_dependencies)(
            c,
            vr,
            if rng.random_range(0..8) == 0 {
                null_mut()
            } else {
                &mut count
            },
        );
        let m = if rng.random_range(0..4) == 0 {
            count + 1
        } else {
            count
        };
        let (mut de, mut ind, mut ie, mut kinds) = (vec![0; m], vec![0; m], vec![0; m], vec![0; m]);
        let _ = (f.get_variable_dependencies)(
            c,
            vr,
            de.as_mut_ptr(),
            ind.as_mut_ptr(),
            ie.as_mut_ptr(),
            kinds.as_mut_ptr(),
            m,
        );
        s
    }
}

/// One of `states` serialized, a byte corrupted now and then, and read back.
unsafe fn serialize_round_trip(
    f: &Fmi3Api,
    c: Instance,
    states: &mut Vec<FmuState>,
    rng: &mut Rng,
) -> i32 {
    let s = states[rng.random_range(0..states.len())];
    let mut size = 0;
    // SAFETY: `s` is a live state of `c`; the buffer is `size` long.
    unsafe {
        let st = (f.serialized_fmu_state_size)(c, s, &mut size);
        if st != 0 {
            return st;
        }
        let mut bytes = vec![0u8; size];
        let _ = (f.serialize_fmu_state)(c, s, bytes.as_mut_ptr(), size);
        // Corrupt a byte now and then: the deserializer must notice.
        if !bytes.is_empty() && rng.random_bool(0.3) {
            let i = rng.random_range(0..bytes.len());
            bytes[i] ^= 0x5a;
        }
        let mut restored = null_mut();
        let st = (f.deserialize_fmu_state)(c, bytes.as_ptr(), bytes.len(), &mut restored);
        if st == 0 {
            states.push(restored);
        }
        st
    }
}

/// Calls 17 to 23 of [`call`]: the Model Exchange functions, their output
/// arguments sometimes NULL and their lengths sometimes wrong.
unsafe fn model_exchange(
    f: &Fmi3Api,
    c: Instance,
    which: i32,
    reals: &mut [f64],
    rng: &mut Rng,
) -> i32 {
    let mut flags = [false; 5];
    let [a, b, cc, d, e] = &mut flags;
    let mut t = 0.0;
    // SAFETY: as in `call`.
    unsafe {
        match which {
            17 => (f.update_discrete_states)(
                c,
                a,
                b,
                cc,
                d,
                if rng.random_range(0..8) == 0 {
                    null_mut()
                } else {
                    e
                },
                &mut t,
            ),
            18 => (f.completed_integrator_step)(
                c,
                rng.random(),
                a,
                if rng.random_range(0..8) == 0 {
                    null_mut()
                } else {
                    b
                },
            ),
            19 => (f.set_time)(c, real(rng)),
            20 => {
                let k = [16, 2, rng.random_range(0..20)][rng.random_range(0..3)];
                (f.set_continuous_states)(
                    c,
                    ptr_or_null(&reals[..k.min(reals.len())], rng),
                    k.min(reals.len()),
                )
            }
            21 => {
                let k = [16, 2, rng.random_range(0..17)][rng.random_range(0..3)];
                (f.get_continuous_state_derivatives)(c, mut_or_null(&mut reals[..k], rng), k)
            }
            22 => (f.get_event_indicators)(c, reals.as_mut_ptr(), rng.random_range(0..3)),
            _ => {
                let mut k = 0;
                (f.get_number_of_continuous_states)(c, &mut k)
            }
        }
    }
}

/// fmi3SetDebugLogging with random categories, then the status categories
/// on again.
unsafe fn set_debug_logging(f: &Fmi3Api, c: Instance, rng: &mut Rng) -> i32 {
    let categories = [
        c"logEvents".as_ptr(),
        c"logAll".as_ptr(),
        c"logNothing".as_ptr(),
    ];
    let k = rng.random_range(0..3);
    // SAFETY: the category names, alive during the calls.
    unsafe {
        let s = (f.set_debug_logging)(c, rng.random(), k, ptr_or_null(&categories[..k], rng));
        // The status categories on again: later refusals must explain themselves.
        let status = [
            c"logStatusWarning".as_ptr(),
            c"logStatusDiscard".as_ptr(),
            c"logStatusError".as_ptr(),
        ];
        (f.set_debug_logging)(c, true, status.len(), status.as_ptr());
        s
    }
}

/// Runs `sequences` random call sequences against the FMI 3.0 FMUs.
pub fn run(fmus: &[&Fmu3], sequences: usize, seed: u64) -> Result<FuzzReport> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut report = FuzzReport {
        sequences,
        ..Default::default()
    };
    for _ in 0..sequences {
        let fmu = fmus[rng.random_range(0..fmus.len())];
        let token = CString::new(fmu.description.instantiation_token.clone())?;
        let api = &fmu.api;
        let env = &*fmu.sink as *const _ as *mut std::ffi::c_void;
        let log = Some(crate::importer3::log_message as crate::fmi3_api::LogMessage);
        // fmi3InstantiateCoSimulation(instanceName, instantiationToken,
        // loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables).
        let co_simulation =
            |name: *const c_char, token: *const c_char, flags: [bool; 3], required: &[u32]| {
                let [logging, event_mode, early_return] = flags;
                // SAFETY: the arguments, alive during the call.
                unsafe {
                    (api.instantiate_co_simulation)(
                        name,
                        token,
                        null(),
                        false,
                        logging,
                        event_mode,
                        early_return,
                        required.as_ptr(),
                        required.len(),
                        env,
                        log,
                        null(),
                    )
                }
            };
        let c = match rng.random_range(0..16) {
            0 => co_simulation(null(), token.as_ptr(), [false; 3], &[]),
            1 => co_simulation(c"x".as_ptr(), c"{bad}".as_ptr(), [false; 3], &[]),
            2 => co_simulation(c"x".as_ptr(), token.as_ptr(), [false, true, false], &[1]),
            // SAFETY: the arguments, alive during the call.
            3 => unsafe {
                (api.instantiate_scheduled_execution)(
                    c"x".as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    false,
                    env,
                    log,
                    null(),
                    null(),
                    null(),
                )
            },
            // SAFETY: the arguments, alive during the call.
            4..=8 => unsafe {
                (api.instantiate_model_exchange)(
                    c"fuzz".as_ptr(),
                    token.as_ptr(),
                    null(),
                    false,
                    rng.random(),
                    env,
                    log,
                )
            },
            _ => co_simulation(c"fuzz".as_ptr(), token.as_ptr(), rng.random(), &[]),
        };
        report.calls += 1;
        fmu.take_log();
        if c.is_null() {
            continue;
        }
        let mut states = Vec::new();
        for _ in 0..rng.random_range(1..40) {
            // SAFETY: `c` is a live instance of `fmu`.
            let status = unsafe { call(fmu, c, &mut states, &mut rng) };
            report.record(&fmu.description.model_identifier, status, &fmu.take_log());
        }
        // SAFETY: our states and instance, each freed once.
        unsafe {
            for mut s in states {
                (api.free_fmu_state)(c, &mut s);
            }
            (api.free_instance)(c);
        }
        report.calls += 1;
        fmu.take_log();
    }
    Ok(report)
}
