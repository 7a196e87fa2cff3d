#![doc = include_str!("../README.md")]
//!
//! # Conventions
//!
//! Every item is named after its C counterpart: `fmi2Real` is [`Fmi2Real`],
//! `fmi2OK` is [`FMI2_OK`], `fmi3Float64` is [`fmi3::Fmi3Float64`]. Section
//! numbers refer to the FMI 2.0.4 and FMI 3.0 specifications.
//!
//! Enum-like C types (`fmi2Status`, `fmi2Type`, `fmi3DependencyKind`, ...)
//! are plain integers with one constant per enumerator, not Rust enums: a C
//! caller may pass any value, and a Rust `enum` holding a value outside its
//! variants would be undefined behaviour. Match on the constants and treat
//! every other value as invalid input.
//!
//! # Examples
//!
//! The two examples above (a `fmi2DoStep` called through its C function
//! type, an FMI 3.0 logger) cover the plain type aliases and constants;
//! those items have no example of their own, as one would only repeat
//! their C declaration. [`status_name`], the `#[repr(C)]` structs and the
//! module [`fmi3`] have one each.
#![deny(missing_docs)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component` (`fmi2TypesPlatform.h`, FMI 2.0 section 2.1.2): the
/// opaque handle of one FMU instance, returned by `fmi2Instantiate` and
/// passed to every other function of that instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment` (FMI 2.0 section 2.1.2): the importer's
/// opaque pointer from [`Fmi2CallbackFunctions::component_environment`],
/// passed back unchanged as the first argument of every callback.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate` (FMI 2.0 sections 2.1.2 and 2.1.8): an opaque copy of an
/// instance's complete state, made by `fmi2GetFMUstate` and restored by
/// `fmi2SetFMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference` (FMI 2.0 section 2.1.2): identifies a variable of
/// one type in the C calls, as the `valueReference` attribute of its
/// `<ScalarVariable>` in `modelDescription.xml` declares.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real` (FMI 2.0 section 2.1.2): C `double`.
pub type Fmi2Real = f64;
/// `fmi2Integer` (FMI 2.0 section 2.1.2): C `int`; also carries the values
/// of Enumeration variables.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (FMI 2.0 section 2.1.2): C `int`, [`FMI2_TRUE`] or
/// [`FMI2_FALSE`] (unlike FMI 3.0's one-byte `bool`).
pub type Fmi2Boolean = c_int;
/// `fmi2Char` (FMI 2.0 section 2.1.2): C `char`, the element of
/// [`Fmi2String`].
pub type Fmi2Char = c_char;
/// `fmi2String` (FMI 2.0 section 2.1.2): a NUL-terminated C string
/// (`const fmi2Char*`), UTF-8 by the standard's convention.
pub type Fmi2String = *const c_char;
/// `fmi2Byte` (FMI 2.0 section 2.1.2): C `char`, the element of a
/// serialized FMU state (`fmi2SerializeFMUstate`).
pub type Fmi2Byte = c_char;
/// `fmi2Status` (`fmi2FunctionTypes.h`, FMI 2.0 section 2.1.3): what every
/// function returns, one of [`FMI2_OK`] ... [`FMI2_PENDING`]; the values
/// are ordered by severity.
pub type Fmi2Status = c_int;
/// `fmi2Type` (FMI 2.0 section 2.1.5): the interface `fmi2Instantiate` is
/// asked for, [`FMI2_MODEL_EXCHANGE`] or [`FMI2_CO_SIMULATION`].
pub type Fmi2Type = c_int;
/// `fmi2StatusKind` (FMI 2.0 section 4.2.3): which status
/// `fmi2GetXXXStatus` of a Co-Simulation slave reports.
pub type Fmi2StatusKind = c_int;

/// `fmi2True` (FMI 2.0 section 2.1.2).
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False` (FMI 2.0 section 2.1.2).
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2OK` (FMI 2.0 section 2.1.3): all well.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning` (FMI 2.0 section 2.1.3): things are not quite right, but
/// the computation can continue; the FMU has called the logger.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard` (FMI 2.0 section 2.1.3): the call was not carried out
/// (for example a step the slave cannot complete); the importer may retry
/// differently, otherwise it must treat it as an error.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error` (FMI 2.0 section 2.1.3): the call failed, this instance
/// cannot continue (other instances are not affected).
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal` (FMI 2.0 section 2.1.3): the state of all instances of the
/// model is possibly corrupted.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2Pending` (FMI 2.0 section 2.1.3): Co-Simulation only, an
/// asynchronous `fmi2DoStep` is still running.
pub const FMI2_PENDING: Fmi2Status = 5;

