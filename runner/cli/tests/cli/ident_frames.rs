//! Sysid's and the hybrid's identification on records shorter than the target
//! (`StudySetup::ident_frame_len`, `runner iterate --ident-frame-len`): on a record eight times
//! the identification's, q and the final error agree with the whole-record identification's,
//! for a fraction of the simulated samples; the CLI keeps the length in the manifest and refuses
//! it where it cannot apply.

use crate::cli_support;
use crate::mimo_support;

use cli_support::{built, convergence, exits, fail, iterate as iterate_cli, models, runner as run_binary, succeed};
use mimo_support::{Setup, TWO_ACTUATOR, nine_runs, table, target, two_actuator};
use runner_core::RunMode;
use runner_core::System;
use runner_core::ident::RecordSelection;
use runner_core::ident::ResponseNonlinearity;
use runner_core::iterate::{IterationOutcome, iterate};
use runner_core::signal::Band;
use runner_native::NativeSystem;
use runner_study::exit::RUNS_USED_UP;
use runner_study::study::{IdentExcitation, Method, StudySetup, build_strategy};

const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

/// A system that counts the samples it is asked to simulate (lead-in periods included).
struct Counting {
    inner: Box<dyn System>,
    samples: usize,
}

impl System for Counting {
    fn sample_rate(&self) -> f64 {
        self.inner.sample_rate()
    }
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner.n_outputs()
    }
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> runner_core::Result<Vec<Vec<f64>>> {
        let periods = match mode {
            RunMode::Periodic { lead_in } => lead_in + 1,
            RunMode::Transient => 1,
        };
        self.samples += periods * drive.first().map_or(0, Vec::len);
        self.inner.run(drive, mode)
    }
}

/// A rig and its study as `runner iterate` sets it up, with the FRF in frames of `frame`.
struct Case {
    make: fn() -> Box<dyn System>,
    s: Setup,
    frame: usize,
    setup: fn(Method, Setup) -> StudySetup,
}

/// The Duffing rig at k′ = 0.4 with the paper's setup (FRF at rms 0.1 fitted 1/2, q from the
/// sine 2.0 at 1.4 Hz averaged over 5 runs on the reduced record), on 8 × 2048 samples.
const DUFFING: Case = Case {
    make: || Box::new(NativeSystem::<duffing::Duffing>::new(64.0, &[("kp", 0.4)], &["drive"], &["y"]).unwrap()),
    s: Setup { fs: 64.0, n: 8 * 2048, band: Band { lo: 0.1, hi: 5.0 }, level: 1.0 },
    frame: 2048,
    setup: |method, s| StudySetup::paper(method, s.band, PERIODIC, s.level),
};

/// The two-actuator rig (FRF at a tenth of the level fitted 3/4, q from 5 averaged runs of
/// periodic noise at the level on the full record), on 8 × 4096 samples.
const TWO: Case = Case {
    make: || Box::new(two_actuator(20.0)),
    s: Setup { n: 8 * 4096, level: 0.03, ..TWO_ACTUATOR },
    frame: 4096,
    setup: |method, s| {
        let mut setup = StudySetup::paper(method, s.band, PERIODIC, s.level);
        setup.fit_orders = (3, 4);
        setup.frf_rms = 0.1 * s.level;
        setup.ident = IdentExcitation::Random { rms: s.level, seed: 99 };
        setup.selection = RecordSelection::Full;
        setup
    },
};

/// What one study shows: samples simulated to build the strategy, q and the identification's
/// length, the target, and the 9 runs.
struct Study {
    build_samples: usize,
    q: ResponseNonlinearity,
    ident_len: usize,
    target: Vec<Vec<f64>>,
    outcome: IterationOutcome,
}

/// `method` on `case`, the identification on the frame (`framed`) or the whole record.
fn study(case: &Case, method: Method, framed: bool) -> Study {
    let s = case.s;
    let mut sys = Counting { inner: (case.make)(), samples: 0 };
    let t = target(sys.inner.as_mut(), s, 1);
    let mut setup = (case.setup)(method, s);
    setup.frf_frame_len = Some(case.frame);
    setup.ident_frame_len = framed.then_some(case.frame);
    let mut built = build_strategy(&mut sys, s.n, &setup).unwrap();
    let build_samples = sys.samples;
    let id = built.identification.take().unwrap();
    let outcome = iterate(&mut sys, &t, built.strategy.as_mut(), &nine_runs(s)).unwrap();
    Study { build_samples, q: id.nonlinearity.unwrap(), ident_len: id.drive[0].len(), target: t, outcome }
}

