//! Writing an answer as JSON: once, into one buffer, checking every number as it is written.
//!
//! The bytes are serde_json's compact form exactly (its number format, zmij's shortest
//! round-trip digits, and its string escaping, which this module calls), with two differences
//! that matter to a service:
//!
//! - **A number that is not finite is an error naming its field** (`response.transmitted_force`,
//!   `series.velocity.17`), not `null`: serde_json would pass an overflow off as "does not
//!   exist". The check is made as each number is written, so a clean answer costs no second
//!   walk over its values; the path is built only on the way out of an error.
//! - **The bytes go into one buffer**, never zeroed: this thread's spare one (copied out at
//!   the answer's size when small, else taken along as the body), or one allocated at a large
//!   answer's expected size, which becomes the body without a copy ([`to_vec`]). Numbers are formatted eight at a time
//!   and then copied, each with two overlapping fixed-size moves into the buffer's spare
//!   capacity, rather than one `memcpy` call per number straight after it is formatted.
//!
//! Why the last point: measured through the socket under load (wrk, 32 connections, the
//! builds alternated twice in one run), the same writer copying each number with
//! `Vec::extend_from_slice` answered the 1,000-point forced sweep at 6,928 and 7,786 req/s,
//! against 9,377 and 9,065 for this one and 9,369 and 9,542 for serde_json before it, although
//! it executes fewer instructions (callgrind: 377.9 M against 384.2 M for 200 sweeps) and
//! criterion, with its buffers hot in cache, shows no difference. A profile put the loss in
//! the formatter and the copy right after it (a number's bytes read back before its stores
//! had drained). So the grouping is kept for what the socket shows, not for the microbenchmark.
//!
//! Hand-written rather than a serde_json `Formatter`: a formatter is handed NaN as `write_null`,
//! the same call as a `None`, so it cannot tell an overflow from an absent value, and it writes
//! through `io::Write` one small slice at a time.

use serde::ser::{self, Serialize};
use std::fmt;

mod buf;
pub use buf::Buf;
use buf::{COPIED_OUT_BYTES, MAX_NUMBER, SPARE_BYTES};

/// Where the writer was when a number was not finite: outermost first once reversed.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Field(&'static str),
    Index(usize),
    Key(String),
}

/// Why an answer could not be written.
#[derive(Debug)]
pub enum Error {
    /// A number that is not finite, at this dotted path (`series.velocity.17`).
    NonFinite(String),
    /// Anything else serde reports (a map key that is not a string, a custom error).
    Other(String),
}

/// The error while it travels out of the nesting: the path, innermost first.
#[derive(Debug)]
enum Failure {
    NonFinite(Vec<Seg>),
    Other(String),
    /// An element [`Element`] does not read (not an error of the answer: it is written by the
    /// writer itself).
    NotANumber,
}

impl Failure {
    fn at(mut self, seg: Seg) -> Failure {
        if let Failure::NonFinite(path) = &mut self {
            path.push(seg);
        }
        self
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::NonFinite(_) => f.write_str("a number that is not finite"),
            Failure::Other(m) => f.write_str(m),
            Failure::NotANumber => f.write_str("not a number"),
        }
    }
}

impl std::error::Error for Failure {}

impl ser::Error for Failure {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Failure::Other(msg.to_string())
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite(path) => write!(f, "non-finite number at {path}"),
            Error::Other(m) => f.write_str(m),
        }
    }
}

impl From<Failure> for Error {
    fn from(f: Failure) -> Error {
        match f {
            Failure::NonFinite(path) => Error::NonFinite(
                path.iter()
                    .rev()
                    .map(|s| match s {
                        Seg::Field(name) => (*name).to_string(),
                        Seg::Index(i) => i.to_string(),
                        Seg::Key(k) => k.clone(),
                    })
                    .collect::<Vec<_>>()
                    .join("."),
            ),
            Failure::Other(m) => Error::Other(m),
            Failure::NotANumber => Error::Other("not a number".to_string()),
        }
    }
}

/// Whether every number of `value` is finite, as [`to_vec`] would find it, without formatting
/// any: the check every other representation of an answer (CSV, Arrow, SVG) makes first, so
/// that an answer refused as JSON is refused the same way in every format.
pub fn check_finite<T: Serialize + ?Sized>(value: &T) -> Result<(), Error> {
    let mut w = Writer::new(1024);
    w.check_only = true;
    value.serialize(&mut w)?;
    Ok(())
}

