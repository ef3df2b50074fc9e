//! A last check on every JSON answer: no number in it may be NaN or infinite.
//!
//! serde_json writes a non-finite float as `null`, which would pass off an overflow as "does
//! not exist". [`first_non_finite`] walks a response with a serializer that only looks at the
//! numbers and names the first field that is not finite, so the handler can refuse the case
//! instead (extreme inputs: a frequency of 1e300 Hz, a mass of 1e-300 kg).

use serde::ser::{self, Impossible, Serialize};
use std::fmt;

/// The dotted path of the first non-finite number in `value` (`response.transmitted_force`),
/// or `None` when every number is finite.
pub fn first_non_finite<T: Serialize>(value: &T) -> Option<String> {
    let mut finder = Finder { path: Vec::new() };
    match value.serialize(&mut finder) {
        Err(Found(path)) => Some(path),
        Ok(()) => None,
    }
}

/// Where the walk is: struct fields by their static names, sequence indices, map values.
/// Kept unformatted, so the common case (every number finite) allocates nothing per field.
#[derive(Clone, Copy)]
enum Part {
    Field(&'static str),
    Index(usize),
    Value,
}

struct Finder {
    path: Vec<Part>,
}

#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "non-finite number at {}", self.0)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Found(msg.to_string())
    }
}

impl Finder {
    fn here(&self) -> String {
        let parts: Vec<String> = self
            .path
            .iter()
            .map(|p| match p {
                Part::Field(name) => (*name).to_string(),
                Part::Index(i) => i.to_string(),
                Part::Value => "*".to_string(),
            })
            .collect();
        parts.join(".")
    }

    fn check(&self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(self.here()))
        }
    }

    fn nested<T: Serialize + ?Sized>(&mut self, part: Part, value: &T) -> Result<(), Found> {
        self.path.push(part);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

macro_rules! ignore {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, _v: $ty) -> Result<(), Found> { Ok(()) })*
    };
}

impl ser::Serializer for &mut Finder {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), Found>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
            serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
            serialize_u64: u64, serialize_char: char, serialize_str: &str,
            serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.check(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.check(v)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        v: &T,
    ) -> Result<(), Found> {
        v.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Found> {
        self.path.push(Part::Index(0));
        Ok(self)
    }
    fn serialize_tuple(self, len: usize) -> Result<Self, Found> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Self, Found> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        len: usize,
    ) -> Result<Self, Found> {
        self.serialize_seq(Some(len))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Found> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Found> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Found> {
        Err(Found(self.here()))
    }
}

/// Sequences: the path ends with an index placeholder, set per element.
impl ser::SerializeSeq for &mut Finder {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        value.serialize(&mut **self)?;
        if let Some(Part::Index(i)) = self.path.last_mut() {
            *i += 1;
        }
        Ok(())
    }
    fn end(self) -> Result<(), Found> {
        self.path.pop();
        Ok(())
    }
}

macro_rules! like_seq {
    ($($trait:ident :: $method:ident),*) => {
        $(impl ser::$trait for &mut Finder {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                ser::SerializeSeq::serialize_element(self, value)
            }
            fn end(self) -> Result<(), Found> {
                ser::SerializeSeq::end(self)
            }
        })*
    };
}

like_seq!(
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for &mut Finder {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.nested(Part::Value, value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut Finder {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.nested(Part::Field(key), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        ok: f64,
        bad: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        list: Vec<f64>,
        inner: Inner,
    }

    #[test]
    fn names_the_first_non_finite_number() {
        let v = Outer {
            list: vec![1.0, 2.0],
            inner: Inner {
                ok: 1.0,
                bad: Some(f64::INFINITY),
            },
        };
        assert_eq!(first_non_finite(&v), Some("inner.bad".to_string()));
        let v = Outer {
            list: vec![1.0, f64::NAN],
            inner: Inner { ok: 1.0, bad: None },
        };
        assert_eq!(first_non_finite(&v), Some("list.1".to_string()));
        let v = Outer {
            list: vec![1.0],
            inner: Inner { ok: 1.0, bad: None },
        };
        assert_eq!(first_non_finite(&v), None);
    }
}
