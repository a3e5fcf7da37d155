#!/usr/bin/env python3
"""Mutation bench: plants each bug of tests/mutation/mutants.toml, one at a time, in a scratch
copy of the repository, runs the listed test modules and prints the score and the survivors.

A cheaper stand-in for `cargo mutants` over iterate/, ident/, frf/ and the import layer: a
short list of realistic bugs instead of every operator swap, so a run takes one release build of
the mutated crate and the test suites that depend on it per mutant, not many hours.

Each crate's integration tests are one binary per suite, runner/<crate>/tests/<suite>/main.rs,
with one module per test file. A test named in mutants.toml is such a module: the bench finds
the file <module>.rs under runner/*/tests/*/, and runs that suite's tests under <module>::
(`cargo test --release -p <crate> --test <suite> -- --exact <each test of the module>`: the
names come from `--list`, as a bare filter `cli::` would also run `script_cli::`).

With --before REV the same mutant is also judged by the test folders of REV (runner/*/tests as
of that commit), so one build per mutant gives the score before and after a change of tests.
REV must have the layered crates (commit 62d2f79 or later): the single crate's runner/tests of
older revisions was one binary per file and is refused.

Usage (from the repository root; models/*.fmu must be built: cargo run --release -p fmu-pack):
    python3 tests/mutation/bench.py [--before REV] [--only ID,...] [--target-dir DIR] [--scratch DIR [--reuse]]

The scratch copy's target directory starts empty unless you seed it (cp -a of a release
target directory saves the dependencies' build). Never touches the working tree.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LIST = ROOT / "tests" / "mutation" / "mutants.toml"


def run(cmd, cwd, env=None, log=None):
    out = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if log is not None:
        log.write(f"$ {' '.join(cmd)}\n{out.stdout}\n")
        log.flush()
    return out


def copy_tree(dest: Path):
    """The working tree's tracked files, plus the built FMUs the tests load. Copied with fresh
    mtimes: cargo judges path sources by mtime, and the target directory may hold artifacts of
    an earlier scratch copy (cargo hashes workspace paths relative to the root), even mutated
    ones from an interrupted run; files older than those would not be rebuilt."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True, stdout=subprocess.PIPE).stdout
    for name in filter(None, files.decode().split("\0")):
        src = ROOT / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(src, dest / name)
    for fmu in (ROOT / "models").glob("*.fmu"):
        shutil.copy(fmu, dest / "models" / fmu.name)


def test_dirs(root: Path) -> list[Path]:
    """The crates' integration-test folders under `root`, as paths relative to it: runner/<crate>/tests."""
    return sorted(p.relative_to(root) for p in (root / "runner").glob("*/tests") if p.is_dir())


def snapshot_tests(root: Path, dest: Path):
    """runner/*/tests of the tree at `root`, into dest/runner/*/tests."""
    for rel in test_dirs(root):
        shutil.copytree(root / rel, dest / rel, copy_function=shutil.copy)


def before_dirs(rev: str) -> list[str]:
    """The test folders runner/*/tests of `rev`; exits for a revision without them."""

    def tree(path):
        out = subprocess.run(["git", "ls-tree", "--name-only", rev, path], cwd=ROOT, stdout=subprocess.PIPE, text=True)
        if out.returncode != 0:
            sys.exit(f"--before {rev}: not a revision of this repository")
        return out.stdout.split()

    if tree("runner/tests"):
        sys.exit(
            f"--before {rev}: that revision predates the layered crates (62d2f79): its tests are runner/tests, one "
            "binary per file, which this bench no longer runs. Pick a revision at or after the split."
        )
    dirs = [f"{c}/tests" for c in tree("runner/") if tree(f"{c}/tests")]
    if not dirs:
        sys.exit(f"--before {rev}: no runner/*/tests there")
    return dirs


def export_tests(rev: str, dirs: list[str], dest: Path):
    """The folders `dirs` as of `rev`, into `dest`."""
    dest.mkdir(parents=True)
    archive = subprocess.run(["git", "archive", rev, *dirs], cwd=ROOT, check=True, stdout=subprocess.PIPE)
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, check=True)