/// The C name of a status, for messages: `"fmi2OK"` ... `"fmi2Pending"`,
/// `"an unknown status"` for any other value. FMI 3.0's statuses have the
/// same values, so this also names an [`fmi3::Fmi3Status`] (in FMI 2.0
/// words).
///
/// ```
/// assert_eq!(fmu_ffi::status_name(fmu_ffi::FMI2_DISCARD), "fmi2Discard");
/// assert_eq!(fmu_ffi::status_name(42), "an unknown status");
/// ```
pub fn status_name(status: Fmi2Status) -> &'static str {
    match status {
        FMI2_OK => "fmi2OK",
        FMI2_WARNING => "fmi2Warning",
        FMI2_DISCARD => "fmi2Discard",
        FMI2_ERROR => "fmi2Error",
        FMI2_FATAL => "fmi2Fatal",
        FMI2_PENDING => "fmi2Pending",
        _ => "an unknown status",
    }
}

/// `fmi2ModelExchange` (FMI 2.0 section 2.1.5).
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// `fmi2CoSimulation` (FMI 2.0 section 2.1.5).
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2DoStepStatus` (FMI 2.0 section 4.2.3): the status of an
/// asynchronous `fmi2DoStep` (`fmi2GetStatus`).
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
/// `fmi2PendingStatus` (FMI 2.0 section 4.2.3): what the slave is doing
/// while `fmi2DoStep` is pending (`fmi2GetStringStatus`).
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime` (FMI 2.0 section 4.2.3): the end time of the
/// last completed communication step, after `fmi2DoStep` returned
/// fmi2Discard (`fmi2GetRealStatus`).
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// `fmi2Terminated` (FMI 2.0 section 4.2.3): whether the slave wants the
/// simulation to end (`fmi2GetBooleanStatus`).
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger` (FMI 2.0 section 2.1.5): the importer's logger,
/// called as `logger(componentEnvironment, instanceName, status, category,
/// message, ...)`. It is variadic, printf-like: `message` is a format with
/// `%` directives for the trailing arguments, so an FMU that passes a
/// ready-made text must escape every `%` as `%%`. Stable Rust can call
/// such a function but not define one.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory` (FMI 2.0 section 2.1.5): `calloc`-like,
/// `(nobj, size)`: zeroed memory for `nobj` objects of `size` bytes, NULL
/// on failure.
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory` (FMI 2.0 section 2.1.5): `free`-like, releases
/// what [`Fmi2CallbackAllocateMemory`] returned (NULL is allowed).
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished` (FMI 2.0 sections 2.1.5 and 4.2.2): how a slave with
/// asynchronous `fmi2DoStep` reports the end of the step.
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status);

/// `fmi2CallbackFunctions` (FMI 2.0 section 2.1.5): the importer's
/// callbacks, passed by pointer to `fmi2Instantiate`. A careful FMU checks
/// every pointer for NULL before it calls it, and copies the struct at
/// instantiation, as the standard allows the importer to free it
/// afterwards.
///
/// ```
/// use fmu_ffi::Fmi2CallbackFunctions;
///
/// // Five pointers, as in the C struct.
/// assert_eq!(std::mem::size_of::<Fmi2CallbackFunctions>(), 5 * std::mem::size_of::<usize>());
/// let callbacks = Fmi2CallbackFunctions {
///     logger: None, // an importer without a logger: the FMU must not call it
///     allocate_memory: None,
///     free_memory: None,
///     step_finished: None,
///     component_environment: std::ptr::null_mut(),
/// };
/// let copy = callbacks; // Copy: an FMU keeps its own at instantiation
/// assert!(copy.logger.is_none() && copy.component_environment.is_null());
/// ```
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// `logger`: where the FMU reports its messages.
    pub logger: Option<Fmi2CallbackLogger>,
    /// `allocateMemory`: memory for the FMU (the export layer of this
    /// workspace, fmu-export, uses Rust's allocator instead).
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    /// `freeMemory`: releases what `allocate_memory` returned.
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    /// `stepFinished`: for asynchronous Co-Simulation steps; NULL when the
    /// importer does not use them.
    pub step_finished: Option<Fmi2StepFinished>,
    /// `componentEnvironment`: the importer's pointer, passed back as the
    /// first argument of `logger` and `step_finished`.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (FMI 2.0 section 3.2.2): what a Model Exchange FMU
