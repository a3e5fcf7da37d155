//! RPC III write → read: exact for float32-representable data, within half a count for
//! 16-bit data, with the reported quantisation error equal to the error actually read back;
//! and the byte layout of frames and groups checked against hand-computed positions.

use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runner_study::rpc3::{self, ByteOrder, DataType, TimeType, WriteOptions};
use runner_study::time_history::{Channel, TimeHistory};

fn options(data_type: DataType, pts_per_frame: usize, frames_per_group: usize) -> WriteOptions {
    WriteOptions { data_type, pts_per_frame, frames_per_group, ..WriteOptions::default() }
}

/// Uniform noise at several amplitudes, so channels get very different scales.
fn noise(seed: u64, samples: usize, amplitudes: &[f64]) -> TimeHistory {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let channels = amplitudes
        .iter()
        .enumerate()
        .map(|(i, &a)| {
            Channel::new(format!("ch {i}"), "mm", (0..samples).map(|_| a * rng.random_range(-1.0..1.0)).collect())
        })
        .collect();
    TimeHistory::new(1.0 / 64.0, channels).unwrap()
}

#[test]
fn float32_values_round_trip_exactly_across_frames_and_groups() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("drive.drv");
    let mut history = noise(1, 5000, &[1.0, 250.0, 1e-4]);
    for c in &mut history.channels {
        c.data.iter_mut().for_each(|x| *x = f64::from(*x as f32));
    }
    let report = rpc3::write(&path, &history, &options(DataType::FloatingPoint, 256, 4)).unwrap();
    // 5000 points in frames of 256 → 20 frames; 4 frames per group → 5 groups, 120 points of pad.
    assert_eq!((report.frames, report.groups, report.padded_points), (20, 5, 120));
    for c in &report.channels {
        assert_eq!((c.max_abs_error, c.rms_error, c.scale), (0.0, 0.0, 1.0));
    }
    let (back, info) = rpc3::read_with_info(&path).unwrap();
    assert_eq!(back, history);
    assert_eq!((info.data_type, info.byte_order), (DataType::FloatingPoint, ByteOrder::Little));
    assert_eq!((info.pts_per_frame, info.pts_per_group, info.frames), (256, 1024, 20));
    assert_eq!(info.time_type.as_deref(), Some("DRIVE"));
}

#[test]
fn float32_reports_the_rounding_of_f64_data() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("response.rsp");
    let history = noise(2, 3000, &[1.0]);
    let report = rpc3::write(&path, &history, &options(DataType::FloatingPoint, 1024, 1)).unwrap();
    let back = rpc3::read(&path).unwrap();
    let errors: Vec<f64> = back.channels[0].data.iter().zip(&history.channels[0].data).map(|(b, x)| b - x).collect();
    let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert_eq!(report.channels[0].max_abs_error, max);
    // Round to nearest f32: at most half an ulp of 2^-24 relative, for |x| < 1.
    assert!(max > 0.0 && max <= 2f64.powi(-25));
}

#[test]
fn short_integer_round_trip_is_within_half_a_count_and_report_matches() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("response.rsp");
    let mut history = noise(3, 20_000, &[1e-3, 1.0, 1e4]);
    history.channels.push(Channel::new("zero", "kN", vec![0.0; 20_000]));
    let report = rpc3::write(&path, &history, &options(DataType::ShortInteger, 1024, 2)).unwrap();
    let (back, info) = rpc3::read_with_info(&path).unwrap();
    assert_eq!(back.dt, history.dt);
    assert_eq!(back.len(), 20_000);

    for (c, (orig, read)) in history.channels.iter().zip(&back.channels).enumerate() {
        assert_eq!((&read.name, &read.unit), (&orig.name, &orig.unit));
        let r = &report.channels[c];
        assert_eq!(info.channels[c].scale, r.scale, "the scale read is the scale written");
        let errors: Vec<f64> = read.data.iter().zip(&orig.data).map(|(b, x)| b - x).collect();
        let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        assert_eq!(r.max_abs_error, max, "channel {c}");
        assert!((r.rms_error - rms).abs() <= 1e-12 * rms, "channel {c}: {} vs {rms}", r.rms_error);
        if orig.data.iter().all(|&x| x == 0.0) {
            assert_eq!((max, r.scale), (0.0, 1.0));
            continue;
        }
        // Scale from the peak: the peak sits at full scale, 32752 counts.
        assert_eq!(r.scale, r.peak / 32752.0);
        assert!(max <= 0.5 * r.scale * (1.0 + 1e-9), "channel {c}: {max} > half of {}", r.scale);
        // Noise spread over many counts leaves a uniform error: rms = scale/√12.
        let expected_rms = r.scale / 12f64.sqrt();
        assert!((rms / expected_rms - 1.0).abs() < 0.03, "channel {c}: rms {rms} vs {expected_rms}");
    }
}

