//! The rhai API on rigs with several channels (models/two_actuator.yaml, 2 drives × 2 responses)
//! against the MIMO library called directly with the same setup, its errors, and
//! `runner run scripts/mimo/two_actuator.rhai` end to end.

use crate::cli_support;
use crate::script_support;
use cli_support::{built, runner_at_root};
use script_support::*;

use rhai::Map;
use runner_core::RunMode;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::frf::FitConfig;
use runner_core::ident::{Coupling, averaged_response_mimo, held_drive, identify_response_nonlinearity};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::{Broyden, Conventional, Strategy, SystemIdentification, iterate};
use runner_core::iterate::{GainPolicy, IterationConfig};
use runner_core::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng};
use runner_rig::rig::Rig;
use runner_rig::simulate::FmuSystem;
use runner_study::study::{INVERSE_ESTIMATE_CUTOFF, make_target_per_channel, measure_frf_matrix};

const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };
const BAND: Band = Band { lo: 0.1, hi: 6.0 };
const LEVEL: f64 = 0.03;

fn two_actuator() -> String {
    root().join("models/two_actuator.yaml").display().to_string()
}

fn run_ta(source: &str) -> Run {
    run_named("mimo.rhai", source, &[&format!("TA={}", two_actuator())])
}

fn map(m: &Map, key: &str) -> Map {
    m.get(key).unwrap_or_else(|| panic!("no '{key}'")).clone().try_cast::<Map>().unwrap()
}

fn assert_same(label: &str, script: &[f64], library: &[f64]) {
    println!("{label}: script {script:.4?}");
    assert_eq!(script.len(), library.len(), "{label}: {script:?} vs {library:?}");
    for (k, (a, b)) in script.iter().zip(library).enumerate() {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{label} run {k}: script {a}, library {b}");
    }
}

