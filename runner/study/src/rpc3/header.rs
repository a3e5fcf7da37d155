//! RPC III header: 512-byte blocks of four 128-byte records, each a NUL-padded 32-byte key
//! and 96-byte value. The first three records are FORMAT, NUM_HEADER_BLOCKS and NUM_PARAMS,
//! in that order; NUM_PARAMS counts every record including those three.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

pub(crate) const BLOCK_BYTES: usize = 512;
const RECORD_BYTES: usize = 128;
const KEY_BYTES: usize = 32;
const VALUE_BYTES: usize = 96;
const RECORDS_PER_BLOCK: usize = BLOCK_BYTES / RECORD_BYTES;
const FIXED_KEYS: [&str; 3] = ["FORMAT", "NUM_HEADER_BLOCKS", "NUM_PARAMS"];

pub(crate) fn format_error(path: &Path, message: impl Into<String>) -> Error {
    Error::FileFormat { path: path.to_path_buf(), message: message.into() }
}

/// One key/value record and the byte offset it was read from, for error messages.
#[derive(Clone, Debug)]
struct Record {
    key: String,
    value: String,
    offset: usize,
}

/// A parsed header: the records in file order plus typed look-ups whose errors name the
/// file, the key and its byte offset.
#[derive(Debug)]
pub(crate) struct Header {
    path: PathBuf,
    records: Vec<Record>,
    index: HashMap<String, usize>,
    /// Bytes the header occupies (NUM_HEADER_BLOCKS × 512); the data starts here.
    pub size: usize,
}

impl Header {
    /// Parses the header at the start of `bytes` (the whole file).
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Header> {
        let err = |msg: String| format_error(path, msg);
        if bytes.len() < FIXED_KEYS.len() * RECORD_BYTES {
            return Err(err(format!(
                "truncated header: file has {} bytes, the FORMAT, NUM_HEADER_BLOCKS and NUM_PARAMS records need {}",
                bytes.len(),
                FIXED_KEYS.len() * RECORD_BYTES
            )));
        }
        let mut header = Header { path: path.to_path_buf(), records: Vec::new(), index: HashMap::new(), size: 0 };
        for (i, expected) in FIXED_KEYS.iter().enumerate() {
            let record = decode_record(path, bytes, i * RECORD_BYTES)?;
            if record.key != *expected {
                return Err(err(format!(
                    "bad header: record {} at offset {} must be {expected}, found key '{}' (not an RPC III file?)",
                    i + 1,
                    record.offset,
                    record.key
                )));
            }
            header.push(record)?;
        }
        let blocks = header.usize("NUM_HEADER_BLOCKS")?;
        let num_params = header.usize("NUM_PARAMS")?;
        if blocks == 0 {
            return Err(header.key_error("NUM_HEADER_BLOCKS", "must be at least 1"));
        }
        let size = blocks.checked_mul(BLOCK_BYTES).filter(|&size| size <= bytes.len()).ok_or_else(|| {
            header.key_error(
                "NUM_HEADER_BLOCKS",
                &format!("truncated header: {blocks} blocks of 512 bytes, file has {} bytes", bytes.len()),
            )
        })?;
        if num_params < FIXED_KEYS.len() || num_params > blocks * RECORDS_PER_BLOCK {
            return Err(header.key_error(
                "NUM_PARAMS",
                &format!("{num_params} records do not fit {blocks} header blocks of {RECORDS_PER_BLOCK} records"),
            ));
        }
        header.size = size;
        for i in FIXED_KEYS.len()..num_params {
            let record = decode_record(path, bytes, i * RECORD_BYTES)?;
            // Empty records are padding some writers leave inside the counted range.
            if !record.key.is_empty() {
                header.push(record)?;
            }
        }
        Ok(header)
    }

    fn push(&mut self, record: Record) -> Result<()> {
        if let Some(&first) = self.index.get(&record.key) {
            return Err(format_error(
                &self.path,
                format!(
                    "bad header: key {} at offset {} repeats the one at offset {}",
                    record.key, record.offset, self.records[first].offset
                ),
            ));
        }
        self.index.insert(record.key.clone(), self.records.len());
        self.records.push(record);
        Ok(())
    }

    fn record(&self, key: &str) -> Option<&Record> {
        self.index.get(key).map(|&i| &self.records[i])
    }

