//! The values of an FMI 3.0 variable of any type, got and set with the
//! function of its type (FMI 3.0 2.2.6.1: fmi3Get{VariableType} and
//! fmi3Set{VariableType}), scalars and arrays alike (nValues is the number
//! of elements, the product of the dimensions, 2.4.7.4).

use super::{Instance3, Variable3};
use anyhow::{bail, Context, Result};
use std::ffi::{c_char, CStr, CString};

/// The values of one variable (one element for a scalar), of its type.
/// Enumerations are Int64 (FMI 3.0 2.4.7.7).
#[derive(Debug, Clone, PartialEq)]
pub enum Values3 {
    /// Float32 values.
    Float32(Vec<f32>),
    /// Float64 values.
    Float64(Vec<f64>),
    /// Int8 values.
    Int8(Vec<i8>),
    /// UInt8 values.
    UInt8(Vec<u8>),
    /// Int16 values.
    Int16(Vec<i16>),
    /// UInt16 values.
    UInt16(Vec<u16>),
    /// Int32 values.
    Int32(Vec<i32>),
    /// UInt32 values.
    UInt32(Vec<u32>),
    /// Int64 values.
    Int64(Vec<i64>),
    /// UInt64 values.
    UInt64(Vec<u64>),
    /// Boolean values.
    Boolean(Vec<bool>),
    /// String values.
    String(Vec<String>),
    /// Binary values.
    Binary(Vec<Vec<u8>>),
    /// Clock values (active or not).
    Clock(Vec<bool>),
}

/// `$body` once per integer variant, with `$x` the vector.
macro_rules! each_integer {
    ($self:expr, $x:ident => $body:expr, $other:expr) => {
        match $self {
            Values3::Int8($x) => $body,
            Values3::UInt8($x) => $body,
            Values3::Int16($x) => $body,
            Values3::UInt16($x) => $body,
            Values3::Int32($x) => $body,
            Values3::UInt32($x) => $body,
            Values3::Int64($x) => $body,
            Values3::UInt64($x) => $body,
            _ => $other,
        }
    };
}

impl Values3 {
    /// `n` default values (zero, false, empty) of the variable's type.
    pub fn zeros(type_name: &str, n: usize) -> Result<Self> {
        Ok(match type_name {
            "Float32" => Values3::Float32(vec![0.0; n]),
            "Float64" => Values3::Float64(vec![0.0; n]),
            "Int8" => Values3::Int8(vec![0; n]),
            "UInt8" => Values3::UInt8(vec![0; n]),
            "Int16" => Values3::Int16(vec![0; n]),
            "UInt16" => Values3::UInt16(vec![0; n]),
            "Int32" => Values3::Int32(vec![0; n]),
            "UInt32" => Values3::UInt32(vec![0; n]),
            "Int64" | "Enumeration" => Values3::Int64(vec![0; n]),
            "UInt64" => Values3::UInt64(vec![0; n]),
            "Boolean" => Values3::Boolean(vec![false; n]),
            "String" => Values3::String(vec![String::new(); n]),
            "Binary" => Values3::Binary(vec![Vec::new(); n]),
            "Clock" => Values3::Clock(vec![false; n]),
            other => bail!("{other} is no FMI 3.0 variable type"),
        })
    }

