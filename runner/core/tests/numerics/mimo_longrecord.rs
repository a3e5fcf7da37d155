//! Long records: the frame-by-frame (overlap-add) sysid equals the whole-record one on a record
//! short enough for both, step by step and over a whole iteration.

use crate::mimo_support;
use mimo_support::*;
use runner_core::System;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::frf::FitConfig;
use runner_core::ident::*;
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::*;
use runner_core::longrecord::{LongRecordMethod, RecordOperator};

fn rel_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let d: f64 = a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().flatten().map(|y| y * y).sum();
    (d / n).sqrt()
}

/// Two-actuator rig, 16,384 samples (256 s at 64 Hz), drive rms 0.03 m: C̃ from the low-level
/// FRF matrix (2048-sample frames) fitted 3/4, q fitted on the whole record.
#[test]
fn overlap_add_matches_the_whole_record() {
    let s = Setup { n: 16384, level: 0.03, ..TWO_ACTUATOR };
    let mut sys = two_actuator(20.0);
    let frf = frf_matrix(&mut sys, Setup { n: 2048, ..s }, 0.1 * s.level);
    let model = frf.fit_rational(&FitConfig { num_order: 3, den_order: 4, ..FitConfig::default() }).unwrap();
    let t = target(&mut sys, s, 1);
    let x = drive_noise(s, 2, s.level, 99);
    let y = averaged_response_mimo(&mut sys, &x, PERIODIC, 1, None).unwrap();
    let mut c_tilde = BlockCirculant::new(&model.eval_bins(s.n, s.fs), s.n)
        .unwrap()
        .pseudo_inverse(PseudoInverse::default())
        .unwrap()
        .operator;
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: s.fs,
    };
    let q = identify_response_nonlinearity(&x, &y, &mut c_tilde, &opts, Coupling::Full).unwrap();
    let make = |method| {
        SystemIdentification::new(
            RecordOperator::pseudo_inverse_of(&model, s.n, s.fs, method, PseudoInverse::default()).unwrap().0,
            q.clone(),
        )
        .unwrap()
    };

    // One step from the same run: x⁽⁰⁾ and the direction.
    let mut whole = make(LongRecordMethod::WholeRecord);
    let x0_whole = whole.initial_drive(&t).unwrap();
    let y0 = sys.run(&x0_whole, PERIODIC).unwrap();
    let e: Channels = t.iter().zip(&y0).map(|(a, b)| a.iter().zip(b).map(|(p, q)| p - q).collect()).collect();
    whole.observe(&x0_whole, &y0).unwrap();
    let p_whole = whole.direction(&e).unwrap();
    // Measured: x⁽⁰⁾ 3.4e-5 / 7.1e-6 / 1.4e-6, step 9.6e-5 / 5.4e-5 / 2.5e-5 for frames 1024 /
    // 2048 / 4096. The x⁽⁰⁾ bound per frame length, about 3×, so that a longer frame must
    // really shrink the framing error; the step's 2e-4 is within 8× of all three.
    for (frame_len, dx_bound) in [(1024, 1e-4), (2048, 2.5e-5), (4096, 5e-6)] {
        let mut framed = make(LongRecordMethod::Framed { frame_len });
        let x0 = framed.initial_drive(&t).unwrap();
        framed.observe(&x0_whole, &y0).unwrap();
        let p = framed.direction(&e).unwrap();
        let (dx, dp) = (rel_diff(&x0, &x0_whole), rel_diff(&p, &p_whole));
        println!("frame {frame_len}: x⁽⁰⁾ differs by {dx:.2e}, the step by {dp:.2e} (relative rms)");
        assert!(dx < dx_bound && dp < 2e-4, "frame {frame_len}: {dx:e} {dp:e}");
    }

    // Whole iterations: the error tables agree.
    let cfg = nine_runs(s);
    let whole_out = iterate(&mut sys, &t, &mut make(LongRecordMethod::WholeRecord), &cfg).unwrap();
    let framed_out = iterate(&mut sys, &t, &mut make(LongRecordMethod::Framed { frame_len: 2048 }), &cfg).unwrap();
    println!("{}", table("whole record    ", &whole_out.error_percent()));
    println!("{}", table("overlap-add 2048", &framed_out.error_percent()));
    // Both converge on the same drive: the iteration corrects the framing error of x⁽⁰⁾.
    let dd = rel_diff(&framed_out.best_drive, &whole_out.best_drive);
    println!("best drives differ by {dd:.2e}");
    // Measured: the drives 1.4e-8 apart, run 9 at 1.9e-4, the errors per run within 2.3e-6 of
    // each other (relative). Bounds about 5× each.
    assert!(dd < 1e-7, "{dd:e}");
    assert!(whole_out.runs[8].error < 1e-3, "run 9 {:e}", whole_out.runs[8].error);
    for (a, b) in whole_out.runs.iter().zip(&framed_out.runs) {
        assert!((a.error - b.error).abs() < 1e-5 * a.error, "run {}: {} vs {}", a.run, a.error, b.error);
    }
}
