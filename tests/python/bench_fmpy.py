"""Benchmark (b): the runner's benchmark drive through models/duffing.fmu with fmpy's
simulate_fmu and an input array (k' = 0.4, fs = 64 Hz, N = 2048 steps).

The archive is extracted and the model description read once, outside the timing, so only the
simulation is measured (the fairest case for fmpy).

`cargo bench -p runner --bench simulate` runs this script with `--serve` and interleaves its runs
with the runner's and the native loop's, so all figures and their ratios come from one run:
in that mode it prints `ready <steps>`, then answers each line `run <k>` on stdin with the
shortest of k timed simulations in seconds, until stdin closes.

Usage: .venv/bin/python tests/python/bench_fmpy.py [--repeats 5] [--serve]
"""
import argparse
import pathlib
import sys
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
N = 2048
FS = 64.0


def drive():
    """The same multi-sine as runner/cli/benches/simulate.rs."""
    t = np.arange(N) / FS
    x = sum(0.63 * np.sin(2 * np.pi * f * t + j) for j, f in enumerate([0.3, 0.9, 1.7, 2.6, 4.1]))
    return t, x


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--fmu", default=str(ROOT / "models" / "duffing.fmu"))
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--serve", action="store_true", help="answer `run <k>` lines on stdin (for the cargo bench)")
    args = ap.parse_args()
    md = read_model_description(args.fmu)
    unzipdir = extract(args.fmu)
    t, x = drive()
    signal = np.array(list(zip(t, x)), dtype=[("time", np.float64), ("drive", np.float64)])
    steps = N - 1

    def timed():
        start = time.perf_counter()
        result = simulate_fmu(
            unzipdir,
            model_description=md,
            start_values={"kp": 0.4},
            input=signal,
            output=["y"],
            output_interval=1.0 / FS,
            stop_time=(N - 1) / FS,
        )
        elapsed = time.perf_counter() - start
        assert len(result) == N
        return elapsed

    if args.serve:
        timed()  # warm-up: first-call costs (library load, caches) are not the simulation's
        print(f"ready {steps}", flush=True)
        for line in sys.stdin:
            k = int(line.split()[1])
            print(f"{min(timed() for _ in range(k)):.9f}", flush=True)
        return
    best = min(timed() for _ in range(args.repeats))
    print(f"fmpy simulate_fmu: best of {args.repeats}: {best * 1e3:.2f} ms for {steps} steps = {best / steps * 1e6:.2f} us/step")


if __name__ == "__main__":
    main()