def use_tests(source: Path, scratch: Path):
    """Makes every scratch/runner/<crate>/tests a copy of source/runner/<crate>/tests (emptied
    where `source` has none), rewriting only files whose content differs (with a fresh mtime, so
    cargo rebuilds exactly the suites whose files changed)."""
    for rel in sorted(set(test_dirs(source)) | set(test_dirs(scratch))):
        origin, target = source / rel, scratch / rel
        wanted = {p.relative_to(origin) for p in origin.rglob("*") if p.is_file()}
        for p in [p for p in target.rglob("*") if p.is_file()]:
            if p.relative_to(target) not in wanted:
                p.unlink()
        for name in wanted:
            src, dst = origin / name, target / name
            data = src.read_bytes()
            if not dst.exists() or dst.read_bytes() != data:
                dst.parent.mkdir(parents=True, exist_ok=True)
                dst.write_bytes(data)


def locate(module: str, tests: Path):
    """(package, suite) of the suite that holds `module` in the test set `tests` (a tree of
    runner/<crate>/tests/<suite>/<module>.rs), or None when the set has no such module."""
    hits = sorted(tests.glob(f"runner/*/tests/*/{module}.rs")) + sorted(tests.glob(f"runner/*/tests/*/{module}/mod.rs"))
    hits = [h for h in hits if h.name != "main.rs"]
    if not hits:
        return None
    if len(hits) > 1:
        sys.exit(f"test module {module} is ambiguous: {', '.join(str(h.relative_to(tests)) for h in hits)}")
    suite_dir = hits[0].parent if hits[0].name != "mod.rs" else hits[0].parent.parent
    crate = suite_dir.parent.parent.name
    manifest = ROOT / "runner" / crate / "Cargo.toml"
    if not manifest.exists():
        sys.exit(f"test module {module} lives in runner/{crate}, which is no crate of today's tree")
    package = tomllib.loads(manifest.read_text())["package"]["name"]
    return package, suite_dir.name


def apply(mutant, scratch: Path) -> str:
    path = scratch / mutant["file"]
    text = path.read_text()
    for old, new in mutant["edits"]:
        count = text.count(old)
        if count != 1:
            sys.exit(f"mutant {mutant['id']}: {mutant['file']} holds {count} copies of {old!r} (need exactly 1)")
        text = text.replace(old, new)
    path.write_text(text)
    return text


def judge(tests, present: Path, scratch: Path, env, log):
    """Runs one by one the test modules that exist in `present` (cargo builds each suite as it
    comes, so a mutant killed early costs the builds up to that suite), stopping at the first
    that fails; returns (killed, by which module), or (None, why) when the code does not compile."""
    for t in tests:
        where = locate(t, present)
        if where is None:
            continue
        package, suite = where
        base = ["cargo", "test", "--release", "-q", "-p", package, "--test", suite]
        listing = run(base + ["--", "--list"], scratch, env, log)
        if listing.returncode != 0:
            if "could not compile" in listing.stdout:
                return None, "does not compile (see the log)"
            sys.exit(f"listing the tests of {package} --test {suite} failed (see the log)")
        names = [
            line.removesuffix(": test")
            for line in listing.stdout.splitlines()
            if line.endswith(": test") and line.startswith(f"{t}::")
        ]
        if not names:
            sys.exit(f"module {t} of {package} --test {suite} has no tests (is it declared in main.rs?)")
        out = run(base + ["--", "--exact", *names], scratch, env, log)
        if out.returncode != 0:
            if "could not compile" in out.stdout:
                return None, "does not compile (see the log)"
            return True, t
    return False, None


