//! Turning a channel's f64 samples into stored values, and measuring what that costs.
//!
//! For 16-bit data the scale is chosen from the channel's peak so that the peak maps to
//! INT_FULL_SCALE counts: the finest resolution that cannot clip. Every reader decodes
//! integer × SCALE, so the error is at most SCALE/2 per sample.

use super::sample::{DataType, Stored};

/// Largest count written; the RPC III convention (2¹⁵ − 16) leaves headroom below i16::MAX.
pub const INT_FULL_SCALE: i16 = 32752;

/// Maps samples to stored values for one channel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quantiser {
    data_type: DataType,
    /// Engineering units per count (SCALE.CHAN_n); 1 for floats.
    pub scale: f64,
}

impl Quantiser {
    /// The quantiser for a channel whose largest magnitude is `peak`.
    pub fn for_peak(data_type: DataType, peak: f64) -> Quantiser {
        let scale = match data_type {
            DataType::ShortInteger => peak / f64::from(INT_FULL_SCALE),
            DataType::FloatingPoint => 1.0,
        };
        // An all-zero (or subnormally small) channel has no meaningful scale; 1 stores zeros.
        let scale = if scale.is_normal() { scale } else { 1.0 };
        Quantiser { data_type, scale }
    }

    pub fn store(&self, x: f64) -> Stored {
        match self.data_type {
            DataType::ShortInteger => {
                let full = f64::from(INT_FULL_SCALE);
                Stored::Integer((x / self.scale).round().clamp(-full, full) as i16)
            }
            DataType::FloatingPoint => Stored::Float(x as f32),
        }
    }

    /// The value a reader gets back for a stored value.
    pub fn decoded(&self, stored: Stored) -> f64 {
        match stored {
            Stored::Integer(q) => f64::from(q) * self.scale,
            Stored::Float(x) => f64::from(x),
        }
    }
}

/// Running max-abs and rms of (decoded − original).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ErrorStats {
    max_abs: f64,
    sum_sq: f64,
    count: usize,
}

impl ErrorStats {
    pub fn add(&mut self, error: f64) {
        self.max_abs = self.max_abs.max(error.abs());
        self.sum_sq += error * error;
        self.count += 1;
    }

    pub fn max_abs(&self) -> f64 {
        self.max_abs
    }

    pub fn rms(&self) -> f64 {
        if self.count == 0 { 0.0 } else { (self.sum_sq / self.count as f64).sqrt() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_maps_to_full_scale_and_error_is_half_a_count() {
        let q = Quantiser::for_peak(DataType::ShortInteger, 2.0);
        assert_eq!(q.scale, 2.0 / 32752.0);
        assert!(matches!(q.store(2.0), Stored::Integer(32752)));
        assert!(matches!(q.store(-2.0), Stored::Integer(-32752)));
        assert!(matches!(q.store(0.0), Stored::Integer(0)));
        // A value half-way between counts 1 and 2 rounds away from zero.
        assert!(matches!(q.store(1.5 * q.scale), Stored::Integer(2)));
        for i in 0..1000 {
            let x = -2.0 + 4.0 * f64::from(i) / 999.0;
            let err = q.decoded(q.store(x)) - x;
            assert!(err.abs() <= q.scale / 2.0 * (1.0 + 1e-12), "x = {x}, err = {err}");
        }
    }

    #[test]
    fn zero_channel_and_floats() {
        let zero = Quantiser::for_peak(DataType::ShortInteger, 0.0);
        assert_eq!(zero.scale, 1.0);
        assert!(matches!(zero.store(0.0), Stored::Integer(0)));
        let float = Quantiser::for_peak(DataType::FloatingPoint, 5.0);
        assert_eq!(float.decoded(float.store(0.1)), f64::from(0.1f32));
    }

    #[test]
    fn stats_of_known_errors() {
        let mut stats = ErrorStats::default();
        for e in [3.0, -4.0] {
            stats.add(e);
        }
        assert_eq!(stats.max_abs(), 4.0);
        assert_eq!(stats.rms(), (12.5f64).sqrt());
        assert_eq!(ErrorStats::default().rms(), 0.0);
    }
}