#[test]
fn rewriting_a_read_file_does_not_degrade_it_and_output_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let (first, again, second) = (dir.path().join("1.drv"), dir.path().join("1b.drv"), dir.path().join("2.drv"));
    let history = noise(8, 3000, &[1.0, 70.0]);
    let opts = WriteOptions::default();
    rpc3::write(&first, &history, &opts).unwrap();
    rpc3::write(&again, &history, &opts).unwrap();
    assert_eq!(std::fs::read(&first).unwrap(), std::fs::read(&again).unwrap(), "same drive, same bytes");
    // A drive read and written again (as an iteration loop does) keeps its counts: no
    // second quantisation error, only rounding of the rescaled peak.
    let generation1 = rpc3::read(&first).unwrap();
    let report = rpc3::write(&second, &generation1, &opts).unwrap();
    let generation2 = rpc3::read(&second).unwrap();
    for (c, (a, b)) in generation1.channels.iter().zip(&generation2.channels).enumerate() {
        let peak = report.channels[c].peak;
        assert!(report.channels[c].max_abs_error <= 1e-12 * peak);
        assert!(a.data.iter().zip(&b.data).all(|(x, y)| (x - y).abs() <= 1e-12 * peak));
    }
}

#[test]
fn big_endian_reads_back_the_same_values_as_little_endian() {
    let dir = tempfile::tempdir().unwrap();
    let history = noise(4, 700, &[2.0, 0.5]);
    for data_type in [DataType::ShortInteger, DataType::FloatingPoint] {
        let little = dir.path().join("le.rsp");
        let big = dir.path().join("be.rsp");
        rpc3::write(&little, &history, &options(data_type, 128, 2)).unwrap();
        let opts = WriteOptions { byte_order: ByteOrder::Big, ..options(data_type, 128, 2) };
        rpc3::write(&big, &history, &opts).unwrap();
        let (from_big, info) = rpc3::read_with_info(&big).unwrap();
        assert_eq!(info.byte_order, ByteOrder::Big);
        assert_eq!(from_big, rpc3::read(&little).unwrap());
    }
}

#[test]
fn lengths_at_group_edges_and_a_single_sample() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edge.rsp");
    for samples in [1, 63, 64, 65, 128] {
        let history = noise(5, samples, &[1.0, 3.0]);
        let report = rpc3::write(&path, &history, &options(DataType::ShortInteger, 16, 4)).unwrap();
        assert_eq!(report.groups, samples.div_ceil(64));
        assert_eq!(report.padded_points, report.groups * 64 - samples);
        let back = rpc3::read(&path).unwrap();
        assert_eq!(back.len(), samples);
    }
}

/// Data offset for (group, channel, point-in-group) computed by hand from the format
/// description, independent of the library's layout code.
#[test]
fn data_section_is_grouped_channel_after_channel_with_last_value_padding() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("layout.rsp");
    let a: Vec<f64> = (0..7).map(f64::from).collect(); // 0..6
    let b: Vec<f64> = (0..7).map(|i| 100.0 + f64::from(i)).collect();
    let history = TimeHistory::new(0.01, vec![Channel::new("a", "m", a), Channel::new("b", "m", b)]).unwrap();
    // Frames of 2 points, 2 frames per group: 4 frames, 2 groups of 4 points.
    rpc3::write(&path, &history, &options(DataType::FloatingPoint, 2, 2)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let blocks: usize = field(&bytes[128 + 32..256]).parse().unwrap();
    let data = &bytes[blocks * 512..];
    let values: Vec<f32> = data.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    let expected = [0., 1., 2., 3., 100., 101., 102., 103., 4., 5., 6., 6., 104., 105., 106., 106.];
    assert_eq!(values, expected);
}

