#!/usr/bin/env bash
# The main job (README): set-up, build and package the FMUs, then run the paper study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/setup.sh
cargo build --release -p runner
cargo run --release -q -p fmu-pack
mkdir -p out
./target/release/runner info models/duffing.fmu
