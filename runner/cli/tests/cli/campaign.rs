//! `runner campaign` end to end on the bundled Duffing FMU (models/duffing.fmu): a campaign
//! killed mid-way (SIGKILL, or SIGTERM) and resumed gives the results table of an uninterrupted
//! one, byte for byte but for the wall-time column, without running a finished study again;
//! shards run apart and collected give the same table; a linear rig (k′ = 0) converges at
//! run 1 for every target, as the exact inverse of its FRF must; bad campaign files and output
//! directories are refused naming the file, line or directory.

use crate::cli_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use cli_support::{built, models, text};

/// 24 studies at k′ = 0.4: conventional and sysid, 6 targets, 2 FRF seeds.
fn campaign(dir: &Path) -> PathBuf {
    let path = dir.join("c.yaml");
    let yaml = format!(
        "name: resume-test\nruns: 9\ngrids:\n  - rig: {}\n    parameters: {{ kp: 0.4 }}\n    target: {{ seeds: {{ from: 1, count: 6 }}, rms: 0.8 }}\n    method: [conventional, sysid]\n    frf_seed: [1000, 1001]\n",
        models().join("duffing.yaml").display()
    );
    std::fs::write(&path, yaml).unwrap();
    path
}

fn runner() -> Command {
    Command::new(env!("CARGO_BIN_EXE_runner"))
}

fn run(campaign: &Path, out: &Path, extra: &[&str]) -> Output {
    runner().arg("campaign").arg("run").arg(campaign).arg("--out").arg(out).args(extra).output().unwrap()
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "exit {:?}\nstdout: {}\nstderr: {}", o.status.code(), text(&o.stdout), text(&o.stderr));
    text(&o.stderr)
}

fn ok_stdout(o: Output) -> String {
    assert!(o.status.success(), "exit {:?}\nstderr: {}", o.status.code(), text(&o.stderr));
    text(&o.stdout)
}

/// The table's lines without the last column (wall_s).
fn without_wall_time(table: &Path) -> Vec<String> {
    let t = std::fs::read_to_string(table).unwrap();
    assert!(t.ends_with('\n'));
    t.lines().map(|l| l.rsplit_once(',').unwrap().0.to_owned()).collect()
}

/// Data rows in a journal, counted by whole lines.
fn rows_in(table: &Path) -> usize {
    std::fs::read_to_string(table).map_or(0, |t| t.matches('\n').count().saturating_sub(1))
}

/// Starts the campaign, waits until `rows` rows are in its journal, then sends `signal`
/// (`KILL` or `TERM`) and returns the exit status and the rows it had then.
fn interrupt_after(campaign: &Path, out: &Path, rows: usize, signal: &str) -> (std::process::ExitStatus, String) {
    let child = runner()
        .args(["campaign", "run"])
        .arg(campaign)
        .arg("--out")
        .arg(out)
        .args(["--workers", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let journal = out.join("results.csv");
    let start = Instant::now();
    while rows_in(&journal) < rows {
        assert!(start.elapsed() < Duration::from_secs(120), "no {rows} rows after 120 s");
        std::thread::sleep(Duration::from_millis(10));
    }
    let killed = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status().unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    (output.status, text(&output.stderr))
}

#[test]
fn a_killed_campaign_resumes_to_the_uninterrupted_table() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let c = campaign(dir.path());
    let full = dir.path().join("full");
    ok(run(&c, &full, &["--workers", "2", "-q"]));
    let reference = without_wall_time(&full.join("results.csv"));
    assert_eq!(reference.len(), 25, "header and 24 rows");

    let cut = dir.path().join("cut");
    let (status, _) = interrupt_after(&c, &cut, 5, "KILL");
    assert_eq!(status.code(), None, "killed by a signal");
    let before = rows_in(&cut.join("results.csv"));
    assert!((5..24).contains(&before), "killed mid-way, with {before} rows");
    let o = run(&c, &cut, &["--workers", "2"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stderr).contains("holds this campaign's results") && text(&o.stderr).contains("--resume continues")
    );
    let log = ok(run(&c, &cut, &["--workers", "2", "--resume"]));
    assert!(log.contains(&format!("{before} finished before, {} to run", 24 - before)), "{log}");
    assert_eq!(log.matches("] ").count(), 24 - before, "one progress line per study run: {log}");
    assert_eq!(without_wall_time(&cut.join("results.csv")), reference);
    assert!(cut.join("report.html").exists());
    // Nothing is left to run.
    let log = ok(run(&c, &cut, &["--workers", "2", "--resume"]));
    assert!(log.contains("24 finished before, 0 to run"), "{log}");
}

#[test]
fn sigterm_stops_the_studies_in_flight_and_resume_finishes_them() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let c = campaign(dir.path());
    let full = dir.path().join("full");
    ok(run(&c, &full, &["--workers", "1", "-q"]));
    let cut = dir.path().join("cut");
    let (status, log) = interrupt_after(&c, &cut, 3, "TERM");
    assert_eq!(status.code(), Some(143), "{log}");
    assert!(log.contains("campaign stopped by SIGTERM") && log.contains("--resume continues"), "{log}");
    ok(run(&c, &cut, &["--workers", "2", "--resume", "-q"]));
    assert_eq!(without_wall_time(&cut.join("results.csv")), without_wall_time(&full.join("results.csv")));
}

