//! `runner iterate --degree auto` on the bundled Duffing FMU (k′ = 0.4, a cubic restoring force)
//! under 5% measurement noise: BIC must choose degree 3. Degrees 1 and 2 cannot hold the cubic;
//! each degree above 3 buys about one noise variance of RSS against a penalty of ln n
//! (tests/bic_degree.rs has the argument on synthetic data). Noise-free, BIC has no noise floor
//! and tends to the highest degree, so the noise is what makes the choice meaningful.

use crate::cli_support;

use cli_support::{built, exits, iterate, models, runner, succeed};
use runner_study::exit::RUNS_USED_UP;

#[test]
fn degree_auto_chooses_the_cubic_under_noise() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let out = dir.path().join("it");
    let options = ["--method", "sysid", "--degree", "auto", "--noise", "0.05", "--runs", "1", "--tol", "0"];
    let stdout = exits(iterate(&rig, &target, &out, &options), RUNS_USED_UP);
    let bic: Vec<(usize, f64)> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("BIC, degree "))
        .map(|rest| {
            let mut cells = rest.split_whitespace();
            (cells.next().unwrap().parse().unwrap(), cells.next().unwrap().parse().unwrap())
        })
        .collect();
    assert_eq!(bic.iter().map(|b| b.0).collect::<Vec<_>>(), (1..=7).collect::<Vec<_>>(), "{stdout}");
    let best = bic.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert_eq!(best.0, 3, "BIC per degree {bic:?}");
    // The chosen q is the cubic: a3 and no higher coefficient printed.
    assert!(stdout.lines().any(|l| l.starts_with("a3 ")), "{stdout}");
    assert!(!stdout.lines().any(|l| l.starts_with("a4 ")), "{stdout}");
}
