//! One instance's random call sequence of the FMI 2.0 fuzzer: each call
//! with its random arguments, the FMU states handed out, the time reached.

use super::*;

/// One instance's random call sequence: the instance, the FMU states it
/// handed out and the time it has reached.
pub(super) struct Sequence<'a> {
    pub(super) t: &'a Target<'a>,
    pub(super) c: Component,
    pub(super) sink: &'a LogSink,
    pub(super) categories: &'a [CString],
    pub(super) states: Vec<*mut c_void>,
    pub(super) time: f64,
}

impl Sequence<'_> {
    /// The target's presets, on a fresh or reset instance.
    pub(super) fn apply_presets(&self) {
        let (f, c) = (self.t.f, self.c);
        for p in &self.t.presets {
            let vr = &p.vr;
            // SAFETY: one value reference and one value, alive during the call.
            let status = unsafe {
                match p.value {
                    TypedValue::Real(x) => (f.set_real)(c, vr, 1, &x),
                    TypedValue::Integer(x) => (f.set_integer)(c, vr, 1, &x),
                    TypedValue::Boolean(b) => (f.set_boolean)(c, vr, 1, &c_int::from(b)),
                }
            };
            assert_eq!(status, 0, "preset {p:?} refused: {:?}", self.sink.take());
        }
    }

    /// One random call on the instance.
    pub(super) unsafe fn call(&mut self, rng: &mut Rng) -> c_int {
        let (f, c) = (self.t.f, self.c);
        let vrs = self.t.vrs(rng);
        // SAFETY: every buffer is as long as the length passed with it, or
        // NULL (the callee must refuse a NULL with a length).
        unsafe {
            match rng.random_range(0..27) {
                0 => (f.setup_experiment)(
                    c,
                    rng.random_range(0..2),
                    real(rng),
                    if rng.random_bool(0.7) { 0.0 } else { real(rng) },
                    rng.random_range(0..2),
                    real(rng).abs(),
                ),
                1 | 2 => (f.enter_initialization_mode)(c),
                3 | 4 => (f.exit_initialization_mode)(c),
                5 => (f.terminate)(c),
                6 => {
                    self.time = 0.0;
                    let s = (f.reset)(c);
                    if s == 0 {
                        self.apply_presets();
                    }
                    s
                }
                7 => self.get_reals(&vrs, rng),
                8 | 9 => self.set_reals(&vrs, rng),
                10 => self.get_integers_or_booleans(&vrs, rng),
                11 => self.set_integers_or_booleans(&vrs, rng),
                12 => self.get_or_set_strings(&vrs, rng),
                13..=16 => self.do_step(rng),
                17 => self.status(rng),
                18 => {
                    let mut s = null_mut();
                    let st = (f.get_fmu_state)(c, &mut s);
                    if !s.is_null() {
                        self.states.push(s);
                    }
                    st
                }
                19 => match self.states.last() {
                    Some(&s) if rng.random_bool(0.9) => (f.set_fmu_state)(c, s),
                    _ => (f.set_fmu_state)(c, null_mut()),
                },
                20 => match self.states.last().copied() {
                    Some(s) => self.serialize_round_trip(s, rng),
                    None => self.deserialize_junk(rng),
                },
                21 => self.directional_derivative(&vrs, rng),
                22 => self.input_or_output_derivatives(&vrs, rng),
                23..=25 => match self.t.fmu.model_exchange_api() {
                    Ok(me) => model_exchange_call(me, c, rng),
                    Err(_) => (f.enter_initialization_mode)(c),
                },
                _ => self.set_debug_logging(rng),
            }
        }
    }

    unsafe fn get_reals(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let n = vrs.len();
        let mut out = vec![0.0; n];
        // SAFETY: the buffers are n long, or NULL.
        unsafe { (self.t.f.get_real)(self.c, ptr_or_null(vrs, rng), n, mut_or_null(&mut out, rng)) }
    }

    unsafe fn set_reals(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let n = vrs.len();
        let vals: Vec<f64> = (0..n).map(|_| real(rng)).collect();
        // SAFETY: the buffers are n long, or NULL.
        unsafe { (self.t.f.set_real)(self.c, ptr_or_null(vrs, rng), n, ptr_or_null(&vals, rng)) }
    }

    unsafe fn get_integers_or_booleans(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let (f, c, n) = (self.t.f, self.c, vrs.len());
        let mut out = vec![0; n];
        // SAFETY: the buffers are n long, or NULL.
        unsafe {
            if rng.random_bool(0.5) {
                (f.get_integer)(c, ptr_or_null(vrs, rng), n, mut_or_null(&mut out, rng))
            } else {
                (f.get_boolean)(c, ptr_or_null(vrs, rng), n, mut_or_null(&mut out, rng))
            }
        }
    }

    unsafe fn set_integers_or_booleans(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let (f, c, n) = (self.t.f, self.c, vrs.len());
        let vals: Vec<c_int> = (0..n).map(|_| rng.random_range(-1..3)).collect();
        // SAFETY: the buffers are n long, or NULL.
        unsafe {
            if rng.random_bool(0.5) {
                (f.set_integer)(c, ptr_or_null(vrs, rng), n, ptr_or_null(&vals, rng))
            } else {
                (f.set_boolean)(c, ptr_or_null(vrs, rng), n, ptr_or_null(&vals, rng))
            }
        }
    }

    unsafe fn get_or_set_strings(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let (f, c, n) = (self.t.f, self.c, vrs.len());
        // SAFETY: the buffers are n long, or NULL.
        unsafe {
            if rng.random_bool(0.5) {
                let mut out = vec![null(); n];
                (f.get_string)(c, ptr_or_null(vrs, rng), n, mut_or_null(&mut out, rng))
            } else {
                let vals = vec![c"s".as_ptr(); n];
                (f.set_string)(c, ptr_or_null(vrs, rng), n, ptr_or_null(&vals, rng))
            }
        }
    }

    /// A step, mostly short and from the time reached.
    unsafe fn do_step(&mut self, rng: &mut Rng) -> c_int {
        let h = if rng.random_bool(0.7) {
            1e-3 * rng.random::<f64>() + 1e-6
        } else {
            real(rng)
        };
        let at = if rng.random_bool(0.8) {
            self.time
        } else {
            real(rng)
        };
        // SAFETY: scalar arguments only.
        let s = unsafe { (self.t.f.do_step)(self.c, at, h, 1) };
        if s == 0 {
            self.time = at + h;
        }
        s
    }

    /// fmi2CancelStep or one of the status functions, of a random kind.
    unsafe fn status(&self, rng: &mut Rng) -> c_int {
        let (f, c) = (self.t.f, self.c);
        // SAFETY: each output is a local, or NULL.
        unsafe {
            match rng.random_range(0..4) {
                0 => (f.cancel_step)(c),
                1 => {
                    let mut v = 0;
                    (f.get_status)(
                        c,
                        rng.random_range(-1..5),
                        if rng.random_bool(0.9) {
                            &mut v
                        } else {
                            null_mut()
                        },
                    )
                }
                2 => {
                    let mut v = 0.0;
                    (f.get_real_status)(c, rng.random_range(-1..5), &mut v)
                }
                _ => {
                    let mut v = 0;
                    (f.get_boolean_status)(c, rng.random_range(-1..5), &mut v)
                }
            }
        }
    }

    /// `s` serialized, then corrupted, truncated or kept, and read back.
    unsafe fn serialize_round_trip(&mut self, s: *mut c_void, rng: &mut Rng) -> c_int {
        let (f, c) = (self.t.f, self.c);
        let mut size = 0;
        // SAFETY: `s` is a live state of this instance; the buffer is `size` long.
        unsafe {
            let st = (f.serialized_fmu_state_size)(c, s, &mut size);
            if st != 0 {
                return st;
            }
            let mut buf = vec![0u8; size];
            let st = (f.serialize_fmu_state)(c, s, buf.as_mut_ptr() as *mut c_char, size);
            if st != 0 || buf.is_empty() {
                return st;
            }
            // Corrupt, truncate or keep, then read back.
            match rng.random_range(0..4) {
                0 => {
                    let i = rng.random_range(0..buf.len());
                    buf[i] ^= 1 << rng.random_range(0..8);
                }
                1 => buf.truncate(rng.random_range(0..buf.len())),
                _ => {}
            }
            let mut restored = null_mut();
            let st = (f.deserialize_fmu_state)(
                c,
                buf.as_ptr() as *const c_char,
                buf.len(),
                &mut restored,
            );
            if !restored.is_null() {
                self.states.push(restored);
            }
            st
        }
    }

    /// Random bytes read back as an FMU state.
    unsafe fn deserialize_junk(&mut self, rng: &mut Rng) -> c_int {
        let junk: Vec<u8> = (0..rng.random_range(0..64)).map(|_| rng.random()).collect();
        let mut restored = null_mut();
        // SAFETY: the buffer is as long as said, or NULL.
        let st = unsafe {
            (self.t.f.deserialize_fmu_state)(
                self.c,
                ptr_or_null(&junk, rng) as *const c_char,
                junk.len(),
                &mut restored,
            )
        };
        if !restored.is_null() {
            self.states.push(restored);
        }
        st
    }

    unsafe fn directional_derivative(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let n = vrs.len();
        let known = self.t.vrs(rng);
        let seeds: Vec<f64> = known.iter().map(|_| real(rng)).collect();
        let mut out = vec![0.0; n];
        // SAFETY: each buffer is as long as the length passed with it, or NULL.
        unsafe {
            (self.t.f.get_directional_derivative)(
                self.c,
                ptr_or_null(vrs, rng),
                n,
                ptr_or_null(&known, rng),
                known.len(),
                ptr_or_null(&seeds, rng),
                mut_or_null(&mut out, rng),
            )
        }
    }

    unsafe fn input_or_output_derivatives(&self, vrs: &[u32], rng: &mut Rng) -> c_int {
        let (f, c, n) = (self.t.f, self.c, vrs.len());
        let orders: Vec<c_int> = (0..n).map(|_| rng.random_range(-1..4)).collect();
        // SAFETY: the buffers are n long, or NULL.
        unsafe {
            if rng.random_bool(0.5) {
                let mut out = vec![0.0; n];
                (f.get_real_output_derivatives)(
                    c,
                    ptr_or_null(vrs, rng),
                    n,
                    ptr_or_null(&orders, rng),
                    mut_or_null(&mut out, rng),
                )
            } else {
                let vals: Vec<f64> = (0..n).map(|_| real(rng)).collect();
                (f.set_real_input_derivatives)(
                    c,
                    ptr_or_null(vrs, rng),
                    n,
                    ptr_or_null(&orders, rng),
                    ptr_or_null(&vals, rng),
                )
            }
        }
    }

    /// fmi2SetDebugLogging with random categories, then the status
    /// categories on again.
    unsafe fn set_debug_logging(&self, rng: &mut Rng) -> c_int {
        let (f, c, categories) = (self.t.f, self.c, self.categories);
        let k = rng.random_range(0..3);
        let chosen: Vec<*const c_char> = (0..k)
            .map(|_| categories[rng.random_range(0..categories.len())].as_ptr())
            .collect();
        // SAFETY: `chosen` holds k category names, alive during the call, or is NULL.
        let status = unsafe {
            (f.set_debug_logging)(c, rng.random_range(0..2), k, ptr_or_null(&chosen, rng))
        };
        // The call may switch the status categories off; on
        // again, so every later refusal must still explain itself.
        let status_categories = [
            c"logStatusWarning",
            c"logStatusDiscard",
            c"logStatusError",
            c"logStatusFatal",
        ]
        .map(|s| s.as_ptr());
        // SAFETY: four category names, alive during the call.
        unsafe { (f.set_debug_logging)(c, 1, status_categories.len(), status_categories.as_ptr()) };
        status
    }

    /// Frees the states and the instance, each once.
    pub(super) unsafe fn free(self) {
        let (f, c) = (self.t.f, self.c);
        // SAFETY: our states and instance, each freed once.
        unsafe {
            for mut s in self.states {
                (f.free_fmu_state)(c, &mut s);
            }
            (f.free_instance)(c);
        }
    }
}