/// The script's target, FRF matrix summary, identified coefficients and the four strategies'
/// error tables equal those of the library called directly with the same settings, to 1e-12.
#[test]
fn script_iterations_equal_iterate_mimo_called_directly() {
    if !built("two_actuator") {
        return;
    }
    let run = run_ta(
        "let r = rig(TA);
         let x = band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 1 });
         let t = simulate(r, x);
         let full = measure_frf(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 1000 });
         let low = measure_frf(r, #{ lo: 0.1, hi: 6.0, rms: 0.003, seed: 1000 });
         let id = identify(r, low.frf, band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 99 }), #{ degree: 3 });
         let by_bic = identify(r, low.frf, band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 99 }), #{ bic: 5 });
         let opts = #{ gain: 0.5, runs: 9, tol: 0.0 };
         let c = iterate(r, t, conventional(full.frf), opts);
         let b = iterate(r, t, broyden(full.frf), opts);
         let s = iterate(r, t, sysid(low.frf, id.nonlinearity), opts);
         let g = iterate(r, t, inverse(full.frf), opts);
         let noisy = iterate(r, t, inverse(full.frf), #{ runs: 6, tol: 0.0, noise: 0.05 });
         let ls = iterate(r, t, broyden(full.frf), #{ runs: 6, tol: 0.0, line_search: true, dir: \"ls\" });
         iterate(r, t, broyden(full.frf), #{ runs: 3, tol: 0.0, line_search: true, dir: \"ls_cut\" });
         let ls_resumed = iterate(r, t, broyden(full.frf),
                                  #{ runs: 6, tol: 0.0, line_search: true, dir: \"ls_cut\", resume: true });
         #{ c: c.errors, b: b.errors, s: s.errors, g: g.errors, g_name: g.strategy,
            noisy: noisy.errors, noisy_true: noisy.true_errors, ls: ls.errors, ls_gains: ls.gains,
            ls_resumed: ls_resumed.errors, ls_resumed_gains: ls_resumed.gains,
            s_front: s.channel_errors.y_front, s_rear: s.channel_errors.y_rear,
            replay: error_percent(t, simulate(r, s.best_drive)), best: s.best_error,
            per: channel_errors(t, simulate(r, s.best_drive)),
            condition_max: full.condition_max, cond2: full.frf.condition(2.0), coh2: full.frf.coherence(\"y_rear\", 2.0),
            h: full.frf.at(2.0).y_rear.drive_front.re, a3: id.coefficients.drive_front.y_front[3],
            bic_degree: by_bic.degree, bic_a1: by_bic.coefficients.drive_rear.y_rear[1],
            q_rear: id.nonlinearity.q(#{ y_front: 0.05, y_rear: -0.02 }).drive_rear,
            x0: x.drive_front[5], x1: x.drive_rear[5], t0: t.y_front[5] }",
    );
    let m = run.ok();

    let mut sys = FmuSystem::new(Rig::load(&root().join("models/two_actuator.yaml")).unwrap()).unwrap();
    let n = 2048;
    let target = make_target_per_channel(&mut sys, n, BAND, LEVEL, 1, PERIODIC).unwrap();
    assert_eq!(float(&m, "x0"), target.drive[0][5]);
    assert_eq!(float(&m, "x1"), target.drive[1][5]);
    assert_eq!(float(&m, "t0"), target.response[0][5]);
    let full = measure_frf_matrix(&mut sys, n, BAND, LEVEL, 10, 1000, None).unwrap();
    let low = measure_frf_matrix(&mut sys, n, BAND, 0.1 * LEVEL, 10, 1000, None).unwrap();
    let fit = FitConfig { num_order: 3, den_order: 4, ..FitConfig::default() };
    // Sysid models the rig's hold S, as `runner iterate`: C̃ from the fit of H1/S, q fitted
    // against S·x, x = S⁻¹(C̃y + q(y)).
    let hold = sys.hold();
    let full_fit = full.fit_rational(&fit).unwrap();
    let low_fit = low.fit_rational_divided(&fit, |f| hold.transfer(f, 64.0)).unwrap();
    let condition_max = full.band_bins().map(|l| full.condition(l)).fold(0.0, f64::max);
    assert_eq!(float(&m, "condition_max"), condition_max);
    assert_eq!(float(&m, "cond2"), full.condition(64));
    assert_eq!(float(&m, "coh2"), full.multiple_coherence(1, 64));
    assert_eq!(float(&m, "h"), full_fit.eval(2.0)[(1, 0)].re);

    let mut cfg = IterationConfig::new(BAND, PERIODIC);
    cfg.max_runs = 9;
    cfg.tolerance = 0.0;
    let full_bins = full_fit.eval_bins(n, 64.0);
    let mut go = |s: &mut dyn Strategy| iterate(&mut sys, &target.response, s, &cfg).unwrap();
    let conv = go(&mut Conventional::new(&full_bins, n, PseudoInverse::default()).unwrap());
    assert_same("conventional", &floats(&m, "c"), &conv.error_percent());
    let broyden = go(&mut Broyden::new(&full_bins, n, PseudoInverse::default()).unwrap());
    assert_same("broyden", &floats(&m, "b"), &broyden.error_percent());
    let g = go(&mut Conventional::from_inverse_bins(&full.inverse_estimate_bins(INVERSE_ESTIMATE_CUTOFF), n).unwrap());
    assert_same("inverse", &floats(&m, "g"), &g.error_percent());
    assert_eq!(m["g_name"].clone().into_string().unwrap(), "inverse");
    let mut noisy_cfg = cfg.clone();
    noisy_cfg.max_runs = 6;
    noisy_cfg.noise = Some(MeasurementNoise { level: 0.05, seed: 5, reference_rms: None });
    let g_bins = full.inverse_estimate_bins(INVERSE_ESTIMATE_CUTOFF);
    let noisy =
        iterate(&mut sys, &target.response, &mut Conventional::from_inverse_bins(&g_bins, n).unwrap(), &noisy_cfg)
            .unwrap();
    assert_same("inverse, 5% noise", &floats(&m, "noisy"), &noisy.error_percent());
    let true_errors: Vec<f64> =
        std::iter::once(100.0).chain(noisy.runs.iter().map(|r| 100.0 * r.true_error.unwrap())).collect();
    assert_same("inverse, 5% noise, noise-free", &floats(&m, "noisy_true"), &true_errors);
    let mut ls_cfg = cfg.clone();
    ls_cfg.max_runs = 6;
    ls_cfg.gain_policy = GainPolicy::Backtracking { min_gain: 0.5 / 16.0 };
    let ls = iterate(
        &mut sys,
        &target.response,
        &mut Broyden::new(&full_bins, n, PseudoInverse::default()).unwrap(),
        &ls_cfg,
    )
    .unwrap();
    assert_same("broyden, line search", &floats(&m, "ls"), &ls.error_percent());
    assert_same(
        "broyden, line search gains",
        &floats(&m, "ls_gains"),
        &ls.runs.iter().map(|r| r.gain).collect::<Vec<_>>(),
    );
    // Stopped after 3 runs and resumed to 6 from the records: the same errors and gains.
    assert_eq!(floats(&m, "ls_resumed"), floats(&m, "ls"));
    assert_eq!(floats(&m, "ls_resumed_gains"), floats(&m, "ls_gains"));
    // The run records are named by the rig's channels, with units.
    let drive = runner_study::csv_io::Record::read(&run.out().join("ls/drive_006.csv")).unwrap();
    assert_eq!(drive.names, ["drive_front", "drive_rear"]);
    assert_eq!(drive.units, [Some("m".to_owned()), Some("m".to_owned())]);

    let mut c_tilde = BlockCirculant::new(&low_fit.eval_bins(n, 64.0), n)
        .unwrap()
        .pseudo_inverse(PseudoInverse::default())
        .unwrap()
        .operator;
    let mut generator = PeriodicNoise::new(n, 64.0, &RandomSpec::white(0.1, 6.0, LEVEL)).unwrap();
    let x: Vec<Vec<f64>> = (0..2).map(|c| generator.generate(&mut signal_rng(99 + c))).collect();
    let y = averaged_response_mimo(&mut sys, &x, PERIODIC, 5, None).unwrap();
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: 64.0,
    };
    let held: Vec<Vec<f64>> = x.iter().map(|c| held_drive(c, hold, 64.0).unwrap()).collect();
    let q = identify_response_nonlinearity(&held, &y, &mut c_tilde, &opts, Coupling::Full).unwrap();
    assert_eq!(float(&m, "a3"), q.terms[0][0].as_ref().unwrap().coefficients[3]);
    let auto = IdentOptions { degree: DegreeChoice::Bic { max: 5 }, ..opts };
    let q_bic = identify_response_nonlinearity(&held, &y, &mut c_tilde, &auto, Coupling::Full).unwrap();
    let bic_degree = q_bic.terms[1][1].as_ref().unwrap().coefficients.len() - 1;
    assert_eq!(m.get("bic_degree").unwrap().as_int().unwrap() as usize, bic_degree);
    assert_eq!(float(&m, "bic_a1"), q_bic.terms[1][1].as_ref().unwrap().coefficients[1]);
    println!("identify with bic: 5 chose degree {bic_degree}");
    assert_eq!(float(&m, "q_rear"), q.eval(&[vec![0.05], vec![-0.02]])[1][0]);
    let sysid = iterate(
        &mut sys,
        &target.response,
        &mut SystemIdentification::new(c_tilde, q).unwrap().with_hold(hold, 64.0).unwrap(),
        &cfg,
    )
    .unwrap();
    assert_same("sysid", &floats(&m, "s"), &sysid.error_percent());
    assert_same("sysid y_front", &floats(&m, "s_front"), &sysid.channel_error_percent(0));
    assert_same("sysid y_rear", &floats(&m, "s_rear"), &sysid.channel_error_percent(1));
    // error_percent on maps is the engine's error: replaying the best drive gives the best error.
    assert!((float(&m, "replay") - float(&m, "best")).abs() < 1e-9);
    let per = map(&m, "per");
    let (front, rear) = (per["y_front"].as_float().unwrap(), per["y_rear"].as_float().unwrap());
    assert!((((front * front + rear * rear) / 2.0).sqrt() - float(&m, "best")).abs() < 1e-9);
    assert!(sysid.error_percent()[9] < 0.1, "{:?}", sysid.error_percent());
}

fn error_of(source: &str) -> String {
    run_ta(&format!("let r = rig(TA);\nlet x = band_noise(r, #{{ lo: 0.1, hi: 6.0, rms: 0.03 }});\n{source}")).error()
}

/// Channel names, shapes and one-channel-only arguments are script errors that name them.
#[test]
fn multichannel_mistakes_are_errors_naming_the_channel_or_type() {
    if !built("two_actuator") {
        return;
    }
    let cases: &[(&str, &[&str])] = &[
        (
            "let t = simulate(r, x); iterate(r, #{ y_frnt: t.y_front, y_rear: t.y_rear }, conventional(measure_frf(r, #{}).frf))",
            &["iterate: 'y_frnt' is not a response channel", "did you mean 'y_front'?"],
        ),
        (
            "let t = simulate(r, x); iterate(r, #{ y_front: t.y_front }, conventional(measure_frf(r, #{}).frf))",
            &["iterate: the response map lacks channel 'y_rear'"],
        ),
        (
            "let t = simulate(r, x); iterate(r, t.y_front, conventional(measure_frf(r, #{}).frf))",
            &["pass a map #{ channel: signal }"],
        ),
        (
            "let d = rig(RIG); let f = measure_frf(r, #{}).frf; identify(d, f, #{ drive: sine(d, #{ freq: 1.0 }) }, #{})",
            &["identify: the FRF is of outputs y_front, y_rear", "duffing.yaml"],
        ),
        (
            "let d = rig(RIG); let f = measure_frf(d, #{}).frf; let t = simulate(r, x); iterate(r, t, conventional(f))",
            &["iterate: the FRF is of outputs y against inputs drive", "two_actuator.yaml"],
        ),
        (
            "conventional(measure_frf(r, #{}).frf, #{ cutof: 1e-4 })",
            &["unknown option 'cutof'", "did you mean 'cutoff'?"],
        ),
        ("measure_frf(r, #{ mass: 500.0 })", &["option 'mass' applies to one-channel rigs"]),
        (
            "identify(r, measure_frf(r, #{}).frf, x, #{ model: \"tanh\", coupling: \"full\" })",
            &["option 'coupling' does not apply with 'model'"],
        ),
        (
            "identify(r, measure_frf(r, #{}).frf, x, #{ rate_of: \"y_middle\" })",
            &["'y_middle' is not a response channel", "y_front, y_rear"],
        ),
        ("identify(r, measure_frf(r, #{}).frf, x, #{ rate_of: \"y_front\", bic: 5 })", &["drop 'bic'"]),
        (
            "identify(r, measure_frf(r, #{}).frf, x, #{ rate_of: \"y_front\" }).nonlinearity.q(#{ y_front: 0.0, y_rear: 0.0 })",
            &["acts on records"],
        ),
        (
            "identify(r, measure_frf(r, #{}).frf, #{ drive_front: x.drive_front }, #{})",
            &["the drive map lacks channel 'drive_rear'"],
        ),
        ("measure_frf(r, #{}).frf.coherence(\"y_back\", 2.0)", &["'y_back' is not an output", "did you mean"]),
        ("measure_frf(r, #{}).frf.condition(20.0)", &["20 Hz is outside the measured band"]),
        (
            "identify(r, measure_frf(r, #{}).frf, x, #{}).nonlinearity.q(#{ y_front: 0.0 })",
            &["q: the point lacks response 'y_rear'"],
        ),
        (
            "let t = simulate(r, x); error_percent(t, #{ y_front: t.y_front })",
            &["the response lacks target channel 'y_rear'"],
        ),
        (
            "let t = simulate(r, x); channel_errors(t, #{ y_font: t.y_front, y_rear: t.y_rear })",
            &["channel 'y_font' is not in the target", "did you mean 'y_front'?"],
        ),
    ];
    for (source, expected) in cases {
        let e = error_of(source);
        for want in *expected {
            assert!(e.contains(want), "{source}\n  expected '{want}' in: {e}");
        }
    }
}

/// `band_noise` makes one realisation per drive (seed + c) unless `per_channel: false`.
#[test]
fn band_noise_on_a_two_drive_rig_is_a_map_per_drive() {
    if !built("two_actuator") {
        return;
    }
    let run = run_ta(
        "let r = rig(TA);
         let x = band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 4 });
         let one = band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 5, per_channel: false });
         let p = pink_noise(r, #{ rms: 0.02 });
         #{ keys: x.keys(), rear: x.drive_rear[7], one: one[7], pink_keys: p.keys(), pink_rms: p.drive_front.rms }",
    );
    let m = run.ok();
    assert_eq!(format!("{:?}", m["keys"]), r#"["drive_front", "drive_rear"]"#);
    assert_eq!(format!("{:?}", m["pink_keys"]), r#"["drive_front", "drive_rear"]"#);
    let mut generator = PeriodicNoise::new(2048, 64.0, &RandomSpec::white(0.1, 6.0, 0.03)).unwrap();
    let rear = generator.generate(&mut signal_rng(5));
    // Channel 1 of seed 4 is the single signal of seed 5.
    assert_eq!(float(&m, "rear"), rear[7]);
    assert_eq!(float(&m, "one"), rear[7]);
    assert!((float(&m, "pink_rms") - 0.02).abs() < 1e-12);
}

/// Runs an example script from the repository root into `dir`: the strategy names and the row
/// of run `run` of the table captioned "fractional error per run" (`None` for "-").
fn run_example(script: &str, dir: &std::path::Path, run: usize) -> (Vec<String>, Vec<Option<f64>>) {
    let out = runner_at_root(&[&"run", &script, &"--out", &dir]);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    println!("{stdout}");
    let table: Vec<&str> = stdout.lines().skip_while(|l| !l.starts_with("fractional error per run")).collect();
    let header: Vec<String> = table[1].split_whitespace().skip(1).filter(|h| *h != "%").map(str::to_owned).collect();
    let row: Vec<&str> = table[2 + run].split_whitespace().collect();
    assert_eq!(row[0], run.to_string(), "{}", table[2 + run]);
    (header, row[1..].iter().map(|v| v.parse().ok()).collect())
}

/// `runner run scripts/mimo/two_actuator.rhai`: the four strategies reach below 0.2% by run 9
/// (measured: conventional 0.065, Broyden 0.129, sysid 0.041, inverse 0.064) and the report
/// carries the error table and the convergence figure.
#[test]
fn the_two_actuator_example_runs_end_to_end() {
    if !built("two_actuator") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (header, run9) = run_example("scripts/mimo/two_actuator.rhai", dir.path(), 9);
    assert_eq!(header, ["conventional", "broyden", "sysid", "inverse"]);
    assert!(run9.iter().all(|e| e.is_some_and(|e| e < 0.2)), "run 9: {run9:?}");
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.contains("fractional error per run") && html.contains("<svg"));
    for f in ["convergence.svg", "time.svg", "frf_full.csv", "best_drive_sysid.csv"] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    // the FRF-matrix figure: one panel per entry, inlined in the report
    let svg = std::fs::read_to_string(dir.path().join("frf_full.svg")).unwrap();
    for entry in ["y_front / drive_front", "y_front / drive_rear", "y_rear / drive_front", "y_rear / drive_rear"] {
        assert!(svg.contains(entry), "panel {entry} missing");
    }
    assert!(html.contains("FRF matrix at the full level"));
}