/// `value` as compact JSON, in a buffer first sized for about `floats` numbers.
///
/// An answer expected to fit in 120 KB (`SPARE_BYTES`: every answer but the large series) is
/// written into this thread's spare buffer, allocated at that size once and never zeroed
/// ([`Buf`] writes into its spare capacity): no buffer grown while it is written (a 1,000-point
/// sweep written into a buffer of the default size was grown seven times, each a copy). A small
/// answer (up to 16 KB) is copied out at its exact size and the spare kept; a larger one takes
/// the spare with it as its body, shrunk in place to its size (glibc's `realloc` splits the
/// block, no copy), and the thread allocates a new spare when it next needs one (from the heap
/// glibc keeps: the spare is below its mapping threshold, see `SPARE_BYTES`). An answer expected to be larger gets a buffer of its own at that size.
pub fn to_vec<T: Serialize + ?Sized>(value: &T, floats: usize) -> Result<Vec<u8>, Error> {
    let capacity = floats.saturating_mul(24).saturating_add(1024);
    if capacity > SPARE_BYTES {
        let mut w = Writer::new(capacity);
        value.serialize(&mut w)?;
        w.raw();
        return Ok(w.out.into_vec());
    }
    let mut w = Writer::with_buf(Buf::spare());
    let written = value.serialize(&mut w);
    w.raw();
    let mut bytes = w.out.into_vec();
    let body = if bytes.len() <= COPIED_OUT_BYTES {
        let body = bytes.clone();
        bytes.clear();
        Buf::give_back(bytes);
        body
    } else {
        bytes.shrink_to_fit();
        bytes
    };
    written?;
    Ok(body)
}

/// Appends `values` as the elements of a JSON array (a comma before each, or before each but
/// the first when `first`): the column writer of the large streamed answers, which write a
/// column in blocks. A non-finite value is refused with its index in `values`.
pub fn write_f64_elements(out: &mut Buf, values: &[f64], first: bool) -> Result<(), usize> {
    for (g, group) in values.chunks(GROUP).enumerate() {
        if let Some(i) = group.iter().position(|v| !v.is_finite()) {
            return Err(g * GROUP + i);
        }
        put_group(out, group, first && g == 0);
    }
    Ok(())
}

/// Appends at most [`GROUP`] finite numbers, a comma before each (but the first, when `first`).
#[inline]
fn put_group(out: &mut Buf, group: &[f64], first: bool) {
    // Eight numbers are formatted before the first is copied: copying a number straight after
    // zmij wrote it stalls on its stores not yet being readable (70 % of the copy's time in a
    // profile); by the time eight are written, the first is.
    let mut digits: [zmij::Buffer; GROUP] = std::array::from_fn(|_| zmij::Buffer::new());
    let mut text: [&[u8]; GROUP] = [&[]; GROUP];
    for ((t, d), &v) in text.iter_mut().zip(digits.iter_mut()).zip(group) {
        *t = d.format_finite(v).as_bytes();
    }
    let mut room = out.room_for(GROUP * (MAX_NUMBER + 1));
    for (i, t) in text[..group.len()].iter().enumerate() {
        if i > 0 || !first {
            room.byte(b',');
        }
        room.put(t);
    }
}

/// `v` as an integer when zmij would write it as one with `.0` (a whole number below 10¹⁵ in
/// magnitude, not zero: zmij writes `1e15` as `1000000000000000.0` and `1e16` as `1e16`, and
/// `-0.0` keeps its sign), which `itoa` writes in a fraction of zmij's time: a small answer's
/// masses, stiffnesses and counts often are (`10.0`, `1000.0`). A test holds the two equal over
/// every power of two and ten and their neighbours in that range, and a million random ones.
#[inline]
fn whole(v: f64) -> Option<i64> {
    (v != 0.0 && v.abs() < 1e15 && v.fract() == 0.0).then_some(v as i64)
}

/// Whether a name or string is written as it is in JSON (no quote, backslash or control
/// character: what serde_json escapes).
fn plain(name: &str) -> bool {
    name.bytes().all(|b| b >= 0x20 && b != b'"' && b != b'\\')
}

