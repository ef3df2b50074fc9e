//! JSON Pointers (RFC 6901) as the errors name fields: built on the stack for the short ones,
//! escaped as they are appended.

/// Appends a key to a JSON Pointer, escaping `~` and `/` (RFC 6901).
pub fn pointer(base: &str, key: &str) -> Pointer {
    let mut out = Pointer::from(base);
    out.push_str("/");
    if key.bytes().any(|b| b == b'~' || b == b'/') {
        for c in key.chars() {
            match c {
                '~' => out.push_str("~0"),
                '/' => out.push_str("~1"),
                c => out.push(c),
            }
        }
    } else {
        out.push_str(key);
    }
    out
}

/// Appends an array index to a JSON Pointer.
pub fn index(base: &str, i: usize) -> Pointer {
    let mut out = Pointer::from(base);
    out.push_str("/");
    out.push_str(itoa::Buffer::new().format(i));
    out
}

/// The bytes a [`Pointer`] holds without allocating.
const INLINE: usize = 56;

/// A JSON Pointer as it is built: on the stack while it fits in 56 bytes (nearly every pointer
/// a valid request passes through — `/system/damping_ratio`, `/samples/values/12345` — is built
/// for an error that never comes, so it should cost no allocation), on the heap beyond.
#[derive(Clone)]
pub struct Pointer(Repr);

#[derive(Clone)]
enum Repr {
    Inline { bytes: [u8; INLINE], len: usize },
    Heap(String),
}

impl Pointer {
    fn push_str(&mut self, s: &str) {
        match &mut self.0 {
            Repr::Inline { bytes, len } if *len + s.len() <= INLINE => {
                bytes[*len..*len + s.len()].copy_from_slice(s.as_bytes());
                *len += s.len();
            }
            Repr::Inline { .. } => {
                let mut long = String::with_capacity(2 * INLINE);
                long.push_str(self.as_str());
                long.push_str(s);
                self.0 = Repr::Heap(long);
            }
            Repr::Heap(long) => long.push_str(s),
        }
    }

    fn push(&mut self, c: char) {
        self.push_str(c.encode_utf8(&mut [0; 4]));
    }

    /// The pointer's text.
    #[allow(unsafe_code)]
    pub fn as_str(&self) -> &str {
        match &self.0 {
            // SAFETY: only whole `&str`s are ever copied in (`push_str`, from its start), one
            // after the other from the start of `bytes`, so `bytes[..len]` is a concatenation
            // of UTF-8 strings: UTF-8. (Checking it again cost more than building the pointer:
            // nearly every pointer is read once, for a field that is valid.)
            Repr::Inline { bytes, len } => unsafe { std::str::from_utf8_unchecked(&bytes[..*len]) },
            Repr::Heap(long) => long,
        }
    }
}

impl From<&str> for Pointer {
    fn from(s: &str) -> Pointer {
        let mut p = Pointer(Repr::Inline {
            bytes: [0; INLINE],
            len: 0,
        });
        p.push_str(s);
        p
    }
}

impl std::ops::Deref for Pointer {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for Pointer {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl std::fmt::Display for Pointer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Debug for Pointer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.as_str(), f)
    }
}

impl From<Pointer> for String {
    fn from(p: Pointer) -> String {
        match p.0 {
            Repr::Heap(long) => long,
            Repr::Inline { .. } => p.as_str().to_string(),
        }
    }
}

impl PartialEq<&str> for Pointer {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pointers_escape_their_keys_and_grow_past_the_stack() {
        assert_eq!(pointer("/system", "mass"), "/system/mass");
        assert_eq!(pointer("", "a/b~c"), "/a~1b~0c");
        assert_eq!(index("/samples", 12_345), "/samples/12345");
        let long = "x".repeat(50);
        let p = pointer(&pointer("/items", &long), "damping_ratio");
        assert_eq!(p.as_str(), format!("/items/{long}/damping_ratio"));
        assert_eq!(String::from(p.clone()), p.as_str());
        assert_eq!(String::from(pointer("/é", "ü")), "/é/ü");
    }
}
