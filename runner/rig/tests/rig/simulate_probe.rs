//! The simulation service on the C probe FMU, whose outputs have closed forms:
//! echo_i = gain·x_i (alignment), integral_i = exact integral of the held drive (hold type).

use crate::support;

use std::f64::consts::PI;

use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::System;
use runner_rig::Error;
use runner_rig::simulate::FmuSystem;
use support::{Xml, probe_fmu, probe_rig};

const FS: f64 = 64.0;
const N: usize = 64;

fn sine(cycles: f64, phase: f64) -> Vec<f64> {
    (0..N).map(|i| (2.0 * PI * cycles * i as f64 / N as f64 + phase).sin()).collect()
}

fn system(xml: &Xml, extra: &str, defines: &[&str]) -> (tempfile::TempDir, FmuSystem) {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", xml, defines);
    let rig = probe_rig(dir.path(), "probe.fmu", &["echo", "integral", "steps"], extra);
    let sys = FmuSystem::from_rig_file(&rig).unwrap();
    (dir, sys)
}

fn close(a: &[f64], b: &[f64], tol: f64) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "sample {i}: {x} vs {y}");
    }
}

#[test]
fn first_order_hold_aligns_samples_and_sets_start_values() {
    let (_dir, mut sys) = system(&Xml::default(), "parameters: { gain: 2.5 }\n", &[]);
    assert_eq!(sys.hold(), AppliedHold::FirstOrder);
    assert_eq!((sys.n_inputs(), sys.n_outputs(), sys.sample_rate()), (1, 3, FS));
    let x = sine(3.0, 0.4);
    let out = sys.play(std::slice::from_ref(&x), RunMode::Transient).unwrap();
    let echo: Vec<f64> = x.iter().map(|v| 2.5 * v).collect();
    close(&out[0], &echo, 1e-15);
    // trapezoid rule of the linear-in-step drive
    let h = 1.0 / FS;
    let mut acc = 0.0;
    for i in 0..N {
        assert!((out[1][i] - acc).abs() < 1e-13, "integral at {i}: {} vs {acc}", out[1][i]);
        acc += 2.5 * h * 0.5 * (x[i] + x[(i + 1) % N]);
    }
    close(&out[2], &(0..N).map(|i| i as f64).collect::<Vec<_>>(), 0.0);
}

#[test]
fn instance_is_reset_and_reused_between_runs() {
    let (_dir, mut sys) = system(&Xml::default(), "", &[]);
    let a = sine(2.0, 0.0);
    let b = sine(5.0, 1.0);
    let first = sys.play(std::slice::from_ref(&a), RunMode::Transient).unwrap();
    let _ = sys.play(&[b], RunMode::Transient).unwrap();
    let again = sys.play(&[a], RunMode::Transient).unwrap();
    assert_eq!(first, again, "a reset instance reproduces the first run bit for bit");
    assert_eq!(again[2][0], 0.0, "step counter restarted");
}

#[test]
fn periodic_mode_discards_lead_in_periods() {
    let (_dir, mut sys) = system(&Xml::default(), "", &[]);
    let x = sine(1.0, 0.3);
    let out = sys.play(std::slice::from_ref(&x), RunMode::Periodic { lead_in: 2 }).unwrap();
    close(&out[0], &x, 0.0);
    close(&out[2], &(0..N).map(|i| (2 * N + i) as f64).collect::<Vec<_>>(), 0.0);
    // the trapezoid sum over a whole period of a zero-mean bin sine is zero: steady state = transient
    let transient = sys.play(&[x], RunMode::Transient).unwrap();
    close(&out[1], &transient[1], 1e-13);
}

#[test]
fn explicit_zero_order_hold_is_the_rectangle_rule() {
    let (_dir, mut sys) = system(&Xml::default(), "hold: zoh\n", &[]);
    assert_eq!(sys.hold(), AppliedHold::ZeroOrder);
    let x = sine(3.0, 0.4);
    let out = sys.play(std::slice::from_ref(&x), RunMode::Transient).unwrap();
    let mut acc = 0.0;
    for i in 0..N {
        assert!((out[1][i] - acc).abs() < 1e-13, "integral at {i}");
        acc += x[i] / FS;
    }
}