def word(verdict) -> str:
    killed, by = verdict
    if killed is None:
        return by
    return f"killed by {by}" if killed else "SURVIVED"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", help="also judge each mutant by runner/*/tests of this commit (62d2f79 or later)")
    ap.add_argument("--only", help="comma-separated mutant ids")
    ap.add_argument("--target-dir", default=str(ROOT / "target" / "mutants"))
    ap.add_argument("--scratch", help="scratch copy (default: a temporary directory)")
    ap.add_argument(
        "--reuse",
        action="store_true",
        help="continue in an existing --scratch copy: restore runner/*/src files that differ from "
        "the working tree, take the working tree's tests as the after set and check the sets unmutated again",
    )
    args = ap.parse_args()

    spec = tomllib.loads(LIST.read_text())
    mutants = spec["mutant"]
    if args.only:
        wanted = args.only.split(",")
        unknown = set(wanted) - {m["id"] for m in mutants}
        if unknown:
            sys.exit(f"unknown mutant ids: {', '.join(sorted(unknown))}")
        by_id = {m["id"]: m for m in mutants}
        mutants = [by_id[i] for i in wanted]

    if args.reuse and not args.scratch:
        sys.exit("--reuse needs --scratch")
    before_tests = before_dirs(args.before) if args.before else None  # before any copying: it may refuse REV
    scratch = Path(args.scratch or tempfile.mkdtemp(prefix="mutants-"))
    # Each set is a tree holding runner/<crate>/tests/... only.
    sets = {"after": scratch / ".mutation" / "after"}
    if args.before:
        sets["before"] = scratch / ".mutation" / "before"
    if args.reuse:
        # The working tree's tests become the after set (checked unmutated below).
        shutil.rmtree(sets["after"])
        snapshot_tests(ROOT, sets["after"])
        # An interrupted run may have left a mutant in place: restore runner/*/src from the tree.
        for src in (ROOT / "runner").glob("*/src/**/*"):
            dst = scratch / src.relative_to(ROOT)
            if src.is_file() and (not dst.exists() or dst.read_bytes() != src.read_bytes()):
                dst.write_bytes(src.read_bytes())
    else:
        scratch.mkdir(parents=True, exist_ok=True)
        copy_tree(scratch)
        snapshot_tests(ROOT, sets["after"])
        if args.before:
            export_tests(args.before, before_tests, sets["before"])
    env = dict(os.environ, CARGO_TARGET_DIR=args.target_dir, CARGO_BUILD_JOBS="1", CARGO_TERM_COLOR="never")
    log = open(scratch / "mutation.log", "a" if args.reuse else "w")
    print(f"scratch copy {scratch}, target {args.target_dir}, log {scratch / 'mutation.log'}", flush=True)

    # Unmutated, every set must pass, or the bench would count a broken test as a kill. The
    # before set is older tests against today's code: a module of it that fails unmutated (it
    # tests behaviour that has changed since REV) is left out of that set, and said so.
    judged_tests = {name: list(spec["tests"]) for name in sets}
    for name, tests in sets.items():
        use_tests(tests, scratch)
        if name == "before":
            for t in list(judged_tests[name]):
                if locate(t, tests) is not None:
                    killed, by = judge([t], tests, scratch, env, log)
                    if killed is None:
                        sys.exit(f"the before tests do not compile against today's code ({by})")
                    if killed:
                        judged_tests[name].remove(t)
                        print(f"before: {t} fails unmutated (the tests of {args.before} disagree with today's code); "
                              "not run for the before set", flush=True)
            continue
        killed, by = judge(spec["tests"], tests, scratch, env, log)
        if killed is not False:
            sys.exit(f"the unmutated code fails {by} with the {name} tests; fix that first")
    results = []
    for m in mutants:
        start = time.time()
        path = scratch / m["file"]
        original = path.read_text()
        apply(m, scratch)
        verdict = {}
        try:
            for name, tests in sets.items():
                use_tests(tests, scratch)
                verdict[name] = judge(judged_tests[name], tests, scratch, env, log)
        finally:
            path.write_text(original)
        results.append((m, verdict))
        cells = ", ".join(f"{n}: {word(v)}" for n, v in verdict.items())
        print(f"{m['id']:34} {cells}  ({time.time() - start:.0f} s)", flush=True)

    print()
    for name in sets:
        judged = [(m, v) for m, v in results if v[name][0] is not None]
        killed = [m for m, v in judged if v[name][0]]
        survivors = [m for m, v in judged if not v[name][0]]
        print(f"{name}: {len(killed)} of {len(judged)} mutants killed ({100 * len(killed) / max(len(judged), 1):.0f}%)")
        for m in survivors:
            print(f"  survivor {m['id']}: {m['bug']} ({m['file']})")


if __name__ == "__main__":
    main()