    /// `n` values read from `text` (a start attribute: values separated by
    /// blanks; a Binary's in hex; a String's as written).
    pub fn parse(type_name: &str, text: &str, n: usize) -> Result<Self> {
        fn items<T: std::str::FromStr + Clone>(text: &str, n: usize) -> Result<Vec<T>>
        where
            T::Err: std::error::Error + Send + Sync + 'static,
        {
            let v: Vec<T> = text
                .split_whitespace()
                .map(|x| x.parse::<T>())
                .collect::<Result<_, _>>()
                .with_context(|| format!("{text:?} is not a list of numbers"))?;
            match v.len() {
                1 if n > 1 => Ok(vec![v[0].clone(); n]),
                len if len == n => Ok(v),
                len => bail!("{text:?} has {len} values, the variable {n}"),
            }
        }
        Ok(match type_name {
            "Float32" => Values3::Float32(items(text, n)?),
            "Float64" => Values3::Float64(items(text, n)?),
            "Int8" => Values3::Int8(items(text, n)?),
            "UInt8" => Values3::UInt8(items(text, n)?),
            "Int16" => Values3::Int16(items(text, n)?),
            "UInt16" => Values3::UInt16(items(text, n)?),
            "Int32" => Values3::Int32(items(text, n)?),
            "UInt32" => Values3::UInt32(items(text, n)?),
            "Int64" | "Enumeration" => Values3::Int64(items(text, n)?),
            "UInt64" => Values3::UInt64(items(text, n)?),
            "Boolean" => Values3::Boolean(
                text.split_whitespace()
                    .map(|b| match b {
                        "true" | "1" => Ok(true),
                        "false" | "0" => Ok(false),
                        other => bail!("{other:?} is not true or false"),
                    })
                    .collect::<Result<_>>()?,
            ),
            "String" => Values3::String(vec![text.to_owned(); n]),
            "Binary" => {
                let bytes = (0..text.len() / 2)
                    .map(|i| u8::from_str_radix(&text[2 * i..2 * i + 2], 16))
                    .collect::<Result<Vec<u8>, _>>()
                    .with_context(|| format!("{text:?} is not hexadecimal"))?;
                Values3::Binary(vec![bytes; n])
            }
            other => bail!("no value of a {other} can be written"),
        })
    }

    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Values3::Float32(x) => x.len(),
            Values3::Float64(x) => x.len(),
            Values3::Boolean(x) | Values3::Clock(x) => x.len(),
            Values3::String(x) => x.len(),
            Values3::Binary(x) => x.len(),
            other => each_integer!(other, x => x.len(), 0),
        }
    }

    /// Whether there is no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the values are Float32 or Float64 (the types with
    /// derivatives, FMI 3.0 2.2.11).
    pub fn is_float(&self) -> bool {
        matches!(self, Values3::Float32(_) | Values3::Float64(_))
    }

    /// Element `k` as a number (floats, integers, Booleans as 0 and 1).
    pub fn number(&self, k: usize) -> Option<f64> {
        match self {
            Values3::Float32(x) => x.get(k).map(|&v| f64::from(v)),
            Values3::Float64(x) => x.get(k).copied(),
            Values3::Boolean(x) => x.get(k).map(|&b| f64::from(u8::from(b))),
            other => each_integer!(other, x => x.get(k).map(|&v| v as f64), None),
        }
    }

    /// A copy with float element `k` set to `value` (None for other types).
    pub fn with_float(&self, k: usize, value: f64) -> Option<Self> {
        let mut copy = self.clone();
        match &mut copy {
            Values3::Float32(x) => *x.get_mut(k)? = value as f32,
            Values3::Float64(x) => *x.get_mut(k)? = value,
            _ => return None,
        }
        Some(copy)
    }

    /// A copy with element `k` moved a little: a float by 1e-3 of its size
    /// (at least 1e-3), an integer by one (down if `max` is reached), a
    /// Boolean negated, a String or Binary made longer; None for clocks.
    pub fn perturbed(&self, k: usize, max: Option<f64>) -> Option<Self> {
        if let Some(x) = self.number(k).filter(|_| self.is_float()) {
            return self.with_float(k, x + 1e-3 * x.abs().max(1.0));
        }
        let mut copy = self.clone();
        macro_rules! step {
            ($x:expr) => {{
                let e = $x.get_mut(k)?;
                let up = e
                    .checked_add(1)
                    .filter(|&u| max.is_none_or(|m| (u as f64) <= m));
                *e = match up {
                    Some(u) => u,
                    None => e.checked_sub(1)?,
                };
            }};
        }
        match &mut copy {
            Values3::Boolean(x) => *x.get_mut(k)? ^= true,
            Values3::String(x) => x.get_mut(k)?.push('x'),
            Values3::Binary(x) => x.get_mut(k)?.push(0x2a),
            Values3::Clock(_) | Values3::Float32(_) | Values3::Float64(_) => return None,
            other => each_integer!(other, x => step!(x), return None),
        }
        Some(copy)
    }
}