/// The serializer: compact JSON into `out`. Numbers wait in `queue` (with whether a comma goes
/// before each) and are formatted eight at a time ([`write_f64_elements`] says why); any other
/// write ([`Writer::raw`]) first writes what waits, so the bytes keep their order.
struct Writer {
    out: Buf,
    queue: [(f64, bool); GROUP],
    queued: usize,
    /// A comma is due before whatever is written next (an element or field after the first).
    comma: bool,
    /// Numbers are checked, not written ([`check_finite`]).
    check_only: bool,
}

/// How many numbers are formatted before the first is copied.
const GROUP: usize = 8;

impl Writer {
    fn new(capacity: usize) -> Writer {
        Writer::with_buf(Buf::with_capacity(capacity))
    }

    fn with_buf(out: Buf) -> Writer {
        Writer {
            out,
            queue: [(0.0, false); GROUP],
            queued: 0,
            comma: false,
            check_only: false,
        }
    }

    /// The buffer, once the numbers and the comma that wait are written.
    #[inline]
    fn raw(&mut self) -> &mut Buf {
        if self.queued > 0 {
            self.drain();
        }
        if self.comma {
            self.comma = false;
            self.raw().extend(b",");
        }
        &mut self.out
    }

    /// A finite number, queued.
    #[inline]
    fn number(&mut self, v: f64) {
        if self.check_only {
            return;
        }
        self.queue[self.queued] = (v, std::mem::take(&mut self.comma));
        self.queued += 1;
        if self.queued == GROUP {
            self.drain();
        }
    }

    fn drain(&mut self) {
        if self.queued == 1 {
            // One number before a name or a bracket (most numbers of a small answer): formatted
            // alone, without setting up the group's buffers.
            let (v, comma) = self.queue[0];
            let mut room = self.out.room_for(MAX_NUMBER + 1);
            if comma {
                room.byte(b',');
            }
            match whole(v) {
                Some(i) => {
                    room.put(itoa::Buffer::new().format(i).as_bytes());
                    room.put(b".0");
                }
                None => room.put(zmij::Buffer::new().format_finite(v).as_bytes()),
            }
            self.queued = 0;
            return;
        }
        let queue = &self.queue[..self.queued];
        let mut digits: [zmij::Buffer; GROUP] = std::array::from_fn(|_| zmij::Buffer::new());
        let mut text: [&[u8]; GROUP] = [&[]; GROUP];
        for ((t, d), &(v, _)) in text.iter_mut().zip(digits.iter_mut()).zip(queue) {
            *t = d.format_finite(v).as_bytes();
        }
        let mut room = self.out.room_for(GROUP * (MAX_NUMBER + 1));
        for (t, &(_, comma)) in text.iter().zip(queue) {
            if comma {
                room.byte(b',');
            }
            room.put(t);
        }
        self.queued = 0;
    }

    /// At most [`GROUP`] finite numbers of a sequence, written with a comma before each (but the
    /// first, when `first`), after whatever waits.
    #[inline]
    fn group(&mut self, values: &[f64], first: bool) {
        if values.is_empty() {
            return;
        }
        if self.queued > 0 {
            self.drain();
        }
        // Finite: checked as each was read.
        put_group(&mut self.out, values, first);
    }

    fn string(&mut self, s: &str) -> Result<(), Failure> {
        let out = self.raw();
        if plain(s) {
            // Nothing to escape (the answers' enum names, units, notes): quoted as it is.
            let mut room = out.room_for(s.len() + 2);
            room.byte(b'"');
            room.put(s.as_bytes());
            room.byte(b'"');
            return Ok(());
        }
        // serde_json's own escaping otherwise.
        serde_json::to_writer(out, s).map_err(|e| Failure::Other(e.to_string()))
    }

    /// A struct's field name: a Rust identifier or its `rename`, which needs no escaping
    /// (checked in debug builds, so by every test that writes an answer). The comma, the quotes
    /// and the colon go out with it: this is a third of the work of writing a small answer.
    #[inline]
    fn field_name(&mut self, name: &'static str) {
        debug_assert!(plain(name), "a field name that needs escaping: {name:?}");
        if self.queued > 0 {
            self.drain();
        }
        let mut room = self.out.room_for(name.len() + 4);
        if std::mem::take(&mut self.comma) {
            room.byte(b',');
        }
        room.byte(b'"');
        room.put(name.as_bytes());
        room.byte(b'"');
        room.byte(b':');
    }