/// reports from `fmi2NewDiscreteStates` at an event.
///
/// ```
/// use fmu_ffi::{Fmi2EventInfo, FMI2_FALSE, FMI2_TRUE};
///
/// // Five C ints, padding, then a double: the layout of fmi2EventInfo.
/// assert_eq!(std::mem::size_of::<Fmi2EventInfo>(), 32);
/// assert_eq!(std::mem::offset_of!(Fmi2EventInfo, next_event_time), 24);
/// let bounce = Fmi2EventInfo {
///     new_discrete_states_needed: FMI2_FALSE,
///     terminate_simulation: FMI2_FALSE,
///     nominals_of_continuous_states_changed: FMI2_FALSE,
///     values_of_continuous_states_changed: FMI2_TRUE, // the speed was reversed
///     next_event_time_defined: FMI2_FALSE,
///     next_event_time: 0.0,
/// };
/// assert_eq!(bounce.values_of_continuous_states_changed, 1);
/// ```
#[repr(C)]
pub struct Fmi2EventInfo {
    /// `newDiscreteStatesNeeded`: the importer must call
    /// `fmi2NewDiscreteStates` again (event iteration).
    pub new_discrete_states_needed: Fmi2Boolean,
    /// `terminateSimulation`: the model wants the simulation to end.
    pub terminate_simulation: Fmi2Boolean,
    /// `nominalsOfContinuousStatesChanged`: the importer should read the
    /// nominals again (`fmi2GetNominalsOfContinuousStates`).
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// `valuesOfContinuousStatesChanged`: the event reset continuous
    /// states; the importer must read them again and restart its solver.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `nextEventTimeDefined`: `next_event_time` holds a time event.
    pub next_event_time_defined: Fmi2Boolean,
    /// `nextEventTime`: the time of the next time event, in seconds (valid
    /// only when `next_event_time_defined` is true).
    pub next_event_time: Fmi2Real,
}

/// The C types and constants of FMI 3.0 (`fmi3PlatformTypes.h`,
/// `fmi3FunctionTypes.h`): the same conventions as the FMI 2.0 items
/// (enum-like arguments as plain integers). The status codes are those of
/// FMI 2.0 (fmi3OK = 0 ... fmi3Fatal = 4; FMI 3.0 has no Pending), which is
/// what lets one export layer answer both standards.
///
/// Scheduled Execution's types are declared only as far as an FMU must
/// name them in the signatures of `fmi3InstantiateScheduledExecution` and
/// the Clock functions.
///
/// ```
/// use fmu_ffi::fmi3::{Fmi3Boolean, Fmi3Status, FMI3_DISCARD, FMI3_ERROR, FMI3_FATAL, FMI3_OK};
/// use fmu_ffi::{FMI2_DISCARD, FMI2_ERROR, FMI2_OK};
///
/// // fmi3Boolean is C's one-byte bool, fmi2Boolean a C int.
/// assert_eq!(std::mem::size_of::<Fmi3Boolean>(), 1);
/// assert_eq!(std::mem::size_of::<fmu_ffi::Fmi2Boolean>(), 4);
/// // The status codes agree, so one layer can answer both standards.
/// assert_eq!([FMI3_OK, FMI3_DISCARD, FMI3_ERROR], [FMI2_OK, FMI2_DISCARD, FMI2_ERROR]);
/// let worst: Fmi3Status = [FMI3_OK, FMI3_FATAL, FMI3_ERROR].into_iter().max().unwrap();
/// assert_eq!(worst, FMI3_FATAL); // ordered by severity
/// ```
pub mod fmi3 {
    use std::ffi::{c_char, c_void};

