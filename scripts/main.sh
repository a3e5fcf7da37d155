#!/usr/bin/env bash
# The main job (README): set-up, build and package the FMUs, then run the paper study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/setup.sh
cargo build --release -p runner
cargo run --release -q -p fmu-pack
mkdir -p out
runner="${CARGO_TARGET_DIR:-target}/release/runner"
"$runner" info models/duffing.fmu
# Tables 1–4 and Figs. 3, 4, 9, 11, 12 (scripts/paper/), next to the paper's numbers;
# figures, run records and out/paper/report.html go to out/paper.
"$runner" run scripts/paper/all.rhai --out out/paper
