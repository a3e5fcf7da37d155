//! Long records (10⁵–10⁶ samples per channel): the sysid step on the whole record with one long
//! FFT per channel, or frame by frame with tapered frames cross-faded back together.
//!
//! Measured (benches/longrecord.rs, 307,200 samples × 2 channels): both take milliseconds and
//! tens of MB, so the whole-record FFT is the default — it is the exact circulant model the
//! iteration assumes, while overlap-add only approximates it (the frames' circular wrap-around;
//! see tests/mimo_longrecord.rs for the measured difference). Overlap-add stays available for
//! records that do not fit in memory or must stream.

mod overlap_add;
mod strategy;

pub use overlap_add::OverlapAdd;
pub use strategy::{LongRecordMethod, LongRecordSysid};
