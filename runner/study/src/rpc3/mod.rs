//! RPC III (MTS) time-history files: drive (`.drv`), response (`.rsp`) and other
//! time histories, read and written so drives can go to and come from rig controllers.
//!
//! The format, as documented by MTS and as read by the independent `rpc3-file` package:
//! - a header of 512-byte blocks, each four 128-byte records of a NUL-padded 32-byte key and
//!   96-byte value; FORMAT, NUM_HEADER_BLOCKS and NUM_PARAMS come first, in that order;
//! - then the data: frames of PTS_PER_FRAME points, gathered into groups of PTS_PER_GROUP
//!   points; group after group, and inside a group channel after channel (demultiplexed);
//! - samples as 16-bit integers scaled per channel by SCALE.CHAN_n ([`DataType::ShortInteger`])
//!   or as 32-bit floats ([`DataType::FloatingPoint`]), in the byte order FORMAT names.
//!
//! [`read()`] and [`write()`] are the entry points; [`write()`] returns a [`WriteReport`] with each
//! channel's storage (quantisation) error, max abs and rms.
//!
//! Conventions this module fixes, where the format leaves a choice:
//! - The last group is padded with each channel's last value (a rig playing the pad holds
//!   still rather than stepping to zero), and the true length goes in SAMPLES, a key
//!   `rpc3-file` honours. Files without SAMPLES read back as FRAMES × PTS_PER_FRAME points.
//! - 16-bit values decode as integer × SCALE.CHAN_n; INT_FULL_SCALE (32752) is the largest
//!   count written. Float data is in engineering units; its SCALE is written as 1 and not
//!   applied on reading, as `rpc3-file` does.
//! - No DATE key is written, so the same drive gives byte-identical files.

mod header;
mod layout;
mod quantise;
mod read;
mod sample;
mod write;

pub use quantise::INT_FULL_SCALE;
pub use read::{ChannelInfo, FileInfo, read, read_with_info};
pub use sample::{ByteOrder, DataType};
pub use write::{ChannelReport, TimeType, WriteOptions, WriteReport, encode, write};