    /// All records in file order, as (key, value).
    pub fn pairs(&self) -> Vec<(String, String)> {
        self.records.iter().map(|r| (r.key.clone(), r.value.clone())).collect()
    }

    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.records.iter().map(|r| r.key.as_str())
    }

    /// An error about `key`, naming the file, the key, its value and offset when present.
    pub fn key_error(&self, key: &str, message: &str) -> Error {
        match self.record(key) {
            Some(r) => {
                format_error(&self.path, format!("header key {key} = '{}' (offset {}): {message}", r.value, r.offset))
            }
            None => format_error(&self.path, format!("header key {key}: {message}")),
        }
    }

    pub fn opt_text(&self, key: &str) -> Option<&str> {
        self.record(key).map(|r| r.value.as_str())
    }

    pub fn text(&self, key: &str) -> Result<&str> {
        self.opt_text(key).ok_or_else(|| self.key_error(key, "missing"))
    }

    pub fn opt_usize(&self, key: &str) -> Result<Option<usize>> {
        let Some(text) = self.opt_text(key) else { return Ok(None) };
        parse_count(text).map(Some).ok_or_else(|| self.key_error(key, "expected a non-negative integer"))
    }

    pub fn usize(&self, key: &str) -> Result<usize> {
        self.opt_usize(key)?.ok_or_else(|| self.key_error(key, "missing"))
    }

    pub fn opt_i64(&self, key: &str) -> Result<Option<i64>> {
        let Some(text) = self.opt_text(key) else { return Ok(None) };
        text.parse::<i64>().map(Some).map_err(|_| self.key_error(key, "expected an integer"))
    }

    pub fn opt_f64(&self, key: &str) -> Result<Option<f64>> {
        let Some(text) = self.opt_text(key) else { return Ok(None) };
        match parse_real(text) {
            Some(x) => Ok(Some(x)),
            None => Err(self.key_error(key, "expected a finite number")),
        }
    }

    pub fn f64(&self, key: &str) -> Result<f64> {
        self.opt_f64(key)?.ok_or_else(|| self.key_error(key, "missing"))
    }
}

/// Counts are integers, but some writers print them as reals ("2048.0").
fn parse_count(text: &str) -> Option<usize> {
    if let Ok(n) = text.parse::<usize>() {
        return Some(n);
    }
    let x = parse_real(text)?;
    (x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53)).then_some(x as usize)
}

/// Reals as Fortran-era writers print them: "4.882812E-03", "1.5D-3", "0.5".
fn parse_real(text: &str) -> Option<f64> {
    let x: f64 = text.replace(['D', 'd'], "E").parse().ok()?;
    x.is_finite().then_some(x)
}

fn decode_record(path: &Path, bytes: &[u8], offset: usize) -> Result<Record> {
    let raw = &bytes[offset..offset + RECORD_BYTES];
    let key = decode_field(&raw[..KEY_BYTES]);
    if !key.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(format_error(
            path,
            format!("bad header: record at offset {offset} has a key that is not ASCII text: {key:?}"),
        ));
    }
    Ok(Record { key, value: decode_field(&raw[KEY_BYTES..]), offset })
}

/// A C string in a fixed field: up to the first NUL, Latin-1, surrounding blanks dropped.
fn decode_field(field: &[u8]) -> String {
    let end = field.iter().position(|&b| b == 0).unwrap_or(field.len());
    field[..end].iter().map(|&b| b as char).collect::<String>().trim().to_string()
}

/// Encodes a header into whole blocks: FORMAT = `format`, then NUM_HEADER_BLOCKS and
/// NUM_PARAMS computed here (so they always agree with the records), then `records`.
pub(crate) fn encode(path: &Path, format: &str, records: &[(String, String)]) -> Result<Vec<u8>> {
    let num_params = records.len() + FIXED_KEYS.len();
    let blocks = num_params.div_ceil(RECORDS_PER_BLOCK);
    let fixed = [
        (FIXED_KEYS[0].to_string(), format.to_string()),
        (FIXED_KEYS[1].to_string(), blocks.to_string()),
        (FIXED_KEYS[2].to_string(), num_params.to_string()),
    ];
    let mut out = Vec::with_capacity(blocks * BLOCK_BYTES);
    for (key, value) in fixed.iter().chain(records) {
        out.extend(encode_field(path, key, "key", key, KEY_BYTES)?);
        out.extend(encode_field(path, key, "value", value, VALUE_BYTES)?);
    }
    out.resize(blocks * BLOCK_BYTES, 0);
    Ok(out)
}

