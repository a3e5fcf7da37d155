//! Reading an RPC III time-history file into a [`TimeHistory`], checking every header value
//! against the file before touching the data, so hostile files give errors, not panics.

use std::path::Path;

use super::header::{Header, format_error};
use super::layout::Layout;
use super::sample::{self, ByteOrder, DataType};
use crate::error::{Error, Result};
use crate::time_history::{Channel, TimeHistory};

/// What the header said beyond the samples themselves.
#[derive(Clone, Debug, PartialEq)]
pub struct FileInfo {
    pub data_type: DataType,
    pub byte_order: ByteOrder,
    /// TIME_TYPE as written (DRIVE, RESPONSE, MULT_DRIVE, MULT_RESP, ...), if present.
    pub time_type: Option<String>,
    pub pts_per_frame: usize,
    pub pts_per_group: usize,
    pub frames: usize,
    pub int_full_scale: Option<i64>,
    /// HALF_FRAMES = 1: the file carries half frames at both ends; they are returned as data.
    pub half_frames: bool,
    pub repeats: Option<usize>,
    pub channels: Vec<ChannelInfo>,
    /// Every header record in file order, for keys this module does not interpret.
    pub header: Vec<(String, String)>,
}

/// Per-channel header values.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    /// SCALE.CHAN_n: engineering units per count for 16-bit data.
    pub scale: f64,
    /// MAP.CHAN_n: the physical channel this logical channel is mapped to.
    /// This and the limits are `None` when absent or unreadable (they do not affect the data).
    pub map: Option<i64>,
    pub lower_limit: Option<f64>,
    pub upper_limit: Option<f64>,
}

/// Reads the time history in an RPC III file.
pub fn read(path: impl AsRef<Path>) -> Result<TimeHistory> {
    read_with_info(path).map(|(history, _)| history)
}

/// Reads the time history and the header values that describe it.
pub fn read_with_info(path: impl AsRef<Path>) -> Result<(TimeHistory, FileInfo)> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    decode(path, &bytes)
}

/// The header values that decide how the data section is decoded.
struct Description {
    byte_order: ByteOrder,
    data_type: DataType,
    dt: f64,
    layout: Layout,
    /// Points per channel to return: SAMPLES if present, else FRAMES × PTS_PER_FRAME.
    samples: usize,
}

fn describe(header: &Header) -> Result<Description> {
    let format = header.text("FORMAT")?;
    let byte_order = match ByteOrder::from_header_name(format) {
        Some(order) => order,
        None if format == "ASCII" => return Err(header.key_error("FORMAT", "ASCII data is not supported, only binary")),
        None => {
            return Err(header.key_error(
                "FORMAT",
                "unknown format; expected BINARY, BINARY_IEEE_LITTLE_END or BINARY_IEEE_BIG_END",
            ));
        }
    };
    if header.opt_text("FILE_TYPE").is_some_and(|t| t != "TIME_HISTORY") {
        return Err(header.key_error("FILE_TYPE", "only TIME_HISTORY files (drive, response, ...) can be read"));
    }
    let data_type = match header.opt_text("DATA_TYPE") {
        None => DataType::ShortInteger, // the documented default
        Some(name) => DataType::from_header_name(name).ok_or_else(|| {
            header.key_error("DATA_TYPE", "unknown data type; expected SHORT_INTEGER or FLOATING_POINT")
        })?,
    };
    let channels = header.usize("CHANNELS")?;
    if channels == 0 {
        return Err(header.key_error("CHANNELS", "must be at least 1"));
    }
    check_channel_keys(header, channels)?;
    let dt = header.f64("DELTA_T")?;
    if dt <= 0.0 {
        return Err(header.key_error("DELTA_T", "the sample interval must be positive"));
    }
    let pts_per_frame = header.usize("PTS_PER_FRAME")?;
    if pts_per_frame == 0 {
        return Err(header.key_error("PTS_PER_FRAME", "must be at least 1"));
    }
    let pts_per_group = header.usize("PTS_PER_GROUP")?;
    if pts_per_group == 0 || pts_per_group % pts_per_frame != 0 {
        return Err(header
            .key_error("PTS_PER_GROUP", &format!("must be a positive multiple of PTS_PER_FRAME = {pts_per_frame}")));
    }
    let frames = header.usize("FRAMES")?;
    let layout = Layout { channels, pts_per_frame, pts_per_group, frames };
    let frame_points =
        layout.frame_points().ok_or_else(|| header.key_error("FRAMES", "FRAMES × PTS_PER_FRAME overflows"))?;
    let samples = match header.opt_usize("SAMPLES")? {
        Some(n) if n > frame_points => {
            return Err(header.key_error("SAMPLES", &format!("exceeds FRAMES × PTS_PER_FRAME = {frame_points}")));
        }
        Some(n) => n,
        None => frame_points,
    };
    Ok(Description { byte_order, data_type, dt, layout, samples })
}

