//! Bad FRF requests get clear errors, not panics.

use crate::frf_support;

use frf_support::*;
use runner_core::frf::{FitConfig, FrfConfig, FrfMode, WelchConfig, fit_rational, measure, welch};
use runner_core::signal::{Band, RandomSpec, Window};

fn message(cfg: &FrfConfig) -> String {
    measure(&mut rig(0.0), cfg).expect_err("must be rejected").to_string()
}

#[test]
fn band_beyond_nyquist() {
    let msg = message(&FrfConfig { excitation: RandomSpec::white(0.1, 40.0, 0.1), ..FrfConfig::default() });
    assert!(msg.contains("beyond the Nyquist frequency 32 Hz"), "{msg}");
    let frf = measure(&mut rig(0.0), &FrfConfig { frames: 1, ..FrfConfig::default() }).unwrap();
    let fit = FitConfig { band: Some(Band { lo: 1.0, hi: 50.0 }), ..FitConfig::default() };
    assert!(fit_rational(&frf, &fit).unwrap_err().to_string().contains("Nyquist"));
}

#[test]
fn zero_frames() {
    let msg = message(&FrfConfig { frames: 0, ..FrfConfig::default() });
    assert!(msg.contains("frames must be at least 1"), "{msg}");
}

#[test]
fn record_shorter_than_one_frame() {
    let x = vec![0.5; 1000];
    let cfg = WelchConfig { frame_len: 2048, overlap: 0.5, window: Window::Hann };
    let msg = welch(&x, &x, FS, &cfg, None).unwrap_err().to_string();
    assert!(msg.contains("record of 1000 samples is shorter than one FRF frame of 2048 samples"), "{msg}");
}

#[test]
fn negative_rms_empty_band_and_bad_channels() {
    let msg = message(&FrfConfig { excitation: RandomSpec::white(0.1, 5.0, -0.1), ..FrfConfig::default() });
    assert!(msg.contains("rms must be positive"), "{msg}");
    let msg = message(&FrfConfig { excitation: RandomSpec::white(5.0, 1.0, 0.1), ..FrfConfig::default() });
    assert!(msg.contains("0 <= lo < hi"), "{msg}");
    // 64 samples at 64 Hz resolve 1 Hz: no bin between 0.1 and 0.5 Hz.
    let msg =
        message(&FrfConfig { frame_len: 64, excitation: RandomSpec::white(0.1, 0.5, 0.1), ..FrfConfig::default() });
    assert!(msg.contains("contains no DFT bin at resolution 1 Hz"), "{msg}");
    let msg = message(&FrfConfig { output: 3, ..FrfConfig::default() });
    assert!(msg.contains("response channel 3 does not exist"), "{msg}");
    let msg = message(&FrfConfig { input: 1, ..FrfConfig::default() });
    assert!(msg.contains("drive channel 1 does not exist"), "{msg}");
    let msg =
        message(&FrfConfig { mode: FrfMode::ContinuousRandom { overlap: 1.5, settle: 0 }, ..FrfConfig::default() });
    assert!(msg.contains("overlap"), "{msg}");
}