impl Instance3<'_> {
    /// The `n` values of `v`, with the fmi3Get function of its type.
    pub fn get_values(&mut self, v: &Variable3, n: usize) -> Result<Values3> {
        let mut values = Values3::zeros(&v.type_name, n)?;
        let api = &self.fmu.api;
        let vr = [v.value_reference];
        let (c, vr) = (self.c, vr.as_ptr());
        let (mut strings, mut sizes, mut bytes) = (
            vec![std::ptr::null::<c_char>(); n],
            vec![0usize; n],
            vec![std::ptr::null::<u8>(); n],
        );
        macro_rules! get {
            ($f:ident, $x:ident, $name:literal) => {
                // SAFETY: our instance; the buffer has the length passed.
                (concat!("fmi3", $name), unsafe {
                    (api.$f)(c, vr, 1, $x.as_mut_ptr(), $x.len())
                })
            };
        }
        let (function, status) = match &mut values {
            Values3::Float32(x) => get!(get_float32, x, "GetFloat32"),
            Values3::Float64(x) => get!(get_float64, x, "GetFloat64"),
            Values3::Int8(x) => get!(get_int8, x, "GetInt8"),
            Values3::UInt8(x) => get!(get_uint8, x, "GetUInt8"),
            Values3::Int16(x) => get!(get_int16, x, "GetInt16"),
            Values3::UInt16(x) => get!(get_uint16, x, "GetUInt16"),
            Values3::Int32(x) => get!(get_int32, x, "GetInt32"),
            Values3::UInt32(x) => get!(get_uint32, x, "GetUInt32"),
            Values3::Int64(x) => get!(get_int64, x, "GetInt64"),
            Values3::UInt64(x) => get!(get_uint64, x, "GetUInt64"),
            Values3::Boolean(x) => get!(get_boolean, x, "GetBoolean"),
            // SAFETY (the three below): our instance; buffers of n elements;
            // the FMU owns strings and bytes until the next call.
            Values3::Clock(x) => ("fmi3GetClock", unsafe {
                (api.get_clock)(c, vr, 1, x.as_mut_ptr())
            }),
            Values3::String(_) => ("fmi3GetString", unsafe {
                (api.get_string)(c, vr, 1, strings.as_mut_ptr(), n)
            }),
            Values3::Binary(_) => ("fmi3GetBinary", unsafe {
                (api.get_binary)(c, vr, 1, sizes.as_mut_ptr(), bytes.as_mut_ptr(), n)
            }),
        };
        self.check(function, status)?;
        match &mut values {
            Values3::String(x) => {
                for (out, p) in x.iter_mut().zip(strings) {
                    if !p.is_null() {
                        // SAFETY: a C string the FMU returned (FMI 3.0 2.2.6.1).
                        *out = unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
                    }
                }
            }
            Values3::Binary(x) => {
                for ((out, p), size) in x.iter_mut().zip(bytes).zip(sizes) {
                    if !p.is_null() {
                        // SAFETY: `size` bytes the FMU returned at `p`.
                        *out = unsafe { std::slice::from_raw_parts(p, size) }.to_vec();
                    }
                }
            }
            _ => {}
        }
        Ok(values)
    }

    /// Sets `v` to `values` with the fmi3Set function of its type.
    pub fn set_values(&mut self, v: &Variable3, values: &Values3) -> Result<()> {
        let api = &self.fmu.api;
        let vr = [v.value_reference];
        let (c, vr) = (self.c, vr.as_ptr());
        let owned: Vec<CString> = match values {
            Values3::String(x) => x
                .iter()
                .map(|s| CString::new(s.as_str()))
                .collect::<Result<_, _>>()?,
            _ => Vec::new(),
        };
        let strings: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
        let (sizes, bytes): (Vec<usize>, Vec<*const u8>) = match values {
            Values3::Binary(x) => x.iter().map(|b| (b.len(), b.as_ptr())).unzip(),
            _ => Default::default(),
        };
        macro_rules! set {
            ($f:ident, $x:ident, $name:literal) => {
                // SAFETY: our instance; the buffer has the length passed.
                (concat!("fmi3", $name), unsafe {
                    (api.$f)(c, vr, 1, $x.as_ptr(), $x.len())
                })
            };
        }
        let (function, status) = match values {
            Values3::Float32(x) => set!(set_float32, x, "SetFloat32"),
            Values3::Float64(x) => set!(set_float64, x, "SetFloat64"),
            Values3::Int8(x) => set!(set_int8, x, "SetInt8"),
            Values3::UInt8(x) => set!(set_uint8, x, "SetUInt8"),
            Values3::Int16(x) => set!(set_int16, x, "SetInt16"),
            Values3::UInt16(x) => set!(set_uint16, x, "SetUInt16"),
            Values3::Int32(x) => set!(set_int32, x, "SetInt32"),
            Values3::UInt32(x) => set!(set_uint32, x, "SetUInt32"),
            Values3::Int64(x) => set!(set_int64, x, "SetInt64"),
            Values3::UInt64(x) => set!(set_uint64, x, "SetUInt64"),
            Values3::Boolean(x) => set!(set_boolean, x, "SetBoolean"),
            // SAFETY (the three below): our instance; what the pointers point
            // to lives during the call.
            Values3::Clock(x) => ("fmi3SetClock", unsafe {
                (api.set_clock)(c, vr, 1, x.as_ptr())
            }),
            Values3::String(_) => ("fmi3SetString", unsafe {
                (api.set_string)(c, vr, 1, strings.as_ptr(), strings.len())
            }),
            Values3::Binary(_) => ("fmi3SetBinary", unsafe {
                (api.set_binary)(c, vr, 1, sizes.as_ptr(), bytes.as_ptr(), bytes.len())
            }),
        };
        self.check(function, status)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_are_read_per_type_and_array_size() {
        assert_eq!(
            Values3::parse("Float64", "1 2 3", 3).unwrap(),
            Values3::Float64(vec![1.0, 2.0, 3.0])
        );
        // One value for an array of three: the same for each element.
        assert_eq!(
            Values3::parse("UInt8", "7", 3).unwrap(),
            Values3::UInt8(vec![7, 7, 7])
        );
        assert!(Values3::parse("Int32", "1 2", 3).is_err());
        assert_eq!(
            Values3::parse("Binary", "666f6f", 1).unwrap(),
            Values3::Binary(vec![b"foo".to_vec()])
        );
        assert_eq!(
            Values3::parse("Enumeration", "2", 1).unwrap(),
            Values3::Int64(vec![2])
        );
    }

    #[test]
    fn perturbations_move_one_element_within_the_type() {
        let u = Values3::UInt8(vec![255, 0]);
        assert_eq!(u.perturbed(0, None), Some(Values3::UInt8(vec![254, 0])));
        assert_eq!(u.perturbed(1, Some(0.0)), None);
        let f = Values3::Float32(vec![2.0]);
        assert_eq!(f.perturbed(0, None), Some(Values3::Float32(vec![2.002])));
        assert_eq!(
            Values3::Boolean(vec![false]).perturbed(0, None),
            Some(Values3::Boolean(vec![true]))
        );
        assert_eq!(Values3::Clock(vec![false]).perturbed(0, None), None);
        assert_eq!(Values3::Int16(vec![-3]).number(0), Some(-3.0));
    }
}