#[test]
fn shards_collected_give_the_local_table() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let c = campaign(dir.path());
    let local = dir.path().join("local");
    ok(run(&c, &local, &["--workers", "2", "-q"]));
    let sharded = dir.path().join("sharded");
    ok(run(&c, &sharded, &["--shard", "0/3", "-q"]));
    // a Slurm array task finds its shard in the environment
    let o = runner()
        .args(["campaign", "run"])
        .arg(&c)
        .arg("--out")
        .arg(&sharded)
        .args(["-q", "--resume"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    ok(o);
    assert_eq!(rows_in(&sharded.join("results.shard-0-of-3.csv")), 8);
    assert_eq!(rows_in(&sharded.join("results.shard-1-of-3.csv")), 8);
    let o = runner().args(["campaign", "collect"]).arg(&c).arg("--out").arg(&sharded).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(e.contains("8 of 24 studies have no row") && e.contains("run the missing shards"), "{e}");
    // a shard started afresh refuses only rows in its own table, not the other shards'
    ok(run(&c, &sharded, &["--shard", "2/3", "-q"]));
    let e = text(&run(&c, &sharded, &["--shard", "2/3", "-q"]).stderr);
    assert!(e.contains("holds this campaign's results (8 of 24 studies finished)"), "{e}");
    ok(runner().args(["campaign", "collect"]).arg(&c).arg("--out").arg(&sharded).output().unwrap());
    assert_eq!(without_wall_time(&sharded.join("results.csv")), without_wall_time(&local.join("results.csv")));
    assert!(sharded.join("report.html").exists());
}

#[test]
fn a_linear_rig_converges_at_run_1_for_every_target() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("linear.yaml");
    let yaml = format!(
        "tol: 0.01\ngrids:\n  - rig: {}\n    parameters: {{ kp: 0 }}\n    target: {{ seeds: [1, 2, 3] }}\n    method: conventional\n",
        models().join("duffing.yaml").display()
    );
    std::fs::write(&path, yaml).unwrap();
    let out = dir.path().join("out");
    let o = run(&path, &out, &["--workers", "2"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let rows = runner_study::campaign::read_rows(&out.join("results.csv")).unwrap();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        // x⁽⁰⁾ = H⁻¹ y_D is the exact drive of a linear rig, but for the FRF's smoothing error
        assert_eq!((r.outcome.as_str(), r.runs_to_tolerance), ("converged", Some(1)), "{r:?}");
        assert!(r.best_error_percent.unwrap() < 0.1, "{r:?}");
    }
    // 3 of 3: the Wilson lower bound at k = n is n / (n + z²) = 3 / 6.8415 = 0.43850
    let stdout = text(&o.stdout);
    assert!(stdout.contains("100.0%  43.9%–100.0%"), "{stdout}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("43.9%–100.0%") && html.contains("<svg"), "report has the interval and figures");
    // The runs-to-tolerance distribution: every study reached it at run 1, so the group's step
    // line stands at fraction 1 from run 1 on.
    let svg = std::fs::read_to_string(out.join("figures/runs_to_tolerance.svg")).unwrap();
    assert!(svg.contains("conventional") && svg.contains("(n = 3)"), "the legend names the group and its size");
    assert!(html.contains("Runs to tolerance: the fraction of each group that has reached it by each run"));
}

#[test]
fn bad_campaigns_and_directories_are_refused_by_name() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.yaml");
    let rig = models().join("duffing.yaml");
    std::fs::write(
        &path,
        format!(
            "grids:\n  - rig: {}\n    parameters: {{ kq: 0.3 }}\n    target: {{ seeds: 1 }}\n    method: sysid\n",
            rig.display()
        ),
    )
    .unwrap();
    let o = run(&path, &dir.path().join("o"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(e.contains("bad.yaml:2: grid 1: parameters:") && e.contains("kq"), "{e}");

    std::fs::write(
        &path,
        format!("grids:\n  - rig: {}\n    target: {{ seeds: 1 }}\n    method: [sysid, newton]\n", rig.display()),
    )
    .unwrap();
    let e = text(&run(&path, &dir.path().join("o"), &[]).stderr);
    assert!(e.contains("bad.yaml:4:") && e.contains("unknown iteration method 'newton'"), "{e}");

    // sbatch claims its output directory for the campaign (Slurm writes the tasks' logs there)
    let c = campaign(dir.path());
    let claimed = dir.path().join("claimed");
    let o = runner()
        .args(["campaign", "sbatch"])
        .arg(&c)
        .arg("--out")
        .arg(&claimed)
        .args(["--shards", "5"])
        .output()
        .unwrap();
    let script = ok_stdout(o);
    assert!(script.contains("#SBATCH --array=0-4\n") && script.contains("--resume --workers"), "{script}");
    let other = dir.path().join("other.yaml");
    std::fs::write(&other, std::fs::read_to_string(&c).unwrap().replace("count: 6", "count: 5")).unwrap();
    let e = text(&run(&other, &claimed, &[]).stderr);
    assert!(e.contains("holds another campaign ('resume-test', 24 studies; this one has 20"), "{e}");

    let foreign = dir.path().join("mine");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let e = text(&run(&c, &foreign, &[]).stderr);
    assert!(e.contains("is not empty and holds no campaign (notes.txt)"), "{e}");
    assert_eq!(std::fs::read_dir(&foreign).unwrap().count(), 1, "nothing written");
}
