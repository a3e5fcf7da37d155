//! The HTML report as a reader sees it: rendered by headless Chromium (Debian's `chromium`,
//! installed by tests/setup.sh), every figure must load and have a non-empty box.

use std::process::Command;

use runner_core::ident::SysidStructure;
use runner_study::plot::{convergence, scatter, time_history};
use runner_study::report::{Block, Report};

fn chromium() -> String {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if Command::new("which").arg(c).output().map(|o| o.status.success()).unwrap_or(false) {
            return c.to_string();
        }
    }
    panic!("no chromium on PATH: run `bash tests/setup.sh` (it installs Debian's chromium)");
}

/// Renders `html` headless and returns the DOM after the load handlers ran.
pub fn rendered_dom(html: &std::path::Path) -> String {
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(!dom.is_empty(), "chromium printed no DOM; stderr: {}", String::from_utf8_lossy(&out.stderr));
    dom
}

#[test]
fn report_renders_in_a_real_browser_with_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let errs_a = [100.0, 20.0, 5.0, 1.2, 0.3];
    let errs_b = [100.0, 60.0, 70.0, 90.0, 150.0];
    convergence::write_svg(
        &d.join("conv.svg"),
        "convergence",
        &[
            convergence::ConvergenceSeries { label: "sysid", error_percent: &errs_a },
            convergence::ConvergenceSeries { label: "conventional", error_percent: &errs_b },
        ],
    )
    .unwrap();
    let y: Vec<f64> = (0..200).map(|i| -2.0 + i as f64 * 0.02).collect();
    let r: Vec<f64> = y.iter().map(|v| 0.4 * v * v * v + 0.01 * (v * 37.0).sin()).collect();
    scatter::write_svg(
        &d.join("nl.svg"),
        "nonlinearity",
        &[scatter::ScatterSet { label: "full record", y: &y, residual: &r }],
        Some(("fit", &|v: f64| 0.4 * v * v * v)),
        ("y [m]", "x - C~ y [m]"),
    )
    .unwrap();
    let target: Vec<f64> = (0..640).map(|i| (i as f64 * 0.1).sin()).collect();
    let achieved: Vec<f64> = target.iter().map(|v| 0.95 * v).collect();
    time_history::write_svg(
        &d.join("th.svg"),
        "time history",
        64.0,
        (1.0, 8.0),
        &[
            time_history::Trace { label: "target", data: &target, dashed: true },
            time_history::Trace { label: "achieved", data: &achieved, dashed: false },
        ],
        &[time_history::Trace { label: "drive", data: &achieved, dashed: false }],
    )
    .unwrap();
    let mut rep = Report::new("browser check");
    rep.push(Block::KeyValues(vec![("seed".into(), "1".into())]));
    for (cap, f) in [("convergence", "conv.svg"), ("nonlinearity", "nl.svg"), ("time history", "th.svg")] {
        rep.figure_from_file(cap, &d.join(f)).unwrap();
    }
    rep.versions("Duffing", "{guid}");
    let html = rep.write(d).unwrap();

    let dom = rendered_dom(&html);
    assert!(dom.contains("data-figures=\"3\""), "figures not counted: {}", &dom[..dom.len().min(400)]);
    assert!(dom.contains("data-figures-rendered=\"3\""), "not every figure rendered");
    assert!(dom.contains("<h1>browser check</h1>"));
}

/// The MIMO report of the two-actuator rig (in-process plant, sysid with a sine identification
/// so the report holds every section): convergence, the FRF matrix, target against achieved per
/// response channel and the best drives all render with a non-empty box.
#[test]
fn mimo_report_renders_every_figure() {
    use runner_core::circulant_block::PseudoInverse;
    use runner_core::ident::RecordSelection;
    use runner_core::iterate::IterationConfig;
    use runner_core::iterate::iterate;
    use runner_core::signal::Band;
    use runner_core::system::RunMode;
    use runner_native::NativeSystem;
    use runner_study::study::{
        IdentExcitation, Method, ReportChannel, StudyReport, StudySetup, build_strategy, make_target_per_channel,
    };

    let mut sys = NativeSystem::<two_actuator::TwoActuator>::new(
        64.0,
        &[("kp_front", 20.0), ("kp_rear", 20.0)],
        &["drive_front", "drive_rear"],
        &["y_front", "y_rear"],
    )
    .unwrap();
    let (band, mode) = (Band { lo: 0.1, hi: 6.0 }, RunMode::Periodic { lead_in: 2 });
    let target = make_target_per_channel(&mut sys, 2048, band, 0.03, 1, mode).unwrap();
    let setup = StudySetup {
        method: Method::Sysid,
        band,
        mode,
        frf_rms: 0.003,
        frf_frames: 10,
        frf_frame_len: None,
        frf_file: None,
        frf_seed: 1000,
        fit_orders: (3, 4),
        noise: None,
        ident: IdentExcitation::Sine { amplitude: 0.042, frequency_hz: 1.4 },
        ident_repeats: 1,
        ident_frame_len: None,
        settling_tail: false,
        selection: RecordSelection::Full,
        degree: runner_core::ident::DegreeChoice::Fixed(3),
        pseudo_inverse: PseudoInverse::default(),
        structure: SysidStructure::default(),
        hold: None,
    };
    let mut built = build_strategy(&mut sys, 2048, &setup).unwrap();
    let mut config = IterationConfig::new(band, mode);
    config.max_runs = 3;
    let outcome = iterate(&mut sys, &target.response, built.strategy.as_mut(), &config).unwrap();
    let channel = |name| ReportChannel { name, unit: Some("m") };
    let dir = tempfile::tempdir().unwrap();
    let html = runner_study::study::write_study_report(
        dir.path(),
        &StudyReport {
            title: "MIMO browser check",
            configuration: vec![("rig".into(), "two_actuator (native)".into())],
            outcome: &outcome,
            drives: &[channel("drive_front"), channel("drive_rear")],
            responses: &[channel("y_front"), channel("y_rear")],
            target: &target.response,
            sample_rate: 64.0,
            window_s: (0.0, 8.0),
            built: &built,
            frf_description: "10 frames at rms 0.003",
            linear: None,
            mass: None,
            fmu_name: "TwoActuator",
            fmu_guid: "{native}",
        },
    )
    .unwrap();
    let dom = rendered_dom(&html);
    // Convergence, the FRF matrix, q_ij for 2 × 2 terms, two responses and the drives.
    assert!(dom.contains("data-figures=\"9\""), "figures not counted: {}", &dom[..dom.len().min(400)]);
    assert!(dom.contains("data-figures-rendered=\"9\""), "not every figure rendered");
    assert!(dom.contains("Identified nonlinearity") && dom.contains("FRF matrix"));
}
