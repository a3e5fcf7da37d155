//! The RPC III reader on broken and hostile files: every one gives an error naming the file
//! (and the key or offset), none panics, none allocates what the file does not hold.

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runner_study::Error;
use runner_study::rpc3::{self, DataType, WriteOptions};
use runner_study::time_history::{Channel, TimeHistory};

struct Fixture {
    _dir: tempfile::TempDir,
    path: PathBuf,
    /// A valid two-channel file.
    good: Vec<u8>,
}

fn fixture(data_type: DataType) -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hostile.rsp");
    let a: Vec<f64> = (0..300).map(|i| (f64::from(i) * 0.1).sin()).collect();
    let b: Vec<f64> = (0..300).map(|i| 5.0 * (f64::from(i) * 0.03).cos()).collect();
    let history = TimeHistory::new(0.01, vec![Channel::new("a", "m", a), Channel::new("b", "N", b)]).unwrap();
    let options = WriteOptions { data_type, pts_per_frame: 64, frames_per_group: 2, ..WriteOptions::default() };
    rpc3::write(&path, &history, &options).unwrap();
    let good = std::fs::read(&path).unwrap();
    Fixture { _dir: dir, path, good }
}

fn read_bytes(path: &Path, bytes: &[u8]) -> Result<TimeHistory, Error> {
    std::fs::write(path, bytes).unwrap();
    rpc3::read(path)
}

/// Replaces the record whose key is `key` (in the first NUM_PARAMS records).
fn set_record(bytes: &[u8], key: &str, new_key: &str, new_value: &str) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let at = (0..bytes.len() / 128)
        .map(|i| i * 128)
        .find(|&at| bytes[at..at + 32].iter().take_while(|&&b| b != 0).eq(key.as_bytes().iter()))
        .unwrap_or_else(|| panic!("no record {key}"));
    out[at..at + 128].fill(0);
    out[at..at + new_key.len()].copy_from_slice(new_key.as_bytes());
    out[at + 32..at + 32 + new_value.len()].copy_from_slice(new_value.as_bytes());
    out
}

fn header_size(bytes: &[u8]) -> usize {
    let text: String = bytes[160..256].iter().take_while(|&&b| b != 0).map(|&b| b as char).collect();
    text.parse::<usize>().unwrap() * 512
}

fn expect_error(f: &Fixture, bytes: &[u8], needles: &[&str]) {
    let message = match read_bytes(&f.path, bytes) {
        Ok(_) => panic!("accepted a bad file (expected {needles:?})"),
        Err(e) => e.to_string(),
    };
    assert!(message.contains("hostile.rsp"), "'{message}' does not name the file");
    for needle in needles {
        assert!(message.contains(needle), "'{message}' lacks '{needle}'");
    }
}

#[test]
fn the_fixture_itself_reads() {
    let f = fixture(DataType::ShortInteger);
    assert_eq!(read_bytes(&f.path, &f.good).unwrap().len(), 300);
}

#[test]
fn every_truncation_is_an_error() {
    for data_type in [DataType::ShortInteger, DataType::FloatingPoint] {
        let f = fixture(data_type);
        let header = header_size(&f.good);
        // Every record boundary and its neighbours, plus random cuts (each file costs disk I/O).
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let boundaries = (0..=f.good.len() / 128).flat_map(|r| [r * 128, r * 128 + 1, (r * 128).saturating_sub(1)]);
        let random: Vec<usize> = (0..200).map(|_| rng.random_range(0..f.good.len())).collect();
        for len in boundaries.chain(random).filter(|&len| len < f.good.len()) {
            let message = read_bytes(&f.path, &f.good[..len]).unwrap_err().to_string();
            assert!(message.contains("hostile.rsp"), "len {len}: {message}");
            let expected = if len < 384 {
                "truncated header"
            } else if len < header {
                "NUM_HEADER_BLOCKS"
            } else {
                "truncated data"
            };
            assert!(message.contains(expected), "len {len}: '{message}' lacks '{expected}'");
        }
    }
}

