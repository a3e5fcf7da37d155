//! The study commands on rigs with several channels, end to end on the bundled two-actuator FMU
//! (models/two_actuator.fmu, built by `cargo run --release -p fmu-pack -- two_actuator`) and
//! the quarter car (models/quarter_car.fmu): target, iterate with its files, frf's matrix
//! table, and bad arguments.

use crate::cli_support;

use std::path::Path;

use cli_support::{built, convergence, exits, fail, iterate, models, runner, succeed};
use runner_core::signal::{PeriodicNoise, RandomSpec, rms, signal_rng};
use runner_study::csv_io::Record;
use runner_study::exit::RUNS_USED_UP;

/// Rms over channels of the channel fractional errors |y^D − y| / |y^D| (the MIMO error).
fn mimo_error(target: &[Vec<f64>], y: &[Vec<f64>]) -> f64 {
    let per: Vec<f64> = target
        .iter()
        .zip(y)
        .map(|(t, y)| {
            let e: f64 = t.iter().zip(y).map(|(a, b)| (a - b) * (a - b)).sum();
            (e / t.iter().map(|v| v * v).sum::<f64>()).sqrt()
        })
        .collect();
    (per.iter().map(|e| e * e).sum::<f64>() / per.len() as f64).sqrt()
}

/// `runner target` drives channel c with the periodic noise of seed + c; `runner iterate
/// --method conventional` converges below 1% by run 9 at drive rms 0.03 m and writes
/// convergence.csv, the best drive as CSV and RPC III with both channels, and the report; the
/// best drive CSV, simulated again, reproduces the reported best error.
#[test]
fn target_then_conventional_iteration_on_the_two_actuator_rig() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.csv");
    succeed(runner(&[
        &"target", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--seed", &"7", &"--out", &target,
    ]));
    let drive = Record::read(&dir.path().join("target.drive.csv")).unwrap();
    assert_eq!(drive.names, ["drive_front", "drive_rear"]);
    let mut generator = PeriodicNoise::new(2048, 64.0, &RandomSpec::white(0.1, 6.0, 0.03)).unwrap();
    for (c, d) in drive.data.iter().enumerate() {
        let expected = generator.generate(&mut signal_rng(7 + c as u64));
        let worst = d.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-15, "channel {c}: drive differs from seed 7 + {c} by {worst}");
        assert!((rms(d) - 0.03).abs() < 1e-9);
    }
    let t = Record::read(&target).unwrap();
    assert_eq!(t.names, ["y_front", "y_rear"]);
    assert_eq!(t.units, [Some("m".to_owned()), Some("m".to_owned())]);

    let out = dir.path().join("it");
    let stdout = exits(
        iterate(&rig, &target, &out, &["--band", "0.1:6", "--method", "conventional", "--tol", "0"]),
        RUNS_USED_UP,
    );
    println!("{stdout}");
    assert!(stdout.contains("y_front %") && stdout.contains("y_rear %"), "{stdout}");
    let convergence = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    let mut lines = convergence.lines();
    assert_eq!(lines.next(), Some("run,error_percent,y_front_error_percent,y_rear_error_percent"));
    let errors: Vec<f64> = lines.map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert_eq!(errors.len(), 10, "{convergence}");
    assert_eq!(errors[0], 100.0);
    assert!(errors[9] < 1.0, "run 9: {}%", errors[9]);
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "not monotone: {errors:?}");

    let best = Record::read(&out.join("best_drive.csv")).unwrap();
    assert_eq!(best.names, ["drive_front", "drive_rear"]);
    assert_eq!(best.units, [Some("m".to_owned()), Some("m".to_owned())]);
    assert_eq!(best.time.len(), 2048);
    let drv = runner_study::rpc3::read(out.join("best_drive.drv")).unwrap();
    assert_eq!(drv.channels.len(), 2);
    assert_eq!(drv.channels[1].name, "drive_rear");
    assert!((drv.dt - 1.0 / 64.0).abs() < 1e-12);
    for (ch, csv) in drv.channels.iter().zip(&best.data) {
        let peak = csv.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = ch.data.iter().zip(csv).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < peak / 30_000.0, "{}: 16-bit quantisation {worst} of peak {peak}", ch.name);
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("Convergence") && html.contains("y_rear"));
    assert!(out.join("convergence.svg").exists());

    let replay = dir.path().join("replay.csv");
    succeed(runner(&[
        &"simulate",
        &"--rig",
        &rig,
        &"--drive",
        &out.join("best_drive.csv"),
        &"--mode",
        &"periodic",
        &"--out",
        &replay,
    ]));
    let y = Record::read(&replay).unwrap();
    let best_percent = errors[1..].iter().copied().fold(f64::MAX, f64::min);
    let again = 100.0 * mimo_error(&t.data, &y.data);
    assert!(
        (again - best_percent).abs() < 1e-6 * best_percent.max(1e-3),
        "replayed {again}% vs reported {best_percent}%"
    );
}