/// The largest difference of the coefficients of `a` and `b`, each coefficient a_k weighted by
/// y_max^k (its term's size at the target's peak response `y_max`), relative to the largest
/// such term of `b`: a difference in a_3 counts as much as it moves q at the peak.
fn coefficient_difference(a: &ResponseNonlinearity, b: &ResponseNonlinearity, y_max: f64) -> f64 {
    let terms = |q: &ResponseNonlinearity| -> Vec<f64> {
        let coefficients = q.terms.iter().flatten().flat_map(|p| p.as_ref().unwrap().coefficients.iter().enumerate());
        coefficients.map(|(k, c)| c * y_max.powi(k as i32)).collect()
    };
    let (ta, tb) = (terms(a), terms(b));
    let scale = tb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    ta.iter().zip(&tb).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// rms of q_a(y) − q_b(y) over the target's responses, relative to the rms of q_b(y): how
/// differently the two models see the record the iteration aims at.
fn model_difference(a: &ResponseNonlinearity, b: &ResponseNonlinearity, y: &[Vec<f64>]) -> f64 {
    let (qa, qb) = (a.eval(y), b.eval(y));
    let d: f64 = qa.iter().flatten().zip(qb.iter().flatten()).map(|(p, q)| (p - q) * (p - q)).sum();
    (d / qb.iter().flatten().map(|q| q * q).sum::<f64>()).sqrt()
}

/// Sysid and the hybrid on `case`, identified on the whole record and on its frames: the same
/// error at run 9 (within 10% of the whole record's, relative) for an eighth of the
/// identification's samples. The hybrid does not beat sysid at run 9 on these rigs with either
/// identification (Duffing 0.0099% against 0.0094%, two-actuator 0.059% against 0.019%: its
/// refit and corrections act on what sysid's model misses, and both models are good here), so
/// what frames must keep is its standing: hybrid / sysid on frames within 10% of hybrid / sysid
/// on the whole record. Returns the two studies of each method, whole record first.
fn compare(case: &Case) -> Vec<(Study, Study)> {
    let s = case.s;
    let mut sysid = (f64::NAN, f64::NAN);
    let mut studies = Vec::new();
    for method in [Method::Sysid, Method::Hybrid] {
        let (whole, framed) = (study(case, method, false), study(case, method, true));
        assert_eq!((whole.ident_len, framed.ident_len), (s.n, case.frame));
        let (a, b) = (whole.outcome.error_percent(), framed.outcome.error_percent());
        println!("{}\n{}", table(&format!("{} whole record", method.name()), &a), table("identified on frames", &b));
        // What is simulated before run 1: the FRF (the same frames either way) and 5
        // identification runs of 3 periods each, of the record or of the frame.
        println!("simulated to build: {} (whole record), {} (frames)", whole.build_samples, framed.build_samples);
        assert_eq!(whole.build_samples - framed.build_samples, 5 * 3 * (s.n - case.frame), "{method:?}");
        assert!(3 * framed.build_samples < whole.build_samples, "{method:?}");
        // Both models contract the error by about 1 − λ a run; where they differ is the size of
        // the residual nonlinearity the last runs leave: 10% of its value at run 9.
        let (ea, eb) = (a[9], b[9]);
        assert!((eb - ea).abs() <= 0.1 * ea, "{method:?} at run 9: {eb}% on frames, {ea}% on the record");
        assert!(eb < 0.1, "{method:?}: {eb}%");
        match method {
            Method::Sysid => sysid = (ea, eb),
            _ => {
                let (whole_ratio, framed_ratio) = (ea / sysid.0, eb / sysid.1);
                println!("hybrid / sysid at run 9: {whole_ratio:.3} (whole record), {framed_ratio:.3} (frames)");
                assert!(framed_ratio <= 1.1 * whole_ratio, "{framed_ratio} against {whole_ratio}");
            }
        }
        studies.push((whole, framed));
    }
    studies
}

/// The sine moved to whole periods is the same signal in 2048 samples as in 16,384 (1.40625 Hz,
/// a bin of both), so its periodic response is too, and C̃ at 2048 bins acts on it as C̃ at
/// 16,384 does: q is the whole record's to 1e-4 of its largest term at the peak response
/// (measured 3.7e-6; what remains is the reduced record trimming 10% of each length, not whole
/// periods).
#[test]
fn a_sine_identification_on_frames_is_the_whole_records() {
    let studies = compare(&DUFFING);
    let (whole, framed) = &studies[0];
    let y_max = whole.target.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let dq = coefficient_difference(&framed.q, &whole.q, y_max);
    println!("q {:?} on frames, {:?} on the record: {dq:.2e}", framed.q.terms, whole.q.terms);
    assert!(dq < 1e-4, "{dq:e}");
}

/// Periodic noise of 4096 samples is another realisation than of 32,768: q differs as one
/// realisation's from another's (13% over the target's responses at 4096, 14% at 8192, 10% at
/// 16,384 samples: no trend with the length, so the spread of the realisations, not the
/// framing), and the iteration does not notice (C̃y carries the model, q the correction).
#[test]
fn a_noise_identification_on_frames_converges_as_the_whole_records() {
    let studies = compare(&TWO);
    let (whole, framed) = &studies[0];
    let dq = model_difference(&framed.q, &whole.q, &whole.target);
    println!("q over the target differs by {:.1}%", 100.0 * dq);
    assert!(dq < 0.2, "{dq}");
    let a3 = |q: &ResponseNonlinearity, term: usize| q.terms[term][term].as_ref().unwrap().coefficients[3];
    for term in 0..2 {
        let (f, w) = (a3(&framed.q, term), a3(&whole.q, term));
        assert!((f - w).abs() < 0.15 * w.abs(), "the cubic of drive {term} in its own response: {f} vs {w}");
    }
}

/// 16,384 samples (256 s at 64 Hz) of the bundled two-actuator FMU's target, 4× the frames.
const LONG: &str = "16384";

fn long_target(dir: &std::path::Path) -> std::path::PathBuf {
    let target = dir.join("target.csv");
    let rig = models().join("two_actuator.yaml");
    succeed(run_binary(&[
        &"target",
        &"--rig",
        &rig,
        &"--band",
        &"0.1:6",
        &"--rms",
        &"0.03",
        &"--record-length",
        &LONG,
        &"--out",
        &target,
    ]));
    target
}

#[test]
fn the_cli_keeps_the_identification_frame_in_the_manifest_and_refuses_it_where_it_cannot_apply() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = long_target(dir.path());
    let out = dir.path().join("it");
    let options = ["--band", "0.1:6", "--method", "sysid", "--runs", "3", "--tol", "0", "--ident-frame-len", "4096"];
    let stdout = exits(iterate_cli(&rig, &target, &out, &options), RUNS_USED_UP);
    println!("{stdout}");
    let errors = convergence(&out);
    // sysid's contraction by about 1 − λ per run (measured 0.29, 0.40)
    assert!(errors[2] < 0.5 * errors[1] && errors[3] < 0.5 * errors[2], "{errors:?}");
    let manifest = std::fs::read_to_string(out.join("manifest.yaml")).unwrap();
    assert!(manifest.contains("ident_frame_len: 4096"), "{manifest}");
    let kept = std::fs::read_to_string(out.join("ident_response.csv")).unwrap();
    assert_eq!(kept.lines().count(), 1 + 4096, "the kept identification response has the frame's samples");
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("5 runs of 4096 samples"), "the report names the identification's length");

    // Another length, or the default (the FRF frame, 8192 here), is another study: refused by
    // the field's name, records kept; the same length resumes from the kept response.
    let resumed = |runs: &str, extra: &[&str]| {
        let base = ["--band", "0.1:6", "--method", "sysid", "--runs", runs, "--tol", "0", "--resume"];
        iterate_cli(&rig, &target, &out, &[&base[..], extra].concat())
    };
    let other = fail(resumed("4", &["--ident-frame-len", "2048"]));
    assert!(other.contains("strategy.ident_frame_len differs:") && other.contains("says 4096, this study is 2048"));
    let default = fail(resumed("4", &[]));
    assert!(default.contains("strategy.ident_frame_len differs:") && default.contains("this study is 8192"));
    assert_eq!(convergence(&out), errors);
    exits(resumed("4", &["--ident-frame-len", "4096"]), RUNS_USED_UP);
    assert_eq!(convergence(&out).len(), 5);

    // A kept response of another length (edited, or left by another runner) is refused by name.
    let lines: Vec<&str> = kept.lines().take(1 + 2048).collect();
    std::fs::write(out.join("ident_response.csv"), lines.join("\n") + "\n").unwrap();
    let short = fail(resumed("5", &["--ident-frame-len", "4096"]));
    assert!(
        short.contains(
            "ident_response.csv: the kept identification response has 2048 samples, this study identifies on 4096"
        ),
        "{short}"
    );

    // Where it cannot apply: nothing is written.
    let fresh = dir.path().join("refused");
    let refused =
        |extra: &[&str]| fail(iterate_cli(&rig, &target, &fresh, &[&["--band", "0.1:6"][..], extra].concat()));
    let conventional = refused(&["--method", "conventional", "--ident-frame-len", "4096"]);
    assert!(
        conventional.contains(
            "--ident-frame-len does not apply: it sets the identification of --method sysid, this study is conventional"
        ),
        "{conventional}"
    );
    let short = refused(&["--method", "sysid", "--ident-frame-len", "256"]);
    assert!(
        short.contains(
            "--ident-frame-len 256 is too short: its bins are 0.25 Hz apart, coarser than the band's low edge 0.1 Hz; \
             give at least 640 samples"
        ),
        "{short}"
    );
    let rate = refused(&["--method", "sysid", "--sysid-rate-of", "y_front", "--ident-frame-len", "4096"]);
    assert!(
        rate.contains("--ident-frame-len does not apply: with --sysid-rate-of the fit of q refines C̃ itself"),
        "{rate}"
    );
    assert!(!fresh.exists(), "a refused study writes nothing");
}
