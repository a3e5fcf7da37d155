//! The script API against known answers, through the bundled Duffing FMU.

use crate::script_support;
use script_support::*;

#[test]
fn linear_rig_frf_has_the_analytic_natural_frequency_damping_and_stiffness() {
    if !fmu_built() {
        return;
    }
    let run =
        run_src("let r = rig(RIG, #{ kp: 0.0 });\nmeasure_frf(r, #{ rms: 0.1, frames: 10, seed: 1000, mass: 100.0 })");
    let m = run.ok();
    let (f_n, zeta, k) = (float(&m, "f_n"), float(&m, "zeta"), float(&m, "k"));
    // m = 100 kg, f_n = 1 Hz, ζ = 0.1: k = m (2π)² ≈ 3947.84 N/m (DESIGN.md). The fit sees the
    // first-order hold's sinc² on top of the continuous FRF, well under 1% in this band.
    assert!((f_n - 1.0).abs() < 0.01, "f_n = {f_n}");
    assert!((zeta - 0.1).abs() < 0.005, "zeta = {zeta}");
    assert!((k / (100.0 * (2.0 * std::f64::consts::PI).powi(2)) - 1.0).abs() < 0.02, "k = {k}");
    assert!(float(&m, "coherence_min") > 0.99);
}

#[test]
fn identify_on_k_prime_0_4_gets_a3_0_4_from_polynomial_and_from_the_cubic_model_script() {
    if !fmu_built() {
        return;
    }
    let cubic = root().join("scripts/nonlinearity/cubic.rhai").display().to_string();
    let src = format!(
        "let r = rig(RIG, #{{ kp: 0.4 }});
         let lin = measure_frf(r, #{{ rms: 0.1, seed: 1000 }});
         let x = sine(r, #{{ amplitude: 2.0, freq: 1.4 }});
         let p = identify(r, lin.frf, x, #{{ degree: 3, record: \"reduced\" }});
         let m = identify(r, lin.frf, x, #{{ model: \"{cubic}\", record: \"reduced\" }});
         #{{ poly: p.coefficients, model: m.coefficients, names: m.names, samples: p.samples, q1: p.nonlinearity.q(1.0) }}"
    );
    let run = run_src(&src);
    let m = run.ok();
    let poly = floats(&m, "poly");
    assert_eq!(poly.len(), 4);
    assert!((poly[3] - 0.4).abs() < 0.012, "a3 = {}", poly[3]);
    assert!(poly[0].abs() < 0.005 && poly[2].abs() < 0.005, "a0 = {}, a2 = {}", poly[0], poly[2]);
    // The model script fits the same cubic to the same points.
    for (a, b) in poly.iter().zip(floats(&m, "model")) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    assert_eq!(m["samples"].as_int().unwrap(), 2048 - 2 * 205);
    let q1 = float(&m, "q1");
    assert!((q1 - poly.iter().sum::<f64>()).abs() < 1e-12);
}

#[test]
fn sysid_iteration_converges_and_records_its_runs_in_the_output_subdirectory() {
    if !fmu_built() {
        return;
    }
    let run = run_src(
        "let r = rig(RIG, #{ kp: 0.4 });
         let t = simulate(r, band_noise(r, #{ rms: 1.0, seed: 1 }));
         let lin = measure_frf(r, #{ rms: 0.1, seed: 1000 });
         let id = identify(r, lin.frf, band_noise(r, #{ rms: 1.0, seed: 99 }), #{});
         let out = iterate(r, t, sysid(lin.frf, id.nonlinearity), #{ gain: 0.5, runs: 9, tol: 0.0, dir: \"sysid\" });
         out.check = error_percent(t, simulate(r, out.best_drive));
         iterate(r, t, sysid(lin.frf, id.nonlinearity), #{ gain: 0.5, runs: 4, tol: 0.0, dir: \"cut\" });
         let resumed = iterate(r, t, sysid(lin.frf, id.nonlinearity),
                               #{ gain: 0.5, runs: 9, tol: 0.0, dir: \"cut\", resume: true });
         out.resumed = resumed.errors;
         out",
    );
    let m = run.ok();
    let errors = floats(&m, "errors");
    assert_eq!(errors.len(), 10);
    assert_eq!(errors[0], 100.0);
    assert!(errors[9] < 0.2, "run 9: {}%", errors[9]);
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    assert_eq!(m["stop"].clone().into_string().unwrap(), "runs used up: the tolerance was not reached");
    assert_eq!(m["outcome"].clone().into_string().unwrap(), "runs used up");
    assert!(m["improved"].as_bool().unwrap());
    assert!(m["true_errors"].is_unit());
    // The best drive really gives the best error.
    assert!((float(&m, "check") - float(&m, "best_error")).abs() < 1e-9);
    let dir = run.out().join("sysid");
    for f in ["convergence.csv", "target.csv", "best_drive.csv", "drive_009.csv", "response_009.csv"] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // 4 runs, then resumed to 9 from the records: the same errors as 9 runs at once.
    assert_eq!(floats(&m, "resumed"), errors);
    let read = |d: &str| std::fs::read_to_string(run.out().join(d).join("drive_009.csv")).unwrap();
    assert_eq!(read("cut"), read("sysid"));
    for (source, expected) in [
        ("iterate(r, t, conventional(lin.frf), #{ resume: true })", "needs the 'dir'"),
        ("iterate(r, t, conventional(lin.frf), #{ resume: true, dir: \"empty\" })", "holds no iteration records"),
    ] {
        let src = format!(
            "let r = rig(RIG); let t = simulate(r, band_noise(r, #{{ rms: 0.1, seed: 1 }}));
             let lin = measure_frf(r, #{{ rms: 0.1, frames: 2 }}); {source}"
        );
        let err = run_src(&src).error();
        assert!(err.contains(expected), "{source}: {err}");
    }
}

#[test]
fn signals_have_their_rms_band_and_values_and_records_round_trip_through_csv_and_rpc3() {
    if !fmu_built() {
        return;
    }
    let run = run_src(
        "let r = rig(RIG);
         let x = band_noise(r, #{ lo: 0.5, hi: 4.0, rms: 0.7, seed: 3 });
         let s = sine(r, #{ amplitude: 2.0, freq: 1.0 });
         let p = pink_noise(r, #{ rms: 0.5 });
         let w = sweep(r, #{ f0: 0.5, f1: 8.0 });
         write_record(\"rec.csv\", #{ x: x, s: s });
         write_record(\"rec.drv\", #{ x: x });
         let c = read_channel(out_path(\"rec.csv\"), \"x\");
         let d = read_channel(out_path(\"rec.drv\"), \"x\");
         #{ rms: x.rms, band: x.band, s16: s[16], s_last: s[-1], pink: p.rms, sweep_band: w.band, len: x.len,
            csv_err: error_percent(x, c), rpc_err: error_percent(x, d), csv_fs: c.fs, names: read_record(out_path(\"rec.csv\")).keys() }",
    );
    let m = run.ok();
    assert!((float(&m, "rms") - 0.7).abs() < 1e-12);
    assert_eq!(floats(&m, "band"), [0.5, 4.0]);
    assert!((float(&m, "s16") - 2.0).abs() < 1e-12, "sine at a quarter period");
    assert!((float(&m, "pink") - 0.5).abs() < 1e-12);
    assert_eq!(floats(&m, "sweep_band"), [0.5, 8.0]);
    assert_eq!(m["len"].as_int().unwrap(), 2048);
    assert!(float(&m, "csv_err") < 1e-10, "CSV keeps full precision (%e)");
    let rpc = float(&m, "rpc_err");
    assert!(rpc > 0.0 && rpc < 0.01, "16-bit RPC III quantisation error {rpc}%");
    assert_eq!(float(&m, "csv_fs"), 64.0);
    assert_eq!(format!("{:?}", m["names"]), r#"["s", "x"]"#);
}

#[test]
fn tables_figures_and_the_report_come_from_script_calls() {
    if !fmu_built() {
        return;
    }
    let run = run_src(
        "let r = rig(RIG, #{ kp: 0.4 });
         let t = simulate(r, band_noise(r, #{ rms: 1.0, seed: 1 }));
         let full = measure_frf(r, #{ rms: 1.0, seed: 1000 });
         let c = iterate(r, t, conventional(full.frf), #{ runs: 3, tol: 0.0, divergence_runs: 10 });
         heading(\"Study\");
         table(\"errors\", [\"run\", \"error\"], [[\"1\", c.errors[1]], [\"2\", ()]]);
         plot_convergence(\"conv.svg\", \"conventional\", [c]);
         figure(\"Convergence\", \"conv.svg\");
         plot_frf(\"frf.svg\", full.frf);
         #{ report: write_report(\"A study\"), dir: c.dir }",
    );
    let m = run.ok();
    let html = std::fs::read_to_string(run.out().join("report.html")).unwrap();
    for part in ["<h1>A study</h1>", "<h2>Study</h2>", "<caption>errors</caption>", "<td>-</td>", "<svg", "FMU GUID"] {
        assert!(html.contains(part), "report lacks {part}");
    }
    assert!(run.out().join("frf.svg").exists());
    // Iterations without `dir` get numbered subdirectories.
    assert!(m["dir"].clone().into_string().unwrap().ends_with("iterations/01-conventional"));
}

#[test]
fn a_model_script_drives_the_sysid_strategy() {
    if !fmu_built() {
        return;
    }
    let run = run_named(
        "model.rhai",
        "let r = rig(RIG, #{ kp: 0.4 });
         let t = simulate(r, band_noise(r, #{ rms: 1.0, seed: 1 }));
         let lin = measure_frf(r, #{ rms: 0.1, seed: 1000 });
         let id = identify(r, lin.frf, sine(r, #{ amplitude: 2.0, freq: 1.4 }), #{ model: `${ROOT}/scripts/nonlinearity/polynomial.rhai`, degree: 5 });
         let out = iterate(r, t, sysid(lin.frf, id.nonlinearity), #{ runs: 6, tol: 0.0 });
         #{ names: id.names, errors: out.errors, numerical: id.numerical_derivative }",
        &[&format!("ROOT={}", root().display())],
    );
    let m = run.ok();
    assert_eq!(format!("{:?}", m["names"]), r#"["a0", "a1", "a2", "a3", "a4", "a5"]"#);
    let e = floats(&m, "errors");
    assert!(e[6] < 0.5, "run 6 with the degree-5 model script: {e:?}");
}

#[test]
fn a_diverging_iteration_that_the_rig_refuses_stops_with_its_best_drive() {
    if !fmu_built() {
        return;
    }
    // Broyden at k' = 0.4, λ = 0.5 (paper Fig. 4) grows until the drive hits the rig's peak
    // limit at the record's end, and the periodic wrap then exceeds the rate limit.
    let run = run_src(
        "let r = rig(RIG, #{ kp: 0.4 });
         let t = simulate(r, band_noise(r, #{ rms: 1.0, seed: 1 }));
         let full = measure_frf(r, #{ rms: 1.0, seed: 1000 });
         let out = iterate(r, t, broyden(full.frf), #{ gain: 0.5, runs: 15, tol: 0.0, divergence_runs: 100 });
         out.check = error_percent(t, simulate(r, out.best_drive));
         out",
    );
    let m = run.ok();
    let stop = m["stop"].clone().into_string().unwrap();
    assert!(
        stop.starts_with("drive refused: the rig refused the drive of run ") && stop.contains("rate limit"),
        "{stop}"
    );
    assert_eq!(m["outcome"].clone().into_string().unwrap(), "drive refused");
    assert!(!m["improved"].as_bool().unwrap(), "no run beat the zero drive");
    let errors = floats(&m, "errors");
    assert!(errors.len() < 16, "stopped early");
    assert!(errors[1..].iter().all(|e| *e > 100.0), "Broyden never gets below the zero drive here: {errors:?}");
    assert!((float(&m, "check") - float(&m, "best_error")).abs() < 1e-9);
}

/// `iterate` with `resume: true` checks the directory's manifest as `runner iterate --resume`
/// does: another method, gain or rig parameter is refused by name; the same study with more
/// runs continues to the errors of one uninterrupted study.
#[test]
fn a_resume_with_another_setting_is_refused_by_field() {
    if !fmu_built() {
        return;
    }
    let run = run_src(
        "let r = rig(RIG, #{ kp: 0.4 });
         let t = simulate(r, band_noise(r, #{ rms: 1.0, seed: 1 }));
         let lin = measure_frf(r, #{ rms: 0.1, seed: 1000 });
         let id = identify(r, lin.frf, band_noise(r, #{ rms: 1.0, seed: 99 }), #{});
         let s = sysid(lin.frf, id.nonlinearity);
         iterate(r, t, s, #{ runs: 3, tol: 0.0, dir: \"cut\" });
         let refused = [];
         try { iterate(r, t, conventional(lin.frf), #{ runs: 5, tol: 0.0, dir: \"cut\", resume: true }); }
         catch (e) { refused.push(e) }
         try { iterate(r, t, s, #{ gain: 0.2, runs: 5, tol: 0.0, dir: \"cut\", resume: true }); }
         catch (e) { refused.push(e) }
         try { iterate(rig(RIG, #{ kp: 0.3 }), t, s, #{ runs: 5, tol: 0.0, dir: \"cut\", resume: true }); }
         catch (e) { refused.push(e) }
         let resumed = iterate(r, t, s, #{ runs: 5, tol: 0.0, dir: \"cut\", resume: true });
         let whole = iterate(r, t, s, #{ runs: 5, tol: 0.0, dir: \"whole\" });
         #{ refused: refused, resumed: resumed.errors, whole: whole.errors }",
    );
    let m = run.ok();
    let refused: Vec<String> = m["refused"].clone().into_array().unwrap().into_iter().map(|e| e.to_string()).collect();
    let manifest = run.out().join("cut/manifest.yaml").display().to_string();
    let expected = [
        format!("option 'resume': method differs: {manifest} says sysid, this study is conventional"),
        format!("option 'resume': gain differs: {manifest} says 0.5, this study is 0.2"),
        format!("option 'resume': rig.parameters.kp differs: {manifest} says 0.4, this study is 0.3"),
    ];
    assert_eq!(refused.len(), expected.len(), "{refused:?}");
    for (got, want) in refused.iter().zip(&expected) {
        assert!(got.contains(want.as_str()), "{got}\nlacks {want}");
    }
    assert_eq!(floats(&m, "resumed"), floats(&m, "whole"));
}