    /// `fmi3Instance` (`fmi3PlatformTypes.h`, FMI 3.0 section 2.2.3): the
    /// opaque handle of one FMU instance, returned by
    /// `fmi3InstantiateXXX`.
    pub type Fmi3Instance = *mut c_void;
    /// `fmi3InstanceEnvironment` (FMI 3.0 section 2.2.3): the importer's
    /// opaque pointer, given at instantiation and passed back unchanged as
    /// the first argument of every callback.
    pub type Fmi3InstanceEnvironment = *mut c_void;
    /// `fmi3FMUState` (FMI 3.0 sections 2.2.3 and 2.2.7.4): an opaque copy
    /// of an instance's complete state (`fmi3GetFMUState`,
    /// `fmi3SetFMUState`).
    pub type Fmi3FmuState = *mut c_void;
    /// `fmi3ValueReference` (FMI 3.0 section 2.2.3): identifies a variable,
    /// unique among all variables of the FMU (not per type as in FMI 2.0).
    pub type Fmi3ValueReference = u32;
    /// `fmi3Float32` (FMI 3.0 section 2.2.3): C `float`.
    pub type Fmi3Float32 = f32;
    /// `fmi3Float64` (FMI 3.0 section 2.2.3): C `double`; also the type of
    /// time.
    pub type Fmi3Float64 = f64;
    /// `fmi3Int8` (FMI 3.0 section 2.2.3): `int8_t`.
    pub type Fmi3Int8 = i8;
    /// `fmi3UInt8` (FMI 3.0 section 2.2.3): `uint8_t`.
    pub type Fmi3UInt8 = u8;
    /// `fmi3Int16` (FMI 3.0 section 2.2.3): `int16_t`.
    pub type Fmi3Int16 = i16;
    /// `fmi3UInt16` (FMI 3.0 section 2.2.3): `uint16_t`.
    pub type Fmi3UInt16 = u16;
    /// `fmi3Int32` (FMI 3.0 section 2.2.3): `int32_t`.
    pub type Fmi3Int32 = i32;
    /// `fmi3UInt32` (FMI 3.0 section 2.2.3): `uint32_t`.
    pub type Fmi3UInt32 = u32;
    /// `fmi3Int64` (FMI 3.0 section 2.2.3): `int64_t`. Enumeration
    /// variables are read and written as `fmi3Int64`
    /// (`fmi3GetInt64`/`fmi3SetInt64`).
    pub type Fmi3Int64 = i64;
    /// `fmi3UInt64` (FMI 3.0 section 2.2.3): `uint64_t`; also the type of
    /// Clock interval counters and resolutions.
    pub type Fmi3UInt64 = u64;
    /// `fmi3Boolean` (FMI 3.0 section 2.2.3): C99 `bool`, one byte (unlike
    /// FMI 2.0's `int`).
    pub type Fmi3Boolean = bool;
    /// `fmi3String` (FMI 3.0 section 2.2.3): a NUL-terminated UTF-8 C
    /// string (`const fmi3Char*`).
    pub type Fmi3String = *const c_char;
    /// `fmi3Byte` (FMI 3.0 section 2.2.3): `uint8_t`, the element of a
    /// Binary value and of a serialized FMU state.
    pub type Fmi3Byte = u8;
    /// `fmi3Binary` (FMI 3.0 section 2.2.3): a pointer to bytes whose
    /// length is passed beside it (`valueSizes` in `fmi3GetBinary`).
    pub type Fmi3Binary = *const Fmi3Byte;
    /// `fmi3Clock` (FMI 3.0 sections 2.2.3 and 2.2.8): C99 `bool`, whether
    /// a Clock is active.
    pub type Fmi3Clock = bool;
    /// `fmi3Status` (`fmi3FunctionTypes.h`, FMI 3.0 section 2.2.4): what
    /// every function returns, one of [`FMI3_OK`] ... [`FMI3_FATAL`].
    pub type Fmi3Status = i32;
    /// `fmi3DependencyKind` (FMI 3.0 section 2.2.9): how an unknown depends
    /// on a known in `fmi3GetVariableDependencies`, one of
    /// [`FMI3_INDEPENDENT`] ... [`FMI3_DEPENDENT`].
    pub type Fmi3DependencyKind = i32;
    /// `fmi3IntervalQualifier` (FMI 3.0 section 2.2.8.4): what
    /// `fmi3GetIntervalDecimal`/`fmi3GetIntervalFraction` say about a
    /// Clock's interval (`fmi3IntervalNotYetKnown` = 0,
    /// `fmi3IntervalUnchanged` = 1, `fmi3IntervalChanged` = 2).
    pub type Fmi3IntervalQualifier = i32;