#[test]
fn non_interpolating_fmu_gets_half_sample_compensation() {
    let xml = Xml { can_interpolate: false, ..Xml::default() };
    let (_dir, mut sys) = system(&xml, "", &[]);
    assert_eq!(sys.hold(), AppliedHold::ZeroOrderCompensated);
    let x = sine(3.0, 0.4);
    let midpoint: Vec<f64> = (0..N).map(|i| (2.0 * PI * 3.0 * (i as f64 + 0.5) / N as f64 + 0.4).sin()).collect();
    // the FMU is sent x(t_i + h/2): the held value is the drive at the middle of the step. A
    // periodic record is shifted exactly (FFT); a transient one by 8-point Lagrange interpolation,
    // which assumes nothing past the record's ends.
    let periodic = sys.play(std::slice::from_ref(&x), RunMode::Periodic { lead_in: 1 }).unwrap();
    close(&periodic[0], &midpoint, 1e-12);
    let out = sys.play(&[x], RunMode::Transient).unwrap();
    close(&out[0], &midpoint, 2e-5);
    // so the rectangle sum is the midpoint rule: for a sine each step contributes
    // h·sin(ω(t_j + h/2) + φ) = r · (exact step integral), r = (ωh/2)/sin(ωh/2), with no lag
    let w = 2.0 * PI * 3.0;
    let r = (w / FS / 2.0) / (w / FS / 2.0).sin();
    for (i, got) in out[1].iter().enumerate() {
        let t = i as f64 / FS;
        let exact = (0.4f64.cos() - (w * t + 0.4).cos()) / w;
        assert!((got - r * exact).abs() < 2e-6, "sample {i}: {got} vs {}", r * exact);
    }
}

#[test]
fn foh_on_a_non_interpolating_fmu_is_a_config_error() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml { can_interpolate: false, ..Xml::default() }, &[]);
    let rig = probe_rig(dir.path(), "probe.fmu", &["echo"], "hold: foh\n");
    let err = FmuSystem::from_rig_file(&rig).err().unwrap();
    assert!(matches!(err, Error::Config { .. }), "{err}");
    assert!(err.to_string().contains("canInterpolateInputs"), "{err}");
}

#[test]
fn fmi2_error_at_step_k_names_fmu_function_and_time() {
    let (_dir, mut sys) = system(&Xml::default(), "parameters: { error_step: 5 }\n", &[]);
    let err = sys.play(&[sine(1.0, 0.0)], RunMode::Transient).unwrap_err();
    let Error::Fmu { fmu, function, time, message } = &err else { panic!("expected an FMU error, got {err}") };
    assert_eq!((fmu.as_str(), function.as_str(), *time), ("probe.fmu", "fmi2DoStep", 5.0 / FS));
    assert!(message.contains("fmi2Error") && message.contains("injected failure at step 5"), "{message}");
    // the instance recovers with a reset on the next run (error_step is a start value each run)
    assert!(sys.play(&[sine(1.0, 0.0)], RunMode::Transient).is_err());
}

/// The probe logs "instantiated probe" (fmi2OK) at instantiation; a failure that logs nothing
/// must not quote that unrelated line as if it explained the failure.
#[test]
fn a_silent_discard_quotes_nothing_from_earlier_calls() {
    let (_dir, mut sys) = system(
        &Xml::default(),
        "parameters: { error_step: 4 }\n",
        &["PROBE_FAIL_STATUS=fmi2Discard", "PROBE_SILENT_FAILURE"],
    );
    let err = sys.play(&[sine(1.0, 0.0)], RunMode::Transient).unwrap_err();
    let Error::Fmu { function, message, .. } = &err else { panic!("expected an FMU error, got {err}") };
    assert_eq!(function, "fmi2DoStep", "{err}");
    assert!(message.contains("returned fmi2Discard"), "{message}");
    assert!(!message.contains("instantiated") && !message.contains("FMU log"), "{message}");
}

