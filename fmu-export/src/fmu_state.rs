//! FMU states (fmi2GetFMUstate and friends) and their serialized form.
//!
//! A state is a value: the state machine's state, the time, the experiment,
//! every variable's value and the model's own memory. The byte format is
//! versioned and self-describing, and checked when read:
//!
//! ```text
//! "FMUSTATE"            8 bytes, magic
//! version               u32 (1)
//! GUID                  u32 length + UTF-8 bytes: the model the state belongs to
//! state machine         u8, time f64, start time f64, stop time u8 flag + f64, outputs stale u8
//! values                u32 count, then per value reference a tag (0 none, 1 Real, 2 Boolean,
//!                       3 Integer, 4 elements) and its bytes; elements: u8 type (the order of
//!                       `Elements`), u32 count, each element little-endian (a Boolean one byte,
//!                       a String or Binary a u32 length and its bytes)
//! model memory          u32 count + that many f64
//! checksum              u64 FNV-1a of every byte before it
//! ```
//! All numbers little-endian.

use crate::instance::State;
use crate::values::{Reader, Values};
use model_description::Elements;

const MAGIC: &[u8; 8] = b"FMUSTATE";
pub(crate) const FORMAT_VERSION: u32 = 1;

/// Marks a pointer handed out as an fmi2FMUstate.
pub(crate) const STATE_BOX_MAGIC: u64 = 0x4d52_465f_5354_4154; // "MRF_STAT"

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Snapshot {
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub outputs_stale: bool,
    pub values: Values,
    pub model: Vec<f64>,
}

/// What an fmi2FMUstate points to.
pub(crate) struct StateBox {
    pub magic: u64,
    pub snapshot: Snapshot,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn state_code(s: State) -> u8 {
    match s {
        State::Instantiated => 0,
        State::InitializationMode => 1,
        State::StepComplete => 2,
        State::Terminated => 3,
        State::Error => 4,
        State::EventMode => 5,
        State::ContinuousTimeMode => 6,
    }
}

fn state_from_code(c: u8) -> Result<State, String> {
    Ok(match c {
        0 => State::Instantiated,
        1 => State::InitializationMode,
        2 => State::StepComplete,
        3 => State::Terminated,
        5 => State::EventMode,
        6 => State::ContinuousTimeMode,
        other => {
            return Err(format!(
                "state machine code {other} is not a state an FMU state may hold"
            ));
        }
    })
}

impl Snapshot {
    pub fn to_bytes(&self, guid: &str) -> Vec<u8> {
        let mut out = Vec::with_capacity(256);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid.as_bytes());
        out.push(state_code(self.state));
        out.extend_from_slice(&self.time.to_le_bytes());
        out.extend_from_slice(&self.start_time.to_le_bytes());
        out.push(u8::from(self.stop_time.is_some()));
        out.extend_from_slice(&self.stop_time.unwrap_or(0.0).to_le_bytes());
        out.push(u8::from(self.outputs_stale));
        self.values.encode(&mut out);
        out.extend_from_slice(&(self.model.len() as u32).to_le_bytes());
        for v in &self.model {
            out.extend_from_slice(&v.to_le_bytes());
        }
        let checksum = fnv1a(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    /// Reads a serialized state, checking magic, version, model, layout and
    /// checksum. `template` is a fresh set of this model's values.
    pub fn from_bytes(bytes: &[u8], guid: &str, template: &Values) -> Result<Snapshot, String> {
        if bytes.len() < MAGIC.len() + 4 + 8 {
            return Err(format!(
                "truncated: {} bytes cannot hold an FMU state",
                bytes.len()
            ));
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let mut r = Reader::new(body);
        if r.take(8, "the magic")? != MAGIC {
            return Err("not an FMU state of this project (wrong magic bytes)".into());
        }
        let version = r.u32("the format version")?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "format version {version} is not supported (this FMU reads version {FORMAT_VERSION})"
            ));
        }
        let n = r.u32("the GUID length")? as usize;
        let their_guid = String::from_utf8_lossy(r.take(n, "the GUID")?).into_owned();
        if their_guid != guid {
            return Err(format!(
                "the state belongs to the FMU with GUID {their_guid}, not to this one ({guid})"
            ));
        }
        let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
        if stored != fnv1a(body) {
            return Err("checksum mismatch: the state bytes are corrupt or truncated".into());
        }
        let state = state_from_code(r.u8("the state machine")?)?;
        let time = r.f64("the time")?;
        let start_time = r.f64("the start time")?;
        let stop_defined = r.u8("the stop-time flag")?;
        let stop = r.f64("the stop time")?;
        let outputs_stale = r.u8("the outputs flag")? != 0;
        let values = Values::decode(&mut r, template)?;
        let m = r.u32("the model memory length")? as usize;
        if m > r.remaining() / 8 {
            return Err(format!("truncated: the model memory claims {m} numbers"));
        }
        let model = (0..m)
            .map(|_| r.f64("the model memory"))
            .collect::<Result<Vec<_>, _>>()?;
        if r.remaining() != 0 {
            return Err(format!(
                "{} unexpected bytes after the model memory at offset {}",
                r.remaining(),
                r.position()
            ));
        }
        if !time.is_finite() || !start_time.is_finite() {
            return Err("the time is not finite".into());
        }
        Ok(Snapshot {
            state,
            time,
            start_time,
            stop_time: (stop_defined != 0).then_some(stop),
            outputs_stale,
            values,
            model,
        })
    }
}