fn decode(path: &Path, bytes: &[u8]) -> Result<(TimeHistory, FileInfo)> {
    let header = Header::parse(path, bytes)?;
    let Description { byte_order, data_type, dt, layout, samples } = describe(&header)?;
    check_data_size(path, &header, &layout, data_type, bytes.len())?;

    let data = &bytes[header.size..];
    let size = data_type.bytes();
    let mut history = TimeHistory { dt, channels: Vec::with_capacity(layout.channels) };
    let mut infos = Vec::with_capacity(layout.channels);
    for c in 0..layout.channels {
        let n = c + 1;
        let scale = match data_type {
            DataType::ShortInteger => header.f64(&format!("SCALE.CHAN_{n}"))?,
            // Float data is in engineering units; a SCALE there is informational.
            DataType::FloatingPoint => lenient(header.opt_f64(&format!("SCALE.CHAN_{n}"))).unwrap_or(1.0),
        };
        let applied_scale = if data_type == DataType::ShortInteger { scale } else { 1.0 };
        let name = header.opt_text(&format!("DESC.CHAN_{n}")).map_or_else(|| format!("CHAN_{n}"), unquote);
        let mut values = Vec::with_capacity(samples);
        for p in 0..samples {
            let at = layout.index(c, p) * size;
            let value = sample::decode(&data[at..at + size], data_type, byte_order) * applied_scale;
            // Floats can hold NaN or infinity (and a huge SCALE can overflow); a time history never does.
            if !value.is_finite() {
                return Err(format_error(
                    path,
                    format!("channel {n} ('{name}') sample {p} at offset {} is {value}", header.size + at),
                ));
            }
            values.push(value);
        }
        let unit = header.opt_text(&format!("UNITS.CHAN_{n}")).unwrap_or_default().to_string();
        history.channels.push(Channel { name, unit, data: values });
        infos.push(ChannelInfo {
            scale,
            map: lenient(header.opt_i64(&format!("MAP.CHAN_{n}"))),
            lower_limit: lenient(header.opt_f64(&format!("LOWER_LIMIT.CHAN_{n}"))),
            upper_limit: lenient(header.opt_f64(&format!("UPPER_LIMIT.CHAN_{n}"))),
        });
    }
    let info = FileInfo {
        data_type,
        byte_order,
        time_type: header.opt_text("TIME_TYPE").map(str::to_string),
        pts_per_frame: layout.pts_per_frame,
        pts_per_group: layout.pts_per_group,
        frames: layout.frames,
        int_full_scale: lenient(header.opt_i64("INT_FULL_SCALE")),
        half_frames: lenient(header.opt_usize("HALF_FRAMES")).is_some_and(|h| h != 0),
        repeats: lenient(header.opt_usize("REPEATS")),
        channels: infos,
        header: header.pairs(),
    };
    Ok((history, info))
}

/// Keys that do not change how the data decode (limits, map, repeats, ...) are reported
/// when readable and otherwise ignored: a vendor's odd "N/A" must not lock the data away.
fn lenient<T>(value: Result<Option<T>>) -> Option<T> {
    value.ok().flatten()
}

/// Per-channel keys must not name channels beyond CHANNELS: that is a header that
/// disagrees with itself, and reading on would silently drop channels.
fn check_channel_keys(header: &Header, channels: usize) -> Result<()> {
    for key in header.keys() {
        // PART.CHAN_n numbers partitions, not channels.
        let Some((_, number)) = key.rsplit_once(".CHAN_").filter(|(stem, _)| *stem != "PART") else { continue };
        match number.parse::<usize>() {
            Ok(n) if (1..=channels).contains(&n) => {}
            _ => {
                return Err(header.key_error(
                    "CHANNELS",
                    &format!("channels mismatch: the header also has key {key}, outside channels 1..={channels}"),
                ));
            }
        }
    }
    Ok(())
}

/// The data section must hold every group the header describes. A shortfall is a truncated
/// file; a surplus of a whole group or more means CHANNELS or the layout is wrong.
fn check_data_size(path: &Path, header: &Header, layout: &Layout, data_type: DataType, file_len: usize) -> Result<()> {
    let size = data_type.bytes();
    let describe = || {
        format!(
            "CHANNELS = {}, FRAMES = {}, PTS_PER_FRAME = {}, PTS_PER_GROUP = {}, {} ({} bytes per point)",
            layout.channels,
            layout.frames,
            layout.pts_per_frame,
            layout.pts_per_group,
            data_type.header_name(),
            size
        )
    };
    let (Some(needed), Some(group)) = (layout.data_bytes(size), layout.group_bytes(size)) else {
        return Err(format_error(path, format!("bad header: data size overflows ({})", describe())));
    };
    let available = file_len - header.size;
    if available < needed {
        return Err(format_error(
            path,
            format!(
                "truncated data: {} need {needed} bytes of data from offset {}, the file has {available} (ends at offset {file_len})",
                describe(),
                header.size
            ),
        ));
    }
    if available - needed >= group {
        return Err(format_error(
            path,
            format!(
                "{} bytes after the data end at offset {}; more than a whole group, so the header ({}) does not describe this file",
                available - needed,
                header.size + needed,
                describe()
            ),
        ));
    }
    Ok(())
}

/// Multi-word descriptions are conventionally written in double quotes.
fn unquote(text: &str) -> String {
    text.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(text).to_string()
}