#[test]
fn after_fmi2_fatal_the_instance_is_replaced_not_reset() {
    let (_dir, mut sys) = system(&Xml::default(), "parameters: { error_step: 3 }\n", &["PROBE_FAIL_STATUS=fmi2Fatal"]);
    for _ in 0..2 {
        let err = sys.play(&[sine(1.0, 0.0)], RunMode::Transient).unwrap_err();
        let Error::Fmu { function, message, .. } = &err else { panic!("{err}") };
        // The dead instance is freed and replaced: a fresh instance fails at the same step again.
        // Any other call on it (fmi2Reset, or fmi2Terminate when it is freed) makes the probe
        // refuse the next fmi2Instantiate, so the second run would fail there instead.
        assert_eq!(function, "fmi2DoStep", "{err}");
        assert!(message.contains("returned fmi2Fatal"), "{message}");
    }
}

#[test]
fn nan_output_stops_the_run() {
    let (_dir, mut sys) = system(&Xml::default(), "parameters: { nan_step: 7 }\n", &[]);
    let err = sys.play(&[sine(1.0, 0.0)], RunMode::Transient).unwrap_err();
    let text = err.to_string();
    for part in ["probe.fmu", "fmi2GetReal", "t = 0.109375 s", "response channel 'echo'", "NaN"] {
        assert!(text.contains(part), "{text} lacks {part}");
    }
}

#[test]
fn drive_limits_clip_and_report() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let rig = dir.path().join("limits.yaml");
    std::fs::write(
        &rig,
        "fmu: probe.fmu\nsample_rate: 64\nrecord_length: 8\ndrive:\n  - { name: x, variable: u, limits: { peak: 1.0, rate: 32.0 } }\nresponse:\n  - { name: e, variable: echo }\n",
    )
    .unwrap();
    let mut sys = FmuSystem::from_rig_file(&rig).unwrap();
    let out = sys.play(&[vec![0.0, 0.25, 3.0, 0.5, -2.0, -0.5, 0.0, 0.0]], RunMode::Transient).unwrap();
    // peak clip to ±1, then increments limited to 32/64 = 0.5 per sample
    assert_eq!(out[0], vec![0.0, 0.25, 0.75, 0.5, 0.0, -0.5, 0.0, 0.0]);
    assert_eq!(sys.last_limit_report().peak_clipped, vec![2]);
    assert_eq!(sys.last_limit_report().rate_clipped, vec![2]);
}

#[test]
fn unknown_variables_list_candidates_and_suggest() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let err = FmuSystem::from_rig_file(&probe_rig(dir.path(), "probe.fmu", &["ecko"], "")).err().unwrap().to_string();
    for part in [
        "probe.fmu.yaml",
        "response channel 'ecko'",
        "does not exist",
        "Real outputs are: echo, integral, steps",
        "did you mean 'echo'?",
    ] {
        assert!(err.contains(part), "{err} lacks {part}");
    }
    let err = FmuSystem::from_rig_file(&probe_rig(dir.path(), "probe.fmu", &["echo"], "parameters: { gian: 2 }\n"))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("parameter 'gian'") && err.contains("did you mean 'gain'?"), "{err}");
    let err = FmuSystem::from_rig_file(&probe_rig(dir.path(), "probe.fmu", &["u"], "")).err().unwrap().to_string();
    assert!(err.contains("is a Real input, not a Real output"), "{err}");
}

#[test]
fn wrong_drive_shape_is_an_argument_error() {
    let (_dir, mut sys) = system(&Xml::default(), "", &[]);
    let err = sys.play(&[vec![0.0; 8], vec![0.0; 8]], RunMode::Transient).unwrap_err();
    assert!(matches!(err, Error::InvalidArgument(_)) && err.to_string().contains("1 channels (x)"), "{err}");
}
