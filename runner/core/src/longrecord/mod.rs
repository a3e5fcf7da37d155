//! Long records (10⁵–10⁶ samples per channel): the linear inverse C̃ applied to the whole record
//! with one long FFT per channel, or frame by frame with tapered frames cross-faded back together
//! ([`RecordOperator`]); the sysid strategy takes either.
//!
//! Measured (benches/longrecord.rs, 307,200 samples × 2 channels, two-actuator rig, on a shared
//! 2-core machine): one sysid update takes 44–61 ms with the whole-record FFT and 62–64 ms
//! frame by frame (8192-sample frames); building C̃ (153,601 per-bin SVDs) 0.24–0.29 s, fitting q
//! 0.3 s; the bench process peaks at 250 MiB. The whole-record FFT is the choice: it is as fast,
//! simpler, and exactly the circulant model the iteration assumes, while overlap-add
//! approximates it (relative step difference 2.5e-5–1e-4, tests/mimo_longrecord.rs). Overlap-add
//! stays for records that must stream or do not fit in memory.

mod operator;
mod overlap_add;

pub use operator::{LongRecordMethod, RecordOperator};
pub use overlap_add::OverlapAdd;
