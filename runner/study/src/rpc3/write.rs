//! Writing a [`TimeHistory`] as an RPC III time-history file, and reporting what storing it
//! cost (the quantisation error of 16-bit data, the rounding of 32-bit floats).

use std::path::Path;

use super::header::{self, format_real};
use super::layout::Layout;
use super::quantise::{ErrorStats, INT_FULL_SCALE, Quantiser};
use super::sample::{self, ByteOrder, DataType};
use crate::error::{Error, Result};
use crate::fs_util::write_atomic;
use crate::time_history::TimeHistory;

/// TIME_TYPE: what the time history is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeType {
    Drive,
    Response,
    MultDrive,
    MultResp,
}

impl TimeType {
    pub fn header_name(self) -> &'static str {
        match self {
            TimeType::Drive => "DRIVE",
            TimeType::Response => "RESPONSE",
            TimeType::MultDrive => "MULT_DRIVE",
            TimeType::MultResp => "MULT_RESP",
        }
    }

    /// DRIVE for a `.drv` file, RESPONSE otherwise (`.rsp`, `.tim`, ...).
    pub fn for_path(path: &Path) -> TimeType {
        match path.extension().and_then(|e| e.to_str()) {
            Some(ext) if ext.eq_ignore_ascii_case("drv") => TimeType::Drive,
            _ => TimeType::Response,
        }
    }
}

/// How to lay out and encode the file.
#[derive(Clone, Debug, PartialEq)]
pub struct WriteOptions {
    pub data_type: DataType,
    pub byte_order: ByteOrder,
    /// PTS_PER_FRAME: a power of two.
    pub pts_per_frame: usize,
    /// PTS_PER_GROUP / PTS_PER_FRAME: a power of two.
    pub frames_per_group: usize,
    /// TIME_TYPE; `None` chooses from the file extension ([`TimeType::for_path`]).
    pub time_type: Option<TimeType>,
    /// MAP.CHAN_n, one per channel; `None` maps channel n to n.
    pub map: Option<Vec<i64>>,
}