    /// A field name: written as is when it needs no escaping (every name in this service).
    fn name(&mut self, name: &str) -> Result<(), Failure> {
        if plain(name) {
            let out = self.raw();
            out.room(name.len() + 3);
            out.byte(b'"');
            out.put(name.as_bytes());
            out.byte(b'"');
            out.byte(b':');
            Ok(())
        } else {
            self.string(name)?;
            self.raw().extend(b":");
            Ok(())
        }
    }

    fn integer<I: itoa::Integer>(&mut self, i: I) -> Result<(), Failure> {
        let mut b = itoa::Buffer::new();
        self.raw().extend(b.format(i).as_bytes());
        Ok(())
    }
}

/// A struct, map or sequence being written: whether an element was written yet (for commas),
/// and for a map where its current key starts in the buffer (to name it in an error).
struct Compound<'a> {
    w: &'a mut Writer,
    count: usize,
    key_at: (usize, usize),
    close: &'static [u8],
    /// The variant a tuple or struct variant's elements are inside (`{"variant":[…]}`).
    variant: Option<&'static str>,
}

impl Compound<'_> {
    fn comma(&mut self) {
        if self.count > 0 {
            self.w.comma = true;
        }
        self.count += 1;
    }

    /// An element's error, placed inside the variant when there is one.
    fn inside(&self, e: Failure) -> Failure {
        match self.variant {
            Some(v) => e.at(Seg::Field(v)),
            None => e,
        }
    }

    fn finish(self) -> Result<(), Failure> {
        self.w.raw().extend(self.close);
        Ok(())
    }
}

/// Opens a sequence or map (`[` or `{`), inside `{"variant":` for a tuple or struct variant,
/// to be closed by `close`.
fn open<'a>(
    w: &'a mut Writer,
    variant: Option<&'static str>,
    opening: &[u8],
    close: &'static [u8],
) -> Result<Compound<'a>, Failure> {
    if let Some(v) = variant {
        w.raw().extend(b"{");
        w.name(v)?;
    }
    w.raw().extend(opening);
    Ok(Compound {
        w,
        count: 0,
        key_at: (0, 0),
        close,
        variant,
    })
}

macro_rules! integers {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, v: $ty) -> Result<(), Failure> { self.integer(v) })*
    };
}