/// `runner frf` on the two-actuator rig writes the FRF matrix table: four entries, coherence per
/// output, condition number; on the near-linear rig (rms 0.003 m) the coherence is near 1 and
/// the lowest bin matches the rigid-beam kinematics.
#[test]
fn frf_writes_the_matrix_table() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("frf.csv");
    let stdout = succeed(runner(&[&"frf", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.003", &"--out", &csv]));
    println!("{stdout}");
    let table = std::fs::read_to_string(&csv).unwrap();
    let mut lines = table.lines();
    assert_eq!(
        lines.next().unwrap(),
        "frequency [Hz],|H y_front/drive_front|,phase y_front/drive_front [deg],|fit y_front/drive_front|,\
         fit phase y_front/drive_front [deg],|H y_front/drive_rear|,phase y_front/drive_rear [deg],\
         |fit y_front/drive_rear|,fit phase y_front/drive_rear [deg],|H y_rear/drive_front|,\
         phase y_rear/drive_front [deg],|fit y_rear/drive_front|,fit phase y_rear/drive_front [deg],\
         |H y_rear/drive_rear|,phase y_rear/drive_rear [deg],|fit y_rear/drive_rear|,\
         fit phase y_rear/drive_rear [deg],coherence y_front,coherence y_rear,condition"
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(rows.len() > 150, "{} rows", rows.len());
    for r in &rows {
        assert_eq!(r.len(), 20);
        assert!(r[0] >= 0.1 && r[0] <= 6.0);
        assert!(r[17] > 0.99 && r[18] > 0.99, "coherence at {} Hz: {} {}", r[0], r[17], r[18]);
        assert!(r[19] >= 1.0 && r[19] < 100.0, "condition at {} Hz: {}", r[0], r[19]);
    }
    // Near DC the beam follows the actuators rigidly: z + aθ = u_f, z − bθ = u_r, so
    // y_front = z + p_f θ = ((b + p_f) u_f + (a − p_f) u_r) / (a + b) and y_rear likewise, with
    // a = 1.2, b = 1.5, p_f = 1.6, p_r = 1.9: diagonal 3.1/2.7, off-diagonal −0.4/2.7.
    let first = &rows[0];
    let (diag, off) = (3.1 / 2.7, 0.4 / 2.7);
    // and the 3/4 fit of the diagonal entries follows H1 there
    for e in [1, 13] {
        assert!((first[e + 2] / first[e] - 1.0).abs() < 0.01, "fit of entry {e}: {first:?}");
    }
    for (gain, phase, expected, expected_phase) in
        [(1, 2, diag, 0.0), (5, 6, off, 180.0), (9, 10, off, 180.0), (13, 14, diag, 0.0)]
    {
        let g: f64 = first[gain];
        // within 1% of the diagonal gain (the 2 Hz mode adds ~(0.125/2)² at the first bin)
        assert!((g - expected).abs() < 0.01 * diag, "entry {gain} at {} Hz: {g} vs {expected}", first[0]);
        assert!((first[phase].abs() - expected_phase).abs() < 1.0, "phase {}: {}", phase, first[phase]);
    }
}

/// An SVG file as a parser reads it: the root is `<svg>` with a size and drawn content.
fn assert_valid_svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{}", path.display());
    for attr in ["width", "height"] {
        let v: f64 = root.attribute(attr).and_then(|v| v.parse().ok()).unwrap_or(0.0);
        assert!(v > 100.0, "{}: {attr} {v}", path.display());
    }
    let drawn = root.descendants().filter(|n| matches!(n.tag_name().name(), "polyline" | "path" | "line")).count();
    assert!(drawn > 10, "{}: {drawn} drawn elements", path.display());
    text
}

/// `runner frf` on a rig with several channels writes the FRF-matrix figure beside the table:
/// one panel per entry with raw H1 and the rational fit, the units in the axis labels.
#[test]
fn frf_writes_the_matrix_figure() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("frf.csv");
    let stdout = succeed(runner(&[&"frf", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--out", &csv]));
    assert!(stdout.contains("frf.svg"), "{stdout}");
    let svg = assert_valid_svg(&dir.path().join("frf.svg"));
    for text in ["y_front / drive_front", "y_rear / drive_rear", "raw H1", "rational fit", "|H| [m/m]", "condition"] {
        assert!(svg.contains(text), "frf.svg lacks {text:?}");
    }
}

/// `--method sysid --ident sine` on the two-actuator FMU: the identification is the sine at
/// 1.4 Hz moved to 45/32 Hz on both drives, the q coefficients are printed and in the report,
/// and the report carries every figure (convergence, FRF matrix, q_ij per drive and response,
/// target against achieved per response channel, the best drives) inlined, each also written as a valid SVG file.
#[test]
fn sysid_with_a_sine_identification_and_every_report_figure() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--out", &target]));
    let out = dir.path().join("it");
    let options = ["--band", "0.1:6", "--method", "sysid", "--ident", "sine", "--tol", "0"];
    let stdout = exits(iterate(&rig, &target, &out, &options), RUNS_USED_UP);
    println!("{stdout}");
    assert!(stdout.contains("identification sine: 1.4 Hz asked, 1.40625 Hz used"), "{stdout}");
    assert!(stdout.contains("drive_front") && stdout.contains("a3"), "{stdout}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("Identified nonlinearity") && html.contains("sine of amplitude 0.042426 at 1.40625 Hz"));
    let figures = [
        "convergence.svg",
        "frf.svg",
        "nonlinearity_0_drive_front_0_y_front.svg",
        "nonlinearity_0_drive_front_1_y_rear.svg",
        "nonlinearity_1_drive_rear_0_y_front.svg",
        "nonlinearity_1_drive_rear_1_y_rear.svg",
        "time_history_0_y_front.svg",
        "time_history_1_y_rear.svg",
        "time_history_drives.svg",
    ];
    for f in figures {
        assert_valid_svg(&out.join(f));
    }
    assert_eq!(html.matches("<figure").count(), figures.len(), "figures inlined in report.html");
    assert!(html.contains("0.0–8.0 s of the 32.0 s record"), "time-history caption names the window");
    let e = convergence(&out);
    println!("sine identification: error % per run {e:?}");
    // Near the solution sysid's model is the rig's inverse to first order, so each run multiplies
    // the error by 1 − λ = 0.5, give or take the model error (0.4–0.6). The first runs' drives
    // leave the range the sine identified q over, so they contract less; from run 4 on they do not.
    assert!(e.windows(2).all(|w| w[1] < w[0]), "the error must fall every run: {e:?}");
    for run in 4..9 {
        let ratio = e[run + 1] / e[run];
        assert!((0.4..=0.6).contains(&ratio), "run {} / run {run} = {ratio}: {e:?}", run + 1);
    }
}

/// Multi-channel arguments the MIMO path cannot honour, and `--method inverse` on a SISO rig,
/// are clear errors naming the argument and the rig.
#[test]
fn bad_arguments_name_the_argument() {
    if !built("two_actuator") || !built("quarter_car") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("travel_only.yaml");
    std::fs::write(
        &one,
        format!(
            "fmu: {}\nsample_rate: 128\nrecord_length: 1024\ndrive:\n  - {{ name: road, variable: road, unit: m, limits: {{ peak: 0.1 }} }}\nresponse:\n  - {{ name: travel, variable: travel, unit: m }}\n",
            models().join("quarter_car.fmu").display()
        ),
    )
    .unwrap();
    let target = dir.path().join("t.csv");
    succeed(runner(&[&"target", &"--rig", &one, &"--band", &"0.5:15", &"--rms", &"0.005", &"--out", &target]));
    // The inverse method is the 1 × 1 case on a one-channel rig (G = 1/H2): it runs and improves.
    let one_out = dir.path().join("o");
    let stdout = exits(iterate(&one, &target, &one_out, &["--band", "0.5:15", "--method", "inverse"]), RUNS_USED_UP);
    assert!(stdout.contains("convergence (inverse"), "{stdout}");
    let errors = convergence(&one_out);
    assert!(errors[9] < 0.5 * errors[1], "{errors:?}");

    let rig = models().join("two_actuator.yaml");
    let t2 = dir.path().join("t2.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--out", &t2]));
    let out = dir.path().join("o2");
    for (flag, extra) in [
        ("--degree auto", &["--degree", "auto", "--sysid-rate-of", "y_front"][..]),
        ("--ident-rms", &["--ident", "sine", "--ident-rms", "0.02"]),
        ("--ident-seed", &["--ident", "sine", "--ident-seed", "3"]),
        ("--ident-amplitude", &["--ident-amplitude", "0.04"]),
        ("--ident-frequency", &["--ident", "random", "--ident-frequency", "2"]),
    ] {
        let options = [&["--band", "0.1:6", "--method", "sysid"][..], extra].concat();
        let err = fail(iterate(&rig, &t2, &out, &options));
        assert!(err.contains(flag), "{flag}: {err}");
    }
    // With static polynomials the degree may be chosen by BIC; the report says so.
    let auto = dir.path().join("auto");
    let stdout = exits(
        iterate(&rig, &t2, &auto, &["--band", "0.1:6", "--method", "sysid", "--degree", "auto", "--tol", "0"]),
        RUNS_USED_UP,
    );
    println!("{stdout}");
    let run9 = convergence(&auto)[9];
    assert!(run9 < 0.2, "sysid, degree by BIC, run 9: {run9}%");
    assert!(std::fs::read_to_string(auto.join("report.html")).unwrap().contains("chosen by BIC up to 7"));
    let f = dir.path().join("f.csv");
    let err = fail(runner(&[&"frf", &"--rig", &rig, &"--band", &"0.1:6", &"--mode", &"continuous", &"--out", &f]));
    assert!(err.contains("--mode continuous") && err.contains("two_actuator.yaml"), "{err}");
    let err = fail(runner(&[&"frf", &"--rig", &rig, &"--band", &"0.1:6", &"--frames", &"1", &"--out", &f]));
    assert!(err.contains("--frames 1"), "{err}");
}

/// The quarter car through models/quarter_car.yaml (road → body_acc, travel): Broyden on the
/// least-squares C_h⁺ converges below 0.5% by run 9 at road rms 5 mm (measured 0.12%), and the
/// drive files carry the one road channel.
#[test]
fn broyden_on_the_quarter_car_rig() {
    if !built("quarter_car") {
        return;
    }
    let rig = models().join("quarter_car.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("road.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--band", &"0.5:15", &"--rms", &"0.005", &"--out", &target]));
    assert_eq!(Record::read(&target).unwrap().names, ["body_acc", "travel"]);
    let out = dir.path().join("it");
    let options = ["--band", "0.5:15", "--fit-num", "4", "--fit-den", "4", "--method", "broyden", "--tol", "0"];
    let stdout = exits(iterate(&rig, &target, &out, &options), RUNS_USED_UP);
    println!("{stdout}");
    let run9 = convergence(&out)[9];
    assert!(run9 < 0.5, "run 9: {run9}%");
    assert_eq!(runner_study::rpc3::read(out.join("best_drive.drv")).unwrap().channels.len(), 1);
    assert_eq!(Record::read(&out.join("best_drive.csv")).unwrap().names, ["road"]);
}

/// Resume and line search on a multichannel rig: an iteration stopped after 4 runs and resumed
/// to 9 writes the same records as 9 runs at once (Broyden's state is rebuilt from the records);
/// `--line-search` runs and says so in the report.
#[test]
fn resume_and_line_search_on_the_two_actuator_rig() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--out", &target]));
    let broyden = |out: &Path, runs: &str, extra: &[&str]| {
        let options = [&["--band", "0.1:6", "--method", "broyden", "--tol", "0", "--runs", runs][..], extra].concat();
        exits(iterate(&rig, &target, out, &options), RUNS_USED_UP)
    };
    let (whole, cut) = (dir.path().join("whole"), dir.path().join("cut"));
    broyden(&whole, "9", &[]);
    broyden(&cut, "4", &[]);
    assert!(!cut.join("drive_005.csv").exists());
    broyden(&cut, "9", &["--resume"]);
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    for file in ["convergence.csv", "drive_009.csv", "response_009.csv", "best_drive.csv"] {
        assert_eq!(read(&whole, file), read(&cut, file), "{file}");
    }
    assert!(read(&cut, "drive_001.csv").starts_with("time [s],drive_front [m],drive_rear [m]\n"));
    assert!(read(&cut, "report.html").contains("resumed"));

    let searched = dir.path().join("search");
    let stdout = broyden(&searched, "9", &["--line-search"]);
    println!("{stdout}");
    let run9 = convergence(&searched)[9];
    assert!(run9 < 1.0, "line search, run 9: {run9}%");
    assert!(read(&searched, "report.html").contains("backtracking line search"));
}
