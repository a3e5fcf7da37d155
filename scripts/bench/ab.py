#!/usr/bin/env python3
"""Times two whole commands side by side (a benchmark, not a test).

A and B (each one shell command string) run in turn, A B A B ..., after a warm-up of each that
is not counted, and the ratio A/B is formed pair by pair: on a shared machine whose speed drifts,
paired ratios hold where absolute seconds do not. For each command it prints the median, min and
max of wall seconds, CPU seconds (user + system of the command and every process it waited for,
as the kernel accounts them at wait4) and peak memory (the largest single process); then the
median A/B of wall and CPU with their spread, and the load average before and after.

    python3 scripts/bench/ab.py [-n RUNS] [--warmup W] --a 'COMMAND A' --b 'COMMAND B'
"""

import argparse
import os
import statistics
import subprocess
import sys
import time


def load_average():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def run(command):
    """Wall seconds, CPU seconds and peak resident MiB of one run of `command`."""
    start = time.monotonic()
    child = subprocess.Popen(["sh", "-c", command], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.monotonic() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, child.returncode


def summary(values):
    return f"{statistics.median(values):.3f} ({min(values):.3f}–{max(values):.3f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-n", "--runs", type=int, default=5)
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--a", required=True, help="command A, one shell string")
    parser.add_argument("--b", required=True, help="command B (the baseline), one shell string")
    args = parser.parse_args()
    if args.runs < 1 or args.warmup < 0:
        parser.error("--runs must be at least 1 and --warmup at least 0")
    print(f"load average before: {load_average()}")
    for _ in range(args.warmup):
        run(args.a)
        run(args.b)
    results = {"A": [], "B": []}
    for _ in range(args.runs):
        for name, command in (("A", args.a), ("B", args.b)):
            results[name].append(run(command))
    failed = [(name, r[3]) for name, rs in results.items() for r in rs if r[3] != 0]
    print("| | wall s, median (min–max) | cpu s | peak MiB |")
    print("|---|---|---|---|")
    for name in ("A", "B"):
        rs = results[name]
        print(f"| {name} | {summary([r[0] for r in rs])} | {summary([r[1] for r in rs])} | "
              f"{max(r[2] for r in rs):.0f} |")
    wall = [a[0] / b[0] for a, b in zip(results["A"], results["B"])]
    cpu = [a[1] / b[1] for a, b in zip(results["A"], results["B"]) if b[1] > 0]
    print(f"| A/B, pair by pair | {summary(wall)} | {summary(cpu) if cpu else '-'} | |")
    print(f"load average after: {load_average()}")
    if failed:
        print(f"non-zero exit codes (the figures include these runs): {failed}", file=sys.stderr)


if __name__ == "__main__":
    main()