/// `runner run scripts/mimo/quarter_car.rhai` (one drive, two responses): at road rms 5 mm
/// conventional, Broyden and G = Sxy Syy⁺ converge (measured at run 9: 0.353, 0.119, 0.096%);
/// sysid with static polynomials diverges there (printed, not asserted), sysid in travel and its
/// rate converges (2.51%, the library's and the CLI's number).
#[test]
fn the_quarter_car_example_runs_end_to_end() {
    if !built("quarter_car") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (header, run9) = run_example("scripts/mimo/quarter_car.rhai", dir.path(), 9);
    assert_eq!(header, ["conventional", "broyden", "sysid", "inverse", "sysid_rate"]);
    // sysid in travel and its rate converges where the static polynomials (column 2) diverge
    for (k, limit) in [(0, 0.5), (1, 0.2), (3, 0.15), (4, 3.0)] {
        assert!(run9[k].is_some_and(|e| e < limit), "{} run 9: {:?}", header[k], run9[k]);
    }
    assert!(dir.path().join("report.html").exists());
}

/// A rhai restoring model per channel on the square two-actuator rig: `identify(..., #{ model:
/// "polynomial", degree: 3 })` fits q_i(y_i) to each drive's residual, the same least squares as
/// the diagonal static cubic (coefficients equal to 1e-6 relative), and `sysid` iterates with it
/// to the same errors; on the quarter car (1 drive, 2 responses) the option is refused.
#[test]
fn rhai_models_per_channel_on_a_square_rig() {
    if !built("two_actuator") || !built("quarter_car") {
        return;
    }
    let model_file = root().join("scripts/nonlinearity/polynomial.rhai").display().to_string();
    let models = [format!("TA={}", two_actuator()), format!("MODEL={model_file}")];
    let run = run_named(
        "models.rhai",
        "let r = rig(TA);
         let band = [0.1, 6.0];
         let target = simulate(r, band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 1 }));
         let low = measure_frf(r, #{ lo: 0.1, hi: 6.0, rms: 0.003, seed: 1000 });
         let x = band_noise(r, #{ lo: 0.1, hi: 6.0, rms: 0.03, seed: 99 });
         let poly = identify(r, low.frf, x, #{ degree: 3, coupling: \"diagonal\" });
         let model = identify(r, low.frf, x, #{ model: MODEL, degree: 3 });
         let a = iterate(r, target, sysid(low.frf, poly.nonlinearity), #{ runs: 4, tol: 0.0, dir: \"poly\" });
         let b = iterate(r, target, sysid(low.frf, model.nonlinearity), #{ runs: 4, tol: 0.0, dir: \"model\" });
         #{ poly: poly.coefficients, model: model.coefficients, a: a.errors, b: b.errors,
            q: q(model.nonlinearity, #{ y_front: 0.01, y_rear: -0.02 }) }",
        &[&models[0], &models[1]],
    )
    .ok();
    let (poly, model) = (map(&run, "poly"), map(&run, "model"));
    for (drive, response) in [("drive_front", "y_front"), ("drive_rear", "y_rear")] {
        let p: Vec<f64> = map(&poly, drive)[response].clone().into_typed_array().unwrap();
        let m: Vec<f64> = model[drive].clone().into_typed_array().unwrap();
        println!("{drive}: static {p:?}, model {m:?}");
        for (a, b) in p.iter().zip(&m) {
            assert!((a - b).abs() <= 1e-6 * p.iter().fold(0.0f64, |s, v| s.max(v.abs())), "{drive}: {p:?} vs {m:?}");
        }
    }
    let errors = |k: &str| -> Vec<f64> { run[k].clone().into_typed_array().unwrap() };
    let (a, b) = (errors("a"), errors("b"));
    println!("sysid errors: static diagonal {a:.4?}, rhai model {b:.4?}");
    assert_eq!(a.len(), 5);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-6 * x, "{a:?} vs {b:?}");
    }
    assert!(b[4] < 0.1 * b[1], "the model iterates: {b:?}");
    let q = map(&run, "q");
    assert!(q.contains_key("drive_front") && q.contains_key("drive_rear"));

    let qc = root().join("models/quarter_car.yaml").display().to_string();
    let err = run_named(
        "qc.rhai",
        "let r = rig(QC); let low = measure_frf(r, #{ lo: 0.5, hi: 15.0, rms: 0.0005 });
         identify(r, low.frf, band_noise(r, #{ lo: 0.5, hi: 15.0, rms: 0.005 }), #{ model: MODEL, degree: 3 })",
        &[&format!("QC={qc}"), &models[1]],
    )
    .error();
    assert!(err.contains("square rig") && err.contains("1 drives and 2 responses"), "{err}");
}