impl Default for WriteOptions {
    /// 16-bit little-endian data, which every RPC III program reads; 1024-point frames,
    /// two per group (PTS_PER_GROUP = 2048, the smallest group the format documents).
    fn default() -> WriteOptions {
        WriteOptions {
            data_type: DataType::ShortInteger,
            byte_order: ByteOrder::Little,
            pts_per_frame: 1024,
            frames_per_group: 2,
            time_type: None,
            map: None,
        }
    }
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct WriteReport {
    pub frames: usize,
    pub groups: usize,
    /// Points per channel added after the data to fill the last group.
    pub padded_points: usize,
    pub bytes: usize,
    pub channels: Vec<ChannelReport>,
}

/// The storage error of one channel: (value any reader decodes) − (value given).
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelReport {
    pub name: String,
    /// SCALE.CHAN_n written (engineering units per count; 1 for floats).
    pub scale: f64,
    /// Largest magnitude in the channel, which set the 16-bit scale.
    pub peak: f64,
    pub max_abs_error: f64,
    pub rms_error: f64,
}

/// Writes `history` to `path` as an RPC III time-history file. The file is replaced
/// atomically, and only once the whole file could be encoded: a rig never loads a torn drive.
pub fn write(path: impl AsRef<Path>, history: &TimeHistory, options: &WriteOptions) -> Result<WriteReport> {
    let path = path.as_ref();
    let (bytes, report) = encode(path, history, options)?;
    write_atomic(path, &bytes)?;
    Ok(report)
}

/// The bytes [`write`] would write, and its report; `path` chooses the TIME_TYPE (by extension,
/// unless the options give it) and names errors.
pub fn encode(path: &Path, history: &TimeHistory, options: &WriteOptions) -> Result<(Vec<u8>, WriteReport)> {
    let invalid = |msg: String| Error::invalid(format!("writing {}: {msg}", path.display()));
    history.validate().map_err(|e| invalid(e.to_string()))?;
    if history.is_empty() {
        return Err(invalid("the time history has no samples".into()));
    }
    let ppf = options.pts_per_frame;
    let fpg = options.frames_per_group;
    if !ppf.is_power_of_two() || !fpg.is_power_of_two() || ppf.checked_mul(fpg).is_none() {
        return Err(invalid(format!("pts_per_frame = {ppf} and frames_per_group = {fpg} must be powers of two")));
    }
    let channels = history.channels.len();
    let map = match &options.map {
        Some(map) if map.len() != channels => {
            return Err(invalid(format!("{} MAP entries for {channels} channels", map.len())));
        }
        Some(map) => map.clone(),
        None => (1..=channels as i64).collect(),
    };
    let samples = history.len();
    let layout = Layout::for_samples(channels, ppf, ppf * fpg, samples);
    let size = options.data_type.bytes();
    let (Some(data_bytes), Some(stored_points)) = (layout.data_bytes(size), layout.stored_points()) else {
        return Err(invalid(format!("{samples} samples × {channels} channels is too large")));
    };
    let time_type = options.time_type.unwrap_or_else(|| TimeType::for_path(path));

    let peaks: Vec<f64> =
        history.channels.iter().map(|c| c.data.iter().fold(0.0, |m: f64, x| m.max(x.abs()))).collect();
    // format_real round-trips exactly, so readers decode with the very scale used here.
    let quantisers: Vec<Quantiser> = peaks.iter().map(|&peak| Quantiser::for_peak(options.data_type, peak)).collect();

    let mut records: Vec<(String, String)> = [
        ("FILE_TYPE", "TIME_HISTORY".to_string()),
        ("TIME_TYPE", time_type.header_name().to_string()),
        ("DATA_TYPE", options.data_type.header_name().to_string()),
        ("CHANNELS", channels.to_string()),
        ("DELTA_T", format_real(history.dt)),
        ("PTS_PER_FRAME", ppf.to_string()),
        ("PTS_PER_GROUP", layout.pts_per_group.to_string()),
        ("FRAMES", layout.frames.to_string()),
        ("SAMPLES", samples.to_string()),
        ("INT_FULL_SCALE", INT_FULL_SCALE.to_string()),
        ("BYPASS_FILTER", "0".to_string()),
        ("HALF_FRAMES", "0".to_string()),
        ("REPEATS", "1".to_string()),
        ("OPERATION", format!("runner {}", env!("CARGO_PKG_VERSION"))),
        ("PARTITIONS", "1".to_string()),
        ("PART.CHAN_1", "1".to_string()),
        ("PART.NCHAN_1", channels.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    for (c, (channel, q)) in history.channels.iter().zip(&quantisers).enumerate() {
        let n = c + 1;
        let (lo, hi) =
            channel.data.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        for (key, value) in [
            ("DESC", channel.name.clone()),
            ("UNITS", channel.unit.clone()),
            ("SCALE", format_real(q.scale)),
            ("LOWER_LIMIT", format_real(lo)),
            ("UPPER_LIMIT", format_real(hi)),
            ("MAP", map[c].to_string()),
        ] {
            records.push((format!("{key}.CHAN_{n}"), value));
        }
    }
    let mut bytes = header::encode(path, options.byte_order.header_name(), &records)?;
    let header_size = bytes.len();
    bytes.resize(header_size + data_bytes, 0);
    let data = &mut bytes[header_size..];

    let mut reports = Vec::with_capacity(channels);
    for (c, (channel, q)) in history.channels.iter().zip(&quantisers).enumerate() {
        let mut stats = ErrorStats::default();
        let last = *channel.data.last().expect("non-empty, checked above");
        for p in 0..stored_points {
            let x = channel.data.get(p).copied().unwrap_or(last);
            let stored = q.store(x);
            if p < samples {
                stats.add(q.decoded(stored) - x);
            }
            let at = layout.index(c, p) * size;
            sample::encode(stored, options.byte_order, &mut data[at..at + size]);
        }
        reports.push(ChannelReport {
            name: channel.name.clone(),
            scale: q.scale,
            peak: peaks[c],
            max_abs_error: stats.max_abs(),
            rms_error: stats.rms(),
        });
    }
    let report = WriteReport {
        frames: layout.frames,
        groups: layout.groups(),
        padded_points: stored_points - samples,
        bytes: bytes.len(),
        channels: reports,
    };
    Ok((bytes, report))
}
