//! The shipped weight files as byte planes, so the wasm (and the page) weigh less under gzip.
//!
//! A safetensors file of f16 tensors interleaves each value's low byte (mantissa, close to
//! random) with its high byte (sign, exponent, top of the mantissa: few distinct values).
//! Deflate compresses the interleaved stream poorly; with all low bytes first and all high
//! bytes after, the transport gzip shrinks one shipped model from ~272 KB to ~255 KB. The
//! transform is a permutation of the bytes, done at compile time (`const fn`) from
//! `assets/*.safetensors`, which stay the source of truth; [`unpack`] restores the file
//! bit for bit before [`super::Gpn::load`] reads it (tests/it/gpn.rs checks both files).
//!
//! Layout of a packed file of `n` bytes whose header (8-byte length + JSON) ends at `h`:
//! bytes `0..h` as in the file, then the `p = (n - h) / 2` bytes at even offsets of the
//! body, then the `p` bytes at odd offsets, then the last byte if the body length is odd.

/// End of the safetensors header: 8 + the little-endian u64 header length.
const fn header_end(raw: &[u8]) -> usize {
    let mut len = 0u64;
    let mut i = 0;
    while i < 8 {
        len |= (raw[i] as u64) << (8 * i);
        i += 1;
    }
    let h = 8 + len as usize;
    assert!(h <= raw.len(), "safetensors header longer than the file");
    h
}

/// Writes `raw` (a safetensors file) as planes into `out`, which must be as long.
pub const fn pack_into(raw: &[u8], out: &mut [u8]) {
    let n = raw.len();
    assert!(out.len() == n);
    let h = header_end(raw);
    let mut i = 0;
    while i < h {
        out[i] = raw[i];
        i += 1;
    }
    let p = (n - h) / 2;
    let mut k = 0;
    while k < p {
        out[h + k] = raw[h + 2 * k];
        out[h + p + k] = raw[h + 2 * k + 1];
        k += 1;
    }
    if (n - h) % 2 == 1 {
        out[n - 1] = raw[n - 1];
    }
}

/// [`pack_into`] at compile time; `N` must be `raw.len()`.
pub const fn pack_array<const N: usize>(raw: &[u8]) -> [u8; N] {
    let mut out = [0u8; N];
    pack_into(raw, &mut out);
    out
}

/// [`pack_into`] at run time (tests, tools).
pub fn pack(raw: &[u8]) -> Vec<u8> {
    let mut out = vec![0; raw.len()];
    pack_into(raw, &mut out);
    out
}

/// The file [`pack_into`] was given.
pub fn unpack(packed: &[u8]) -> Vec<u8> {
    let n = packed.len();
    let h = header_end(packed);
    let p = (n - h) / 2;
    let mut out = Vec::with_capacity(n);
    out.extend_from_slice(&packed[..h]);
    let (lo, hi) = packed[h..h + 2 * p].split_at(p);
    for (&l, &u) in lo.iter().zip(hi) {
        out.push(l);
        out.push(u);
    }
    out.extend_from_slice(&packed[h + 2 * p..]);
    out
}
