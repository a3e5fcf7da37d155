//! Writes zip archives byte by byte, so that tests can build what no zip library writes:
//! headers that lie about sizes, encrypted flags, unsupported methods, duplicate names.
//! Also included by path from `runner/rig/src/fmu/archive.rs`'s unit tests.
#![allow(dead_code)]

use std::path::Path;

/// One entry, its data already compressed with `method`.
pub struct RawEntry {
    pub name: String,
    pub method: u16,
    pub flags: u16,
    pub data: Vec<u8>,
    pub crc: u32,
    /// The uncompressed size the headers declare (the truth or not).
    pub declared_size: u32,
}

impl RawEntry {
    /// A stored (uncompressed) entry with honest headers.
    pub fn stored(name: &str, bytes: &[u8]) -> RawEntry {
        RawEntry {
            name: name.into(),
            method: 0,
            flags: 0,
            data: bytes.to_vec(),
            crc: crc32(bytes),
            declared_size: bytes.len() as u32,
        }
    }

    /// A deflate entry inflating to `actual` zero bytes whose headers declare `declared`.
    pub fn zeros(name: &str, actual: u64, declared: u32) -> RawEntry {
        RawEntry {
            name: name.into(),
            method: 8,
            flags: 0,
            data: deflate_zeros(actual),
            crc: 0,
            declared_size: declared,
        }
    }
}

/// Writes `entries` as a zip file (local headers, data, central directory, end record).
pub fn write_raw_zip(path: &Path, entries: &[RawEntry]) {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for e in entries {
        let offset = out.len() as u32;
        let name = e.name.as_bytes();
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        for v in [20u16, e.flags, e.method, 0, 0x21] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in [e.crc, e.data.len() as u32, e.declared_size] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&(name.len() as u16).to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        out.extend_from_slice(name);
        out.extend_from_slice(&e.data);

        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        for v in [0x031eu16, 20, e.flags, e.method, 0, 0x21] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [e.crc, e.data.len() as u32, e.declared_size] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [name.len() as u16, 0, 0, 0, 0] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        // external attributes: a regular file, rw-r--r--
        central.extend_from_slice(&(0o100644u32 << 16).to_le_bytes());
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name);
    }
    let cd_offset = out.len() as u32;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    for v in [0u16, 0, entries.len() as u16, entries.len() as u16] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(central.len() as u32).to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    std::fs::write(path, out).unwrap();
}

/// CRC-32 (IEEE), bit by bit: test archives are small.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A raw deflate stream of `n` zero bytes in one fixed-Huffman block: a literal 0, then
/// back-references of length 258 at distance 1 (13 bits each), so 2 GiB take about 13 MB.
pub fn deflate_zeros(n: u64) -> Vec<u8> {
    let mut bits = BitWriter::default();
    bits.put(1, 1); // BFINAL
    bits.put(1, 2); // BTYPE = 01, fixed Huffman
    let literal_zero = |bits: &mut BitWriter| bits.put_code(0x30, 8);
    if n > 0 {
        literal_zero(&mut bits);
        let rest = n - 1;
        for _ in 0..rest / 258 {
            bits.put_code(0xc5, 8); // length code 285 = 258 bytes
            bits.put_code(0, 5); // distance code 0 = distance 1
        }
        for _ in 0..rest % 258 {
            literal_zero(&mut bits);
        }
    }
    bits.put_code(0, 7); // end of block (256)
    bits.finish()
}

#[derive(Default)]
struct BitWriter {
    out: Vec<u8>,
    acc: u64,
    len: u32,
}

impl BitWriter {
    /// `count` bits of `value`, least significant first (deflate's order for header fields).
    fn put(&mut self, value: u64, count: u32) {
        self.acc |= value << self.len;
        self.len += count;
        while self.len >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.len -= 8;
        }
    }

    /// A Huffman code of `count` bits, most significant first.
    fn put_code(&mut self, code: u64, count: u32) {
        let reversed = (0..count).fold(0, |r, i| r | (((code >> i) & 1) << (count - 1 - i)));
        self.put(reversed, count);
    }

    fn finish(mut self) -> Vec<u8> {
        if self.len > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}