impl<'a> ser::Serializer for &'a mut Writer {
    type Ok = ();
    type Error = Failure;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    integers!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
              serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
              serialize_u64: u64, serialize_u128: u128);

    fn serialize_bool(self, v: bool) -> Result<(), Failure> {
        self.raw().extend(if v { b"true" } else { b"false" });
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), Failure> {
        if !v.is_finite() {
            return Err(Failure::NonFinite(Vec::new()));
        }
        let mut b = zmij::Buffer::new();
        self.raw().extend(b.format_finite(v).as_bytes());
        Ok(())
    }
    #[inline]
    fn serialize_f64(self, v: f64) -> Result<(), Failure> {
        if !v.is_finite() {
            return Err(Failure::NonFinite(Vec::new()));
        }
        self.number(v);
        Ok(())
    }
    fn serialize_char(self, v: char) -> Result<(), Failure> {
        self.string(v.encode_utf8(&mut [0; 4]))
    }
    fn serialize_str(self, v: &str) -> Result<(), Failure> {
        self.string(v)
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), Failure> {
        // As serde_json: an array of numbers.
        let mut seq = ser::Serializer::serialize_seq(self, Some(v.len()))?;
        for b in v {
            ser::SerializeSeq::serialize_element(&mut seq, b)?;
        }
        ser::SerializeSeq::end(seq)
    }
    fn serialize_none(self) -> Result<(), Failure> {
        self.serialize_unit()
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Failure> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Failure> {
        self.raw().extend(b"null");
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Failure> {
        self.serialize_unit()
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<(), Failure> {
        self.string(variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Failure> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Failure> {
        self.raw().extend(b"{");
        self.name(variant)?;
        value
            .serialize(&mut *self)
            .map_err(|e| e.at(Seg::Field(variant)))?;
        self.raw().extend(b"}");
        Ok(())
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Failure> {
        open(self, None, b"[", b"]")
    }
    fn serialize_tuple(self, len: usize) -> Result<Compound<'a>, Failure> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Compound<'a>, Failure> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Failure> {
        open(self, Some(variant), b"[", b"]}")
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Failure> {
        open(self, None, b"{", b"}")
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Failure> {
        self.serialize_map(None)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Failure> {
        open(self, Some(variant), b"{", b"}}")
    }

    /// A sequence (every `Vec` and slice): its numbers (and `null`s) are read straight into
    /// groups of eight and written as [`write_f64_elements`] writes a column, rather than one
    /// element at a time through [`ser::SerializeSeq`] and the writer's queue (a third of the
    /// work of a sweep's 5,000 numbers was that bookkeeping, callgrind). Any other element is
    /// written as `SerializeSeq` would.
    fn collect_seq<I>(self, iter: I) -> Result<(), Failure>
    where
        I: IntoIterator,
        I::Item: Serialize,
    {
        if self.check_only {
            let mut seq = ser::Serializer::serialize_seq(self, None)?;
            for item in iter {
                ser::SerializeSeq::serialize_element(&mut seq, &item)?;
            }
            return ser::SerializeSeq::end(seq);
        }
        self.raw().extend(b"[");
        let mut group = [0.0; GROUP];
        let (mut queued, mut index) = (0, 0);
        for item in iter {
            match item.serialize(Element) {
                Ok(Some(v)) => {
                    if !v.is_finite() {
                        return Err(Failure::NonFinite(vec![Seg::Index(index)]));
                    }
                    group[queued] = v;
                    queued += 1;
                    if queued == GROUP {
                        self.group(&group, index + 1 == GROUP);
                        queued = 0;
                    }
                }
                element => {
                    self.group(&group[..queued], index == queued);
                    queued = 0;
                    self.comma = index > 0;
                    match element {
                        Ok(None) => {
                            self.raw().extend(b"null");
                        }
                        _ => item
                            .serialize(&mut *self)
                            .map_err(|e| e.at(Seg::Index(index)))?,
                    }
                }
            }
            index += 1;
        }
        self.group(&group[..queued], index == queued);
        self.raw().extend(b"]");
        Ok(())
    }
}

/// The compound methods (sequences, tuples, maps, structs) of a serializer that takes none of
/// them, each refused with `$refuse()`.
macro_rules! compounds_refused {
    ($refuse:ident) => {
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Failure> {
            Err($refuse())
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Failure> {
            Err($refuse())
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, Failure> {
            Err($refuse())
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, Failure> {
            Err($refuse())
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Failure> {
            Err($refuse())
        }
        fn serialize_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStruct, Failure> {
            Err($refuse())
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, Failure> {
            Err($refuse())
        }
    };
}

/// What an element of a sequence is to [`Writer::collect_seq`]: a number (`Some`), a `null`
/// (`None`), or anything else ([`Failure::NotANumber`], to be written by the writer itself).
struct Element;

fn not_a_number() -> Failure {
    Failure::NotANumber
}

macro_rules! not_numbers {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, _: $ty) -> Result<Option<f64>, Failure> { Err(not_a_number()) })*
    };
}

impl ser::Serializer for Element {
    type Ok = Option<f64>;
    type Error = Failure;
    type SerializeSeq = ser::Impossible<Option<f64>, Failure>;
    type SerializeTuple = ser::Impossible<Option<f64>, Failure>;
    type SerializeTupleStruct = ser::Impossible<Option<f64>, Failure>;
    type SerializeTupleVariant = ser::Impossible<Option<f64>, Failure>;
    type SerializeMap = ser::Impossible<Option<f64>, Failure>;
    type SerializeStruct = ser::Impossible<Option<f64>, Failure>;
    type SerializeStructVariant = ser::Impossible<Option<f64>, Failure>;

    not_numbers!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
                 serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
                 serialize_u64: u64, serialize_u128: u128, serialize_bool: bool,
                 serialize_f32: f32, serialize_char: char, serialize_str: &str,
                 serialize_bytes: &[u8], serialize_unit_struct: &'static str);

    #[inline]
    fn serialize_f64(self, v: f64) -> Result<Option<f64>, Failure> {
        Ok(Some(v))
    }
    #[inline]
    fn serialize_none(self) -> Result<Option<f64>, Failure> {
        Ok(None)
    }
    #[inline]
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Option<f64>, Failure> {
        // `Some(None)` is `null`, as serde_json writes it.
        value.serialize(Element)
    }
    fn serialize_unit(self) -> Result<Option<f64>, Failure> {
        Err(not_a_number())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Option<f64>, Failure> {
        Err(not_a_number())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<Option<f64>, Failure> {
        Err(not_a_number())
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Option<f64>, Failure> {
        Err(not_a_number())
    }
    compounds_refused!(not_a_number);
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = Failure;
    #[inline]
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failure> {
        self.comma();
        let index = self.count - 1;
        value
            .serialize(&mut *self.w)
            .map_err(|e| self.inside(e.at(Seg::Index(index))))
    }
    fn end(self) -> Result<(), Failure> {
        self.finish()
    }
}

macro_rules! like_seq {
    ($($trait:ident :: $method:ident),*) => {
        $(impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Failure;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failure> {
                ser::SerializeSeq::serialize_element(self, value)
            }
            fn end(self) -> Result<(), Failure> {
                self.finish()
            }
        })*
    };
}

like_seq!(
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Failure;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Failure> {
        self.comma();
        let start = self.w.raw().len();
        key.serialize(KeyWriter(&mut *self.w))?;
        self.key_at = (start, self.w.raw().len());
        self.w.raw().extend(b":");
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failure> {
        value.serialize(&mut *self.w).map_err(|e| {
            let (from, to) = self.key_at;
            let quoted = self.w.out.written().get(from..to).unwrap_or_default();
            let key = String::from_utf8_lossy(quoted);
            e.at(Seg::Key(key.trim_matches('"').to_string()))
        })
    }
    fn end(self) -> Result<(), Failure> {
        self.finish()
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = Failure;
    #[inline]
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Failure> {
        self.comma();
        self.w.field_name(key);
        value
            .serialize(&mut *self.w)
            .map_err(|e| self.inside(e.at(Seg::Field(key))))
    }
    fn end(self) -> Result<(), Failure> {
        self.finish()
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = Failure;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Failure> {
        ser::SerializeStruct::serialize_field(self, key, value)
    }
    fn end(self) -> Result<(), Failure> {
        self.finish()
    }
}

/// A map key: a string as is; integers, booleans and chars quoted (as serde_json writes them).
struct KeyWriter<'a>(&'a mut Writer);

macro_rules! quoted {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, v: $ty) -> Result<(), Failure> {
            self.0.raw().extend(b"\"");
            self.0.integer(v)?;
            self.0.raw().extend(b"\"");
            Ok(())
        })*
    };
}

fn key_must_be_a_string() -> Failure {
    Failure::Other("a map key must be a string".to_string())
}

impl ser::Serializer for KeyWriter<'_> {
    type Ok = ();
    type Error = Failure;
    type SerializeSeq = ser::Impossible<(), Failure>;
    type SerializeTuple = ser::Impossible<(), Failure>;
    type SerializeTupleStruct = ser::Impossible<(), Failure>;
    type SerializeTupleVariant = ser::Impossible<(), Failure>;
    type SerializeMap = ser::Impossible<(), Failure>;
    type SerializeStruct = ser::Impossible<(), Failure>;
    type SerializeStructVariant = ser::Impossible<(), Failure>;

    quoted!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
            serialize_i128: i128, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
            serialize_u64: u64, serialize_u128: u128);

    fn serialize_bool(self, v: bool) -> Result<(), Failure> {
        self.0
            .raw()
            .extend(if v { b"\"true\"" } else { b"\"false\"" });
        Ok(())
    }
    fn serialize_f32(self, _: f32) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_f64(self, _: f64) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_char(self, v: char) -> Result<(), Failure> {
        self.0.string(v.encode_utf8(&mut [0; 4]))
    }
    fn serialize_str(self, v: &str) -> Result<(), Failure> {
        self.0.string(v)
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_none(self) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_unit(self) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<(), Failure> {
        self.0.string(variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Failure> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), Failure> {
        Err(key_must_be_a_string())
    }
    compounds_refused!(key_must_be_a_string);
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;
    use std::collections::BTreeMap;

    /// A whole number written by `itoa` with `.0` is zmij's text exactly, wherever [`whole`]
    /// takes it: powers of two and ten and their neighbours, both signs, and a million random
    /// whole numbers of every magnitude below 10¹⁵ (a fixed seed); what it leaves (zero, ±1e15
    /// and beyond, fractions) goes to zmij.
    #[test]
    fn whole_numbers_are_written_as_zmij_writes_them() {
        let check = |v: f64| {
            let expected = zmij::Buffer::new().format_finite(v).to_string();
            if let Some(i) = whole(v) {
                let got = format!("{}.0", itoa::Buffer::new().format(i));
                assert_eq!(got, expected, "{v:e}");
            }
        };
        let mut near = Vec::new();
        for k in 0..64 {
            near.push(2f64.powi(k));
        }
        for k in 0..=16 {
            near.push(10f64.powi(k));
        }
        for &x in &near {
            for d in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                check(x + d);
                check(-(x + d));
            }
        }
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..1_000_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let digits = 1 + (state % 15) as i32;
            let v = ((state >> 8) % 10u64.pow(digits as u32)) as f64;
            check(if state & 1 == 0 { v } else { -v });
        }
        assert_eq!(whole(0.0), None);
        assert_eq!(whole(-0.0), None);
        assert_eq!(whole(1e15), None);
        assert_eq!(whole(0.5), None);
        assert_eq!(whole(-7.0), Some(-7));
        assert_eq!(whole(999_999_999_999_999.0), Some(999_999_999_999_999));
    }

    /// Every length of slice (each class of fixed-size moves and the byte loop) lands whole and
    /// in order, in a buffer that must grow and in room made too small (the spill).
    #[test]
    fn the_buffer_keeps_every_byte_of_every_length() {
        let source: Vec<u8> = (0..=255u8).cycle().take(100).collect();
        let mut out = Buf::with_capacity(1);
        let mut expected = Vec::new();
        for n in 0..=40 {
            out.extend(&source[..n]);
            expected.extend_from_slice(&source[..n]);
            {
                let mut room = out.room_for(3);
                room.byte(b'<');
                room.put(&source[n..n + 20]);
                room.byte(b'>');
            }
            expected.push(b'<');
            expected.extend_from_slice(&source[n..n + 20]);
            expected.push(b'>');
            assert_eq!(out.len(), expected.len());
        }
        assert_eq!(out.into_vec(), expected);
    }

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

    #[derive(Serialize)]
    #[serde(rename_all = "snake_case")]
    enum Kind {
        Plain,
        Wrapped(f64),
        Pair(f64, i32),
        Named { x: f64 },
    }

    #[derive(Serialize)]
    struct Everything {
        kinds: Vec<Kind>,
        text: String,
        #[serde(skip_serializing_if = "Option::is_none")]
        skipped: Option<u8>,
        none: Option<u8>,
        tuple: (i64, u128, bool, char),
        map: BTreeMap<String, f64>,
        #[serde(flatten)]
        extra: BTreeMap<u32, &'static str>,
        bytes: Vec<u8>,
        unit: (),
        r#type: f32,
    }

    fn both<T: Serialize>(value: &T) -> (Vec<u8>, Vec<u8>) {
        let ours = to_vec(value, 0).unwrap();
        let theirs = serde_json::to_vec(value).unwrap();
        (ours, theirs)
    }

    /// `values` as a JSON array through the column writer.
    fn write_f64_array(out: &mut Buf, values: &[f64]) -> Result<(), usize> {
        out.extend(b"[");
        write_f64_elements(out, values, true)?;
        out.extend(b"]");
        Ok(())
    }

    #[test]
    fn writes_what_serde_json_writes() {
        let mut map = BTreeMap::new();
        map.insert("a \"quoted\"\nkey".to_string(), -0.0);
        map.insert("é".to_string(), 1e300);
        let mut extra = BTreeMap::new();
        extra.insert(7, "seven\u{1}");
        let v = Everything {
            kinds: vec![
                Kind::Plain,
                Kind::Wrapped(0.1),
                Kind::Pair(-2.5e-308, -3),
                Kind::Named { x: 123456789.0 },
            ],
            text: "tab\t, back\\slash, emoji 🎛".to_string(),
            skipped: None,
            none: None,
            tuple: (i64::MIN, u128::MAX, true, '"'),
            map,
            extra,
            bytes: vec![0, 255],
            unit: (),
            r#type: 0.3,
        };
        let (ours, theirs) = both(&v);
        assert_eq!(String::from_utf8(ours), String::from_utf8(theirs));
    }

    /// Sequences of every length around the group of eight, numbers mixed with `null`s,
    /// nested sequences, structs and f32 (which the sequence writer hands back to the writer):
    /// the bytes are serde_json's, and a non-finite element is named by its index.
    #[test]
    fn sequences_are_written_as_serde_json_writes_them() {
        for n in 0..=25 {
            let numbers: Vec<f64> = (0..n).map(|i| (i as f64 - 3.5) * 1.1e-3).collect();
            let holes: Vec<Option<f64>> = (0..n)
                .map(|i| (i % 3 != 1).then_some(i as f64 * 0.7))
                .collect();
            let mixed: Vec<Kind> = (0..n)
                .map(|i| match i % 3 {
                    0 => Kind::Wrapped(i as f64),
                    1 => Kind::Plain,
                    _ => Kind::Named { x: -(i as f64) },
                })
                .collect();
            let nested: Vec<Vec<f64>> = (0..n).map(|i| numbers[..i].to_vec()).collect();
            let doubled: Vec<Option<Option<f64>>> = (0..n)
                .map(|i| match i % 4 {
                    0 => None,
                    1 => Some(None),
                    _ => Some(Some(i as f64 / 3.0)),
                })
                .collect();
            let singles: Vec<f32> = (0..n).map(|i| i as f32 / 3.0).collect();
            let integers: Vec<i64> = (0..n).map(|i| i as i64 - 5).collect();
            let value = (numbers, holes, mixed, nested, doubled, singles, integers);
            let (ours, theirs) = both(&value);
            assert_eq!(
                String::from_utf8(ours),
                String::from_utf8(theirs),
                "n = {n}"
            );
            for bad in 0..n {
                let mut holes: Vec<Option<f64>> = (0..n).map(|i| Some(i as f64)).collect();
                holes[bad] = Some(f64::NAN);
                if bad > 0 {
                    holes[bad - 1] = None;
                }
                match to_vec(&holes, 0) {
                    Err(Error::NonFinite(p)) => assert_eq!(p, bad.to_string()),
                    other => panic!("n = {n}, bad = {bad}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn numbers_are_serde_json_numbers_bit_for_bit() {
        // Every kind of double: random bit patterns (a fixed LCG), sub-normals, powers of ten,
        // integers, and values of every length zmij writes.
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            1e15,
            1e16,
            1e17,
            123.456,
            1.0 / 3.0,
            9_007_199_254_740_993.0,
        ];
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        while values.len() < 200_000 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let v = f64::from_bits(state);
            if v.is_finite() {
                values.push(v);
                values.push((state >> 11) as f64 * 1e-9);
            }
        }
        let (ours, theirs) = both(&values);
        assert!(ours == theirs, "the number format differs from serde_json");
        let mut column = Buf::with_capacity(0);
        write_f64_array(&mut column, &values).unwrap();
        assert!(column.into_vec() == theirs, "the column writer differs");
    }

    #[test]
    fn names_the_first_non_finite_number() {
        let path = |v: &dyn erased::Erased| match v.write() {
            Err(Error::NonFinite(p)) => Some(p),
            Err(Error::Other(m)) => panic!("{m}"),
            Ok(_) => None,
        };
        let v = Outer {
            list: vec![1.0, 2.0],
            inner: Inner {
                ok: 1.0,
                bad: Some(f64::INFINITY),
            },
        };
        assert_eq!(path(&v), Some("inner.bad".to_string()));
        let v = Outer {
            list: vec![1.0, f64::NAN],
            inner: Inner { ok: 1.0, bad: None },
        };
        assert_eq!(path(&v), Some("list.1".to_string()));
        let v = Outer {
            list: vec![1.0],
            inner: Inner { ok: 1.0, bad: None },
        };
        assert_eq!(path(&v), None);
        let mut map = BTreeMap::new();
        map.insert(
            "level",
            vec![Kind::Named {
                x: f64::NEG_INFINITY,
            }],
        );
        assert_eq!(path(&map), Some("level.0.named.x".to_string()));
        let mut column = Buf::with_capacity(0);
        assert_eq!(write_f64_array(&mut column, &[1.0, 2.0, f64::NAN]), Err(2));
    }

    #[test]
    fn a_map_key_that_is_not_a_string_is_an_error_not_a_panic() {
        let mut map = BTreeMap::new();
        map.insert(vec![1], 1.0);
        assert!(matches!(to_vec(&map, 0), Err(Error::Other(_))));
    }

    /// `to_vec` behind a trait object, so one closure takes every test value.
    mod erased {
        pub trait Erased {
            fn write(&self) -> Result<Vec<u8>, super::Error>;
        }
        impl<T: serde::Serialize> Erased for T {
            fn write(&self) -> Result<Vec<u8>, super::Error> {
                super::to_vec(self, 0)
            }
        }
    }
}
