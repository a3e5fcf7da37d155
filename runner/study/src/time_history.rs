//! A multi-channel record sampled at one fixed rate: the common currency of the drive-file
//! formats (CSV, RPC III), so a file read in one format can be written in another.

use crate::error::{Error, Result};

/// Channels sampled together at a fixed interval `dt`, all of the same length.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeHistory {
    /// Sample interval in seconds.
    pub dt: f64,
    pub channels: Vec<Channel>,
}

/// One named signal; `data[i]` is the value at `t = i * dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub name: String,
    /// Engineering unit as written in file headers (for example "mm" or "kN"); may be empty.
    pub unit: String,
    pub data: Vec<f64>,
}

impl Channel {
    pub fn new(name: impl Into<String>, unit: impl Into<String>, data: Vec<f64>) -> Channel {
        Channel { name: name.into(), unit: unit.into(), data }
    }
}

impl TimeHistory {
    /// Builds a time history and checks it (see [`TimeHistory::validate`]).
    pub fn new(dt: f64, channels: Vec<Channel>) -> Result<TimeHistory> {
        let history = TimeHistory { dt, channels };
        history.validate()?;
        Ok(history)
    }

    /// Number of samples per channel (0 without channels).
    pub fn len(&self) -> usize {
        self.channels.first().map_or(0, |c| c.data.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks what every file format needs: a positive finite `dt`, at least one channel,
    /// equal channel lengths and finite samples. Errors name the channel and sample.
    pub fn validate(&self) -> Result<()> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(Error::invalid(format!(
                "time history: sample interval dt = {} must be positive and finite",
                self.dt
            )));
        }
        let Some(first) = self.channels.first() else {
            return Err(Error::invalid("time history has no channels"));
        };
        for channel in &self.channels {
            if channel.data.len() != first.data.len() {
                return Err(Error::invalid(format!(
                    "time history: channel '{}' has {} samples but channel '{}' has {}",
                    channel.name,
                    channel.data.len(),
                    first.name,
                    first.data.len()
                )));
            }
            if let Some(i) = channel.data.iter().position(|x| !x.is_finite()) {
                return Err(Error::invalid(format!(
                    "time history: channel '{}' sample {i} is {}",
                    channel.name, channel.data[i]
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_offending_channel() {
        let ok =
            TimeHistory::new(0.5, vec![Channel::new("a", "m", vec![1.0, 2.0]), Channel::new("b", "N", vec![3.0, 4.0])]);
        assert_eq!(ok.unwrap().len(), 2);

        let uneven =
            TimeHistory::new(0.5, vec![Channel::new("a", "m", vec![1.0, 2.0]), Channel::new("b", "N", vec![3.0])]);
        assert!(uneven.unwrap_err().to_string().contains("'b' has 1 samples"));

        let nan = TimeHistory::new(0.5, vec![Channel::new("a", "m", vec![1.0, f64::NAN])]);
        assert!(nan.unwrap_err().to_string().contains("'a' sample 1"));

        assert!(TimeHistory::new(0.0, vec![Channel::new("a", "m", vec![1.0])]).is_err());
        assert!(TimeHistory::new(f64::INFINITY, vec![Channel::new("a", "m", vec![1.0])]).is_err());
        assert!(TimeHistory::new(0.1, vec![]).is_err());
    }
}
