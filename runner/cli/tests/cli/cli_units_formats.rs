//! Units, file formats and time columns end to end on the bundled Duffing FMU (issue 14):
//! drive files in mm, inches or without a unit are converted into the rig's units; a rig unit
//! that contradicts the FMU's is refused; `simulate` and `target` read and write RPC III by
//! extension and `simulate --drive best_drive.drv` reproduces the iteration's best response;
//! time columns printed with `%.6f`, `%.4f` or `%.9g` are accepted, an irregular one is refused
//! naming its line; `--csv-style fmpy` writes plain headers with a `.units` side note.

use crate::cli_support;

use std::path::{Path, PathBuf};

use cli_support::{built, fail, models, runner, succeed, text};
use runner_study::csv_io::Record;
use runner_study::records::{column, read_columns};
use runner_study::time_history::{Channel, TimeHistory};

fn fmu() -> PathBuf {
    models().join("duffing.fmu")
}

/// The paper rig at `fs` with cubic stiffness 0.4; `drive_unit` / `response_unit` as YAML text
/// (`unit: m`, or empty to leave the unit to the FMU).
fn rig_with(dir: &Path, name: &str, fs: f64, drive_unit: &str, response_unit: &str) -> PathBuf {
    let path = dir.join(name);
    let yaml = format!(
        "fmu: {}\nsample_rate: {fs}\nrecord_length: 512\ndrive:\n  - {{ name: drive, variable: drive, {drive_unit} limits: {{ peak: 10.0, rate: 200.0 }} }}\nresponse:\n  - {{ name: y, variable: y {response_unit} }}\nparameters:\n  kp: 0.4\n",
        fmu().display()
    );
    std::fs::write(&path, yaml).unwrap();
    path
}

fn rig(dir: &Path) -> PathBuf {
    rig_with(dir, "duffing.yaml", 64.0, "unit: m,", ", unit: m")
}

/// A smooth drive in metres, peak about 2 m.
fn drive_m(n: usize, fs: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            1.5 * (2.0 * std::f64::consts::PI * 0.7 * t).sin()
                + 0.5 * (2.0 * std::f64::consts::PI * 2.3 * t + 1.0).sin()
        })
        .collect()
}

fn write_drive(path: &Path, unit: Option<&str>, data: Vec<f64>, fs: f64) {
    let time = (0..data.len()).map(|i| i as f64 / fs).collect();
    Record { names: vec!["drive".into()], units: vec![unit.map(str::to_owned)], time, data: vec![data] }
        .write(path)
        .unwrap();
}

