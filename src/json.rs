//! JSON that refuses NaN and ±∞.
//!
//! serde_json writes a non-finite `f64` as `null` (and `serde_json::to_value` turns it into
//! `Value::Null`), so a NaN would leave a program as a silent null. [`to_value`] and
//! [`check_finite`] walk any `Serialize` value first and fail with
//! [`GlareError::NonFinite`] naming the path of the first non-finite number
//! (`panels[2].orders[0].intensity[17]`).
//!
//! A `serde_json::Value` built with `json!` has already lost its NaNs (they are `null` by
//! then): build its numbers from checked values, or serialize the typed result through here.

use crate::error::{GlareError, Result};
use serde::ser::{self, Serialize};
use serde_json::Value;

/// The value as JSON, or an error naming the first NaN/∞ inside it.
pub fn to_value<T: Serialize + ?Sized>(value: &T) -> Result<Value> {
    check_finite(value)?;
    serde_json::to_value(value).map_err(|e| GlareError::invalid("JSON value", e, "serializable"))
}

/// Pretty JSON text, or an error naming the first NaN/∞ inside the value.
pub fn to_string_pretty<T: Serialize + ?Sized>(value: &T) -> Result<String> {
    check_finite(value)?;
    serde_json::to_string_pretty(value)
        .map_err(|e| GlareError::invalid("JSON value", e, "serializable"))
}

/// Ok if every floating-point number in `value` is finite; else the error names its path.
pub fn check_finite<T: Serialize + ?Sized>(value: &T) -> Result<()> {
    let mut path = Vec::new();
    match value.serialize(Checker { path: &mut path }) {
        Ok(()) => Ok(()),
        Err(Found::NonFinite(at, v)) => Err(GlareError::non_finite(
            if at.is_empty() { "value".into() } else { at },
            v,
            "refused in JSON output (it would be written as null)",
        )),
        Err(Found::Other(message)) => {
            Err(GlareError::invalid("JSON value", message, "serializable"))
        }
    }
}

/// Why the walk stopped.
#[derive(Debug)]
enum Found {
    NonFinite(String, f64),
    Other(String),
}

impl std::fmt::Display for Found {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Found::NonFinite(p, v) => write!(f, "{p} = {v}"),
            Found::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Found::Other(msg.to_string())
    }
}

/// One step of the path to the current value.
enum Step {
    Key(String),
    Index(usize),
}

fn render(path: &[Step]) -> String {
    let mut out = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// A serializer that produces nothing and fails at the first non-finite float.
struct Checker<'p> {
    path: &'p mut Vec<Step>,
}

/// The compound-value state of [`Checker`]: the path and the index of the next element.
struct Compound<'p> {
    path: &'p mut Vec<Step>,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> std::result::Result<(), Found> {
        self.path.push(Step::Index(self.index));
        self.index += 1;
        let r = value.serialize(Checker { path: self.path });
        self.path.pop();
        r
    }

    fn field<T: Serialize + ?Sized>(
        &mut self,
        key: &str,
        value: &T,
    ) -> std::result::Result<(), Found> {
        self.path.push(Step::Key(key.to_string()));
        let r = value.serialize(Checker { path: self.path });
        self.path.pop();
        r
    }
}

impl<'p> Checker<'p> {
    fn float(self, v: f64) -> std::result::Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found::NonFinite(render(self.path), v))
        }
    }
    fn compound(self) -> Compound<'p> {
        Compound {
            path: self.path,
            index: 0,
        }
    }
}

macro_rules! accept {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(self, _v: $t) -> std::result::Result<(), Found> { Ok(()) })*
    };
}

impl<'p> ser::Serializer for Checker<'p> {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'p>;
    type SerializeTuple = Compound<'p>;
    type SerializeTupleStruct = Compound<'p>;
    type SerializeTupleVariant = Compound<'p>;
    type SerializeMap = MapCheck<'p>;
    type SerializeStruct = Compound<'p>;
    type SerializeStructVariant = Compound<'p>;

    accept!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> std::result::Result<(), Found> {
        self.float(v as f64)
    }
    fn serialize_f64(self, v: f64) -> std::result::Result<(), Found> {
        self.float(v)
    }
    fn serialize_none(self) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> std::result::Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> std::result::Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> std::result::Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> std::result::Result<(), Found> {
        self.compound().field(variant, v)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<MapCheck<'p>, Found> {
        Ok(MapCheck {
            path: self.path,
            key: None,
        })
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'p>, Found> {
        Ok(self.compound())
    }
}

macro_rules! sequence {
    ($($tr:ident :: $method:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> std::result::Result<(), Found> {
                self.element(v)
            }
            fn end(self) -> std::result::Result<(), Found> {
                Ok(())
            }
        })*
    };
}

sequence!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! structure {
    ($($tr:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> std::result::Result<(), Found> {
                self.field(key, v)
            }
            fn end(self) -> std::result::Result<(), Found> {
                Ok(())
            }
        })*
    };
}

structure!(SerializeStruct, SerializeStructVariant);

/// Map state: the last key, rendered as text for the path.
struct MapCheck<'p> {
    path: &'p mut Vec<Step>,
    key: Option<String>,
}

impl ser::SerializeMap for MapCheck<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> std::result::Result<(), Found> {
        key.serialize(Checker { path: self.path })?;
        self.key = Some(
            serde_json::to_value(key)
                .map(|k| match k {
                    Value::String(s) => s,
                    other => other.to_string(),
                })
                .unwrap_or_else(|_| "?".into()),
        );
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> std::result::Result<(), Found> {
        self.path
            .push(Step::Key(self.key.take().unwrap_or_else(|| "?".into())));
        let r = v.serialize(Checker { path: self.path });
        self.path.pop();
        r
    }
    fn end(self) -> std::result::Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(serde::Serialize)]
    struct Panel {
        label: String,
        intensity: Vec<f64>,
        window: (f64, f64),
        peak: Option<f64>,
    }

    #[test]
    fn names_the_path_of_the_first_non_finite_number() {
        let good = Panel {
            label: "a".into(),
            intensity: vec![1.0, 2.0],
            window: (0.0, 1.0),
            peak: None,
        };
        assert!(check_finite(&good).is_ok());
        assert!(to_value(&good).unwrap()["intensity"][1] == 2.0);
        let bad = vec![
            good,
            Panel {
                label: "b".into(),
                intensity: vec![1.0, f64::NAN],
                window: (0.0, 1.0),
                peak: Some(1.0),
            },
        ];
        let e = check_finite(&bad).unwrap_err();
        assert!(matches!(e, GlareError::NonFinite { .. }), "{e}");
        assert!(e.to_string().contains("[1].intensity[1]"), "{e}");
        let inf = Panel {
            label: "c".into(),
            intensity: vec![],
            window: (0.0, f64::INFINITY),
            peak: None,
        };
        assert!(to_string_pretty(&inf)
            .unwrap_err()
            .to_string()
            .contains("window[1]"));
        let mut map = BTreeMap::new();
        map.insert("p3", vec![f64::NEG_INFINITY]);
        assert!(to_value(&map).unwrap_err().to_string().contains("p3[0]"));
        // A complex number serializes as a tuple (num-complex's serde): its parts are checked.
        let z = num_complex::Complex64::new(1.0, f64::NAN);
        assert!(check_finite(&z).unwrap_err().to_string().contains("[1]"));
    }
}