#[test]
fn random_garbage_is_an_error() {
    let f = fixture(DataType::ShortInteger);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for trial in 0..200 {
        let len = rng.random_range(0..4096);
        let mut bytes: Vec<u8> = (0..len).map(|_| rng.random()).collect();
        if trial % 2 == 0 && len >= 384 {
            // Keep the fixed records so parsing goes deeper.
            bytes[..384].copy_from_slice(&f.good[..384]);
        }
        assert!(read_bytes(&f.path, &bytes).is_err(), "trial {trial}");
    }
}

#[test]
fn random_corruption_never_panics() {
    for data_type in [DataType::ShortInteger, DataType::FloatingPoint] {
        let f = fixture(data_type);
        let header = header_size(&f.good);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut ok, mut err) = (0, 0);
        for _ in 0..400 {
            let mut bytes = f.good.clone();
            for _ in 0..rng.random_range(1..6) {
                // Mostly the header, where the interpretation lives.
                let at =
                    if rng.random_bool(0.8) { rng.random_range(0..header) } else { rng.random_range(0..bytes.len()) };
                bytes[at] = rng.random();
            }
            match read_bytes(&f.path, &bytes) {
                Ok(history) => {
                    assert!(history.validate().is_ok());
                    ok += 1;
                }
                Err(_) => err += 1,
            }
        }
        // Both outcomes occur: corrupt values in padding or text are harmless, in keys they are not.
        assert!(ok > 0 && err > 0, "ok {ok}, err {err}");
    }
}

#[test]
fn bad_fixed_records() {
    let f = fixture(DataType::ShortInteger);
    expect_error(
        &f,
        &set_record(&f.good, "FORMAT", "FORMAT", "BINARY_VAX"),
        &["FORMAT", "BINARY_VAX", "offset 0", "unknown format"],
    );
    expect_error(&f, &set_record(&f.good, "FORMAT", "FORMAT", "ASCII"), &["FORMAT", "ASCII"]);
    expect_error(&f, &set_record(&f.good, "FORMAT", "FROMAT", "BINARY"), &["must be FORMAT", "FROMAT"]);
    expect_error(&f, &set_record(&f.good, "NUM_PARAMS", "NUM_PARAMS", "4000"), &["NUM_PARAMS", "offset 256"]);
    expect_error(&f, &set_record(&f.good, "NUM_PARAMS", "NUM_PARAMS", "many"), &["NUM_PARAMS", "integer"]);
    expect_error(&f, &set_record(&f.good, "NUM_HEADER_BLOCKS", "NUM_HEADER_BLOCKS", "0"), &["NUM_HEADER_BLOCKS"]);
    // A huge block count must be refused from the file size, not by trying to allocate it.
    expect_error(
        &f,
        &set_record(&f.good, "NUM_HEADER_BLOCKS", "NUM_HEADER_BLOCKS", "99999999999999999"),
        &["NUM_HEADER_BLOCKS", "truncated header"],
    );
    expect_error(&f, &set_record(&f.good, "NUM_HEADER_BLOCKS", "NUM_HEADER_BLOCKS", "-3"), &["NUM_HEADER_BLOCKS"]);
}

#[test]
fn bad_time_history_keys() {
    let f = fixture(DataType::ShortInteger);
    let cases: &[(&str, &str, &str, &[&str])] = &[
        ("FILE_TYPE", "FILE_TYPE", "MATRIX", &["FILE_TYPE", "TIME_HISTORY"]),
        ("DATA_TYPE", "DATA_TYPE", "DOUBLE", &["DATA_TYPE", "DOUBLE"]),
        ("DELTA_T", "DELTA_T", "fast", &["DELTA_T", "number"]),
        ("DELTA_T", "DELTA_T", "-1.0E-02", &["DELTA_T", "positive"]),
        ("DELTA_T", "DELTA_T", "nan", &["DELTA_T"]),
        ("DELTA_T", "DELTA_X", "1.0E-02", &["DELTA_T", "missing"]),
        ("CHANNELS", "CHANNELS", "0", &["CHANNELS"]),
        ("CHANNELS", "CHANNELS", "1", &["CHANNELS", "mismatch", "CHAN_2"]),
        ("CHANNELS", "CHANNELS", "3", &["truncated data", "CHANNELS = 3"]),
        ("CHANNELS", "CHANNELS", "18446744073709551615", &["CHANNELS"]),
        ("PTS_PER_FRAME", "PTS_PER_FRAME", "0", &["PTS_PER_FRAME"]),
        ("PTS_PER_GROUP", "PTS_PER_GROUP", "100", &["PTS_PER_GROUP", "multiple"]),
        ("FRAMES", "FRAMES", "9", &["truncated data", "FRAMES = 9"]),
        ("FRAMES", "FRAMES", "999999999999999999", &["FRAMES"]),
        ("SAMPLES", "SAMPLES", "1000", &["SAMPLES", "exceeds"]),
        ("SCALE.CHAN_2", "XSCALE", "1.0", &["SCALE.CHAN_2", "missing"]),
        ("SCALE.CHAN_2", "SCALE.CHAN_2", "1.0E+308", &["channel 2", "inf"]),
        ("UNITS.CHAN_1", "DESC.CHAN_1", "dup", &["DESC.CHAN_1", "repeats"]),
        ("UNITS.CHAN_1", "UNITS.CHAN_9", "m", &["mismatch", "UNITS.CHAN_9"]),
    ];
    for (key, new_key, value, needles) in cases {
        expect_error(&f, &set_record(&f.good, key, new_key, value), needles);
    }
}

