//! `runner convert`: CSV ↔ RPC III round trips within the reported quantisation.

use crate::cli_support;

use cli_support::{runner, succeed};
use runner_study::csv_io::Record;

/// Two channels of 3000 samples at 64 Hz (not a whole number of RPC groups, so the pad matters).
fn record() -> Record {
    let n = 3000;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / 64.0).collect();
    let a = time.iter().map(|t| 2.5 * (1.3 * t).sin() + 0.3 * (7.1 * t).cos()).collect();
    let b = time.iter().map(|t| -400.0 * (0.2 * t).sin()).collect();
    Record {
        names: vec!["drive".into(), "force".into()],
        units: vec![Some("m".into()), Some("kN".into())],
        time,
        data: vec![a, b],
    }
}

#[test]
fn csv_to_drv_and_back_is_exact_to_the_quantisation() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, drv, back) = (dir.path().join("in.csv"), dir.path().join("out.drv"), dir.path().join("back.csv"));
    let original = record();
    original.write(&csv).unwrap();
    let stdout = succeed(runner(&[&"convert", &csv, &drv]));
    println!("{stdout}");
    assert!(stdout.contains("SHORT_INTEGER") && stdout.contains("quantisation"), "{stdout}");
    let history = runner_study::rpc3::read(&drv).unwrap();
    assert_eq!((history.len(), history.dt, history.channels[1].unit.as_str()), (3000, 1.0 / 64.0, "kN"));
    succeed(runner(&[&"convert", &drv, &back]));
    let round = Record::read(&back).unwrap();
    assert_eq!((round.names.clone(), round.units.clone()), (original.names.clone(), original.units.clone()));
    assert_eq!(round.time, original.time);
    for (c, (got, want)) in round.data.iter().zip(&original.data).enumerate() {
        let peak = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let half_count = 0.5 * peak / f64::from(runner_study::rpc3::INT_FULL_SCALE);
        let worst = got.iter().zip(want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= half_count * (1.0 + 1e-9), "channel {c}: {worst} > {half_count}");
        assert!(worst > 0.1 * half_count, "channel {c}: suspiciously exact, was it quantised?");
        // the reported maximum error is this one
        let row = stdout.lines().find(|l| l.starts_with(&original.names[c])).unwrap();
        let reported: f64 = row.split_whitespace().nth(3).unwrap().parse().unwrap();
        assert!((reported / worst - 1.0).abs() < 1e-2, "reported {reported}, measured {worst}");
    }

    // --float: 32-bit floats, error at f32 rounding.
    let rsp = dir.path().join("out.rsp");
    assert!(succeed(runner(&[&"convert", &"--float", &csv, &rsp])).contains("FLOATING_POINT"));
    succeed(runner(&[&"convert", &rsp, &back]));
    let round = Record::read(&back).unwrap();
    for (got, want) in round.data.iter().zip(&original.data) {
        assert!(got.iter().zip(want).all(|(a, b)| (a - b).abs() <= b.abs() * 1e-7 + 1e-30));
    }
}

#[test]
fn unknown_extension_and_bad_input_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("in.csv");
    record().write(&csv).unwrap();
    let out = runner(&[&"convert", &csv, &dir.path().join("out.xlsx")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("out.xlsx") && err.contains("extension"), "{err}");
    std::fs::write(&csv, "time,x\n0,1\n0.5,abc\n").unwrap();
    let out = runner(&[&"convert", &csv, &dir.path().join("o.drv")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("in.csv:3") && err.contains("abc"), "{err}");
    assert!(!dir.path().join("o.drv").exists());
}
