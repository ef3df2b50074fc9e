//! The buffer an answer is written into: a vector written through its spare capacity with
//! fixed-size moves (the one unsafe code of the writer, its invariant stated where it is
//! used), and each thread's spare one.

/// The capacity of the buffer each thread keeps for writing answers ([`super::to_vec`]): a
/// 1,000-point sweep's 98 KB fit. Below glibc's default threshold for mapping a block of its
/// own (128 KiB), so that a new spare comes from the heap even where the server's `tune_malloc` (main.rs) has
/// not raised it (a library user's process): measured in process without it, a 256 KiB spare
/// was mapped and faulted in for every sweep (235 µs a request against 177 before this writer).
pub(super) const SPARE_BYTES: usize = 120 * 1024;

/// Answers up to this size are copied out of the spare buffer, which the thread keeps.
pub(super) const COPIED_OUT_BYTES: usize = 16 * 1024;

thread_local! {
    /// This thread's spare answer buffer (empty until its first answer, and while in use).
    static SPARE: std::cell::Cell<Vec<u8>> = const { std::cell::Cell::new(Vec::new()) };
}

/// The longest number zmij writes (`-2.2250738585072014e-308` is 24 bytes).
pub(super) const MAX_NUMBER: usize = 25;

/// An output buffer: a vector whose length is what is written, and into whose spare capacity
/// short slices (numbers, names) are copied with fixed-size moves rather than a `memcpy` call
/// each (whose cost per call is that of the formatting here).
pub struct Buf {
    bytes: Vec<u8>,
}

impl Buf {
    /// What is written so far.
    pub(super) fn written(&self) -> &[u8] {
        &self.bytes
    }

    /// A buffer with room for `n` bytes (allocated, not initialized).
    pub fn with_capacity(n: usize) -> Buf {
        Buf {
            bytes: Vec::with_capacity(n.max(64)),
        }
    }

    /// The bytes written so far.
    pub fn len(&self) -> usize {
        self.bytes.len()
    }

    /// Whether nothing has been written.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// The bytes written, as a vector (no copy).
    pub fn into_vec(self) -> Vec<u8> {
        self.bytes
    }

    /// This thread's spare buffer ([`super::to_vec`]), allocated at [`SPARE_BYTES`] when it has none
    /// (a fresh one when it is in use: a serializer that writes an answer inside an answer).
    pub(super) fn spare() -> Buf {
        let mut bytes = SPARE.take();
        if bytes.capacity() < SPARE_BYTES {
            bytes = Vec::with_capacity(SPARE_BYTES);
        }
        Buf { bytes }
    }

    /// Keeps an emptied buffer as this thread's spare, unless it grew past [`SPARE_BYTES`].
    pub(super) fn give_back(bytes: Vec<u8>) {
        if bytes.capacity() <= SPARE_BYTES {
            SPARE.set(bytes);
        }
    }

    /// Makes sure `n` more bytes fit without growing, so that the writes of a group that
    /// follow each find their room at once.
    #[inline]
    pub(super) fn room(&mut self, n: usize) {
        if self.bytes.capacity() - self.bytes.len() < n {
            self.grow(n);
        }
    }

    #[cold]
    fn grow(&mut self, n: usize) {
        self.bytes.reserve(n.max(self.bytes.capacity()));
    }

    /// Room for `n` more bytes, written through a [`Room`] that keeps the length in a register
    /// until it is dropped.
    #[inline]
    pub(super) fn room_for(&mut self, n: usize) -> Room<'_> {
        self.room(n);
        let len = self.bytes.len();
        Room {
            ptr: self.bytes.as_mut_ptr(),
            len,
            end: len + n,
            bytes: &mut self.bytes,
        }
    }

    #[inline]
    pub(super) fn byte(&mut self, b: u8) {
        self.bytes.push(b);
    }

    /// Appends `s`.
    #[inline]
    pub(super) fn put(&mut self, s: &[u8]) {
        self.room_for(s.len()).put(s);
    }

    /// Appends any slice, making room for it.
    pub fn extend(&mut self, s: &[u8]) {
        self.put(s);
    }
}

/// Bytes being appended to a [`Buf`] inside room made for them: the vector's pointer, the
/// length written so far and the end of the room, kept in locals while a group of numbers or
/// a name is written (a store through the vector's own length after every byte would be
/// reloaded after every byte), the length set when it is dropped. A write past the room is
/// not an error: it grows the vector as `extend_from_slice` does.
///
/// Invariant: `ptr` is `bytes`' buffer, `len <= end <= bytes.capacity()`, and the bytes
/// `..len` are initialized (the vector's own ones, then the ones written here).
pub(super) struct Room<'a> {
    bytes: &'a mut Vec<u8>,
    ptr: *mut u8,
    len: usize,
    end: usize,
}

#[allow(unsafe_code)]
impl Room<'_> {
    #[inline]
    pub(super) fn byte(&mut self, b: u8) {
        if self.len < self.end {
            // SAFETY: `len < end <= capacity`: inside the allocation.
            unsafe { self.ptr.add(self.len).write(b) };
            self.len += 1;
        } else {
            self.spill(&[b]);
        }
    }

    /// Appends `s`: a slice of 4 to 32 bytes (every number but `0.0`, nearly every name) as two
    /// overlapping fixed-size moves, both inside `s`'s place in the buffer.
    #[inline]
    pub(super) fn put(&mut self, s: &[u8]) {
        let n = s.len();
        if n > self.end - self.len {
            self.spill(s);
            return;
        }
        // SAFETY: `len + n <= end <= capacity`, so `dst .. dst + n` is inside the allocation;
        // each move writes `k <= n` bytes at `dst` or at `dst + n - k`, read from `s` at `0`
        // or at `n - k` (`s` has `n` bytes), and `s` cannot overlap the vector (it is borrowed
        // while the vector is borrowed mutably). Every byte of `dst .. dst + n` is written.
        unsafe {
            let (src, dst) = (s.as_ptr(), self.ptr.add(self.len));
            let moves = |k: usize| {
                std::ptr::copy_nonoverlapping(src, dst, k);
                std::ptr::copy_nonoverlapping(src.add(n - k), dst.add(n - k), k);
            };
            match n {
                16..=32 => moves(16),
                8..=15 => moves(8),
                4..=7 => moves(4),
                0..=3 => {
                    for i in 0..n {
                        dst.add(i).write(*src.add(i));
                    }
                }
                _ => std::ptr::copy_nonoverlapping(src, dst, n),
            }
        }
        self.len += n;
    }

    /// A write that does not fit the room: the vector grows for it.
    #[cold]
    fn spill(&mut self, s: &[u8]) {
        // SAFETY: the invariant: `..len` is initialized and inside the capacity.
        unsafe { self.bytes.set_len(self.len) };
        self.bytes.extend_from_slice(s);
        self.len = self.bytes.len();
        self.end = self.bytes.capacity();
        self.ptr = self.bytes.as_mut_ptr();
    }
}

impl Drop for Room<'_> {
    #[allow(unsafe_code)]
    fn drop(&mut self) {
        // SAFETY: the invariant: `..len` is initialized and inside the capacity.
        unsafe { self.bytes.set_len(self.len) };
    }
}

impl std::io::Write for Buf {
    #[inline]
    fn write(&mut self, data: &[u8]) -> std::io::Result<usize> {
        self.extend(data);
        Ok(data.len())
    }

    #[inline]
    fn write_all(&mut self, data: &[u8]) -> std::io::Result<()> {
        self.extend(data);
        Ok(())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}