/// `runner simulate` of `drive` on `rig`; returns (response y, stderr).
fn simulate(rig: &Path, drive: &Path, out: &Path, extra: &[&str]) -> (Vec<f64>, String) {
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out];
    args.extend(extra.iter().map(|a| a as &dyn AsRef<std::ffi::OsStr>));
    let output = runner(&args);
    let stderr = text(&output.stderr);
    succeed(output);
    let y = if out.extension().is_some_and(|e| e == "csv") {
        runner_study::record_io::read(out).unwrap().record.data[0].clone()
    } else {
        runner_study::rpc3::read(out).unwrap().channels[0].data.clone()
    };
    (y, stderr)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn peak(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn drives_in_mm_inches_or_without_a_unit_are_converted_to_the_rigs_metres() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = rig(dir.path());
    let x = drive_m(512, 64.0);
    let m = dir.path().join("drive_m.csv");
    write_drive(&m, Some("m"), x.clone(), 64.0);
    let (y_m, _) = simulate(&rig, &m, &dir.path().join("y_m.csv"), &[]);
    assert!(peak(&y_m) > 0.5, "the drive moves the rig");

    let mm = dir.path().join("drive_mm.csv");
    write_drive(&mm, Some("mm"), x.iter().map(|v| v * 1000.0).collect(), 64.0);
    let (y_mm, stderr) = simulate(&rig, &mm, &dir.path().join("y_mm.csv"), &[]);
    assert!(max_diff(&y_mm, &y_m) <= 1e-12, "mm drive: {}", max_diff(&y_mm, &y_m));
    let note =
        format!("note: {}: column 'drive' converted from mm to m (÷ 1000), the drive channel's unit", mm.display());
    assert!(stderr.contains(&note), "{stderr}");
    assert!(!stderr.contains("clipped"), "a mm drive must not be clipped as if it were metres: {stderr}");

    let inch = dir.path().join("drive_in.csv");
    write_drive(&inch, Some("in"), x.iter().map(|v| v / 0.0254).collect(), 64.0);
    let (y_in, stderr) = simulate(&rig, &inch, &dir.path().join("y_in.csv"), &[]);
    assert!(max_diff(&y_in, &y_m) <= 1e-12, "inch drive: {}", max_diff(&y_in, &y_m));
    assert!(stderr.contains("column 'drive' converted from in to m (× 0.0254)"), "{stderr}");

    let bare = dir.path().join("drive_bare.csv");
    write_drive(&bare, None, x.clone(), 64.0);
    let (y_bare, stderr) = simulate(&rig, &bare, &dir.path().join("y_bare.csv"), &[]);
    assert_eq!(y_bare, y_m);
    let note = format!("note: {}: column 'drive' has no unit; taken as the drive channel's unit 'm'", bare.display());
    assert!(stderr.contains(&note), "{stderr}");
    // --quiet keeps notes off
    let out =
        runner(&[&"--quiet", &"simulate", &"--rig", &rig, &"--drive", &bare, &"--out", &dir.path().join("q.csv")]);
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));

    // the response file carries the channel's unit
    let response = Record::read(&dir.path().join("y_mm.csv")).unwrap();
    assert_eq!((response.names.clone(), response.units.clone()), (vec!["y".to_owned()], vec![Some("m".to_owned())]));
}