/// Latin-1, NUL padded, always leaving room for the terminating NUL C readers expect.
fn encode_field(path: &Path, key: &str, what: &str, text: &str, width: usize) -> Result<Vec<u8>> {
    let mut field: Vec<u8> =
        text.chars().map(|c| u8::try_from(u32::from(c)).ok().filter(|&b| b != 0)).collect::<Option<_>>().ok_or_else(
            || format_error(path, format!("header key {key}: {what} '{text}' has characters outside Latin-1")),
        )?;
    if field.len() >= width {
        return Err(format_error(
            path,
            format!("header key {key}: {what} '{text}' is {} bytes; at most {} fit", field.len(), width - 1),
        ));
    }
    field.resize(width, 0);
    Ok(field)
}

/// A real in shortest round-trip form with a decimal point and an E exponent
/// ("1.5625E-02"), so readers that tell reals from integers by the '.' (rpc3-file does)
/// and Fortran-style parsers both read back the exact f64.
pub(crate) fn format_real(x: f64) -> String {
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e').expect("`{:e}` always has an exponent");
    let exponent: i32 = exponent.parse().expect("`{:e}` exponent is an integer");
    let mantissa = if mantissa.contains('.') { mantissa.to_string() } else { format!("{mantissa}.0") };
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}E{sign}{:02}", exponent.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records(extra: &[(&str, &str)]) -> Vec<(String, String)> {
        extra.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
    }

    #[test]
    fn encode_then_parse_keeps_order_and_counts() {
        let path = Path::new("h.rsp");
        let bytes = encode(path, "BINARY", &records(&[("DELTA_T", "1.5625E-02")])).unwrap();
        assert_eq!(bytes.len(), 512);
        assert_eq!(&bytes[..6], b"FORMAT");
        assert_eq!(&bytes[32..38], b"BINARY");
        assert_eq!(&bytes[128..145], b"NUM_HEADER_BLOCKS");
        assert_eq!(&bytes[160..161], b"1");
        assert_eq!(&bytes[256..266], b"NUM_PARAMS");
        assert_eq!(&bytes[288..289], b"4");
        let header = Header::parse(path, &bytes).unwrap();
        assert_eq!(header.size, 512);
        assert_eq!(header.f64("DELTA_T").unwrap(), 0.015625);
        let keys: Vec<_> = header.keys().collect();
        assert_eq!(keys, ["FORMAT", "NUM_HEADER_BLOCKS", "NUM_PARAMS", "DELTA_T"]);
    }

    #[test]
    fn five_records_take_two_blocks() {
        let path = Path::new("h.rsp");
        let bytes = encode(path, "BINARY", &records(&[("A", "1"), ("B", "2")])).unwrap();
        assert_eq!(bytes.len(), 1024);
        assert_eq!(Header::parse(path, &bytes).unwrap().usize("NUM_HEADER_BLOCKS").unwrap(), 2);
    }

    #[test]
    fn format_real_round_trips_and_always_has_a_point() {
        for x in [1.0, 0.015625, 1e-7, -3.0517578125e-5, 0.0, 123456.789, 1.0 / 3.0, f64::MAX, 5e-324] {
            let text = format_real(x);
            assert!(text.contains('.') && text.contains('E'), "{text}");
            assert_eq!(parse_real(&text), Some(x), "{text}");
        }
        assert_eq!(format_real(0.015625), "1.5625E-02");
        assert_eq!(format_real(32752.0), "3.2752E+04");
    }

    #[test]
    fn parse_accepts_foreign_number_spellings() {
        assert_eq!(parse_real("4.882812E-03"), Some(4.882812e-3));
        assert_eq!(parse_real("1.5D-3"), Some(1.5e-3));
        assert_eq!(parse_count("2048.0"), Some(2048));
        assert_eq!(parse_count("2048.5"), None);
        assert_eq!(parse_count("-1"), None);
        assert_eq!(parse_real("nan"), None);
    }

    #[test]
    fn value_too_long_or_not_latin1_is_an_error() {
        let path = Path::new("h.rsp");
        let long = "x".repeat(96);
        assert!(
            encode(path, "BINARY", &records(&[("DESC.CHAN_1", &long)])).unwrap_err().to_string().contains("at most 95")
        );
        assert!(encode(path, "BINARY", &records(&[("DESC.CHAN_1", &"x".repeat(95))])).is_ok());
        assert!(encode(path, "BINARY", &records(&[("UNITS.CHAN_1", "°C")])).is_ok());
        assert!(
            encode(path, "BINARY", &records(&[("UNITS.CHAN_1", "kΩ")])).unwrap_err().to_string().contains("Latin-1")
        );
    }
}
