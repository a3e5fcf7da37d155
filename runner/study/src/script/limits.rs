//! What one `runner run` may use, each settable on its command line (0 = no limit): script
//! operations between two API calls (the endless-loop guard) and in all, samples per record,
//! and the memory held in records the API made. The defaults never stop real rig work.

/// Script operations between two API calls: about a minute of pure script computation (rhai
/// does 15–50 million a second), ten times what 20 passes of a few operations per sample over a
/// 900 000-sample record take (about 90 million).
pub const DEFAULT_OPERATIONS: u64 = 1_000_000_000;
/// Samples per channel of one record: 2^24, 4.5 h at 1024 Hz, 128 MiB of f64.
pub const DEFAULT_SAMPLES: usize = 1 << 24;
/// Bytes of records a script holds at once.
pub const DEFAULT_MEMORY: usize = 4 << 30;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Operations since the last API call returned (`--max-operations`).
    pub operations: u64,
    /// Operations of one script file in all (`--max-total-operations`; none by default, so a long
    /// campaign is never cut short).
    pub total_operations: u64,
    /// Samples per channel of a record an API function makes or reads (`--max-samples`).
    pub samples: usize,
    /// Bytes of the records the script holds (`--max-memory`).
    pub memory: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { operations: DEFAULT_OPERATIONS, total_operations: 0, samples: DEFAULT_SAMPLES, memory: DEFAULT_MEMORY }
    }
}
