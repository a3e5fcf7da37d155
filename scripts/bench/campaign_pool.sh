#!/usr/bin/env bash
# Benchmark (not a test): a campaign of 64 Duffing studies (k' = 0.4, conventional and sysid,
# 16 targets at drive rms 0.6 and 1.0) run by the worker pool on 2 workers against the same
# studies one after another (--workers 1), timed side by side by scripts/bench/ab.py (A B A B ...,
# A/B pair by pair). Prints the machine's load before and after.
# Usage: [BENCH_DIR=/dev/shm] bash scripts/bench/campaign_pool.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
runner="${CARGO_TARGET_DIR:-$root/target}/release/runner"
[ -x "$runner" ] && [ -e models/duffing.fmu ] || { echo "build first: cargo build --release -p runner && cargo run --release -p fmu-pack" >&2; exit 1; }
runs=${1:-5}
# BENCH_DIR=/dev/shm puts the campaigns' output on tmpfs, where the studies' fsyncs cost nothing
work=$(mktemp -d "${BENCH_DIR:-/tmp}/campaign-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
cat > "$work/c.yaml" <<YAML
name: bench-64
grids:
  - rig: $root/models/duffing.yaml
    parameters: { kp: 0.4 }
    target: { seeds: { from: 1, count: 16 }, rms: [0.6, 1.0] }
    method: [conventional, sysid]
YAML
"$runner" -q campaign run "$work/c.yaml" --out "$work/check" --workers 2
studies=$(($(wc -l <"$work/check/results.csv") - 1))
echo "campaign: $studies studies"
python3 scripts/bench/ab.py -n "$runs" \
  --a "rm -rf '$work/a' && exec '$runner' -q campaign run '$work/c.yaml' --out '$work/a' --workers 2" \
  --b "rm -rf '$work/b' && exec '$runner' -q campaign run '$work/c.yaml' --out '$work/b' --workers 1"