#[test]
fn incompatible_or_unknown_column_units_are_errors_naming_file_column_and_units() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = rig(dir.path());
    let x = drive_m(64, 64.0);
    let seconds = dir.path().join("drive_s.csv");
    write_drive(&seconds, Some("s"), x.clone(), 64.0);
    let out = dir.path().join("y.csv");
    let err = fail(runner(&[&"simulate", &"--rig", &rig, &"--drive", &seconds, &"--out", &out]));
    let want = format!(
        "{}:1: column 'drive': unit 's' (time) is incompatible with the unit 'm' (length) of drive channel 'drive'",
        seconds.display()
    );
    assert!(err.contains(&want), "{err}");
    let furlong = dir.path().join("drive_furlong.csv");
    write_drive(&furlong, Some("furlong"), x, 64.0);
    let err = fail(runner(&[&"simulate", &"--rig", &rig, &"--drive", &furlong, &"--out", &out]));
    assert!(
        err.contains("column 'drive': unit 'furlong' cannot be converted to the unit 'm' of drive channel 'drive': 'furlong' is not a unit the runner knows"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn a_rig_unit_that_contradicts_the_fmus_is_refused_and_a_missing_one_comes_from_the_fmu() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let drive = dir.path().join("drive.csv");
    write_drive(&drive, Some("m"), drive_m(64, 64.0), 64.0);
    let out = dir.path().join("y.csv");

    let seconds = rig_with(dir.path(), "s.yaml", 64.0, "unit: m,", ", unit: s");
    let err = fail(runner(&[&"simulate", &"--rig", &seconds, &"--drive", &drive, &"--out", &out]));
    let want = format!(
        "{}: response channel 'y': unit 's' (time) is incompatible with the unit 'm' (length) of FMU variable 'y' in {}; \
         write unit: m or leave the unit out to use the FMU's",
        seconds.display(),
        fmu().display()
    );
    assert!(err.contains(&want), "{err}");

    let mm = rig_with(dir.path(), "mm.yaml", 64.0, "unit: mm,", ", unit: m");
    let err = fail(runner(&[&"simulate", &"--rig", &mm, &"--drive", &drive, &"--out", &out]));
    let want = format!(
        "drive channel 'drive': unit 'mm' differs from the unit 'm' of FMU variable 'drive' in {}; the runner sends and \
         reads the FMU's values as they are, limits included, so write unit: m and give the limits in m (drive and \
         target files in mm are converted when read)",
        fmu().display()
    );
    assert!(err.contains(&want), "{err}");
    assert!(!out.exists());

    // no unit in the rig file: the FMU's
    let none = rig_with(dir.path(), "none.yaml", 64.0, "", "");
    let mm_drive = dir.path().join("drive_mm.csv");
    write_drive(&mm_drive, Some("mm"), drive_m(64, 64.0).iter().map(|v| v * 1e3).collect(), 64.0);
    simulate(&none, &mm_drive, &out, &[]);
    assert_eq!(Record::read(&out).unwrap().units, [Some("m".to_owned())]);
}

#[test]
fn simulate_and_target_read_and_write_rpc3_by_extension() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rig = rig(d);
    let x = drive_m(512, 64.0);
    let csv = d.join("drive.csv");
    write_drive(&csv, Some("m"), x.clone(), 64.0);
    let (y_csv, _) = simulate(&rig, &csv, &d.join("y.csv"), &[]);

    // a 32-bit drive file in mm, as a controller might hold it: converted, and the response
    // is the CSV one to float rounding; out as 16-bit .rsp, to its quantisation
    let drv = d.join("drive_mm.drv");
    let history =
        TimeHistory::new(1.0 / 64.0, vec![Channel::new("drive", "mm", x.iter().map(|v| v * 1e3).collect())]).unwrap();
    runner_study::rpc3::write(
        &drv,
        &history,
        &runner_study::rpc3::WriteOptions {
            data_type: runner_study::rpc3::DataType::FloatingPoint,
            ..Default::default()
        },
    )
    .unwrap();
    let rsp = d.join("y.rsp");
    let (y_rsp, stderr) = simulate(&rig, &drv, &rsp, &[]);
    assert!(stderr.contains("channel 1 'drive' (UNITS.CHAN_1) converted from mm to m (÷ 1000)"), "{stderr}");
    let stored = runner_study::rpc3::read(&rsp).unwrap();
    assert_eq!((stored.dt, stored.channels[0].name.as_str(), stored.channels[0].unit.as_str()), (1.0 / 64.0, "y", "m"));
    let half_count = 0.5 * peak(&y_csv) / f64::from(runner_study::rpc3::INT_FULL_SCALE);
    assert!(max_diff(&y_rsp, &y_csv) <= half_count * 1.01 + 1e-6 * peak(&y_csv), "{}", max_diff(&y_rsp, &y_csv));
    // the same drive to CSV: exact to the drive's float storage
    let (y_from_drv, _) = simulate(&rig, &drv, &d.join("y_drv.csv"), &[]);
    assert!(max_diff(&y_from_drv, &y_csv) <= 1e-6 * peak(&y_csv));
    // --float: 32-bit response
    let (y_float, _) = simulate(&rig, &csv, &d.join("y_float.rsp"), &["--float"]);
    assert!(max_diff(&y_float, &y_csv) <= 1e-7 * peak(&y_csv));
    assert_eq!(&std::fs::read(d.join("y_float.rsp")).unwrap()[..6], b"FORMAT");

    // target --out t.rsp writes RPC III target and drive (t.drive.drv), same as the CSV ones
    succeed(runner(&[&"target", &"--rig", &rig, &"--record-length", &"256", &"--out", &d.join("t.csv")]));
    let stdout = succeed(runner(&[&"target", &"--rig", &rig, &"--record-length", &"256", &"--out", &d.join("t.rsp")]));
    assert!(stdout.contains("t.drive.drv (RPC III, 16-bit integers"), "{stdout}");
    for (rpc, csv, name) in [("t.rsp", "t.csv", "y"), ("t.drive.drv", "t.drive.csv", "drive")] {
        let stored = runner_study::rpc3::read(d.join(rpc)).unwrap();
        let want = Record::read(&d.join(csv)).unwrap();
        assert_eq!(
            (stored.len(), stored.channels[0].name.as_str(), stored.channels[0].unit.as_str()),
            (256, name, "m")
        );
        let half_count = 0.5 * peak(&want.data[0]) / f64::from(runner_study::rpc3::INT_FULL_SCALE);
        assert!(max_diff(&stored.channels[0].data, &want.data[0]) <= half_count * (1.0 + 1e-9), "{rpc}");
    }
    // a DELTA_T that is not the rig's, and RPC III bytes behind a .csv name
    let slow = d.join("slow.drv");
    let history = TimeHistory::new(1.0 / 32.0, vec![Channel::new("drive", "m", x.clone())]).unwrap();
    runner_study::rpc3::write(&slow, &history, &Default::default()).unwrap();
    let err = fail(runner(&[&"simulate", &"--rig", &rig, &"--drive", &slow, &"--out", &d.join("o.csv")]));
    assert!(err.contains("DELTA_T = 0.03125 s (32 Hz) does not match the rig's sample rate 64 Hz"), "{err}");
    let disguised = d.join("disguised.csv");
    std::fs::copy(&slow, &disguised).unwrap();
    let err = fail(runner(&[&"simulate", &"--rig", &rig, &"--drive", &disguised, &"--out", &d.join("o.csv")]));
    assert!(err.contains("not a CSV text file") && err.contains("it looks like an RPC III file"), "{err}");
    let err = fail(runner(&[&"simulate", &"--rig", &rig, &"--drive", &csv, &"--out", &d.join("o.xlsx")]));
    assert!(err.contains("cannot tell the format from the extension"), "{err}");
}

