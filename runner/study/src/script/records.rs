//! The records a script holds, counted: an API function checks the records it is about to make
//! against the per-record and memory limits before it allocates them, and every Signal it
//! returns carries its share of the count, given back when the script drops its last copy. So a
//! script may make any number of records over a campaign, but not hold more than the limit.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::types::Signal;
use crate::error::{Error, Result};
use runner_core::signal::Band;

const SAMPLE_BYTES: usize = std::mem::size_of::<f64>();

pub struct Records {
    /// Samples per channel of one record (0: no limit).
    max_samples: usize,
    /// Bytes of all records held (0: no limit).
    max_bytes: usize,
    held: AtomicUsize,
}

/// One record's bytes in the count while a Signal (or a copy of it) holds it.
#[derive(Debug)]
pub struct Held {
    records: Arc<Records>,
    bytes: usize,
}

impl Drop for Held {
    fn drop(&mut self) {
        self.records.held.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

impl std::fmt::Debug for Records {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Records({} held)", bytes(self.held()))
    }
}

impl Records {
    pub fn new(max_samples: usize, max_bytes: usize) -> Records {
        Records { max_samples, max_bytes, held: AtomicUsize::new(0) }
    }

    /// Bytes of the records held now.
    pub fn held(&self) -> usize {
        self.held.load(Ordering::Relaxed)
    }

    /// Refuses a record of `n` samples per channel beyond the per-record limit (also for what
    /// `function` only works on, such as FRF frames).
    pub fn check_samples(&self, function: &str, n: usize) -> Result<()> {
        if self.max_samples > 0 && n > self.max_samples {
            return Err(Error::invalid(format!(
                "{function}: {n} samples per channel is beyond the limit of {} samples per record (runner run \
                 --max-samples N raises it, 0 = no limit)",
                self.max_samples
            )));
        }
        Ok(())
    }

    /// Refuses `channels` records of `n` samples that would exceed either limit, before
    /// `function` allocates them.
    pub fn check(&self, function: &str, channels: usize, n: usize) -> Result<()> {
        self.check_samples(function, n)?;
        let wanted = n.saturating_mul(SAMPLE_BYTES).saturating_mul(channels);
        let total = self.held().saturating_add(wanted);
        if self.max_bytes > 0 && total > self.max_bytes {
            let what = if channels == 1 { "a record".to_owned() } else { format!("{channels} records") };
            return Err(Error::invalid(format!(
                "{function}: {what} of {n} samples ({}) would bring the records the script holds to {}, beyond the \
                 limit of {} (runner run --max-memory SIZE raises it, 0 = no limit; or let go of records no longer \
                 needed)",
                bytes(wanted),
                bytes(total),
                bytes(self.max_bytes)
            )));
        }
        Ok(())
    }

    /// A Signal of `data` counted as held until its last copy is dropped; made after a
    /// [`Records::check`] of its size.
    pub fn signal(self: &Arc<Self>, data: Vec<f64>, fs: f64, band: Option<Band>) -> Signal {
        let bytes = data.len() * SAMPLE_BYTES;
        self.held.fetch_add(bytes, Ordering::Relaxed);
        Signal::new(data, fs, band, Held { records: self.clone(), bytes })
    }
}

/// A byte count for messages: `4 GiB`, `7.6 MiB`, `512 bytes`.
fn bytes(n: usize) -> String {
    const UNITS: [(&str, usize); 3] = [("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)];
    match UNITS.iter().find(|(_, size)| n >= *size) {
        Some((unit, size)) if n.is_multiple_of(*size) => format!("{} {unit}", n / size),
        Some((unit, size)) => format!("{:.1} {unit}", n as f64 / *size as f64),
        None => format!("{n} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_read_in_binary_units() {
        assert_eq!(bytes(4 << 30), "4 GiB");
        assert_eq!(bytes(128 << 20), "128 MiB");
        assert_eq!(bytes(8_000_000), "7.6 MiB");
        assert_eq!(bytes(512), "512 bytes");
    }

    #[test]
    fn records_count_while_held_and_are_refused_beyond_the_limits() {
        let records = Arc::new(Records::new(1000, 8 * 2500));
        let e = records.check("sine", 1, 1001).unwrap_err().to_string();
        assert!(e.contains("sine: 1001 samples per channel is beyond the limit of 1000 samples per record"), "{e}");
        assert!(e.contains("--max-samples"), "{e}");
        let a = records.signal(vec![0.0; 1000], 64.0, None);
        let copy = a.clone();
        let b = records.signal(vec![0.0; 1000], 64.0, None);
        assert_eq!(records.held(), 16_000);
        let e = records.check("band_noise", 2, 1000).unwrap_err().to_string();
        assert!(e.contains("band_noise: 2 records of 1000 samples (15.6 KiB) would bring"), "{e}");
        assert!(e.contains("to 31.2 KiB, beyond the limit of 19.5 KiB (runner run --max-memory"), "{e}");
        records.check("band_noise", 1, 500).unwrap();
        drop(a);
        assert_eq!(records.held(), 16_000, "a copy still holds the record");
        drop((copy, b));
        assert_eq!(records.held(), 0);
        // Sizes that overflow are refused, not wrapped.
        let unlimited_samples = Records::new(0, 1 << 30);
        assert!(unlimited_samples.check("sine", usize::MAX, usize::MAX).is_err());
        Records::new(0, 0).check("sine", 4, 1 << 40).unwrap();
    }
}