/// The type code of `e` in the serialized state (the order of `Elements`).
fn elements_code(e: &Elements) -> u8 {
    match e {
        Elements::Float64(_) => 0,
        Elements::Float32(_) => 1,
        Elements::Int8(_) => 2,
        Elements::UInt8(_) => 3,
        Elements::Int16(_) => 4,
        Elements::UInt16(_) => 5,
        Elements::Int32(_) => 6,
        Elements::UInt32(_) => 7,
        Elements::Int64(_) => 8,
        Elements::UInt64(_) => 9,
        Elements::Boolean(_) => 10,
        Elements::String(_) => 11,
        Elements::Binary(_) => 12,
    }
}

fn bytes_of(bytes: &[u8], out: &mut Vec<u8>) {
    out.extend_from_slice(&(bytes.len() as u32).to_le_bytes());
    out.extend_from_slice(bytes);
}

/// Appends the elements of one variable: type, count, values.
pub(crate) fn encode_elements(e: &Elements, out: &mut Vec<u8>) {
    out.push(elements_code(e));
    out.extend_from_slice(&(e.len() as u32).to_le_bytes());
    macro_rules! numbers {
        ($v:expr) => {
            $v.iter()
                .for_each(|x| out.extend_from_slice(&x.to_le_bytes()))
        };
    }
    match e {
        Elements::Float64(v) => numbers!(v),
        Elements::Float32(v) => numbers!(v),
        Elements::Int8(v) => numbers!(v),
        Elements::UInt8(v) => numbers!(v),
        Elements::Int16(v) => numbers!(v),
        Elements::UInt16(v) => numbers!(v),
        Elements::Int32(v) => numbers!(v),
        Elements::UInt32(v) => numbers!(v),
        Elements::Int64(v) => numbers!(v),
        Elements::UInt64(v) => numbers!(v),
        Elements::Boolean(v) => v.iter().for_each(|b| out.push(u8::from(*b))),
        Elements::String(v) => v.iter().for_each(|s| bytes_of(s.as_bytes(), out)),
        Elements::Binary(v) => v.iter().for_each(|b| bytes_of(b, out)),
    }
}

/// Reads what [`encode_elements`] wrote for a variable whose elements are
/// like `template` (the same type and count).
pub(crate) fn decode_elements(r: &mut Reader<'_>, template: &Elements) -> Result<Elements, String> {
    let code = r.u8("an element type")?;
    if code != elements_code(template) {
        return Err(format!(
            "element type {code} where this model has {:?}",
            template.value_type()
        ));
    }
    let n = r.u32("an element count")? as usize;
    if n != template.len() {
        return Err(format!(
            "{n} elements where this model has {}",
            template.len()
        ));
    }
    macro_rules! numbers {
        ($variant:ident, $t:ty) => {{
            let size = std::mem::size_of::<$t>();
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                let b = r.take(size, "an element")?;
                v.push(<$t>::from_le_bytes(b.try_into().expect("the size")));
            }
            Elements::$variant(v)
        }};
    }
    let bytes = |r: &mut Reader<'_>| -> Result<Vec<u8>, String> {
        let len = r.u32("a length")? as usize;
        Ok(r.take(len, "a String or Binary element")?.to_vec())
    };
    Ok(match template {
        Elements::Float64(_) => numbers!(Float64, f64),
        Elements::Float32(_) => numbers!(Float32, f32),
        Elements::Int8(_) => numbers!(Int8, i8),
        Elements::UInt8(_) => numbers!(UInt8, u8),
        Elements::Int16(_) => numbers!(Int16, i16),
        Elements::UInt16(_) => numbers!(UInt16, u16),
        Elements::Int32(_) => numbers!(Int32, i32),
        Elements::UInt32(_) => numbers!(UInt32, u32),
        Elements::Int64(_) => numbers!(Int64, i64),
        Elements::UInt64(_) => numbers!(UInt64, u64),
        Elements::Boolean(_) => Elements::Boolean(
            (0..n)
                .map(|_| match r.u8("a Boolean element")? {
                    0 => Ok(false),
                    1 => Ok(true),
                    other => Err(format!("Boolean byte {other} is neither 0 nor 1")),
                })
                .collect::<Result<_, _>>()?,
        ),
        Elements::String(_) => Elements::String(
            (0..n)
                .map(|_| {
                    String::from_utf8(bytes(r)?).map_err(|_| "a String is not UTF-8".to_owned())
                })
                .collect::<Result<_, _>>()?,
        ),
        Elements::Binary(_) => {
            Elements::Binary((0..n).map(|_| bytes(r)).collect::<Result<_, _>>()?)
        }
    })
}