#[test]
fn simulate_of_the_best_drive_drv_reproduces_the_recorded_best_response() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rig = rig(d);
    let target = d.join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--record-length", &"512", &"--out", &target]));
    let out = d.join("study");
    let result = cli_support::iterate(&rig, &target, &out, &["--method", "conventional", "--runs", "4"]);
    assert!(matches!(result.status.code(), Some(0 | 5)), "{}", text(&result.stderr));
    let conv = out.join("convergence.csv");
    let (h, mut c) = read_columns(&conv).unwrap();
    let errors = column(&conv, &h, &mut c, "error_percent").unwrap();
    let best = (1..errors.len()).min_by(|a, b| errors[*a].total_cmp(&errors[*b])).unwrap();
    let recorded = out.join(format!("response_{best:03}.csv"));
    let (h, mut c) = read_columns(&recorded).unwrap();
    let recorded = column(&recorded, &h, &mut c, "y").unwrap();

    let periodic = ["--mode", "periodic", "--lead-in", "2"];
    // the CSV best drive reproduces it exactly, the 16-bit .drv to its quantisation
    let (y_csv, _) = simulate(&rig, &out.join("best_drive.csv"), &d.join("best.csv"), &periodic);
    assert!(max_diff(&y_csv, &recorded) <= 1e-12, "{}", max_diff(&y_csv, &recorded));
    let (y_drv, _) = simulate(&rig, &out.join("best_drive.drv"), &d.join("best_drv.csv"), &periodic);
    let drv = runner_study::rpc3::read(out.join("best_drive.drv")).unwrap();
    let half_count = 0.5 * peak(&drv.channels[0].data) / f64::from(runner_study::rpc3::INT_FULL_SCALE);
    let diff = max_diff(&y_drv, &recorded);
    println!("best run {best}: max |y(best_drive.drv) - y recorded| = {diff:.3e} (drive half count {half_count:.3e})");
    assert!(diff <= 20.0 * half_count, "{diff} > 20 × {half_count}");
    assert!(diff < 1e-4 * peak(&recorded));
}

