//! The HTML report as a reader sees it: rendered by headless Chromium (Debian's `chromium`,
//! installed by tests/setup.sh), every figure must load and have a non-empty box.

use std::process::Command;

use runner::plot::{convergence, scatter, time_history};
use runner::report::{Block, Report};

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
