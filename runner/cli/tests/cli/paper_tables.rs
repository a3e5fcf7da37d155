//! The paper study as a user runs it (`runner run scripts/paper/all.rhai --out DIR`, the main
//! job), its printed tables checked against the paper's numbers printed beside them. Each
//! tolerance says where it comes from: the rig's known truth (k′ = 0.4, the noise level), the
//! analysis of the iteration (sysid with an exact model contracts by 1 − λ per run), the paper's
//! own spread, or DESIGN.md's population reference for the methods that fail.

use crate::cli_support;

use cli_support::{built, runner_at_root, succeed};

/// The text of the section under the heading `== <title>... ==`, up to the next heading.
fn section<'a>(stdout: &'a str, title: &str) -> &'a str {
    let start = stdout.find(&format!("== {title}")).unwrap_or_else(|| panic!("no section {title:?} in\n{stdout}"));
    let rest = &stdout[start + 3..];
    &rest[..rest.find("\n== ").unwrap_or(rest.len())]
}

/// The numbers of the row labelled exactly `label` ("-" cells are NaN).
fn row(text: &str, label: &str) -> Vec<f64> {
    let line = text
        .lines()
        .find(|l| l.strip_prefix(label).is_some_and(|rest| rest.starts_with("  ")))
        .unwrap_or_else(|| panic!("no row {label:?} in\n{text}"));
    line[label.len()..]
        .split_whitespace()
        .map(|c| if c == "-" { f64::NAN } else { c.parse().unwrap_or_else(|_| panic!("{label}: cell {c:?}")) })
        .collect()
}

fn close(what: &str, ours: f64, reference: f64, tolerance: f64) {
    assert!((ours - reference).abs() <= tolerance, "{what}: {ours} vs {reference} (tolerance {tolerance})");
}

/// Identified coefficients: a3 estimates the rig's k′ = 0.4, a0 and a2 are zero on the rig.
fn check_coefficients(table: &str, case: &str, a3_tolerance: f64, even_tolerance: f64) {
    let ours = row(table, &format!("{case} (ours)"));
    let paper = row(table, &format!("{case} (paper)"));
    assert_eq!((ours.len(), paper.len()), (4, 4), "{case}");
    close(&format!("{case}: a3 against k′"), ours[3], 0.4, a3_tolerance);
    close(&format!("{case}: a3 against the paper"), ours[3], paper[3], a3_tolerance + (paper[3] - 0.4).abs());
    close(&format!("{case}: a0"), ours[0], 0.0, even_tolerance);
    close(&format!("{case}: a2"), ours[2], 0.0, even_tolerance);
}

/// Sysid run by run: never behind the paper, and contracting by 1 − λ = 0.5 per run while the
/// error is well above the two-decimal print (the paper's model is exact to first order, so
/// e_{n+1} = (1 − λ) e_n; we allow 0.4–0.6 for the model's residual error).
fn check_sysid_runs(label: &str, ours: &[f64], paper: &[f64]) {
    assert_eq!(ours.len(), 10, "{label}: runs 0..=9");
    for run in 1..=9 {
        assert!(ours[run] <= paper[run], "{label}: run {run} {} behind the paper's {}", ours[run], paper[run]);
    }
    for run in 1..ours.len() - 1 {
        if ours[run + 1] >= 0.2 {
            let ratio = ours[run + 1] / ours[run];
            assert!((0.4..=0.6).contains(&ratio), "{label}: run {} / run {run} = {ratio}", run + 1);
        }
    }
}