#[test]
fn header_carries_the_documented_keys() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("keys.drv");
    let history = TimeHistory::new(
        1.0 / 64.0,
        vec![
            Channel::new("Left vertical", "mm", vec![-2.0, 1.0, 0.5]),
            Channel::new("right", "°C", vec![4.0, 0.0, -1.0]),
        ],
    )
    .unwrap();
    let opts = WriteOptions { map: Some(vec![7, 3]), ..options(DataType::ShortInteger, 256, 8) };
    rpc3::write(&path, &history, &opts).unwrap();
    let (back, info) = rpc3::read_with_info(&path).unwrap();
    let get = |key: &str| {
        info.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str()).unwrap_or_else(|| panic!("{key}"))
    };
    assert_eq!(info.header[0].0, "FORMAT");
    assert_eq!(info.header[1].0, "NUM_HEADER_BLOCKS");
    assert_eq!(info.header[2].0, "NUM_PARAMS");
    let expected = [
        ("FORMAT", "BINARY_IEEE_LITTLE_END"),
        ("FILE_TYPE", "TIME_HISTORY"),
        ("TIME_TYPE", "DRIVE"),
        ("DATA_TYPE", "SHORT_INTEGER"),
        ("CHANNELS", "2"),
        ("DELTA_T", "1.5625E-02"),
        ("PTS_PER_FRAME", "256"),
        ("PTS_PER_GROUP", "2048"),
        ("FRAMES", "1"),
        ("SAMPLES", "3"),
        ("INT_FULL_SCALE", "32752"),
        ("BYPASS_FILTER", "0"),
        ("HALF_FRAMES", "0"),
        ("REPEATS", "1"),
        ("DESC.CHAN_1", "Left vertical"),
        ("UNITS.CHAN_2", "°C"),
        ("MAP.CHAN_1", "7"),
        ("MAP.CHAN_2", "3"),
        ("LOWER_LIMIT.CHAN_1", "-2.0E+00"),
        ("UPPER_LIMIT.CHAN_2", "4.0E+00"),
    ];
    for (key, value) in expected {
        assert_eq!(get(key), value, "{key}");
    }
    assert_eq!(get("SCALE.CHAN_1").parse::<f64>().unwrap(), 2.0 / 32752.0);
    assert_eq!(info.header.len().to_string(), get("NUM_PARAMS"));
    assert_eq!(info.header.len().div_ceil(4).to_string(), get("NUM_HEADER_BLOCKS"));
    assert_eq!((info.channels[0].map, info.channels[1].map), (Some(7), Some(3)));
    assert_eq!(info.channels[0].lower_limit, Some(-2.0));
    assert_eq!(back.channels[1].unit, "°C");
    // Values at full scale and at exact multiples of the scale come back exactly.
    assert_eq!(back.channels[0].data[0], -2.0);
    assert_eq!(back.channels[1].data, vec![4.0, 0.0, -1.0]);
    assert_eq!(TimeType::for_path(Path::new("x.RSP")), TimeType::Response);
}

#[test]
fn writer_rejects_bad_input_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.rsp");
    let good = noise(6, 10, &[1.0, 1.0]);
    let cases: Vec<(TimeHistory, WriteOptions, &str)> = vec![
        (
            TimeHistory { dt: 0.1, channels: vec![Channel::new("a", "", vec![1.0, f64::NAN])] },
            WriteOptions::default(),
            "'a' sample 1",
        ),
        (
            TimeHistory { dt: 0.1, channels: vec![Channel::new("a", "", vec![1.0]), Channel::new("b", "", vec![])] },
            WriteOptions::default(),
            "'b' has 0 samples",
        ),
        (TimeHistory { dt: 0.1, channels: vec![Channel::new("a", "", vec![])] }, WriteOptions::default(), "no samples"),
        (good.clone(), options(DataType::ShortInteger, 1000, 1), "powers of two"),
        (good.clone(), options(DataType::ShortInteger, 1024, 3), "powers of two"),
        (good.clone(), WriteOptions { map: Some(vec![1]), ..WriteOptions::default() }, "1 MAP entries for 2 channels"),
        (
            TimeHistory { dt: 0.1, channels: vec![Channel::new("n".repeat(96), "", vec![1.0])] },
            WriteOptions::default(),
            "DESC.CHAN_1",
        ),
    ];
    for (history, opts, needle) in cases {
        let message = rpc3::write(&path, &history, &opts).unwrap_err().to_string();
        assert!(message.contains(needle), "'{message}' lacks '{needle}'");
        assert!(message.contains("bad.rsp"), "'{message}' lacks the file name");
        assert!(!path.exists());
    }
}

fn field(raw: &[u8]) -> String {
    raw.iter().take_while(|&&b| b != 0).map(|&b| b as char).collect()
}