#[test]
fn size_mismatch_beyond_a_group_is_an_error_small_padding_is_not() {
    let f = fixture(DataType::ShortInteger);
    let mut padded = f.good.clone();
    padded.extend([0u8; 100]);
    assert_eq!(read_bytes(&f.path, &padded).unwrap().len(), 300);
    // A whole group more (128 points × 2 channels × 2 bytes) means the header is wrong.
    padded.extend([0u8; 512]);
    expect_error(&f, &padded, &["bytes after the data", "CHANNELS = 2"]);
}

#[test]
fn missing_optional_keys_take_documented_defaults() {
    let f = fixture(DataType::ShortInteger);
    let stripped = ["DATA_TYPE", "DESC.CHAN_1", "UNITS.CHAN_1", "SAMPLES", "FILE_TYPE"]
        .iter()
        .fold(f.good.clone(), |bytes, key| set_record(&bytes, key, "", ""));
    let history = read_bytes(&f.path, &stripped).unwrap();
    assert_eq!(history.channels[0].name, "CHAN_1");
    assert_eq!(history.channels[0].unit, "");
    // Without SAMPLES: every frame's points (5 frames of 64), padded with the last value.
    assert_eq!(history.len(), 320);
    let b = &history.channels[1].data;
    assert!(b[300..].iter().all(|&x| x == b[299]));
}

#[test]
fn non_finite_float_data_names_channel_and_sample() {
    let f = fixture(DataType::FloatingPoint);
    let header = header_size(&f.good);
    let mut bytes = f.good.clone();
    // Channel 2, point 5 of group 0: after channel 1's 128 points.
    let at = header + (128 + 5) * 4;
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    expect_error(&f, &bytes, &["channel 2", "('b')", "sample 5", &format!("offset {at}"), "NaN"]);
}

#[test]
fn unreadable_informational_keys_do_not_lock_the_data_away() {
    let f = fixture(DataType::ShortInteger);
    let odd = set_record(
        &set_record(&f.good, "MAP.CHAN_1", "MAP.CHAN_1", "one"),
        "LOWER_LIMIT.CHAN_2",
        "LOWER_LIMIT.CHAN_2",
        "N/A",
    );
    let expected = read_bytes(&f.path, &f.good).unwrap();
    std::fs::write(&f.path, &odd).unwrap();
    let (history, info) = rpc3::read_with_info(&f.path).unwrap();
    assert_eq!(history, expected);
    assert_eq!((info.channels[0].map, info.channels[1].map), (None, Some(2)));
    assert_eq!(info.channels[1].lower_limit, None);
}

#[test]
fn quoted_descriptions_are_unquoted_and_missing_file_names_the_path() {
    let f = fixture(DataType::ShortInteger);
    let quoted = set_record(&f.good, "DESC.CHAN_1", "DESC.CHAN_1", "\"Left longitudinal axis\"");
    assert_eq!(read_bytes(&f.path, &quoted).unwrap().channels[0].name, "Left longitudinal axis");
    let missing = f.path.with_file_name("absent.drv");
    let message = rpc3::read(&missing).unwrap_err().to_string();
    assert!(message.contains("absent.drv"), "{message}");
}