#[test]
fn paper_study_reproduces_the_papers_tables() {
    if !built("duffing") {
        return;
    }
    let out = tempfile::tempdir().unwrap();
    let stdout = succeed(runner_at_root(&[&"run", &"scripts/paper/all.rhai", &"--out", &out.path()]));
    assert!(out.path().join("report.html").is_file(), "no report.html");

    // Table 1 (no noise). The hold is modelled and C̃ is the rms-0.1 fit, so a3 recovers k′ to
    // the fit's bias (the rig's stiffening at rms 0.1 moves a1 by ≈ −3k′σ², a3 by < 1e-3): 2e-3.
    // a0 and a2 vanish by symmetry of the rig; the paper's largest is 0.0192 (end effects of
    // its full record), ours are periodic: 1e-3.
    let t1 = section(&stdout, "Table 1");
    for case in ["random", "(a) sine, full record", "(b) sine, reduced record"] {
        check_coefficients(t1, case, 2e-3, 1e-3);
    }

    // Table 2 (no noise, periodic), and Fig. 9 (the same random case).
    let t2 = section(&stdout, "Table 2");
    for (case, paper) in [("random", "random"), ("(a) sine", "(a) sine"), ("(b) sine", "(b) sine")] {
        let ours = row(t2, &format!("{case} (ours, periodic)"));
        check_sysid_runs(case, &ours, &row(t2, &format!("{paper} (paper)")));
    }
    // Transient mode (from rest, every record's ends): DESIGN.md note 4 says it plateaus at a
    // few percent; bounded by 5% at run 9 (sine full record: end effects, 4.31%).
    for case in ["random", "(a) sine", "(b) sine"] {
        let ours = row(t2, &format!("{case} (ours, transient)"));
        assert!(ours[9] < 5.0 && ours[9] < ours[1], "{case}, transient: {ours:?}");
    }
    let f9 = section(&stdout, "Fig. 9");
    assert_eq!(row(f9, "sysid (ours)"), row(t2, "random (ours, periodic)"), "Fig. 9 is Table 2's random case");

    // Table 3 (5% noise): a3 within 0.02 of k′ — the paper's own estimates under the same noise
    // spread to 0.0155 from 0.4 (0.3923 for the reduced sine). a0, a2 within 0.01 (paper: ≤ 0.0123).
    let t3 = section(&stdout, "Table 3");
    for case in ["random", "(a) sine, full record", "(b) sine, reduced record"] {
        check_coefficients(t3, case, 0.02, 0.01);
    }

    // Table 4 and Fig. 11: the measured error levels off at the noise. The noise is independent
    // of the response error, so measured² ≈ noise² + true²: at runs 5–9 within 10% (in squares;
    // the cross term of 2048 samples is a few percent), never below the noise itself, and never
    // behind the paper's plateau (≈ 6% at 5%).
    let t4 = section(&stdout, "Table 4");
    for case in ["random", "(a) sine", "(b) sine"] {
        let measured = row(t4, &format!("{case} (ours, measured)"));
        let truth = row(t4, &format!("{case} (ours, true)"));
        let paper = row(t4, &format!("{case} (paper)"));
        for run in 5..=9 {
            let expected = 25.0 + truth[run] * truth[run];
            let ratio = measured[run] * measured[run] / expected;
            assert!((0.9..=1.1).contains(&ratio), "{case}, run {run}: measured² / (5² + true²) = {ratio}");
            assert!(measured[run] >= 5.0 * 0.97 && measured[run] <= paper[run], "{case}, run {run}: {measured:?}");
        }
    }
    let f11 = section(&stdout, "Fig. 11");
    assert!(row(f11, "noise 0%, measured")[9] < 0.05, "noise-free sysid: {:?}", row(f11, "noise 0%, measured"));
    for level in [2.0, 5.0, 10.0] {
        let measured = row(f11, &format!("noise {level}%, measured"));
        let truth = row(f11, &format!("noise {level}%, true"));
        let ratio = measured[9] * measured[9] / (level * level + truth[9] * truth[9]);
        assert!((0.9..=1.1).contains(&ratio), "noise {level}%: measured² / (noise² + true²) = {ratio}");
        assert!(truth[9] < measured[9], "noise {level}%: the true error is below the measured one");
    }

    // Figs. 3 and 4: conventional and Broyden. At k′ = 0.3, λ = 0.5, rms 1.0 DESIGN.md's
    // reference (60 targets) has conventional converging for ≈ 10% of targets; of the 6 seeds
    // here, more than 2 converging (best < 10%) would have probability < 2% under it
    // (binomial, p = 0.1) — and the paper's "converges" for every target would give 6.
    let f3 = section(&stdout, "Fig. 3");
    let converged = (1..=6).filter(|s| row(f3, &format!("target seed {s}"))[1] < 10.0).count();
    assert!(converged <= 2, "{converged} of 6 seeds converge at k′ = 0.3:\n{f3}");
    // At k′ = 0.4, λ = 0.5 the reference fails for 29–30 of 30 targets (and the paper for its
    // one): neither method beats its first run's error by a useful margin, and the error grows.
    let f4 = section(&stdout, "Fig. 4");
    for method in ["conventional λ=0.5", "broyden λ=0.5"] {
        let e: Vec<f64> = row(f4, method).into_iter().filter(|v| v.is_finite()).collect();
        let best = e[1..].iter().copied().fold(f64::INFINITY, f64::min);
        assert!(best > 50.0 && *e.last().unwrap() > e[1], "{method}: {e:?}");
    }

    // Fig. 12 (10% noise): the best run's measured error is the noise level within the same
    // 10%-in-squares bound, and its true error is below it.
    let f12 = section(&stdout, "Fig. 12");
    let line = f12.lines().find(|l| l.starts_with("Best run")).unwrap_or_else(|| panic!("{f12}"));
    let numbers: Vec<f64> = line
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|w| w.trim_end_matches('.').parse().ok())
        .collect();
    let (measured, truth) = (numbers[1], numbers[2]);
    let ratio = measured * measured / (100.0 + truth * truth);
    assert!((0.9..=1.1).contains(&ratio) && truth < measured, "Fig. 12: {line}");
}