/// `%.9g` for 1000 <= t < 10000: five decimals, trailing zeros dropped.
fn g9(t: f64) -> String {
    let s = format!("{t:.5}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

fn write_printed(path: &Path, n: usize, fs: f64, t0: f64, print: impl Fn(f64) -> String) -> Vec<f64> {
    let x = drive_m(n, fs);
    let rows: String = (0..n).map(|i| format!("{},{}\n", print(t0 + i as f64 / fs), x[i])).collect();
    std::fs::write(path, format!("time,drive [m]\n{rows}")).unwrap();
    x
}

#[test]
fn time_columns_printed_to_their_precision_are_accepted_and_irregular_ones_refused() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rig64 = rig(d);
    let rig300 = rig_with(d, "r300.yaml", 300.0, "unit: m,", ", unit: m");
    type Case<'a> = (&'a str, &'a PathBuf, f64, f64, Box<dyn Fn(f64) -> String>);
    let cases: [Case; 3] = [
        ("f6_300.csv", &rig300, 300.0, 0.0, Box::new(|t| format!("{t:.6}"))),
        ("f4_64.csv", &rig64, 64.0, 0.0, Box::new(|t| format!("{t:.4}"))),
        ("g9_1000s.csv", &rig300, 300.0, 1000.0, Box::new(g9)),
    ];
    for (name, rig, fs, t0, print) in cases {
        let path = d.join(name);
        write_printed(&path, 900, fs, t0, print);
        let out = d.join(format!("y_{name}"));
        simulate(rig, &path, &out, &[]);
        let y = Record::read(&out).unwrap();
        assert_eq!(y.time.len(), 900, "{name}");
        assert!((y.time[899] - (t0 + 899.0 / fs)).abs() < 1e-6 / fs, "{name}: time {}", y.time[899]);
    }
    // one time 3% of a sample off: refused naming its line
    let irregular = d.join("irregular.csv");
    write_printed(&irregular, 300, 64.0, 0.0, |t| {
        if (t * 64.0 - 150.0).abs() < 1e-9 { format!("{:.6}", t + 0.03 / 64.0) } else { format!("{t:.6}") }
    });
    let err = fail(runner(&[&"simulate", &"--rig", &rig64, &"--drive", &irregular, &"--out", &d.join("o.csv")]));
    let want = format!("{}:152: time 2.344219 is ", irregular.display());
    assert!(err.contains(&want) && err.contains("irregular beyond its printed precision"), "{err}");
    // a 300 Hz file on the 64 Hz rig
    let fast = d.join("fast.csv");
    write_printed(&fast, 300, 300.0, 0.0, |t| format!("{t:.6}"));
    let err = fail(runner(&[&"simulate", &"--rig", &rig64, &"--drive", &fast, &"--out", &d.join("o.csv")]));
    assert!(err.contains("not at the rig's sample rate 64 Hz"), "{err}");
}

#[test]
fn fmpy_style_csv_has_plain_names_and_a_units_side_note_the_runner_reads_back() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rig = rig(d);
    let drive = d.join("drive.csv");
    write_drive(&drive, Some("mm"), drive_m(128, 64.0).iter().map(|v| v * 1e3).collect(), 64.0);
    let out = d.join("y.csv");
    let stdout =
        succeed(runner(&[&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out, &"--csv-style", &"fmpy"]));
    assert!(stdout.contains("(fmpy-style CSV, units in"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("time,y\n0.0,0.0\n"), "{text}");
    let note = std::fs::read_to_string(d.join("y.csv.units")).unwrap();
    assert!(note.contains("\ntime = s\ny = m\n"), "{note}");
    let back = Record::read(&out).unwrap();
    assert_eq!(back.units, [Some("m".to_owned())]);
    // convert keeps the unit into RPC III
    succeed(runner(&[&"convert", &out, &d.join("y.rsp")]));
    assert_eq!(runner_study::rpc3::read(d.join("y.rsp")).unwrap().channels[0].unit, "m");
}