    /// `fmi3OK` (FMI 3.0 section 2.2.4): all well.
    pub const FMI3_OK: Fmi3Status = 0;
    /// `fmi3Warning` (FMI 3.0 section 2.2.4): things are not quite right,
    /// but the computation can continue; the FMU has logged why.
    pub const FMI3_WARNING: Fmi3Status = 1;
    /// `fmi3Discard` (FMI 3.0 section 2.2.4): the call was not successful
    /// and the FMU is in the same state as before; the importer may try
    /// differently (for example a smaller step).
    pub const FMI3_DISCARD: Fmi3Status = 2;
    /// `fmi3Error` (FMI 3.0 section 2.2.4): the call failed (also for an
    /// illegal argument or a call the state machine does not allow); this
    /// instance cannot continue unless an FMU state is restored.
    pub const FMI3_ERROR: Fmi3Status = 3;
    /// `fmi3Fatal` (FMI 3.0 section 2.2.4): the state of all instances of
    /// the model is irreparably corrupted.
    pub const FMI3_FATAL: Fmi3Status = 4;

    /// `fmi3Independent` (FMI 3.0 section 2.2.9): the header's first
    /// enumerator; it has no counterpart among the XML's `dependenciesKind`
    /// values (FMI 3.0 section 2.4.8).
    pub const FMI3_INDEPENDENT: Fmi3DependencyKind = 0;
    /// `fmi3Constant` (FMI 3.0 sections 2.2.9 and 2.4.8): the known enters
    /// linearly with a factor evaluated before
    /// `fmi3EnterInitializationMode`.
    pub const FMI3_CONSTANT: Fmi3DependencyKind = 1;
    /// `fmi3Fixed` (FMI 3.0 sections 2.2.9 and 2.4.8): linearly, with a
    /// factor evaluated before `fmi3ExitInitializationMode`.
    pub const FMI3_FIXED: Fmi3DependencyKind = 2;
    /// `fmi3Tunable` (FMI 3.0 sections 2.2.9 and 2.4.8): linearly, with a
    /// factor evaluated again when a tunable parameter changes (in Event
    /// Mode or at a communication point).
    pub const FMI3_TUNABLE: Fmi3DependencyKind = 3;
    /// `fmi3Discrete` (FMI 3.0 sections 2.2.9 and 2.4.8): linearly, with a
    /// factor evaluated again in Event Mode or at a communication point.
    pub const FMI3_DISCRETE: Fmi3DependencyKind = 4;
    /// `fmi3Dependent` (FMI 3.0 sections 2.2.9 and 2.4.8): a dependency of
    /// no particular structure (possibly nonlinear).
    pub const FMI3_DEPENDENT: Fmi3DependencyKind = 5;

    /// `fmi3LogMessageCallback` (FMI 3.0 section 2.3.1): the importer's
    /// logger, called as `logMessage(instanceEnvironment, status,
    /// category, message)`. Not variadic: the message is the text itself,
    /// so a Rust function can be one (see the crate example).
    pub type Fmi3LogMessageCallback =
        unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String);
    /// `fmi3IntermediateUpdateCallback` (FMI 3.0 section 4.2.2): called by
    /// a Co-Simulation FMU inside `fmi3DoStep`, so that the importer can
    /// read or set intermediate variables or ask for an early return. The
    /// arguments are `(instanceEnvironment, intermediateUpdateTime,
    /// intermediateVariableSetRequested, intermediateVariableGetAllowed,
    /// intermediateStepFinished, canReturnEarly, *earlyReturnRequested,
    /// *earlyReturnTime)`.
    pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        Fmi3Float64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut Fmi3Float64,
    );
    /// `fmi3ClockUpdateCallback` (FMI 3.0 section 5.2.1): how a Scheduled
    /// Execution FMU tells the importer that a Clock is about to tick.
    pub type Fmi3ClockUpdateCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment);
    /// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback` (FMI
    /// 3.0 section 5.1.2): one signature for both, bracketing a critical
    /// section of a Scheduled Execution FMU.
    pub type Fmi3PreemptionCallback = unsafe extern "C" fn();
    /// Not an FMI type: a stand-in for a pointer argument that an FMU only
    /// passes on and never dereferences.
    pub type Fmi3Opaque = *mut c_void;
}
